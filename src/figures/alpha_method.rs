//! Which fit of α to trust, decided on samples whose answer is known,
//! before any run of the gas is looked at.
//!
//! A method is a choice of weighting (every bin alike, or each by its
//! count), of the range of `|v_x|/rms` fitted, of the bin width and of the
//! least count a bin needs. Each candidate fits ensembles of
//! [`SAMPLES`] independent velocities drawn from
//!
//! - the paper's stretched exponential `f_0 exp(−B |v|^α)` at α = 0.5,
//!   0.75, 1, 1.5 and 2 (drawn exactly: `B |v|^α` is Gamma(1/α) distributed),
//! - and two mixtures of a narrow and a wide component (weights 0.8 and
//!   0.2, widths 1 and 3), a pair of exponentials (α = 1) and a pair of
//!   Gaussians (α = 2): a cold cluster in a hot gas. Far out the wide
//!   component rules, so α far out is its α; over any range with counts
//!   the crossover between the two shows, and no method finds that α. The
//!   mixtures measure what a cluster in a gas does to each method's α (its
//!   bias there is reported), not which method is right.
//!
//! Every ensemble is scaled by its own rms and binned like the figures'
//! pooled distribution ([`super::distribution`]). The score of a method,
//! fixed before the study was run, is its worst root-mean-square error
//! `sqrt(bias² + sd²)` over the five stretched exponentials ([`REPLICAS`]
//! ensembles each); the declared method ([`DECLARED`]) is the candidate of
//! least score, the worst taken over both ensemble sizes of [`SAMPLES`]
//! (where several are within [`TIE`] of it, the rule of [`best`] picks
//! one), and a test checks that the study still picks it.

use rand::SeedableRng;
use rand_distr::{Distribution, Gamma, StandardNormal};
use rand_pcg::Pcg64Mcg;
use serde::Serialize;

use super::distribution::{BINS, Pooled, RANGE};
pub use crate::analysis::alpha_method::{DECLARED, Method};
use crate::analysis::fit::{StretchedExponential, Weighting};

/// Velocities per synthetic ensemble: 10⁵ and 10⁶, about the independent
/// samples of a figure point's pooled runs (7 × 10⁶ velocities, correlated
/// in time).
pub const SAMPLES: [usize; 2] = [100_000, 1_000_000];
/// Ensembles per distribution and size.
pub const REPLICAS: usize = 16;

impl Method {
    /// The fit of `pooled` (the figures' layout) by this method.
    pub fn fit(&self, pooled: &Pooled) -> Option<StretchedExponential> {
        self.fit_layout(&pooled.centers, &pooled.counts)
    }
}

/// Every candidate: both weightings, ranges of 3, 4, 6 and 8 rms, bins of
/// 0.1, 0.2 and 0.4 rms, least counts of 10 and 100.
pub fn candidates() -> Vec<Method> {
    let mut out = Vec::new();
    for weighting in [Weighting::Unweighted, Weighting::Counts] {
        for v_max in [3.0, 4.0, 6.0, 8.0] {
            for merge in [1, 2, 4] {
                for min_count in [10, 100] {
                    out.push(Method {
                        weighting,
                        v_max,
                        merge,
                        min_count,
                    });
                }
            }
        }
    }
    out
}

/// A distribution with a known α.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Truth {
    /// `f_0 exp(−B |v|^α)`.
    Stretched {
        /// Its α.
        alpha: f64,
    },
    /// 0.8 of `exp(−|v|^α)` and 0.2 of the same three times as wide: α far out.
    Mixture {
        /// The α of both components.
        alpha: f64,
    },
}

impl Truth {
    /// The α a fit should find.
    pub fn alpha(self) -> f64 {
        match self {
            Truth::Stretched { alpha } | Truth::Mixture { alpha } => alpha,
        }
    }

    /// Its name in tables.
    pub fn label(self) -> String {
        match self {
            Truth::Stretched { alpha } => format!("stretched exponential, α = {alpha}"),
            Truth::Mixture { alpha } => format!("mixture 0.8/0.2, widths 1/3, α = {alpha}"),
        }
    }

    /// `n` draws, scaled by their own rms and binned like the figures.
    pub fn pooled(self, n: usize, seed: u64) -> Pooled {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let alpha = self.alpha();
        let gamma = Gamma::new(1.0 / alpha, 1.0).expect("shape > 0");
        let mut v: Vec<f64> = (0..n)
            .map(|_| {
                let magnitude: f64 = if alpha == 2.0 {
                    // exp(−v²): a Gaussian of variance 1/2
                    let g: f64 = StandardNormal.sample(&mut rng);
                    g.abs() * std::f64::consts::FRAC_1_SQRT_2
                } else {
                    gamma.sample(&mut rng).powf(1.0 / alpha)
                };
                let scale = match self {
                    Truth::Mixture { .. } if rand::RngExt::random::<f64>(&mut rng) < 0.2 => 3.0,
                    _ => 1.0,
                };
                let sign = if rand::RngExt::random::<bool>(&mut rng) {
                    1.0
                } else {
                    -1.0
                };
                sign * scale * magnitude
            })
            .collect();
        let rms = (v.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        let width = 2.0 * RANGE / BINS as f64;
        let mut counts = vec![0.0; BINS];
        for x in &mut v {
            let k = ((*x / rms + RANGE) / width).floor();
            if (0.0..BINS as f64).contains(&k) {
                counts[k as usize] += 1.0;
            }
        }
        Pooled::from_counts(counts)
    }
}

/// The distributions of the study.
pub const TRUTHS: [Truth; 7] = [
    Truth::Stretched { alpha: 0.5 },
    Truth::Stretched { alpha: 0.75 },
    Truth::Stretched { alpha: 1.0 },
    Truth::Stretched { alpha: 1.5 },
    Truth::Stretched { alpha: 2.0 },
    Truth::Mixture { alpha: 1.0 },
    Truth::Mixture { alpha: 2.0 },
];

/// How one method did on one distribution at one ensemble size.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Recovery {
    /// The distribution.
    pub truth: Truth,
    /// Velocities per ensemble.
    pub samples: usize,
    /// Mean fitted α minus the true one.
    pub bias: f64,
    /// Scatter of the fitted α over the ensembles.
    pub sd: f64,
    /// Ensembles the method could not fit.
    pub failed: usize,
}

/// How one method did on all distributions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodScore {
    /// The method.
    pub method: Method,
    /// Its readable name.
    pub label: String,
    /// Per distribution.
    pub recoveries: Vec<Recovery>,
    /// The worst `sqrt(bias² + sd²)` over the stretched exponentials
    /// (infinite if any of their ensembles failed).
    pub score: f64,
}

/// The study: every candidate on every distribution at every ensemble
/// size of `sizes`, `replicas` ensembles each (the same ensembles for every
/// method).
pub fn study(sizes: &[usize], replicas: usize) -> Vec<MethodScore> {
    let methods = candidates();
    let cases: Vec<(usize, Truth)> = sizes
        .iter()
        .flat_map(|&n| TRUTHS.iter().map(move |&t| (n, t)))
        .collect();
    let mut fitted = vec![vec![Vec::new(); cases.len()]; methods.len()];
    for (c, &(n, truth)) in cases.iter().enumerate() {
        for k in 0..replicas {
            let seed = 0x5eed_0000 + 1000 * c as u64 + k as u64 + ((n as u64) << 32);
            let pooled = truth.pooled(n, seed);
            for (m, method) in methods.iter().enumerate() {
                fitted[m][c].push(method.fit(&pooled).map(|f| f.alpha));
            }
        }
    }
    methods
        .iter()
        .zip(fitted)
        .map(|(&method, per_case)| {
            let recoveries: Vec<Recovery> = cases
                .iter()
                .zip(per_case)
                .map(|(&(samples, truth), alphas)| {
                    let ok: Vec<f64> = alphas.iter().flatten().copied().collect();
                    let n = ok.len().max(1) as f64;
                    let mean = ok.iter().sum::<f64>() / n;
                    let sd = if ok.len() > 1 {
                        (ok.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
                    } else {
                        f64::NAN
                    };
                    Recovery {
                        truth,
                        samples,
                        bias: mean - truth.alpha(),
                        sd,
                        failed: alphas.len() - ok.len(),
                    }
                })
                .collect();
            let score = recoveries
                .iter()
                .filter(|r| matches!(r.truth, Truth::Stretched { .. }))
                .map(|r| {
                    if r.failed > 0 || !r.sd.is_finite() {
                        f64::INFINITY
                    } else {
                        r.bias.hypot(r.sd)
                    }
                })
                .fold(0.0, f64::max);
            MethodScore {
                label: method.label(),
                method,
                recoveries,
                score,
            }
        })
        .collect()
}

/// Candidates whose score is within this factor of the least are as good:
/// the scores of the leading candidates differ by less than their own
/// noise.
pub const TIE: f64 = 1.2;

/// The chosen candidate: of those within [`TIE`] of the least score, the
/// count-weighted one (least squares of `ln f` weighed by the inverse of
/// its counting variance, the statistically efficient fit) of the widest
/// range, then the finest bins, then the least count (the most data).
pub fn best(scores: &[MethodScore]) -> &MethodScore {
    let least = scores.iter().map(|s| s.score).fold(f64::INFINITY, f64::min);
    let key = |s: &MethodScore| {
        let m = s.method;
        (
            m.weighting != Weighting::Counts,
            std::cmp::Reverse((m.v_max * 1000.0) as i64),
            m.merge,
            m.min_count,
        )
    };
    scores
        .iter()
        .filter(|s| s.score <= TIE * least)
        .min_by_key(|s| key(s))
        .expect("candidates")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_study_still_picks_the_declared_method_and_it_recovers_alpha() {
        let scores = study(&SAMPLES, REPLICAS);
        let chosen = best(&scores);
        assert_eq!(chosen.method, DECLARED, "the study picks {}", chosen.label);
        // on every stretched exponential at both sizes within 0.03
        for r in &chosen.recoveries {
            if let Truth::Stretched { alpha } = r.truth {
                assert!(r.failed == 0 && r.bias.abs() < 0.03, "α = {alpha}: {r:?}");
            }
        }
    }

    #[test]
    fn the_synthetic_ensembles_have_the_stretched_exponential_they_claim() {
        // a pure exponential (α = 1) of 10⁶ draws: the fit of any candidate
        // with the tails (8 rms, unweighted) finds 1 within 0.02
        let pooled = Truth::Stretched { alpha: 1.0 }.pooled(1_000_000, 9);
        let m = Method {
            weighting: Weighting::Unweighted,
            v_max: 8.0,
            merge: 1,
            min_count: 10,
        };
        let f = m.fit(&pooled).unwrap();
        assert!((f.alpha - 1.0).abs() < 0.02, "{f:?}");
        // normalised: f0 B^(-1/α) = 1 / (2 Γ(1 + 1/α)) = 1/2 at α = 1
        assert!(
            (f.f0 * f.b.powf(-1.0 / f.alpha) - 0.5).abs() < 0.02,
            "{f:?}"
        );
    }
}
