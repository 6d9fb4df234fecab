//! Goodness of fit: the one-sample Kolmogorov–Smirnov test against a known
//! distribution, and the normal distribution function it is used with (no
//! maintained crate offers the one-sample test with Stephens' correction).

/// Distribution function of the normal law with mean `mu` and standard deviation `sd`.
/// `Φ(x) = erfc(-(x - μ) / (σ √2)) / 2`, with the complementary error
/// function of `libm` (the port of FreeBSD's msun, accurate to an ulp).
pub fn normal_cdf(x: f64, mu: f64, sd: f64) -> f64 {
    0.5 * libm::erfc(-(x - mu) / (sd * std::f64::consts::SQRT_2))
}

/// Result of a Kolmogorov–Smirnov test.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct KsTest {
    /// Largest distance `D` between the empirical and the model distribution function.
    pub statistic: f64,
    /// Probability of a distance at least `D` if the samples follow the model.
    pub p_value: f64,
    /// Number of samples.
    pub samples: usize,
}

/// One-sample KS test of `samples` (sorted in place) against the
/// distribution function `cdf`. The p-value uses the asymptotic Kolmogorov
/// distribution with Stephens' small-sample correction
/// `λ = (√n + 0.12 + 0.11/√n) D`.
pub fn ks_test(samples: &mut [f64], cdf: impl Fn(f64) -> f64) -> KsTest {
    samples.sort_by(f64::total_cmp);
    let n = samples.len();
    let nf = n as f64;
    let mut d: f64 = 0.0;
    for (k, &x) in samples.iter().enumerate() {
        let f = cdf(x);
        d = d.max(f - k as f64 / nf).max((k + 1) as f64 / nf - f);
    }
    let sn = nf.sqrt();
    KsTest {
        statistic: d,
        p_value: kolmogorov_tail((sn + 0.12 + 0.11 / sn) * d),
        samples: n,
    }
}

/// `Q(λ) = 2 Σ_{k≥1} (-1)^{k-1} exp(-2 k² λ²)`, the tail of the Kolmogorov distribution.
pub fn kolmogorov_tail(lambda: f64) -> f64 {
    if lambda < 0.2 {
        return 1.0;
    }
    let mut sum = 0.0;
    for k in 1..=100 {
        let kf = k as f64;
        let term = (-2.0 * kf * kf * lambda * lambda).exp();
        sum += if k % 2 == 1 { term } else { -term };
        if term < 1e-16 {
            break;
        }
    }
    (2.0 * sum).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn normal_cdf_reference_values() {
        // Φ(0) = 1/2, Φ(1) = 0.841344746068543, Φ(-2) = 0.0227501319481792
        // (Abramowitz and Stegun, Table 26.1)
        assert_eq!(normal_cdf(3.0, 3.0, 2.0), 0.5);
        assert!((normal_cdf(1.0, 0.0, 1.0) / 0.841_344_746_068_543 - 1.0).abs() < 1e-14);
        assert!((normal_cdf(-2.0, 0.0, 1.0) / 0.022_750_131_948_179_2 - 1.0).abs() < 1e-13);
    }

    #[test]
    fn kolmogorov_critical_value() {
        // the 5% critical value of sqrt(n) D is 1.3581
        assert!((kolmogorov_tail(1.3581) - 0.05).abs() < 1e-4);
    }

    #[test]
    fn ks_accepts_the_true_law_and_rejects_a_wrong_width() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(2);
        let mut x: Vec<f64> = (0..20_000)
            .map(|_| StandardNormal.sample(&mut rng))
            .collect();
        let good = ks_test(&mut x, |v| normal_cdf(v, 0.0, 1.0));
        assert!(good.p_value > 0.001, "{good:?}");
        // a 10% wrong width moves D to ~0.022, 3 sigma of the null law at n = 20000
        let bad = ks_test(&mut x, |v| normal_cdf(v, 0.0, 1.1));
        assert!(bad.p_value < 1e-6, "{bad:?}");
    }
}
