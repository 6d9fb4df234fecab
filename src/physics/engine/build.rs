//! Building a simulation: disks into cells, the first prediction.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use super::{REORDER_COLLISIONS_PER_DISK, REORDER_MIN_DISKS, Simulation};
use crate::physics::cells::CellGrid;
use crate::physics::disk::{Disk, Geometry};
use crate::physics::neighbours::MAX_CANDIDATES;
use crate::physics::queue::EventQueue;
use crate::physics::tallies::Tallies;
use crate::physics::theory::MeanField;

impl Simulation {
    /// A simulation of disks at `positions` (m, inside the box) with
    /// `velocities` (m/s) at time 0, elastic and undriven until told
    /// otherwise. `rng` drives the kicks.
    ///
    /// Panics if the slices differ in length, fewer than two disks are given
    /// or the box is under three diameters wide ([`Params::validate`]
    /// rejects such input first).
    ///
    /// [`Params::validate`]: super::params::Params::validate
    pub fn new(
        geometry: Geometry,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        rng: Pcg64Mcg,
    ) -> Self {
        let mut sim = Self::unpredicted(geometry, positions, velocities, rng);
        sim.predict_all();
        sim
    }

    /// [`Simulation::new`] from positions and velocities it may drop once
    /// its disks hold them, before the first prediction allocates its
    /// working space: the peak memory of building a large gas is then the
    /// simulation's own (32 bytes a disk less).
    pub fn from_vecs(
        geometry: Geometry,
        positions: Vec<[f64; 2]>,
        velocities: Vec<[f64; 2]>,
        rng: Pcg64Mcg,
    ) -> Self {
        let mut sim = Self::unpredicted(geometry, &positions, &velocities, rng);
        drop((positions, velocities));
        sim.predict_all();
        sim
    }

    /// The simulation of [`Simulation::new`] before its first prediction.
    fn unpredicted(
        geometry: Geometry,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        rng: Pcg64Mcg,
    ) -> Self {
        assert_eq!(positions.len(), velocities.len());
        let n = positions.len();
        assert!(n >= 2, "need at least two disks");
        let sigma = 2.0 * geometry.radius;
        let mut cells = CellGrid::new(geometry.side, sigma);
        // Only a box over 65535 diameters wide has wider cells, and its grid
        // of 4 × 10⁹ cells does not fit in memory anyway.
        assert!(
            9 * cells.capacity() <= MAX_CANDIDATES,
            "cells of {} m hold up to {} disks, more than the {MAX_CANDIDATES} candidates of a \
             prediction allow",
            cells.cell_side(),
            cells.capacity()
        );
        let disks: Vec<Disk> = positions
            .iter()
            .zip(velocities)
            .enumerate()
            .map(|(i, (p, v))| {
                // Into [0, L): `rem_euclid` of a tiny negative number rounds
                // to L itself, which would put the disk on the far edge of
                // cell 0.
                let wrap = |x: f64| {
                    let w = x.rem_euclid(geometry.side);
                    if w < geometry.side { w } else { 0.0 }
                };
                let pos = [wrap(p[0]), wrap(p[1])];
                let (cx, cy) = cells.locate(pos[0], pos[1]);
                let slot = cells.insert(cells.index(cx, cy), i as u32);
                Disk {
                    pos,
                    vel: *v,
                    t: 0.0,
                    last_collision: f64::NEG_INFINITY,
                    events: 0,
                    cell: [cx as u16, cy as u16],
                    crossing_axis: 0,
                    slot,
                }
            })
            .collect();
        let nu = n as f64 * std::f64::consts::PI * geometry.radius * geometry.radius
            / (geometry.side * geometry.side);
        let enskog_coefficient =
            MeanField::new(nu, geometry.radius, geometry.v_r, 1.0, 0.0, 0.0).g_r / 2.0;
        let mut sim = Simulation {
            geometry,
            sigma2: sigma * sigma,
            cells,
            queue: EventQueue::default(),
            restitution: 1.0,
            t_c: 0.0,
            driving: None,
            kick_origin: 0.0,
            kicks_since_origin: 0,
            next_kick: f64::INFINITY,
            time: 0.0,
            rng,
            kinetic: 0.0,
            energy_clock: 0.0,
            tallies: Tallies::default(),
            runaway_limit: f64::INFINITY,
            enskog_coefficient,
            watch_events: 0,
            watch_start: 0.0,
            kick_buffer: Vec::new(),
            identity: (0..n as u32).collect(),
            storage: (0..n as u32).collect(),
            unstable_driving_allowed: false,
            reorder_at: if n >= REORDER_MIN_DISKS {
                REORDER_COLLISIONS_PER_DISK * n as u64
            } else {
                u64::MAX
            },
            scratch: Box::default(),
            pending: Default::default(),
            disks,
        };
        sim.kinetic = sim.kinetic_energy();
        sim
    }

    /// A simulation seeded from an integer (convenience for tests and tools).
    pub fn with_seed(
        geometry: Geometry,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        seed: u64,
    ) -> Self {
        Self::new(
            geometry,
            positions,
            velocities,
            Pcg64Mcg::seed_from_u64(seed),
        )
    }

    // ----- settings -------------------------------------------------------
}
