//! A gas that runs without an end: built and switched on as a run is
//! (lattice or Monte Carlo start, elastic equilibration, switch-on at t = 0),
//! then advanced as far as its user asks, its live parameters (r, δ, H_dr)
//! changed as it runs, saved and loaded. What a script drives (the Python
//! module); a [`RunState`] is the same gas under the paper's protocol
//! (samples, transient, window).
//!
//! A saved live gas uses the checkpoint container (magic, version, length,
//! CRC-32, postcard payload) with its own magic [`LIVE_MAGIC`]; a run's
//! checkpoint loads as a live gas too ([`LiveGas::load`]).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::checkpoint::{self, CheckpointError};
use super::files;
use super::run::{
    RunError, RunState, equilibrate_and_switch_on, gas_of_params, initial_simulation,
    resolved_steady,
};
use crate::physics::live::LiveField;
use crate::physics::params::ParamError;
use crate::physics::settings::Settings;
use crate::physics::{Params, Simulation, Tallies};

/// Magic bytes at the start of a saved live gas.
pub const LIVE_MAGIC: &[u8; 8] = b"GGLIVEG\n";

/// The gas, the parameters in force and the engine's sums at switch-on.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LiveGas {
    params: Params,
    sim: Simulation,
    on: Tallies,
}

impl LiveGas {
    /// Builds the gas of `params` (validated) and switches it on: the start
    /// of [`RunState::start`], the same gas bit for bit. Driving with
    /// δ ≥ 3/2 is refused as it is by a run (no steady state).
    pub fn new(params: &Params) -> Result<Self, RunError> {
        let params = resolved_steady(params)?;
        let (mut sim, _) = initial_simulation(&params)?;
        equilibrate_and_switch_on(&mut sim, &params, &mut |_| {})?;
        let on = sim.tallies();
        Ok(LiveGas { params, sim, on })
    }

    /// The gas of a run's checkpoint, to go on without the protocol.
    pub fn from_run(state: RunState) -> Self {
        let (params, sim, on) = state.into_gas();
        LiveGas { params, sim, on }
    }

    /// The parameters in force (with the live changes).
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The engine.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// Simulated time since switch-on, s.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Collisions since switch-on.
    pub fn collisions(&self) -> u64 {
        (self.sim.tallies() - self.on).counts.collisions
    }

    /// The engine's sums since switch-on.
    pub fn tallies_since_on(&self) -> Tallies {
        self.sim.tallies() - self.on
    }

    /// Advances the gas to time `t`, s (no earlier than now).
    pub fn advance_to(&mut self, t: f64) -> Result<(), RunError> {
        Ok(self.sim.advance_to(t)?)
    }

    /// Sets a live parameter as the window's sliders do: checked against
    /// its range in [`crate::physics::live::LIVE`], then applied to the
    /// running gas (from the next collision or kick on).
    pub fn set(&mut self, field: LiveField, value: f64) -> Result<(), ParamError> {
        field.parameter().check(value)?;
        field.set(&mut self.params, value);
        let settings = Settings::new(&self.params, self.sim.temperature());
        self.sim.apply(&settings);
        Ok(())
    }

    /// The mean-field steady temperature T_mf of Eq. (4) for the
    /// parameters in force, paper's units; `None` where none exists (no
    /// driving, or δ ≥ 3/2).
    pub fn t_mf(&self) -> Option<f64> {
        self.params.mean_field().steady_temperature()
    }

    /// The bytes of a saved live gas.
    pub fn encode(&self) -> Vec<u8> {
        let payload = postcard::to_stdvec(self).expect("a live gas always encodes");
        checkpoint::container(LIVE_MAGIC, &payload)
    }

    /// Writes the gas to `path` atomically.
    pub fn save(&self, path: &Path) -> Result<(), CheckpointError> {
        let bytes = self.encode();
        files::write_atomically(path, |w| w.write_all(&bytes))?;
        Ok(())
    }

    /// Decodes a saved live gas, or a run's checkpoint, read from `path`
    /// (for messages), and checks it ([`LiveGas::check`]).
    pub fn decode(bytes: &[u8], path: &Path) -> Result<Self, CheckpointError> {
        if bytes.starts_with(checkpoint::MAGIC) {
            return checkpoint::decode(bytes, path).map(LiveGas::from_run);
        }
        if !bytes.starts_with(LIVE_MAGIC) {
            return Err(CheckpointError::NotACheckpoint {
                path: path.to_path_buf(),
                expected: "GGLIVEG or GGCHKPT".into(),
            });
        }
        let payload = checkpoint::payload(bytes, LIVE_MAGIC, path)?;
        let gas: LiveGas = postcard::from_bytes(payload).map_err(|e| CheckpointError::Decode {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        gas.check().map_err(|reason| CheckpointError::Invalid {
            path: path.to_path_buf(),
            reason,
        })?;
        Ok(gas)
    }

    /// Reads the saved live gas or run checkpoint at `path`.
    pub fn load(path: &Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| {
            CheckpointError::File(files::FileError::Io {
                path: path.to_path_buf(),
                source,
            })
        })?;
        Self::decode(&bytes, path)
    }

    /// Whether the gas is one this program makes: its parameters valid,
    /// its engine that of those parameters (box, radius, N; restitution, TC
    /// model and driving switched on as they say; the temperature below
    /// its runaway limit), the engine's own state consistent
    /// ([`Simulation::check_state`]) and its switch-on sums an earlier
    /// reading of the engine's. The message names the value and the rule.
    pub fn check(&self) -> Result<(), String> {
        let p = &self.params;
        p.validate().map_err(|e| format!("its parameters: {e}"))?;
        gas_of_params(&self.sim, p)?;
        let on = self.sim.settings();
        let t = self.sim.temperature();
        if !(on.runaway_limit.is_finite() && t <= on.runaway_limit) {
            return Err(format!(
                "its temperature {t} is not below its runaway limit {}",
                on.runaway_limit
            ));
        }
        self.sim.check_state()?;
        if !self.on.precedes(&self.sim.tallies()) {
            return Err(
                "its running sums at switch-on are not an earlier reading of its \
                        engine's (a count larger, or a sum larger or not finite)"
                    .into(),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Preset;

    fn small() -> Params {
        Params {
            n: 100,
            t_end: 0.3,
            ..Preset::find("fig3").unwrap().params()
        }
    }

    #[test]
    fn a_live_gas_is_the_gas_of_a_run_bit_for_bit() {
        let p = small();
        let mut gas = LiveGas::new(&p).unwrap();
        // in pieces that are not the run's samples
        for t in [0.017, 0.1, 0.3] {
            gas.advance_to(t).unwrap();
        }
        let run = crate::experiment::run::run(&p, &mut |_| {}).unwrap();
        assert_eq!(gas.simulation().state(), run.final_state);
    }

    #[test]
    fn a_saved_live_gas_goes_on_bit_for_bit_and_a_forged_one_is_refused() {
        let mut gas = LiveGas::new(&small()).unwrap();
        gas.advance_to(0.1).unwrap();
        gas.set(LiveField::Restitution, 0.8).unwrap();
        gas.advance_to(0.15).unwrap();
        let bytes = gas.encode();
        let mut again = LiveGas::decode(&bytes, Path::new("saved")).unwrap();
        gas.advance_to(0.3).unwrap();
        again.advance_to(0.3).unwrap();
        assert_eq!(gas.simulation().state(), again.simulation().state());
        assert_eq!(gas.collisions(), again.collisions());

        // a restitution in the parameters that the engine does not have
        let mut forged = gas.clone();
        forged.params.r = 0.5;
        let reason = forged.check().unwrap_err();
        assert!(reason.contains("restitution 0.8"), "{reason}");
        let mut forged = gas.clone();
        forged.on.counts.collisions = u64::MAX;
        assert!(forged.check().unwrap_err().contains("switch-on"));
        // a run's checkpoint is not taken for a live gas's payload
        let mut damaged = bytes.clone();
        let last = damaged.len() - 1;
        damaged[last] ^= 1;
        assert!(matches!(
            LiveGas::decode(&damaged, Path::new("d")),
            Err(CheckpointError::Corrupt { .. })
        ));
    }

    #[test]
    fn a_live_change_is_refused_outside_its_range_and_leaves_the_gas_as_it_was() {
        let mut gas = LiveGas::new(&small()).unwrap();
        let e = gas.set(LiveField::Restitution, 1.5).unwrap_err();
        assert!(e.to_string().contains("1.5"), "{e}");
        assert_eq!(gas.params().r, small().r);
        assert_eq!(gas.simulation().settings().restitution, small().r);
        gas.set(LiveField::DrivingRate, 2.0).unwrap();
        assert_eq!(gas.params().h_dr, 2.0);
        let t_mf = gas.t_mf().unwrap();
        let want = Params {
            h_dr: 2.0,
            ..small()
        }
        .mean_field()
        .steady_temperature()
        .unwrap();
        assert_eq!(t_mf, want);
    }
}
