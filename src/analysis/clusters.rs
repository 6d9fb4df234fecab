//! Clusters of a disk configuration: the connected groups of labelled
//! disks (crystalline ones, say) that touch within a bond length, each with
//! its size and its shape from the gyration tensor, in a periodic box.

use super::structure::CellList;

/// One cluster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cluster {
    /// Disks in it.
    pub size: usize,
    /// Radius of gyration, in the length unit of the positions (NaN when
    /// the cluster wraps around the box).
    pub radius_of_gyration: f64,
    /// Shape anisotropy `(λ₁ - λ₂)/(λ₁ + λ₂)` of the gyration tensor's
    /// eigenvalues `λ₁ ≥ λ₂`: 0 for a round or hexagonal cluster, towards 1
    /// for a thin band (NaN when it wraps around the box).
    pub anisotropy: f64,
    /// Whether it connects to its own periodic image: a band or network
    /// spanning the box, which has no size in the box and no shape.
    pub wraps: bool,
}

/// Finds the clusters with working space kept between calls.
#[derive(Clone, Debug, Default)]
pub struct ClusterFinder {
    cells: CellList,
    /// Bonds as (i, k, dx, dy), between labelled disks.
    bonds: Vec<(u32, u32, f64, f64)>,
    /// Bonds of each disk: start offsets into `adjacent` (CSR).
    start: Vec<u32>,
    adjacent: Vec<(u32, f64, f64)>,
    /// Unwrapped position of each disk of the cluster being walked.
    unwrapped: Vec<[f64; 2]>,
    seen: Vec<bool>,
    stack: Vec<u32>,
}

impl ClusterFinder {
    /// The clusters of at least `min_size` disks among the disks with
    /// `labels[i]` true: two labelled disks closer than `bond` are in the
    /// same cluster. Positions in a periodic square box of side `side`.
    /// Largest first.
    ///
    /// # Panics
    /// If `labels` and `positions` differ in length.
    pub fn find(
        &mut self,
        positions: &[[f64; 2]],
        labels: &[bool],
        side: f64,
        bond: f64,
        min_size: usize,
    ) -> Vec<Cluster> {
        assert_eq!(positions.len(), labels.len(), "one label per disk");
        let n = positions.len();
        self.bonds.clear();
        let bonds = &mut self.bonds;
        self.cells
            .for_each_close_pair(positions, side, bond, |i, k, dx, dy| {
                if labels[i as usize] && labels[k as usize] {
                    bonds.push((i, k, dx, dy));
                }
            });
        // Adjacency lists, both directions.
        self.start.clear();
        self.start.resize(n + 1, 0);
        for &(i, k, _, _) in &self.bonds {
            self.start[i as usize + 1] += 1;
            self.start[k as usize + 1] += 1;
        }
        for j in 0..n {
            self.start[j + 1] += self.start[j];
        }
        self.adjacent.clear();
        self.adjacent.resize(2 * self.bonds.len(), (0, 0.0, 0.0));
        let mut fill = self.start[..n].to_vec();
        for &(i, k, dx, dy) in &self.bonds {
            self.adjacent[fill[i as usize] as usize] = (k, dx, dy);
            fill[i as usize] += 1;
            self.adjacent[fill[k as usize] as usize] = (i, -dx, -dy);
            fill[k as usize] += 1;
        }
        self.seen.clear();
        self.seen.resize(n, false);
        self.unwrapped.clear();
        self.unwrapped.resize(n, [0.0; 2]);
        let mut clusters = Vec::new();
        let mut members = Vec::new();
        for seed in 0..n {
            if !labels[seed] || self.seen[seed] {
                continue;
            }
            // Walk the cluster, placing each disk at its parent's unwrapped
            // position plus the bond: a bond that closes a loop at a whole
            // box length from where the walk put its end wraps the box.
            members.clear();
            let mut wraps = false;
            self.seen[seed] = true;
            self.unwrapped[seed] = positions[seed];
            self.stack.push(seed as u32);
            while let Some(j) = self.stack.pop() {
                members.push(j);
                let pj = self.unwrapped[j as usize];
                let (a, b) = (self.start[j as usize], self.start[j as usize + 1]);
                for &(k, dx, dy) in &self.adjacent[a as usize..b as usize] {
                    let there = [pj[0] + dx, pj[1] + dy];
                    if self.seen[k as usize] {
                        let p = self.unwrapped[k as usize];
                        if (p[0] - there[0]).abs() > 0.5 * side
                            || (p[1] - there[1]).abs() > 0.5 * side
                        {
                            wraps = true;
                        }
                    } else {
                        self.seen[k as usize] = true;
                        self.unwrapped[k as usize] = there;
                        self.stack.push(k);
                    }
                }
            }
            if members.len() < min_size {
                continue;
            }
            let (radius_of_gyration, anisotropy) = if wraps {
                (f64::NAN, f64::NAN)
            } else {
                gyration(members.iter().map(|&j| self.unwrapped[j as usize]))
            };
            clusters.push(Cluster {
                size: members.len(),
                radius_of_gyration,
                anisotropy,
                wraps,
            });
        }
        clusters.sort_by_key(|c| std::cmp::Reverse(c.size));
        clusters
    }
}

/// Radius of gyration and anisotropy `(λ₁ - λ₂)/(λ₁ + λ₂)` of points.
fn gyration(points: impl Iterator<Item = [f64; 2]> + Clone) -> (f64, f64) {
    let n = points.clone().count() as f64;
    let (mut cx, mut cy) = (0.0, 0.0);
    for p in points.clone() {
        cx += p[0];
        cy += p[1];
    }
    let (cx, cy) = (cx / n, cy / n);
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in points {
        let (x, y) = (p[0] - cx, p[1] - cy);
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
    }
    let (sxx, syy, sxy) = (sxx / n, syy / n, sxy / n);
    let trace = sxx + syy;
    // λ₁ - λ₂ of a symmetric 2 × 2 matrix.
    let gap = ((sxx - syy).powi(2) + 4.0 * sxy * sxy).sqrt();
    let anisotropy = if trace > 0.0 { gap / trace } else { 0.0 };
    (trace.sqrt(), anisotropy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hexagonal patch of triangular crystal of spacing 1, radius `k`
    /// spacings, around the origin.
    fn hexagon_at_origin(k: i32) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        for a in -k..=k {
            for b in -k..=k {
                if (a + b).abs() <= k {
                    v.push([a as f64 + 0.5 * b as f64, b as f64 * 3f64.sqrt() / 2.0]);
                }
            }
        }
        v
    }

    /// The same patch centred at `c`, wrapped into the box.
    fn hexagon(k: i32, c: [f64; 2], side: f64) -> Vec<[f64; 2]> {
        hexagon_at_origin(k)
            .iter()
            .map(|p| {
                [
                    (c[0] + p[0]).rem_euclid(side),
                    (c[1] + p[1]).rem_euclid(side),
                ]
            })
            .collect()
    }

    #[test]
    fn a_hexagon_is_one_round_cluster_wherever_the_box_cuts_it() {
        let side = 40.0;
        for c in [[20.0, 20.0], [0.3, 39.8], [39.9, 10.0]] {
            let pos = hexagon(4, c, side);
            let labels = vec![true; pos.len()];
            let got = ClusterFinder::default().find(&pos, &labels, side, 1.4, 1);
            assert_eq!(got.len(), 1, "{c:?}");
            let cl = got[0];
            // 1 + 3k(k + 1) disks; a regular hexagon is isotropic.
            assert_eq!(cl.size, 61);
            assert!(!cl.wraps);
            assert!(cl.anisotropy < 1e-9, "{}", cl.anisotropy);
            // R_g² = Σ|r|²/n about the patch's centre, the origin.
            let exact = hexagon_at_origin(4)
                .iter()
                .map(|p| p[0] * p[0] + p[1] * p[1])
                .sum::<f64>()
                / 61.0;
            assert!((cl.radius_of_gyration - exact.sqrt()).abs() < 1e-9);
        }
    }

    #[test]
    fn a_line_is_anisotropic_and_a_band_across_the_box_wraps() {
        let side = 30.0;
        // 20 disks in a row: gyration eigenvalues (n² - 1)/12 and 0.
        let line: Vec<[f64; 2]> = (0..20).map(|k| [5.0 + k as f64, 7.0]).collect();
        let labels = vec![true; line.len()];
        let got = ClusterFinder::default().find(&line, &labels, side, 1.4, 1);
        assert_eq!(got.len(), 1);
        assert!((got[0].anisotropy - 1.0).abs() < 1e-12);
        assert!((got[0].radius_of_gyration - (399.0f64 / 12.0).sqrt()).abs() < 1e-9);
        // 30 disks round the box: one cluster, joined to its own image.
        let band: Vec<[f64; 2]> = (0..30).map(|k| [k as f64 + 0.5, 7.0]).collect();
        let got = ClusterFinder::default().find(&band, &[true; 30], side, 1.4, 1);
        assert_eq!(got.len(), 1);
        assert!(got[0].wraps && got[0].anisotropy.is_nan());
    }

    #[test]
    fn unlabelled_disks_split_clusters_and_small_ones_are_dropped() {
        let side = 50.0;
        let mut pos = hexagon(3, [10.0, 10.0], side);
        let first = pos.len();
        pos.extend(hexagon(2, [30.0, 30.0], side));
        pos.push([45.0, 45.0]);
        let mut labels = vec![true; pos.len()];
        // unlabel the first patch's centre row: the rest still touches
        // around it, so it stays one cluster of first - 7
        for (i, p) in pos.iter().enumerate().take(first) {
            if (p[1] - 10.0).abs() < 1e-9 {
                labels[i] = false;
            }
        }
        let got = ClusterFinder::default().find(&pos, &labels, side, 1.4, 2);
        let sizes: Vec<usize> = got.iter().map(|c| c.size).collect();
        // the hexagon of radius 3 has 37 disks, 7 in its middle row, which
        // was its only link between top and bottom halves: 15 and 15; the
        // second patch 19; the lone disk is under min_size.
        assert_eq!(sizes, vec![19, 15, 15]);
    }
}
