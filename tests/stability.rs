//! The stability suite: every place where the methods are known to fail,
//! with what the program does there (docs/stability.md has the table).
//! Run with `cargo test --release`.

mod common;

use common::{g_r, henderson, preset, run_ok};
use granular_gas::experiment::run::{RunError, initial_simulation, run};
use granular_gas::experiment::soft_run::{SoftRunError, SoftSettings, run_soft};
use granular_gas::physics::params::CLOSE_PACKING;
use granular_gas::physics::soft_disks::SoftError;
use granular_gas::physics::{EngineError, Params};

/// The energy balance of a finished run holds to round-off, no disks
/// overlap and nothing is non-finite.
fn assert_sound(out: &granular_gas::experiment::run::RunOutput) {
    let rep = &out.report;
    assert!(
        rep.energy.relative_residual < 1e-9,
        "energy balance off by {}",
        rep.energy.relative_residual
    );
    assert!(rep.max_overlap < 1e-9, "overlap {}", rep.max_overlap);
    for v in &out.final_state.velocities {
        assert!(v[0].is_finite() && v[1].is_finite());
    }
    assert!(out.trace.iter().all(|r| r.temperature.is_finite()));
}

#[test]
fn collapse_in_dense_driven_clusters_at_r_0_1_is_detected_and_the_tc_model_prevents_it() {
    // delta = 1, r = 0.1: multiplicative driving and strong dissipation make
    // dense clusters in which, without the TC model, collisions pile up in
    // finite time. The engine must report it, never hang or return NaN.
    let p = Params {
        r: 0.1,
        t_c: 0.0,
        t_end: 5.0,
        ..preset("fig3")
    };
    match run(&p, &mut |_| {}) {
        Err(RunError::Engine(e @ EngineError::InelasticCollapse { .. })) => {
            let msg = e.to_string();
            assert!(
                msg.contains("inelastic collapse") && msg.contains("--t-c"),
                "{msg}"
            );
        }
        other => panic!("expected an inelastic collapse, got {other:?}"),
    }
    for r in [0.1, 0.3, 0.5] {
        let out = run_ok(&Params {
            r,
            t_c: 1e-5,
            ..p.clone()
        });
        if r == 0.1 {
            assert!(out.report.tc_activations > 0, "the TC model never acted");
        }
        assert_sound(&out);
    }
}

#[test]
fn runaway_heating_is_stopped_at_and_beyond_delta_three_halves() {
    for delta in [1.5, 2.0, 3.0] {
        let p = Params {
            delta,
            ..preset("fig3")
        };
        match run(&p, &mut |_| {}) {
            Err(RunError::Engine(e @ EngineError::UnstableDriving { .. })) => {
                assert!(e.to_string().contains("3/2"), "{e}");
            }
            other => panic!("delta = {delta}: expected a refusal, got {other:?}"),
        }
    }
    // An elastic gas under delta = 1 driving heats without bound: each kick
    // multiplies T on average by exactly 1 + H_dr/f_dr (the variance
    // convention of Eq. 2 with A = 0). The run must end with RunawayHeating
    // at the kick that takes T past 10^4 T0, not run into inf or NaN.
    let h_dr = 20.0;
    let p = Params {
        r: 1.0,
        h_dr,
        t0: Some(1e-3),
        t_end: 1.0,
        ..preset("fig3")
    };
    match run(&p, &mut |_| {}) {
        Err(RunError::Engine(EngineError::RunawayHeating {
            time, temperature, ..
        })) => {
            let f_dr = p.f_dr;
            let kicks = ((1e4f64).ln() / (1.0 + h_dr / f_dr).ln()).ceil();
            let expected = kicks / f_dr;
            assert!(temperature.is_finite() && temperature > 1e4 * 1e-3);
            assert!(
                (time - expected).abs() < 2.5 / f_dr,
                "stopped at t = {time}, the growth per kick predicts {expected}"
            );
        }
        other => panic!("expected runaway heating, got {other:?}"),
    }
}

/// Beyond δ = 3/2, followed on purpose (`experiment::runaway`): a gas
/// started above Eq. (3)'s unstable fixed point passes the runaway limit,
/// and no later than Eq. (3) with the paper's closure says. That bound is
/// independent of the simulation: for δ ≥ 1, Jensen's inequality gives
/// `<|v|^{2δ}> ≥ <|v|²>^δ`, so the closure's heating `H_dr T^δ` is the
/// least the gas can get; a gas dissipating as Eq. (3) says (its loss
/// factor is within 10-30% of 1, docs/results.md) heats at least as fast.
/// The heating factor measured on the way is at least 1 at every sample.
#[test]
fn driving_beyond_three_halves_runs_away_no_later_than_eq3_with_the_closure() {
    use granular_gas::experiment::runaway::{Ending, run_runaway};
    let base = Params {
        f_dr: 1000.0,
        t_end: 2.0,
        sample: Some(1e-3),
        ..preset("fig3")
    };
    let mf = base.mean_field();
    let loss = mf.g_r * mf.a;
    for (delta, h_dr, t0) in [(1.5, 1.1 * loss, 0.01), (2.0, 10.0 * loss, 0.02)] {
        let p = Params {
            delta,
            h_dr,
            t0: Some(t0),
            ..base.clone()
        };
        let out = run_runaway(&p).unwrap();
        let eq3 = p.mean_field();
        let to_limit = eq3.blow_up_time(t0).unwrap() - eq3.blow_up_time(1e4 * t0).unwrap();
        match out.ending {
            Ending::RunawayLimit { time, temperature } => {
                assert!(temperature > 1e4 * t0 * 0.999, "{temperature}");
                assert!(
                    time < to_limit,
                    "δ = {delta}: ran away at {time} s, Eq. 3 with the closure at {to_limit} s"
                );
            }
            Ending::End => panic!("δ = {delta}: no runaway within 2 s"),
        }
        assert!(out.heating_factor.iter().all(|&c| c >= 1.0 - 1e-12));
        // the start is an equilibrated elastic gas: a Maxwellian, whose
        // factor is Γ(1 + δ) (sampling error 5-7% with 1089 disks)
        let maxwellian = libm::tgamma(1.0 + delta);
        assert!(
            (out.heating_factor[0] / maxwellian - 1.0).abs() < 0.2,
            "{} against Γ(1 + δ) = {maxwellian}",
            out.heating_factor[0]
        );
        assert_eq!(out.heating_factor.len(), out.trace.len() - 1);
    }
}

#[test]
fn kicks_far_rarer_than_collisions_follow_the_kicked_mean_field_orbit() {
    // delta = 0, f_dr = 2/s against omega ~ 300/s: each kick adds
    // T_dr = H_dr / f_dr, between kicks the gas cools by Haff's law
    // T(t) = T+ / (1 + c t)^2, c = G_r A sqrt(T+)/2 (Eq. 3 without driving).
    // The periodic orbit T- = T+/(1 + c D)^2, T+ = T- + T_dr has the time
    // average T+ / (1 + c D) over a period D. The mean-field closure is good
    // to 5% at r = 0.9 under continuous driving (Fig. 2); between rare kicks
    // the gas cools ~700-fold, and late in that cooling velocity
    // correlations slow it below Haff's rate (the freely cooling test holds
    // Haff to 3% only over the first factor of 4), so the tolerance is 15%,
    // while the continuous-driving T_mf is 70% away.
    // t_c = 1e-7 s: right after a kick T ~ 0.5 and omega ~ 10^3/s, where the
    // default 1e-5 s would make 2% of the collisions elastic.
    let f_dr = 2.0;
    let p = Params {
        f_dr,
        t_c: 1e-7,
        t_end: 40.0,
        transient: Some(2.0),
        sample: Some(1.0 / f_dr),
        ..preset("homogeneous")
    };
    let a = (1.0 - p.r * p.r) / 4.0;
    let t_dr = p.h_dr / f_dr;
    let period = 1.0 / f_dr;
    let mut t_plus = t_dr;
    for _ in 0..200 {
        let c = g_r(&p) * a * t_plus.sqrt() / 2.0;
        t_plus = t_plus / (1.0 + c * period).powi(2) + t_dr;
    }
    let c = g_r(&p) * a * t_plus.sqrt() / 2.0;
    let orbit_mean = t_plus / (1.0 + c * period);
    let out = run_ok(&p);
    assert_sound(&out);
    let t_mean = out.report.t_mean.unwrap();
    assert!(
        (t_mean / orbit_mean - 1.0).abs() < 0.15,
        "<T> = {t_mean}, kicked mean-field orbit {orbit_mean}"
    );
    // and far from the continuous-driving value, which it must not mimic
    let t_mf = out.report.t_mf.unwrap();
    assert!(
        (t_mean / t_mf - 1.0).abs() > 0.3,
        "<T> {t_mean} vs T_mf {t_mf}"
    );
}

#[test]
fn a_gas_near_close_packing_runs_exactly_and_has_the_free_volume_pressure() {
    // nu = 0.85 (94% of close packing pi/(2 sqrt 3) = 0.9069): a hard-disk
    // solid. Free-volume theory (Salsburg & Wood, J. Chem. Phys. 37, 798
    // (1962)), exact as nu -> close packing, gives Z = 2/(1 - nu/nu_cp) with
    // corrections of order one; here that is Z = 31.9, and the tolerance
    // of 10% covers the corrections. Enskog (1 + 2 nu g) is far off (~15):
    // the test tells the two apart.
    let nu = 0.85;
    // N = 26 x 30: a triangular lattice with rows sqrt(3)/2 apart fits the
    // square box to 0.1% (a strained lattice would have a higher pressure)
    let p = Params {
        n: 780,
        nu,
        r: 1.0,
        h_dr: 0.0,
        t0: Some(1.0),
        t_end: 0.02,
        transient: Some(0.002),
        ..preset("elastic")
    };
    let out = run_ok(&p);
    assert_sound(&out);
    let z = out.report.z.unwrap();
    let z_free_volume = 2.0 / (1.0 - nu / CLOSE_PACKING);
    assert!(
        (z / z_free_volume - 1.0).abs() < 0.1,
        "Z = {z}, free volume {z_free_volume}"
    );
    let z_enskog = 1.0 + 2.0 * nu * henderson(nu);
    assert!((z / z_enskog - 1.0).abs() > 0.3);
    assert!(
        out.report.collisions > 200_000,
        "{} collisions, Z = {z}",
        out.report.collisions
    );
    // dissipation and driving at this density: TC keeps it going
    let driven = run_ok(&Params {
        r: 0.9,
        h_dr: 1.0,
        t0: None,
        t_end: 0.5,
        transient: None,
        ..p
    });
    assert_sound(&driven);
}

#[test]
fn a_hundred_million_collisions_without_overlap_growth_or_energy_drift() {
    // Elastic gas, N = 1089, nu = 0.34: 10^8 collisions (about a minute).
    // Each collision changes the energy by a few ulps at random, so the
    // drift grows like sqrt(collisions) * 1e-16 ~ 1e-12; a systematic
    // error of even 1e-18 per collision would exceed the bound of 1e-10.
    let p = Params {
        n: 1089,
        nu: 0.34,
        r: 1.0,
        h_dr: 0.0,
        ..preset("elastic")
    };
    let (mut sim, _) = initial_simulation(&p).unwrap();
    let e0 = sim.kinetic_energy();
    let mut t = 0.0;
    while sim.tallies().counts.collisions < 100_000_000 {
        t += 1.0;
        sim.advance_to(t).unwrap();
    }
    let drift = (sim.kinetic_energy() / e0 - 1.0).abs();
    eprintln!(
        "{} collisions: energy drift {drift:.2e}, largest overlap {:.2e} diameters, \
         closest pair {:.15} diameters",
        sim.tallies().counts.collisions,
        sim.tallies().max_overlap / (2.0 * p.a),
        sim.min_pair_distance()
    );
    assert!(drift < 1e-10, "energy drift {drift}");
    assert!(sim.tallies().max_overlap < 1e-10 * 2.0 * p.a);
    assert!(sim.min_pair_distance() > 1.0 - 1e-10);
    let [px, py] = sim.momentum();
    let scale = p.n as f64 * p.m * (2.0 * sim.temperature()).sqrt() * p.v_r;
    assert!(px.hypot(py) / scale < 1e-12);
}

fn soft_scene() -> Params {
    let p = Params {
        n: 256,
        ..preset("homogeneous")
    };
    let tau = 1.0 / p.mean_field().relaxation_rate().unwrap();
    Params {
        t_end: 25.0 * tau,
        transient: Some(5.0 * tau),
        sample: Some(tau / 5.0),
        ..p
    }
}

fn mean_free_time(p: &Params) -> f64 {
    let mf = p.mean_field();
    1.0 / mf.collision_frequency(mf.steady_temperature().unwrap())
}

#[test]
fn soft_disks_with_too_long_a_step_are_stopped_not_silently_wrong() {
    let p = soft_scene();
    let t_free = mean_free_time(&p);
    // one step per contact: the spring is integrated with omega dt = pi,
    // beyond velocity Verlet's stability limit of 2
    for (fraction, steps) in [(0.1, 1.0), (0.03, 1.0), (0.3, 0.5)] {
        let s = SoftSettings {
            t_contact: fraction * t_free,
            steps_per_contact: steps,
        };
        match run_soft(&p, s) {
            Err(SoftRunError::Integrator(e)) => {
                assert!(
                    matches!(
                        e,
                        SoftError::StepTooLong { .. }
                            | SoftError::PassThrough { .. }
                            | SoftError::Blowup { .. }
                    ),
                    "{e}"
                );
            }
            other => panic!("{fraction} t_free, {steps} steps: expected a stop, got {other:?}"),
        }
    }
    // springs so soft that driven disks push through each other
    let hot = Params {
        t0: Some(1.0),
        ..p.clone()
    };
    let s = SoftSettings {
        t_contact: 3.0 * t_free,
        steps_per_contact: 500.0,
    };
    match run_soft(&hot, s) {
        Err(SoftRunError::Integrator(SoftError::PassThrough { distance, .. })) => {
            assert!(distance < 0.5)
        }
        other => panic!("expected disks passing through, got {other:?}"),
    }
}

#[test]
fn resolved_soft_disks_reach_the_mean_field_temperature_and_balance_energy() {
    // Stiff springs (contact 3% of the mean free time) and 20 steps per
    // contact: the soft gas must come within 10% of Eq. (4), like the
    // hard-disk engine (Fig. 2: a few percent at r = 0.9), with its energy
    // balance (kinetic + spring energy against injected - dissipated) good
    // to the integration error of O(dt^2).
    let p = soft_scene();
    let t_free = mean_free_time(&p);
    let s = SoftSettings {
        t_contact: 0.03 * t_free,
        steps_per_contact: 20.0,
    };
    let r = run_soft(&p, s).unwrap();
    let t_eq = r.blocking.unwrap().mean;
    let t_mf = p.mean_field().steady_temperature().unwrap();
    assert!(
        (t_eq / t_mf - 1.0).abs() < 0.1,
        "T_eq {t_eq} vs T_mf {t_mf}"
    );
    assert!(
        r.energy_residual < 0.02,
        "energy residual {}",
        r.energy_residual
    );
    assert!(r.max_overlap < 0.05, "overlap {} diameters", r.max_overlap);
    // and the restitution in force makes it dissipative
    let elastic = run_soft(
        &Params {
            r: 1.0,
            h_dr: 0.0,
            ..p.clone()
        },
        s,
    )
    .unwrap();
    // velocity Verlet at 20 steps per contact: an O((pi/20)^2) energy error
    // within each contact, mostly given back when it ends
    assert!(
        elastic.energy_residual < 1e-2,
        "elastic energy residual {}",
        elastic.energy_residual
    );
}
