//! Two-disk kinematics: when two free-flying disks touch, and what a
//! collision with normal restitution does to them.

/// Time until two disks touch, s, or `f64::INFINITY` if they never do.
///
/// `dr = r_j - r_i` (m) and `dv = v_j - v_i` (m/s) at the same instant;
/// `sigma2` is the squared contact distance (diameter², m²). Contact is the
/// smaller root of `|dr + dv t|² = σ²`, written in the cancellation-free form
/// `t = c / (-b + sqrt(b² - v² c))` with `b = dr·dv < 0`, `c = |dr|² - σ²`:
/// both terms of the denominator are positive, so no digits are lost when
/// the disks are close (`c → 0`), where the textbook `(-b - sqrt(…))/v²`
/// subtracts nearly equal numbers.
///
/// A pair that overlaps (`c ≤ 0`, by round-off) and approaches collides at
/// once (`t = 0`); a pair that separates (`b ≥ 0`) never collides.
#[inline(always)]
pub fn contact_time(dr: [f64; 2], dv: [f64; 2], sigma2: f64) -> f64 {
    let b = dr[0] * dv[0] + dr[1] * dv[1];
    let c = dr[0] * dr[0] + dr[1] * dr[1] - sigma2;
    let v2 = dv[0] * dv[0] + dv[1] * dv[1];
    let d = b * b - v2 * c;
    // Branch-free: the outcome of each test is unpredictable (half of all
    // neighbours recede), so select instead of branching.
    let t = c.max(0.0) / (d.max(0.0).sqrt() - b);
    select(b < 0.0 && d > 0.0, t, f64::INFINITY)
}

/// `if condition { a } else { b }` without a branch: the compiler otherwise
/// likes to branch when `a` is expensive, and the branch predictor then
/// guesses wrong half of the time.
#[inline(always)]
pub fn select<T>(condition: bool, a: T, b: T) -> T {
    std::hint::select_unpredictable(condition, a, b)
}

/// The TC model against inelastic collapse (Luding and McNamara, Granular
/// Matter 1, 113 (1998), the paper's refs. [luding98d] and [cafiero99]):
/// a collision at time `now` (s) is elastic when either partner's previous
/// collision, at `last_i` or `last_j` (s; −∞ for none), is less than `t_c`
/// seconds ago. Clusters of rapid collisions, where an inelastic collapse
/// would pile up infinitely many in finite time, are then elastic; every
/// collision, elastic or not, stamps both partners' clocks. `t_c = 0`
/// turns the model off.
#[inline(always)]
pub fn tc_model_is_elastic(now: f64, last_i: f64, last_j: f64, t_c: f64) -> bool {
    now - last_i < t_c || now - last_j < t_c
}

/// The result of one collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Velocity change of disk i, m/s; disk j changes by the opposite.
    pub dv_i: [f64; 2],
    /// Normal relative speed `(v_i - v_j)·n` before the collision, m/s
    /// (negative: approaching).
    pub normal_speed: f64,
    /// Centre distance at contact, m.
    pub distance: f64,
}

/// Collision of two equal smooth disks with normal restitution `e`.
///
/// `dr = r_i - r_j`, `dv = v_i - v_j`. With `n = dr/|dr|` and
/// `v_n = dv·n`, disk i's momentum changes by `-(m/2)(1 + e) v_n n` and disk
/// j's by the opposite (docs/physics.md); the kinetic energy drops by
/// `(m/4)(1 - e²) v_n²`. Disks that are not approaching (`v_n ≥ 0`, a
/// grazing contact after round-off) exchange no momentum.
#[inline]
pub fn collide(dr: [f64; 2], dv: [f64; 2], e: f64) -> Collision {
    let distance = (dr[0] * dr[0] + dr[1] * dr[1]).sqrt();
    let n = [dr[0] / distance, dr[1] / distance];
    let vn = dv[0] * n[0] + dv[1] * n[1];
    let k = if vn < 0.0 { -0.5 * (1.0 + e) * vn } else { 0.0 };
    Collision {
        dv_i: [k * n[0], k * n[1]],
        normal_speed: vn,
        distance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tc_model_acts_within_t_c_of_either_partners_last_collision() {
        assert!(tc_model_is_elastic(
            1.0,
            1.0 - 5e-6,
            f64::NEG_INFINITY,
            1e-5
        ));
        assert!(tc_model_is_elastic(
            1.0,
            f64::NEG_INFINITY,
            1.0 - 5e-6,
            1e-5
        ));
        assert!(!tc_model_is_elastic(1.0, 1.0 - 2e-5, 1.0 - 3e-5, 1e-5));
        assert!(!tc_model_is_elastic(1.0, 1.0, 1.0, 0.0));
        assert!(!tc_model_is_elastic(
            0.0,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            1e-5
        ));
    }

    #[test]
    fn head_on_contact_time() {
        // centres 3 apart, closing at 2, diameter 1: contact after 1
        let t = contact_time([3.0, 0.0], [-2.0, 0.0], 1.0);
        assert!((t - 1.0).abs() < 1e-15);
    }

    #[test]
    fn grazing_and_missing_pairs() {
        assert!(contact_time([3.0, 1.0], [-1.0, 0.0], 1.0).is_infinite());
        assert!(contact_time([3.0, 0.0], [1.0, 0.0], 1.0).is_infinite());
        let t = contact_time([3.0, 0.5], [-1.0, 0.0], 1.0);
        assert!((t - (3.0 - 0.75f64.sqrt())).abs() < 1e-14);
    }

    #[test]
    fn overlapping_approaching_pair_collides_at_once() {
        assert_eq!(contact_time([0.999_999, 0.0], [-1.0, 0.0], 1.0), 0.0);
        assert!(contact_time([0.999_999, 0.0], [1.0, 0.0], 1.0).is_infinite());
    }

    #[test]
    fn near_contact_keeps_relative_precision() {
        // gap 1e-12 at closing speed 1: the textbook formula loses all digits
        let gap = 1e-12;
        let dr = [1.0 + gap, 0.0];
        let t = contact_time(dr, [-1.0, 0.0], 1.0);
        let exact = gap;
        assert!((t / exact - 1.0).abs() < 1e-3, "{t}");
    }

    #[test]
    fn collision_conserves_momentum_and_loses_the_right_energy() {
        let vi = [0.3, -0.2];
        let vj = [-0.5, 0.1];
        // r_i - r_j: i sits below-left of j and they approach (dv·dr < 0)
        let dr = [-0.6, -0.8];
        let e = 0.7;
        let c = collide(dr, [vi[0] - vj[0], vi[1] - vj[1]], e);
        let vi2 = [vi[0] + c.dv_i[0], vi[1] + c.dv_i[1]];
        let vj2 = [vj[0] - c.dv_i[0], vj[1] - c.dv_i[1]];
        for k in 0..2 {
            assert!((vi[k] + vj[k] - vi2[k] - vj2[k]).abs() < 1e-15);
        }
        let ke = |a: [f64; 2], b: [f64; 2]| {
            0.5 * (a[0] * a[0] + a[1] * a[1] + b[0] * b[0] + b[1] * b[1])
        };
        let lost = ke(vi, vj) - ke(vi2, vj2);
        let expected = 0.25 * (1.0 - e * e) * c.normal_speed * c.normal_speed;
        assert!((lost - expected).abs() < 1e-14 * expected);
        // normal relative velocity reversed and scaled by e
        let n = [-0.6, -0.8];
        assert!(c.normal_speed < 0.0);
        let vn2 = (vi2[0] - vj2[0]) * n[0] + (vi2[1] - vj2[1]) * n[1];
        assert!((vn2 + e * c.normal_speed).abs() < 1e-15);
    }
}
