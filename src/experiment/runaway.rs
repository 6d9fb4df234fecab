//! Driving without a stable state (δ ≥ 3/2), followed as it runs away: a
//! run from a chosen `T(0)` sampled until its temperature passes the
//! runaway limit (10⁴ times `T(0)`, [`EngineError::RunawayHeating`]) or
//! until `t_end`. Eq. (3) has no stable fixed point there: at δ = 3/2 it
//! reads `dT/dt = (H_dr − G_r A) T^{3/2}`, so `T^{-1/2}` moves linearly in
//! time, up or down by the sign of `H_dr − G_r A`; at δ > 3/2 its fixed
//! point `T* = (G_r A / H_dr)^{2/(2δ−3)}` repels, a gas above it heats
//! without bound in a finite time and one below it cools.

use std::time::Instant;

use super::run::{RunError, RunState};
use crate::physics::{EngineError, Params, Simulation};

/// How a runaway run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ending {
    /// The temperature passed the runaway limit at `time` (s), where it
    /// was `temperature` (paper's units).
    RunawayLimit {
        /// Simulated time after switch-on, s.
        time: f64,
        /// The temperature then.
        temperature: f64,
    },
    /// It reached `t_end` below the limit.
    End,
}

/// What a runaway run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct RunawayOutput {
    /// The parameters (resolved: `t0`, sample interval).
    pub params: Params,
    /// `(t, T)` at switch-on, at every sample reached, and where the run
    /// ended at the runaway limit.
    pub trace: Vec<(f64, f64)>,
    /// The heating factor `<|v|^{2δ}> / <|v|²>^δ` at each sample of
    /// `trace` (not at the end at the limit): what the mean-field heating
    /// `H_dr T^δ` is multiplied by in this gas (the paper's closure sets
    /// it to 1, a Maxwellian has Γ(1 + δ)).
    pub heating_factor: Vec<f64>,
    /// The loss factor at each sample of `trace`: the energy the
    /// collisions dissipated over the interval ending there, per second
    /// and in units of T, divided by Eq. (3)'s loss `G_r A T^{3/2}` at the
    /// interval's mean T (1 for a Maxwellian; NaN at t = 0).
    pub loss_factor: Vec<f64>,
    /// How it ended.
    pub ending: Ending,
    /// Collisions after switch-on.
    pub collisions: u64,
    /// Wall-clock seconds.
    pub wall_s: f64,
}

/// Runs `params` (any δ, validated) from its `t0` until the runaway limit
/// or `t_end`, sampling T every `params.sample_interval()`.
pub fn run_runaway(params: &Params) -> Result<RunawayOutput, RunError> {
    let started = Instant::now();
    let mut state = RunState::start_unstable(params, &mut |_| {})?;
    let delta = state.params.delta;
    let mf = state.params.mean_field();
    let loss = mf.g_r * mf.a;
    let unit = state.sim.energy_unit();
    let mut heating_factor = vec![heating_factor_of(&state.sim, delta)];
    let mut loss_factor = vec![f64::NAN];
    let mut ending = Ending::End;
    while !state.is_done() {
        match state.step() {
            Ok(()) => {
                heating_factor.push(heating_factor_of(&state.sim, delta));
                let rows = state.trace();
                let (a, b) = (&rows[rows.len() - 2], &rows[rows.len() - 1]);
                let rate = (b.dissipated - a.dissipated) / unit / (b.t - a.t);
                loss_factor.push(rate / (loss * b.t_interval.powf(1.5)));
            }
            Err(RunError::Engine(EngineError::RunawayHeating {
                time, temperature, ..
            })) => {
                ending = Ending::RunawayLimit { time, temperature };
                break;
            }
            Err(e) => return Err(e),
        }
    }
    let mut trace: Vec<(f64, f64)> = state
        .trace()
        .iter()
        .map(|row| (row.t, row.temperature))
        .collect();
    if let Ending::RunawayLimit { time, temperature } = ending {
        trace.push((time, temperature));
    }
    Ok(RunawayOutput {
        params: state.params.clone(),
        trace,
        heating_factor,
        loss_factor,
        ending,
        collisions: state.collisions(),
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// `<|v|^{2δ}> / <|v|²>^δ` of the disks of `sim` (units cancel).
fn heating_factor_of(sim: &Simulation, delta: f64) -> f64 {
    let (mut v2, mut v2d, mut n) = (0.0, 0.0, 0.0);
    for v in sim.velocities() {
        let s = v[0] * v[0] + v[1] * v[1];
        v2 += s;
        v2d += s.powf(delta);
        n += 1.0;
    }
    (v2d / n) / (v2 / n).powf(delta)
}
