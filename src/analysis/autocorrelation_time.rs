//! The integrated autocorrelation time of a scalar time series, with
//! Sokal's automatic window (A. D. Sokal, "Monte Carlo methods in
//! statistical mechanics", Cargèse lectures 1996, Sec. 3; Madras & Sokal,
//! J. Stat. Phys. 50, 109 (1988)).
//!
//! With the normalised autocorrelation `ρ(t) = C(t)/C(0)`,
//! `C(t) = (1/n) Σ_{i < n-t} (x_i − x̄)(x_{i+t} − x̄)`, the integrated time
//! over a window `M` is `τ(M) = 1/2 + Σ_{t=1}^{M} ρ(t)` (in samples), and
//! the window is the smallest `M ≥ c τ(M)`, `c = `[`WINDOW_C`]: long enough
//! to hold the correlation, short enough that the noise of `ρ` at large
//! lags does not swamp it. The variance of the mean of `n` samples is then
//! `2 τ C(0) / n`: the series holds `n / (2τ)` independent samples. An
//! AR(1) series `x_{i+1} = φ x_i + noise` has `τ = (1 + φ) / (2 (1 − φ))`.
//!
//! Fitting the mean (and, in [`integrated_time_fitted`], more of a model,
//! such as a straight line) removes low-frequency power from the series,
//! which biases `τ` low by about `(2M + 1)/n` per fitted parameter; the
//! estimate is corrected by that factor (U. Wolff, Comput. Phys. Commun.
//! 156, 143 (2004), Eq. 49, for the mean).

use serde::Serialize;

/// Sokal's window factor `c`: the window is the smallest `M ≥ c τ(M)`.
pub const WINDOW_C: f64 = 6.0;

/// The integrated autocorrelation time of a series and what it implies.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AutocorrelationTime {
    /// `τ_int`, in samples (1/2 for uncorrelated samples).
    pub tau: f64,
    /// The summation window `M`, in samples.
    pub window: usize,
    /// Mean of the series.
    pub mean: f64,
    /// `C(0)`: the variance of the samples about their mean (divided by n).
    pub variance: f64,
    /// Standard error of the mean, `sqrt(2 τ C(0) / n)`.
    pub std_error: f64,
    /// Whether the window closed within a quarter of the series; if not,
    /// `tau` is a lower bound: the series is too short for its correlation.
    pub converged: bool,
}

/// The integrated autocorrelation time of `x`, or `None` with under 4
/// samples. A constant series has `τ = 1/2` and zero variance.
pub fn integrated_time(x: &[f64]) -> Option<AutocorrelationTime> {
    integrated_time_fitted(x, 1)
}

/// The integrated autocorrelation time of the residuals `x` of a fit of
/// `fitted` parameters (1: the mean alone; 2: a straight line), with the
/// bias of each fitted parameter corrected.
pub fn integrated_time_fitted(x: &[f64], fitted: usize) -> Option<AutocorrelationTime> {
    let n = x.len();
    if n < 4 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let c0 = d.iter().map(|v| v * v).sum::<f64>() / n as f64;
    if c0 <= 0.0 || !c0.is_finite() {
        return Some(AutocorrelationTime {
            tau: 0.5,
            window: 0,
            mean,
            variance: c0.max(0.0),
            std_error: 0.0,
            converged: c0 == 0.0,
        });
    }
    let max_lag = n / 4;
    let mut tau = 0.5;
    let mut window = max_lag;
    let mut converged = false;
    for t in 1..=max_lag {
        let c: f64 = d[..n - t].iter().zip(&d[t..]).map(|(a, b)| a * b).sum();
        tau += c / (n as f64 * c0);
        if t as f64 >= WINDOW_C * tau {
            window = t;
            converged = true;
            break;
        }
    }
    // Noise can drive a short sum below 1/2 in an anticorrelated or tiny
    // series; the variance of a mean is never below that of independent
    // samples' by more than the estimate's noise, so clamp.
    let tau = (tau * (1.0 + fitted as f64 * (2 * window + 1) as f64 / n as f64)).max(0.5);
    Some(AutocorrelationTime {
        tau,
        window,
        mean,
        variance: c0,
        std_error: (2.0 * tau * c0 / n as f64).sqrt(),
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    use rand_pcg::Pcg64Mcg;

    fn ar1(n: usize, phi: f64, seed: u64) -> Vec<f64> {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let noise = Normal::new(0.0, 1.0).unwrap();
        let mut y = 0.0;
        (0..n)
            .map(|_| {
                y = phi * y + noise.sample(&mut rng);
                y
            })
            .collect()
    }

    #[test]
    fn ar1_integrated_time_matches_its_exact_value() {
        for phi in [0.0, 0.5, 0.9, 0.98] {
            let exact = (1.0 + phi) / (2.0 * (1.0 - phi));
            let taus: Vec<f64> = (0..20)
                .map(|s| integrated_time(&ar1(100_000, phi, s)).unwrap().tau)
                .collect();
            let mean = taus.iter().sum::<f64>() / taus.len() as f64;
            // the window truncates the tail by exp(-c) ~ 0.25%, noise ~1%
            assert!(
                (mean / exact - 1.0).abs() < 0.03,
                "phi {phi}: {mean} against {exact}"
            );
        }
    }

    #[test]
    fn its_error_of_the_mean_matches_the_scatter_of_means() {
        // 400 series of 4000 samples at tau = 19.5: the error it gives each
        // is on average the scatter of their means
        let phi = 0.95;
        let (mut means, mut errors) = (Vec::new(), Vec::new());
        for s in 0..400 {
            let a = integrated_time(&ar1(4000, phi, 1000 + s)).unwrap();
            assert!(a.converged);
            means.push(a.mean);
            errors.push(a.std_error);
        }
        let m = means.iter().sum::<f64>() / 400.0;
        let scatter = (means.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / 399.0).sqrt();
        let typical = errors.iter().sum::<f64>() / 400.0;
        assert!(
            (typical / scatter - 1.0).abs() < 0.12,
            "error {typical} against scatter {scatter}"
        );
    }

    #[test]
    fn a_series_shorter_than_its_correlation_is_flagged() {
        let a = integrated_time(&ar1(200, 0.999, 3)).unwrap();
        assert!(!a.converged, "{a:?}");
        let flat = integrated_time(&[2.0; 10]).unwrap();
        assert_eq!((flat.tau, flat.std_error, flat.mean), (0.5, 0.0, 2.0));
        assert!(integrated_time(&[1.0, 2.0, 3.0]).is_none());
    }
}
