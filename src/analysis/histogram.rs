//! Fixed-bin histogram and exact sample moments of one velocity component,
//! and both kept in segments of consecutive sample groups
//! ([`SegmentedHistogram`]) so that a leading part found later to be
//! transient can be left out.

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

    /// Adds the counts of `other`, a histogram of the same bins.
    pub fn merge(&mut self, other: &Histogram) {
        assert!(
            (self.lo, self.hi, self.counts.len()) == (other.lo, other.hi, other.counts.len()),
            "histograms of different bins"
        );
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a += b;
        }
        self.below += other.below;
        self.above += other.above;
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

    /// Adds the samples of `other`.
    pub fn merge(&mut self, other: &Moments) {
        self.n += other.n;
        self.s1 += other.s1;
        self.s2 += other.s2;
        self.s3 += other.s3;
        self.s4 += other.s4;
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

/// Segments a [`SegmentedHistogram`] keeps at most (even).
pub const SEGMENTS: usize = 32;

/// A histogram and the moments of a sequence of sample groups (a group:
/// the values of one instant), kept in at most [`SEGMENTS`] segments of
/// consecutive groups. When the segments are all full, neighbours merge
/// pairwise and each holds twice as many groups, so the memory stays fixed
/// however long the sequence. [`SegmentedHistogram::since`] sums the
/// segments from a group on: a transient found at the end is left out to
/// within one segment (at most `2 / SEGMENTS` of the groups).
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct SegmentedHistogram {
    lo: f64,
    hi: f64,
    bins: usize,
    groups_per_segment: usize,
    groups: usize,
    segments: Vec<(Histogram, Moments)>,
}

impl SegmentedHistogram {
    /// No groups yet; `bins` equal bins over `[lo, hi)`.
    pub fn new(lo: f64, hi: f64, bins: usize) -> Self {
        SegmentedHistogram {
            lo,
            hi,
            bins,
            groups_per_segment: 1,
            groups: 0,
            segments: Vec::new(),
        }
    }

    /// Checks a histogram read from a file (a checkpoint): a finite range
    /// `lo < hi`, bins between 1 and 10⁶, at most [`SEGMENTS`] segments,
    /// each over the same range and bins.
    pub fn check(&self) -> Result<(), String> {
        let range = self.lo.is_finite() && self.hi.is_finite() && self.lo < self.hi;
        if !range || !(1..=1_000_000).contains(&self.bins) || self.groups_per_segment == 0 {
            return Err(format!(
                "the velocity histogram over [{}, {}) m/s in {} bins is not one a run makes",
                self.lo, self.hi, self.bins
            ));
        }
        // one segment per `groups_per_segment` groups begun, the last one
        // open (`start_group` adds to it)
        let segments = self.groups.div_ceil(self.groups_per_segment);
        if !self.groups_per_segment.is_power_of_two() || self.segments.len() != segments {
            return Err(format!(
                "the velocity histogram holds {} segments for {} groups of {} (expected {segments})",
                self.segments.len(),
                self.groups,
                self.groups_per_segment
            ));
        }
        if self.segments.len() > SEGMENTS {
            return Err(format!(
                "the velocity histogram has {} segments, at most {SEGMENTS}",
                self.segments.len()
            ));
        }
        for (h, _) in &self.segments {
            let (lo, _) = h.edges(0);
            if h.counts.len() != self.bins
                || lo != self.lo
                || h.hi != self.hi
                || !h.per_unit.is_finite()
            {
                return Err("a segment of the velocity histogram has another range or bins".into());
            }
        }
        Ok(())
    }

    /// Begins the next group: the histogram and moments its samples go to.
    pub fn start_group(&mut self) -> (&mut Histogram, &mut Moments) {
        if self.groups.is_multiple_of(self.groups_per_segment) {
            if self.segments.len() == SEGMENTS {
                let old = std::mem::take(&mut self.segments);
                for pair in old.chunks(2) {
                    let (mut h, mut m) = pair[0].clone();
                    if let Some((h2, m2)) = pair.get(1) {
                        h.merge(h2);
                        m.merge(m2);
                    }
                    self.segments.push((h, m));
                }
                self.groups_per_segment *= 2;
            }
            self.segments.push((
                Histogram::new(self.lo, self.hi, self.bins),
                Moments::default(),
            ));
        }
        self.groups += 1;
        let (h, m) = self.segments.last_mut().expect("a segment");
        (h, m)
    }

    /// Groups added so far.
    pub fn groups(&self) -> usize {
        self.groups
    }

    /// The histogram and moments of the groups from the first segment
    /// boundary at or after group `first` on, and that boundary; `None`
    /// when no segment starts there.
    pub fn since(&self, first: usize) -> Option<(Histogram, Moments, usize)> {
        let j0 = first.div_ceil(self.groups_per_segment);
        let mut rest = self.segments.iter().skip(j0);
        let (mut h, mut m) = rest.next()?.clone();
        for (h2, m2) in rest {
            h.merge(h2);
            m.merge(m2);
        }
        Some((h, m, j0 * self.groups_per_segment))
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
    fn segments_leave_out_a_leading_part_and_keep_the_rest_whole() {
        // 1000 groups of 3 samples: group g holds g, g + 0.25, g + 0.5
        let mut s = SegmentedHistogram::new(0.0, 1000.0, 1000);
        for g in 0..1000 {
            let (h, m) = s.start_group();
            for d in [0.0, 0.25, 0.5] {
                h.add(g as f64 + d);
                m.add(g as f64 + d);
            }
        }
        assert_eq!(s.groups(), 1000);
        assert!(s.segments.len() <= SEGMENTS);
        let (all, moments, from) = s.since(0).unwrap();
        assert_eq!((all.total(), from), (3000, 0));
        assert_eq!(moments.summary().unwrap().count, 3000);
        // from group 300: the first boundary at or after it, every group
        // from there on counted, none before
        let (h, m, from) = s.since(300).unwrap();
        assert!((300..300 + 2 * 1000 / SEGMENTS).contains(&from), "{from}");
        assert_eq!(h.total(), 3 * (1000 - from) as u64);
        assert_eq!(h.counts()[from - 1], 0);
        assert_eq!(h.counts()[from], 3);
        let mean = (from as f64 + 999.0) / 2.0 + 0.25;
        assert!((m.summary().unwrap().mean - mean).abs() < 1e-9);
        assert!(s.since(1000).is_none());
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
