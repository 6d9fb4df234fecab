//! The paper's measurements, headless: each figure is one file implementing
//! [`Figure`] (its points from a budget; its finished runs reduced to data,
//! fits and a chart); [`plan`] turns figures into independent runs,
//! [`ensemble`] runs them in parallel and resumably, [`output`] writes each
//! figure's CSV, JSON and PNG.

pub mod alpha_method;
pub mod alpha_r02;
pub mod alpha_range;
pub mod alpha_window;
pub mod cluster_lifetime;
pub mod cluster_shape;
pub mod distribution;
pub mod ensemble;
pub mod fig2;
pub mod fig3;
pub mod fig3_inset;
pub mod nu_scaling;
pub mod output;
pub mod plan;
pub mod plot;
pub mod relaxation;
pub mod runaway;
pub mod states;
pub mod tradeoff_chart;
pub mod v_floor;

use ensemble::RunRecord;
use plan::{Budget, Point};
use plot::Panel;

/// One of the paper's measurements.
pub trait Figure: Sync {
    /// Its name: the file stem of its outputs and the value of `--only`.
    fn name(&self) -> &'static str;
    /// Its points, each with the runs `budget` gives it.
    fn points(&self, budget: Budget) -> Vec<Point>;
    /// Its data, fits and chart from each point's finished runs.
    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String>;
}

/// A figure reduced from its runs.
pub struct Reduced {
    /// The data with errors, as CSV text (header first).
    pub csv: String,
    /// Parameters and fitted values.
    pub json: serde_json::Value,
    /// The chart's panels (one, or several side by side in rows of two).
    pub panels: Vec<Panel>,
}

/// Points grouped into curves by a key (δ, N, ...), keys in the order
/// they first appear.
pub struct Curves<K, P>(pub Vec<(K, Vec<P>)>);

impl<K: PartialEq, P> Curves<K, P> {
    /// No curves yet.
    pub fn new() -> Self {
        Curves(Vec::new())
    }

    /// Adds `point` to the curve of `key`.
    pub fn push(&mut self, key: K, point: P) {
        match self.0.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(point),
            None => self.0.push((key, vec![point])),
        }
    }
}

impl<K: PartialEq, P> Default for Curves<K, P> {
    fn default() -> Self {
        Self::new()
    }
}

/// The figures, in the order they are made.
pub const FIGURES: [&dyn Figure; 13] = [
    &fig2::Fig2,
    &fig3::Fig3,
    &fig3_inset::Fig3Inset,
    &alpha_r02::AlphaR02,
    &relaxation::Relaxation,
    &nu_scaling::NuScaling,
    &alpha_window::AlphaWindow,
    &alpha_range::AlphaRange,
    &cluster_lifetime::ClusterLifetime,
    &cluster_shape::ClusterShape,
    &states::States,
    &runaway::Runaway,
    &v_floor::VFloor,
];

/// The figure called `name`.
pub fn find(name: &str) -> Option<&'static dyn Figure> {
    FIGURES.iter().copied().find(|f| f.name() == name)
}

/// The names of all figures, in order.
pub fn names() -> Vec<&'static str> {
    FIGURES.iter().map(|f| f.name()).collect()
}
