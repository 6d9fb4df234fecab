//! Initial state: disks on a lattice, velocities from a Maxwellian with zero
//! total momentum and exactly the requested temperature.

use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use thiserror::Error;

/// The start could not be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InitError {
    /// No square or triangular lattice fits the disks in the box.
    #[error(
        "cannot place N = {n} disks at area fraction nu = {nu} on a lattice: the best lattice \
         spacing is {best:.6} diameters and it must exceed 1; lower nu below {max_nu:.4} for this N"
    )]
    TooDense {
        /// Number of disks.
        n: usize,
        /// Area fraction.
        nu: f64,
        /// Best nearest-neighbour distance found, in diameters.
        best: f64,
        /// Largest area fraction the best lattice for this N reaches.
        max_nu: f64,
    },
}

/// Which lattice the disks start on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Lattice {
    /// `k × k` square lattice (up to ν = π/4).
    Square,
    /// Rows offset by half a spacing (up to close packing, for suitable N).
    Triangular,
}

/// `n` lattice sites in a periodic box of side `side`, all at least `sigma`
/// (plus a margin of 10⁻⁶ σ) apart. A square lattice of `ceil(sqrt n)²` sites
/// where it fits, else the triangular lattice with the largest spacing; when
/// the lattice has more sites than disks, the empty sites are spread evenly.
pub fn lattice_positions(
    n: usize,
    side: f64,
    sigma: f64,
) -> Result<(Vec<[f64; 2]>, Lattice), InitError> {
    let need = sigma * (1.0 + 1e-6);
    let k = (n as f64).sqrt().ceil() as usize;
    let spacing = side / k as f64;
    if spacing > need {
        let sites: Vec<[f64; 2]> = (0..k * k)
            .map(|s| {
                let (i, j) = (s % k, s / k);
                [(i as f64 + 0.5) * spacing, (j as f64 + 0.5) * spacing]
            })
            .collect();
        return Ok((spread(&sites, n), Lattice::Square));
    }
    // Triangular: nx columns, ny (even) rows, odd rows shifted by dx/2.
    let mut best: Option<(f64, usize, usize)> = None;
    for nx in 1..=n {
        let mut ny = n.div_ceil(nx);
        if ny % 2 == 1 {
            ny += 1;
        }
        let dx = side / nx as f64;
        let dy = side / ny as f64;
        let dmin = dx.min((0.25 * dx * dx + dy * dy).sqrt()).min(2.0 * dy);
        if best.is_none_or(|(d, _, _)| dmin > d) {
            best = Some((dmin, nx, ny));
        }
        if dx < sigma * 0.5 {
            break;
        }
    }
    let (dmin, nx, ny) = best.expect("at least one lattice tried");
    if dmin <= need {
        let area = side * side;
        let scale = dmin / sigma;
        let nu = n as f64 * std::f64::consts::PI * sigma * sigma / 4.0 / area;
        return Err(InitError::TooDense {
            n,
            nu,
            best: scale,
            max_nu: nu * scale * scale,
        });
    }
    let dx = side / nx as f64;
    let dy = side / ny as f64;
    let sites: Vec<[f64; 2]> = (0..nx * ny)
        .map(|s| {
            let (i, j) = (s % nx, s / nx);
            let shift = if j % 2 == 1 { 0.5 } else { 0.0 };
            [((i as f64 + 0.25 + shift) * dx), (j as f64 + 0.5) * dy]
        })
        .collect();
    Ok((spread(&sites, n), Lattice::Triangular))
}

/// `n` of the `sites`, evenly spread when there are more sites than disks.
fn spread(sites: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    let m = sites.len();
    (0..n).map(|j| sites[j * m / n]).collect()
}

/// Maxwellian velocities (m/s) for `n` disks at temperature `t` (paper's
/// units, `T = <v²>/(2 v_r²)`): each component Gaussian with standard
/// deviation `v_r sqrt(T)`, then the mean removed (zero total momentum) and
/// all velocities rescaled so the temperature is exactly `t`.
pub fn maxwellian_velocities(n: usize, t: f64, v_r: f64, rng: &mut impl Rng) -> Vec<[f64; 2]> {
    let sd = v_r * t.sqrt();
    let mut v: Vec<[f64; 2]> = (0..n)
        .map(|_| {
            let x: f64 = StandardNormal.sample(rng);
            let y: f64 = StandardNormal.sample(rng);
            [sd * x, sd * y]
        })
        .collect();
    remove_mean_and_rescale(&mut v, t, v_r);
    v
}

/// Velocities of speed `sqrt(2T) v_r` each in uniformly random directions,
/// with zero total momentum and temperature exactly `t`: a start far from
/// Maxwellian, for tests of relaxation.
pub fn equal_speed_velocities(n: usize, t: f64, v_r: f64, rng: &mut impl Rng) -> Vec<[f64; 2]> {
    let speed = v_r * (2.0 * t).sqrt();
    let mut v: Vec<[f64; 2]> = (0..n)
        .map(|_| {
            let phi = rng.random::<f64>() * std::f64::consts::TAU;
            [speed * phi.cos(), speed * phi.sin()]
        })
        .collect();
    remove_mean_and_rescale(&mut v, t, v_r);
    v
}

fn remove_mean_and_rescale(v: &mut [[f64; 2]], t: f64, v_r: f64) {
    let n = v.len() as f64;
    let mean = v.iter().fold([0.0, 0.0], |a, w| [a[0] + w[0], a[1] + w[1]]);
    let mean = [mean[0] / n, mean[1] / n];
    for w in v.iter_mut() {
        w[0] -= mean[0];
        w[1] -= mean[1];
    }
    let sum_sq: f64 = v.iter().map(|w| w[0] * w[0] + w[1] * w[1]).sum();
    if sum_sq > 0.0 {
        let scale = (2.0 * t * v_r * v_r * n / sum_sq).sqrt();
        for w in v.iter_mut() {
            w[0] *= scale;
            w[1] *= scale;
        }
    }
}

/// The smallest squared distance between two of the points `p` in the
/// periodic box of side `side`, by every pair (for tests of starts).
#[cfg(test)]
pub(crate) fn min_distance2(p: &[[f64; 2]], side: f64) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..i {
            let mut dx = (p[i][0] - p[j][0]).abs();
            let mut dy = (p[i][1] - p[j][1]).abs();
            dx = dx.min(side - dx);
            dy = dy.min(side - dy);
            best = best.min(dx * dx + dy * dy);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn min_distance(p: &[[f64; 2]], side: f64) -> f64 {
        min_distance2(p, side).sqrt()
    }

    #[test]
    fn square_lattice_at_paper_density() {
        let n = 1089;
        let side = (n as f64 * std::f64::consts::PI / 0.34).sqrt(); // a = 1
        let (p, kind) = lattice_positions(n, side, 2.0).unwrap();
        assert_eq!(kind, Lattice::Square);
        assert_eq!(p.len(), n);
        assert!(min_distance(&p, side) > 2.0);
    }

    #[test]
    fn triangular_lattice_near_close_packing() {
        let n = 1000;
        let side = (n as f64 * std::f64::consts::PI / 0.85).sqrt();
        let (p, kind) = lattice_positions(n, side, 2.0).unwrap();
        assert_eq!(kind, Lattice::Triangular);
        assert!(min_distance(&p, side) > 2.0);
    }

    #[test]
    fn too_dense_is_an_error() {
        let n = 7; // no lattice of 7 disks reaches 0.9
        let side = (n as f64 * std::f64::consts::PI / 0.9).sqrt();
        assert!(matches!(
            lattice_positions(n, side, 2.0),
            Err(InitError::TooDense { .. })
        ));
    }

    #[test]
    fn velocities_have_zero_momentum_and_exact_temperature() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
        for v in [
            maxwellian_velocities(500, 0.3, 2.0, &mut rng),
            equal_speed_velocities(500, 0.3, 2.0, &mut rng),
        ] {
            let p = v.iter().fold([0.0, 0.0], |a, w| [a[0] + w[0], a[1] + w[1]]);
            assert!(p[0].abs() < 1e-12 && p[1].abs() < 1e-12);
            let t = v.iter().map(|w| w[0] * w[0] + w[1] * w[1]).sum::<f64>() / (2.0 * 4.0 * 500.0);
            assert!((t - 0.3).abs() < 1e-14);
        }
    }
}
