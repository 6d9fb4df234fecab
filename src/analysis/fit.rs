//! The paper's fit of the velocity distribution (Fig. 3):
//! `f_α(v) = f_0 exp(-B |v - <v>|^α)`, three parameters `f_0, B, α`, with
//! `<v>` the sample mean.
//!
//! The fit is a least-squares fit of `ln f` over the bins with enough
//! counts. For a fixed α the model is linear in `(ln f_0, B)`, solved
//! exactly; α is then found by a grid and golden-section search. Two
//! weightings (they move α by about 0.2 on the same data, see the figures
//! issue): [`Weighting::Unweighted`] gives every bin the same say, so the
//! tails count; [`Weighting::Counts`] weighs each bin by its count (the
//! inverse variance of `ln f` under counting statistics), so the
//! near-Gaussian core rules.

/// The range searched for α: a fit that ends at either end found no
/// stretched exponential that fits.
pub const ALPHA_SEARCH: (f64, f64) = (0.2, 5.0);

/// Whether a fitted α lies at an end of [`ALPHA_SEARCH`] (within 10⁻⁶):
/// the fit found no α inside the range, and its value is no measurement.
pub fn at_search_bound(alpha: f64) -> bool {
    let (lo, hi) = ALPHA_SEARCH;
    alpha <= lo + 1e-6 || alpha >= hi - 1e-6
}

/// How bins are weighed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weighting {
    /// Every bin alike.
    Unweighted,
    /// Bin weight = its count.
    Counts,
}

/// A fitted stretched exponential.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StretchedExponential {
    /// Prefactor `f_0`.
    pub f0: f64,
    /// Scale `B`.
    pub b: f64,
    /// Exponent α.
    pub alpha: f64,
    /// Centre `<v>`.
    pub center: f64,
    /// Bins used.
    pub bins: usize,
    /// Weighted sum of squared residuals of `ln f`.
    pub residual: f64,
}

impl StretchedExponential {
    /// `f_α(v)`.
    pub fn at(&self, v: f64) -> f64 {
        self.f0 * (-self.b * (v - self.center).abs().powf(self.alpha)).exp()
    }
}

/// A weighted least-squares straight line `y = intercept + slope x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Value at `x = 0`.
    pub intercept: f64,
    /// Slope.
    pub slope: f64,
    /// Weighted sum of squared residuals `Σ w (y − line)²`.
    pub residual: f64,
    /// Variance of the slope for weights that are inverse variances,
    /// `Σw / (Σw Σwx² − (Σwx)²)`.
    pub slope_variance: f64,
}

/// The weighted least-squares line through `(x, y, w)` points, or `None`
/// where their `x` do not determine one. Takes the points twice (sums,
/// then residuals), so an iterator that maps them costs no allocation.
pub fn weighted_line<I>(points: I) -> Option<Line>
where
    I: Iterator<Item = (f64, f64, f64)> + Clone,
{
    let (mut sw, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, y, w) in points.clone() {
        sw += w;
        sx += w * x;
        sy += w * y;
        sxx += w * x * x;
        sxy += w * x * y;
    }
    let det = sw * sxx - sx * sx;
    if det.abs() < 1e-300 || sw <= 0.0 {
        return None;
    }
    let slope = (sw * sxy - sx * sy) / det;
    let intercept = (sy - slope * sx) / sw;
    let residual = points
        .map(|(x, y, w)| w * (y - (intercept + slope * x)).powi(2))
        .sum();
    Some(Line {
        intercept,
        slope,
        residual,
        slope_variance: sw / det,
    })
}

/// For fixed α: the best `(ln f0, B)` and the residual of the model
/// `ln f = ln f0 − B x`, `x = |v − c|^α`.
fn linear_fit(points: &[(f64, f64, f64)], alpha: f64) -> (f64, f64, f64) {
    match weighted_line(points.iter().map(|&(d, y, w)| (d.powf(alpha), y, w))) {
        Some(line) => (line.intercept, -line.slope, line.residual),
        None => (f64::NAN, f64::NAN, f64::INFINITY),
    }
}

/// Fits the histogram given as bin centres `v`, densities `f` and counts
/// `counts`, around `center`, using bins with at least `min_count` counts.
/// `None` if fewer than four bins qualify.
pub fn fit_stretched_exponential(
    v: &[f64],
    f: &[f64],
    counts: &[u64],
    center: f64,
    min_count: u64,
    weighting: Weighting,
) -> Option<StretchedExponential> {
    let points: Vec<(f64, f64, f64)> = v
        .iter()
        .zip(f)
        .zip(counts)
        .filter(|&((_, &fi), &c)| c >= min_count.max(1) && fi > 0.0)
        .map(|((&vi, &fi), &c)| {
            let w = match weighting {
                Weighting::Unweighted => 1.0,
                Weighting::Counts => c as f64,
            };
            ((vi - center).abs(), fi.ln(), w)
        })
        .collect();
    if points.len() < 4 {
        return None;
    }
    let cost = |a: f64| linear_fit(&points, a).2;
    let (lo, hi) = ALPHA_SEARCH;
    let grid = 60;
    let mut best = (lo, f64::INFINITY);
    for k in 0..=grid {
        let a = lo * (hi / lo).powf(k as f64 / grid as f64);
        let c = cost(a);
        if c < best.1 {
            best = (a, c);
        }
    }
    let step = (hi / lo).powf(1.0 / grid as f64);
    let (mut a, mut b) = ((best.0 / step).max(lo), (best.0 * step).min(hi));
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let m1 = b - golden * (b - a);
        let m2 = a + golden * (b - a);
        if cost(m1) < cost(m2) {
            b = m2;
        } else {
            a = m1;
        }
    }
    let alpha = 0.5 * (a + b);
    let (c0, b_fit, residual) = linear_fit(&points, alpha);
    Some(StretchedExponential {
        f0: c0.exp(),
        b: b_fit,
        alpha,
        center,
        bins: points.len(),
        residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(alpha: f64, b: f64) -> (Vec<f64>, Vec<f64>, Vec<u64>) {
        let v: Vec<f64> = (0..81).map(|k| -4.0 + 0.1 * k as f64).collect();
        let f: Vec<f64> = v
            .iter()
            .map(|&x| 0.7 * (-b * x.abs().powf(alpha)).exp())
            .collect();
        let c: Vec<u64> = f.iter().map(|&y| (y * 1e6) as u64).collect();
        (v, f, c)
    }

    #[test]
    fn recovers_exact_stretched_exponentials() {
        for (alpha, b) in [(2.0, 0.5), (1.0, 1.3), (1.5, 0.8), (0.7, 2.0)] {
            let (v, f, c) = sample(alpha, b);
            for w in [Weighting::Unweighted, Weighting::Counts] {
                let fit = fit_stretched_exponential(&v, &f, &c, 0.0, 1, w).unwrap();
                assert!((fit.alpha - alpha).abs() < 1e-6, "{alpha}: {fit:?}");
                assert!((fit.b - b).abs() < 1e-5, "{b}: {fit:?}");
                assert!((fit.f0 - 0.7).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn too_few_bins_give_no_fit() {
        let fit = fit_stretched_exponential(
            &[0.0, 1.0],
            &[1.0, 0.5],
            &[10, 10],
            0.0,
            1,
            Weighting::Unweighted,
        );
        assert!(fit.is_none());
    }
}
