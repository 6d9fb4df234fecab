//! Whether a time series has reached its steady state, measured from the
//! series itself: how much of its start is still transient (MSER), and
//! whether what is left drifts (the means of its first and last quarters).
//! A steady-state average is only as good as this evidence.
//!
//! - **Transient: MSER-5** (White, Simulation 69, 323 (1997); Franklin &
//!   White, WSC 2008): the series is cut into batches of 5 samples, and the
//!   truncation `d` (in batches) that minimises
//!   `MSER(d) = Σ_{j ≥ d} (z_j − z̄_d)² / (k − d)²` over the batch means
//!   `z_j` of the `k` batches is the transient; `d` is searched over the
//!   first half only, and a minimum at the end of that half means the
//!   series has not settled within it.
//! - **Drift: quarters.** The means of the first and last quarters of what
//!   is left, each with its block-averaging error (correlations included),
//!   differ by `Δ`; `z = Δ / σ_Δ`. Their centres are three quarters of the
//!   series apart, so the drift across the whole series is `Δ / 0.75`.
//!   `|z| ≥ 3` is a drift.
//! - **The error of the mean covers the drift the test cannot reject**: a
//!   linear drift of total size `D` across the series spreads its values
//!   like a uniform distribution of width `D`, standard deviation
//!   `D / √12`. With `D_max = |D̂| + σ_D` (the drift estimate and its own
//!   error), `σ = sqrt(σ_block² + D_max² / 12)`.

use serde::Serialize;

use super::blocking::{BlockEstimate, block_average};

/// Samples per MSER batch (MSER-5).
pub const MSER_BATCH: usize = 5;
/// `|z|` of the quarters' difference from which the series is said to drift.
pub const DRIFT_Z: f64 = 3.0;
/// Fewest samples left after the transient for a verdict of stationary.
pub const MIN_SAMPLES: usize = 40;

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
    /// The verdict: settled within the first half, no drift at
    /// `|z| ≥ `[`DRIFT_Z`], at least [`MIN_SAMPLES`] samples left.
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

/// The stationarity of `x`, or `None` with under 8 samples.
pub fn stationarity(x: &[f64]) -> Option<Stationarity> {
    if x.len() < 8 {
        return None;
    }
    let (transient_samples, transient_unsettled) = mser_truncation(x);
    let kept = &x[transient_samples..];
    let blocking = block_average(kept)?;
    let q = kept.len() / 4;
    let (first, last) = (&kept[..q], &kept[kept.len() - q..]);
    let (drift, drift_err) = match (block_average(first), block_average(last)) {
        (Some(a), Some(b)) if q >= 2 => (
            (b.mean - a.mean) / 0.75,
            a.std_error.hypot(b.std_error) / 0.75,
        ),
        _ => (0.0, f64::INFINITY),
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
    let stationary = !transient_unsettled
        && drift_z.abs() < DRIFT_Z
        && kept.len() >= MIN_SAMPLES
        && std_error.is_finite();
    Some(Stationarity {
        transient_samples,
        transient_unsettled,
        samples: kept.len(),
        blocking,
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
    fn short_or_flat_series() {
        assert!(stationarity(&[1.0; 7]).is_none());
        let s = stationarity(&[2.0; 100]).unwrap();
        assert_eq!((s.drift, s.transient_samples), (0.0, 0));
        assert!(s.stationary && s.blocking.mean == 2.0, "{s:?}");
    }
}
