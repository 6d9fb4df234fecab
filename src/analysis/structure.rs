//! Local structure of a disk configuration: the bond-orientational
//! (hexatic) order of each disk, which is near 1 inside the crystalline
//! clusters of the paper's Fig. 1 and drops at their domain boundaries, at
//! vacancies and in the gas.

/// Neighbours are disks closer than this many diameters (between the first
/// and second shell of a triangular crystal, at 1 and √3 diameters).
pub const NEIGHBOUR_CUTOFF: f64 = 1.4;

/// Local hexatic order of every disk in a periodic square box of side
/// `side`, disk diameter `sigma` (same length unit):
///
/// `q6_j = |Σ_k exp(6 i θ_jk)| / 6`, summed over the neighbours `k` closer
/// than [`NEIGHBOUR_CUTOFF`] diameters, `θ_jk` the bond angle.
///
/// Dividing by 6 rather than by the number of neighbours makes a disk of a
/// perfect triangular crystal 1 and an isolated gas disk 0 (a disk with
/// one neighbour would otherwise count as perfectly ordered); values are
/// capped at 1 (seven or more close neighbours). O(N) with a cell grid.
/// For repeated measurements keep a [`HexaticOrder`], which reuses its
/// memory.
pub fn local_hexatic_order(positions: &[[f64; 2]], side: f64, sigma: f64) -> Vec<f64> {
    HexaticOrder::default()
        .compute(positions, side, sigma)
        .to_vec()
}

/// The local hexatic order of [`local_hexatic_order`] with its working
/// space kept between calls (cell list, bond sums, the result), so that a
/// run measuring it at every sample allocates nothing.
///
/// No trigonometry: `exp(6iθ)` of a bond `(dx, dy)` of length `r` is
/// `((dx + i dy)/r)⁶`, three complex squarings and cubings of the bond
/// divided by `r⁶`. Each bond is visited once (see
/// [`CellList::for_each_close_pair`]) and counts for both its disks: the
/// reverse bond has the angle `θ + π`, and `6π` is a whole turn.
#[derive(Clone, Debug, Default)]
pub struct HexaticOrder {
    cells: CellList,
    /// Σ exp(6iθ) of each disk's bonds, as (re, im).
    sum: Vec<[f64; 2]>,
    /// q6 of each disk.
    q6: Vec<f64>,
}

impl HexaticOrder {
    /// The q6 of the last [`HexaticOrder::compute`] (empty before it).
    pub fn values(&self) -> &[f64] {
        &self.q6
    }

    /// The q6 of every disk at `positions` (see [`local_hexatic_order`]).
    pub fn compute(&mut self, positions: &[[f64; 2]], side: f64, sigma: f64) -> &[f64] {
        let n = positions.len();
        let cutoff = NEIGHBOUR_CUTOFF * sigma;
        self.sum.clear();
        self.sum.resize(n, [0.0; 2]);
        let sum = &mut self.sum;
        self.cells
            .for_each_close_pair(positions, side, cutoff, |i, k, dx, dy| {
                let r2 = dx * dx + dy * dy;
                // (dx + i dy)² and then its cube: (dx + i dy)⁶, over r⁶.
                let (a, b) = (dx * dx - dy * dy, 2.0 * dx * dy);
                let (a2, b2) = (a * a - b * b, 2.0 * a * b);
                let (re, im) = (a2 * a - b2 * b, a2 * b + b2 * a);
                let r6 = r2 * r2 * r2;
                for j in [i, k] {
                    let s = &mut sum[j as usize];
                    s[0] += re / r6;
                    s[1] += im / r6;
                }
            });
        self.q6.clear();
        self.q6
            .extend(self.sum.iter().map(|s| (s[0].hypot(s[1]) / 6.0).min(1.0)));
        &self.q6
    }
}

/// Disks sorted into the cells of a periodic square box, to visit every
/// pair closer than a cutoff once in O(N); its memory is kept between
/// calls.
#[derive(Clone, Debug, Default)]
pub struct CellList {
    /// First member of each cell in `order` (one more entry than cells).
    start: Vec<u32>,
    /// Disk indices sorted by cell.
    order: Vec<u32>,
    /// Each disk's cell.
    cell: Vec<u32>,
}

impl CellList {
    /// Calls `visit(i, k, dx, dy)` once for every pair of disks
    /// (each once, in no particular order) closer than `cutoff` in the periodic box of
    /// side `side`, with `(dx, dy)` the nearest image of `k` seen from `i`.
    /// Coincident disks (distance 0) are no pair.
    pub fn for_each_close_pair(
        &mut self,
        positions: &[[f64; 2]],
        side: f64,
        cutoff: f64,
        mut visit: impl FnMut(u32, u32, f64, f64),
    ) {
        let n = positions.len();
        let cells = ((side / cutoff).floor() as usize).max(1);
        let mut bond = |i: u32, k: u32| {
            let (p, q) = (positions[i as usize], positions[k as usize]);
            // The nearest image; `round` would be a library call.
            let half = 0.5 * side;
            let near = |d: f64| {
                if d.abs() > half {
                    d - side * (d / side).round()
                } else {
                    d
                }
            };
            let (dx, dy) = (near(q[0] - p[0]), near(q[1] - p[1]));
            let r2 = dx * dx + dy * dy;
            if r2 < cutoff * cutoff && r2 != 0.0 {
                visit(i, k, dx, dy);
            }
        };
        if cells < 3 {
            // A box under three cells wide: the 3×3 neighbourhood would
            // hold a cell twice, so every pair is looked at (a handful of
            // disks).
            for i in 0..n as u32 {
                for k in i + 1..n as u32 {
                    bond(i, k);
                }
            }
            return;
        }
        self.sort_into_cells(positions, side, cells);
        const HALF: [(usize, usize); 4] = [(1, 0), (1, 1), (0, 1), (usize::MAX, 1)];
        let (start, order) = (&self.start, &self.order);
        let members = |c: usize| &order[start[c] as usize..start[c + 1] as usize];
        for cy in 0..cells {
            for cx in 0..cells {
                let own = members(cy * cells + cx);
                for (a, &i) in own.iter().enumerate() {
                    for &k in &own[a + 1..] {
                        bond(i, k);
                    }
                }
                // The four cells right, upper right, up and upper left
                // (the column left of 0 is the last one).
                for (ox, oy) in HALF {
                    let nx = (cx + cells).wrapping_add(ox) % cells;
                    let ny = (cy + oy) % cells;
                    for &i in own {
                        for &k in members(ny * cells + nx) {
                            bond(i, k);
                        }
                    }
                }
            }
        }
    }

    /// Counting sort of the disks into `cells × cells` cells.
    fn sort_into_cells(&mut self, positions: &[[f64; 2]], side: f64, cells: usize) {
        let cell_side = side / cells as f64;
        let of = |u: f64| {
            let w = if (0.0..side).contains(&u) {
                u
            } else {
                u.rem_euclid(side)
            };
            ((w / cell_side) as usize).min(cells - 1)
        };
        self.start.clear();
        self.start.resize(cells * cells + 1, 0);
        self.cell.clear();
        for p in positions {
            let c = of(p[1]) * cells + of(p[0]);
            self.cell.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..cells * cells {
            self.start[c + 1] += self.start[c];
        }
        self.order.clear();
        self.order.resize(positions.len(), 0);
        // Fill each cell from its end, then the starts are the starts again.
        let mut end = self.start[1..].to_vec();
        for (i, &c) in self.cell.iter().enumerate().rev() {
            end[c as usize] -= 1;
            self.order[end[c as usize] as usize] = i as u32;
        }
    }
}

/// A disk counts as crystalline when its local hexatic order reaches this.
/// A disk of a triangular crystal with one of six neighbours missing has
/// 5/6 (0.83); one of a dense liquid, whose bonds point every way, well
/// under 0.5.
pub const CRYSTALLINE_Q6: f64 = 0.7;

/// Fraction of disks whose local hexatic order is at least
/// [`CRYSTALLINE_Q6`]: the cluster measure of the paper's Fig. 1 states
/// (0 in a homogeneous gas at ν = 0.34, large in the r = 0.97 state).
pub fn crystalline_fraction(q6: &[f64]) -> f64 {
    if q6.is_empty() {
        return 0.0;
    }
    q6.iter().filter(|&&q| q >= CRYSTALLINE_Q6).count() as f64 / q6.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition written out: for each disk, every other disk by
    /// minimum image, the bond angle by atan2, `exp(6iθ)` by cos and sin.
    fn by_definition(positions: &[[f64; 2]], side: f64, sigma: f64) -> Vec<f64> {
        let cutoff = NEIGHBOUR_CUTOFF * sigma;
        let near = |d: f64| d - side * (d / side).round();
        positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let (mut re, mut im) = (0.0f64, 0.0f64);
                for (k, q) in positions.iter().enumerate() {
                    let (dx, dy) = (near(q[0] - p[0]), near(q[1] - p[1]));
                    if k != i && dx * dx + dy * dy < cutoff * cutoff {
                        let theta = dy.atan2(dx);
                        re += (6.0 * theta).cos();
                        im += (6.0 * theta).sin();
                    }
                }
                (re.hypot(im) / 6.0).min(1.0)
            })
            .collect()
    }

    #[test]
    fn triangular_crystal_is_one_and_a_gas_disk_is_zero() {
        // 12 × 12 triangular crystal of spacing 1 in a box that fits it
        // periodically only along x: use a big box and look at the middle.
        let mut pos = Vec::new();
        for row in 0..12 {
            for col in 0..12 {
                let x = col as f64 + 0.5 * (row % 2) as f64;
                let y = row as f64 * 3f64.sqrt() / 2.0;
                pos.push([x + 20.0, y + 20.0]);
            }
        }
        pos.push([5.0, 5.0]); // a lone disk
        let q = local_hexatic_order(&pos, 60.0, 1.0);
        let middle = 6 * 12 + 6;
        assert!((q[middle] - 1.0).abs() < 1e-12, "{}", q[middle]);
        assert_eq!(q[pos.len() - 1], 0.0);
        // an edge disk of the crystal has fewer neighbours
        assert!(q[0] < 0.6);
    }

    #[test]
    fn square_lattice_has_no_hexatic_order() {
        let mut pos = Vec::new();
        for i in 0..10 {
            for j in 0..10 {
                pos.push([i as f64 * 1.05, j as f64 * 1.05]);
            }
        }
        // four neighbours at 90°: exp(6iθ) = ±1 alternate, sum 0
        let q = local_hexatic_order(&pos, 10.5, 1.0);
        assert!(q.iter().all(|&v| v < 1e-9), "{:?}", &q[..3]);
    }

    #[test]
    fn agrees_with_the_definition_on_random_and_clustered_gases() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let mut scratch = HexaticOrder::default();
        // A gas, a dense random packing, and boxes of 3, 4 and 2 cells
        // (the last takes the path over all pairs), periodic images across
        // every edge.
        let mut configurations: Vec<(Vec<[f64; 2]>, f64)> = Vec::new();
        for (n, side) in [(400, 30.0), (900, 33.0), (30, 4.3), (40, 5.9), (8, 2.9)] {
            let pos = (0..n)
                .map(|_| [rng.random_range(0.0..side), rng.random_range(0.0..side)])
                .collect();
            configurations.push((pos, side));
        }
        // A crystal with thermal displacements and vacancies filling a box
        // of 20 × 20 spacings (so q6 near 1 and its defects are covered).
        let mut crystal = Vec::new();
        for row in 0..23 {
            for col in 0..20 {
                if rng.random::<f64>() < 0.05 {
                    continue;
                }
                let x = col as f64 + 0.5 * (row % 2) as f64 + rng.random_range(-0.05..0.05);
                let y = row as f64 * 0.866 + rng.random_range(-0.05..0.05);
                crystal.push([x.rem_euclid(20.0), y.rem_euclid(20.0)]);
            }
        }
        configurations.push((crystal, 20.0));
        for (pos, side) in configurations {
            let n = pos.len();
            let expected = by_definition(&pos, side, 1.0);
            // The scratch is reused: earlier, larger inputs leave nothing behind.
            let got = scratch.compute(&pos, side, 1.0);
            assert_eq!(got.len(), n);
            for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
                assert!((g - e).abs() < 1e-12, "n = {n}, disk {i}: {g} against {e}");
            }
            assert!(expected.iter().any(|&q| q > 0.05), "bonds exist (n = {n})");
        }
    }
}
