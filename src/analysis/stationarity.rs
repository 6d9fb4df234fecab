//! Whether a time series has reached its steady state, measured from the
//! series itself: how much of its start is still transient (MSER), whether
//! what is left drifts (the means of its first and last quarters), and
//! whether it is long against its own correlation time. A steady-state
//! average is only as good as this evidence.
//!
//! - **Transient: MSER-5** (White, Simulation 69, 323 (1997); Franklin &
//!   White, WSC 2008): the series is cut into batches of 5 samples, and the
//!   truncation `d` (in batches) that minimises
//!   `MSER(d) = Σ_{j ≥ d} (z_j − z̄_d)² / (k − d)²` over the batch means
//!   `z_j` of the `k` batches is the transient; `d` is searched over the
//!   first half only, and a minimum at the end of that half means the
//!   series has not settled within it.
//! - **Length: the integrated autocorrelation time** `τ_int` of what is
//!   left, less its straight line: the larger of Sokal's window
//!   ([`super::autocorrelation_time`]) and what block averaging implies
//!   ([`fluctuation_time`]). The kept
//!   samples must number at least [`WINDOW_TAUS`] `τ_int` (at least 25
//!   independent samples), and the window must have closed; a shorter
//!   series is not judged steady, whatever its drift.
//! - **Drift: quarters.** The means of the first and last quarters of what
//!   is left differ by `Δ`; each quarter of `q` samples has the standard
//!   error `sqrt(2 τ_int C(0) / q)` from the whole kept series' variance
//!   `C(0)` and `τ_int` (pooled: a quarter alone is too short to estimate
//!   its own correlation; both measured on the series less its straight
//!   line, [`detrended`], so that a drift does not inflate the error meant
//!   to detect it), the two are independent (half the series apart),
//!   and `z = Δ / σ_Δ`. Their centres are three quarters of the series
//!   apart, so the drift across the whole series is `Δ / 0.75`.
//!   `|z| ≥ `[`DRIFT_Z`] is a drift.
//! - **The error of the mean covers the drift the test cannot reject**: a
//!   linear drift of total size `D` across the series spreads its values
//!   like a uniform distribution of width `D`, standard deviation
//!   `D / √12`. With `D_max = |D̂| + σ_D` (the drift estimate and its own
//!   error), `σ = sqrt(σ_block² + D_max² / 12)`.
//!
//! The thresholds are calibrated ([`calibration`], docs/results.md): on
//! stationary AR(1) series and sums of two, with correlation times from
//! 0.1% to 1% of the series (long enough for a verdict), the test calls a
//! drift or an unsettled transient in 3.4-4.6% of the series; a linear
//! drift of 3 standard errors of the drift estimate is detected in 75-81%
//! of series 300 correlation times long and more, 69-72% at 100.

pub mod calibration;

use serde::Serialize;

use super::autocorrelation_time::{AutocorrelationTime, integrated_time_fitted};
use super::blocking::{BlockEstimate, block_average};
use super::fit::weighted_line;

/// Samples per MSER batch (MSER-5).
pub const MSER_BATCH: usize = 5;
/// `|z|` of the quarters' difference from which the series is said to
/// drift: chosen for a false-alarm rate under 5% at the cost of some power
/// (a 3-standard-error drift is found in 69-81% of series, [`calibration`]).
pub const DRIFT_Z: f64 = 2.1;
/// Fewest samples left after the transient for a verdict of stationary.
pub const MIN_SAMPLES: usize = 40;
/// The kept series must be at least this many integrated autocorrelation
/// times long: `n / (2 τ_int) ≥ 25` independent samples, about 6 in each
/// quarter the drift test compares.
pub const WINDOW_TAUS: f64 = 50.0;
/// Above this many samples `τ_int` is measured on block means of
/// consecutive samples (at most this many blocks), which bounds its cost;
/// a correlation shorter than a block then reads as half a block
/// (conservative: larger errors, never smaller).
pub const TAU_MAX_SAMPLES: usize = 16_384;

/// What the series says of its own stationarity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stationarity {
    /// Samples MSER-5 found transient (a multiple of 5).
    pub transient_samples: usize,
    /// Whether MSER's minimum lay at the end of its search (the first half):
    /// the series has not settled within it.
    pub transient_unsettled: bool,
    /// Samples left after the transient.
    pub samples: usize,
    /// Mean of those, with its block-averaging error.
    pub blocking: BlockEstimate,
    /// Integrated autocorrelation time of the samples left, in samples.
    pub tau_int: f64,
    /// Whether Sokal's window for `tau_int` closed (else it is a lower
    /// bound).
    pub tau_converged: bool,
    /// `samples / tau_int`: the length in correlation times.
    pub window_taus: f64,
    /// Whether the samples left are at least [`WINDOW_TAUS`] correlation
    /// times, with a converged `tau_int`, and at least [`MIN_SAMPLES`].
    pub long_enough: bool,
    /// Drift across the samples left (last quarter's mean minus the first's,
    /// over 0.75), in the series' units, and its standard error.
    pub drift: f64,
    /// Standard error of `drift`.
    pub drift_err: f64,
    /// `drift / drift_err`.
    pub drift_z: f64,
    /// The mean's error including the drift the test cannot reject:
    /// `sqrt(σ_block² + (|drift| + drift_err)² / 12)`.
    pub std_error: f64,
    /// The verdict: settled within the first half, long enough, no drift at
    /// `|z| ≥ `[`DRIFT_Z`].
    pub stationary: bool,
}

/// MSER-5 truncation of `x`, in samples (a multiple of [`MSER_BATCH`]),
/// and whether the minimum lay at the end of the searched first half.
pub fn mser_truncation(x: &[f64]) -> (usize, bool) {
    let z: Vec<f64> = x
        .chunks_exact(MSER_BATCH)
        .map(|c| c.iter().sum::<f64>() / MSER_BATCH as f64)
        .collect();
    let k = z.len();
    if k < 4 {
        return (0, false);
    }
    // suffix sums of z and z²
    let (mut s1, mut s2) = (vec![0.0; k + 1], vec![0.0; k + 1]);
    for j in (0..k).rev() {
        s1[j] = s1[j + 1] + z[j];
        s2[j] = s2[j + 1] + z[j] * z[j];
    }
    let last = k / 2;
    let mut best = (f64::INFINITY, 0);
    for d in 0..=last {
        let m = (k - d) as f64;
        let sse = (s2[d] - s1[d] * s1[d] / m).max(0.0);
        let mser = sse / (m * m);
        if mser < best.0 {
            best = (mser, d);
        }
    }
    (best.1 * MSER_BATCH, best.1 == last && last > 0)
}

/// The integrated autocorrelation time of `x`, the residuals of a
/// straight line ([`detrended`]), in samples, measured on block means
/// where `x` is longer than [`TAU_MAX_SAMPLES`].
pub fn correlation_time(x: &[f64]) -> Option<AutocorrelationTime> {
    let b = x.len().div_ceil(TAU_MAX_SAMPLES).max(1);
    if b == 1 {
        return integrated_time_fitted(x, 2);
    }
    let means: Vec<f64> = x
        .chunks_exact(b)
        .map(|c| c.iter().sum::<f64>() / b as f64)
        .collect();
    let mut a = integrated_time_fitted(&means, 2)?;
    // τ in samples; C(0) of the samples is what τ multiplies in the error
    // of a mean: var(mean) = 2 τ_b C_b(0) / n_b = 2 (b τ_b C_b(0) / C(0)) C(0) / n
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let c0 = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64;
    if c0 > 0.0 {
        a.tau = (b as f64 * a.tau * a.variance / c0).max(0.5);
        a.variance = c0;
    }
    a.window *= b;
    Some(a)
}

/// The integrated autocorrelation time of the fluctuations `x` (a series
/// less its straight line), the larger of two estimates: Sokal's window
/// ([`correlation_time`]) and the one block averaging implies,
/// `τ = n σ_block² / (2 C(0))`. The window alone stops early where a large
/// fast part of the variance hides a small slow one (the saw-tooth of the
/// kicks over a slow relaxation of T, seen at fine sampling); blocking sees
/// the slow part once its blocks reach it. Converged only where both are.
pub fn fluctuation_time(x: &[f64]) -> Option<AutocorrelationTime> {
    let mut a = correlation_time(x)?;
    let b = block_average(x)?;
    if a.variance > 0.0 {
        let by_blocks = x.len() as f64 * b.std_error * b.std_error / (2.0 * a.variance);
        if by_blocks > a.tau {
            a.tau = by_blocks;
            a.std_error = b.std_error;
        }
    }
    a.converged &= b.converged;
    Some(a)
}

/// `x` less its least-squares straight line: the fluctuations whose
/// correlation time and variance set the errors. A drift left in would
/// read as a correlation that never decays (a trend of total size `D` adds
/// `D²/12` to the variance at every lag) and inflate the error that is
/// meant to detect it.
pub fn detrended(x: &[f64]) -> Vec<f64> {
    let line = weighted_line(x.iter().enumerate().map(|(i, &v)| (i as f64, v, 1.0)));
    match line {
        Some(l) => x
            .iter()
            .enumerate()
            .map(|(i, v)| v - l.intercept - l.slope * i as f64)
            .collect(),
        None => {
            let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
            x.iter().map(|v| v - mean).collect()
        }
    }
}

/// The stationarity of `x`, or `None` with under 8 samples.
pub fn stationarity(x: &[f64]) -> Option<Stationarity> {
    if x.len() < 8 {
        return None;
    }
    let (transient_samples, transient_unsettled) = mser_truncation(x);
    let kept = &x[transient_samples..];
    let blocking = block_average(kept)?;
    let tau = fluctuation_time(&detrended(kept))?;
    let q = kept.len() / 4;
    let (drift, drift_err) = if q >= 2 {
        let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
        let (first, last) = (mean(&kept[..q]), mean(&kept[kept.len() - q..]));
        let quarter_err = (2.0 * tau.tau * tau.variance / q as f64).sqrt();
        (
            (last - first) / 0.75,
            std::f64::consts::SQRT_2 * quarter_err / 0.75,
        )
    } else {
        (0.0, f64::INFINITY)
    };
    let drift_z = if drift_err > 0.0 {
        drift / drift_err
    } else if drift == 0.0 {
        0.0
    } else {
        f64::INFINITY
    };
    let d_max = drift.abs() + drift_err;
    let std_error = if d_max.is_finite() {
        blocking.std_error.hypot(d_max / 12f64.sqrt())
    } else {
        f64::INFINITY
    };
    let window_taus = kept.len() as f64 / tau.tau;
    let long_enough = tau.converged && window_taus >= WINDOW_TAUS && kept.len() >= MIN_SAMPLES;
    let stationary =
        !transient_unsettled && long_enough && drift_z.abs() < DRIFT_Z && std_error.is_finite();
    Some(Stationarity {
        transient_samples,
        transient_unsettled,
        samples: kept.len(),
        blocking,
        tau_int: tau.tau,
        tau_converged: tau.converged,
        window_taus,
        long_enough,
        drift,
        drift_err,
        drift_z,
        std_error,
        stationary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    use rand_pcg::Pcg64Mcg;

    /// An AR(1) series of `n` samples around `mean` with correlation time
    /// `tau` samples and stationary standard deviation `sd`.
    fn ar1(n: usize, mean: f64, sd: f64, tau: f64, seed: u64) -> Vec<f64> {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let phi = (-1.0 / tau).exp();
        let noise = Normal::new(0.0, sd * (1.0 - phi * phi).sqrt()).unwrap();
        let mut y = 0.0;
        (0..n)
            .map(|_| {
                y = phi * y + noise.sample(&mut rng);
                mean + y
            })
            .collect()
    }

    #[test]
    fn a_stationary_series_is_judged_stationary_and_its_error_still_covers_the_mean() {
        // 200 seeds: the verdict errs rarely and the error bar is honest
        let (mut stationary, mut covered) = (0, 0);
        for seed in 0..200 {
            let x = ar1(2000, 1.0, 0.1, 10.0, seed);
            let s = stationarity(&x).unwrap();
            stationary += s.stationary as usize;
            covered += ((s.blocking.mean - 1.0).abs() < 2.0 * s.std_error) as usize;
            assert!(s.std_error >= s.blocking.std_error);
            assert!(s.transient_samples < 1000);
        }
        assert!(stationary >= 190, "{stationary} of 200 judged stationary");
        assert!(covered >= 190, "{covered} of 200 means within 2 errors");
    }

    #[test]
    fn mser_finds_an_initial_transient_and_the_mean_after_it_is_unbiased() {
        // T relaxes from 3 to 1 with a time of 100 samples, as after a
        // switch-on; a fixed cut at 50 samples would keep a bias
        let mut x = ar1(4000, 1.0, 0.05, 5.0, 7);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 2.0 * (-(i as f64) / 100.0).exp();
        }
        let s = stationarity(&x).unwrap();
        assert!(
            (200..=1200).contains(&s.transient_samples),
            "transient {}",
            s.transient_samples
        );
        assert!(s.stationary, "{s:?}");
        assert!((s.blocking.mean - 1.0).abs() < 3.0 * s.std_error, "{s:?}");
        // a fixed cut at 50 samples keeps a bias of 3 % (many errors)
        let naive = x[50..].iter().sum::<f64>() / (x.len() - 50) as f64;
        assert!(
            naive - 1.0 > 5.0 * s.std_error,
            "the fixed cut is biased: {naive}"
        );
    }

    #[test]
    fn a_drift_is_detected_and_the_error_bar_grows_to_cover_it() {
        // a rise of 0.1 across the series, about twenty times the
        // statistical error of its mean
        let n = 4000;
        let mut x = ar1(n, 1.0, 0.05, 10.0, 3);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 0.1 * i as f64 / n as f64;
        }
        let s = stationarity(&x).unwrap();
        assert!(!s.stationary, "{s:?}");
        assert!(s.drift_z > DRIFT_Z, "{s:?}");
        assert!(
            (s.drift - 0.1).abs() < 3.0 * s.drift_err,
            "drift {} ± {}",
            s.drift,
            s.drift_err
        );
        // the plain block error misses the drift; the combined one covers
        // the spread of the values the drift made (±0.05 around the mean)
        assert!(s.blocking.std_error < 0.1 / 12f64.sqrt(), "{s:?}");
        assert!(s.std_error > 0.1 / 12f64.sqrt(), "{s:?}");
    }

    #[test]
    fn a_series_still_relaxing_at_its_end_is_not_stationary() {
        // relaxation time as long as the series: MSER runs to its limit or
        // the quarters see the drift
        let mut x = ar1(2000, 1.0, 0.02, 5.0, 11);
        for (i, v) in x.iter_mut().enumerate() {
            *v += (-(i as f64) / 2000.0).exp();
        }
        let s = stationarity(&x).unwrap();
        assert!(!s.stationary, "{s:?}");
        assert!(s.transient_unsettled || s.drift_z.abs() >= DRIFT_Z, "{s:?}");
    }

    #[test]
    fn calibrated_false_alarms_and_detection_where_the_series_is_long_enough() {
        // the regime a verdict is given in: correlation times up to 1% of
        // the series (100 correlation times, twice WINDOW_TAUS); 400 series
        // a row. The rates the full table (`granular-gas calibrate`)
        // measures with 1000: false alarms 3.4-4.6%, detection at 3
        // standard errors of the drift 75-81% up to 0.3% and 69-72% at 1%.
        for row in calibration::table(4000, 400, &[0.001, 0.003, 0.01]) {
            let short = row.tau_over_length <= 0.003;
            match row.drift_se {
                // a false verdict: a drift or a transient where there is
                // none (a series judged too short is extended, not refused)
                0.0 => {
                    assert!(
                        row.drifting + row.unsettled <= 0.06,
                        "false alarms: {row:?}"
                    );
                    assert!(row.too_short <= 0.15, "{row:?}");
                }
                3.0 if short => assert!(row.flagged >= 0.74, "detection: {row:?}"),
                3.0 => assert!(row.flagged >= 0.62, "detection: {row:?}"),
                5.0 if short => assert!(row.flagged >= 0.98, "detection: {row:?}"),
                5.0 => assert!(row.flagged >= 0.85, "detection: {row:?}"),
                _ => {}
            }
            // a stationary series long enough for a verdict is never
            // refused for its length
            if short {
                assert_eq!(row.too_short, 0.0, "{row:?}");
            }
        }
    }

    #[test]
    fn a_series_short_against_its_correlation_time_gets_no_verdict() {
        // 2000 samples of a process with tau = 200 (10 correlation times):
        // stationary, but too short to show it
        let x = ar1(2000, 1.0, 0.1, 200.0, 5);
        let s = stationarity(&x).unwrap();
        assert!(!s.long_enough && !s.stationary, "{s:?}");
        assert!(s.window_taus < WINDOW_TAUS, "{s:?}");
    }

    #[test]
    fn short_or_flat_series() {
        assert!(stationarity(&[1.0; 7]).is_none());
        let s = stationarity(&[2.0; 100]).unwrap();
        assert_eq!((s.drift, s.transient_samples), (0.0, 0));
        assert!(s.stationary && s.blocking.mean == 2.0, "{s:?}");
    }
}
