//! One measured run, following the paper's protocol:
//!
//! 1. disks on a lattice with Maxwellian velocities at `T0`, zero momentum;
//! 2. elastic, undriven equilibration for `t_equil` (melts the lattice);
//! 3. dissipation (`r`, TC model) and driving switch on; the clock restarts at 0;
//! 4. the temperature is sampled every `sample` seconds up to `t_end`; after
//!    the transient, the steady-state window collects `T_eq`, the collision
//!    frequency, the pressure and the velocity distribution.

use std::time::Instant;

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::analysis::blocking::{BlockEstimate, block_average};
use crate::analysis::histogram::{Histogram, MomentSummary, Moments};
use crate::analysis::structure::{crystalline_fraction, local_hexatic_order};
use crate::physics::driving::Driving;
use crate::physics::initial::{InitError, Lattice, lattice_positions, maxwellian_velocities};
use crate::physics::params::{ParamError, Params};
use crate::physics::theory;
use crate::physics::{EngineError, EventCounts, Geometry, Simulation, Tallies};

/// Runaway heating is declared above this multiple of `max(T0, T_mf)`.
pub const RUNAWAY_FACTOR: f64 = 1e4;

/// Bins of the velocity histogram, over ±`HISTOGRAM_HALF_WIDTH` thermal speeds.
pub const HISTOGRAM_BINS: usize = 400;
/// Half-width of the velocity histogram, in units of `sqrt(T) v_r` at the
/// start of the steady-state window.
pub const HISTOGRAM_HALF_WIDTH: f64 = 16.0;

/// Why a run did not produce a report.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RunError {
    /// A parameter is outside its range.
    #[error("invalid parameter: {0}")]
    Params(#[from] ParamError),
    /// The initial lattice does not fit.
    #[error("{0}")]
    Init(#[from] InitError),
    /// The engine stopped (runaway heating, collapse).
    #[error("{0}")]
    Engine(#[from] EngineError),
}

/// Where a run is, for progress displays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Progress {
    /// Elastic equilibration, with the fraction done.
    Equilibrating(f64),
    /// Driven, dissipative run, with the simulated time reached (s).
    Running(f64),
}

/// One row of the temperature trace.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Time after switch-on, s.
    pub t: f64,
    /// Temperature at `t` (paper's units).
    pub temperature: f64,
    /// Collisions since switch-on.
    pub collisions: u64,
    /// Mean-field solution of Eq. (3) at `t`, from the measured `T(0)`.
    pub t_mf_ode: f64,
    /// Time average of the temperature over the interval ending at `t`
    /// (at `t = 0`, the instantaneous value).
    pub t_interval: f64,
    /// Fraction of disks in crystalline order at `t`
    /// ([`crystalline_fraction`]): the cluster measure.
    pub crystal_fraction: f64,
    /// Kinetic energy at `t`, J.
    pub kinetic_energy: f64,
    /// Energy lost in collisions since switch-on, J.
    pub dissipated: f64,
    /// Energy put in by kicks since switch-on, J.
    pub injected: f64,
}

/// The disks at the end of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct FinalState {
    /// Box side, m.
    pub side: f64,
    /// Disk radius, m.
    pub radius: f64,
    /// Time after switch-on, s.
    pub time: f64,
    /// Positions in `[0, L)²`, m.
    pub positions: Vec<[f64; 2]>,
    /// Velocities, m/s.
    pub velocities: Vec<[f64; 2]>,
}

/// Quantities derived from the parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Derived {
    /// Box side L, m.
    pub side: f64,
    /// Box side in disk diameters.
    pub side_diameters: f64,
    /// Number density n, m⁻².
    pub number_density: f64,
    /// Cells per box side.
    pub cells_per_side: usize,
    /// Starting lattice.
    pub lattice: &'static str,
    /// Contact value g(ν).
    pub g: f64,
    /// `G_r` of Eq. (3), s⁻¹.
    pub g_r: f64,
    /// `A = (1 - r²)/4`.
    pub dissipation_a: f64,
    /// Driving temperature `T_dr = H_dr / f_dr`.
    pub t_dr: f64,
    /// Per-component standard deviation of the kick noise ξ.
    pub kick_std: f64,
    /// Mean-field linear relaxation rate, s⁻¹ (steady states only).
    pub relaxation_rate: Option<f64>,
    /// Enskog compressibility factor `1 + 2 ν g(ν)` of the elastic gas.
    pub z_enskog: f64,
}

/// The steady-state averaging window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Window {
    /// Start, s after switch-on.
    pub start: f64,
    /// End, s.
    pub end: f64,
    /// Temperature samples (interval averages) in it.
    pub samples: usize,
    /// The block-averaging estimate of the mean temperature.
    pub blocking: Option<BlockEstimate>,
}

/// Energy bookkeeping over the run after switch-on, J.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// Kinetic energy at switch-on.
    pub initial: f64,
    /// Kinetic energy at the end.
    pub final_: f64,
    /// Lost in collisions.
    pub dissipated: f64,
    /// Put in by kicks.
    pub injected: f64,
    /// `|(final - initial) - (injected - dissipated)|` relative to the
    /// largest of the four: round-off only.
    pub relative_residual: f64,
}

/// Everything a run measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Every parameter used, defaults resolved.
    pub params: Params,
    /// Quantities derived from them.
    pub derived: Derived,
    /// Simulated time after switch-on, s.
    pub t_end: f64,
    /// Collisions after switch-on.
    pub collisions: u64,
    /// Collisions during equilibration.
    pub equilibration_collisions: u64,
    /// Wall-clock time of the whole run, s.
    pub wall_s: f64,
    /// All collisions (equilibration included) per wall-clock second.
    pub collisions_per_s: f64,
    /// Steady-state mean temperature (stationary runs only).
    pub t_eq: Option<f64>,
    /// Its standard error, by block averaging.
    pub t_eq_err: Option<f64>,
    /// Time-averaged temperature over the window, stationary or not.
    pub t_mean: Option<f64>,
    /// Mean-field temperature, Eq. (4), where a steady state exists.
    pub t_mf: Option<f64>,
    /// `t_eq / t_mf`.
    pub t_ratio: Option<f64>,
    /// Measured collision frequency per disk over the window, s⁻¹.
    pub omega_measured: Option<f64>,
    /// Enskog collision frequency at the window's mean temperature, s⁻¹.
    pub omega_enskog: Option<f64>,
    /// Compressibility factor `Z = P/(n kT)` from the collision virial over the window.
    pub z: Option<f64>,
    /// Collisions the TC model made elastic, after switch-on.
    pub tc_activations: u64,
    /// Largest overlap at a collision, as a fraction of the diameter.
    pub max_overlap: f64,
    /// The steady-state window.
    pub window: Window,
    /// Event counts after switch-on.
    pub events: EventCounts,
    /// Energy bookkeeping after switch-on.
    pub energy: EnergyBalance,
    /// Total momentum at the end over `N m sqrt(2T) v_r`.
    pub momentum_relative: f64,
    /// Moments of `v_x` over the window, m/s.
    pub vx: Option<MomentSummary>,
}

/// A finished run: its report, trace, velocity histogram and final state.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The measurements.
    pub report: Report,
    /// Temperature trace.
    pub trace: Vec<TraceRow>,
    /// Histogram of `v_x` over the window (m/s), if the window has samples.
    pub histogram: Option<Histogram>,
    /// The disks at `t_end`.
    pub final_state: FinalState,
}

/// The initial state of `params` (validated): lattice positions (m),
/// Maxwellian velocities (m/s) at the starting temperature, the geometry,
/// and the generator that goes on to drive the kicks. Both methods, the
/// engine and the soft disks, start from it.
pub struct InitialState {
    /// Positions, m.
    pub positions: Vec<[f64; 2]>,
    /// Velocities, m/s.
    pub velocities: Vec<[f64; 2]>,
    /// Box, radius, mass, reference speed.
    pub geometry: Geometry,
    /// The lattice the disks start on.
    pub lattice: Lattice,
    /// The random stream after the velocities were drawn.
    pub rng: Pcg64Mcg,
}

/// Builds the [`InitialState`] of `params`.
pub fn initial_state(params: &Params) -> Result<InitialState, RunError> {
    params.validate()?;
    let side = params.side();
    let (positions, lattice) = lattice_positions(params.n, side, 2.0 * params.a)?;
    let mut rng = Pcg64Mcg::seed_from_u64(params.seed);
    let velocities =
        maxwellian_velocities(params.n, params.start_temperature(), params.v_r, &mut rng);
    let geometry = Geometry {
        side,
        radius: params.a,
        mass: params.m,
        v_r: params.v_r,
    };
    Ok(InitialState {
        positions,
        velocities,
        geometry,
        lattice,
        rng,
    })
}

/// Builds the initial simulation of `params` (validated) from its
/// [`InitialState`].
pub fn initial_simulation(params: &Params) -> Result<(Simulation, Lattice), RunError> {
    let s = initial_state(params)?;
    Ok((
        Simulation::new(s.geometry, &s.positions, &s.velocities, s.rng),
        s.lattice,
    ))
}

/// Equilibrates `sim` elastically for `params`' equilibration time, then
/// switches on dissipation, the TC model and the driving, and restarts the
/// clock. Reports progress of the equilibration.
pub fn equilibrate_and_switch_on(
    sim: &mut Simulation,
    params: &Params,
    progress: &mut dyn FnMut(Progress),
) -> Result<(), RunError> {
    let t_equil = params.equilibration_time();
    let steps = 20;
    for k in 1..=steps {
        sim.advance_to(t_equil * k as f64 / steps as f64)?;
        progress(Progress::Equilibrating(k as f64 / steps as f64));
    }
    sim.set_restitution(params.r);
    sim.set_tc_duration(params.t_c);
    sim.set_driving(Driving::from_params(params));
    sim.restart_clock();
    let t_ref = params
        .start_temperature()
        .max(params.mean_field().steady_temperature().unwrap_or(0.0));
    sim.set_runaway_limit(RUNAWAY_FACTOR * t_ref);
    Ok(())
}

/// `params` with every default resolved to the value used.
pub fn resolved(params: &Params) -> Params {
    Params {
        t0: Some(params.start_temperature()),
        t_equil: Some(params.equilibration_time()),
        sample: Some(params.sample_interval()),
        transient: Some(params.transient_time()),
        ..params.clone()
    }
}

/// The crystalline fraction of the disks of `sim` now.
fn crystal(sim: &Simulation) -> f64 {
    let g = sim.geometry();
    crystalline_fraction(&local_hexatic_order(
        &sim.positions(),
        g.side,
        2.0 * g.radius,
    ))
}

/// A run in progress: everything needed to go on sampling and to report,
/// serialisable as a whole (checkpoints: a restored state continues the run
/// bit for bit).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunState {
    /// Parameters, defaults resolved.
    pub params: Params,
    lattice: Lattice,
    /// The engine.
    pub sim: Simulation,
    equilibration_collisions: u64,
    on: Tallies,
    e_initial: f64,
    times: Vec<f64>,
    ode: Vec<f64>,
    /// Samples taken so far (rows of the trace after the first).
    next: usize,
    trace: Vec<TraceRow>,
    window: Option<(f64, Tallies)>,
    steady: Vec<f64>,
    histogram: Option<Histogram>,
    moments: Moments,
    last: Tallies,
    last_t: f64,
    /// Wall-clock seconds spent in earlier segments (before a resume).
    wall_before: f64,
}

impl RunState {
    /// Builds, equilibrates and switches on the gas of `params`.
    pub fn start(params: &Params, progress: &mut dyn FnMut(Progress)) -> Result<Self, RunError> {
        params.validate()?;
        if params.is_runaway_driving() {
            return Err(EngineError::UnstableDriving {
                delta: params.delta,
            }
            .into());
        }
        let params = resolved(params);
        let (mut sim, lattice) = initial_simulation(&params)?;
        equilibrate_and_switch_on(&mut sim, &params, progress)?;
        let equilibration_collisions = sim.tallies().counts.collisions;
        let mf = params.mean_field();
        let unit = sim.energy_unit();
        let dt = params.sample_interval();
        let t_end = params.t_end;
        let samples = ((t_end / dt) - 1e-9).ceil().max(1.0) as usize;
        let times: Vec<f64> = (1..=samples).map(|k| (k as f64 * dt).min(t_end)).collect();
        let on = sim.tallies();
        let e_initial = sim.kinetic_energy();
        let t_start = e_initial / unit;
        let mut ode_times = vec![0.0];
        ode_times.extend_from_slice(&times);
        let ode = mf.solve(t_start, &ode_times);
        let mut trace = Vec::with_capacity(samples + 1);
        trace.push(TraceRow {
            t: 0.0,
            temperature: t_start,
            collisions: 0,
            t_mf_ode: ode[0],
            t_interval: t_start,
            crystal_fraction: crystal(&sim),
            kinetic_energy: e_initial,
            dissipated: 0.0,
            injected: 0.0,
        });
        let window = (params.transient_time() <= 0.0).then_some((0.0, on));
        Ok(RunState {
            params,
            lattice,
            sim,
            equilibration_collisions,
            on,
            e_initial,
            times,
            ode,
            next: 0,
            trace,
            window,
            steady: Vec::new(),
            histogram: None,
            moments: Moments::default(),
            last: on,
            last_t: 0.0,
            wall_before: 0.0,
        })
    }

    /// Simulated time after switch-on, s.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Time of the next sample, if any is left.
    pub fn next_sample_time(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// The disks now.
    pub fn current(&self) -> FinalState {
        FinalState {
            side: self.params.side(),
            radius: self.params.a,
            time: self.sim.time(),
            positions: self.sim.positions(),
            velocities: self.sim.velocities(),
        }
    }

    /// Time, temperature and collisions now, for trajectory frames.
    pub fn frame_info(&self) -> crate::experiment::trajectory::FrameInfo {
        crate::experiment::trajectory::FrameInfo {
            time: self.sim.time(),
            temperature: self.sim.temperature(),
            collisions: self.sim.tallies().counts.collisions - self.on.counts.collisions,
        }
    }

    /// Whether every sample has been taken.
    pub fn is_done(&self) -> bool {
        self.next >= self.times.len()
    }

    /// The trace so far.
    pub fn trace(&self) -> &[TraceRow] {
        &self.trace
    }

    /// Adds wall-clock time spent on this run elsewhere (before a resume).
    pub fn add_wall_time(&mut self, seconds: f64) {
        self.wall_before += seconds;
    }

    /// Wall-clock seconds spent in earlier segments.
    pub fn wall_time_before(&self) -> f64 {
        self.wall_before
    }

    /// Advances to the next sample time and records it.
    pub fn step(&mut self) -> Result<(), RunError> {
        let Some(&t) = self.times.get(self.next) else {
            return Ok(());
        };
        let k = self.next;
        let sim = &mut self.sim;
        sim.advance_to(t)?;
        let unit = sim.energy_unit();
        let now = sim.tallies();
        let t_interval = (now.energy_time - self.last.energy_time) / ((t - self.last_t) * unit);
        self.trace.push(TraceRow {
            t,
            temperature: sim.temperature(),
            collisions: now.counts.collisions - self.on.counts.collisions,
            t_mf_ode: self.ode[k + 1],
            t_interval,
            crystal_fraction: crystal(sim),
            kinetic_energy: sim.kinetic_energy(),
            dissipated: now.dissipated - self.on.dissipated,
            injected: now.injected - self.on.injected,
        });
        let t_end = self.params.t_end;
        if self.window.is_some() {
            self.steady.push(t_interval);
            let v_r = self.params.v_r;
            let h = self.histogram.get_or_insert_with(|| {
                let w = HISTOGRAM_HALF_WIDTH * sim.temperature().sqrt() * v_r;
                Histogram::new(-w, w, HISTOGRAM_BINS)
            });
            for d in sim.disks() {
                h.add(d.vel[0]);
                self.moments.add(d.vel[0]);
            }
        } else if t >= self.params.transient_time() - 1e-12 * t_end {
            self.window = Some((t, now));
        }
        self.last = now;
        self.last_t = t;
        self.next += 1;
        Ok(())
    }

    /// The report, trace, histogram and final state; `wall_s` is this
    /// segment's wall-clock time.
    pub fn finish(self, wall_s: f64) -> RunOutput {
        let RunState {
            params,
            lattice,
            sim,
            equilibration_collisions,
            on,
            e_initial,
            trace,
            window,
            steady,
            histogram,
            moments,
            wall_before,
            ..
        } = self;
        let wall_s = wall_s + wall_before;
        let mf = params.mean_field();
        let n = params.n as f64;
        let unit = sim.energy_unit();
        let t_end = params.t_end;
        let end = sim.tallies();
        let blocking = block_average(&steady);
        let (w_start, w_tallies) = window.unwrap_or((t_end, end));
        let w_time = t_end - w_start;
        let has_window = w_time > 0.0 && !steady.is_empty();
        let energy_time = end.energy_time - w_tallies.energy_time;
        let t_mean = has_window.then(|| energy_time / (w_time * unit));
        let stationary = params.is_stationary();
        let t_eq = blocking.filter(|_| stationary).map(|b| b.mean);
        let t_mf = mf.steady_temperature();
        let window_collisions = (end.counts.collisions - w_tallies.counts.collisions) as f64;

        let e_final = sim.kinetic_energy();
        let dissipated = end.dissipated - on.dissipated;
        let injected = end.injected - on.injected;
        let scale = e_initial.max(e_final).max(dissipated).max(injected);
        let residual = ((e_final - e_initial) - (injected - dissipated)).abs() / scale;
        let p = sim.momentum();
        let thermal = n * params.m * (2.0 * sim.temperature()).sqrt() * params.v_r;

        let report = Report {
            derived: Derived {
                side: params.side(),
                side_diameters: params.side() / (2.0 * params.a),
                number_density: params.number_density(),
                cells_per_side: sim.cells_per_side(),
                lattice: match lattice {
                    Lattice::Square => "square",
                    Lattice::Triangular => "triangular",
                },
                g: theory::contact_value(params.nu),
                g_r: mf.g_r,
                dissipation_a: mf.a,
                t_dr: params.h_dr / params.f_dr,
                kick_std: params.kick_std(),
                relaxation_rate: mf.relaxation_rate(),
                z_enskog: theory::compressibility_factor(params.nu),
            },
            t_end,
            collisions: end.counts.collisions - on.counts.collisions,
            equilibration_collisions,
            wall_s,
            collisions_per_s: end.counts.collisions as f64 / wall_s,
            t_eq,
            t_eq_err: blocking.filter(|_| stationary).map(|b| b.std_error),
            t_mean,
            t_mf,
            t_ratio: t_eq.zip(t_mf).map(|(a, b)| a / b),
            omega_measured: has_window.then(|| 2.0 * window_collisions / (n * w_time)),
            omega_enskog: t_mean.map(|t| mf.collision_frequency(t)),
            z: (has_window && energy_time > 0.0)
                .then(|| 1.0 + (end.virial - w_tallies.virial) / (2.0 * energy_time)),
            tc_activations: end.counts.tc_activations - on.counts.tc_activations,
            max_overlap: end.max_overlap / (2.0 * params.a),
            window: Window {
                start: w_start,
                end: t_end,
                samples: steady.len(),
                blocking,
            },
            events: EventCounts {
                collisions: end.counts.collisions - on.counts.collisions,
                cell_crossings: end.counts.cell_crossings - on.counts.cell_crossings,
                kicks: end.counts.kicks - on.counts.kicks,
                stale: end.counts.stale - on.counts.stale,
                tc_activations: end.counts.tc_activations - on.counts.tc_activations,
            },
            energy: EnergyBalance {
                initial: e_initial,
                final_: e_final,
                dissipated,
                injected,
                relative_residual: residual,
            },
            momentum_relative: if thermal > 0.0 {
                p[0].hypot(p[1]) / thermal
            } else {
                0.0
            },
            vx: moments.summary(),
            params: params.clone(),
        };
        let final_state = FinalState {
            side: params.side(),
            radius: params.a,
            time: sim.time(),
            positions: sim.positions(),
            velocities: sim.velocities(),
        };
        RunOutput {
            report,
            trace,
            histogram,
            final_state,
        }
    }
}

/// Runs `params` through the protocol and measures.
pub fn run(params: &Params, progress: &mut dyn FnMut(Progress)) -> Result<RunOutput, RunError> {
    let started = Instant::now();
    let mut state = RunState::start(params, progress)?;
    while !state.is_done() {
        state.step()?;
        progress(Progress::Running(state.time()));
    }
    Ok(state.finish(started.elapsed().as_secs_f64()))
}
