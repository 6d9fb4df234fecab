//! What switch-on sets in a gas and what a live change sets again: the
//! restitution, the TC model, the driving and the runaway limit, built from
//! the parameters in one function ([`Settings::new`]) and applied by one
//! method of each dynamics ([`Simulation::apply`], [`SoftDisks::switch_on`]).
//! The run protocol, the window's simulation thread and the soft-disk run
//! all take their settings from here.
//!
//! [`Simulation::apply`]: super::engine::Simulation::apply
//! [`SoftDisks::switch_on`]: super::soft_disks::SoftDisks::switch_on

use super::driving::Driving;
use super::params::Params;

/// Runaway heating is declared above this multiple of the reference
/// temperature of [`Settings::new`].
pub const RUNAWAY_FACTOR: f64 = 1e4;

/// The dissipation and driving in force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Normal restitution r ∈ [0, 1].
    pub restitution: f64,
    /// TC-model duration t_c, s (0: off).
    pub t_c: f64,
    /// The driving of Eq. (1); none when H_dr = 0.
    pub driving: Option<Driving>,
    /// Temperature (paper's units) above which the run stops as runaway
    /// heating.
    pub runaway_limit: f64,
}

impl Settings {
    /// Elastic, undriven, no TC model and no limit: the gas of the
    /// equilibration before switch-on.
    pub const ELASTIC: Settings = Settings {
        restitution: 1.0,
        t_c: 0.0,
        driving: None,
        runaway_limit: f64::INFINITY,
    };

    /// The settings of `params` (validated) for a gas now at temperature
    /// `temperature`. The runaway limit is [`RUNAWAY_FACTOR`] times the
    /// larger of `temperature` and the mean-field steady state T_mf
    /// (Eq. 4), where there is one.
    pub fn new(params: &Params, temperature: f64) -> Self {
        let t_mf = params.mean_field().steady_temperature().unwrap_or(0.0);
        Settings {
            restitution: params.r,
            t_c: params.t_c,
            driving: Driving::from_params(params),
            runaway_limit: RUNAWAY_FACTOR * temperature.max(t_mf).max(f64::MIN_POSITIVE),
        }
    }
}
