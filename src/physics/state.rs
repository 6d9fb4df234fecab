//! The gas at one instant as a plain record: what a run ends with, what a
//! dump and a trajectory frame hold, and what the window and the snapshot
//! command draw. It carries no engine state (no events, no cells), so
//! every layer above the physics can read and write it.

use super::params::MAX_DISKS;

/// [`GasState::overlapping_pairs`] stops counting here (a file whose disks
/// all sit at one place would take N²/2 comparisons).
pub const OVERLAP_COUNT_LIMIT: usize = 1_000_000;

/// The disks of the periodic square box at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GasState {
    /// Box side L, m.
    pub side: f64,
    /// Disk radius a, m.
    pub radius: f64,
    /// Time after switch-on, s.
    pub time: f64,
    /// Positions in `[0, L)²`, m.
    pub positions: Vec<[f64; 2]>,
    /// Velocities, m/s.
    pub velocities: Vec<[f64; 2]>,
}

impl GasState {
    /// Number of disks.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the record holds no disks.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Disk diameter σ = 2a, m.
    pub fn diameter(&self) -> f64 {
        2.0 * self.radius
    }

    /// Checks a state read from a file (a dump or a trajectory frame):
    /// box side finite and positive, radius in (0, L/2), between 1 and
    /// [`MAX_DISKS`] disks with a velocity each, every position finite and
    /// in the box `[0, L]` (both formats write wrapped positions), every
    /// velocity finite, the time finite. The message names the disk (from
    /// 0, in file order) and the value.
    pub fn check(&self) -> Result<(), String> {
        let l = self.side;
        if !(l.is_finite() && l > 0.0) {
            return Err(format!("box side {l} m is not a finite positive number"));
        }
        if !(self.radius.is_finite() && self.radius > 0.0 && self.radius < l / 2.0) {
            return Err(format!(
                "radius {} m is not in (0, half the box side = {} m)",
                self.radius,
                l / 2.0
            ));
        }
        if self.positions.is_empty() || self.positions.len() > MAX_DISKS {
            return Err(format!(
                "{} disks: at least 1 and at most {MAX_DISKS}",
                self.positions.len()
            ));
        }
        if self.velocities.len() != self.positions.len() {
            return Err(format!(
                "{} velocities for {} disks",
                self.velocities.len(),
                self.positions.len()
            ));
        }
        if !self.time.is_finite() {
            return Err(format!("time {} s is not finite", self.time));
        }
        for (i, (p, v)) in self.positions.iter().zip(&self.velocities).enumerate() {
            if !p.iter().all(|x| x.is_finite() && (0.0..=l).contains(x)) {
                return Err(format!(
                    "disk {i}: position ({}, {}) m is not in the box [0, {l}] m",
                    p[0], p[1]
                ));
            }
            if !v.iter().all(|x| x.is_finite()) {
                return Err(format!(
                    "disk {i}: velocity ({}, {}) m/s is not finite",
                    v[0], v[1]
                ));
            }
        }
        Ok(())
    }

    /// Pairs of disks whose centres are closer than a diameter by more
    /// than `tolerance` diameters, across the periodic boundary, counted up
    /// to [`OVERLAP_COUNT_LIMIT`], by a cell list of cells at least a
    /// diameter wide and about one per disk (O(N) for a gas, whatever its
    /// box; [`GasState::check`] first). A state the engine wrote has none
    /// beyond round-off.
    pub fn overlapping_pairs(&self, tolerance: f64) -> usize {
        let (l, sigma) = (self.side, self.diameter());
        let per_disk = (self.positions.len() as f64).sqrt().ceil() as usize;
        let per_side = match ((l / sigma).floor() as usize).clamp(1, per_disk.max(1)) {
            // fewer than three cells a side: one cell, every pair compared
            s if s < 3 => 1,
            s => s,
        };
        let cell_of = |x: f64| ((x / l * per_side as f64) as usize).min(per_side - 1);
        let mut cells: Vec<Vec<u32>> = vec![Vec::new(); per_side * per_side];
        for (i, p) in self.positions.iter().enumerate() {
            cells[cell_of(p[1]) * per_side + cell_of(p[0])].push(i as u32);
        }
        let limit = (sigma * (1.0 - tolerance)).powi(2);
        let mut pairs = 0;
        let offsets: &[isize] = if per_side > 1 { &[-1, 0, 1] } else { &[0] };
        for cy in 0..per_side {
            for cx in 0..per_side {
                let here = &cells[cy * per_side + cx];
                let mut seen = Vec::new();
                for &oy in offsets {
                    for &ox in offsets {
                        let nx = (cx as isize + ox).rem_euclid(per_side as isize) as usize;
                        let ny = (cy as isize + oy).rem_euclid(per_side as isize) as usize;
                        let other = ny * per_side + nx;
                        if seen.contains(&other) {
                            continue;
                        }
                        seen.push(other);
                        for &i in here {
                            for &k in &cells[other] {
                                if k <= i {
                                    continue;
                                }
                                let (a, b) =
                                    (self.positions[i as usize], self.positions[k as usize]);
                                let mut dx = (a[0] - b[0]).abs();
                                let mut dy = (a[1] - b[1]).abs();
                                dx = dx.min(l - dx);
                                dy = dy.min(l - dy);
                                pairs += (dx * dx + dy * dy < limit) as usize;
                                if pairs >= OVERLAP_COUNT_LIMIT {
                                    return pairs;
                                }
                            }
                        }
                    }
                }
            }
        }
        pairs
    }

    /// Root-mean-square speed `sqrt(<|v|²>)`, m/s (0 without disks).
    pub fn rms_speed(&self) -> f64 {
        let n = self.velocities.len().max(1) as f64;
        (self
            .velocities
            .iter()
            .map(|v| v[0] * v[0] + v[1] * v[1])
            .sum::<f64>()
            / n)
            .sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two(at: [f64; 2]) -> GasState {
        GasState {
            side: 1.0,
            radius: 0.01,
            time: 0.0,
            positions: vec![[0.005, 0.5], at],
            velocities: vec![[0.0; 2]; 2],
        }
    }

    #[test]
    fn overlaps_are_counted_across_the_boundary_and_damage_is_named() {
        // 0.015 apart across x = 0: overlapping; 0.03 apart: not
        assert_eq!(two([0.99, 0.5]).overlapping_pairs(1e-6), 1);
        assert_eq!(two([0.975, 0.5]).overlapping_pairs(1e-6), 0);
        assert_eq!(two([0.02, 0.5]).overlapping_pairs(1e-6), 1);
        // a large box and few disks: cells per disk, not per diameter
        let mut far = two([0.99, 0.5]);
        far.side = 100.0;
        far.positions = vec![[0.005, 0.5], [99.99, 0.5], [50.0, 50.0]];
        far.velocities = vec![[0.0; 2]; 3];
        assert_eq!(far.overlapping_pairs(1e-6), 1);
        two([0.5, 0.5]).check().unwrap();
        let e = two([1.5, 0.5]).check().unwrap_err();
        assert!(e.contains("disk 1") && e.contains("not in the box"), "{e}");
        let mut s = two([0.5, 0.5]);
        s.radius = 0.0;
        assert!(s.check().unwrap_err().contains("radius 0"));
        s.radius = 0.01;
        s.velocities[0][1] = f64::NAN;
        assert!(s.check().unwrap_err().contains("disk 0: velocity"));
    }
}
