//! What a window session is asked to do ([`WindowOptions`]) and what it
//! reports to scripts when it closes ([`WindowReport`], one
//! [`SideReport`] per gas), or why it could not run ([`WindowError`]).

use std::path::PathBuf;

use super::recorder::Recording;
use crate::physics::Params;
use crate::physics::live::LiveField;
use crate::picture::ColorMode;

/// How the window is started.
#[derive(Clone, Debug)]
pub struct WindowOptions {
    /// Parameters of the first run.
    pub params: Params,
    /// Preset they came from.
    pub preset: Option<String>,
    /// Stop after this many frames.
    pub frames: Option<u64>,
    /// Stop at the first frame showing this simulated time on every side, s.
    pub until: Option<f64>,
    /// Save what the window shows as this PNG before stopping.
    pub screenshot: Option<PathBuf>,
    /// Live changes applied at the third frame, as the sliders would.
    pub live: Vec<(LiveField, f64)>,
    /// Large interface.
    pub large: bool,
    /// Projector colours.
    pub projector: bool,
    /// Start in fullscreen.
    pub fullscreen: bool,
    /// First colour mode.
    pub color_mode: ColorMode,
    /// A second gas beside the first (the compare view), with its preset.
    pub compare: Option<(Params, Option<String>)>,
    /// Record the gas view as an animated GIF into this file.
    pub record: Option<PathBuf>,
    /// Frames per second of wall time recorded.
    pub record_fps: f64,
    /// Simulated seconds per wall second (one of the speed choices);
    /// `None`: as fast as possible.
    pub speed: Option<f64>,
    /// Temperature plot on a log axis.
    pub log_temperature: bool,
}

/// What a window session showed of one side, for scripts.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SideReport {
    /// `left` or `right`.
    pub side: String,
    /// Preset the side started from.
    pub preset: Option<String>,
    /// Restitution r, driving exponent δ and number of disks N in force.
    pub r: f64,
    /// Driving exponent δ.
    pub delta: f64,
    /// Number of disks N.
    pub n: usize,
    /// Last snapshot's simulated time, s.
    pub time: f64,
    /// Last snapshot's temperature.
    pub temperature: f64,
    /// Last snapshot's crystalline fraction (the cluster measure), when measured.
    pub crystalline_fraction: Option<f64>,
    /// Collisions per wall second, recently.
    pub collisions_per_s: f64,
    /// Simulated seconds per wall second, recently.
    pub real_time_factor: f64,
    /// The α of the last snapshot's velocity distribution (the declared
    /// fit over the steady-state window since the last change, as `run`
    /// measures it), when there is one.
    pub alpha: Option<f64>,
    /// The window that distribution covers, s.
    pub distribution_window_s: Option<[f64; 2]>,
    /// Whether the window's temperature passed its stationarity test.
    pub steady: Option<bool>,
    /// When the steady-state window since the last change opened (the
    /// run's transient after it), s.
    pub window_opens_at_s: Option<f64>,
    /// Settings the engine held at the end.
    pub engine: Option<super::simulation_thread::EngineSettings>,
    /// Failure message of the simulation, if it stopped.
    pub failure: Option<String>,
}

/// What a window session did, for scripts.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WindowReport {
    /// Frames drawn.
    pub frames: u64,
    /// Wall-clock seconds the window was open.
    pub wall_s: f64,
    /// Frames per second over the session (after the first frame).
    pub fps: f64,
    /// Adapter used.
    pub adapter: String,
    /// Screenshot written.
    pub screenshot: Option<PathBuf>,
    /// Last snapshot's simulated time, s.
    pub time: f64,
    /// Last snapshot's temperature.
    pub temperature: f64,
    /// Simulated seconds per wall second, recently.
    pub real_time_factor: f64,
    /// Collisions per wall second, recently.
    pub collisions_per_s: f64,
    /// Settings the engine held at the end.
    pub engine: Option<super::simulation_thread::EngineSettings>,
    /// Failure message of the simulation, if it stopped.
    pub failure: Option<String>,
    /// Every side shown (one, or two in the compare view); the fields
    /// above are the first side's.
    pub sides: Vec<SideReport>,
    /// The recording written, if any.
    pub recording: Option<Recording>,
}

/// Why the window could not be used.
#[derive(Debug, thiserror::Error)]
pub enum WindowError {
    /// No display to open a window on.
    #[error("cannot open a window: {0}")]
    NoDisplay(String),
    /// The GPU setup failed.
    #[error("cannot draw in the window: {0}")]
    Graphics(String),
    /// Writing the screenshot failed.
    #[error("{0}")]
    Screenshot(String),
    /// Writing the recording failed.
    #[error("{0}")]
    Recording(String),
}
