//! What the gas looks like now: read-only views of the engine's state
//! (positions brought to the present, energies, tallies), for the run
//! protocol, the window and the tests. None of them changes an event.

use super::Simulation;
use crate::physics::disk::{Disk, Geometry};
use crate::physics::state::GasState;
use crate::physics::tallies::Tallies;

impl Simulation {
    /// Number of disks.
    pub fn len(&self) -> usize {
        self.disks.len()
    }

    /// Whether there are no disks (never: at least two).
    pub fn is_empty(&self) -> bool {
        self.disks.is_empty()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Geometry and units.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    /// Cells per box side.
    pub fn cells_per_side(&self) -> usize {
        self.cells.per_side()
    }

    /// The disks as stored (positions at their own times), in storage
    /// order, which changes as the gas moves (see
    /// [`Simulation::identities`]); for anything per disk use
    /// [`Simulation::positions`] and [`Simulation::velocities`], which go
    /// by identity.
    pub fn disks(&self) -> &[Disk] {
        &self.disks
    }

    /// Where in [`Simulation::disks`] the disk of each identity is stored.
    pub fn storage_places(&self) -> &[u32] {
        &self.storage
    }

    /// The identity (number at creation, the index into the positions
    /// given to [`Simulation::new`]) of the disk at each place of
    /// [`Simulation::disks`].
    pub fn identities(&self) -> &[u32] {
        &self.identity
    }

    /// Positions at the present, wrapped into the box, m, by identity.
    pub fn positions(&self) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(self.disks.len());
        self.positions_into(&mut out);
        out
    }

    /// [`Simulation::positions`] into `out` (cleared first), reusing its
    /// memory.
    pub fn positions_into(&self, out: &mut Vec<[f64; 2]>) {
        out.clear();
        out.resize(self.disks.len(), [0.0; 2]);
        self.write_positions(out.as_flattened_mut());
    }

    /// [`Simulation::positions`] into `out`, `x0 y0 x1 y1 …` (2 N values:
    /// a NumPy array's buffer, say).
    ///
    /// # Panics
    /// If `out` does not hold 2 N values.
    pub fn write_positions(&self, out: &mut [f64]) {
        assert_eq!(out.len(), 2 * self.disks.len(), "2 N positions");
        let l = self.geometry.side;
        // A disk reaches the box's edge only at its crossing, so all but
        // round-off lies inside already (`rem_euclid`, a library call, is
        // the same there).
        let wrap = |x: f64| {
            if (0.0..l).contains(&x) {
                x
            } else {
                x.rem_euclid(l)
            }
        };
        for (xy, &place) in out.chunks_exact_mut(2).zip(&self.storage) {
            let d = &self.disks[place as usize];
            let dt = self.time - d.t;
            xy[0] = wrap(d.pos[0] + d.vel[0] * dt);
            xy[1] = wrap(d.pos[1] + d.vel[1] * dt);
        }
    }

    /// [`Simulation::velocities`] into `out`, `vx0 vy0 vx1 vy1 …` (2 N
    /// values).
    ///
    /// # Panics
    /// If `out` does not hold 2 N values.
    pub fn write_velocities(&self, out: &mut [f64]) {
        assert_eq!(out.len(), 2 * self.disks.len(), "2 N velocities");
        for (v, &place) in out.chunks_exact_mut(2).zip(&self.storage) {
            v.copy_from_slice(&self.disks[place as usize].vel);
        }
    }

    /// Velocities, m/s, by identity.
    pub fn velocities(&self) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(self.disks.len());
        self.velocities_into(&mut out);
        out
    }

    /// [`Simulation::velocities`] into `out` (cleared first), reusing its
    /// memory.
    pub fn velocities_into(&self, out: &mut Vec<[f64; 2]>) {
        out.clear();
        out.extend(
            self.storage
                .iter()
                .map(|&place| self.disks[place as usize].vel),
        );
    }

    /// The gas now, as a plain record (positions wrapped into the box).
    pub fn state(&self) -> GasState {
        GasState {
            side: self.geometry.side,
            radius: self.geometry.radius,
            time: self.time,
            positions: self.positions(),
            velocities: self.velocities(),
        }
    }

    /// Kinetic energy `E = (m/2) Σ v²`, summed afresh, J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.geometry.mass
            * self
                .disks
                .iter()
                .map(|d| d.vel[0] * d.vel[0] + d.vel[1] * d.vel[1])
                .sum::<f64>()
    }

    /// Temperature `T = E / (N m v_r²)` (paper's units), summed afresh.
    pub fn temperature(&self) -> f64 {
        self.kinetic_energy() / self.energy_unit()
    }

    /// Temperature from the kinetic energy the engine keeps event by event:
    /// O(1), and equal to [`Simulation::temperature`] up to round-off.
    pub fn running_temperature(&self) -> f64 {
        self.kinetic / self.energy_unit()
    }

    /// `N m v_r²`, J: the energy of temperature 1.
    pub fn energy_unit(&self) -> f64 {
        self.disks.len() as f64 * self.geometry.mass * self.geometry.v_r * self.geometry.v_r
    }

    /// Total momentum `m Σ v`, kg·m/s.
    pub fn momentum(&self) -> [f64; 2] {
        let s = self
            .disks
            .iter()
            .fold([0.0, 0.0], |a, d| [a[0] + d.vel[0], a[1] + d.vel[1]]);
        [s[0] * self.geometry.mass, s[1] * self.geometry.mass]
    }

    /// Running sums up to the present.
    pub fn tallies(&self) -> Tallies {
        let mut t = self.tallies;
        t.energy_time += self.kinetic * (self.time - self.energy_clock);
        t
    }

    /// Smallest centre distance over all touching-range pairs at the
    /// present, in diameters (1 or more when no disks overlap). O(N).
    pub fn min_pair_distance(&self) -> f64 {
        let pos = self.positions();
        let l = self.geometry.side;
        let mut best = f64::INFINITY;
        for (i, d) in self.disks.iter().enumerate() {
            let (cx, cy) = d.cell();
            for oy in -1..=1 {
                let (ny, _) = self.cells.neighbour(cy, oy);
                for ox in -1..=1 {
                    let (nx, _) = self.cells.neighbour(cx, ox);
                    for &k in self.cells.members(self.cells.index(nx, ny)) {
                        let k = k as usize;
                        if k <= i {
                            continue;
                        }
                        let mut dx = (pos[i][0] - pos[k][0]).abs();
                        let mut dy = (pos[i][1] - pos[k][1]).abs();
                        dx = dx.min(l - dx);
                        dy = dy.min(l - dy);
                        best = best.min(dx * dx + dy * dy);
                    }
                }
            }
        }
        best.sqrt() / (2.0 * self.geometry.radius)
    }
}
