//! Mean-field (MF) theory of the driven granular gas, Eqs. (2)–(4) of the paper.
//!
//! Units follow the paper: the dimensionless temperature is
//! `T = E / (N T_r)` with `T_r = m v_r^2` (so `T` is the kinetic temperature
//! `k T_kin = E / N` of the 2D gas measured in units of `m v_r^2`), times are
//! in seconds, rates in s⁻¹.
//!
//! Eq. (3): `dT/dt = -G_r A T^{3/2} + H_dr T^δ`, with
//! `A = (1 - r²)/4` and `G_r = 8 a n sqrt(π T_r / m) g(ν) = 8 a n v_r sqrt(π) g(ν)`.
//!
//! Consistency check of the factors (not in the paper, derived here): for
//! elastic disks of diameter `σ = 2a` at kinetic temperature `kT`, the Enskog
//! collision frequency per disk is `ω = 2 n σ g sqrt(π kT/m)` (the swept width
//! of a disk is `2σ`), and a collision removes on average
//! `(1 - r²) kT` of energy, shared over the two partners, so
//! `d(kT)/dt = -(ω/2)(1 - r²) kT = -2 A ω kT`. With `kT = T m v_r²` this is
//! exactly `-G_r A T^{3/2}` with the `G_r` above, and `ω = G_r sqrt(T) / 2`.

use std::f64::consts::PI;

use ode_solvers::{Dopri5, OutputType, System, Vector1};

/// Contact value of the pair correlation function of hard disks,
/// `g(ν) = (1 - 7ν/16) / (1 - ν)²` (Henderson; the paper's reference
/// [jenkins85b]). Dimensionless.
pub fn contact_value(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu))
}

/// Compressibility factor `Z = P / (n kT) = 1 + 2 ν g(ν)` of elastic hard
/// disks with the contact value [`contact_value`] (equal to Henderson's
/// equation of state `(1 + ν²/8)/(1 - ν)²`).
pub fn compressibility_factor(nu: f64) -> f64 {
    1.0 + 2.0 * nu * contact_value(nu)
}

/// Dissipation coefficient `A = (1 - r²)/4` of Eq. (3). Dimensionless.
pub fn dissipation_coefficient(r: f64) -> f64 {
    (1.0 - r * r) / 4.0
}

/// Exponent `2/(3 - 2δ)` of the MF steady state, Eq. (4), and of the area
/// fraction scaling `T_mf ∝ [ν g(ν)]^{-2/(3-2δ)}`.
pub fn steady_state_exponent(delta: f64) -> f64 {
    2.0 / (3.0 - 2.0 * delta)
}

/// The inputs of Eq. (3), in the paper's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeanField {
    /// `G_r` in s⁻¹.
    pub g_r: f64,
    /// `A = (1 - r²)/4`, dimensionless.
    pub a: f64,
    /// Driving rate `H_dr` in s⁻¹ (0: freely cooling).
    pub h_dr: f64,
    /// Driving exponent δ of Eq. (1).
    pub delta: f64,
}

impl MeanField {
    /// Mean-field coefficients of a gas of `n_disks` disks of radius
    /// `radius` (m) at area fraction `nu`, restitution `r`, reference speed
    /// `v_r` (m/s), driven with `h_dr` (s⁻¹) and exponent `delta`.
    pub fn new(nu: f64, radius: f64, v_r: f64, r: f64, h_dr: f64, delta: f64) -> Self {
        let number_density = nu / (PI * radius * radius);
        let g_r = 8.0 * radius * number_density * PI.sqrt() * v_r * contact_value(nu);
        MeanField {
            g_r,
            a: dissipation_coefficient(r),
            h_dr,
            delta,
        }
    }

    /// Right-hand side of Eq. (3), `dT/dt` in s⁻¹.
    pub fn rate(&self, t: f64) -> f64 {
        -self.g_r * self.a * t.powf(1.5) + self.h_dr * t.powf(self.delta)
    }

    /// Whether Eq. (3) has a stable fixed point: driving on, dissipation on,
    /// and `δ < 3/2`.
    pub fn has_steady_state(&self) -> bool {
        self.h_dr > 0.0 && self.a > 0.0 && self.delta < 1.5
    }

    /// Eq. (4): `T_mf = (H_dr / (G_r A))^{2/(3 - 2δ)}`, or `None` when there
    /// is no stable steady state (see [`MeanField::has_steady_state`]).
    pub fn steady_temperature(&self) -> Option<f64> {
        self.has_steady_state()
            .then(|| (self.h_dr / (self.g_r * self.a)).powf(steady_state_exponent(self.delta)))
    }

    /// Enskog collision frequency of elastic disks at temperature `t`,
    /// `ω = G_r sqrt(T) / 2`, per disk (every collision counted for both
    /// partners), in s⁻¹. The collision rate of the whole gas is `N ω / 2`.
    pub fn collision_frequency(&self, t: f64) -> f64 {
        self.g_r * t.max(0.0).sqrt() / 2.0
    }

    /// Linear relaxation rate of Eq. (3) around `T_mf`, in s⁻¹:
    /// `λ = -d(dT/dt)/dT |_{T_mf} = (3/2 - δ) G_r A sqrt(T_mf) = (3 - 2δ) A ω_mf`.
    ///
    /// Derivation: `d/dT (-G_r A T^{3/2} + H T^δ) = -(3/2) G_r A T^{1/2} + δ H T^{δ-1}`,
    /// and at the fixed point `H T^{δ-1} = G_r A T^{1/2}`. The paper writes
    /// `3Aω + δ H T^{δ-1}`, i.e. `(3 + 2δ) A ω`, with the sign of the driving
    /// term flipped: that rate never vanishes, although the fixed point loses
    /// its stability at δ = 3/2. For δ = 1 our rate is `λ = H_dr / 2`
    /// (the paper: `5 H_dr / 2`); both are independent of `r`.
    pub fn relaxation_rate(&self) -> Option<f64> {
        self.steady_temperature()
            .map(|t| (1.5 - self.delta) * self.g_r * self.a * t.sqrt())
    }

    /// The same with the heating `H_dr T^δ` multiplied by `factor`: the
    /// mean-field heating evaluated for a velocity distribution other than
    /// the paper's closure `<c^{2δ}> = <c²>^δ` (for a Maxwellian, `factor`
    /// is [`maxwellian_heating_factor`]).
    pub fn with_heating_factor(&self, factor: f64) -> MeanField {
        MeanField {
            h_dr: self.h_dr * factor,
            ..*self
        }
    }

    /// The unstable fixed point of Eq. (3) for δ > 3/2,
    /// `T* = (G_r A / H_dr)^{2/(2δ-3)}` (the same expression as Eq. 4): above
    /// it the gas heats without bound, below it cools. `None` where δ ≤ 3/2
    /// or driving or dissipation is off.
    pub fn unstable_temperature(&self) -> Option<f64> {
        (self.delta > 1.5 && self.h_dr > 0.0 && self.a > 0.0)
            .then(|| (self.g_r * self.a / self.h_dr).powf(2.0 / (2.0 * self.delta - 3.0)))
    }

    /// The time Eq. (3) takes from `T(0) = t0` to an infinite temperature,
    /// s, `t_b = ∫_{t0}^∞ dT / (dT/dt)`; `None` where it never diverges
    /// (δ ≤ 1, or the heating does not outgrow the loss from `t0` on).
    /// Integrated in `ln T` by adaptive Simpson quadrature (relative
    /// tolerance 1e-10) up to `T = t0 e^{40/(δ-1)}`, the rest from the
    /// heating alone (`T^{1-δ} / ((δ-1) H_dr)`).
    pub fn blow_up_time(&self, t0: f64) -> Option<f64> {
        let grows_for_ever = self.delta > 1.0
            && self.h_dr > 0.0
            && t0 > 0.0
            && self.rate(t0) > 0.0
            && (self.a <= 0.0 || self.delta >= 1.5);
        if !grows_for_ever {
            return None;
        }
        // dt per unit ln T
        let f = |y: f64| {
            let t = t0 * y.exp();
            t / self.rate(t)
        };
        let end = 40.0 / (self.delta - 1.0);
        let body = adaptive_simpson(&f, 0.0, end, 1e-10 * f(0.0).abs().max(1e-300), 50);
        let t_end = t0 * end.exp();
        let tail = t_end.powf(1.0 - self.delta) / ((self.delta - 1.0) * self.h_dr);
        Some(body + tail)
    }

    /// Haff's law for the freely cooling gas (`H_dr = 0`):
    /// `T(t) = T0 / (1 + t/τ)²` with `1/τ = G_r A sqrt(T0) / 2`.
    pub fn haff_temperature(&self, t0: f64, t: f64) -> f64 {
        let rate = self.g_r * self.a * t0.sqrt() / 2.0;
        t0 / (1.0 + rate * t).powi(2)
    }

    /// Solution `T(t)` of Eq. (3) from `T(0) = t0`, at each of the
    /// (non-decreasing, non-negative) `times`. Integrated in `y = ln T`,
    /// which keeps `T > 0` and handles δ < 0 (heating singular at
    /// `T → 0`), with the adaptive Dormand–Prince 5(4) scheme of
    /// `ode_solvers` (relative and absolute tolerance 1e-10 on `ln T`), one
    /// integration from each requested time to the next. Past a blow-up
    /// (the step size underflows as T diverges, or T passes 1e300) the
    /// values are `f64::INFINITY`.
    pub fn solve(&self, t0: f64, times: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(times.len());
        let mut y = t0.ln();
        let mut t = 0.0;
        for &target in times {
            if target > t && y.is_finite() && y < LN_T_MAX {
                let mut stepper = Dopri5::new(
                    LogTemperature(*self),
                    t,
                    target,
                    target - t,
                    Vector1::new(y),
                    ODE_TOLERANCE,
                    ODE_TOLERANCE,
                );
                // The value at the end of the last step, which ends at
                // `target` (the dense output is not used: at a single
                // interval it returns the step before the end).
                stepper.set_output(OutputType::Sparse);
                y = match stepper.integrate() {
                    Ok(_) => stepper.y_out().last().map_or(f64::INFINITY, |v| v[0]),
                    Err(_) => f64::INFINITY,
                };
                t = target;
            }
            out.push(if y.is_finite() && y < LN_T_MAX {
                y.exp()
            } else {
                f64::INFINITY
            });
        }
        out
    }
}

/// The factor `Γ(1 + δ)` by which a Maxwellian's heating
/// `H_dr <(|v|/v_r)^{2δ}> / 2^δ` exceeds the paper's closure `H_dr T^δ`
/// (1 at δ = 0 and 1; Γ(5/2) = 1.329 at δ = 3/2, 2 at δ = 2).
pub fn maxwellian_heating_factor(delta: f64) -> f64 {
    libm::tgamma(1.0 + delta)
}

/// `∫_a^b f` by adaptive Simpson quadrature to absolute tolerance `tol`,
/// at most `depth` halvings.
fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    fn step(
        f: &dyn Fn(f64) -> f64,
        (a, fa): (f64, f64),
        (m, fm): (f64, f64),
        (b, fb): (f64, f64),
        whole: f64,
        tol: f64,
        depth: u32,
    ) -> f64 {
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        let delta = left + right - whole;
        if depth == 0 || delta.abs() <= 15.0 * tol {
            return left + right + delta / 15.0;
        }
        step(f, (a, fa), (lm, flm), (m, fm), left, tol / 2.0, depth - 1)
            + step(f, (m, fm), (rm, frm), (b, fb), right, tol / 2.0, depth - 1)
    }
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    step(f, (a, fa), (m, fm), (b, fb), whole, tol, depth)
}

/// Tolerance of the integration of Eq. (3), on `ln T`.
const ODE_TOLERANCE: f64 = 1e-10;
/// `ln T` above which Eq. (3) has blown up (T > 1e300).
const LN_T_MAX: f64 = 690.0;

/// Eq. (3) for `y = ln T`: `dy/dt = (dT/dt)/T = -G_r A e^{y/2} + H_dr e^{(δ-1) y}`.
struct LogTemperature(MeanField);

impl System<f64, Vector1<f64>> for LogTemperature {
    fn system(&self, _t: f64, y: &Vector1<f64>, dy: &mut Vector1<f64>) {
        let m = &self.0;
        dy[0] = -m.g_r * m.a * (0.5 * y[0]).exp() + m.h_dr * ((m.delta - 1.0) * y[0]).exp();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(r: f64, delta: f64) -> MeanField {
        MeanField::new(0.34, 1e-3, 1.0, r, 1.0, delta)
    }

    #[test]
    fn blow_up_times_match_the_closed_forms_of_eq3() {
        // δ = 3/2: d(T^{-1/2})/dt = (G_r A - H)/2, so t_b = 2 / ((H - G_r A) √T0)
        let mf = paper(0.9, 1.5);
        let ga = mf.g_r * mf.a;
        let heated = MeanField {
            h_dr: 1.2 * ga,
            ..mf
        };
        let t0: f64 = 0.01;
        let exact = 2.0 / ((1.2 * ga - ga) * t0.sqrt());
        let t_b = heated.blow_up_time(t0).unwrap();
        assert!((t_b / exact - 1.0).abs() < 1e-8, "{t_b} against {exact}");
        assert_eq!(
            MeanField {
                h_dr: 0.9 * ga,
                ..mf
            }
            .blow_up_time(t0),
            None
        );
        // δ = 2 from T0 above T* = (G_r A / H)²: with q = √(T*/T0),
        // t_b = 2 (-ln(1 - q) - q) / (G_r A √T*)
        let mf = MeanField {
            h_dr: 10.0 * ga,
            ..paper(0.9, 2.0)
        };
        let t_star = mf.unstable_temperature().unwrap();
        assert!((t_star - 0.01).abs() < 1e-15);
        for ratio in [1.1f64, 2.0, 50.0] {
            let q = (1.0 / ratio).sqrt();
            let exact = 2.0 * (-(1.0 - q).ln() - q) / (ga * t_star.sqrt());
            let t_b = mf.blow_up_time(ratio * t_star).unwrap();
            assert!(
                (t_b / exact - 1.0).abs() < 1e-8,
                "T0/T* = {ratio}: {t_b} against {exact}"
            );
        }
        assert_eq!(mf.blow_up_time(0.5 * t_star), None);
        // and the Maxwellian's heating, twice the closure's at δ = 2,
        // halves T*^(1/2): T*/2 is above its T* = T*/4
        assert_eq!(maxwellian_heating_factor(2.0), 2.0);
        let maxwell = mf.with_heating_factor(2.0);
        assert!((maxwell.unstable_temperature().unwrap() - t_star / 4.0).abs() < 1e-15);
        assert!(maxwell.blow_up_time(0.5 * t_star).is_some());
        // δ < 3/2 with dissipation settles instead
        assert_eq!(paper(0.9, 1.2).blow_up_time(1e-6), None);
    }

    #[test]
    fn paper_check_values() {
        // docs/physics.md: G_r = 2999 s^-1 (g = 1.9542), T_mf = 0.0367 at
        // delta = 0, r = 0.9; the paper rounds to 3.1e3, 0.0358, 2.9e2.
        let mf = paper(0.9, 0.0);
        assert!((contact_value(0.34) - 1.9542).abs() < 1e-4);
        assert!((mf.g_r - 2999.0).abs() < 1.0, "G_r = {}", mf.g_r);
        let t = mf.steady_temperature().unwrap();
        assert!((t - 0.0367).abs() < 1e-4, "T_mf = {t}");
        let omega = mf.collision_frequency(t);
        assert!((omega - 287.0).abs() < 2.0, "omega = {omega}");
    }

    #[test]
    fn henderson_equation_of_state() {
        for nu in [0.1, 0.34, 0.6] {
            let henderson = (1.0 + nu * nu / 8.0) / ((1.0 - nu) * (1.0 - nu));
            assert!((compressibility_factor(nu) - henderson).abs() < 1e-12);
        }
    }

    #[test]
    fn no_steady_state_at_or_above_three_halves() {
        assert!(paper(0.9, 1.5).steady_temperature().is_none());
        assert!(paper(0.9, 2.0).steady_temperature().is_none());
        assert!(paper(1.0, 1.0).steady_temperature().is_none());
        assert!(
            MeanField::new(0.34, 1e-3, 1.0, 0.9, 0.0, 0.0)
                .steady_temperature()
                .is_none()
        );
    }

    #[test]
    fn relaxation_rate_for_delta_one_is_half_h_dr() {
        for r in [0.3, 0.6, 0.9, 0.99] {
            let lambda = paper(r, 1.0).relaxation_rate().unwrap();
            assert!((lambda - 0.5).abs() < 1e-12, "r = {r}: {lambda}");
        }
    }

    #[test]
    fn relaxation_rate_matches_numerical_derivative() {
        for delta in [-0.5, 0.0, 0.5, 1.2] {
            let mf = paper(0.8, delta);
            let t = mf.steady_temperature().unwrap();
            let h = 1e-6 * t;
            let slope = (mf.rate(t + h) - mf.rate(t - h)) / (2.0 * h);
            let lambda = mf.relaxation_rate().unwrap();
            assert!(
                (slope + lambda).abs() < 1e-6 * lambda,
                "{delta}: {slope} {lambda}"
            );
        }
    }

    #[test]
    fn ode_matches_haff_law() {
        let mf = MeanField::new(0.34, 1e-3, 1.0, 0.9, 0.0, 0.0);
        let times: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
        let sol = mf.solve(1.0, &times);
        for (t, s) in times.iter().zip(&sol) {
            let exact = mf.haff_temperature(1.0, *t);
            assert!((s / exact - 1.0).abs() < 1e-8, "t = {t}: {s} vs {exact}");
        }
    }

    #[test]
    fn ode_matches_logistic_solution_for_delta_one() {
        // For delta = 1, u = sqrt(T) obeys du/dt = (H u - G_r A u^2)/2: a
        // logistic equation with rate H/2 and carrying capacity sqrt(T_mf).
        let mf = paper(0.9, 1.0);
        let t_mf = mf.steady_temperature().unwrap();
        let u_inf = t_mf.sqrt();
        let t0 = t_mf / 9.0;
        let u0 = t0.sqrt();
        let times: Vec<f64> = (0..40).map(|k| k as f64 * 0.5).collect();
        let sol = mf.solve(t0, &times);
        for (t, s) in times.iter().zip(&sol) {
            let u = u_inf / (1.0 + (u_inf / u0 - 1.0) * (-0.5 * mf.h_dr * t).exp());
            assert!((s / (u * u) - 1.0).abs() < 1e-8, "t = {t}");
        }
    }

    #[test]
    fn ode_reaches_steady_state_for_negative_delta() {
        let mf = paper(0.5, -0.5);
        let t_mf = mf.steady_temperature().unwrap();
        let sol = mf.solve(1e-4, &[10.0]);
        assert!((sol[0] / t_mf - 1.0).abs() < 1e-8);
    }

    #[test]
    fn ode_blow_up_is_infinite_not_nan() {
        // delta = 2 above the unstable fixed point heats in finite time.
        let mf = paper(0.9, 2.0);
        let sol = mf.solve(1e6, &[0.0, 1.0, 100.0]);
        assert!((sol[0] / 1e6 - 1.0).abs() < 1e-12);
        assert!(sol[2].is_infinite());
        assert!(sol.iter().all(|v| !v.is_nan()));
    }
}
