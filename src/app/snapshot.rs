//! What the simulation thread publishes to the window: a copy of the gas
//! and of everything measured on it at one instant ([`Snapshot`]).

use crate::analysis::fit::StretchedExponential;
use crate::analysis::stationarity::Stationarity;
use crate::physics::settings::Settings;
use crate::physics::{GasState, Params};
use crate::picture::ColorMode;

/// Why the simulation is not running.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Running.
    Running,
    /// Paused by the user.
    Paused,
    /// Stopped by the physics or a crash, with the message; paused.
    Failed(String),
}

/// The distribution of `v_x / sqrt(<v_x²>)` over the steady-state window
/// since the last parameter change, as a run measures it
/// ([`LiveWindow`]), with its stretched-exponential fit.
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityDistribution {
    /// Bin centres (dimensionless: v_x over its rms).
    pub centers: Vec<f64>,
    /// Normalised density.
    pub density: Vec<f64>,
    /// Counts per bin (a bin of the run's histogram shared among the bins
    /// it overlaps).
    pub counts: Vec<f64>,
    /// Velocities in it (disks times sample instants).
    pub samples: u64,
    /// The window it covers: after the transient its stationarity test
    /// found, to the last sample, s.
    pub window: [f64; 2],
    /// Whether each instant's `v_x` is over that instant's own rms (a gas
    /// without a steady state, cooling) rather than over the window's.
    pub per_instant: bool,
    /// Fit of ln f by the declared method (`analysis::alpha_method`).
    pub fit: Option<StretchedExponential>,
}

/// What the window shows: a copy of the state at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Parameters in force.
    pub params: Params,
    /// The gas: box, disks, simulated time since switch-on (s).
    pub gas: GasState,
    /// Temperature.
    pub temperature: f64,
    /// Per-disk colour values for the colour mode asked for
    /// ([`picture::color_values`]; empty in the uniform mode).
    pub color_values: Vec<f64>,
    /// The colour mode `color_values` are for.
    pub color_mode: ColorMode,
    /// Collisions since switch-on.
    pub collisions: u64,
    /// Collisions the TC model made elastic since switch-on.
    pub tc_activations: u64,
    /// Collisions per wall-clock second, recently.
    pub collisions_per_s: f64,
    /// Simulated seconds per wall second, recently.
    pub real_time_factor: f64,
    /// `(t, T)` since the last reset (at most [`HISTORY`] points).
    pub history: Vec<[f64; 2]>,
    /// Crystalline fraction now ([`crystalline_fraction`]), when measured
    /// ([`SimCommand::SetClusterMeasure`]).
    pub crystalline_fraction: Option<f64>,
    /// `(t, crystalline fraction)` since the last reset, one point per
    /// snapshot while measured (at most [`HISTORY`] points).
    pub clusters: Vec<[f64; 2]>,
    /// `(t, T)` at the last parameter change: the start of the mean-field
    /// solution the window draws.
    pub change: [f64; 2],
    /// The stationarity test of the interval temperatures of the
    /// steady-state window since the last change (the run's, [`LiveWindow`]);
    /// `None` before it has enough samples (or without a steady state).
    pub steady: Option<Stationarity>,
    /// When the steady-state window since the last change opens: the run's
    /// transient after it, s.
    pub window_opens_at: f64,
    /// The velocity distribution since the last change.
    pub distribution: Option<VelocityDistribution>,
    /// Running, paused or failed.
    pub status: Status,
    /// What the engine itself holds now (the proof that a live change
    /// arrived): restitution, and the driving exponent and rate (none
    /// without driving).
    pub engine: EngineSettings,
    /// The last command refused, numbered (the number grows with each
    /// refusal, so the window shows each message once), and why.
    pub refusal: Option<(u64, String)>,
}

/// Settings read back from the engine.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct EngineSettings {
    /// Restitution r.
    pub restitution: f64,
    /// Driving exponent δ, if driven.
    pub delta: Option<f64>,
    /// Per-component kick standard deviation, if driven.
    pub kick_std: Option<f64>,
}

impl EngineSettings {
    /// What scripts see of `settings`.
    pub(super) fn of(settings: &Settings) -> Self {
        EngineSettings {
            restitution: settings.restitution,
            delta: settings.driving.map(|d| d.delta),
            kick_std: settings.driving.map(|d| d.kick_std),
        }
    }
}

/// Most points of the temperature history kept (older ones thinned).
pub const HISTORY: usize = 4000;
