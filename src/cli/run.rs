//! `granular-gas run`: one measured simulation.

use std::path::PathBuf;

use clap::Args;

use super::{Failure, SimArgs};
use crate::analysis::stationarity::DRIFT_Z;
use crate::experiment::checkpoint::{self, CheckpointError, CheckpointObserver};
use crate::experiment::files::{self, FileError};
use crate::experiment::report::SteadyStateEvidence;
use crate::experiment::run::{Observer, Report, RunError, RunState};
use crate::experiment::trajectory::{TrajectoryObserver, TrajectoryWriter, part_path};
use crate::physics::EngineError;
use crate::physics::Simulation;

/// Flags of `granular-gas run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    sim: SimArgs,
    /// Print one JSON object with every parameter and measurement on stdout
    #[arg(long)]
    json: bool,
    /// Write the temperature trace (columns t,T,collisions,T_mf_ode,T_interval,crystal_fraction,E_kin,E_dissipated,E_injected) to this CSV file; crystal_fraction is taken after every 10 collisions per disk (it costs about 0.3 collisions per disk) and at the first and last sample, NaN between
    #[arg(long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
    /// Write the final state (columns x,y,vx,vy in SI units, box side in a header comment) to this CSV file
    #[arg(long, value_name = "FILE.csv")]
    dump: Option<PathBuf>,
    /// Write the steady-state histogram of v_x (columns v_lo,v_hi,count,density) to this CSV file
    #[arg(long, value_name = "FILE.csv")]
    hist: Option<PathBuf>,
    /// Write an extended-XYZ trajectory (OVITO, ASE) with a frame every --every seconds
    #[arg(long, value_name = "FILE.xyz", requires = "every")]
    trajectory: Option<PathBuf>,
    /// Simulated time between trajectory frames, s
    #[arg(long, value_name = "SECONDS", requires = "trajectory")]
    every: Option<f64>,
    /// Write the complete state to this file every --checkpoint-every seconds (atomically)
    #[arg(long, value_name = "FILE", requires = "checkpoint_every")]
    checkpoint: Option<PathBuf>,
    /// Simulated time between checkpoints, s
    #[arg(long, value_name = "SECONDS", requires = "checkpoint")]
    checkpoint_every: Option<f64>,
    /// Continue the run saved in this checkpoint (to its t_end), bit for bit
    #[arg(long, value_name = "FILE")]
    resume: Option<PathBuf>,
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure::Input(e.to_string())
    }
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Self {
        match e {
            // refused before anything ran: bad input, not a stopped run
            RunError::Engine(e @ EngineError::UnstableDriving { .. }) => {
                Failure::Input(e.to_string())
            }
            RunError::Engine(e) => Failure::Stopped(e.to_string()),
            other => Failure::Input(other.to_string()),
        }
    }
}

fn positive_interval(flag: &str, v: Option<f64>, t_end: f64) -> Result<Option<f64>, Failure> {
    match v {
        Some(dt) if !(dt.is_finite() && dt > 0.0 && dt <= t_end) => Err(Failure::Input(format!(
            "{flag} = {dt} is outside the allowed range (0, t_end = {t_end}] s"
        ))),
        other => Ok(other),
    }
}

impl From<CheckpointError> for Failure {
    fn from(e: CheckpointError) -> Self {
        Failure::Input(e.to_string())
    }
}

pub fn run(a: &RunArgs) -> Result<(), Failure> {
    let outputs = [&a.trace, &a.dump, &a.hist, &a.checkpoint];
    for path in outputs.into_iter().flatten() {
        files::check_writable(path)?;
    }
    let mut state = match &a.resume {
        Some(path) => {
            let state = checkpoint::load(path)?;
            let wrong = a.sim.contradictions(&state.params_as_asked());
            if !wrong.is_empty() {
                return Err(Failure::Input(format!(
                    "flags contradict the checkpoint {}: {}; --resume continues with the checkpoint's own parameters",
                    path.display(),
                    wrong.join("; ")
                )));
            }
            state
        }
        None => {
            let params = a.sim.params().map_err(|e| Failure::Input(e.to_string()))?;
            params
                .validate()
                .map_err(|e| Failure::Input(format!("invalid parameter: {e}")))?;
            let mut progress = super::progress::Bar::new(params.t_end);
            RunState::start(&params, &mut |p| progress.update(p))?
        }
    };
    let t_end = state.params.t_end;
    let every = positive_interval("--every", a.every, t_end)?;
    let checkpoint_every = positive_interval("--checkpoint-every", a.checkpoint_every, t_end)?;
    if let Some(p) = &a.trajectory
        && a.resume.is_none()
    {
        files::check_writable(p)?;
    }
    let writer = match (&a.trajectory, &a.resume) {
        (Some(p), None) => Some(TrajectoryWriter::create(p)?),
        (Some(p), Some(_)) if p.exists() || part_path(p).exists() => {
            Some(TrajectoryWriter::resume(p, &state.current(), state.time())?)
        }
        (Some(p), Some(_)) => Some(TrajectoryWriter::create(p)?),
        (None, _) => None,
    };
    let mut trajectory = writer
        .zip(every)
        .map(|(w, dt)| TrajectoryObserver::new(w, dt));
    let mut checkpoints = a
        .checkpoint
        .as_deref()
        .zip(checkpoint_every)
        .map(|(path, dt)| CheckpointObserver::new(path, dt));
    let mut observers: Vec<&mut dyn Observer<Simulation>> = Vec::new();
    if let Some(t) = trajectory.as_mut() {
        observers.push(t);
    }
    if let Some(c) = checkpoints.as_mut() {
        observers.push(c);
    }
    let mut bar = super::progress::Bar::new(t_end);
    state.drive(&mut observers, &mut |p| bar.update(p))?;
    bar.finish();
    drop(observers);
    if let Some(t) = trajectory {
        t.finish()?;
    }
    let out = state.finish();

    if let Some(p) = &a.trace {
        files::write_trace(p, &out.trace)?;
    }
    if let Some(p) = &a.dump {
        files::write_dump(p, &out.final_state)?;
    }
    if let Some(p) = &a.hist {
        match &out.histogram {
            Some(h) => files::write_histogram(p, h)?,
            None => {
                return Err(Failure::Input(
                    "no steady-state window: no histogram to write".into(),
                ));
            }
        }
    }
    if let Some(e) = out.report.steady_state.filter(|e| !e.stationary) {
        eprintln!("warning: {}", not_steady(&e, &out.report));
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&out.report).expect("report serialises")
        );
    } else {
        print!("{}", summary(&out.report, a.sim.preset.as_deref()));
    }
    Ok(())
}

/// Why a window failed its stationarity test, and what to do.
fn not_steady(e: &SteadyStateEvidence, r: &Report) -> String {
    let why = if e.transient_unsettled {
        "T had not settled within the first half of the window (MSER-5)".to_string()
    } else if e.drift_z.abs() >= DRIFT_Z {
        format!(
            "T drifts by {:+.3e} ± {:.1e} across it (z = {:.1})",
            e.drift, e.drift_err, e.drift_z
        )
    } else if !e.long_enough {
        format!(
            "the {} samples left after the transient are {:.1} integrated autocorrelation times \
             (tau_int = {:.3e} s), under the 50 a verdict needs",
            e.samples, e.window_taus, e.tau_int_s
        )
    } else {
        format!("only {} samples are left after the transient", e.samples)
    };
    let what_to_do = if e.capped {
        format!(
            "the run extended itself to its cap, --t-max {} s, without passing: \
             raise the cap, or report this window as not steady",
            r.window.end
        )
    } else {
        "run longer (--t-end), let it extend itself until steady (--t-max), \
         or discard more (--transient)"
            .to_string()
    };
    format!(
        "the steady-state window t = {:.4} .. {} s is not stationary by its own test: {why}; \
         T_eq is not a steady-state value: {what_to_do}",
        e.transient_s, r.window.end
    )
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or_else(|| "n/a".to_string(), |x| format!("{x:.prec$}"))
}

/// The readable summary of a run.
fn summary(r: &Report, preset: Option<&str>) -> String {
    let p = &r.params;
    let mut s = String::new();
    s += &format!(
        "granular-gas run{}: N = {}, nu = {}, r = {}, delta = {}, H_dr = {} 1/s, f_dr = {} 1/s, t_c = {} s, seed {}\n",
        preset.map(|n| format!(" ({n})")).unwrap_or_default(),
        p.n,
        p.nu,
        p.r,
        p.delta,
        p.h_dr,
        p.f_dr,
        p.t_c,
        p.seed
    );
    let sweeps = match &r.monte_carlo {
        Some(mc) => format!(
            "{} Monte Carlo sweeps (acceptance {:.2}, displacement {:.2} diameters rms per axis{}), ",
            mc.sweeps,
            mc.acceptance,
            mc.displacement2.sqrt() / (2.0 * p.a),
            if mc.reached {
                ""
            } else {
                ", short of the lattice-memory target"
            }
        ),
        None => String::new(),
    };
    s += &format!(
        "  box {:.4} m = {:.1} diameters, {} cells per side, {} start at T0 = {:.5}, {sweeps}{:.4} s elastic equilibration\n",
        r.derived.side,
        r.derived.side_diameters,
        r.derived.cells_per_side,
        r.derived.lattice,
        p.t0.unwrap_or(f64::NAN),
        p.t_equil.unwrap_or(f64::NAN)
    );
    s += &format!(
        "  simulated {} s: {} collisions ({} in equilibration), {:.2} s wall, {:.3e} collisions/s\n",
        r.t_end, r.collisions, r.equilibration_collisions, r.wall_s, r.collisions_per_s
    );
    s += &format!(
        "  averages over t = {:.4} .. {} s ({} samples)\n",
        r.window.start, r.window.end, r.window.samples
    );
    match (r.t_eq, r.t_eq_err) {
        (Some(t), Some(e)) => {
            s += &format!("  T_eq = {t:.6e} ± {e:.1e}");
            if let (Some(mf), Some(ratio)) = (r.t_mf, r.t_ratio) {
                s += &format!(
                    "   T_mf = {mf:.6e}   T_eq/T_mf = {ratio:.4} ± {:.4}",
                    e / mf
                );
            }
            s += "\n";
            if let Some(e) = &r.steady_state {
                s += &format!(
                    "  steady state: {:.4} s of transient discarded (floor {:.4} s; MSER-5), {} samples = {:.0} tau_int (tau_int = {:.3e} s), drift {:+.2e} ± {:.1e} across them (z = {:.1}): {}\n",
                    e.transient_s,
                    e.transient_floor_s,
                    e.samples,
                    e.window_taus,
                    e.tau_int_s,
                    e.drift,
                    e.drift_err,
                    e.drift_z,
                    if e.stationary {
                        "stationary"
                    } else {
                        "NOT stationary"
                    }
                );
                if let (Some(to), Some(asked)) = (e.extended_to_s, e.requested_t_end_s) {
                    s += &format!(
                        "  extended until steady: {asked} s asked for, ran to {to} s{}\n",
                        if e.capped {
                            " (the cap, --t-max: still not steady)"
                        } else {
                            ""
                        }
                    );
                }
            }
            if r.window.blocking.is_some_and(|b| !b.converged) {
                s += "  (the window is short against the correlation time: the error is a lower bound)\n";
            }
        }
        _ => {
            s += &format!(
                "  no steady state (mean T over the window {}); T_mf {}\n",
                opt(r.t_mean, 6),
                opt(r.t_mf, 6)
            );
        }
    }
    s += &format!(
        "  collision frequency {} 1/s per disk (Enskog at the mean T: {} 1/s)\n",
        opt(r.omega_measured, 2),
        opt(r.omega_enskog, 2)
    );
    s += &format!(
        "  Z = P/(n T) = {} (elastic Enskog 1 + 2 nu g = {:.4})\n",
        opt(r.z, 4),
        r.derived.z_enskog
    );
    let frac = if r.collisions > 0 {
        100.0 * r.tc_activations as f64 / r.collisions as f64
    } else {
        0.0
    };
    s += &format!(
        "  TC model made {} collisions elastic ({frac:.3}%); largest overlap {:.2e} diameters\n",
        r.tc_activations, r.max_overlap
    );
    s += &format!(
        "  events: {} cell crossings, {} kicks, {} stale predictions discarded\n",
        r.events.cell_crossings, r.events.kicks, r.events.stale
    );
    s += &format!(
        "  energy: {:.6e} J at switch-on, {:.6e} J at the end, {:.6e} J dissipated, {:.6e} J injected; balance residual {:.1e}\n",
        r.energy.initial,
        r.energy.final_,
        r.energy.dissipated,
        r.energy.injected,
        r.energy.relative_residual
    );
    if let Some(v) = r.vx {
        s += &format!(
            "  v_x: variance {:.4e} m^2/s^2, kurtosis {:.3} (Gaussian: 3)\n",
            v.variance, v.kurtosis
        );
    }
    s
}
