//! What a finished run measured: the steady-state window and its averages,
//! and the named observables computed from them, each with the equation it
//! implements.

use serde::Serialize;

use super::dynamics::{Dynamics, EnergySums};
use super::run::{Extension, RunState, TraceRow};
use crate::analysis::alpha_method::{DECLARED, LAYOUT_BINS, add_to_layout, layout_centers};
use crate::analysis::blocking::{BlockEstimate, block_average};
use crate::analysis::histogram::{Histogram, MomentSummary, Moments};
use crate::analysis::stationarity::{Stationarity, stationarity};
use crate::physics::initial::Lattice;
use crate::physics::monte_carlo::MonteCarloSummary;
use crate::physics::params::Params;
use crate::physics::{EventCounts, GasState, Simulation, theory};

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
pub struct AveragingWindow {
    /// Start, s after switch-on.
    pub start: f64,
    /// End, s.
    pub end: f64,
    /// Temperature samples (interval averages) in it.
    pub samples: usize,
    /// The block-averaging estimate of the mean temperature.
    pub blocking: Option<BlockEstimate>,
}

/// The evidence that the steady state was steady: the transient discarded
/// before `T_eq`, chosen from the data (MSER-5 over the interval
/// temperatures after the fixed floor of `--transient`), and the drift of
/// what was kept ([`crate::analysis::stationarity`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SteadyStateEvidence {
    /// The transient actually discarded before `T_eq`, s after switch-on.
    pub transient_s: f64,
    /// Its fixed floor (`--transient`, by default 5 mean-field relaxation
    /// times), s.
    pub transient_floor_s: f64,
    /// Samples `T_eq` averages.
    pub samples: usize,
    /// Drift of T across them (last quarter's mean minus the first's,
    /// over 0.75), paper's units, with its standard error and their ratio.
    pub drift: f64,
    /// Standard error of `drift`.
    pub drift_err: f64,
    /// `drift / drift_err`; `|z| ≥ 3` is a drift.
    pub drift_z: f64,
    /// The block-averaging error of `T_eq` alone (`t_eq_err` adds the
    /// drift the test cannot reject).
    pub t_eq_err_statistical: f64,
    /// Whether MSER's transient ran to the end of its search (the first
    /// half of the window): T had not settled within it.
    pub transient_unsettled: bool,
    /// Integrated autocorrelation time of the kept samples, s (Sokal's
    /// window; a lower bound where `long_enough` is false for it).
    pub tau_int_s: f64,
    /// The kept window in integrated autocorrelation times.
    pub window_taus: f64,
    /// Whether it is at least `WINDOW_TAUS` (50) of them long.
    pub long_enough: bool,
    /// The verdict: settled, long enough, no drift.
    pub stationary: bool,
    /// Where the run extends until steady (`--t-max`): the time it ran to,
    /// s (none for a run of fixed length).
    pub extended_to_s: Option<f64>,
    /// Its length as asked for (`--t-end`), s.
    pub requested_t_end_s: Option<f64>,
    /// Whether it stopped at its cap `t_max` still failing the test.
    pub capped: bool,
    /// Start of the velocity histogram and moments, s: the first segment
    /// boundary at or after the transient.
    pub histogram_from_s: Option<f64>,
}

/// Energy bookkeeping over the run after switch-on, J.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// Kinetic (plus stored) energy at switch-on.
    pub initial: f64,
    /// Kinetic (plus stored) energy at the end.
    pub final_: f64,
    /// Lost in collisions.
    pub dissipated: f64,
    /// Put in by kicks.
    pub injected: f64,
    /// `|(final - initial) - (injected - dissipated)|` relative to the
    /// largest of the four: round-off only.
    pub relative_residual: f64,
}

/// Everything an event-driven run measured.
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
    /// The Monte Carlo sweeps that melted the start lattice
    /// ([`crate::physics::params::Equilibration::MonteCarlo`]), if any.
    pub monte_carlo: Option<MonteCarloSummary>,
    /// Wall-clock time of the whole run, s (every segment of a resumed run).
    pub wall_s: f64,
    /// The part of `wall_s` spent in the engine: building the gas,
    /// equilibration, switch-on, and advancing from sample to sample, s.
    pub engine_wall_s: f64,
    /// The rest of `wall_s`: measurements at the samples (trace, structure,
    /// histogram), the mean-field solution, output files and checkpoints, s.
    pub analysis_wall_s: f64,
    /// All collisions (equilibration included) per wall-clock second of
    /// the whole run.
    pub collisions_per_s: f64,
    /// All collisions per second of engine time: the engine's own rate,
    /// as `bench` measures it.
    pub engine_collisions_per_s: f64,
    /// Steady-state mean temperature (stationary runs only).
    pub t_eq: Option<f64>,
    /// Its standard error: block averaging, with the drift the window's own
    /// test cannot reject added ([`SteadyStateEvidence`]).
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
    pub window: AveragingWindow,
    /// The evidence that it was steady (stationary runs with samples).
    pub steady_state: Option<SteadyStateEvidence>,
    /// Event counts after switch-on.
    pub events: EventCounts,
    /// Energy bookkeeping after switch-on.
    pub energy: EnergyBalance,
    /// Total momentum at the end over `N m sqrt(2T) v_r`.
    pub momentum_relative: f64,
    /// Moments of `v_x` over the window, m/s.
    pub vx: Option<MomentSummary>,
    /// The paper's `f(v_x) = f_0 exp(−B |v_x|^α)` fitted to the window's
    /// distribution of `v_x` over its rms, by the declared method (the one
    /// every α of this program is measured with); `None` without a window
    /// or where the fit fails.
    pub alpha: Option<AlphaSummary>,
}

/// The declared fit of the velocity distribution of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlphaSummary {
    /// Exponent α.
    pub alpha: f64,
    /// Scale `B` (v_x in rms units).
    pub b: f64,
    /// Prefactor `f_0` (v_x in rms units).
    pub f0: f64,
    /// Bins fitted.
    pub bins: usize,
    /// The method, in words.
    pub method: String,
}

impl AlphaSummary {
    /// The declared fit of the histogram `h` of `v_x` (m/s), whose
    /// variance is `var` (m²/s²).
    pub fn of(h: &Histogram, var: f64) -> Option<Self> {
        let counts = layout_counts(h, var)?;
        let fit = DECLARED.fit_layout(&layout_centers(), &counts)?;
        Some(AlphaSummary {
            alpha: fit.alpha,
            b: fit.b,
            f0: fit.f0,
            bins: fit.bins,
            method: DECLARED.label(),
        })
    }
}

/// The histogram `h` of `v_x` (m/s), whose variance is `var` (m²/s²), as
/// counts in the declared method's layout (bins of `v_x` over its rms,
/// [`layout_centers`]): what the declared fit is made on. `None` without
/// samples or spread.
pub fn layout_counts(h: &Histogram, var: f64) -> Option<Vec<f64>> {
    if !(var.is_finite() && var > 0.0) || h.total() == 0 {
        return None;
    }
    let mut counts = vec![0.0; LAYOUT_BINS];
    add_to_layout(&mut counts, h.edges(0).0, h.width(), h.counts(), var.sqrt());
    Some(counts)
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
    pub final_state: GasState,
}

/// Collision frequency per disk, s⁻¹: `ω = 2 C / (N Δt)` for `C` collisions
/// of `n` disks in `Δt` seconds (each collision counts for both partners),
/// the quantity Enskog's `ω = G_r sqrt(T) / 2` predicts
/// ([`MeanField::collision_frequency`](crate::physics::theory::MeanField::collision_frequency)).
pub fn collision_frequency(collisions: u64, n: usize, seconds: f64) -> f64 {
    2.0 * collisions as f64 / (n as f64 * seconds)
}

/// Compressibility factor `Z = P / (n kT)` from the collision virial: in 2D
/// the pressure is `P A = N kT + W / (2 Δt)` with the virial
/// `W = Σ |r_ij| Δp_ij` (J·s, summed over the collisions of `Δt`), and
/// `N kT Δt = ∫E dt` (J·s), so `Z = 1 + W / (2 ∫E dt)` (Allen and
/// Tildesley, *Computer Simulation of Liquids*, Sec. 2.4 and 3.7).
/// Elastic hard disks give Henderson's `1 + 2 ν g(ν)`
/// ([`theory::compressibility_factor`]).
pub fn compressibility(virial: f64, energy_time: f64) -> f64 {
    1.0 + virial / (2.0 * energy_time)
}

/// The energy balance `E_final - E_initial = injected - dissipated`, with
/// its residual relative to the largest of the four terms (round-off for a
/// correct integrator).
pub fn energy_balance(initial: f64, final_: f64, sums: EnergySums) -> EnergyBalance {
    let (dissipated, injected) = (sums.dissipated, sums.injected);
    let scale = initial.max(final_).max(dissipated).max(injected);
    EnergyBalance {
        initial,
        final_,
        dissipated,
        injected,
        relative_residual: ((final_ - initial) - (injected - dissipated)).abs() / scale,
    }
}

/// The steady-state window of a finished run, in numbers.
pub struct WindowAverages<T> {
    /// The window and its block-averaging estimate.
    pub window: AveragingWindow,
    /// Its length, s.
    pub seconds: f64,
    /// Whether it holds samples and time.
    pub has_window: bool,
    /// What happened in it.
    pub tallies: T,
    /// Time-averaged temperature over it (paper's units).
    pub t_mean: Option<f64>,
    /// Block-averaging estimate of the steady-state temperature, for
    /// stationary runs.
    pub t_eq: Option<BlockEstimate>,
    /// The series' own test of its stationarity (`t_eq` averages what it
    /// kept), for stationary runs.
    pub evidence: Option<Stationarity>,
    /// How the run was extended until steady, where it was asked to be.
    pub extension: Option<Extension>,
    /// The histogram and moments of `v_x` after the transient (all of the
    /// window without a steady state), and the sample they start at.
    pub velocities: Option<(Histogram, Moments, usize)>,
}

impl<T> WindowAverages<T> {
    /// The evidence that the window was steady, in seconds, for a run
    /// sampled every `sample_interval` s (None without a steady state).
    pub fn steady_state(&self, sample_interval: f64) -> Option<SteadyStateEvidence> {
        self.evidence.map(|e| {
            let floor = self.window.start;
            // sample k of the window ends at floor + (k + 1) dt; the
            // histogram's first group is the instant that ends it
            let histogram_from_s = self
                .velocities
                .as_ref()
                .map(|v| floor + (v.2 + 1) as f64 * sample_interval);
            SteadyStateEvidence {
                transient_s: floor + e.transient_samples as f64 * sample_interval,
                transient_floor_s: floor,
                samples: e.samples,
                drift: e.drift,
                drift_err: e.drift_err,
                drift_z: e.drift_z,
                t_eq_err_statistical: e.blocking.std_error,
                transient_unsettled: e.transient_unsettled,
                tau_int_s: e.tau_int * sample_interval,
                window_taus: e.window_taus,
                long_enough: e.long_enough,
                stationary: e.stationary,
                extended_to_s: self.extension.map(|_| self.window.end),
                requested_t_end_s: self.extension.map(|x| x.requested_t_end),
                capped: self.extension.is_some_and(|x| x.capped),
                histogram_from_s,
            }
        })
    }
}

impl<D: Dynamics> RunState<D> {
    /// The window's averages: the block-averaged interval temperatures
    /// (Flyvbjerg-Petersen), the time-averaged temperature `∫E dt / (Δt N
    /// m v_r²)` and the tallies of the window.
    pub fn window_averages(&self) -> WindowAverages<D::Tallies> {
        let t_end = self.params.t_end;
        let end = self.sim.tallies();
        let blocking = block_average(&self.steady);
        let evidence = stationarity(&self.steady).filter(|_| self.params.is_stationary());
        let (start, at_start) = self.window.unwrap_or((t_end, end));
        let seconds = t_end - start;
        let has_window = seconds > 0.0 && !self.steady.is_empty();
        let tallies = end - at_start;
        let energy_time = D::energy_sums(&tallies).energy_time;
        let unit = self.sim.energy_unit();
        WindowAverages {
            window: AveragingWindow {
                start,
                end: t_end,
                samples: self.steady.len(),
                blocking,
            },
            seconds,
            has_window,
            tallies,
            t_mean: has_window.then(|| energy_time / (seconds * unit)),
            t_eq: evidence.map(|e| e.blocking),
            extension: self.params.t_max.map(|_| self.extension),
            velocities: self.velocities.as_ref().and_then(|v| {
                v.since(evidence.map_or(0, |e| e.transient_samples))
                    .or_else(|| v.since(0))
            }),
            evidence,
        }
    }

    /// The energy balance since switch-on.
    pub fn energy_since_switch_on(&self) -> EnergyBalance {
        let e_final = self.sim.kinetic_energy() + self.sim.stored_energy();
        let sums = D::energy_sums(&(self.sim.tallies() - self.on));
        energy_balance(self.e_initial, e_final, sums)
    }
}

impl RunState<Simulation> {
    /// The report, trace, histogram and final state.
    pub fn finish(self) -> RunOutput {
        let avg = self.window_averages();
        let energy = self.energy_since_switch_on();
        let RunState {
            params,
            lattice,
            monte_carlo,
            sim,
            on,
            trace,
            wall_s,
            engine_wall_s,
            ..
        } = self;
        let mf = params.mean_field();
        let n = params.n as f64;
        let end = sim.tallies();
        let after_on = end - on;
        let t_eq = avg.t_eq.map(|b| b.mean);
        let t_mf = mf.steady_temperature();
        let (histogram, moments) = match &avg.velocities {
            Some((h, m, _)) => (Some(h.clone()), *m),
            None => (None, Moments::default()),
        };
        let p = sim.momentum();
        let thermal = n * params.m * (2.0 * sim.temperature()).sqrt() * params.v_r;
        let window_energy_time = avg.tallies.energy_time;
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
            t_end: params.t_end,
            collisions: after_on.counts.collisions,
            equilibration_collisions: on.counts.collisions,
            monte_carlo,
            wall_s,
            engine_wall_s,
            analysis_wall_s: (wall_s - engine_wall_s).max(0.0),
            collisions_per_s: end.counts.collisions as f64 / wall_s,
            engine_collisions_per_s: end.counts.collisions as f64 / engine_wall_s,
            t_eq,
            t_eq_err: avg.evidence.map(|e| e.std_error),
            t_mean: avg.t_mean,
            t_mf,
            t_ratio: t_eq.zip(t_mf).map(|(a, b)| a / b),
            omega_measured: avg
                .has_window
                .then(|| collision_frequency(avg.tallies.counts.collisions, params.n, avg.seconds)),
            omega_enskog: avg.t_mean.map(|t| mf.collision_frequency(t)),
            z: (avg.has_window && window_energy_time > 0.0)
                .then(|| compressibility(avg.tallies.virial, window_energy_time)),
            tc_activations: after_on.counts.tc_activations,
            max_overlap: end.max_overlap / (2.0 * params.a),
            window: avg.window,
            steady_state: avg.steady_state(params.sample_interval()),
            events: after_on.counts,
            energy,
            momentum_relative: if thermal > 0.0 {
                p[0].hypot(p[1]) / thermal
            } else {
                0.0
            },
            vx: moments.summary(),
            alpha: histogram
                .as_ref()
                .zip(moments.summary())
                .and_then(|(h, m)| AlphaSummary::of(h, m.variance)),
            params: params.clone(),
        };
        RunOutput {
            report,
            trace,
            histogram,
            final_state: sim.state(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn the_declared_fit_of_a_gaussian_is_alpha_2_with_its_exact_f0_and_b() {
        // v_x Gaussian with standard deviation 0.3 m/s, 4·10⁶ samples in a
        // run's histogram layout (±8 of that, 400 bins): in rms units
        // f(u) = exp(-u²/2) / sqrt(2π), so α = 2, B = 1/2, f0 = 0.39894.
        let sd = 0.3;
        let normal = Normal::new(0.0, sd).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(2);
        let mut h = Histogram::new(-8.0 * sd, 8.0 * sd, 400);
        let mut m = Moments::default();
        for _ in 0..4_000_000 {
            let v = normal.sample(&mut rng);
            h.add(v);
            m.add(v);
        }
        let fit = AlphaSummary::of(&h, m.summary().unwrap().variance).unwrap();
        assert!((fit.alpha - 2.0).abs() < 0.02, "{fit:?}");
        assert!((fit.b - 0.5).abs() < 0.01, "{fit:?}");
        let f0 = 1.0 / (2.0 * std::f64::consts::PI).sqrt();
        assert!((fit.f0 / f0 - 1.0).abs() < 0.01, "{fit:?}");
        assert!(fit.method.starts_with("count-weighted"));
        // no samples, or no spread: no fit
        assert!(AlphaSummary::of(&Histogram::new(-1.0, 1.0, 10), 1.0).is_none());
        assert!(AlphaSummary::of(&h, 0.0).is_none());
    }
}
