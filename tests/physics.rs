//! Physics of the engine against independent numbers: conservation laws,
//! the Maxwellian, hard-disk kinetic theory, the mean-field theory of the
//! paper (Eqs. 3-4), Haff's law, and a brute-force O(N²) event-driven
//! reference written here from the collision rule of docs/physics.md.
//!
//! Run in release mode: `cargo test --release`.

mod common;

use common::{g_r, henderson, preset, run_ok, t_mf};
use granular_gas::analysis::goodness::{kolmogorov_tail, ks_test, normal_cdf};
use granular_gas::experiment::run::{RunError, initial_simulation, initial_state, run};
use granular_gas::physics::initial::{equal_speed_velocities, lattice_positions};
use granular_gas::physics::params::Equilibration;
use granular_gas::physics::settings::Settings;
use granular_gas::physics::{EngineError, Geometry, Params, Simulation};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

fn elastic(n: usize, nu: f64) -> Params {
    Params {
        n,
        nu,
        r: 1.0,
        h_dr: 0.0,
        ..preset("elastic")
    }
}

#[test]
fn elastic_gas_conserves_energy_and_never_overlaps_over_a_million_collisions() {
    let p = elastic(1089, 0.34);
    let (mut sim, _) = initial_simulation(&p).unwrap();
    let e0 = sim.kinetic_energy();
    let mut t = 0.0;
    while sim.tallies().counts.collisions < 1_200_000 {
        t += 0.05;
        sim.advance_to(t).unwrap();
    }
    let e1 = sim.kinetic_energy();
    // Each collision conserves energy up to a few ulps; the errors are
    // random, so after ~10^6 collisions a drift of ~1e-13 is round-off.
    assert!(
        ((e1 - e0) / e0).abs() < 1e-12,
        "energy drift {}",
        (e1 - e0) / e0
    );
    let sigma = 2.0 * p.a;
    let dmin = sim.min_pair_distance();
    assert!(dmin > 1.0 - 1e-10, "pair at {dmin} diameters");
    assert!(sim.tallies().max_overlap < 1e-10 * sigma);
    let [px, py] = sim.momentum();
    let scale = p.n as f64 * p.m * (2.0 * sim.temperature()).sqrt() * p.v_r;
    assert!(px.hypot(py) / scale < 1e-13);
}

#[test]
fn total_momentum_stays_zero_with_driving_on() {
    for (name, t_end) in [("homogeneous", 1.0), ("fig3", 4.0), ("negative-delta", 2.0)] {
        let p = Params {
            t_end,
            ..preset(name)
        };
        let out = run_ok(&p);
        assert!(out.report.events.kicks > 100, "{name}: too few kicks");
        // Without removing the mean kick the centre of mass would random-walk
        // to ~ sqrt(kicks/N) of the thermal momentum, here > 1e-2.
        assert!(
            out.report.momentum_relative < 1e-12,
            "{name}: momentum {}",
            out.report.momentum_relative
        );
    }
}

#[test]
fn elastic_velocities_relax_to_the_maxwellian() {
    // Equal speeds in random directions: far from Maxwellian (an arcsine
    // law for v_x). After ~30 collisions per disk the v_x of all N disks
    // must pass a Kolmogorov-Smirnov test against the Gaussian of the
    // (exactly conserved) temperature, at a false-alarm rate of 0.1%.
    let n = 10_000;
    let p = elastic(n, 0.34);
    let side = p.side();
    let (pos, _) = lattice_positions(n, side, 2.0 * p.a).unwrap();
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let t0 = 1.0;
    let vel = equal_speed_velocities(n, t0, p.v_r, &mut rng);
    let geometry = Geometry {
        side,
        radius: p.a,
        mass: p.m,
        v_r: p.v_r,
    };
    let sd = p.v_r * t0.sqrt();
    let critical = 1.949; // kolmogorov_tail(1.949) = 0.001
    assert!((kolmogorov_tail(critical) - 0.001).abs() < 2e-5);

    let mut vx0: Vec<f64> = vel.iter().map(|v| v[0]).collect();
    let start = ks_test(&mut vx0, |x| normal_cdf(x, 0.0, sd));
    assert!(
        start.statistic * (n as f64).sqrt() > critical,
        "the test has no power: the start passed ({start:?})"
    );

    let mut sim = Simulation::new(geometry, &pos, &vel, rng);
    let omega = g_r(&p) * t0.sqrt() / 2.0;
    sim.advance_to(30.0 / omega).unwrap();
    let mut vx: Vec<f64> = sim.velocities().iter().map(|v| v[0]).collect();
    let ks = ks_test(&mut vx, |x| normal_cdf(x, 0.0, sd));
    assert!(
        ks.statistic * (n as f64).sqrt() < critical,
        "v_x is not Maxwellian: {ks:?}"
    );
}

#[test]
fn elastic_collision_frequency_and_pressure_match_enskog_theory() {
    // Hard disks at nu = 0.34: Enskog theory with Henderson's contact value
    // gives omega = G_r sqrt(T)/2 and Z = P/(nkT) = 1 + 2 nu g(nu). Henderson's
    // equation of state agrees with molecular-dynamics data for hard disks to
    // a few 0.1% at this density (Henderson, Mol. Phys. 30, 971 (1975);
    // Luding, Phys. Rev. E 63, 042201 (2001)), and the collision frequency
    // follows the pressure through the virial theorem; with ~10^6 collisions
    // the statistical error is ~0.1%. Tolerance: 1%.
    let p = preset("elastic");
    assert_eq!(p.r, 1.0);
    let rep = run_ok(&p).report;
    let t = rep.t_mean.unwrap();
    let omega_theory = g_r(&p) * t.sqrt() / 2.0;
    let z_theory = 1.0 + 2.0 * p.nu * henderson(p.nu);
    let omega = rep.omega_measured.unwrap();
    let z = rep.z.unwrap();
    assert!(
        (omega / omega_theory - 1.0).abs() < 0.01,
        "omega {omega} vs Enskog {omega_theory}"
    );
    assert!((z / z_theory - 1.0).abs() < 0.01, "Z {z} vs {z_theory}");
    assert!(rep.collisions > 500_000);
}

/// Mean of `T_eq/T_mf` over `seeds`, with the standard error of the mean.
fn ratio_over_seeds(p: &Params, seeds: std::ops::Range<u64>) -> (f64, f64) {
    let ratios: Vec<f64> = seeds
        .map(|seed| {
            let rep = run_ok(&Params { seed, ..p.clone() }).report;
            let t_eq = rep.t_eq.unwrap();
            assert!((rep.t_mf.unwrap() / t_mf(p) - 1.0).abs() < 1e-12);
            t_eq / t_mf(p)
        })
        .collect();
    let k = ratios.len() as f64;
    let mean = ratios.iter().sum::<f64>() / k;
    let var = ratios.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0);
    (mean, (var / k).sqrt())
}

#[test]
fn steady_temperature_tends_to_mean_field_as_r_tends_to_one() {
    // The TC model makes ~2 t_c omega of collisions elastic and so raises T;
    // t_c = 1e-7 s keeps that below 1e-3 here (no collapse near r = 1).
    // delta = 0 (homogeneous driving): paper's N = 1089, f_dr = 133 scene.
    let base = Params {
        t_c: 1e-7,
        ..preset("homogeneous")
    };
    let near = Params {
        r: 0.99,
        t_end: 6.0,
        ..base.clone()
    };
    let far = Params {
        r: 0.8,
        t_end: 3.0,
        ..base.clone()
    };
    let (q_near, e_near) = ratio_over_seeds(&near, 1..3);
    let (q_far, _) = ratio_over_seeds(&far, 1..3);
    assert!(
        (q_near - 1.0).abs() < 0.02 + 3.0 * e_near,
        "delta 0: {q_near} ± {e_near}"
    );
    assert!(
        (q_near - 1.0).abs() < 0.5 * (q_far - 1.0).abs(),
        "{q_near} {q_far}"
    );

    // delta = 1: relaxation rate H_dr/2, so H_dr = 10 (and f_dr = 1330, the
    // same kick size H_dr/f_dr) makes the run 10x shorter in simulated time
    // with the same dynamics in units of the collision time.
    let base = Params {
        h_dr: 10.0,
        f_dr: 1330.0,
        t_c: 1e-7,
        ..preset("fig3")
    };
    let near = Params {
        r: 0.98,
        t_end: 8.0,
        ..base.clone()
    };
    let far = Params {
        r: 0.8,
        t_end: 8.0,
        ..base.clone()
    };
    let (q_near, e_near) = ratio_over_seeds(&near, 1..4);
    let (q_far, _) = ratio_over_seeds(&far, 1..3);
    assert!(
        (q_near - 1.0).abs() < 0.02 + 3.0 * e_near,
        "delta 1: {q_near} ± {e_near}"
    );
    assert!(
        (q_near - 1.0).abs() < 0.5 * (q_far - 1.0).abs(),
        "{q_near} {q_far}"
    );
}

#[test]
fn near_r_one_the_steady_temperature_scales_with_density_as_eq_4() {
    // Eq. (4): T_mf ∝ [ν g(ν)]^(−2/(3−2δ)), −2/3 at δ = 0, with g(ν)
    // Henderson's contact value. At r = 0.9 the simulated exponent is
    // −0.653(2) (docs/figures/nu-scaling, t_c = 1e-5 s): T_eq/T_mf grows
    // from 1.009 at ν = 0.05 to 1.065 at 0.5, the effects the mean field
    // leaves out (velocity correlations, non-Gaussian velocities) growing
    // with density. They come with the dissipation, and as r → 1 the
    // exponent must approach the mean field's, up to the accuracy of
    // Henderson's g(ν): here within 0.01 over ν = 0.05-0.5, where νg(ν)
    // changes 29-fold (four runs of 12 s per ν; it prints the exponent and
    // its error, −0.6625(18); the same test at r = 0.9 gives −0.6528 and
    // fails).
    let base = Params {
        r: 0.99,
        t_c: 1e-7,
        t_end: 12.0,
        ..preset("homogeneous")
    };
    let points: Vec<(f64, f64, f64)> = [0.05, 0.2, 0.5]
        .iter()
        .map(|&nu| {
            let p = Params { nu, ..base.clone() };
            let (q, e) = ratio_over_seeds(&p, 1..5);
            ((nu * henderson(nu)).ln(), q.ln(), e / q)
        })
        .collect();
    // least-squares slope of ln(T_eq/T_mf) against ln(ν g(ν))
    let k = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / k,
        points.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    let exponent = -2.0 / 3.0 + slope;
    // its error from the points' standard errors
    let sxx = points.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    let error = points
        .iter()
        .map(|p| ((p.0 - mx) * p.2).powi(2))
        .sum::<f64>()
        .sqrt()
        / sxx;
    println!("r = 0.99, delta = 0: exponent {exponent:.4} ± {error:.4} against Eq. 4's -2/3");
    assert!(
        slope.abs() < 0.01,
        "exponent {exponent} against Eq. 4's -2/3 (ln ratios and errors: {points:?})"
    );
}

#[test]
fn relaxation_at_delta_one_has_rate_half_h_dr_for_every_r() {
    // Eq. (3) at delta = 1: d sqrt(T)/dt = (H/2) sqrt(T) (1 - sqrt(T/T_mf)),
    // a logistic law, so y = T^(-1/2) relaxes as y_eq - y ∝ exp(-H t / 2)
    // whatever r (the paper's 5H/2 would be five times faster). Start at
    // 4 T_mf, average y(t) over seeds and fit the rate.
    for r in [0.9, 0.7] {
        let p = Params {
            r,
            t_end: 12.0,
            t_c: 1e-7,
            sample: Some(0.05),
            transient: Some(6.0),
            ..preset("fig3")
        };
        let p = Params {
            t0: Some(4.0 * t_mf(&p)),
            ..p
        };
        let seeds = 6;
        let mut y_sum: Vec<f64> = Vec::new();
        let mut times = Vec::new();
        for seed in 1..=seeds {
            let out = run_ok(&Params { seed, ..p.clone() });
            if y_sum.is_empty() {
                y_sum = vec![0.0; out.trace.len()];
                times = out.trace.iter().map(|row| row.t).collect();
            }
            for (s, row) in y_sum.iter_mut().zip(&out.trace) {
                *s += row.temperature.powf(-0.5) / seeds as f64;
            }
        }
        let late: Vec<f64> = times
            .iter()
            .zip(&y_sum)
            .filter(|(t, _)| **t >= 6.0)
            .map(|(_, y)| *y)
            .collect();
        let y_eq = late.iter().sum::<f64>() / late.len() as f64;
        let y0 = y_sum[0];
        // An estimator of its own (not the figure's nonlinear fit): a
        // straight line through ln(y_eq - y) against t, by least squares in
        // closed form, while the gap is above a fifth of its start (below,
        // the noise of the mean trace takes over).
        let points: Vec<(f64, f64)> = times
            .iter()
            .zip(&y_sum)
            .filter(|(t, y)| **t < 5.0 && y_eq - **y > 0.2 * (y_eq - y0))
            .map(|(t, y)| (*t, (y_eq - y).ln()))
            .collect();
        assert!(
            points.len() >= 10,
            "r = {r}: {} points to fit",
            points.len()
        );
        let n = points.len() as f64;
        let (mt, ml) = points
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
        let (stl, stt) = points.iter().fold((0.0, 0.0), |(a, b), p| {
            (a + (p.0 - mt) * (p.1 - ml), b + (p.0 - mt).powi(2))
        });
        let lambda = -stl / stt;
        let expected = p.h_dr / 2.0;
        assert!(
            (lambda / expected - 1.0).abs() < 0.15,
            "r = {r}: fitted rate {lambda} 1/s, mean field H/2 = {expected}"
        );
    }
}

#[test]
fn freely_cooling_gas_follows_haffs_law() {
    // H_dr = 0, r = 0.98: homogeneous cooling for ~35 collisions per disk,
    // while T falls to T0/4. Haff: T = T0/(1 + t/tau)^2, 1/tau = G_r A sqrt(T0)/2.
    // t_c = 0 (no TC model): its bias of 2 t_c omega would be 3% at T = 1.
    let p = Params {
        n: 4096,
        r: 0.98,
        h_dr: 0.0,
        t_c: 0.0,
        t0: Some(1.0),
        ..preset("homogeneous")
    };
    let a = (1.0 - p.r * p.r) / 4.0;
    let rate = g_r(&p) * a / 2.0;
    let p = Params {
        t_end: 1.0 / rate,
        sample: Some(0.05 / rate),
        ..p
    };
    let out = run_ok(&p);
    let t_start = out.trace[0].temperature;
    assert!((t_start - 1.0).abs() < 1e-12);
    for row in &out.trace {
        let haff = t_start / (1.0 + rate * t_start.sqrt() * row.t).powi(2);
        assert!(
            (row.temperature / haff - 1.0).abs() < 0.03,
            "t = {}: T = {}, Haff {haff}",
            row.t,
            row.temperature
        );
    }
    assert!(out.trace.last().unwrap().temperature < 0.3);
}

#[test]
fn strong_dissipation_collapses_without_tc_model_and_proceeds_with_it() {
    let p = Params {
        r: 0.1,
        h_dr: 0.0,
        t_end: 0.01,
        t_c: 0.0,
        ..preset("fig3")
    };
    match run(&p, &mut |_| {}) {
        Err(RunError::Engine(EngineError::InelasticCollapse { .. })) => {}
        other => panic!("expected inelastic collapse, got {other:?}"),
    }
    let with_tc = run_ok(&Params { t_c: 1e-5, ..p });
    assert!(with_tc.report.tc_activations > 0);
    assert!(with_tc.report.t_mean.unwrap().is_finite());
    assert!(with_tc.report.max_overlap < 1e-9);
}

#[test]
fn near_r_one_the_steady_temperature_follows_the_maxwellian_closure() {
    // The mean-field heating H_dr T^δ assumes <c^(2δ)> = <c²>^δ; a
    // Maxwellian gas heats by Γ(1 + δ) times that, so near r = 1 (a nearly
    // Maxwellian gas) T_eq / T_mf tends to Γ(1 + δ)^(2/(3 - 2δ)), not 1:
    // √π/2 = 0.8862 at δ = 1/2, π^(1/4) = 1.3313 at δ = -1/2 (Γ(3/2) =
    // √π/2, Γ(1/2) = √π). Each run extends itself until its window passes
    // its stationarity test.
    let pi = std::f64::consts::PI;
    for (delta, closure) in [(0.5, pi.sqrt() / 2.0), (-0.5, pi.powf(0.25))] {
        let p = Params {
            delta,
            r: 0.99,
            t_end: 20.0,
            t_max: Some(400.0),
            ..preset("homogeneous")
        };
        let r = run_ok(&p).report;
        let e = r.steady_state.unwrap();
        assert!(e.stationary, "δ = {delta}: {e:?}");
        let ratio = r.t_ratio.unwrap();
        let err = r.t_eq_err.unwrap() / r.t_mf.unwrap();
        // within 3% of the closure (r = 0.99 is not yet r = 1: the ratio
        // still grows as r falls), and many errors away from the paper's 1
        assert!(
            (ratio / closure - 1.0).abs() < 0.03,
            "δ = {delta}: {ratio} ± {err} against {closure}"
        );
        assert!(
            (ratio - 1.0).abs() > 5.0 * err,
            "δ = {delta}: {ratio} ± {err}"
        );
    }
}

/// Variance over mean of the disk counts in an `m × m` grid of cells of
/// the box (1 for an ideal gas; the hard-disk fluid's S(k → 0), about 0.2
/// at ν = 0.34, plus a little for cells of finite size; large where the gas
/// gathers into clusters).
fn density_fluctuation(positions: &[[f64; 2]], side: f64, m: usize) -> f64 {
    let mut counts = vec![0.0; m * m];
    for p in positions {
        let i = ((p[0] / side * m as f64) as usize).min(m - 1);
        let j = ((p[1] / side * m as f64) as usize).min(m - 1);
        counts[j * m + i] += 1.0;
    }
    let mean = positions.len() as f64 / (m * m) as f64;
    counts.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (m * m) as f64 / mean
}

#[test]
fn singular_driving_at_delta_minus_one_stays_finite_and_makes_the_gas_inhomogeneous() {
    // δ = -1 kicks the slowest disks hardest (with the floor v_floor), and
    // the gas gathers into dense, slow regions; homogeneous driving (δ = 0)
    // of the same gas stays a uniform hard-disk fluid. The paper's large
    // gas, N = 11025 (at N = 1089 the box is too small for the pattern to
    // stand out); 16 × 16 cells of 43 disks.
    let fluctuation = |delta: f64| {
        let p = Params {
            n: 11025,
            f_dr: 67.0,
            delta,
            r: 0.9,
            t_end: if delta < 0.0 { 5.0 } else { 2.0 },
            ..preset("negative-delta")
        };
        let out = run_ok(&p);
        for v in &out.final_state.velocities {
            assert!(v[0].is_finite() && v[1].is_finite());
        }
        for row in &out.trace {
            assert!(row.temperature.is_finite() && row.temperature > 0.0);
        }
        assert!(out.report.max_overlap < 1e-9);
        let s = &out.final_state;
        (density_fluctuation(&s.positions, s.side, 16), out.report)
    };
    let (homogeneous, _) = fluctuation(0.0);
    let (singular, report) = fluctuation(-1.0);
    assert!(report.t_eq.unwrap().is_finite());
    // the fluid: between S(0) of Henderson's equation of state at ν = 0.34
    // (0.21) less the noise of one snapshot, and well under an ideal gas's 1
    assert!(
        (0.12..0.5).contains(&homogeneous),
        "δ = 0: variance/mean of cell counts {homogeneous}"
    );
    assert!(
        singular > 3.0 * homogeneous,
        "δ = -1: {singular} against δ = 0: {homogeneous}"
    );
}

#[test]
fn runaway_driving_stops_with_an_error() {
    let p = Params {
        delta: 2.0,
        ..preset("fig3")
    };
    assert!(matches!(
        run(&p, &mut |_| {}),
        Err(RunError::Engine(EngineError::UnstableDriving { .. }))
    ));
}

#[test]
fn same_seed_same_result_bit_for_bit() {
    let p = Params {
        t_end: 1.0,
        ..preset("fig3")
    };
    let a = run_ok(&p);
    let b = run_ok(&p);
    assert_eq!(a.final_state, b.final_state);
    assert_eq!(a.trace, b.trace);
    assert_eq!(a.report.collisions, b.report.collisions);
    assert_eq!(
        a.report.t_eq.map(f64::to_bits),
        b.report.t_eq.map(f64::to_bits)
    );
    let c = run_ok(&Params { seed: 2, ..p });
    assert_ne!(a.final_state.positions, c.final_state.positions);
}

// ----- brute-force reference ---------------------------------------------

/// A deliberately simple O(N²) event-driven simulation of inelastic disks in
/// a periodic box: every step searches all pairs and their nine periodic
/// images for the earliest contact, streams, and applies
/// `Δv_i = -(1+r)/2 [(v_i - v_j)·n] n`.
struct BruteForce {
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
    side: f64,
    sigma: f64,
    r: f64,
    time: f64,
    collisions: u64,
}

impl BruteForce {
    fn next_contact(&self) -> Option<(f64, usize, usize)> {
        let mut best: Option<(f64, usize, usize)> = None;
        let n = self.pos.len();
        for i in 0..n {
            for j in i + 1..n {
                for kx in -1..=1 {
                    for ky in -1..=1 {
                        let shift = [kx as f64 * self.side, ky as f64 * self.side];
                        let dr = [
                            self.pos[i][0] - self.pos[j][0] + shift[0],
                            self.pos[i][1] - self.pos[j][1] + shift[1],
                        ];
                        let dv = [
                            self.vel[i][0] - self.vel[j][0],
                            self.vel[i][1] - self.vel[j][1],
                        ];
                        let b = dr[0] * dv[0] + dr[1] * dv[1];
                        if b >= 0.0 {
                            continue;
                        }
                        let v2 = dv[0] * dv[0] + dv[1] * dv[1];
                        let r2 = dr[0] * dr[0] + dr[1] * dr[1];
                        let disc = b * b - v2 * (r2 - self.sigma * self.sigma);
                        if disc < 0.0 {
                            continue;
                        }
                        let t = (-b - disc.sqrt()) / v2;
                        if best.is_none_or(|(tb, ..)| t < tb) {
                            best = Some((t.max(0.0), i, j));
                        }
                    }
                }
            }
        }
        best
    }

    fn advance_to(&mut self, t_stop: f64) {
        loop {
            let next = self.next_contact();
            let dt_stop = t_stop - self.time;
            match next {
                Some((dt, i, j)) if dt <= dt_stop => {
                    self.stream(dt);
                    // Streaming wraps positions, so take the nearest image
                    // anew (at contact |dr| = sigma < L/2).
                    let l = self.side;
                    let near = |d: f64| d - l * (d / l).round();
                    let dr = [
                        near(self.pos[i][0] - self.pos[j][0]),
                        near(self.pos[i][1] - self.pos[j][1]),
                    ];
                    let d = dr[0].hypot(dr[1]);
                    let nrm = [dr[0] / d, dr[1] / d];
                    let vn = (self.vel[i][0] - self.vel[j][0]) * nrm[0]
                        + (self.vel[i][1] - self.vel[j][1]) * nrm[1];
                    let k = 0.5 * (1.0 + self.r) * vn;
                    for (c, n_c) in nrm.iter().enumerate() {
                        self.vel[i][c] -= k * n_c;
                        self.vel[j][c] += k * n_c;
                    }
                    self.collisions += 1;
                }
                _ => {
                    self.stream(dt_stop);
                    return;
                }
            }
        }
    }

    fn stream(&mut self, dt: f64) {
        for (p, v) in self.pos.iter_mut().zip(&self.vel) {
            p[0] = (p[0] + v[0] * dt).rem_euclid(self.side);
            p[1] = (p[1] + v[1] * dt).rem_euclid(self.side);
        }
        self.time += dt;
    }
}

#[test]
fn engine_matches_brute_force_event_driven_reference() {
    for (n, nu, r) in [(20, 0.3, 0.8), (30, 0.5, 1.0), (12, 0.15, 0.5)] {
        let p = Params {
            n,
            nu,
            ..preset("elastic")
        };
        let (pos, _) = lattice_positions(n, p.side(), 2.0 * p.a).unwrap();
        let mut rng = Pcg64Mcg::seed_from_u64(11);
        let vel = granular_gas::physics::initial::maxwellian_velocities(n, 1.0, 1.0, &mut rng);
        let geometry = Geometry {
            side: p.side(),
            radius: p.a,
            mass: p.m,
            v_r: p.v_r,
        };
        let mut sim = Simulation::with_seed(geometry, &pos, &vel, 3);
        sim.apply(&Settings {
            restitution: r,
            ..Settings::ELASTIC
        });
        let mut reference = BruteForce {
            pos: pos.clone(),
            vel: vel.clone(),
            side: p.side(),
            sigma: 2.0 * p.a,
            r,
            time: 0.0,
            collisions: 0,
        };
        // Chaos amplifies round-off by a factor ~ (mean free path / sigma)
        // per collision, so compare over ~15 collisions per disk, in steps.
        let omega = g_r(&Params { nu, n, ..p.clone() }) / 2.0;
        let horizon = 12.0 / omega;
        for k in 1..=12 {
            let t = horizon * k as f64 / 12.0;
            sim.advance_to(t).unwrap();
            reference.advance_to(t);
            assert_eq!(
                sim.tallies().counts.collisions,
                reference.collisions,
                "N = {n}, nu = {nu}, r = {r}: collision count at t = {t}"
            );
            let mut worst = 0.0f64;
            for (a, b) in sim.positions().iter().zip(&reference.pos) {
                for c in 0..2 {
                    let d = (a[c] - b[c]).abs();
                    worst = worst.max(d.min(p.side() - d));
                }
            }
            assert!(
                worst < 1e-6 * p.a,
                "N = {n}: positions differ by {worst} m at t = {t}"
            );
        }
        eprintln!("N = {n}: {} collisions agree", reference.collisions);
        assert!(reference.collisions > 2 * n as u64);
    }
}

#[test]
fn monte_carlo_start_is_the_hard_disk_fluid() {
    // N = 256²: large enough for the Monte Carlo start by default. Its
    // positions must be the equilibrium fluid's, by three independent
    // numbers: (1) the first collisions come at the Enskog rate with
    // Henderson's contact value (with Maxwellian velocities uncorrelated with
    // the positions the initial rate is exactly Enskog's with the true
    // g(σ), and Henderson's g is good to a few 0.1% at ν = 0.34); the square
    // lattice, 0.52 diameters apart, has no contacts at all; (2) the
    // lattice's Bragg peaks are gone (N on the lattice, order 1 in a fluid);
    // (3) the number of disks in cells of 8 diameters fluctuates nearly as
    // in the fluid, variance/mean near S(0) from Henderson's equation of
    // state (0.209 at ν = 0.34), not the lattice's ~0. Sweeps relax density
    // by diffusion, so the start keeps a little of the lattice's
    // suppression at this scale (0.18: docs/performance.md); sound removes
    // it after the start.
    let p = Params {
        t0: Some(1.0),
        ..elastic(65536, 0.34)
    };
    assert_eq!(p.equilibration_method(), Equilibration::MonteCarlo);
    assert_eq!(p.equilibration_time(), 0.0);
    let s = initial_state(&p).unwrap();
    let mc = s.start.monte_carlo.expect("sweeps made");
    assert!(mc.reached, "{mc:?}");
    let side = p.side();
    let sigma = 2.0 * p.a;
    let n = p.n as f64;

    let k = (n.sqrt().ceil()) * std::f64::consts::TAU / side;
    for g in [[k, 0.0], [0.0, k], [k, k], [k, -k]] {
        let (re, im) = s.positions.iter().fold((0.0, 0.0), |(re, im), q| {
            let phase = g[0] * q[0] + g[1] * q[1];
            (re + phase.cos(), im + phase.sin())
        });
        let bragg = (re * re + im * im) / n;
        assert!(bragg < 20.0, "S{g:?} = {bragg} (the lattice's: {n})");
    }

    let m = (side / (8.0 * sigma)).floor() as usize;
    let mut counts = vec![0.0f64; m * m];
    for q in &s.positions {
        let c = |x: f64| ((x / side * m as f64) as usize).min(m - 1);
        counts[c(q[1]) * m + c(q[0])] += 1.0;
    }
    let mean = counts.iter().sum::<f64>() / counts.len() as f64;
    let var = counts.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / counts.len() as f64;
    let nu = p.nu;
    let f = nu + nu.powi(3) / 8.0;
    let h = (1.0 - nu).powi(2);
    let s0 = h * h / ((1.0 + 3.0 * nu * nu / 8.0) * h + f * 2.0 * (1.0 - nu));
    assert!(
        var / mean > 0.8 * s0 && var / mean < 1.4 * s0,
        "variance/mean {} against S(0) = {s0}",
        var / mean
    );

    let mut sim = Simulation::from_vecs(s.geometry, s.positions, s.velocities, s.rng);
    let omega = g_r(&p) * 1.0f64.sqrt() / 2.0;
    sim.advance_to(1.0 / omega).unwrap();
    let expected = n / 2.0; // N ω t / 2 at t = 1/ω
    let got = sim.tallies().counts.collisions as f64;
    // ~32768 collisions: Poisson error 0.55%; tolerance 2.5%.
    assert!(
        (got / expected - 1.0).abs() < 0.025,
        "{got} collisions in one mean free time against Enskog's {expected}"
    );
}

#[test]
fn a_run_cut_into_stretches_is_the_run_in_one_stretch_bit_for_bit() {
    // Where a caller stops the engine (samples, frames, a script's
    // `advance`) must not change what it computes: the same events, the
    // same round-off. An elastic gas (no kicks) and the driven Fig. 3 gas
    // (kicks between the stretches' ends), each to the same end in one
    // call and in about a thousand.
    use granular_gas::experiment::live_gas::LiveGas;
    for (name, t_end, pieces) in [("elastic", 1.5, 1500), ("fig3", 30.0, 977)] {
        let p = preset(name);
        let mut whole = LiveGas::new(&p).unwrap();
        let mut cut = LiveGas::new(&p).unwrap();
        whole.advance_to(t_end).unwrap();
        for k in 1..=pieces {
            cut.advance_to(t_end * k as f64 / pieces as f64).unwrap();
        }
        assert!(
            whole.collisions() > 100_000,
            "{name}: {}",
            whole.collisions()
        );
        assert_eq!(whole.collisions(), cut.collisions(), "{name}");
        assert_eq!(
            whole.simulation().state(),
            cut.simulation().state(),
            "{name}"
        );
    }
}
