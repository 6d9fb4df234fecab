//! The two ways of moving the gas that the run protocol drives: the
//! event-driven engine ([`Simulation`]) and the soft-disk integrator
//! ([`SoftDisks`]). Both implement [`Dynamics`], so one protocol
//! (equilibrate, switch on, sample, transient, window) serves both, and
//! their measurements differ only in how contacts are treated.

use std::ops::Sub;

use super::run::RunError;
use crate::physics::settings::Settings;
use crate::physics::soft_disks::{SoftDisks, SoftTallies};
use crate::physics::{GasState, Simulation, Tallies};

/// The energy sums a run's bookkeeping reads, since the dynamics began, J
/// and J·s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergySums {
    /// Time integral of the kinetic energy, J·s.
    pub energy_time: f64,
    /// Kinetic energy lost in contacts, J.
    pub dissipated: f64,
    /// Kinetic energy put in by kicks, J.
    pub injected: f64,
}

/// A gas the run protocol can drive.
pub trait Dynamics {
    /// Running sums (counts, energies); a later value minus an earlier one
    /// is what happened in between.
    type Tallies: Copy + std::fmt::Debug + Sub<Output = Self::Tallies>;

    /// Advances the gas to time `t`, s.
    fn advance_to(&mut self, t: f64) -> Result<(), RunError>;
    /// Applies `settings` (dissipation, driving, runaway limit) and
    /// restarts the clock at 0: the protocol's switch-on.
    fn switch_on(&mut self, settings: &Settings);
    /// Simulated time, s.
    fn time(&self) -> f64;
    /// The running sums now.
    fn tallies(&self) -> Self::Tallies;
    /// The energy sums of `tallies`.
    fn energy_sums(tallies: &Self::Tallies) -> EnergySums;
    /// Collisions in `tallies` (contacts begun, for soft disks).
    fn collisions(tallies: &Self::Tallies) -> u64;
    /// Kinetic energy, summed afresh, J.
    fn kinetic_energy(&self) -> f64;
    /// Energy stored in the contacts themselves (springs), J; none for
    /// hard disks.
    fn stored_energy(&self) -> f64;
    /// `N m v_r²`, J: the energy of temperature 1.
    fn energy_unit(&self) -> f64;
    /// Total momentum, kg·m/s.
    fn momentum(&self) -> [f64; 2];
    /// Each disk's velocity, m/s, in disk order.
    fn velocities(&self) -> impl Iterator<Item = [f64; 2]> + '_;
    /// Positions now, wrapped into the box, m, into `out` (cleared first).
    fn positions_into(&self, out: &mut Vec<[f64; 2]>);
    /// The gas now.
    fn state(&self) -> GasState;

    /// Temperature `T = E / (N m v_r²)` (paper's units), summed afresh.
    fn temperature(&self) -> f64 {
        self.kinetic_energy() / self.energy_unit()
    }
}

impl Dynamics for Simulation {
    type Tallies = Tallies;

    fn advance_to(&mut self, t: f64) -> Result<(), RunError> {
        Ok(Simulation::advance_to(self, t)?)
    }

    fn switch_on(&mut self, settings: &Settings) {
        self.apply(settings);
        self.restart_clock();
    }

    fn time(&self) -> f64 {
        Simulation::time(self)
    }

    fn tallies(&self) -> Tallies {
        Simulation::tallies(self)
    }

    fn energy_sums(t: &Tallies) -> EnergySums {
        EnergySums {
            energy_time: t.energy_time,
            dissipated: t.dissipated,
            injected: t.injected,
        }
    }

    fn collisions(t: &Tallies) -> u64 {
        t.counts.collisions
    }

    fn kinetic_energy(&self) -> f64 {
        Simulation::kinetic_energy(self)
    }

    fn stored_energy(&self) -> f64 {
        0.0
    }

    fn energy_unit(&self) -> f64 {
        Simulation::energy_unit(self)
    }

    fn momentum(&self) -> [f64; 2] {
        Simulation::momentum(self)
    }

    fn velocities(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        let (disks, places) = (self.disks(), self.storage_places());
        places.iter().map(move |&k| disks[k as usize].vel)
    }

    fn positions_into(&self, out: &mut Vec<[f64; 2]>) {
        Simulation::positions_into(self, out);
    }

    fn state(&self) -> GasState {
        Simulation::state(self)
    }

    fn temperature(&self) -> f64 {
        Simulation::temperature(self)
    }
}

impl Dynamics for SoftDisks {
    type Tallies = SoftTallies;

    fn advance_to(&mut self, t: f64) -> Result<(), RunError> {
        Ok(SoftDisks::advance_to(self, t)?)
    }

    fn switch_on(&mut self, settings: &Settings) {
        SoftDisks::switch_on(self, settings);
    }

    fn time(&self) -> f64 {
        SoftDisks::time(self)
    }

    fn tallies(&self) -> SoftTallies {
        SoftDisks::tallies(self)
    }

    fn energy_sums(t: &SoftTallies) -> EnergySums {
        EnergySums {
            energy_time: t.energy_time,
            dissipated: t.dissipated,
            injected: t.injected,
        }
    }

    fn collisions(t: &SoftTallies) -> u64 {
        t.contacts
    }

    fn kinetic_energy(&self) -> f64 {
        SoftDisks::kinetic_energy(self)
    }

    fn stored_energy(&self) -> f64 {
        self.potential_energy()
    }

    fn energy_unit(&self) -> f64 {
        SoftDisks::energy_unit(self)
    }

    fn momentum(&self) -> [f64; 2] {
        SoftDisks::momentum(self)
    }

    fn velocities(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        SoftDisks::velocities(self).iter().copied()
    }

    fn positions_into(&self, out: &mut Vec<[f64; 2]>) {
        out.clear();
        out.extend_from_slice(SoftDisks::positions(self));
    }

    fn state(&self) -> GasState {
        let g = self.geometry();
        GasState {
            side: g.side,
            radius: g.radius,
            time: self.time(),
            positions: self.positions().to_vec(),
            velocities: SoftDisks::velocities(self).to_vec(),
        }
    }

    fn temperature(&self) -> f64 {
        SoftDisks::temperature(self)
    }
}
