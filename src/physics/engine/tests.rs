//! Tests of the event loop: single collisions, crossings that keep the
//! predicted times, fully inelastic pairs, the kick schedule.

use super::*;
use crate::physics::EventCounts;
use rand::SeedableRng;

/// A box 10 m wide for disks of radius 0.5 m and mass 1 kg (cells of
/// 10/9 m).
fn ten_wide() -> Geometry {
    Geometry {
        side: 10.0,
        radius: 0.5,
        mass: 1.0,
        v_r: 1.0,
    }
}

fn two_disks(v: f64) -> Simulation {
    let g = ten_wide();
    Simulation::with_seed(g, &[[2.0, 5.0], [5.0, 5.0]], &[[v, 0.0], [-v, 0.0]], 1)
}

#[test]
fn positions_just_below_zero_wrap_into_the_box() {
    let g = ten_wide();
    let s = Simulation::with_seed(g, &[[-1e-20, 5.0], [5.0, -1e-300]], &[[0.0; 2]; 2], 1);
    for d in s.disks() {
        assert!(
            d.pos.iter().all(|&x| (0.0..10.0).contains(&x)),
            "{:?}",
            d.pos
        );
    }
    assert_eq!(s.disks()[0].pos[0], 0.0);
    // nine cells of 10/9 per side: y = 5 is in row 4
    assert_eq!(s.disks()[0].cell(), (0, 4));
}

#[test]
fn a_gas_at_rest_reaches_any_time_without_events() {
    let mut s = two_disks(0.0);
    s.advance_to(f64::INFINITY).unwrap();
    assert_eq!(s.tallies().counts, EventCounts::default());
    assert_eq!(s.disks()[0].pos, [2.0, 5.0]);
}

#[test]
fn head_on_collision_reverses_velocities() {
    let mut s = two_disks(1.0);
    s.advance_to(1.5).unwrap();
    // contact when the gap of 2 closes at speed 2: t = 1, disk 0 at
    // x = 3; it then moves back at speed 1 for 0.5 s
    assert_eq!(s.tallies().counts.collisions, 1);
    let v = s.velocities();
    assert!((v[0][0] + 1.0).abs() < 1e-15 && (v[1][0] - 1.0).abs() < 1e-15);
    let p = s.positions();
    assert!((p[0][0] - 2.5).abs() < 1e-12, "{:?}", p);
    assert!((p[1][0] - 4.5).abs() < 1e-12, "{:?}", p);
}

#[test]
fn a_crossing_keeps_the_predicted_collision_time_bit_for_bit() {
    // Two disks in neighbouring cells (side 10/9 m) close a gap of 1 m
    // along x, touching at t = 1/(2v), while both drift up at the same
    // speed and cross into the next row of cells at t = 0.056/v. The
    // crossings find nothing new, so the collision time predicted at
    // the start must come through them unrounded (subtracting and
    // adding the crossing time would move it by an ulp).
    let g = ten_wide();
    let mut drifted = 0;
    for v in [0.3, 4.239, 0.7, 3.389, 1.3, 2.617, 0.11, 2.159, 1.644] {
        let positions = [[1.2, 5.5], [3.2, 5.5]];
        let mut s = Simulation::with_seed(g, &positions, &[[v, v], [-v, v]], 1);
        let predicted = [s.queue.payload(0).collision, s.queue.payload(1).collision];
        assert_eq!(predicted[0], predicted[1], "v = {v}");
        assert!((predicted[0] * 2.0 * v - 1.0).abs() < 1e-12, "v = {v}");
        s.advance_to(0.4 / v).unwrap();
        assert_eq!(s.tallies().counts.cell_crossings, 2, "v = {v}");
        assert_eq!(s.tallies().counts.collisions, 0, "v = {v}");
        // The crossing time as the engine computes it.
        let crossing = (5.0 * (10.0 / 9.0) - 5.5) / v;
        drifted += (crossing + (predicted[0] - crossing) != predicted[0]) as usize;
        for (i, t) in predicted.into_iter().enumerate() {
            assert_eq!(
                s.queue.payload(i).collision.to_bits(),
                t.to_bits(),
                "v = {v}, disk {i}"
            );
        }
    }
    // The test can fail: for some of these speeds the round trip
    // through the crossing time does change the collision time.
    assert!(drifted > 0);
}

/// Restitution 0 without the TC model, 400 random pairs that touch
/// once in box `g` (disks of radius 0.5 m), each run for `horizon`
/// closing times: after the collision the normal relative speed is zero
/// up to round-off, of either sign, and the pair touches. It must not
/// be predicted to collide again (at once, again and again, with the
/// clock standing still): the two move on together and part
/// tangentially.
fn fully_inelastic_pairs_collide_once(g: Geometry, horizon: f64) {
    use rand::RngExt;
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let mut collided = 0;
    let c = 0.5 * g.side;
    for _ in 0..400 {
        let angle: f64 = rng.random_range(-1.2..1.2);
        let speed: f64 = rng.random_range(0.2..3.0);
        let (sin, cos) = angle.sin_cos();
        // Disk 1 at distance 2 along `angle` from disk 0, both closing
        // in along x; they touch once.
        let positions = [[c - 1.0, c], [c - 1.0 + 2.0 * cos, c + 2.0 * sin]];
        let velocities = [[speed, 0.3 * speed], [-speed, 0.3 * speed]];
        let mut s = Simulation::with_seed(g, &positions, &velocities, 1);
        s.apply(&Settings {
            restitution: 0.0,
            ..Settings::ELASTIC
        });
        s.advance_to(horizon / speed).unwrap();
        assert!(
            s.tallies().counts.collisions <= 1,
            "angle {angle}, speed {speed}: {} collisions",
            s.tallies().counts.collisions
        );
        collided += s.tallies().counts.collisions;
    }
    assert!(collided > 100, "{collided} of 400 pairs collided");
}

#[test]
fn a_fully_inelastic_pair_never_collides_again_at_once() {
    // Nine cells per side: the two disks predict together.
    fully_inelastic_pairs_collide_once(ten_wide(), 4.0);
}

#[test]
fn a_fully_inelastic_pair_never_collides_again_at_once_in_a_narrow_box() {
    // Four cells per side: the two disks predict one at a time. The run
    // ends before the pair could touch another image of each other:
    // that takes 4.4 − 2 = 2.4 m of relative travel after touching,
    // and they touch after at least 0.5 / `speed` and part at a
    // relative speed of at most 2 `speed`, so travel at most 2 m.
    let g = Geometry {
        side: 4.4,
        ..ten_wide()
    };
    assert_eq!(CellGrid::new(g.side, 2.0 * g.radius).per_side(), 4);
    fully_inelastic_pairs_collide_once(g, 1.5);
}

#[test]
fn inelastic_pair_loses_the_predicted_energy() {
    let mut s = two_disks(1.0);
    s.apply(&Settings {
        restitution: 0.5,
        ..Settings::ELASTIC
    });
    let e0 = s.kinetic_energy();
    s.advance_to(1.5).unwrap();
    let lost = e0 - s.kinetic_energy();
    // (m/4)(1 - e^2) v_n^2 with v_n = 2
    assert!((lost - 0.25 * 0.75 * 4.0).abs() < 1e-14);
    assert!((s.tallies().dissipated - lost).abs() < 1e-14);
}

#[test]
fn kicks_start_one_period_after_switch_on_and_live_changes_keep_the_schedule() {
    let mut s = two_disks(0.1);
    let d = Driving {
        delta: 0.0,
        kick_std: 0.01,
        v_r: 1.0,
        v_floor: 1e-3,
        period: 0.25,
    };
    let driven = |driving| Settings {
        driving: Some(driving),
        ..Settings::ELASTIC
    };
    s.apply(&driven(d));
    s.advance_to(0.6).unwrap();
    s.restart_clock();
    s.advance_to(0.24).unwrap();
    assert_eq!(
        s.tallies().counts.kicks,
        2,
        "kicks at 0.25 and 0.5 before the restart"
    );
    s.advance_to(0.26).unwrap();
    assert_eq!(
        s.tallies().counts.kicks,
        3,
        "first kick one period after the restart"
    );
    s.advance_to(0.3).unwrap();
    s.apply(&driven(Driving { delta: 0.5, ..d }));
    s.advance_to(0.51).unwrap();
    assert_eq!(
        s.tallies().counts.kicks,
        4,
        "the live change kept the kick at 0.5"
    );
}

#[test]
fn periodic_collision_across_the_boundary() {
    let g = ten_wide();
    // disks at x = 0.6 and 9.4 are 1.2 apart through the boundary
    let mut s = Simulation::with_seed(g, &[[0.6, 5.0], [9.4, 5.0]], &[[-0.1, 0.0], [0.1, 0.0]], 1);
    s.advance_to(2.0).unwrap();
    assert_eq!(s.tallies().counts.collisions, 1);
    assert!(s.velocities()[0][0] > 0.0);
}

/// A gas of `n` disks on a jittered square lattice at area fraction about
/// 0.3, with random velocities (seeded).
fn lattice_gas(n_side: usize, seed: u64) -> (Geometry, Vec<[f64; 2]>, Vec<[f64; 2]>) {
    use rand::RngExt;
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let spacing = 3.0;
    let g = Geometry {
        side: spacing * n_side as f64,
        radius: 0.5,
        mass: 1.0,
        v_r: 1.0,
    };
    let mut pos = Vec::new();
    let mut vel = Vec::new();
    for y in 0..n_side {
        for x in 0..n_side {
            pos.push([
                spacing * (x as f64 + 0.5) + rng.random_range(-0.5..0.5),
                spacing * (y as f64 + 0.5) + rng.random_range(-0.5..0.5),
            ]);
            vel.push([rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)]);
        }
    }
    (g, pos, vel)
}

#[test]
fn storing_the_disks_in_cell_order_changes_nothing_of_the_run_bit_for_bit() {
    let (g, pos, vel) = lattice_gas(30, 7);
    let mut a = Simulation::with_seed(g, &pos, &vel, 3);
    a.set_restitution(0.8);
    // mix the gas, so the storage is far from cell order
    a.advance_to(20.0).unwrap();
    let mut b = a.clone();
    let (p0, v0) = (b.positions(), b.velocities());
    b.reorder();
    assert_eq!(b.tallies().counts.reorders, 1);
    b.check_state().unwrap();
    // the same disks, by identity, bit for bit
    assert_eq!(b.positions(), p0);
    assert_eq!(b.velocities(), v0);
    assert_ne!(b.identities(), a.identities(), "the storage order changed");
    // stored cell by cell: the disks of one cell lie together
    let mut seen = std::collections::HashSet::new();
    let mut last = None;
    for d in b.disks() {
        if last != Some(d.cell) {
            assert!(
                seen.insert(d.cell),
                "cell {:?} stored in two places",
                d.cell
            );
            last = Some(d.cell);
        }
    }
    for (place, &id) in b.identities().iter().enumerate() {
        assert_eq!(b.storage_places()[id as usize] as usize, place);
    }
    // the same events, the same round-off: over a collision or two per
    // disk the two runs are one
    let t = a.time() + 0.5;
    a.advance_to(t).unwrap();
    b.advance_to(t).unwrap();
    let (ca, cb) = (a.tallies().counts, b.tallies().counts);
    assert!(ca.collisions > 1000, "{ca:?}");
    assert_eq!(
        EventCounts {
            reorders: ca.reorders,
            ..cb
        },
        ca
    );
    assert_eq!(a.state(), b.state());
    for id in 0..a.len() {
        let (da, db) = (
            &a.disks()[a.storage_places()[id] as usize],
            &b.disks()[b.storage_places()[id] as usize],
        );
        assert_eq!(
            (da.pos, da.vel, da.t, da.events),
            (db.pos, db.vel, db.t, db.events)
        );
    }
}

#[test]
fn kicks_go_by_identity_so_a_reordered_driven_gas_draws_the_same_kicks() {
    let (g, pos, vel) = lattice_gas(20, 11);
    let mut a = Simulation::with_seed(g, &pos, &vel, 5);
    a.advance_to(10.0).unwrap();
    a.set_driving(Some(Driving {
        delta: 1.0,
        kick_std: 0.1,
        v_r: 1.0,
        v_floor: 0.0,
        period: 0.5,
    }));
    let mut b = a.clone();
    b.reorder();
    // one kick and nothing else: advance to just past it, in steps that
    // see no collision between
    let t_kick = a.next_kick;
    a.kick(t_kick).unwrap();
    b.kick(t_kick).unwrap();
    assert_eq!(
        a.velocities(),
        b.velocities(),
        "each disk got the same kick"
    );
}

#[test]
fn an_observed_run_is_the_run_and_its_records_are_its_events() {
    let (g, pos, vel) = lattice_gas(20, 13);
    let mut plain = Simulation::with_seed(g, &pos, &vel, 9);
    plain.set_restitution(0.9);
    plain.set_driving(Some(Driving {
        delta: 1.0,
        kick_std: 0.05,
        v_r: 1.0,
        v_floor: 0.0,
        period: 0.5,
    }));
    let mut seen = plain.clone();
    plain.advance_to(40.0).unwrap();
    let mut records: Vec<EventRecord> = Vec::new();
    seen.advance_observed(40.0, &mut records).unwrap();
    assert_eq!(plain.state(), seen.state(), "observing changed the run");
    let count = |k: EventKind| records.iter().filter(|r| r.kind == k).count() as u64;
    let c = seen.tallies().counts;
    assert!(c.collisions > 1000 && c.kicks == 80, "{c:?}");
    assert_eq!(count(EventKind::Collision), c.collisions);
    assert_eq!(count(EventKind::CellCrossing), c.cell_crossings);
    assert_eq!(count(EventKind::Stale), c.stale);
    assert_eq!(count(EventKind::Kick), c.kicks);
    assert!(
        records.windows(2).all(|w| w[0].time <= w[1].time),
        "out of time order"
    );
    // a collision's two disks are in neighbouring cells (periodic), and a
    // crossing enters a cell next to the one it leaves
    let k = seen.cells_per_side() as u16;
    let near = |a: u16, b: u16| {
        let d = a.abs_diff(b);
        d <= 1 || d + 1 == k
    };
    // and each disk is next seen in the cell its last record left it in
    let mut cell_of = std::collections::HashMap::new();
    for r in records.iter().filter(|r| r.kind != EventKind::Kick) {
        assert!(
            near(r.cell[0], r.other_cell[0]) && near(r.cell[1], r.other_cell[1]),
            "{r:?}"
        );
        let collision = r.kind == EventKind::Collision;
        if r.kind == EventKind::CellCrossing {
            assert_ne!(r.cell, r.other_cell, "{r:?}");
        } else if !collision {
            assert_eq!((r.partner, r.other_cell), (r.disk, r.cell), "{r:?}");
        }
        assert_eq!(*cell_of.get(&r.disk).unwrap_or(&r.cell), r.cell, "{r:?}");
        if collision {
            assert_ne!(r.partner, r.disk, "{r:?}");
            let partner = *cell_of.get(&r.partner).unwrap_or(&r.other_cell);
            assert_eq!(partner, r.other_cell, "{r:?}");
            cell_of.insert(r.partner, r.other_cell);
        }
        let after = if r.kind == EventKind::CellCrossing {
            r.other_cell
        } else {
            r.cell
        };
        cell_of.insert(r.disk, after);
    }
}

#[test]
fn a_large_gas_stored_again_in_cell_order_stays_consistent_and_conserves_energy() {
    // 16384 disks: the storage is renumbered every 20 collisions per disk
    let (g, pos, vel) = lattice_gas(128, 17);
    let mut s = Simulation::with_seed(g, &pos, &vel, 21);
    let e0 = s.kinetic_energy();
    let mut t = 0.0;
    while s.tallies().counts.reorders < 3 {
        t += 1.0;
        s.advance_to(t).unwrap();
    }
    s.check_state().unwrap();
    let c = s.tallies().counts;
    assert!(
        c.collisions >= 3 * REORDER_COLLISIONS_PER_DISK * 16384,
        "{c:?}"
    );
    assert!(
        (s.kinetic_energy() / e0 - 1.0).abs() < 1e-10,
        "{} {e0}",
        s.kinetic_energy()
    );
    assert!(s.min_pair_distance() > 2.0 * g.radius * (1.0 - 1e-9));
}
