//! The velocity distribution of an ensemble: the window histograms of its
//! runs pooled in units of each run's rms `v_x`, the paper's stretched
//! exponential `f_0 exp(-B |v_x|^α)` fitted to it, and the bootstrap over
//! runs that gives α its error. Shared by the figures that fit α (Fig. 3,
//! its inset, α at r = 0.2).

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::alpha_method::{DECLARED, Method};
use super::ensemble::RunRecord;
use crate::analysis::alpha_method::{LAYOUT_BINS, LAYOUT_RANGE, add_to_layout};
use crate::analysis::fit::{StretchedExponential, Weighting, fit_stretched_exponential};

/// Bins of the pooled, normalised distribution over ±[`RANGE`]: the
/// layout every α is fitted in.
pub const BINS: usize = LAYOUT_BINS;
/// Half-width of the pooled distribution, in units of the rms `v_x`.
pub const RANGE: f64 = LAYOUT_RANGE;
/// Bins with fewer counts are left out of the fits.
pub const MIN_COUNT: u64 = 10;
/// Bootstrap resamples of the runs for the error of α.
pub const BOOTSTRAP: usize = 200;

/// A value with its uncertainty in the paper's style: `1.05(9)`.
pub fn paper_style(value: f64, error: f64) -> String {
    if !(error.is_finite() && error > 0.0) {
        return format!("{value:.3}");
    }
    let mut decimals = (-error.log10()).ceil().max(0.0) as usize;
    let mut digits = (error * 10f64.powi(decimals as i32)).round() as u64;
    if digits >= 10 && decimals > 0 {
        // 0.096 rounds to 0.10: one digit fewer
        decimals -= 1;
        digits = (error * 10f64.powi(decimals as i32)).round() as u64;
    }
    format!("{value:.decimals$}({digits})")
}

/// The normalised distribution of `v_x / rms` pooled over runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Pooled {
    /// Bin centres.
    pub centers: Vec<f64>,
    /// Counts (rebinned, so fractional).
    pub counts: Vec<f64>,
}

impl Pooled {
    /// Densities normalised over all counts.
    pub fn density(&self) -> Vec<f64> {
        let total: f64 = self.counts.iter().sum();
        let width = 2.0 * RANGE / BINS as f64;
        self.counts
            .iter()
            .map(|c| c / (total * width).max(1e-300))
            .collect()
    }

    /// Counts in the layout of [`pool`] ([`BINS`] bins over ±[`RANGE`]).
    pub fn from_counts(counts: Vec<f64>) -> Pooled {
        assert_eq!(counts.len(), BINS, "the pooled layout has {BINS} bins");
        let width = 2.0 * RANGE / BINS as f64;
        let centers = (0..BINS)
            .map(|k| -RANGE + (k as f64 + 0.5) * width)
            .collect();
        Pooled { centers, counts }
    }

    /// Fit of the pooled distribution.
    pub fn fit(&self, weighting: Weighting) -> Option<StretchedExponential> {
        self.fit_within(weighting, RANGE)
    }

    /// Fit of the pooled distribution over the bins with `|v_x|/rms` at
    /// most `v_max` only.
    pub fn fit_within(&self, weighting: Weighting, v_max: f64) -> Option<StretchedExponential> {
        let counts: Vec<u64> = self
            .counts
            .iter()
            .zip(&self.centers)
            .map(|(c, v)| {
                if v.abs() <= v_max {
                    c.round() as u64
                } else {
                    0
                }
            })
            .collect();
        fit_stretched_exponential(
            &self.centers,
            &self.density(),
            &counts,
            0.0,
            MIN_COUNT,
            weighting,
        )
    }
}

/// Pools the window histograms of `records`, each scaled by its own rms
/// `v_x` (proportional re-binning of overlapping bins).
pub fn pool(records: &[&RunRecord]) -> Pooled {
    let mut counts = vec![0.0; BINS];
    for r in records {
        let Some(var) = r.var_vx else { continue };
        if r.hist.is_empty() || var <= 0.0 {
            continue;
        }
        let w = (r.hist_hi - r.hist_lo) / r.hist.len() as f64;
        add_to_layout(&mut counts, r.hist_lo, w, &r.hist, var.sqrt());
    }
    Pooled::from_counts(counts)
}

/// α by the declared method ([`DECLARED`]), and by both weightings over
/// the range asked for (for the figure that compares them), with bootstrap
/// errors over runs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AlphaFit {
    /// α by the declared method: value, bootstrap error.
    pub alpha: (f64, f64),
    /// The declared method's fit.
    pub fit: StretchedExponential,
    /// Bootstrap errors of its `f_0` and `B`.
    pub f0_b_err: (f64, f64),
    /// The unit-free `f_0 B^(−1/α)` of its fit (the same in any velocity
    /// unit; `1 / (2 Γ(1 + 1/α))` for a normalised stretched exponential),
    /// with its bootstrap error.
    pub unit_free: (f64, f64),
    /// Unweighted fit of ln f (tails count) over the range asked for:
    /// value, bootstrap error (only `alpha-range` shows it).
    pub unweighted: (f64, f64),
    /// Count-weighted fit over the range asked for: value, bootstrap error.
    pub weighted: (f64, f64),
    /// Kurtosis of v_x, mean over runs.
    pub kurtosis: f64,
}

/// Fits the pooled distribution of `records` (the declared method, and
/// both weightings over the whole range) and bootstraps over runs.
pub fn alpha(records: &[&RunRecord], seed: u64) -> Option<AlphaFit> {
    let by_index = |runs: &[usize]| {
        let chosen: Vec<&RunRecord> = runs.iter().map(|&k| records[k]).collect();
        pool(&chosen)
    };
    let mut fit = alpha_by(records.len(), by_index, RANGE, seed)?;
    let k: Vec<f64> = records.iter().filter_map(|r| r.kurtosis).collect();
    fit.kurtosis = k.iter().sum::<f64>() / k.len().max(1) as f64;
    Some(fit)
}

/// Fits the distribution that `pool` makes of all `runs` runs, over the
/// bins up to `v_max` rms, and bootstraps: `pool` is given the indices of
/// each resample of the runs (with repeats). Kurtosis NaN (the caller's).
pub fn alpha_by(
    runs: usize,
    pool: impl Fn(&[usize]) -> Pooled,
    v_max: f64,
    seed: u64,
) -> Option<AlphaFit> {
    let all: Vec<usize> = (0..runs).collect();
    let pooled = pool(&all);
    let declared = Method {
        v_max: DECLARED.v_max.min(v_max),
        ..DECLARED
    };
    let fit = declared.fit(&pooled)?;
    let unweighted = pooled.fit_within(Weighting::Unweighted, v_max)?;
    let weighted = pooled.fit_within(Weighting::Counts, v_max)?;
    let unit_free = |f: &StretchedExponential| f.f0 * f.b.powf(-1.0 / f.alpha);
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let (mut ad, mut au, mut aw, mut f0s, mut bs, mut us) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    if runs > 1 {
        for _ in 0..BOOTSTRAP {
            let sample: Vec<usize> = (0..runs).map(|_| rng.random_range(0..runs)).collect();
            let p = pool(&sample);
            if let (Some(d), Some(u), Some(w)) = (
                declared.fit(&p),
                p.fit_within(Weighting::Unweighted, v_max),
                p.fit_within(Weighting::Counts, v_max),
            ) {
                ad.push(d.alpha);
                au.push(u.alpha);
                aw.push(w.alpha);
                f0s.push(d.f0);
                bs.push(d.b);
                us.push(unit_free(&d));
            }
        }
    }
    let sd = |v: &[f64]| {
        if v.len() < 2 {
            return f64::NAN;
        }
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    Some(AlphaFit {
        alpha: (fit.alpha, sd(&ad)),
        unit_free: (unit_free(&fit), sd(&us)),
        fit,
        f0_b_err: (sd(&f0s), sd(&bs)),
        unweighted: (unweighted.alpha, sd(&au)),
        weighted: (weighted.alpha, sd(&aw)),
        kurtosis: f64::NAN,
    })
}

/// Mean of `v` and its standard error (NaN for fewer than two values).
pub fn mean_err(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pooled_layout_is_the_declared_methods_layout() {
        let width = 2.0 * RANGE / BINS as f64;
        assert!((width - crate::analysis::alpha_method::LAYOUT_BIN).abs() < 1e-12);
    }

    #[test]
    fn paper_style_rounds_like_the_paper() {
        assert_eq!(paper_style(1.0512, 0.09), "1.05(9)");
        assert_eq!(paper_style(2.1, 0.09), "2.10(9)");
        assert_eq!(paper_style(1.02, 0.06), "1.02(6)");
        assert_eq!(paper_style(1.0512, 0.096), "1.1(1)");
    }
}
