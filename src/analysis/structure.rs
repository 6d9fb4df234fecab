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
pub fn local_hexatic_order(positions: &[[f64; 2]], side: f64, sigma: f64) -> Vec<f64> {
    let n = positions.len();
    let cutoff = NEIGHBOUR_CUTOFF * sigma;
    let cells = ((side / cutoff).floor() as usize).max(1);
    let cell_side = side / cells as f64;
    let cell_of = |p: [f64; 2]| -> (usize, usize) {
        let c = |u: f64| ((u.rem_euclid(side) / cell_side) as usize).min(cells - 1);
        (c(p[0]), c(p[1]))
    };
    // Counting sort of the disks by cell.
    let mut start = vec![0usize; cells * cells + 1];
    let keys: Vec<usize> = positions
        .iter()
        .map(|&p| {
            let (cx, cy) = cell_of(p);
            cy * cells + cx
        })
        .collect();
    for &k in &keys {
        start[k + 1] += 1;
    }
    for c in 0..cells * cells {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; n];
    for (i, &k) in keys.iter().enumerate() {
        order[fill[k]] = i;
        fill[k] += 1;
    }
    let near = |d: f64| d - side * (d / side).round();
    let reach = if cells >= 3 { 1 } else { 0 };
    let mut q6 = vec![0.0; n];
    for (i, &p) in positions.iter().enumerate() {
        let (cx, cy) = cell_of(p);
        let (mut re, mut im) = (0.0, 0.0);
        let mut visited = Vec::with_capacity(9);
        for dy in -(reach as isize)..=reach as isize {
            for dx in -(reach as isize)..=reach as isize {
                let nx = (cx as isize + dx).rem_euclid(cells as isize) as usize;
                let ny = (cy as isize + dy).rem_euclid(cells as isize) as usize;
                let c = ny * cells + nx;
                if visited.contains(&c) {
                    continue;
                }
                visited.push(c);
                for &k in &order[start[c]..start[c + 1]] {
                    if k == i {
                        continue;
                    }
                    let dx = near(positions[k][0] - p[0]);
                    let dy = near(positions[k][1] - p[1]);
                    if dx * dx + dy * dy < cutoff * cutoff {
                        let theta = dy.atan2(dx);
                        re += (6.0 * theta).cos();
                        im += (6.0 * theta).sin();
                    }
                }
            }
        }
        q6[i] = (re.hypot(im) / 6.0).min(1.0);
    }
    q6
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
}
