//! Running an ensemble: every unit is an independent run, written to its
//! own file atomically when done (`DIR/runs/KEY/run-NNNN.json`). A rerun
//! skips the files that exist, so an interrupted command loses nothing; a
//! shard `I/N` runs the units whose index is `I` modulo `N`; the merge step
//! checks that every unit is present exactly once.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::plan::Unit;
use crate::experiment::files::{self, FileError};
use crate::experiment::run::{RunError, RunState};
use crate::experiment::runaway::{Ending, run_runaway};
use crate::experiment::timeline::{Timeline, TimelineRecord};

/// What one run contributes to the figures.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The point's key.
    pub key: String,
    /// Replica number.
    pub replica: usize,
    /// Seed used.
    pub seed: u64,
    /// Steady-state temperature (stationary runs).
    pub t_eq: Option<f64>,
    /// Its error (block averaging and the drift the window's test cannot
    /// reject).
    pub t_eq_err: Option<f64>,
    /// Whether the run's window passed its own stationarity test (None:
    /// no steady state, or a record written before the test existed).
    #[serde(default)]
    pub stationary: Option<bool>,
    /// Simulated time the run ended at, s: its `t_end`, or where it
    /// extended itself to until steady (`Params::t_max`).
    #[serde(default)]
    pub t_end_s: Option<f64>,
    /// The transient its steady-state average discarded, s.
    #[serde(default)]
    pub transient_s: Option<f64>,
    /// Integrated autocorrelation time of its window's temperature, s.
    #[serde(default)]
    pub tau_int_s: Option<f64>,
    /// Whether it reached its cap `t_max` still failing its test.
    #[serde(default)]
    pub capped: bool,
    /// Mean-field temperature, Eq. (4).
    pub t_mf: Option<f64>,
    /// Window mean of `v_x²` (m²/s²).
    pub var_vx: Option<f64>,
    /// Kurtosis of v_x over the window.
    pub kurtosis: Option<f64>,
    /// Histogram of `v_x` over the window: range (m/s) and counts.
    pub hist_lo: f64,
    /// Upper end of the histogram range (m/s).
    pub hist_hi: f64,
    /// Counts per bin.
    pub hist: Vec<u64>,
    /// `(t, T)` trace, thinned to at most 250 points.
    pub trace: Vec<[f64; 2]>,
    /// Fraction of collisions the TC model made elastic.
    pub tc_fraction: f64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Collisions after switch-on.
    pub collisions: u64,
    /// Collisions per disk per second over the steady-state window, 1/s.
    #[serde(default)]
    pub collision_frequency: Option<f64>,
    /// The run's course: velocity distributions per time window, the
    /// crystalline fraction and density fluctuations at every instant,
    /// lifetimes and clusters after the transient (None in records
    /// written before it existed).
    #[serde(default)]
    pub timeline: Option<TimelineRecord>,
    /// Where a run without a stable state (δ ≥ 3/2) passed the runaway
    /// limit, s (None: it reached its `t_end`, or it has a steady state).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runaway_at_s: Option<f64>,
    /// A run without a stable state: `<|v|^{2δ}> / <|v|²>^δ` at each point
    /// of `trace` but where it ran away (empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub heating_factor: Vec<f64>,
    /// The same: the collisions' dissipation over `G_r A T^{3/2}` (NaN,
    /// written null, at t = 0).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loss_factor: Vec<Option<f64>>,
}

/// How steady a point's runs were: how many passed their stationarity
/// test (each extends itself until it does, within its cap) and how long
/// they ran.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Steadiness {
    /// Runs of the point.
    pub runs: usize,
    /// Runs whose window passed its test.
    pub stationary_runs: usize,
    /// Runs that reached their cap still failing it.
    pub capped_runs: usize,
    /// Mean simulated length of the runs, s.
    pub t_end_s: f64,
    /// The longest run, s.
    pub t_end_max_s: f64,
    /// Mean transient discarded, s.
    pub transient_s: f64,
    /// Mean integrated autocorrelation time of T in the windows, s.
    pub tau_int_s: f64,
    /// Wall time of the point's runs, the sum over them (one core each), s.
    pub wall_s: f64,
}

impl Steadiness {
    /// The steadiness of `records`.
    pub fn of(records: &[&RunRecord]) -> Self {
        // the mean of what the runs recorded (NaN where none did)
        let mean = |f: &dyn Fn(&RunRecord) -> Option<f64>| {
            let v: Vec<f64> = records.iter().filter_map(|r| f(r)).collect();
            super::distribution::mean_err(&v).0
        };
        Steadiness {
            runs: records.len(),
            stationary_runs: records
                .iter()
                .filter(|r| r.stationary == Some(true))
                .count(),
            capped_runs: records.iter().filter(|r| r.capped).count(),
            t_end_s: mean(&|r| r.t_end_s),
            t_end_max_s: records
                .iter()
                .filter_map(|r| r.t_end_s)
                .fold(f64::NAN, f64::max),
            transient_s: mean(&|r| r.transient_s),
            tau_int_s: mean(&|r| r.tau_int_s),
            wall_s: records.iter().map(|r| r.wall_s).sum(),
        }
    }

    /// Whether every run passed: only then is the point's average a
    /// steady-state value.
    pub fn all_steady(&self) -> bool {
        self.runs > 0 && self.stationary_runs == self.runs
    }
}

/// Whether the per-instant `series` of timeline `t` (its crystalline
/// fraction or density fluctuation) passes the stationarity test from
/// `from` s on: the observable of a claim tested as T is.
pub fn steady_after(t: &TimelineRecord, series: &[f64], from: f64) -> bool {
    let start = ((from / t.dt).ceil() as usize).min(series.len());
    crate::analysis::stationarity::stationarity(&series[start..]).is_some_and(|v| v.stationary)
}

/// The timelines of `records`, or why they are missing.
pub fn timelines<'a>(
    label: &str,
    records: &[&'a RunRecord],
) -> Result<Vec<&'a TimelineRecord>, String> {
    records
        .iter()
        .map(|r| {
            r.timeline.as_ref().ok_or_else(|| {
                format!(
                    "{label}: run {} has no timeline (written by an older version): \
                     delete its folder under runs/ and run the figures again",
                    r.replica
                )
            })
        })
        .collect()
}

/// Where unit `u`'s record lives under `dir`.
pub fn record_path(dir: &Path, u: &Unit) -> PathBuf {
    dir.join("runs")
        .join(&u.key)
        .join(format!("run-{:04}.json", u.replica))
}

/// Runs `u` and returns its record: a steady-state run through the
/// protocol, or a run without a stable state (δ ≥ 3/2) until it runs away.
pub fn run_unit(u: &Unit) -> Result<RunRecord, RunError> {
    if u.params.is_runaway_driving() {
        return run_runaway_unit(u);
    }
    let mut state = RunState::start(&u.params, &mut |_| {})?;
    let mut timeline = Timeline::new(&state.params);
    state.drive(&mut [&mut timeline], &mut |_| {})?;
    let out = state.finish();
    let r = &out.report;
    let (hist_lo, hist_hi, hist) = match &out.histogram {
        Some(h) => {
            let (lo, _) = h.edges(0);
            let (_, hi) = h.edges(h.counts().len() - 1);
            (lo, hi, h.counts().to_vec())
        }
        None => (0.0, 0.0, Vec::new()),
    };
    let stride = out.trace.len().div_ceil(250).max(1);
    Ok(RunRecord {
        key: u.key.clone(),
        replica: u.replica,
        seed: u.params.seed,
        t_eq: r.t_eq,
        t_eq_err: r.t_eq_err,
        stationary: r.steady_state.map(|e| e.stationary),
        t_end_s: Some(r.t_end),
        transient_s: r.steady_state.map(|e| e.transient_s),
        tau_int_s: r.steady_state.map(|e| e.tau_int_s),
        capped: r.steady_state.is_some_and(|e| e.capped),
        t_mf: r.t_mf,
        var_vx: r.vx.map(|m| m.variance + m.mean * m.mean),
        kurtosis: r.vx.map(|m| m.kurtosis),
        hist_lo,
        hist_hi,
        hist,
        trace: out
            .trace
            .iter()
            .step_by(stride)
            .map(|row| [row.t, row.temperature])
            .collect(),
        tc_fraction: if r.collisions > 0 {
            r.tc_activations as f64 / r.collisions as f64
        } else {
            0.0
        },
        wall_s: r.wall_s,
        collisions: r.collisions,
        collision_frequency: r.omega_measured,
        timeline: Some(timeline.finish()),
        runaway_at_s: None,
        heating_factor: Vec::new(),
        loss_factor: Vec::new(),
    })
}

/// Runs `u`, whose driving has no stable state, until the runaway limit
/// or its `t_end`: a record of its whole `(t, T)` trace (every sample, so
/// that the runs of a point share their times, and where it ran away).
fn run_runaway_unit(u: &Unit) -> Result<RunRecord, RunError> {
    let out = run_runaway(&u.params)?;
    let runaway_at_s = match out.ending {
        Ending::RunawayLimit { time, .. } => Some(time),
        Ending::End => None,
    };
    let trace: Vec<[f64; 2]> = out
        .trace
        .iter()
        .map(|&(t, temperature)| [t, temperature])
        .collect();
    Ok(RunRecord {
        key: u.key.clone(),
        replica: u.replica,
        seed: u.params.seed,
        t_eq: None,
        t_eq_err: None,
        stationary: None,
        t_end_s: Some(out.trace.last().map_or(0.0, |q| q.0)),
        transient_s: None,
        tau_int_s: None,
        capped: false,
        t_mf: None,
        var_vx: None,
        kurtosis: None,
        hist_lo: 0.0,
        hist_hi: 0.0,
        hist: Vec::new(),
        trace,
        tc_fraction: 0.0,
        wall_s: out.wall_s,
        collisions: out.collisions,
        collision_frequency: None,
        timeline: None,
        runaway_at_s,
        heating_factor: out.heating_factor,
        loss_factor: out
            .loss_factor
            .iter()
            .map(|&v| v.is_finite().then_some(v))
            .collect(),
    })
}

/// Why an ensemble did not complete.
#[derive(Debug, thiserror::Error)]
pub enum EnsembleError {
    /// A file could not be written or read.
    #[error(transparent)]
    File(#[from] FileError),
    /// A run stopped (its unit named).
    #[error("run {key} #{replica} stopped: {error}")]
    Run {
        /// Point key.
        key: String,
        /// Replica.
        replica: usize,
        /// What stopped it.
        error: Box<RunError>,
    },
    /// Records are missing (at merge).
    #[error(
        "{missing} of {total} runs are missing, for example {example}; run the missing shards (or the command without --shard) again"
    )]
    Missing {
        /// How many.
        missing: usize,
        /// Of how many.
        total: usize,
        /// One of them.
        example: String,
    },
    /// A record does not belong where it is.
    #[error("{0}: the record does not match its place (another ensemble's file?)")]
    Mismatch(PathBuf),
}

/// Runs the units of shard `shard = (I, N)` that have no record yet, on all
/// cores, with a progress bar. Returns how many ran.
pub fn run_missing(
    dir: &Path,
    units: &[Unit],
    shard: (usize, usize),
) -> Result<usize, EnsembleError> {
    let todo: Vec<&Unit> = units
        .iter()
        .enumerate()
        .filter(|(k, _)| k % shard.1 == shard.0)
        .map(|(_, u)| u)
        .filter(|u| !record_path(dir, u).exists())
        .collect();
    let bar = ProgressBar::new(todo.len() as u64);
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template(
            "runs {pos}/{len} [{bar:30}] elapsed {elapsed}, about {eta} left",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    let done = AtomicUsize::new(0);
    let result: Result<(), EnsembleError> = todo.par_iter().try_for_each(|u| {
        // another shard (a retried or twice-submitted job array task) may
        // have written it since the list was made
        if record_path(dir, u).exists() {
            bar.inc(1);
            return Ok(());
        }
        let record = run_unit(u).map_err(|error| EnsembleError::Run {
            key: u.key.clone(),
            replica: u.replica,
            error: Box::new(error),
        })?;
        let path = record_path(dir, u);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|source| FileError::Io {
                path: parent.to_path_buf(),
                source,
            })?;
        }
        let json = serde_json::to_vec(&record).expect("records serialise");
        files::write_atomically(&path, |w| w.write_all(&json))?;
        done.fetch_add(1, Ordering::Relaxed);
        bar.inc(1);
        Ok(())
    });
    bar.finish_and_clear();
    result?;
    Ok(done.load(Ordering::Relaxed))
}

/// Reads every unit's record, checking that each is present once and is the
/// run it claims to be.
pub fn load_all(dir: &Path, units: &[Unit]) -> Result<Vec<RunRecord>, EnsembleError> {
    let missing: Vec<&Unit> = units
        .iter()
        .filter(|u| !record_path(dir, u).exists())
        .collect();
    if let Some(u) = missing.first() {
        return Err(EnsembleError::Missing {
            missing: missing.len(),
            total: units.len(),
            example: record_path(dir, u).display().to_string(),
        });
    }
    units
        .iter()
        .map(|u| {
            let path = record_path(dir, u);
            let bytes = std::fs::read(&path).map_err(|source| FileError::Io {
                path: path.clone(),
                source,
            })?;
            let r: RunRecord = serde_json::from_slice(&bytes).map_err(|e| FileError::Format {
                path: path.clone(),
                line: e.line(),
                reason: e.to_string(),
            })?;
            if r.key != u.key || r.replica != u.replica || r.seed != u.params.seed {
                return Err(EnsembleError::Mismatch(path));
            }
            Ok(r)
        })
        .collect()
}
