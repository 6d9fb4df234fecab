//! The engine with everything the window measures around it: the gas, its
//! steady-state window ([`LiveWindow`]), the temperature history and the
//! cluster measure; it applies [`SimCommand`]s and makes [`Snapshot`]s.
//! The simulation thread drives it; tests drive it directly.

use std::time::{Duration, Instant};

use super::simulation_thread::SimCommand;
use super::snapshot::{EngineSettings, HISTORY, Snapshot, Status, VelocityDistribution};
use crate::analysis::alpha_method::{DECLARED, LAYOUT_BIN, layout_centers};
use crate::analysis::stationarity::Stationarity;
use crate::analysis::structure::{HexaticOrder, crystalline_fraction};
use crate::experiment::live_window::LiveWindow;
use crate::experiment::report::layout_counts;
use crate::experiment::run::{equilibrate_and_switch_on, initial_simulation, resolved};
use crate::physics::settings::Settings;
use crate::physics::{GasState, Params, Simulation};
use crate::picture::{self, ColorMode};

/// A time series of at most [`HISTORY`] points: when full, every other
/// point is dropped and points are kept at half the rate from then on.
#[derive(Clone, Debug, Default)]
struct Series {
    points: Vec<[f64; 2]>,
    /// Keep one point of this many.
    stride: usize,
    /// Points offered since the last one kept.
    skip: usize,
}

impl Series {
    fn push(&mut self, point: [f64; 2]) {
        let stride = self.stride.max(1);
        if self.skip == 0 {
            self.points.push(point);
            if self.points.len() >= HISTORY {
                let kept: Vec<[f64; 2]> = self.points.iter().step_by(2).copied().collect();
                self.points = kept;
                self.stride = 2 * stride;
            }
        }
        self.skip = (self.skip + 1) % self.stride.max(1);
    }

    fn clear(&mut self) {
        *self = Series::default();
    }
}

/// The engine with everything the window needs around it; driven by
/// [`run`] on its own thread, and directly by tests.
pub struct Worker {
    params: Params,
    pub(super) sim: Option<Simulation>,
    status: Status,
    paused: bool,
    pub(super) speed: Option<f64>,
    color_mode: ColorMode,
    history: Series,
    measure_clusters: bool,
    clusters: Series,
    crystalline: Option<f64>,
    hexatic: HexaticOrder,
    change: [f64; 2],
    /// The steady-state window since the last change, sampled at the
    /// run's instants.
    window: LiveWindow<Simulation>,
    rate_clock: (Instant, u64, f64),
    /// Tallies at switch-on (the counters shown start there).
    on: crate::physics::Tallies,
    collisions_per_s: f64,
    real_time_factor: f64,
    refusal: Option<(u64, String)>,
    /// The velocity distribution with its fit, and when it was made (a fit
    /// is remade at most every [`DISTRIBUTION_EVERY`]).
    distribution: Option<(Instant, VelocityDistribution)>,
    /// Simulated time not to run past (the slowest other side of the
    /// compare view plus one slice), s.
    pub(super) limit: f64,
    /// Simulated time to pause at ([`SimCommand::StopAt`]), s.
    stop_at: f64,
    /// Snapshots made so far (large gases measure their clusters with
    /// every k-th).
    snapshots_taken: u64,
}

/// Most disks whose crystalline fraction is measured with every snapshot;
/// a larger gas is measured with every k-th snapshot only (k = N over this,
/// rounded up), so that the measure stays a small part of the thread's time.
pub const CLUSTER_DISKS_PER_SNAPSHOT: usize = 131_072;

/// The velocity distribution's fit is remade at most this often.
pub const DISTRIBUTION_EVERY: Duration = Duration::from_millis(250);

impl Worker {
    /// A worker for `params`; the gas is built on the first [`Worker::reset`].
    pub fn new(params: Params) -> Self {
        Worker {
            params: params.clone(),
            sim: None,
            status: Status::Paused,
            paused: false,
            speed: None,
            color_mode: ColorMode::Uniform,
            history: Series::default(),
            measure_clusters: false,
            clusters: Series::default(),
            crystalline: None,
            hexatic: HexaticOrder::default(),
            change: [0.0, 0.0],
            window: LiveWindow::new(&resolved(&params), 0.0),
            rate_clock: (Instant::now(), 0, 0.0),
            on: crate::physics::Tallies::default(),
            collisions_per_s: 0.0,
            real_time_factor: 0.0,
            refusal: None,
            distribution: None,
            limit: f64::INFINITY,
            stop_at: f64::INFINITY,
            snapshots_taken: 0,
        }
    }

    /// Parameters in force.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The engine, once built.
    pub fn simulation(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    /// Running, paused or failed.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// Builds the gas anew from the parameters: lattice, Maxwellian,
    /// elastic equilibration, switch-on.
    pub fn reset(&mut self) {
        self.reset_to(self.params.clone());
    }

    /// Builds the gas of `params` (validated) and makes them the
    /// parameters in force. If the new gas cannot be built (a packing the
    /// lattice cannot hold), the old gas and its parameters stay and the
    /// failure is shown.
    fn reset_to(&mut self, new: Params) {
        let params = resolved(&new);
        let built = initial_simulation(&params).and_then(|(mut sim, _)| {
            equilibrate_and_switch_on(&mut sim, &params, &mut |_| {})?;
            Ok(sim)
        });
        match built {
            Ok(sim) => {
                self.params = new;
                self.history.clear();
                self.clusters.clear();
                self.crystalline = None;
                self.change = [0.0, sim.temperature()];
                self.reset_distribution();
                self.on = sim.tallies();
                self.rate_clock = (Instant::now(), self.on.counts.collisions, 0.0);
                self.sim = Some(sim);
                self.status = if self.paused {
                    Status::Paused
                } else {
                    Status::Running
                };
                self.record();
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    pub(super) fn fail(&mut self, message: String) {
        self.paused = true;
        self.status = Status::Failed(message);
    }

    /// Refuses a command: the gas runs on as it was, and the window shows
    /// `message`.
    fn refuse(&mut self, message: String) {
        let number = self.refusal.as_ref().map_or(1, |(k, _)| k + 1);
        self.refusal = Some((number, message));
    }

    /// A new steady-state window, opening the run's transient after the
    /// last change.
    fn reset_distribution(&mut self) {
        self.window = LiveWindow::new(&resolved(&self.params), self.change[0]);
        self.distribution = None;
    }

    /// Applies one command. Returns `false` for [`SimCommand::Quit`].
    pub fn apply(&mut self, command: SimCommand) -> bool {
        match command {
            SimCommand::SetLive(field, value) => match field.parameter().check(value) {
                Ok(()) => {
                    field.set(&mut self.params, value);
                    self.update_settings();
                }
                Err(e) => self.refuse(format!("refused: {e}")),
            },
            SimCommand::SetPaused(p) => {
                self.paused = p;
                if !matches!(self.status, Status::Failed(_)) && self.sim.is_some() {
                    self.status = if p { Status::Paused } else { Status::Running };
                }
                if !p && matches!(self.status, Status::Failed(_)) {
                    // resuming after a failure needs a reset
                    self.paused = true;
                }
            }
            SimCommand::Step => {
                self.paused = true;
                if self.sim.is_some() && !matches!(self.status, Status::Failed(_)) {
                    self.status = Status::Paused;
                    let dt = self.step_length();
                    let t = self.sim.as_ref().map_or(0.0, |s| s.time());
                    self.advance_to(t + dt);
                }
            }
            SimCommand::Reset(p) => match p.validate() {
                Ok(()) => self.reset_to(*p),
                Err(e) => self.refuse(format!(
                    "Reset refused: {e}; the gas runs on with its parameters"
                )),
            },
            SimCommand::SetSpeed(s) => self.speed = s.filter(|v| v.is_finite() && *v > 0.0),
            SimCommand::SetColorMode(m) => self.color_mode = m,
            SimCommand::SetClusterMeasure(on) => {
                self.measure_clusters = on;
                if !on {
                    self.crystalline = None;
                }
            }
            SimCommand::StopAt(t) => self.stop_at = t,
            SimCommand::Quit => return false,
        }
        true
    }

    /// Applies the settings of the parameters in force to the running gas.
    fn update_settings(&mut self) {
        if let Some(sim) = &mut self.sim {
            sim.apply(&Settings::new(&self.params, sim.temperature()));
        }
        self.parameters_changed();
    }

    fn parameters_changed(&mut self) {
        if let Some(sim) = &self.sim {
            self.change = [sim.time(), sim.temperature()];
        }
        self.reset_distribution();
    }

    /// One driving period, or one mean free time without driving.
    fn step_length(&self) -> f64 {
        if self.params.h_dr > 0.0 {
            1.0 / self.params.f_dr
        } else {
            let t = self
                .sim
                .as_ref()
                .map_or(1.0, |s| s.temperature())
                .max(1e-12);
            1.0 / self.params.mean_field().collision_frequency(t)
        }
    }

    /// The most simulated time one call of [`Worker::run_for`] advances:
    /// ten driving periods (or mean free times).
    pub(super) fn slice(&self) -> f64 {
        10.0 * self.step_length()
    }

    /// Whether the worker waits for the other sides of the compare view.
    pub fn is_held(&self) -> bool {
        self.sim
            .as_ref()
            .is_some_and(|s| self.is_running() && s.time() >= self.limit)
    }

    /// Whether time should pass.
    pub fn is_running(&self) -> bool {
        !self.paused && self.sim.is_some() && !matches!(self.status, Status::Failed(_))
    }

    /// Advances the gas to `t`, stopping at each of the window's sample
    /// instants on the way (which leaves the trajectory as it is).
    fn advance_to(&mut self, t: f64) {
        let Some(sim) = &mut self.sim else { return };
        let mut result = Ok(());
        while result.is_ok() && self.window.next_instant() <= t {
            result = sim.advance_to(self.window.next_instant());
            if result.is_ok() {
                self.window.sample(sim);
            }
        }
        if let Err(e) = result.and_then(|()| sim.advance_to(t)) {
            let message = e.to_string();
            self.fail(message);
            return;
        }
        self.record();
    }

    /// Runs the gas for about `budget` of wall-clock time, as fast as
    /// allowed by the speed setting (`elapsed`: wall time since the last
    /// call, for real-time pacing).
    pub fn run_for(&mut self, budget: Duration, elapsed: Duration) {
        if !self.is_running() {
            return;
        }
        let sim = self.sim.as_ref().expect("running");
        let t0 = sim.time();
        let target = match self.speed {
            Some(speed) => t0 + speed * elapsed.as_secs_f64().min(0.1),
            None => {
                // aim at `budget` of work from the recent collision rate
                // (the running temperature: a sum over the disks here cost
                // the thread a pass over 64 MB per slice at 10⁶ disks)
                let per_second = self.collisions_per_s.max(1e5);
                let n = self.params.n as f64;
                let rate = self
                    .params
                    .mean_field()
                    .collision_frequency(sim.running_temperature().max(1e-300))
                    * n
                    / 2.0;
                let dt = per_second * budget.as_secs_f64() / rate.max(1e-300);
                t0 + dt.clamp(1e-9, 1.0)
            }
        };
        // at most ten driving periods (or mean free times) per chunk, so
        // commands are read and snapshots published often
        let chunk = target
            .min(t0 + self.slice())
            .min(self.limit)
            .min(self.stop_at);
        if chunk > t0 {
            self.advance_to(chunk);
        }
        if self.sim.as_ref().is_some_and(|s| s.time() >= self.stop_at) && self.is_running() {
            self.paused = true;
            self.status = Status::Paused;
            self.refresh_distribution();
        }
    }

    fn record(&mut self) {
        let Some(sim) = &self.sim else { return };
        // The temperature from the engine's running kinetic energy, not a
        // sum over all disks (this runs after every slice of simulation).
        self.history.push([sim.time(), sim.running_temperature()]);
        // rates
        let now = Instant::now();
        let (since, collisions, sim_time) = self.rate_clock;
        let wall = now.duration_since(since).as_secs_f64();
        if wall > 0.5 {
            let c = sim.tallies().counts.collisions;
            self.collisions_per_s = c.saturating_sub(collisions) as f64 / wall;
            self.real_time_factor = (sim.time() - sim_time).max(0.0) / wall;
            self.rate_clock = (now, c, sim.time());
        }
    }

    /// The stationarity test of the steady-state window since the last
    /// change.
    fn steady_since_change(&self) -> Option<Stationarity> {
        self.window.verdict()
    }

    /// Makes the next snapshot's velocity distribution and fit afresh
    /// however recent the last (for scripts and tests that need the same
    /// picture whatever the wall clock did).
    pub fn refresh_distribution(&mut self) {
        self.distribution = None;
    }

    /// The velocity distribution and its fit, remade at most every
    /// [`DISTRIBUTION_EVERY`].
    fn distribution(&mut self) -> Option<VelocityDistribution> {
        let fresh = self
            .distribution
            .as_ref()
            .is_some_and(|(made, _)| made.elapsed() < DISTRIBUTION_EVERY);
        if !fresh {
            self.distribution = self.make_distribution().map(|d| (Instant::now(), d));
        }
        self.distribution.as_ref().map(|(_, d)| d.clone())
    }

    /// The window's distribution of `v_x` over its rms in the declared
    /// method's layout, and its fit: the run's `alpha`.
    fn make_distribution(&self) -> Option<VelocityDistribution> {
        let (h, moments, window) = self.window.velocities()?;
        let counts = match self.window.scaled() {
            // a cooling gas: each instant over its own rms
            Some(scaled) => scaled.counts().iter().map(|&c| c as f64).collect(),
            None => layout_counts(&h, moments.summary()?.variance)?,
        };
        let total: f64 = counts.iter().sum();
        let fit = DECLARED.fit_layout(&layout_centers(), &counts);
        Some(VelocityDistribution {
            centers: layout_centers(),
            density: counts.iter().map(|c| c / (total * LAYOUT_BIN)).collect(),
            counts,
            samples: h.total(),
            window,
            per_instant: self.window.scaled().is_some(),
            fit,
        })
    }

    /// A snapshot that carries only the parameters and the status (no
    /// disks): for a failure before any gas was built, or one in building a
    /// snapshot.
    pub fn failure_snapshot(&self) -> Snapshot {
        Snapshot {
            params: self.params.clone(),
            gas: GasState {
                side: self.params.side(),
                radius: self.params.a,
                ..GasState::default()
            },
            temperature: 0.0,
            color_values: Vec::new(),
            color_mode: self.color_mode,
            collisions: 0,
            tc_activations: 0,
            collisions_per_s: 0.0,
            real_time_factor: 0.0,
            history: Vec::new(),
            crystalline_fraction: None,
            clusters: Vec::new(),
            change: [0.0, 0.0],
            steady: None,
            window_opens_at: self.window.opens_at(),
            distribution: None,
            status: self.status.clone(),
            engine: EngineSettings {
                restitution: self.params.r,
                delta: None,
                kick_std: None,
            },
            refusal: self.refusal.clone(),
        }
    }

    /// The snapshot of the present state.
    pub fn snapshot(&mut self) -> Option<Snapshot> {
        self.snapshot_into(None)
    }

    /// The snapshot of the present state, in the memory of `spent`, a
    /// snapshot the window has done with (no allocation once the sizes are
    /// reached). The gas carries positions, and velocities only in the
    /// speed colour mode: the window draws disks, and the colours come as
    /// values.
    pub fn snapshot_into(&mut self, spent: Option<Snapshot>) -> Option<Snapshot> {
        if self.sim.is_none() {
            // nothing built yet: only a failure has something to show
            return matches!(self.status, Status::Failed(_)).then(|| self.failure_snapshot());
        }
        let distribution = self.distribution();
        let steady = self.steady_since_change();
        let sim = self.sim.as_ref().expect("built");
        let mut s = spent.unwrap_or_else(|| self.failure_snapshot());
        let g = sim.geometry();
        s.gas.side = g.side;
        s.gas.radius = g.radius;
        s.gas.time = sim.time();
        sim.positions_into(&mut s.gas.positions);
        s.gas.velocities.clear();
        if self.color_mode == ColorMode::Speed {
            sim.velocities_into(&mut s.gas.velocities);
        }
        // the hexatic order once, for the cluster measure and the colours
        self.snapshots_taken += 1;
        let every = s
            .gas
            .positions
            .len()
            .div_ceil(CLUSTER_DISKS_PER_SNAPSHOT)
            .max(1) as u64;
        let clusters_due = self.measure_clusters && self.snapshots_taken.is_multiple_of(every);
        let structure = clusters_due || self.color_mode == ColorMode::Structure;
        if structure {
            let q6 = self
                .hexatic
                .compute(&s.gas.positions, s.gas.side, s.gas.diameter());
            if clusters_due {
                let f = crystalline_fraction(q6);
                self.crystalline = Some(f);
                if self
                    .clusters
                    .points
                    .last()
                    .is_none_or(|p| p[0] < s.gas.time)
                {
                    self.clusters.push([s.gas.time, f]);
                }
            }
        }
        if self.color_mode == ColorMode::Structure {
            s.color_values.clear();
            s.color_values.extend_from_slice(self.hexatic.values());
        } else {
            s.color_values = picture::color_values(&s.gas, self.color_mode);
        }
        let since_on = (sim.tallies() - self.on).counts;
        // a side paused at its --until instant shows the rates it ran at
        let running = self.is_running() || sim.time() >= self.stop_at;
        s.params.clone_from(&self.params);
        s.temperature = sim.running_temperature();
        s.color_mode = self.color_mode;
        s.collisions = since_on.collisions;
        s.tc_activations = since_on.tc_activations;
        s.collisions_per_s = if running { self.collisions_per_s } else { 0.0 };
        s.real_time_factor = if running { self.real_time_factor } else { 0.0 };
        s.history.clone_from(&self.history.points);
        s.crystalline_fraction = self.crystalline;
        s.clusters.clone_from(&self.clusters.points);
        s.change = self.change;
        s.steady = steady;
        s.window_opens_at = self.window.opens_at();
        s.distribution = distribution;
        s.status.clone_from(&self.status);
        s.engine = EngineSettings::of(&sim.settings());
        s.refusal.clone_from(&self.refusal);
        Some(s)
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::physics::Preset;
    use crate::physics::live::LiveField;

    /// The fig3 gas of 100 disks: quick, and driven to a steady state.
    pub(in crate::app) fn small() -> Params {
        Params {
            n: 100,
            ..Preset::find("fig3").unwrap().params()
        }
    }

    #[test]
    fn the_windows_distribution_and_verdict_are_the_runs_whatever_the_slices() {
        // the fig3 gas with its window opening at 0.5 s and samples every
        // 0.01 s, advanced in slices that are no sample instants
        let p = Params {
            transient: Some(0.5),
            sample: Some(0.01),
            ..small()
        };
        let mut w = Worker::new(p.clone());
        w.reset();
        let mut t = 0.0;
        for k in 0..400 {
            t += 0.0037 * (1 + k % 7) as f64;
            w.advance_to(t);
        }
        assert!(matches!(w.status, Status::Running), "{:?}", w.status);
        let end = w.window.last_sampled().expect("window samples");
        assert!(end > 5.0 && end <= t, "{end} {t}");
        let d = w.make_distribution().expect("a distribution");
        let verdict = w.steady_since_change().expect("a verdict");
        // the run that ends at the window's last instant
        let run = crate::experiment::run::run(&Params { t_end: end, ..p }, &mut |_| {}).unwrap();
        let alpha = run.report.alpha.as_ref().expect("the run's fit");
        let fit = d.fit.expect("the window's fit");
        assert_eq!((fit.alpha, fit.b, fit.f0), (alpha.alpha, alpha.b, alpha.f0));
        let evidence = run.report.steady_state.expect("the run's evidence");
        assert_eq!(verdict.drift_z, evidence.drift_z);
        assert_eq!(verdict.stationary, evidence.stationary);
        assert_eq!(
            d.samples,
            run.histogram.as_ref().map_or(0, |h| h.total()),
            "velocities in the window"
        );
        assert!((d.window[0] - evidence.histogram_from_s.unwrap() + 0.01).abs() < 1e-9);
        assert_eq!(d.window[1], end);
    }

    #[test]
    fn a_worker_told_to_stop_at_an_instant_pauses_there_with_its_distribution_remade() {
        let mut w = Worker::new(Params {
            transient: Some(0.2),
            sample: Some(0.01),
            ..small()
        });
        w.reset();
        w.apply(SimCommand::StopAt(1.234));
        for _ in 0..10_000 {
            w.run_for(Duration::from_millis(1), Duration::from_millis(1));
            let _ = w.snapshot();
        }
        let s = w.snapshot().unwrap();
        assert_eq!(s.gas.time, 1.234);
        assert_eq!(s.status, Status::Paused);
        let d = s.distribution.expect("a distribution");
        assert!((d.window[1] - 1.23).abs() < 1e-12, "{:?}", d.window);
    }

    #[test]
    fn commands_apply_in_order_and_live_changes_reach_the_engine() {
        let mut w = Worker::new(small());
        w.reset();
        assert_eq!(w.status(), &Status::Running);
        for c in [
            SimCommand::SetLive(LiveField::Restitution, 0.5),
            SimCommand::SetLive(LiveField::Restitution, 0.8),
            SimCommand::SetLive(LiveField::Delta, 0.5),
            SimCommand::SetLive(LiveField::DrivingRate, 2.0),
        ] {
            assert!(w.apply(c));
        }
        let sim = w.simulation().unwrap();
        assert_eq!(sim.settings().restitution, 0.8);
        let d = sim.settings().driving.unwrap();
        assert_eq!(d.delta, 0.5);
        let expected = Params {
            r: 0.8,
            delta: 0.5,
            h_dr: 2.0,
            ..small()
        };
        assert_eq!(d.kick_std, expected.kick_std());
        assert!(!w.apply(SimCommand::Quit));
    }

    #[test]
    fn the_cluster_measure_is_taken_only_while_asked_for_and_is_near_zero_in_a_dilute_gas() {
        let mut w = Worker::new(Params { n: 400, ..small() });
        w.reset();
        let s = w.snapshot().unwrap();
        assert_eq!(s.crystalline_fraction, None);
        assert!(s.clusters.is_empty());
        w.apply(SimCommand::SetClusterMeasure(true));
        let mut times = Vec::new();
        for _ in 0..5 {
            w.run_for(Duration::from_millis(2), Duration::from_millis(2));
            let s = w.snapshot().unwrap();
            // the same disks measured by the stand-alone function
            let q6 = crate::analysis::structure::local_hexatic_order(
                &s.gas.positions,
                s.gas.side,
                s.gas.diameter(),
            );
            assert_eq!(s.crystalline_fraction, Some(crystalline_fraction(&q6)));
            times.push(s.gas.time);
            assert_eq!(s.clusters.last().map(|p| p[0]), Some(s.gas.time));
        }
        // ν = 0.34 just after switch-on is a liquid: hardly a disk with
        // six well-placed neighbours
        let s = w.snapshot().unwrap();
        let f = s.crystalline_fraction.unwrap();
        assert!((0.0..0.05).contains(&f), "crystalline fraction {f}");
        assert!(
            s.clusters.windows(2).all(|p| p[0][0] < p[1][0]),
            "one point per moment"
        );
        w.apply(SimCommand::Reset(Box::new(small())));
        assert!(
            w.snapshot().unwrap().clusters.len() <= 1,
            "a reset starts the series again"
        );
        w.apply(SimCommand::SetClusterMeasure(false));
        assert_eq!(w.snapshot().unwrap().crystalline_fraction, None);
    }

    #[test]
    fn the_window_tests_the_steady_state_since_the_last_change() {
        let mut w = Worker::new(small());
        w.reset();
        let steps = |w: &mut Worker, k: usize| {
            for _ in 0..k {
                w.apply(SimCommand::Step);
            }
        };
        // the window opens after the run's transient, 5 mean-field
        // relaxation times (10 s for fig3), and is sampled every t_end/1000
        let floor = 5.0 / small().mean_field().relaxation_rate().unwrap();
        assert!((5.0..20.0).contains(&floor), "{floor}");
        assert_eq!(
            w.snapshot().unwrap().window_opens_at,
            (floor / 0.4).ceil() * 0.4
        );
        steps(&mut w, 200);
        assert_eq!(w.snapshot().unwrap().steady, None, "within the floor");
        steps(&mut w, ((floor + 45.0 * 0.4) * small().f_dr) as usize);
        let s = w
            .snapshot()
            .unwrap()
            .steady
            .expect("tested after the floor");
        assert!(s.samples >= 40, "{s:?}");
        assert!(s.blocking.mean > 0.0);
        // a change starts the wait again
        w.apply(SimCommand::SetLive(LiveField::Restitution, 0.8));
        steps(&mut w, 10);
        assert_eq!(w.snapshot().unwrap().steady, None);
    }

    #[test]
    fn runaway_driving_is_reported_and_pauses() {
        let mut w = Worker::new(small());
        w.reset();
        w.apply(SimCommand::SetLive(LiveField::Delta, 2.0));
        w.run_for(Duration::from_millis(5), Duration::from_millis(5));
        match w.status() {
            Status::Failed(m) => assert!(m.contains("3/2"), "{m}"),
            s => panic!("{s:?}"),
        }
        assert!(!w.is_running());
        // resuming does not run a failed simulation; a reset does
        w.apply(SimCommand::SetPaused(false));
        assert!(!w.is_running());
        w.apply(SimCommand::SetLive(LiveField::Delta, 1.0));
        w.apply(SimCommand::Reset(Box::new(small())));
        w.apply(SimCommand::SetPaused(false));
        assert!(w.is_running());
    }

    #[test]
    fn a_gas_that_cannot_be_built_is_reported_and_the_old_one_stays() {
        // nu = 0.8 passes validation (below close packing) but no lattice
        // of 100 disks fits: the failure must reach the window
        let dense = Params { nu: 0.8, ..small() };
        let mut w = Worker::new(dense.clone());
        w.reset();
        let s = w.snapshot().expect("a failure snapshot");
        assert!(matches!(s.status, Status::Failed(_)), "{:?}", s.status);
        assert!(s.gas.is_empty());
        let mut w = Worker::new(small());
        w.reset();
        w.apply(SimCommand::Reset(Box::new(dense)));
        let s = w.snapshot().unwrap();
        assert!(matches!(s.status, Status::Failed(_)));
        assert_eq!(s.gas.len(), 100, "the old gas stays on screen");
    }

    #[test]
    fn step_advances_one_driving_period_and_pauses() {
        let mut w = Worker::new(small());
        w.reset();
        let t0 = w.simulation().unwrap().time();
        w.apply(SimCommand::Step);
        let t1 = w.simulation().unwrap().time();
        assert!((t1 - t0 - 1.0 / small().f_dr).abs() < 1e-12);
        assert!(!w.is_running());
        assert_eq!(w.snapshot().unwrap().status, Status::Paused);
    }
}
