//! Multiplicative driving, Eq. (1): every `1/f_dr` seconds each disk gets
//! `v' = v + ξ |v|^δ v_r^{1-δ}` with `ξ = (ξ_x, ξ_y)` independent zero-mean
//! Gaussians.
//!
//! Conventions (docs/physics.md, derivation at [`Params::kick_std`]):
//! - the per-component standard deviation of ξ is
//!   `s = sqrt(T_dr / (2^δ (1 - 1/N)))`, `T_dr = H_dr / f_dr`, so that the
//!   mean-field heating is exactly `H_dr T^δ` (Eq. 2) under the paper's closure;
//! - the mean kick of each driving event is subtracted from every disk, so
//!   the total momentum stays zero (the `1 - 1/N` above restores the heating
//!   that this removes) and velocities are centre-of-mass velocities;
//! - for δ < 0 the factor `|v|^δ` is singular at rest; it is evaluated as
//!   `max(|v|, v_floor)^δ`, so a disk at or near rest gets a finite kick of
//!   typical size `s v_floor^δ v_r^{1-δ}`. With the default
//!   `v_floor = 10⁻³ m/s` (10⁻³ v_r) the heating rate of δ = -0.5 changes by
//!   about `v_floor / (2.5 s_v)` ≈ 0.2% at the paper's temperatures
//!   (`s_v = sqrt(T) v_r` the thermal speed per component); at δ = -1 the
//!   mean heating `<|v|^{-2}>` of a 2D Maxwellian diverges logarithmically
//!   without the floor, so there the floor is part of the model.
//!
//! [`Params::kick_std`]: super::params::Params::kick_std

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use super::params::Params;

/// The driving of one run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Driving {
    /// Exponent δ.
    pub delta: f64,
    /// Per-component standard deviation s of ξ (dimensionless).
    pub kick_std: f64,
    /// Reference speed v_r, m/s.
    pub v_r: f64,
    /// Speed floor for δ < 0, m/s.
    pub v_floor: f64,
    /// Time between kicks, `1/f_dr`, s.
    pub period: f64,
}

impl Driving {
    /// The driving of `p`, or `None` when `H_dr = 0` (freely cooling gas).
    pub fn from_params(p: &Params) -> Option<Self> {
        (p.h_dr > 0.0).then(|| Driving {
            delta: p.delta,
            kick_std: p.kick_std(),
            v_r: p.v_r,
            v_floor: p.v_floor,
            period: 1.0 / p.f_dr,
        })
    }

    /// The factor `w = |v|^δ v_r^{1-δ}` (m/s) of Eq. (1) for a disk of speed
    /// `speed`, with the floor for δ < 0.
    #[inline]
    pub fn amplitude(&self, speed: f64) -> f64 {
        if self.delta == 0.0 {
            self.v_r
        } else if self.delta == 1.0 {
            speed
        } else if self.delta < 0.0 {
            speed.max(self.v_floor).powf(self.delta) * self.v_r.powf(1.0 - self.delta)
        } else {
            speed.powf(self.delta) * self.v_r.powf(1.0 - self.delta)
        }
    }

    /// Draws the kicks of one driving event for disks with the given
    /// velocities into `out` (m/s), with their mean removed.
    pub fn draw(
        &self,
        velocities: impl Iterator<Item = [f64; 2]>,
        rng: &mut impl Rng,
        out: &mut Vec<[f64; 2]>,
    ) {
        out.clear();
        let mut sum = [0.0f64; 2];
        for v in velocities {
            let w = self.kick_std * self.amplitude((v[0] * v[0] + v[1] * v[1]).sqrt());
            let xi_x: f64 = StandardNormal.sample(rng);
            let xi_y: f64 = StandardNormal.sample(rng);
            let k = [w * xi_x, w * xi_y];
            sum[0] += k[0];
            sum[1] += k[1];
            out.push(k);
        }
        let n = out.len().max(1) as f64;
        let mean = [sum[0] / n, sum[1] / n];
        for k in out.iter_mut() {
            k[0] -= mean[0];
            k[1] -= mean[1];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn amplitude_is_finite_at_rest_for_negative_delta() {
        let p = Params {
            delta: -1.0,
            ..Params::default()
        };
        let d = Driving::from_params(&p).unwrap();
        let w = d.amplitude(0.0);
        assert!(w.is_finite());
        assert!((w - 1.0 / p.v_floor).abs() < 1e-9);
        assert_eq!(d.amplitude(2.0), 0.5);
    }

    #[test]
    fn kicks_have_zero_mean_and_the_stated_variance() {
        let p = Params::default(); // delta = 0: every disk kicked alike
        let d = Driving::from_params(&p).unwrap();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let mut out = Vec::new();
        let n = 1000;
        let mut sq = 0.0;
        let reps = 200;
        for _ in 0..reps {
            d.draw((0..n).map(|_| [0.0, 0.0]), &mut rng, &mut out);
            let s: [f64; 2] = out
                .iter()
                .fold([0.0, 0.0], |a, k| [a[0] + k[0], a[1] + k[1]]);
            assert!(s[0].abs() < 1e-12 && s[1].abs() < 1e-12);
            sq += out.iter().map(|k| k[0] * k[0] + k[1] * k[1]).sum::<f64>();
        }
        // E[sum |dv|^2] = 2 s^2 (1 - 1/N) N v_r^2 = 2 T_dr N v_r^2 at delta = 0
        let expected = 2.0 * (p.h_dr / p.f_dr) * n as f64 * reps as f64;
        let rel = sq / expected - 1.0;
        // sum of 4e5 squared Gaussians: relative sd sqrt(2/4e5) = 0.0022
        assert!(rel.abs() < 0.01, "{rel}");
    }
}
