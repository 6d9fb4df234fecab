//! How often the stationarity test errs, measured on series whose answer is
//! known: stationary Gaussian AR(1) series and sums of two AR(1) (a fast
//! and a slow mode of equal variance), with correlation times from 0.1% to
//! 20% of the series, and the same series with a linear drift added.
//!
//! - **False alarms**: the share of stationary series the test does not
//!   call stationary, split by the reason: too short for its correlation
//!   time (the run-extension protocol then runs longer: not an error of
//!   the verdict, but a cost), a drift, or a transient that has not settled.
//! - **Detection**: the share of drifting series the test does not call
//!   stationary. The drift is given in standard errors of the drift
//!   estimate, measured as the scatter of that estimate over the
//!   stationary series of the same process (independent of the error the
//!   test computes for itself).
//!
//! Every series comes from its own seed, so the table is the same on every
//! machine.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;
use serde::Serialize;

use super::stationarity;

/// A stationary Gaussian process with a known correlation structure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Process {
    /// AR(1) with correlation time `tau` (samples): `φ = exp(-1/τ)`.
    Ar1 {
        /// Correlation time, samples.
        tau: f64,
    },
    /// The sum of two independent AR(1) of equal variance, times `fast`
    /// and `slow` (samples).
    TwoAr1 {
        /// The fast mode's correlation time, samples.
        fast: f64,
        /// The slow mode's correlation time, samples.
        slow: f64,
    },
}

impl Process {
    /// Its exact integrated autocorrelation time, samples:
    /// `(1 + φ) / (2 (1 − φ))` for AR(1), the mean of the two for the sum.
    pub fn tau_int(self) -> f64 {
        let one = |tau: f64| {
            let phi = (-1.0 / tau).exp();
            (1.0 + phi) / (2.0 * (1.0 - phi))
        };
        match self {
            Process::Ar1 { tau } => one(tau),
            Process::TwoAr1 { fast, slow } => 0.5 * (one(fast) + one(slow)),
        }
    }

    /// Its longest correlation time, samples.
    pub fn slowest(self) -> f64 {
        match self {
            Process::Ar1 { tau } => tau,
            Process::TwoAr1 { slow, .. } => slow,
        }
    }

    /// Its name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Process::Ar1 { .. } => "AR(1)",
            Process::TwoAr1 { .. } => "two AR(1)",
        }
    }

    /// `n` samples of unit variance, started in the stationary state.
    pub fn sample(self, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let mut ar = |tau: f64, w: f64| {
            let phi = (-1.0 / tau).exp();
            let kick = (1.0 - phi * phi).sqrt();
            let mut y: f64 = StandardNormal.sample(&mut rng);
            let mut out = Vec::with_capacity(n);
            for _ in 0..n {
                out.push(w * y);
                let e: f64 = StandardNormal.sample(&mut rng);
                y = phi * y + kick * e;
            }
            out
        };
        match self {
            Process::Ar1 { tau } => ar(tau, 1.0),
            Process::TwoAr1 { fast, slow } => {
                let w = std::f64::consts::FRAC_1_SQRT_2;
                let a = ar(fast, w);
                let b = ar(slow, w);
                a.iter().zip(&b).map(|(x, y)| x + y).collect()
            }
        }
    }
}

/// One row of the calibration table: a process, a drift, and how the test
/// judged its series.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CalibrationRow {
    /// `"AR(1)"` or `"two AR(1)"`.
    pub process: &'static str,
    /// The slowest correlation time over the series' length.
    pub tau_over_length: f64,
    /// Exact `τ_int` over the series' length.
    pub tau_int_over_length: f64,
    /// The drift added, in standard errors of the drift estimate (0:
    /// stationary).
    pub drift_se: f64,
    /// Series tried.
    pub series: usize,
    /// Share not judged stationary: false alarms at drift 0, detections
    /// otherwise.
    pub flagged: f64,
    /// Share flagged as too short for their correlation time.
    pub too_short: f64,
    /// Share flagged (long enough) for a drift `|z| ≥ DRIFT_Z`.
    pub drifting: f64,
    /// Share flagged (long enough) for a transient that had not settled.
    pub unsettled: f64,
}

/// The correlation times of the table, as fractions of the series.
pub const TAU_FRACTIONS: [f64; 6] = [0.001, 0.003, 0.01, 0.02, 0.05, 0.2];
/// The drifts of the table, in standard errors of the drift estimate.
pub const DRIFTS: [f64; 4] = [0.0, 1.0, 3.0, 5.0];

/// The table for series of `n` samples, `series` of them per row: every
/// process at every correlation time of [`TAU_FRACTIONS`] (the two-AR(1)
/// sum with its fast mode 20 times faster) and every drift of [`DRIFTS`].
pub fn table(n: usize, series: usize, taus: &[f64]) -> Vec<CalibrationRow> {
    let mut rows = Vec::new();
    for &f in taus {
        let tau = f * n as f64;
        for process in [
            Process::Ar1 { tau },
            Process::TwoAr1 {
                fast: tau / 20.0,
                slow: tau,
            },
        ] {
            rows.extend(rows_of(process, n, series));
        }
    }
    rows
}

/// The rows of one process: the stationary series first (which also give
/// the scatter of the drift estimate), then each drift of [`DRIFTS`], each
/// on fresh series.
pub fn rows_of(process: Process, n: usize, series: usize) -> Vec<CalibrationRow> {
    let seed = |k: usize, drift: usize| {
        // distinct streams for each process, series and drift
        let p = (process.slowest() * 1000.0) as u64 ^ ((process.name().len() as u64) << 56);
        p.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ ((drift as u64) << 40) ^ k as u64
    };
    let describe = Described {
        process: process.name(),
        tau_over_length: process.slowest() / n as f64,
        tau_int_over_length: process.tau_int() / n as f64,
    };
    rows_from(describe, series, |k, j| process.sample(n, seed(k, j)))
}

/// What a set of series is, for its rows.
#[derive(Clone, Copy, Debug)]
pub struct Described {
    /// Its name.
    pub process: &'static str,
    /// Its slowest correlation time over the series' length.
    pub tau_over_length: f64,
    /// Its integrated autocorrelation time over the series' length.
    pub tau_int_over_length: f64,
}

/// The rows of `series` series that `draw(k, j)` gives (series `k` for the
/// `j`-th drift of [`DRIFTS`]; the same `k` may return the same series for
/// every `j` where no fresh ones can be had): the drift estimate's scatter
/// over the series of `j = 0`, then each drift added to the series of its
/// `j`.
pub fn rows_from(
    describe: Described,
    series: usize,
    mut draw: impl FnMut(usize, usize) -> Vec<f64>,
) -> Vec<CalibrationRow> {
    let stationary: Vec<Vec<f64>> = (0..series).map(|k| draw(k, 0)).collect();
    let drifts: Vec<f64> = stationary
        .iter()
        .filter_map(|x| stationarity(x))
        .map(|s| s.drift)
        .filter(|d| d.is_finite())
        .collect();
    let m = drifts.iter().sum::<f64>() / drifts.len().max(1) as f64;
    let se = (drifts.iter().map(|d| (d - m) * (d - m)).sum::<f64>()
        / (drifts.len().max(2) - 1) as f64)
        .sqrt();
    let mut out = Vec::new();
    for (j, &k_se) in DRIFTS.iter().enumerate() {
        let mut counts = [0usize; 4]; // flagged, too short, drifting, unsettled
        for (k, base) in stationary.iter().enumerate() {
            let x: Vec<f64> = if k_se == 0.0 {
                base.clone()
            } else {
                let noise = draw(k, j);
                let n = noise.len();
                let d = k_se * se;
                noise
                    .iter()
                    .enumerate()
                    .map(|(i, v)| v + d * (i as f64 / n as f64 - 0.5))
                    .collect()
            };
            let Some(s) = stationarity(&x) else {
                counts[0] += 1;
                continue;
            };
            if !s.stationary {
                counts[0] += 1;
                if !s.long_enough {
                    counts[1] += 1;
                } else if s.transient_unsettled {
                    counts[3] += 1;
                } else {
                    counts[2] += 1;
                }
            }
        }
        let share = |c: usize| c as f64 / series as f64;
        out.push(CalibrationRow {
            process: describe.process,
            tau_over_length: describe.tau_over_length,
            tau_int_over_length: describe.tau_int_over_length,
            drift_se: k_se,
            series,
            flagged: share(counts[0]),
            too_short: share(counts[1]),
            drifting: share(counts[2]),
            unsettled: share(counts[3]),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_processes_have_unit_variance_and_their_stated_correlation() {
        for p in [
            Process::Ar1 { tau: 20.0 },
            Process::TwoAr1 {
                fast: 1.0,
                slow: 20.0,
            },
        ] {
            let x = p.sample(200_000, 5);
            let a = crate::analysis::autocorrelation_time::integrated_time(&x).unwrap();
            assert!((a.variance - 1.0).abs() < 0.05, "{p:?}: {a:?}");
            assert!((a.tau / p.tau_int() - 1.0).abs() < 0.1, "{p:?}: {a:?}");
        }
    }
}
