//! The fit of the velocity distribution's exponent α (the paper's
//! `f(v_x) = f_0 exp(−B |v_x|^α)`): a method is a weighting, a range of
//! `|v_x|/rms`, a bin width and a least count per bin, and [`DECLARED`] is
//! the one every α of this program is measured with (the figures, the
//! window). It was chosen by the study in `figures::alpha_method`, on
//! samples of known α, before any run of the gas was looked at.

use serde::Serialize;

use super::fit::{StretchedExponential, Weighting, fit_stretched_exponential};

/// Width of the bins of the layout a method fits, in rms of `v_x`: 0.1
/// (the figures' pooled distribution and the window's histogram: 160 bins
/// over ±8 rms).
pub const LAYOUT_BIN: f64 = 0.1;

/// Half width of the layout, rms of `v_x`: bins cover ±8 rms.
pub const LAYOUT_RANGE: f64 = 8.0;
/// Bins of the layout ([`LAYOUT_BIN`] wide over ±[`LAYOUT_RANGE`]).
pub const LAYOUT_BINS: usize = 160;

/// Centres of the layout's bins, rms.
pub fn layout_centers() -> Vec<f64> {
    (0..LAYOUT_BINS)
        .map(|k| -LAYOUT_RANGE + (k as f64 + 0.5) * LAYOUT_BIN)
        .collect()
}

/// Adds a histogram of `v_x` (bins `width` wide from `lo`, m/s) to the
/// layout's `counts`, in units of its rms `sd` (m/s): each bin's count is
/// shared among the layout bins it overlaps, in proportion to the overlap.
pub fn add_to_layout(counts: &mut [f64], lo: f64, width: f64, hist: &[u64], sd: f64) {
    assert_eq!(
        counts.len(),
        LAYOUT_BINS,
        "the layout has {LAYOUT_BINS} bins"
    );
    for (k, &c) in hist.iter().enumerate() {
        if c == 0 {
            continue;
        }
        let a = (lo + k as f64 * width) / sd;
        let b = a + width / sd;
        let first = (((a + LAYOUT_RANGE) / LAYOUT_BIN).floor().max(0.0)) as usize;
        let last = ((((b + LAYOUT_RANGE) / LAYOUT_BIN).ceil()) as usize).min(LAYOUT_BINS);
        for (j, slot) in counts.iter_mut().enumerate().take(last).skip(first) {
            let lo = -LAYOUT_RANGE + j as f64 * LAYOUT_BIN;
            let overlap = (b.min(lo + LAYOUT_BIN) - a.max(lo)).max(0.0);
            *slot += c as f64 * overlap / (b - a);
        }
    }
}

/// A fit of α: weighting, range, bin width and least count.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Method {
    /// How bins are weighed.
    #[serde(serialize_with = "weighting_name")]
    pub weighting: Weighting,
    /// Bins with `|v_x|/rms` up to this are fitted.
    pub v_max: f64,
    /// Bins of the layout ([`LAYOUT_BIN`] rms wide) merged into one.
    pub merge: usize,
    /// Bins with fewer counts are left out.
    pub min_count: u64,
}

fn weighting_name<S: serde::Serializer>(w: &Weighting, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match w {
        Weighting::Unweighted => "unweighted",
        Weighting::Counts => "count-weighted",
    })
}

/// The method every α is measured with: chosen by the study on samples of
/// known α (the candidate of least worst-case error), not by agreement
/// with the paper.
pub const DECLARED: Method = Method {
    weighting: Weighting::Counts,
    v_max: 8.0,
    merge: 1,
    min_count: 10,
};

impl Method {
    /// Width of its bins, in rms.
    pub fn bin_width(&self) -> f64 {
        self.merge as f64 * LAYOUT_BIN
    }

    /// A short readable name.
    pub fn label(&self) -> String {
        format!(
            "{}, |v| ≤ {} rms, bins {:.1} rms, ≥ {} counts",
            match self.weighting {
                Weighting::Unweighted => "unweighted",
                Weighting::Counts => "count-weighted",
            },
            self.v_max,
            self.bin_width(),
            self.min_count
        )
    }

    /// The fit of a distribution binned in the layout: `counts` in bins of
    /// [`LAYOUT_BIN`] rms centred at `centers` (rms units).
    pub fn fit_layout(&self, centers: &[f64], counts: &[f64]) -> Option<StretchedExponential> {
        let m = self.merge.max(1);
        let total: f64 = counts.iter().sum();
        let width = self.bin_width();
        let mut merged_centers = Vec::new();
        let mut density = Vec::new();
        let mut merged_counts = Vec::new();
        for (c, v) in counts.chunks(m).zip(centers.chunks(m)) {
            let center = v.iter().sum::<f64>() / v.len() as f64;
            let count: f64 = c.iter().sum();
            let inside = center.abs() + 0.5 * width <= self.v_max + 1e-9;
            merged_centers.push(center);
            density.push(count / (total * width).max(1e-300));
            merged_counts.push(if inside { count.round() as u64 } else { 0 });
        }
        fit_stretched_exponential(
            &merged_centers,
            &density,
            &merged_counts,
            0.0,
            self.min_count,
            self.weighting,
        )
    }
}
