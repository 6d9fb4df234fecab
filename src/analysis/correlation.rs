//! Time autocorrelations of per-particle labels and of fields, and the
//! decay time read from them: how long a disk stays in a cluster, how
//! long the density pattern of the gas lasts.
//!
//! Both accumulate on the fly from equally spaced snapshots (interval
//! `dt`), keeping only the last `lags` snapshots: memory `lags × size`,
//! work per snapshot `lags × size` (words of 64 labels for labels).

use std::collections::VecDeque;

/// What both autocorrelations keep: the last snapshots, newest first, and
/// per lag `k` the sum over every pair of snapshots `k` apart of their
/// product (`products[0]`: each snapshot with itself).
#[derive(Clone, Debug)]
struct LagSums<T> {
    past: VecDeque<Vec<T>>,
    products: Vec<f64>,
    pairs: Vec<u64>,
}

impl<T> LagSums<T> {
    /// For lags `0..lags` (at least one).
    fn new(lags: usize) -> Self {
        let lags = lags.max(1);
        LagSums {
            past: VecDeque::with_capacity(lags),
            products: vec![0.0; lags],
            pairs: vec![0; lags],
        }
    }

    fn lags(&self) -> usize {
        self.products.len()
    }

    /// An empty buffer for the next snapshot: the oldest one's memory once
    /// no lag reaches it any more.
    fn spare(&mut self) -> Vec<T> {
        let mut v = if self.past.len() == self.lags() {
            self.past.pop_back().expect("full")
        } else {
            Vec::new()
        };
        v.clear();
        v
    }

    /// Adds snapshot `now`, `product` of two snapshots giving their sum
    /// over sites.
    fn add(&mut self, now: Vec<T>, product: impl Fn(&[T], &[T]) -> f64) {
        self.products[0] += product(&now, &now);
        self.pairs[0] += 1;
        for (k, old) in self.past.iter().enumerate() {
            self.products[k + 1] += product(&now, old);
            self.pairs[k + 1] += 1;
        }
        self.past.push_front(now);
    }

    /// The mean product at lag `k`, where some pair is that far apart.
    fn mean(&self, k: usize) -> Option<f64> {
        (self.pairs[k] > 0).then(|| self.products[k] / self.pairs[k] as f64)
    }
}

/// Normalised autocorrelation of a binary label carried by each of `n`
/// particles (1 = in a cluster):
///
/// `C(k) = (⟨c_i(t) c_i(t + k dt)⟩ - φ²) / (φ - φ²)`,
///
/// averaged over particles and over every pair of snapshots `k` apart, φ
/// the mean label. `C(0) = 1`; `C(k)` is the probability, beyond chance,
/// that a labelled particle is still labelled `k dt` later. For a label
/// that flips as a two-state Markov process of rates `a` (0 → 1) and `b`
/// (1 → 0), `C(τ) = exp(-(a + b) τ)` exactly.
#[derive(Clone, Debug)]
pub struct LabelAutocorrelation {
    /// Snapshots 64 labels a word; products are the labelled pairs.
    sums: LagSums<u64>,
    /// Σ over snapshots of the labelled count, and the snapshots.
    labelled: f64,
    snapshots: u64,
    n: usize,
}

impl LabelAutocorrelation {
    /// For `n` particles and lags `0..lags` (at least one).
    pub fn new(n: usize, lags: usize) -> Self {
        LabelAutocorrelation {
            sums: LagSums::new(lags),
            labelled: 0.0,
            snapshots: 0,
            n,
        }
    }

    /// Adds the labels of the next snapshot (`labels[i]` of particle `i`,
    /// the same particle at the same index in every snapshot).
    ///
    /// # Panics
    /// If the snapshot does not have `n` labels.
    pub fn add(&mut self, labels: impl ExactSizeIterator<Item = bool>) {
        assert_eq!(labels.len(), self.n, "one label per particle");
        let mut bits = self.sums.spare();
        bits.resize(self.n.div_ceil(64), 0);
        for (i, on) in labels.enumerate() {
            bits[i / 64] |= (on as u64) << (i % 64);
        }
        let count: u32 = bits.iter().map(|w| w.count_ones()).sum();
        self.sums.add(bits, |a, b| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x & y).count_ones())
                .sum::<u32>() as f64
        });
        self.labelled += count as f64;
        self.snapshots += 1;
    }

    /// Snapshots added so far.
    pub fn snapshots(&self) -> u64 {
        self.snapshots
    }

    /// The mean label φ over every snapshot so far.
    pub fn mean(&self) -> f64 {
        if self.snapshots == 0 || self.n == 0 {
            return 0.0;
        }
        self.labelled / (self.snapshots as f64 * self.n as f64)
    }

    /// `C(k)` for `k = 0..lags` (NaN where no pair of snapshots is that
    /// far apart yet, or when no particle, or every one, was labelled).
    pub fn normalised(&self) -> Vec<f64> {
        let phi = self.mean();
        let spread = phi - phi * phi;
        let s = &self.sums;
        (0..s.lags())
            .map(|k| {
                if s.pairs[k] == 0 || spread <= 0.0 {
                    return f64::NAN;
                }
                let m = s.products[k] / (s.pairs[k] as f64 * self.n as f64);
                (m - phi * phi) / spread
            })
            .collect()
    }
}

/// Normalised autocorrelation of a field sampled at `m` sites (cell
/// counts of a density field):
///
/// `C(k) = ⟨δρ_s(t) δρ_s(t + k dt)⟩ / ⟨δρ_s²⟩`, `δρ = ρ - ⟨ρ⟩_s` taken
/// per snapshot (the mean over sites, so a change of the whole does not
/// count), averaged over sites and snapshot pairs.
#[derive(Clone, Debug)]
pub struct FieldAutocorrelation {
    /// Snapshots of `δρ`.
    sums: LagSums<f64>,
    m: usize,
}

impl FieldAutocorrelation {
    /// For fields of `m` sites and lags `0..lags` (at least one).
    pub fn new(m: usize, lags: usize) -> Self {
        FieldAutocorrelation {
            sums: LagSums::new(lags),
            m,
        }
    }

    /// Adds the next snapshot of the field.
    ///
    /// # Panics
    /// If it does not have `m` sites.
    pub fn add(&mut self, field: &[f64]) {
        assert_eq!(field.len(), self.m, "one value per site");
        let mean = field.iter().sum::<f64>() / self.m.max(1) as f64;
        let mut d = self.sums.spare();
        d.extend(field.iter().map(|x| x - mean));
        self.sums
            .add(d, |a, b| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>());
    }

    /// `C(k)` for `k = 0..lags` (NaN where no pair is that far apart yet
    /// or the field never varied).
    pub fn normalised(&self) -> Vec<f64> {
        let zero = self.sums.mean(0).unwrap_or(0.0);
        (0..self.sums.lags())
            .map(|k| match self.sums.mean(k) {
                Some(c) if zero > 0.0 => c / zero,
                _ => f64::NAN,
            })
            .collect()
    }
}

/// How a normalised autocorrelation decays to 1/e.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decay {
    /// It falls below 1/e at this time, s (linear interpolation between
    /// the two lags around the crossing).
    At(f64),
    /// It falls below 1/e within the first lag: the decay time is shorter
    /// than this lag, s (the time given is the interpolation, an upper
    /// bound at best).
    Within(f64),
    /// It stays above 1/e over every lag: the decay time is longer than
    /// the last lag, s.
    Beyond(f64),
}

impl Decay {
    /// The time, whatever the kind.
    pub fn time(self) -> f64 {
        match self {
            Decay::At(t) | Decay::Within(t) | Decay::Beyond(t) => t,
        }
    }
}

/// The decay time of a normalised autocorrelation `c` sampled every `dt`:
/// where it first falls below 1/e. `None` for an empty or undefined
/// correlation.
pub fn decay_time(c: &[f64], dt: f64) -> Option<Decay> {
    let level = (-1.0f64).exp();
    if c.is_empty() || !c[0].is_finite() {
        return None;
    }
    for k in 1..c.len() {
        if !c[k].is_finite() {
            return Some(Decay::Beyond((k - 1) as f64 * dt));
        }
        if c[k] < level {
            let (a, b) = (c[k - 1], c[k]);
            let frac = if a > b { (a - level) / (a - b) } else { 0.0 };
            let t = (k as f64 - 1.0 + frac) * dt;
            return Some(if k == 1 {
                Decay::Within(dt)
            } else {
                Decay::At(t)
            });
        }
    }
    Some(Decay::Beyond((c.len() - 1) as f64 * dt))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    /// Labels flipping as independent two-state Markov chains: the
    /// correlation is exp(-(a + b) τ) and its 1/e time 1/(a + b).
    #[test]
    fn telegraph_labels_decay_at_the_sum_of_their_rates() {
        let (n, dt, a, b) = (2000, 0.01, 3.0, 7.0);
        let mut rng = Pcg64Mcg::seed_from_u64(5);
        let phi = a / (a + b);
        let mut state: Vec<bool> = (0..n).map(|_| rng.random::<f64>() < phi).collect();
        let mut acf = LabelAutocorrelation::new(n, 40);
        for _ in 0..3000 {
            acf.add(state.iter().copied());
            for s in state.iter_mut() {
                let rate = if *s { b } else { a };
                if rng.random::<f64>() < 1.0 - (-rate * dt).exp() {
                    *s = !*s;
                }
            }
        }
        assert!((acf.mean() - phi).abs() < 0.01, "{}", acf.mean());
        let c = acf.normalised();
        assert!((c[0] - 1.0).abs() < 1e-12);
        for (k, &ck) in c.iter().enumerate().take(25) {
            let exact = (-(a + b) * k as f64 * dt).exp();
            assert!((ck - exact).abs() < 0.02, "lag {k}: {ck} against {exact}");
        }
        let Some(Decay::At(tau)) = decay_time(&c, dt) else {
            panic!("{c:?}")
        };
        assert!((tau - 1.0 / (a + b)).abs() < 0.01, "{tau}");
        // sampled too coarsely, the decay is only bounded
        let coarse: Vec<f64> = c.iter().step_by(20).copied().collect();
        assert_eq!(
            decay_time(&coarse, 20.0 * dt),
            Some(Decay::Within(20.0 * dt))
        );
    }

    /// Labels that never change (a persistent cluster): C = 1 at every lag,
    /// and the decay time is only bounded from below by the longest lag.
    #[test]
    fn frozen_labels_never_decay() {
        let mut acf = LabelAutocorrelation::new(100, 10);
        for _ in 0..30 {
            acf.add((0..100).map(|i| i % 3 == 0));
        }
        let c = acf.normalised();
        assert!(c.iter().all(|&x| (x - 1.0).abs() < 1e-12), "{c:?}");
        assert_eq!(decay_time(&c, 0.5), Some(Decay::Beyond(4.5)));
    }

    /// An AR(1) field x(t+1) = ρ x(t) + noise at each site: C(k) = ρ^k.
    #[test]
    fn ar1_field_correlation_is_a_power_of_its_coefficient() {
        let (m, rho) = (400, 0.9f64);
        let mut rng = Pcg64Mcg::seed_from_u64(9);
        let normal = rand_distr::StandardNormal;
        let mut x: Vec<f64> = (0..m).map(|_| rng.sample::<f64, _>(normal)).collect();
        let mut acf = FieldAutocorrelation::new(m, 30);
        for _ in 0..5000 {
            acf.add(&x);
            for v in x.iter_mut() {
                *v = rho * *v + (1.0 - rho * rho).sqrt() * rng.sample::<f64, _>(normal);
            }
        }
        let c = acf.normalised();
        for (k, &ck) in c.iter().enumerate().take(20) {
            assert!((ck - rho.powi(k as i32)).abs() < 0.02, "lag {k}: {ck}");
        }
        let Some(Decay::At(tau)) = decay_time(&c, 1.0) else {
            panic!("{c:?}")
        };
        assert!((tau + 1.0 / rho.ln()).abs() < 0.3, "{tau}");
    }

    #[test]
    fn undefined_correlations_have_no_decay_time() {
        let acf = LabelAutocorrelation::new(10, 5);
        assert!(acf.normalised().iter().all(|c| c.is_nan()));
        assert_eq!(decay_time(&acf.normalised(), 1.0), None);
        let mut none = LabelAutocorrelation::new(10, 5);
        none.add((0..10).map(|_| false));
        assert_eq!(decay_time(&none.normalised(), 1.0), None);
    }
}
