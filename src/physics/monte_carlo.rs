//! Hard-disk Metropolis Monte Carlo of positions: the equilibrium
//! configuration of the elastic gas, for starting large gases.
//!
//! In equilibrium the positions of elastic hard disks are distributed
//! uniformly over the configurations without overlap, independently of the
//! velocities, which are Maxwellian. Moves of one disk at a time by a
//! uniform step in `[-s, s]²`, accepted when the disk then overlaps none,
//! leave that distribution invariant; sweeps of them melt the start lattice
//! into the hard-disk fluid without any collision being processed. A sweep
//! visits the disks cell by cell, of a grid laid at a random offset, each
//! cell's disks in a random order, and refuses moves out of a disk's cell,
//! so that the order of the moves never depends on the positions and the
//! sweep as a whole keeps the distribution exactly ([`Sweeper::sweep`]).
//! Between sweeps the step adapts to the acceptance, which does depend on
//! the state; at ν = 0.34 it reaches its cap of half a diameter at the fifth
//! sweep and stays there, so from then on the sweeps are one fixed, exactly
//! invariant kernel.
//! The disks are stored in cell order, so a sweep reads memory almost in
//! sequence: about 70 ns a disk
//! at 10⁶ disks, where an event-driven collision costs 2.5-3 µs
//! (`docs/performance.md`). The run driver uses it for large gases
//! ([`Equilibration::MonteCarlo`]).
//!
//! **When the lattice is forgotten.** The start lattice's Bragg peaks, of
//! wave number at least `k = 2π/b` (`b = L/√N`, the spacing of the square
//! lattice of this density; a triangular lattice's are larger), fade as
//! `N exp(-k² s²)` for displacements of variance `s²` per axis from the
//! sites. The sweeps stop once the measured mean square displacement per
//! axis reaches `ln(N / LATTICE_MEMORY) / k²`, where the peaks are below
//! [`LATTICE_MEMORY`] of a fluid's structure factor, which is about 1 there:
//! 1.1 diameters² at ν = 0.34 and N = 10⁶, 68 sweeps (4.8 s). The contact
//! value of the pair distribution, which sets the collision frequency, is
//! local and relaxes within a few sweeps.
//!
//! [`Equilibration::MonteCarlo`]: super::params::Equilibration::MonteCarlo

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Largest share of a fluid's structure factor the start lattice's Bragg
/// peaks may keep when the sweeps stop.
pub const LATTICE_MEMORY: f64 = 1e-2;
/// The step adapts after each sweep to keep the acceptance in this band.
const ACCEPTANCE_BAND: (f64, f64) = (0.3, 0.5);
/// First step, in diameters.
const FIRST_STEP_DIAMETERS: f64 = 0.25;
/// Largest step, in diameters.
const MAX_STEP_DIAMETERS: f64 = 0.5;
/// At most this many sweeps: a solid (ν above about 0.7) does not wander
/// from its lattice, and dense fluids diffuse slowly (N = 65536 reaches the
/// target in 57 sweeps at ν = 0.34 and 198 at 0.5, not in 400 at 0.6); the
/// summary then says the target was not reached. (At ν = 0.6 the 20 mean
/// free times of the event-driven equilibration move the disks less still:
/// a mean square displacement of about half a diameter², Enskog's
/// self-diffusion.)
pub const MAX_SWEEPS: u32 = 400;

/// What the sweeps did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloSummary {
    /// Sweeps made (each tries to move every disk once).
    pub sweeps: u32,
    /// Share of the moves accepted, over all sweeps.
    pub acceptance: f64,
    /// The last sweep's step: its largest move per axis, m.
    pub step: f64,
    /// Mean square displacement per axis from the start, m².
    pub displacement2: f64,
    /// The displacement the sweeps aim for (module docs), m².
    pub target_displacement2: f64,
    /// Whether the target was reached within [`MAX_SWEEPS`].
    pub reached: bool,
}

/// Mean square displacement per axis after which the start lattice's Bragg
/// peaks are below [`LATTICE_MEMORY`] (module docs), m².
pub fn target_displacement2(n: usize, side: f64) -> f64 {
    let b = side / (n as f64).sqrt();
    let k = std::f64::consts::TAU / b;
    (n as f64 / LATTICE_MEMORY).ln() / (k * k)
}

/// Sweeps of Metropolis moves over the disks at `positions` (m, in the
/// periodic box `[0, side)²`, no two closer than `sigma`) until they have
/// forgotten the start lattice (module docs) or [`MAX_SWEEPS`] are made.
/// `positions` comes back in the order of the last sweep's cells (row by
/// row), which keeps a simulation built from it local in memory; which disk
/// is which does not matter in an equilibrium whose velocities are drawn
/// independently.
///
/// Panics if the box is not wider than three diameters
/// ([`super::params::Params::validate`] rejects such input first).
pub fn equilibrate(
    positions: &mut Vec<[f64; 2]>,
    side: f64,
    sigma: f64,
    rng: &mut impl Rng,
) -> MonteCarloSummary {
    assert!(side > 3.0 * sigma, "box of {side} m under three diameters");
    let n = positions.len();
    let target = target_displacement2(n, side);
    let mut gas = Sweeper::new(std::mem::take(positions));
    let mut step = FIRST_STEP_DIAMETERS * sigma;
    let (mut tried, mut accepted) = (0u64, 0u64);
    let mut sweeps = 0;
    let mut displacement2 = 0.0;
    let mut last_step = 0.0;
    while sweeps < MAX_SWEEPS && displacement2 < target {
        // Cells at least σ + 2s wide (a margin against the rounding of the
        // division), at least three per side.
        step = step.min(0.5 * (side / 3.0 - sigma) * (1.0 - 1e-9));
        let m = ((side / ((sigma + 2.0 * step) * (1.0 + 1e-12))).floor() as usize).max(3);
        let got = gas.sweep(side, sigma, m, step, rng);
        last_step = step;
        sweeps += 1;
        tried += n as u64;
        accepted += got;
        let rate = got as f64 / n as f64;
        if rate > ACCEPTANCE_BAND.1 {
            step = (step * 1.2).min(MAX_STEP_DIAMETERS * sigma);
        } else if rate < ACCEPTANCE_BAND.0 {
            step *= 0.8;
        }
        displacement2 = gas.mean_square_displacement() / 2.0;
    }
    *positions = gas.into_positions(side);
    MonteCarloSummary {
        sweeps,
        acceptance: accepted as f64 / tried.max(1) as f64,
        step: last_step,
        displacement2,
        target_displacement2: target,
        reached: displacement2 >= target,
    }
}

/// The disks of the sweeps, stored in the order of their cells.
struct Sweeper {
    /// Positions relative to the grid's corner `origin`, m, in `[0, side)`.
    positions: Vec<[f64; 2]>,
    /// The corner of the last sweep's grid, m (box coordinates).
    origin: [f64; 2],
    /// Displacement from the start, m (unwrapped).
    displacement: Vec<[f64; 2]>,
    /// First disk of each cell, and one past the last: `m² + 1` entries.
    starts: Vec<u32>,
    /// Working space of the counting sort.
    cell_of: Vec<u32>,
    spare_positions: Vec<[f64; 2]>,
    spare_displacement: Vec<[f64; 2]>,
}

impl Sweeper {
    fn new(positions: Vec<[f64; 2]>) -> Self {
        let n = positions.len();
        Sweeper {
            positions,
            origin: [0.0; 2],
            displacement: vec![[0.0; 2]; n],
            starts: Vec::new(),
            cell_of: Vec::new(),
            spare_positions: Vec::new(),
            spare_displacement: Vec::new(),
        }
    }

    fn mean_square_displacement(&self) -> f64 {
        self.displacement
            .iter()
            .map(|d| d[0] * d[0] + d[1] * d[1])
            .sum::<f64>()
            / self.displacement.len() as f64
    }

    /// Lays a grid of `m × m` cells with its corner at `origin` (box
    /// coordinates) and sorts the disks into it, row by row (a counting
    /// sort). Positions are kept relative to the grid's corner, wrapped into
    /// `[0, side)`, so that each cell is a plain square of them.
    fn sort_into_cells(&mut self, side: f64, m: usize, origin: [f64; 2]) {
        let n = self.positions.len();
        let shift = [origin[0] - self.origin[0], origin[1] - self.origin[1]];
        self.origin = origin;
        for p in &mut self.positions {
            *p = [wrap(p[0] - shift[0], side), wrap(p[1] - shift[1], side)];
        }
        let scale = m as f64 / side;
        let cell = |u: f64| ((u * scale) as usize).min(m - 1);
        self.cell_of.clear();
        self.cell_of.extend(
            self.positions
                .iter()
                .map(|p| (cell(p[1]) * m + cell(p[0])) as u32),
        );
        self.starts.clear();
        self.starts.resize(m * m + 1, 0);
        for &c in &self.cell_of {
            self.starts[c as usize + 1] += 1;
        }
        for c in 0..m * m {
            self.starts[c + 1] += self.starts[c];
        }
        self.spare_positions.resize(n, [0.0; 2]);
        self.spare_displacement.resize(n, [0.0; 2]);
        // `starts[c]` runs ahead as cell c fills and ends at `starts[c + 1]`'s
        // old value; shifted back below.
        for i in 0..n {
            let c = self.cell_of[i] as usize;
            let k = self.starts[c] as usize;
            self.starts[c] += 1;
            self.spare_positions[k] = self.positions[i];
            self.spare_displacement[k] = self.displacement[i];
        }
        for c in (1..=m * m).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
        std::mem::swap(&mut self.positions, &mut self.spare_positions);
        std::mem::swap(&mut self.displacement, &mut self.spare_displacement);
    }

    /// The positions in box coordinates, in `[0, side)`.
    fn into_positions(mut self, side: f64) -> Vec<[f64; 2]> {
        let o = self.origin;
        for p in &mut self.positions {
            *p = [wrap(p[0] + o[0], side), wrap(p[1] + o[1], side)];
        }
        self.positions
    }

    /// One sweep over a grid of `m × m` cells (`side / m ≥ σ + 2 step`)
    /// laid at a random offset: cell by cell, the disks of each cell in a
    /// random order, every disk tries one move of up to `step` per axis,
    /// refused when it would leave its cell or overlap another disk. So
    /// every move is as likely as its reverse (detailed balance), no move
    /// changes which disks a cell holds, and the order of the moves depends
    /// on nothing but that partition and fresh random numbers: the sweep as
    /// a whole leaves the equilibrium distribution unchanged, exactly, which
    /// a visiting order read from the positions would not guarantee. The
    /// random offset lets disks change cells from sweep to sweep. A disk
    /// overlaps only disks of the 3 × 3 cells around its own; since every
    /// disk stays in its cell, a neighbouring cell across the grid's edge
    /// is seen through one periodic image, the box added or subtracted.
    /// Returns the moves accepted.
    fn sweep(&mut self, side: f64, sigma: f64, m: usize, step: f64, rng: &mut impl Rng) -> u64 {
        debug_assert!(m >= 3 && side / m as f64 >= sigma + 2.0 * step);
        let w = side / m as f64;
        let origin = [
            wrap(w * rng.random::<f64>(), side),
            wrap(w * rng.random::<f64>(), side),
        ];
        self.sort_into_cells(side, m, origin);
        // a random order within each cell (Fisher-Yates over its slots)
        for c in 0..m * m {
            let (a, b) = (self.starts[c] as usize, self.starts[c + 1] as usize);
            for k in (a + 1..b).rev() {
                let j = a + rng.random_range(0..=k - a);
                self.positions.swap(k, j);
                self.displacement.swap(k, j);
            }
        }
        let scale = m as f64 / side;
        let cell = |u: f64| ((u * scale) as usize).min(m - 1);
        let inside = |u: f64, c: usize| u >= 0.0 && u < side && cell(u) == c;
        let sigma2 = sigma * sigma;
        let mut accepted = 0;
        // Per neighbouring column span: (first cell, one past the last
        // cell, x shift); one contiguous span inside the grid, two at its
        // left and right edges.
        let spans = |cx: usize| -> ([(usize, usize, f64); 2], usize) {
            if cx == 0 {
                ([(m - 1, m, -side), (0, 2, 0.0)], 2)
            } else if cx == m - 1 {
                ([(m - 2, m, 0.0), (0, 1, side)], 2)
            } else {
                ([(cx - 1, cx + 2, 0.0), (0, 0, 0.0)], 1)
            }
        };
        for cy in 0..m {
            let rows = [
                ((cy + m - 1) % m, if cy == 0 { -side } else { 0.0 }),
                (cy, 0.0),
                ((cy + 1) % m, if cy == m - 1 { side } else { 0.0 }),
            ];
            for cx in 0..m {
                let (cols, k) = spans(cx);
                let own = cy * m + cx;
                for i in self.starts[own] as usize..self.starts[own + 1] as usize {
                    let d = [
                        step * (2.0 * rng.random::<f64>() - 1.0),
                        step * (2.0 * rng.random::<f64>() - 1.0),
                    ];
                    let p = self.positions[i];
                    let q = [p[0] + d[0], p[1] + d[1]];
                    if !(inside(q[0], cx) && inside(q[1], cy)) {
                        continue;
                    }
                    let blocked = rows.iter().any(|&(row, sy)| {
                        cols[..k].iter().any(|&(c0, c1, sx)| {
                            let (a, b) = (
                                self.starts[row * m + c0] as usize,
                                self.starts[row * m + c1] as usize,
                            );
                            self.positions[a..b].iter().zip(a..b).any(|(o, j)| {
                                let dx = q[0] - (o[0] + sx);
                                let dy = q[1] - (o[1] + sy);
                                dx * dx + dy * dy < sigma2 && j != i
                            })
                        })
                    });
                    if !blocked {
                        self.positions[i] = q;
                        let s = &mut self.displacement[i];
                        *s = [s[0] + d[0], s[1] + d[1]];
                        accepted += 1;
                    }
                }
            }
        }
        accepted
    }
}

/// `x` (m, at most a box outside `[0, side)`) back into `[0, side)`.
#[inline]
fn wrap(x: f64, side: f64) -> f64 {
    if x < 0.0 {
        // `x + side` of a tiny negative `x` rounds to `side` itself
        let w = x + side;
        if w < side { w } else { 0.0 }
    } else if x >= side {
        x - side
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::initial::{lattice_positions, min_distance2};
    use rand::SeedableRng;

    /// `n` disks of diameter `sigma` at area fraction `nu` on their start
    /// lattice, swept with seed `seed`: the box, the positions and the summary.
    fn melt(n: usize, nu: f64, sigma: f64, seed: u64) -> (f64, Vec<[f64; 2]>, MonteCarloSummary) {
        let side = (n as f64 * std::f64::consts::PI / nu).sqrt();
        let (mut p, _) = lattice_positions(n, side, sigma).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
        let s = equilibrate(&mut p, side, sigma, &mut rng);
        (side, p, s)
    }

    #[test]
    fn sweeps_keep_disks_apart_and_reach_the_target() {
        let (n, sigma) = (900, 2.0);
        let (side, p, s) = melt(n, 0.34, sigma, 3);
        assert_eq!(p.len(), n);
        assert!(s.reached && s.displacement2 >= s.target_displacement2);
        assert!(s.sweeps > 3 && s.sweeps < 100, "{s:?}");
        assert!(s.acceptance > 0.2 && s.acceptance < 0.7, "{s:?}");
        assert!(min_distance2(&p, side) >= sigma * sigma);
        assert!(
            p.iter()
                .all(|q| (0.0..side).contains(&q[0]) && (0.0..side).contains(&q[1]))
        );
    }

    #[test]
    fn a_box_of_three_cells_still_sweeps() {
        // 3.6 diameters wide: the step shrinks to 0.1 σ to fit three cells.
        let sigma = 1.0;
        let side = 3.6;
        let mut p = vec![[0.5, 0.5], [1.6, 0.5], [0.5, 1.6], [2.7, 2.7]];
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
        let s = equilibrate(&mut p, side, sigma, &mut rng);
        assert!(s.reached && s.step <= 0.1 * sigma, "{s:?}");
        assert!(min_distance2(&p, side) >= sigma * sigma);
    }

    #[test]
    fn a_solid_keeps_its_lattice_and_says_so() {
        // ν = 0.85, a triangular lattice 1.7% wider than a diameter: no disk
        // wanders a lattice spacing.
        let sigma = 2.0;
        let (side, p, s) = melt(400, 0.85, sigma, 2);
        assert!(!s.reached && s.sweeps == MAX_SWEEPS, "{s:?}");
        assert!(min_distance2(&p, side) >= sigma * sigma);
    }
}
