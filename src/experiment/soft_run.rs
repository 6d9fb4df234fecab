//! The paper's protocol run with the soft-disk integrator
//! ([`SoftDisks`]) instead of the event-driven engine: the same lattice
//! start, Maxwellian velocities and seed, the same elastic equilibration,
//! switch-on, driving, sampling and steady-state window, so that the two
//! methods differ only in how they treat contacts.

use std::time::Instant;

use serde::Serialize;
use thiserror::Error;

use crate::analysis::blocking::BlockEstimate;
use crate::analysis::histogram::MomentSummary;
use crate::analysis::stationarity::Stationarity;
use crate::physics::initial::InitError;
use crate::physics::params::{ParamError, Params};
use crate::physics::soft_disks::{SoftDisks, SoftError, SpringDashpot};

use super::report::SteadyStateEvidence;
use super::run::{RunError, RunState, initial_state, resolved};

/// How the soft disks are integrated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SoftSettings {
    /// Contact duration, s (sets the stiffness with the restitution).
    pub t_contact: f64,
    /// Time steps per contact duration (the step is `t_contact / this`,
    /// shortened to fit a whole number into a driving period).
    pub steps_per_contact: f64,
}

/// Why a soft-disk run did not report.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SoftRunError {
    /// A parameter is outside its range.
    #[error("invalid parameter: {0}")]
    Params(#[from] ParamError),
    /// The start does not fit.
    #[error("{0}")]
    Init(#[from] InitError),
    /// The settings cannot make a contact law.
    #[error(
        "soft disks need a restitution in (0, 1] and a positive contact duration and step \
         count; got r = {r}, t_contact = {t_contact} s, steps per contact = {steps}"
    )]
    Settings {
        /// Restitution.
        r: f64,
        /// Contact duration, s.
        t_contact: f64,
        /// Steps per contact.
        steps: f64,
    },
    /// The integrator stopped on a detected failure.
    #[error("{0}")]
    Integrator(#[from] SoftError),
}

/// What a soft-disk run measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SoftReport {
    /// Parameters, defaults resolved.
    pub params: Params,
    /// The integration settings.
    pub settings: SoftSettings,
    /// The time step used, s.
    pub dt: f64,
    /// Wall-clock seconds, equilibration included.
    pub wall_s: f64,
    /// Block-averaging estimate of the steady-state temperature (interval
    /// averages of the kinetic temperature over the window).
    pub blocking: Option<BlockEstimate>,
    /// The window's own stationarity test (MSER transient, drift); its
    /// mean and error are `T_eq`'s, as in [`super::report::Report`].
    pub evidence: Option<Stationarity>,
    /// The same in seconds, as `run --json` reports it.
    pub steady_state: Option<SteadyStateEvidence>,
    /// Start of the window, s after switch-on.
    pub window_start: f64,
    /// Temperature samples in the window.
    pub samples: usize,
    /// Moments of `v_x` over the window, m/s.
    pub vx: Option<MomentSummary>,
    /// Contacts begun after switch-on.
    pub contacts: u64,
    /// Largest overlap, in diameters.
    pub max_overlap: f64,
    /// `|ΔE - (injected - dissipated)|` over the largest of them, with
    /// `E` kinetic plus spring energy: the integration error.
    pub energy_residual: f64,
}

/// Runs `params` with soft disks integrated as `settings` say, through
/// the same protocol as the event-driven engine ([`RunState`]).
pub fn run_soft(params: &Params, settings: SoftSettings) -> Result<SoftReport, SoftRunError> {
    params.validate()?;
    let started = Instant::now();
    let params = resolved(params);
    let law = SpringDashpot::from_restitution(params.r, settings.t_contact, params.m)
        .filter(|_| settings.steps_per_contact > 0.0 && settings.steps_per_contact.is_finite())
        .ok_or(SoftRunError::Settings {
            r: params.r,
            t_contact: settings.t_contact,
            steps: settings.steps_per_contact,
        })?;
    let start = initial_state(&params).map_err(SoftRunError::from_run)?;
    let dt = settings.t_contact / settings.steps_per_contact;
    let sim = SoftDisks::new(
        start.geometry,
        law,
        dt,
        &start.positions,
        &start.velocities,
        start.rng,
    );
    let mut run = RunState::start_with(params, start.start, sim, started, &mut |_| {})
        .map_err(SoftRunError::from_run)?;
    run.drive(&mut [], &mut |_| {})
        .map_err(SoftRunError::from_run)?;
    let avg = run.window_averages();
    let sample_interval = run.params.sample_interval();
    let energy = run.energy_since_switch_on();
    let after_on = run.sim.tallies() - run.on;
    let params = run.params.clone();
    Ok(SoftReport {
        dt: run.sim.dt(),
        wall_s: run.wall_s,
        blocking: avg.window.blocking,
        evidence: avg.evidence,
        steady_state: avg.steady_state(sample_interval),
        samples: avg.window.samples,
        window_start: avg.window.start,
        vx: avg.velocities.as_ref().and_then(|v| v.1.summary()),
        contacts: after_on.contacts,
        max_overlap: after_on.max_overlap / (2.0 * params.a),
        energy_residual: energy.relative_residual,
        settings,
        params,
    })
}

impl SoftRunError {
    /// The soft-disk run's error for one of the protocol.
    fn from_run(e: RunError) -> Self {
        match e {
            RunError::Params(p) => SoftRunError::Params(p),
            RunError::Init(i) => SoftRunError::Init(i),
            RunError::Soft(s) => SoftRunError::Integrator(s),
            RunError::Engine(_) | RunError::Output(_) => {
                unreachable!("soft disks run no engine and write no outputs")
            }
        }
    }
}
