//! The paper's protocol run with the soft-disk integrator
//! ([`SoftDisks`]) instead of the event-driven engine: the same lattice
//! start, Maxwellian velocities and seed, the same elastic equilibration,
//! switch-on, driving, sampling and steady-state window, so that the two
//! methods differ only in how they treat contacts.

use std::time::Instant;

use serde::Serialize;
use thiserror::Error;

use crate::analysis::blocking::{BlockEstimate, block_average};
use crate::analysis::histogram::{MomentSummary, Moments};
use crate::physics::driving::Driving;
use crate::physics::initial::InitError;
use crate::physics::params::{ParamError, Params};
use crate::physics::soft_disks::{SoftDisks, SoftError, SpringDashpot};

use super::run::{RUNAWAY_FACTOR, RunError, initial_state, resolved};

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

/// Runs `params` with soft disks integrated as `settings` say.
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
    let start = initial_state(&params).map_err(|e| match e {
        RunError::Params(p) => SoftRunError::Params(p),
        RunError::Init(i) => SoftRunError::Init(i),
        RunError::Engine(_) => unreachable!("building the start runs no engine"),
    })?;
    let dt = settings.t_contact / settings.steps_per_contact;
    let mut sim = SoftDisks::new(
        start.geometry,
        law,
        dt,
        &start.positions,
        &start.velocities,
        start.rng,
    );
    let t_ref = params
        .start_temperature()
        .max(params.mean_field().steady_temperature().unwrap_or(0.0));
    sim.set_runaway_limit(RUNAWAY_FACTOR * t_ref);
    sim.advance_to(params.equilibration_time())?;
    sim.switch_on(Driving::from_params(&params));
    let e0 = sim.kinetic_energy() + sim.potential_energy();
    let unit = sim.energy_unit();
    let interval = params.sample_interval();
    let samples = ((params.t_end / interval) - 1e-9).ceil().max(1.0) as usize;
    let transient = params.transient_time();
    let mut steady = Vec::new();
    let mut moments = Moments::default();
    let mut window_start = None;
    let mut last = sim.tallies();
    for k in 1..=samples {
        let t = (k as f64 * interval).min(params.t_end);
        sim.advance_to(t)?;
        let now = sim.tallies();
        let span = (now.steps - last.steps) as f64 * sim.dt();
        if window_start.is_some() {
            steady.push((now.energy_time - last.energy_time) / (span * unit));
            for v in sim.velocities() {
                moments.add(v[0]);
            }
        } else if t >= transient - 1e-12 * params.t_end {
            window_start = Some(t);
        }
        last = now;
    }
    let end = sim.tallies();
    let e1 = sim.kinetic_energy() + sim.potential_energy();
    let scale = e0.max(e1).max(end.injected).max(end.dissipated);
    let energy_residual = ((e1 - e0) - (end.injected - end.dissipated)).abs() / scale;
    Ok(SoftReport {
        dt: sim.dt(),
        wall_s: started.elapsed().as_secs_f64(),
        blocking: block_average(&steady),
        samples: steady.len(),
        window_start: window_start.unwrap_or(params.t_end),
        vx: moments.summary(),
        contacts: end.contacts,
        max_overlap: end.max_overlap / (2.0 * params.a),
        energy_residual,
        settings,
        params,
    })
}
