//! What a run records along its course, for the measurements that need
//! more than window averages: the velocity distribution in consecutive
//! time windows (α through condensation), the crystalline fraction and the
//! density fluctuations at every instant (the state's history), and after
//! the transient the clusters' lifetime (autocorrelation of each disk's
//! crystalline label and of the density field) and their sizes and shapes.
//!
//! [`Timeline`] is an [`Observer`] of the run driver, called at
//! [`INSTANTS`] equally spaced instants from switch-on to `t_end`; its
//! [`TimelineRecord`] is plain data for the figures.

use serde::{Deserialize, Serialize};

use super::dynamics::Dynamics;
use super::run::{Observer, RunError, RunState, Schedule};
use crate::analysis::clusters::ClusterFinder;
use crate::analysis::correlation::{FieldAutocorrelation, LabelAutocorrelation};
use crate::analysis::structure::{CRYSTALLINE_Q6, HexaticOrder, NEIGHBOUR_CUTOFF};
use crate::physics::Params;

/// Instants of a run (at `k t_end / INSTANTS`, `k = 0..=INSTANTS`).
pub const INSTANTS: usize = 600;
/// Lags of the autocorrelations (up to a third of the run).
pub const LAGS: usize = INSTANTS / 3;
/// Consecutive windows of the velocity distribution.
pub const WINDOWS: usize = 20;
/// Bins of each window's distribution of `v_x / rms` over ±[`RANGE`].
pub const BINS: usize = 160;
/// Half-width of the windows' distributions, in rms `v_x` of the instant.
pub const RANGE: f64 = 8.0;
/// Side of the cells of the density field, in disk diameters.
pub const DENSITY_CELL_DIAMETERS: f64 = 8.0;
/// Clusters are measured at every this many instants after the transient.
pub const CLUSTER_EVERY: usize = 10;
/// Clusters smaller than this many disks are not counted.
pub const MIN_CLUSTER: usize = 10;

/// The velocity distribution of one time window.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VelocityWindow {
    /// Start and end of the window, s after switch-on.
    pub t: [f64; 2],
    /// Counts of `(v_x - ⟨v_x⟩)/rms` over the window's instants, each
    /// instant scaled by its own rms ([`BINS`] bins over ±[`RANGE`]).
    pub counts: Vec<u64>,
    /// Mean crystalline fraction over the window's instants.
    pub crystalline: f64,
}

/// The clusters at one instant: `(size, anisotropy, wraps)` of each.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterSample {
    /// Time, s after switch-on.
    pub t: f64,
    /// Each cluster of at least [`MIN_CLUSTER`] disks, largest first:
    /// size (disks), shape anisotropy (NaN as null when it wraps the box),
    /// whether it wraps the box (1) or not (0).
    pub clusters: Vec<(usize, Option<f64>, u8)>,
}

/// Everything a [`Timeline`] recorded.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TimelineRecord {
    /// Interval of the instants, s.
    pub dt: f64,
    /// Crystalline fraction at each instant (`q6 ≥ 0.7`).
    pub crystalline: Vec<f64>,
    /// Variance over mean of the disk counts of the density field's cells
    /// at each instant: about 0.3 for hard disks spread evenly at ν = 0.34
    /// (their compressibility), large where clusters and voids alternate.
    pub density_fluctuation: Vec<f64>,
    /// The velocity distribution in [`WINDOWS`] consecutive windows.
    pub windows: Vec<VelocityWindow>,
    /// Start of the autocorrelations and cluster samples, s (the run's
    /// transient).
    pub steady_from: f64,
    /// Autocorrelation of the crystalline label, lags `k dt`.
    pub label_acf: Vec<Option<f64>>,
    /// Mean crystalline fraction over the same instants.
    pub label_mean: f64,
    /// Autocorrelation of the density field, lags `k dt`.
    pub density_acf: Vec<Option<f64>>,
    /// Clusters every [`CLUSTER_EVERY`] instants after `steady_from`.
    pub clusters: Vec<ClusterSample>,
}

/// The observer: accumulates a [`TimelineRecord`].
#[derive(Debug)]
pub struct Timeline {
    record: TimelineRecord,
    t_end: f64,
    side: f64,
    sigma: f64,
    density_cells: usize,
    instant: usize,
    hexatic: HexaticOrder,
    finder: ClusterFinder,
    labels: LabelAutocorrelation,
    density: FieldAutocorrelation,
    positions: Vec<[f64; 2]>,
    field: Vec<f64>,
    crystalline: Vec<bool>,
    /// Σ crystalline fraction and instants of each window.
    window_crystalline: [(f64, usize); WINDOWS],
}

impl Timeline {
    /// The timeline of a run of `params`.
    pub fn new(params: &Params) -> Self {
        let geometry = params.geometry();
        let sigma = 2.0 * geometry.radius;
        let density_cells =
            ((geometry.side / (DENSITY_CELL_DIAMETERS * sigma)).floor() as usize).max(1);
        Timeline {
            record: TimelineRecord {
                dt: params.t_end / INSTANTS as f64,
                steady_from: params.transient_time(),
                ..TimelineRecord::default()
            },
            t_end: params.t_end,
            side: geometry.side,
            sigma,
            density_cells,
            instant: 0,
            hexatic: HexaticOrder::default(),
            finder: ClusterFinder::default(),
            labels: LabelAutocorrelation::new(params.n, LAGS),
            density: FieldAutocorrelation::new(density_cells * density_cells, LAGS),
            positions: Vec::new(),
            field: Vec::new(),
            crystalline: Vec::new(),
            window_crystalline: [(0.0, 0); WINDOWS],
        }
    }

    /// What it recorded.
    pub fn finish(mut self) -> TimelineRecord {
        let some = |v: Vec<f64>| v.into_iter().map(|x| x.is_finite().then_some(x)).collect();
        self.record.label_acf = some(self.labels.normalised());
        self.record.label_mean = self.labels.mean();
        self.record.density_acf = some(self.density.normalised());
        self.record
    }

    /// The window of instant `k` (the last instant closes the last window).
    fn window_of(&self, k: usize) -> usize {
        (k * WINDOWS / INSTANTS).min(WINDOWS - 1)
    }

    fn add_velocities<I: Iterator<Item = [f64; 2]>>(
        &mut self,
        window: usize,
        velocities: impl Fn() -> I,
    ) {
        let (mut n, mut s, mut s2) = (0.0, 0.0, 0.0);
        for v in velocities() {
            n += 1.0;
            s += v[0];
            s2 += v[0] * v[0];
        }
        let mean = s / n;
        let rms = (s2 / n - mean * mean).max(0.0).sqrt();
        while self.record.windows.len() <= window {
            let k = self.record.windows.len();
            let w = self.t_end / WINDOWS as f64;
            self.record.windows.push(VelocityWindow {
                t: [k as f64 * w, (k + 1) as f64 * w],
                counts: vec![0; BINS],
                crystalline: 0.0,
            });
        }
        if rms <= 0.0 {
            return;
        }
        let counts = &mut self.record.windows[window].counts;
        let width = 2.0 * RANGE / BINS as f64;
        for v in velocities() {
            let u = (v[0] - mean) / rms;
            if u.abs() < RANGE {
                counts[(((u + RANGE) / width) as usize).min(BINS - 1)] += 1;
            }
        }
    }

    fn density_field(&mut self) -> f64 {
        let m = self.density_cells;
        self.field.clear();
        self.field.resize(m * m, 0.0);
        let cell = self.side / m as f64;
        for p in &self.positions {
            let (i, j) = (
                ((p[0] / cell) as usize).min(m - 1),
                ((p[1] / cell) as usize).min(m - 1),
            );
            self.field[j * m + i] += 1.0;
        }
        let mean = self.positions.len() as f64 / (m * m) as f64;
        let var = self.field.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (m * m) as f64;
        var / mean
    }
}

impl<D: Dynamics> Observer<D> for Timeline {
    fn schedule(&self) -> Schedule {
        Schedule::Instants(self.record.dt)
    }

    fn observe(&mut self, run: &mut RunState<D>, _wall_s: f64) -> Result<(), RunError> {
        // A run that extends itself past the t_end it was planned for
        // (`Params::t_max`) goes on without its timeline: the record
        // covers the planned course.
        if self.instant > INSTANTS {
            return Ok(());
        }
        let k = self.instant;
        self.instant += 1;
        let t = run.time();
        run.sim.positions_into(&mut self.positions);
        let q6 = self.hexatic.compute(&self.positions, self.side, self.sigma);
        self.crystalline.clear();
        self.crystalline
            .extend(q6.iter().map(|&q| q >= CRYSTALLINE_Q6));
        let fraction =
            self.crystalline.iter().filter(|&&c| c).count() as f64 / q6.len().max(1) as f64;
        self.record.crystalline.push(fraction);
        let fluctuation = self.density_field();
        self.record.density_fluctuation.push(fluctuation);
        // The velocity windows (the instant t_end belongs to the last).
        let window = self.window_of(k);
        let sim = &run.sim;
        self.add_velocities(window, || sim.velocities());
        let (sum, count) = &mut self.window_crystalline[window];
        *sum += fraction;
        *count += 1;
        self.record.windows[window].crystalline = *sum / *count as f64;
        // After the transient: the lifetimes and the clusters.
        if t >= self.record.steady_from - 1e-9 * self.t_end {
            self.labels.add(self.crystalline.iter().copied());
            self.density.add(&self.field);
            let steady_k = self.labels.snapshots();
            if (steady_k - 1).is_multiple_of(CLUSTER_EVERY as u64) {
                let found = self.finder.find(
                    &self.positions,
                    &self.crystalline,
                    self.side,
                    NEIGHBOUR_CUTOFF * self.sigma,
                    MIN_CLUSTER,
                );
                self.record.clusters.push(ClusterSample {
                    t,
                    clusters: found
                        .iter()
                        .map(|c| {
                            (
                                c.size,
                                c.anisotropy.is_finite().then_some(c.anisotropy),
                                c.wraps as u8,
                            )
                        })
                        .collect(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Preset;

    /// Elastic hard disks in equilibrium at ν = 0.34: no crystal, density
    /// fluctuations at the compressibility of the hard-disk fluid, and in
    /// every window a Gaussian velocity distribution.
    #[test]
    fn an_elastic_gas_is_homogeneous_and_maxwellian_in_every_window() {
        let params = Params {
            t_end: 2.0,
            ..Preset::find("elastic").expect("preset").params()
        };
        let mut run = RunState::start(&params, &mut |_| {}).unwrap();
        let mut timeline = Timeline::new(&run.params);
        run.drive(&mut [&mut timeline], &mut |_| {}).unwrap();
        let r = timeline.finish();
        assert_eq!(r.crystalline.len(), INSTANTS + 1);
        assert_eq!(r.windows.len(), WINDOWS);
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        assert!(mean(&r.crystalline) < 0.01, "{}", mean(&r.crystalline));
        // S(0) = 1 / d(νZ)/dν with Henderson's Z = (1 + ν²/8)/(1 - ν)²:
        // 0.209 at ν = 0.34; cells of 8 diameters add a boundary term of
        // order σ/L.
        let nu: f64 = 0.34;
        let f = nu + nu.powi(3) / 8.0;
        let g = (1.0 - nu).powi(2);
        let s0 = g * g / ((1.0 + 3.0 * nu * nu / 8.0) * g + f * 2.0 * (1.0 - nu));
        let fluct = mean(&r.density_fluctuation[1..]);
        assert!(
            fluct > 0.9 * s0 && fluct < 1.4 * s0,
            "variance/mean {fluct} against S(0) = {s0}"
        );
        // Each window's distribution: the variance of v_x/rms is 1 by
        // construction; its kurtosis is the Gaussian 3.
        let width = 2.0 * RANGE / BINS as f64;
        for w in &r.windows {
            let total: u64 = w.counts.iter().sum();
            let moment = |p: i32| {
                w.counts
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| c as f64 * (-RANGE + (k as f64 + 0.5) * width).powi(p))
                    .sum::<f64>()
                    / total as f64
            };
            let kurtosis = moment(4) / moment(2).powi(2);
            assert!(
                (kurtosis - 3.0).abs() < 0.15,
                "window {:?}: {kurtosis}",
                w.t
            );
        }
        // Lags of the correlations reach a third of the run.
        assert_eq!(r.label_acf.len(), LAGS);
        assert_eq!(r.density_acf[0], Some(1.0));
    }
}
