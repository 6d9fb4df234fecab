//! The run driver: one measured run, following the paper's protocol, for
//! either dynamics ([`Dynamics`]: the event-driven engine or the soft
//! disks):
//!
//! 1. disks on a lattice with Maxwellian velocities at `T0`, zero momentum;
//! 2. the lattice melted: elastic, undriven dynamics for `t_equil`, or in
//!    large gases hard-disk Monte Carlo sweeps of the positions
//!    ([`Equilibration`], [`crate::physics::monte_carlo`]);
//! 3. dissipation (`r`, TC model) and driving switch on ([`Settings`]); the
//!    clock restarts at 0;
//! 4. the temperature is sampled every `sample` seconds up to `t_end`; after
//!    the transient, the steady-state window collects `T_eq`, the collision
//!    frequency, the pressure and the velocity distribution.
//!
//! The driver ([`RunState::drive`]) owns the schedule of every output: the
//! trace samples and the window's histogram are its own; trajectory frames
//! and checkpoints are [`Observer`]s passed to it, each called at its own
//! times. What the finished run measured is in [`super::report`].

use std::time::Instant;

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::dynamics::Dynamics;
use crate::analysis::histogram::SegmentedHistogram;
use crate::analysis::stationarity::{WINDOW_TAUS, stationarity};
use crate::analysis::structure::{HexaticOrder, crystalline_fraction};
use crate::physics::initial::{InitError, Lattice, lattice_positions, maxwellian_velocities};
use crate::physics::monte_carlo::{self, MonteCarloSummary};
use crate::physics::params::{Equilibration, ParamError, Params};
use crate::physics::settings::Settings;
use crate::physics::soft_disks::SoftError;
use crate::physics::{EngineError, GasState, Geometry, Simulation};

pub use super::report::{AveragingWindow, Derived, EnergyBalance, Report, RunOutput};

/// Bins of the velocity histogram, over ±`HISTOGRAM_HALF_WIDTH` thermal speeds.
pub const HISTOGRAM_BINS: usize = 400;
/// Half-width of the velocity histogram, in units of `sqrt(T) v_r` at the
/// start of the steady-state window.
pub const HISTOGRAM_HALF_WIDTH: f64 = 16.0;
/// The structure measure (crystalline fraction) is taken at a sample when
/// the gas has had at least this many collisions per disk since it was last
/// taken, and at the first and the last sample. It costs about as much as
/// 0.3 collisions per disk (local hexatic order of every disk), so this
/// keeps it under 3% of the engine's time; at every sample it would cost
/// more than the engine where samples are a fraction of a collision per
/// disk apart (δ = 1 at N = 1089: 0.2). Clusters change over many
/// collisions per disk.
pub const STRUCTURE_COLLISIONS_PER_DISK: u64 = 10;
/// Slices of the equilibration (each reports progress).
const EQUILIBRATION_STEPS: u32 = 20;
/// Each extension of a run that is not yet steady (`t_max`) makes it at
/// least this many times as long: the total is within this factor of the
/// length the test first accepts, and the checks number a few.
pub const EXTENSION_FACTOR: f64 = 1.5;
/// An extension asks for this margin over the length the correlation time
/// requires ([`WINDOW_TAUS`] `τ_int` after the transient), against the
/// noise of `τ_int`'s estimate.
const EXTENSION_MARGIN: f64 = 1.2;
/// Relative tolerance on times that should coincide (a sample and the end
/// of the transient, a frame and a sample).
const TIME_TOLERANCE: f64 = 1e-9;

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
    /// The soft-disk integrator stopped (step too long, pass-through,
    /// blow-up).
    #[error("{0}")]
    Soft(#[from] SoftError),
    /// An output (trajectory frame, checkpoint) could not be written.
    #[error("{0}")]
    Output(String),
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
    /// ([`crystalline_fraction`]): the cluster measure; none at the samples
    /// where it is not taken ([`STRUCTURE_COLLISIONS_PER_DISK`]).
    pub crystal_fraction: Option<f64>,
    /// Kinetic energy at `t`, J.
    pub kinetic_energy: f64,
    /// Energy lost in collisions since switch-on, J.
    pub dissipated: f64,
    /// Energy put in by kicks since switch-on, J.
    pub injected: f64,
}

/// How a run that extends until steady (`Params::t_max`) went: the
/// length asked for and whether it stopped at its cap unsteady.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Extension {
    /// `t_end` as asked for, s (the run's `params.t_end` is where it ended).
    pub requested_t_end: f64,
    /// Whether the run reached `t_max` with its window still failing the
    /// test.
    pub capped: bool,
}

/// How a gas started: the lattice its disks were put on and, where Monte
/// Carlo sweeps melted it, what they did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// The lattice the disks start on.
    pub lattice: Lattice,
    /// The sweeps ([`Equilibration::MonteCarlo`]); none after a plain
    /// lattice start.
    pub monte_carlo: Option<MonteCarloSummary>,
}

/// The initial state of `params` (validated): positions (m) on the start
/// lattice, or after Monte Carlo sweeps from it, Maxwellian velocities
/// (m/s) at the starting temperature, the geometry, and the generator that
/// goes on to drive the kicks. Both dynamics, the engine and the soft
/// disks, start from it.
pub struct InitialState {
    /// Positions, m.
    pub positions: Vec<[f64; 2]>,
    /// Velocities, m/s.
    pub velocities: Vec<[f64; 2]>,
    /// Box, radius, mass, reference speed.
    pub geometry: Geometry,
    /// The lattice and the sweeps.
    pub start: Start,
    /// The random stream after the velocities (and the sweeps) drew from it.
    pub rng: Pcg64Mcg,
}

/// Builds the [`InitialState`] of `params`.
pub fn initial_state(params: &Params) -> Result<InitialState, RunError> {
    params.validate()?;
    let side = params.side();
    let (mut positions, lattice) = lattice_positions(params.n, side, 2.0 * params.a)?;
    let mut rng = Pcg64Mcg::seed_from_u64(params.seed);
    let velocities =
        maxwellian_velocities(params.n, params.start_temperature(), params.v_r, &mut rng);
    let monte_carlo = (params.equilibration_method() == Equilibration::MonteCarlo)
        .then(|| monte_carlo::equilibrate(&mut positions, side, 2.0 * params.a, &mut rng));
    let geometry = params.geometry();
    Ok(InitialState {
        positions,
        velocities,
        geometry,
        start: Start {
            lattice,
            monte_carlo,
        },
        rng,
    })
}

/// Builds the initial simulation of `params` (validated) from its
/// [`InitialState`].
pub fn initial_simulation(params: &Params) -> Result<(Simulation, Start), RunError> {
    let s = initial_state(params)?;
    Ok((
        Simulation::from_vecs(s.geometry, s.positions, s.velocities, s.rng),
        s.start,
    ))
}

/// Equilibrates `gas` elastically for `params`' equilibration time, then
/// switches on the settings of `params` (dissipation, the TC model, the
/// driving, the runaway limit) and restarts the clock. Reports progress of
/// the equilibration.
pub fn equilibrate_and_switch_on<D: Dynamics>(
    gas: &mut D,
    params: &Params,
    progress: &mut dyn FnMut(Progress),
) -> Result<(), RunError> {
    let t_equil = params.equilibration_time();
    let steps = EQUILIBRATION_STEPS as f64;
    for k in 1..=EQUILIBRATION_STEPS {
        gas.advance_to(t_equil * k as f64 / steps)?;
        progress(Progress::Equilibrating(k as f64 / steps));
    }
    let settings = Settings::new(params, gas.temperature());
    gas.switch_on(&settings);
    Ok(())
}

/// `params` with every default resolved to the value used.
pub fn resolved(params: &Params) -> Params {
    Params {
        t0: Some(params.start_temperature()),
        equilibration: Some(params.equilibration_method()),
        t_equil: Some(params.equilibration_time()),
        sample: Some(params.sample_interval()),
        transient: Some(params.transient_time()),
        ..params.clone()
    }
}

/// Working space of the structure measure, kept between samples.
#[derive(Clone, Debug, Default)]
struct StructureScratch {
    positions: Vec<[f64; 2]>,
    hexatic: HexaticOrder,
}

impl StructureScratch {
    /// The crystalline fraction of `gas` now.
    fn crystal<D: Dynamics>(&mut self, gas: &D, geometry: Geometry) -> f64 {
        gas.positions_into(&mut self.positions);
        let q6 = self
            .hexatic
            .compute(&self.positions, geometry.side, 2.0 * geometry.radius);
        crystalline_fraction(q6)
    }
}

/// When an [`Observer`] wants to see the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Schedule {
    /// At the instants `k·dt` (s after switch-on), each exactly: the gas is
    /// advanced to it between two samples (trajectory frames). A fresh run
    /// includes `t = 0`; a resumed one the instants after its time.
    Instants(f64),
    /// Right after the first sample at or past each `k·dt`, where the run
    /// is at a sample boundary and a saved state resumes bit for bit
    /// (checkpoints).
    AfterSamples(f64),
}

impl Schedule {
    /// Its interval, s.
    fn interval(self) -> f64 {
        match self {
            Schedule::Instants(dt) | Schedule::AfterSamples(dt) => dt,
        }
    }
}

/// An output written while the run goes (trajectory frames, checkpoints),
/// called by [`RunState::drive`] at the times of its [`Schedule`].
pub trait Observer<D: Dynamics> {
    /// When it is called.
    fn schedule(&self) -> Schedule;
    /// Called at each of its times; `wall_s` is the wall-clock time of the
    /// run so far in this process, s (without earlier segments).
    fn observe(&mut self, run: &mut RunState<D>, wall_s: f64) -> Result<(), RunError>;
    /// Writes out what it holds. The driver flushes every observer before
    /// it calls one on [`Schedule::AfterSamples`], so that a checkpoint is
    /// preceded on disk by every frame before it.
    fn flush(&mut self) -> Result<(), RunError> {
        Ok(())
    }
}

/// A run in progress: everything needed to go on sampling and to report,
/// serialisable as a whole for the event-driven engine (checkpoints: a
/// restored state continues the run bit for bit).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound(
    serialize = "D: Serialize, D::Tallies: Serialize",
    deserialize = "D: Deserialize<'de>, D::Tallies: Deserialize<'de>"
))]
pub struct RunState<D: Dynamics = Simulation> {
    /// Parameters, defaults resolved.
    pub params: Params,
    pub(super) lattice: Lattice,
    /// The Monte Carlo sweeps of the start, if any.
    #[serde(default)]
    pub(super) monte_carlo: Option<MonteCarloSummary>,
    /// The gas.
    pub sim: D,
    /// Tallies at switch-on.
    pub(super) on: D::Tallies,
    /// Kinetic plus stored energy at switch-on, J.
    pub(super) e_initial: f64,
    times: Vec<f64>,
    ode: Vec<f64>,
    /// Samples taken so far (rows of the trace after the first).
    next: usize,
    pub(super) trace: Vec<TraceRow>,
    /// Start of the steady-state window (s) and the tallies there.
    pub(super) window: Option<(f64, D::Tallies)>,
    /// Interval-averaged temperatures of the window.
    pub(super) steady: Vec<f64>,
    /// The window's `v_x`, a group per sample (aligned with `steady`), in
    /// segments so that the transient the stationarity test finds at the
    /// end is left out.
    pub(super) velocities: Option<SegmentedHistogram>,
    /// How the run was extended until steady (`params.t_max`).
    #[serde(default)]
    pub(super) extension: Extension,
    last: D::Tallies,
    last_t: f64,
    /// Wall-clock seconds spent on the run so far (all segments before a
    /// resume, and this process's building and equilibration).
    pub(super) wall_s: f64,
    /// The part of `wall_s` spent in the dynamics itself: building the
    /// gas, equilibrating, switching on, advancing between samples.
    pub(super) engine_wall_s: f64,
    /// Tallies when the structure was last measured.
    structure_at: D::Tallies,
    /// Working space of the structure measure (not part of the state).
    #[serde(skip)]
    structure: StructureScratch,
}

/// `params` validated, with a driving that has a steady state (δ < 3/2),
/// and resolved: what a steady-state run or a live gas starts from.
pub(crate) fn resolved_steady(params: &Params) -> Result<Params, RunError> {
    params.validate()?;
    if params.is_runaway_driving() {
        return Err(EngineError::UnstableDriving {
            delta: params.delta,
        }
        .into());
    }
    Ok(resolved(params))
}

/// Whether `sim` is the gas of `p`: its box, radius and number of disks,
/// and the settings switched on (restitution, TC duration, driving) those
/// that `p` switches on. The message names the values.
pub(crate) fn gas_of_params(sim: &Simulation, p: &Params) -> Result<(), String> {
    let (g, want) = (sim.geometry(), p.geometry());
    if g != want || sim.len() != p.n {
        return Err(format!(
            "its gas ({} disks, box {} m, radius {} m) is not the one of its parameters \
             ({} disks, box {} m, radius {} m)",
            sim.len(),
            g.side,
            g.radius,
            p.n,
            want.side,
            want.radius
        ));
    }
    let on = sim.settings();
    let want = Settings::new(p, 1.0);
    if on.restitution != want.restitution || on.t_c != want.t_c || on.driving != want.driving {
        return Err(format!(
            "its gas is switched on with restitution {}, TC duration {} s and driving {:?}, \
             its parameters say {}, {} s and {:?}",
            on.restitution, on.t_c, on.driving, want.restitution, want.t_c, want.driving
        ));
    }
    Ok(())
}

impl RunState<Simulation> {
    /// Builds, equilibrates and switches on the event-driven gas of
    /// `params`.
    pub fn start(params: &Params, progress: &mut dyn FnMut(Progress)) -> Result<Self, RunError> {
        let started = Instant::now();
        let params = resolved_steady(params)?;
        let (sim, start) = initial_simulation(&params)?;
        Self::start_with(params, start, sim, started, progress)
    }

    /// Checks a state read from a file (a checkpoint) before anything
    /// runs on it: its parameters by the rules of the command line
    /// ([`Params::validate`], and no driving without a stable state), the
    /// gas built for them (geometry, number of disks), the engine's own
    /// state ([`Simulation::check_state`]), and the run's schedule (sample
    /// times finite and increasing, the next one not past the last, a
    /// trace begun). The message names the value and the rule.
    pub fn check(&self) -> Result<(), String> {
        let p = &self.params;
        p.validate().map_err(|e| format!("its parameters: {e}"))?;
        if p.is_runaway_driving() {
            return Err(format!(
                "its driving exponent delta = {} is at or above 3/2 (no steady state)",
                p.delta
            ));
        }
        // (a run changes none of its settings; the window's live changes
        // make no checkpoints)
        gas_of_params(&self.sim, p)?;
        let on = self.sim.settings();
        // the limit switch-on set from the temperature then (the trace's
        // first row), and the gas below it, as a run that goes on is
        let limit = self
            .trace
            .first()
            .map(|row| Settings::new(p, row.temperature).runaway_limit);
        let t_now = self.sim.temperature();
        // (to round-off: the running and the summed kinetic energy)
        let same = limit.is_some_and(|l| (l - on.runaway_limit).abs() <= 1e-9 * l);
        let below = t_now <= on.runaway_limit;
        if !same || !below {
            return Err(format!(
                "its runaway limit {} or its temperature {t_now} is not one of a run started at \
                 T = {:?} (limit {:?})",
                on.runaway_limit,
                self.trace.first().map(|row| row.temperature),
                limit
            ));
        }
        self.sim.check_state()?;
        // readings of the engine's running sums: switch-on, then the last
        // sample and the last structure measurement, then now
        let now = self.sim.tallies();
        let readings = [
            ("switch-on", self.on, self.last),
            ("switch-on", self.on, self.structure_at),
            ("the last sample", self.last, now),
            ("the last structure measurement", self.structure_at, now),
        ];
        if let Some((name, _, _)) = readings.iter().find(|(_, a, b)| !a.precedes(b)) {
            return Err(format!(
                "its running sums at {name} are not an earlier reading of its engine's \
                 (a count larger, or a sum larger or not finite)"
            ));
        }
        let increasing = self.times.windows(2).all(|w| w[0] < w[1]);
        if !self.times.iter().all(|t| t.is_finite() && *t > 0.0) || !increasing {
            return Err("its sample times are not finite, positive and increasing".into());
        }
        if self.next > self.times.len() || self.trace.is_empty() {
            return Err(format!(
                "its next sample {} is past its {} sample times, or its trace is empty",
                self.next,
                self.times.len()
            ));
        }
        // Sample k (from 1) is at k·dt, or at the end where that is sooner
        // (an end the run has since extended past leaves its last sample
        // off the grid, earlier): never later.
        let dt = p.sample_interval();
        if let Some((k, &t)) = self
            .times
            .iter()
            .enumerate()
            .find(|&(k, &t)| t > ((k + 1) as f64 * dt).min(p.t_end))
        {
            return Err(format!(
                "its sample {} is at t = {t} s, past {} s (its sample interval {dt} s times {}, \
                 or its end {} s)",
                k + 1,
                ((k + 1) as f64 * dt).min(p.t_end),
                k + 1,
                p.t_end
            ));
        }
        let (after, before) = (
            self.next.checked_sub(1).map_or(0.0, |k| self.times[k]),
            self.times.get(self.next).copied().unwrap_or(f64::INFINITY),
        );
        let t = self.sim.time();
        if !(after <= t && t <= before) {
            return Err(format!(
                "its gas is at t = {t} s, outside its samples' interval [{after}, {before}] s"
            ));
        }
        if let Some(h) = &self.velocities {
            h.check()?;
        }
        if self.ode.len() != self.times.len() + 1 {
            return Err(format!(
                "it holds {} mean-field values for {} sample times",
                self.ode.len(),
                self.times.len()
            ));
        }
        Ok(())
    }

    /// As [`RunState::start`], for driving with δ ≥ 3/2 too, which has no
    /// steady state: the run follows the runaway itself (it ends where
    /// the temperature passes the runaway limit, [`EngineError::RunawayHeating`],
    /// or at `t_end`). `experiment::runaway` drives it.
    pub fn start_unstable(
        params: &Params,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Self, RunError> {
        let started = Instant::now();
        params.validate()?;
        let params = resolved(params);
        let (mut sim, start) = initial_simulation(&params)?;
        sim.allow_unstable_driving();
        Self::start_with(params, start, sim, started, progress)
    }
}

impl<D: Dynamics> RunState<D> {
    /// Equilibrates and switches on `sim`, the initial state of `params`
    /// (resolved), whose building began at `started` on the wall clock (the
    /// time until now counts as the engine's).
    pub fn start_with(
        params: Params,
        start: Start,
        mut sim: D,
        started: Instant,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Self, RunError> {
        equilibrate_and_switch_on(&mut sim, &params, progress)?;
        let engine_wall_s = started.elapsed().as_secs_f64();
        let geometry = params.geometry();
        let mf = params.mean_field();
        let unit = sim.energy_unit();
        let dt = params.sample_interval();
        let t_end = params.t_end;
        let samples = ((t_end / dt) - 1e-9).ceil().max(1.0) as usize;
        let times: Vec<f64> = (1..=samples).map(|k| (k as f64 * dt).min(t_end)).collect();
        let on = sim.tallies();
        let kinetic = sim.kinetic_energy();
        let e_initial = kinetic + sim.stored_energy();
        let t_start = kinetic / unit;
        let mut ode_times = vec![0.0];
        ode_times.extend_from_slice(&times);
        let ode = mf.solve(t_start, &ode_times);
        let mut structure = StructureScratch::default();
        let mut trace = Vec::with_capacity(samples + 1);
        trace.push(TraceRow {
            t: 0.0,
            temperature: t_start,
            collisions: 0,
            t_mf_ode: ode[0],
            t_interval: t_start,
            crystal_fraction: Some(structure.crystal(&sim, geometry)),
            kinetic_energy: kinetic,
            dissipated: 0.0,
            injected: 0.0,
        });
        let window = (params.transient_time() <= 0.0).then_some((0.0, on));
        Ok(RunState {
            params,
            lattice: start.lattice,
            monte_carlo: start.monte_carlo,
            sim,
            on,
            e_initial,
            times,
            ode,
            next: 0,
            trace,
            window,
            steady: Vec::new(),
            velocities: None,
            extension: Extension {
                requested_t_end: t_end,
                capped: false,
            },
            last: on,
            last_t: 0.0,
            wall_s: started.elapsed().as_secs_f64(),
            engine_wall_s,
            structure_at: on,
            structure,
        })
    }

    /// Simulated time after switch-on, s.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// The parameters as the run was asked for: `params` with the `t_end`
    /// requested, where the run has extended itself past it (`t_max`).
    pub fn params_as_asked(&self) -> Params {
        let mut p = self.params.clone();
        if p.t_max.is_some() && self.extension.requested_t_end > 0.0 {
            p.t_end = self.extension.requested_t_end;
        }
        p
    }

    /// The parameters, the engine and its sums at switch-on: the gas
    /// without the protocol ([`crate::experiment::live_gas::LiveGas`]).
    pub fn into_gas(self) -> (Params, D, D::Tallies) {
        (self.params, self.sim, self.on)
    }

    /// Time of the next sample, if any is left.
    pub fn next_sample_time(&self) -> Option<f64> {
        self.times.get(self.next).copied()
    }

    /// The disks now.
    pub fn current(&self) -> GasState {
        self.sim.state()
    }

    /// Collisions since switch-on.
    pub fn collisions(&self) -> u64 {
        D::collisions(&(self.sim.tallies() - self.on))
    }

    /// Whether every sample has been taken.
    pub fn is_done(&self) -> bool {
        self.next >= self.times.len()
    }

    /// The trace so far.
    pub fn trace(&self) -> &[TraceRow] {
        &self.trace
    }

    /// Adds wall-clock time spent on this run elsewhere, s.
    pub fn add_wall_time(&mut self, seconds: f64) {
        self.wall_s += seconds;
    }

    /// Advances to the next sample time and records it: a row of the
    /// trace, and inside the window the interval average of T, the
    /// histogram of `v_x` and its moments.
    pub fn step(&mut self) -> Result<(), RunError> {
        let Some(&t) = self.times.get(self.next) else {
            return Ok(());
        };
        let k = self.next;
        let geometry = self.params.geometry();
        let sim = &mut self.sim;
        let clock = Instant::now();
        sim.advance_to(t)?;
        self.engine_wall_s += clock.elapsed().as_secs_f64();
        let unit = sim.energy_unit();
        let now = sim.tallies();
        let since_last = D::energy_sums(&(now - self.last));
        let since_on = D::energy_sums(&(now - self.on));
        let t_now = sim.time();
        let t_interval = since_last.energy_time / ((t_now - self.last_t) * unit);
        let collided = D::collisions(&(now - self.structure_at));
        let n = self.params.n as u64;
        let crystal_fraction =
            if k + 1 == self.times.len() || collided >= STRUCTURE_COLLISIONS_PER_DISK * n {
                self.structure_at = now;
                Some(self.structure.crystal(sim, geometry))
            } else {
                None
            };
        // One pass over the disks: the kinetic energy summed afresh (the
        // engine's running sum differs by round-off), and inside the window
        // the histogram and moments of v_x.
        let in_window = self.window.is_some();
        if in_window && self.velocities.is_none() {
            // Its range from the temperature at the window's first sample.
            let w = HISTOGRAM_HALF_WIDTH * sim.temperature().sqrt() * self.params.v_r;
            self.velocities = Some(SegmentedHistogram::new(-w, w, HISTOGRAM_BINS));
        }
        let mut v2 = 0.0;
        match (&mut self.velocities, in_window) {
            (Some(segments), true) => {
                let (h, moments) = segments.start_group();
                for v in sim.velocities() {
                    v2 += v[0] * v[0] + v[1] * v[1];
                    h.add(v[0]);
                    moments.add(v[0]);
                }
            }
            _ => {
                for v in sim.velocities() {
                    v2 += v[0] * v[0] + v[1] * v[1];
                }
            }
        }
        // As `Dynamics::kinetic_energy` sums it, in the same order.
        let kinetic = 0.5 * self.params.m * v2;
        self.trace.push(TraceRow {
            t,
            temperature: kinetic / unit,
            collisions: D::collisions(&(now - self.on)),
            t_mf_ode: self.ode[k + 1],
            t_interval,
            crystal_fraction,
            kinetic_energy: kinetic,
            dissipated: since_on.dissipated,
            injected: since_on.injected,
        });
        let t_end = self.params.t_end;
        if in_window {
            self.steady.push(t_interval);
        } else if t >= self.params.transient_time() - 1e-12 * t_end {
            self.window = Some((t, now));
        }
        self.last = now;
        self.last_t = t_now;
        self.next += 1;
        Ok(())
    }

    /// Where the run extends until steady (`params.t_max`) and its window
    /// fails its stationarity test at the end, lengthens the run by a
    /// chunk: to [`EXTENSION_FACTOR`] times its length, or to the transient
    /// plus [`WINDOW_TAUS`] integrated autocorrelation times (with a
    /// margin) where that is longer, within `t_max`; the new samples
    /// continue at `k·dt`. Returns whether it did; a run already at its
    /// cap is marked capped.
    fn extend_if_unsteady(&mut self) -> bool {
        let Some(t_max) = self.params.t_max else {
            return false;
        };
        if !self.params.is_stationary() {
            return false;
        }
        let verdict = stationarity(&self.steady);
        if verdict.is_some_and(|v| v.stationary) {
            self.extension.capped = false;
            return false;
        }
        let t_end = self.params.t_end;
        if t_end >= t_max * (1.0 - 1e-12) {
            self.extension.capped = true;
            return false;
        }
        let dt = self.params.sample_interval();
        let start = self.window.map_or(self.params.transient_time(), |w| w.0);
        let by_tau = verdict.map_or(0.0, |v| {
            let needed = v.transient_samples as f64 + EXTENSION_MARGIN * WINDOW_TAUS * v.tau_int;
            start + needed * dt
        });
        let wanted = (EXTENSION_FACTOR * t_end).max(by_tau);
        // on the grid of samples, within the cap
        let new_end = ((wanted / dt - TIME_TOLERANCE).ceil() * dt).min(t_max);
        let first = self.times.len() + 1;
        let last = ((new_end / dt) - TIME_TOLERANCE).ceil().max(first as f64) as usize;
        self.times
            .extend((first..=last).map(|k| (k as f64 * dt).min(new_end)));
        self.params.t_end = new_end;
        let mut ode_times = vec![0.0];
        ode_times.extend_from_slice(&self.times);
        self.ode = self
            .params
            .mean_field()
            .solve(self.trace[0].temperature, &ode_times);
        true
    }

    /// Runs to the end: every sample, and each observer at the times of
    /// its [`Schedule`] (frames that fall between samples at their own
    /// times; checkpoints after the sample that reaches theirs). Instants
    /// are `k·dt` with an integer `k` (never sums of `dt`, which drift), so
    /// a resumed run hits the same instants as an uninterrupted one.
    pub fn drive(
        &mut self,
        observers: &mut [&mut dyn Observer<D>],
        progress: &mut dyn FnMut(Progress),
    ) -> Result<(), RunError> {
        let started = Instant::now();
        let tol = TIME_TOLERANCE;
        let index_after = |dt: f64, t: f64| (t / dt + tol).floor() as u64 + 1;
        // A fresh run (no sample yet) also sees the instant t = 0.
        let fresh = self.next == 0;
        let mut due: Vec<u64> = observers
            .iter()
            .map(|o| match o.schedule() {
                Schedule::Instants(_) if fresh => 0,
                s => index_after(s.interval(), self.time()),
            })
            .collect();
        let result = (|| -> Result<(), RunError> {
            loop {
                // Instants before the next sample (or the end), in order.
                loop {
                    // the end moves when the run extends itself
                    let t_end = self.params.t_end;
                    let next_sample = self.next_sample_time().unwrap_or(t_end);
                    let earliest = observers
                        .iter()
                        .enumerate()
                        .filter_map(|(k, o)| match o.schedule() {
                            Schedule::Instants(dt) => {
                                let t = due[k] as f64 * dt;
                                let in_reach = t <= next_sample + tol * dt && t <= t_end + tol * dt;
                                in_reach.then_some((t, k))
                            }
                            Schedule::AfterSamples(_) => None,
                        })
                        .min_by(|a, b| a.0.total_cmp(&b.0));
                    let Some((t, k)) = earliest else { break };
                    let clock = Instant::now();
                    self.sim.advance_to(t.min(t_end))?;
                    self.engine_wall_s += clock.elapsed().as_secs_f64();
                    observers[k].observe(self, started.elapsed().as_secs_f64())?;
                    due[k] += 1;
                }
                if self.is_done() {
                    if self.extend_if_unsteady() {
                        continue;
                    }
                    return Ok(());
                }
                self.step()?;
                progress(Progress::Running(self.time()));
                for k in 0..observers.len() {
                    if let Schedule::AfterSamples(dt) = observers[k].schedule()
                        && self.time() >= due[k] as f64 * dt - tol * dt
                    {
                        for o in observers.iter_mut() {
                            o.flush()?;
                        }
                        observers[k].observe(self, started.elapsed().as_secs_f64())?;
                        due[k] = index_after(dt, self.time());
                    }
                }
            }
        })();
        self.wall_s += started.elapsed().as_secs_f64();
        for o in observers.iter_mut() {
            o.flush()?;
        }
        result
    }
}

/// Runs `params` through the protocol with the event-driven engine and
/// measures.
pub fn run(params: &Params, progress: &mut dyn FnMut(Progress)) -> Result<RunOutput, RunError> {
    let mut state = RunState::start(params, progress)?;
    state.drive(&mut [], progress)?;
    Ok(state.finish())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Preset;

    /// A run of 100 disks of the Fig. 3 gas after two samples.
    fn running() -> RunState {
        let p = Params {
            n: 100,
            t_end: 0.4,
            ..Preset::find("fig3").unwrap().params()
        };
        let mut state = RunState::start(&p, &mut |_| {}).unwrap();
        state.step().unwrap();
        state.step().unwrap();
        state
    }

    #[test]
    fn a_run_state_passes_its_check_and_each_forged_part_fails_it() {
        let state = running();
        assert_eq!(state.check(), Ok(()));

        // a sample beyond k·dt: a run would advance towards it for ever
        let mut forged = running();
        let last = forged.times.len() - 1;
        forged.times[last] = 9e306;
        let reason = forged.check().unwrap_err();
        assert!(reason.contains(&format!("sample {}", last + 1)), "{reason}");

        // the gas outside its samples' interval
        let mut forged = running();
        forged.next = 0;
        let reason = forged.check().unwrap_err();
        assert!(reason.contains("outside its samples' interval"), "{reason}");

        // a switch-on reading ahead of the engine's counts (its differences
        // would overflow)
        let mut forged = running();
        forged.on.counts.collisions = u64::MAX;
        let reason = forged.check().unwrap_err();
        assert!(reason.contains("running sums at switch-on"), "{reason}");

        let mut forged = running();
        forged.last.energy_time = f64::NAN;
        let reason = forged.check().unwrap_err();
        assert!(reason.contains("running sums"), "{reason}");
    }
}
