//! Fixed-bin histogram and exact sample moments of one velocity component.

use serde::Serialize;

/// Histogram of a real variable over `[lo, hi)` in equal bins, counting the
/// samples that fall outside.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct Histogram {
    lo: f64,
    hi: f64,
    /// `(hi - lo) / bins`.
    width: f64,
    /// `bins / (hi - lo)`, by which a sample's offset is multiplied (a
    /// division per sample was most of the time a sample of 10⁶ disks
    /// took); 0 until the first sample after deserialising.
    #[serde(skip)]
    per_unit: f64,
    counts: Vec<u64>,
    below: u64,
    above: u64,
}

/// Equal when the range and every count are (whatever is cached).
impl PartialEq for Histogram {
    fn eq(&self, o: &Self) -> bool {
        (
            self.lo,
            self.hi,
            self.width,
            &self.counts,
            self.below,
            self.above,
        ) == (o.lo, o.hi, o.width, &o.counts, o.below, o.above)
    }
}

impl Histogram {
    /// `bins` equal bins over `[lo, hi)`.
    pub fn new(lo: f64, hi: f64, bins: usize) -> Self {
        assert!(hi > lo && bins > 0);
        Histogram {
            lo,
            hi,
            width: (hi - lo) / bins as f64,
            per_unit: Self::per_unit_of(lo, hi, bins),
            counts: vec![0; bins],
            below: 0,
            above: 0,
        }
    }

    fn per_unit_of(lo: f64, hi: f64, bins: usize) -> f64 {
        bins as f64 / (hi - lo)
    }

    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, x: f64) {
        if x < self.lo {
            self.below += 1;
        } else if x >= self.hi {
            self.above += 1;
        } else {
            if self.per_unit == 0.0 {
                self.per_unit = Self::per_unit_of(self.lo, self.hi, self.counts.len());
            }
            let last = self.counts.len() - 1;
            let k = ((x - self.lo) * self.per_unit) as usize;
            self.counts[k.min(last)] += 1;
        }
    }

    /// Bin width.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Counts per bin.
    pub fn counts(&self) -> &[u64] {
        &self.counts
    }

    /// Samples below `lo` and at or above `hi`.
    pub fn outside(&self) -> (u64, u64) {
        (self.below, self.above)
    }

    /// All samples, inside and outside.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.below + self.above
    }

    /// Lower and upper edge of bin `k`.
    pub fn edges(&self, k: usize) -> (f64, f64) {
        let w = self.width();
        (self.lo + k as f64 * w, self.lo + (k + 1) as f64 * w)
    }

    /// Probability density per bin, normalised over all samples (so the
    /// density integrates to the fraction inside the range).
    pub fn density(&self) -> Vec<f64> {
        let norm = self.total().max(1) as f64 * self.width();
        self.counts.iter().map(|&c| c as f64 / norm).collect()
    }
}

/// Running sums for the exact mean, variance and kurtosis of a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Moments {
    n: u64,
    s1: f64,
    s2: f64,
    s3: f64,
    s4: f64,
}

/// Summary of a sample's moments.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MomentSummary {
    /// Number of samples.
    pub count: u64,
    /// Mean.
    pub mean: f64,
    /// Variance (about the mean, divided by n).
    pub variance: f64,
    /// Kurtosis `<(x - <x>)⁴> / <(x - <x>)²>²` (3 for a Gaussian).
    pub kurtosis: f64,
}

impl Moments {
    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, x: f64) {
        let x2 = x * x;
        self.n += 1;
        self.s1 += x;
        self.s2 += x2;
        self.s3 += x2 * x;
        self.s4 += x2 * x2;
    }

    /// Mean, variance and kurtosis, or `None` without samples.
    pub fn summary(&self) -> Option<MomentSummary> {
        if self.n == 0 {
            return None;
        }
        let n = self.n as f64;
        let m = self.s1 / n;
        let (e2, e3, e4) = (self.s2 / n, self.s3 / n, self.s4 / n);
        let var = e2 - m * m;
        let c4 = e4 - 4.0 * m * e3 + 6.0 * m * m * e2 - 3.0 * m.powi(4);
        Some(MomentSummary {
            count: self.n,
            mean: m,
            variance: var,
            kurtosis: if var > 0.0 {
                c4 / (var * var)
            } else {
                f64::NAN
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_counts_and_normalises() {
        let mut h = Histogram::new(-1.0, 1.0, 4);
        for x in [-2.0, -0.75, -0.25, 0.25, 0.3, 0.99, 1.0] {
            h.add(x);
        }
        assert_eq!(h.counts(), &[1, 1, 2, 1]);
        assert_eq!(h.outside(), (1, 1));
        let inside: f64 = h.density().iter().sum::<f64>() * h.width();
        assert!((inside - 5.0 / 7.0).abs() < 1e-15);
    }

    #[test]
    fn kurtosis_of_uniform_is_nine_fifths() {
        let mut m = Moments::default();
        let n = 100_000;
        for k in 0..n {
            m.add((k as f64 + 0.5) / n as f64);
        }
        let s = m.summary().unwrap();
        assert!((s.kurtosis - 1.8).abs() < 1e-6);
        assert!((s.variance - 1.0 / 12.0).abs() < 1e-8);
    }
}
