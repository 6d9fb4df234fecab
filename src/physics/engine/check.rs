//! Whether a state read from a file is one the engine could have made:
//! every check the event loop relies on without testing it (indices in
//! range, lists without cycles, finite numbers, disks apart), so that a
//! checkpoint written by another build or edited by hand is refused with a
//! message instead of reaching an index panic or a loop on a NaN.

use super::Simulation;
use crate::physics::params::MAX_CELLS;

/// Largest overlap accepted in a state read from a file, in diameters: the
/// engine's own overlaps are round-off, 10⁻¹⁰ of a diameter and less.
pub const OVERLAP_TOLERANCE: f64 = 1e-6;

impl Simulation {
    /// Checks the whole state: geometry, the disks (finite positions and
    /// velocities, their times not after the clock, each inside its cell),
    /// the identity and storage permutations, the cell grid and its member
    /// lists, the event queue, the driving and kick schedule, the running
    /// kinetic energy, and that no two disks overlap beyond
    /// [`OVERLAP_TOLERANCE`]. The message names the disk or the value.
    pub fn check_state(&self) -> Result<(), String> {
        let g = self.geometry;
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("the {name} {v} is not a finite positive number"))
            }
        };
        positive("box side (m)", g.side)?;
        positive("disk radius (m)", g.radius)?;
        positive("disk mass (kg)", g.mass)?;
        positive("reference speed (m/s)", g.v_r)?;
        if g.radius >= g.side / 2.0 {
            return Err(format!(
                "the disk radius {} m is not below half the box side {} m",
                g.radius, g.side
            ));
        }
        let sigma = 2.0 * g.radius;
        if self.sigma2 != sigma * sigma {
            return Err("the contact distance does not match the disk radius".into());
        }
        let n = self.disks.len();
        if n < 2 || self.identity.len() != n || self.storage.len() != n {
            return Err(format!(
                "{n} disks with {} identities and {} places (at least 2, all equal)",
                self.identity.len(),
                self.storage.len()
            ));
        }
        for (place, &id) in self.identity.iter().enumerate() {
            if id as usize >= n || self.storage[id as usize] as usize != place {
                return Err(format!(
                    "the disk at place {place} has identity {id}, which is not stored there"
                ));
            }
        }
        if !(self.time.is_finite() && self.time >= 0.0) {
            return Err(format!("the clock {} s is not a finite time", self.time));
        }
        // before a grid is built to compare with: no more cells than a run
        // may have
        let cells = (g.side / sigma).powi(2);
        if cells > MAX_CELLS {
            return Err(format!(
                "a box {} diameters wide needs {cells:.3e} cells, more than the {MAX_CELLS:.3e} allowed",
                g.side / sigma
            ));
        }
        self.cells.check(g.side, sigma)?;
        let tolerance = 1e-9 * self.time.abs().max(1.0);
        let slack = 1e-6 * self.cells.cell_side();
        let mut members = 0;
        for c in 0..self.cells.per_side() * self.cells.per_side() {
            members += self.cells.members(c).len();
        }
        if members != n {
            return Err(format!("the cells hold {members} disks, the gas has {n}"));
        }
        for (i, d) in self.disks.iter().enumerate() {
            let id = self.identity[i];
            let finite = d.pos.iter().chain(&d.vel).all(|v| v.is_finite());
            if !finite || !d.t.is_finite() || d.last_collision.is_nan() {
                return Err(format!(
                    "disk {id}: position {:?} m, velocity {:?} m/s or time {} s is not finite",
                    d.pos, d.vel, d.t
                ));
            }
            if d.t > self.time + tolerance {
                return Err(format!(
                    "disk {id}: its time {} s is after the clock {} s",
                    d.t, self.time
                ));
            }
            let (cx, cy) = d.cell();
            let per_side = self.cells.per_side();
            if cx >= per_side || cy >= per_side {
                return Err(format!("disk {id}: cell ({cx}, {cy}) is outside the grid"));
            }
            for (axis, c) in [cx, cy].into_iter().enumerate() {
                let (lo, hi) = self.cells.bounds(c);
                if d.pos[axis] < lo - slack || d.pos[axis] > hi + slack {
                    return Err(format!(
                        "disk {id}: coordinate {} m is outside its cell [{lo}, {hi}] m",
                        d.pos[axis]
                    ));
                }
            }
            let cell = self.cells.members(self.cells.index(cx, cy));
            if cell.get(d.slot as usize) != Some(&(i as u32)) {
                return Err(format!("disk {id} is not in its cell's member list"));
            }
            if d.crossing_axis > 1 {
                return Err(format!(
                    "disk {id}: crossing axis {} is not 0 (x) or 1 (y)",
                    d.crossing_axis
                ));
            }
        }
        self.queue.check(n, self.time, tolerance)?;
        // no disk leaves its cell before its next event: its event time is
        // not after the time it reaches its cell's edge (a crossing is an
        // event), so the neighbour scans see every disk where its cell says
        for (i, d) in self.disks.iter().enumerate() {
            let mut exit = f64::INFINITY;
            for (axis, c) in [d.cell[0] as usize, d.cell[1] as usize]
                .into_iter()
                .enumerate()
            {
                let (lo, hi) = self.cells.bounds(c);
                let v = d.vel[axis];
                let edge = if v > 0.0 { hi + slack } else { lo - slack };
                if v != 0.0 {
                    exit = exit.min(d.t + (edge - d.pos[axis]) / v);
                }
            }
            let next = self.queue.time(i);
            if next > exit + tolerance {
                return Err(format!(
                    "disk {}: its next event at {next} s is after it leaves its cell at {exit} s",
                    self.identity[i]
                ));
            }
        }
        // a disk's event is the earlier of its predicted collision and its
        // crossing: never after the collision, which is not in the past
        for i in 0..n {
            let p = self.queue.payload(i);
            let queued = self.queue.time(i);
            if p.collision.is_finite()
                && (queued > p.collision || p.collision < self.time - tolerance)
            {
                return Err(format!(
                    "disk {}: its predicted collision at {} s is before its queued event at \
                     {queued} s or before the present {} s",
                    self.identity[i], p.collision, self.time
                ));
            }
        }
        // every prediction still in force is a contact: at its time the two
        // disks, moved on from their own times, are one diameter apart
        for i in 0..n {
            let p = self.queue.payload(i);
            let j = p.partner as usize;
            if !p.collision.is_finite() || j >= n || self.disks[j].events != p.partner_events {
                continue;
            }
            let at = |d: &crate::physics::disk::Disk, axis: usize| {
                d.pos[axis] + d.vel[axis] * (p.collision - d.t)
            };
            let (a, b) = (&self.disks[i], &self.disks[j]);
            let mut d2 = 0.0;
            for axis in 0..2 {
                let d = (at(a, axis) - at(b, axis)).rem_euclid(g.side);
                let d = d.min(g.side - d);
                d2 += d * d;
            }
            if !((d2.sqrt() / sigma) - 1.0).abs().le(&1e-6) || p.collision < self.time - tolerance {
                return Err(format!(
                    "disk {}'s predicted collision with disk {} at {} s is no contact \
                     (the centres {} diameters apart then)",
                    self.identity[i],
                    self.identity[j],
                    p.collision,
                    d2.sqrt() / sigma
                ));
            }
        }
        let in_range = (0.0..=1.0).contains(&self.restitution) && self.t_c.is_finite();
        if !(in_range && self.t_c >= 0.0) {
            return Err(format!(
                "restitution {} or TC duration {} s out of range",
                self.restitution, self.t_c
            ));
        }
        if let Some(d) = self.driving {
            let ok = d.delta.is_finite()
                && d.kick_std.is_finite()
                && d.kick_std >= 0.0
                && d.v_r.is_finite()
                && d.v_r > 0.0
                && d.v_floor.is_finite()
                && d.v_floor > 0.0
                && d.period.is_finite()
                && d.period > 0.0;
            if !ok {
                return Err(format!("the driving {d:?} is not finite and positive"));
            }
            let within_a_period = self.next_kick <= self.time + d.period * (1.0 + 1e-9) + tolerance;
            if !(self.next_kick.is_finite()
                && self.next_kick >= self.time - tolerance
                && within_a_period)
            {
                return Err(format!(
                    "the next kick at {} s is not within one period after the clock {} s",
                    self.next_kick, self.time
                ));
            }
        }
        let kinetic: f64 = self
            .disks
            .iter()
            .map(|d| 0.5 * g.mass * (d.vel[0] * d.vel[0] + d.vel[1] * d.vel[1]))
            .sum();
        if !(self.kinetic.is_finite() && (self.kinetic - kinetic).abs() <= 1e-6 * kinetic) {
            return Err(format!(
                "the running kinetic energy {} J is not the disks' {kinetic} J",
                self.kinetic
            ));
        }
        let closest = self.min_pair_distance();
        if closest < 1.0 - OVERLAP_TOLERANCE {
            return Err(format!(
                "two disks overlap by {:.3e} of a diameter (at most {OVERLAP_TOLERANCE:e} accepted)",
                1.0 - closest
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::disk::Geometry;
    use crate::physics::params::Params;
    use crate::physics::settings::Settings;

    /// A driven gas of 400 disks after some thousands of events.
    fn gas() -> Simulation {
        let p = Params {
            n: 400,
            ..Params::default()
        };
        let (mut sim, _) = crate::experiment::run::initial_simulation(&p).unwrap();
        sim.apply(&Settings::new(&p, sim.temperature()));
        sim.advance_to(0.2).unwrap();
        sim
    }

    #[test]
    fn a_state_the_engine_made_passes_and_each_damage_is_named() {
        let sim = gas();
        sim.check_state().unwrap();
        let damaged = |change: &dyn Fn(&mut Simulation), expect: &str| {
            let mut s = sim.clone();
            change(&mut s);
            let e = s.check_state().unwrap_err();
            assert!(e.contains(expect), "{expect:?} not in {e:?}");
        };
        damaged(&|s| s.disks[3].vel[0] = f64::NAN, "not finite");
        damaged(&|s| s.disks[3].t = s.time + 1.0, "after the clock");
        damaged(&|s| s.disks[3].cell = [9999, 0], "outside the grid");
        damaged(&|s| s.disks[3].slot = 200, "member list");
        damaged(&|s| s.disks[3].crossing_axis = 7, "crossing axis");
        damaged(&|s| s.identity.swap(0, 1), "identity");
        damaged(&|s| s.storage.pop().map(|_| ()).unwrap(), "identities");
        damaged(&|s| s.time = f64::INFINITY, "clock");
        damaged(&|s| s.kinetic *= 2.0, "kinetic energy");
        damaged(&|s| s.next_kick = f64::NAN, "next kick");
        damaged(
            &|s| {
                s.geometry = Geometry {
                    radius: s.geometry.side,
                    ..s.geometry
                }
            },
            "half the box",
        );
        // two disks on top of each other, each consistent with its cell
        damaged(
            &|s| {
                let (a, b) = (0, 1);
                let target = s.disks[a];
                let cb = s.disks[b].cell();
                let members = s.cells.index(cb.0, cb.1);
                let slot = s.disks[b].slot as usize;
                s.cells.remove(members, slot);
                // the disk that took b's slot (if any) moves to it
                if let Some(&moved) = s.cells.members(members).get(slot) {
                    s.disks[moved as usize].slot = slot as u8;
                }
                let ca = target.cell();
                let new_slot = s.cells.insert(s.cells.index(ca.0, ca.1), b as u32);
                let d = &mut s.disks[b];
                d.pos = [target.pos[0] + 1e-4 * s.geometry.radius, target.pos[1]];
                d.t = target.t;
                d.cell = target.cell;
                d.slot = new_slot;
                // as the engine does when a disk changes: the predictions
                // on it go stale, its own is made again (none here)
                d.events += 1;
                let none = crate::physics::queue::Payload {
                    collision: f64::INFINITY,
                    partner: u32::MAX,
                    partner_events: 0,
                };
                let now = s.time;
                s.queue.update(b, now, &none);
            },
            "overlap",
        );
        // a prediction that is no contact (a forged collision time)
        damaged(
            &|s| {
                let (i, j) = (0..s.disks.len())
                    .map(|i| (i, s.queue.payload(i)))
                    .find(|(_, p)| {
                        p.collision.is_finite()
                            && p.partner != u32::MAX
                            && s.disks[p.partner as usize].events == p.partner_events
                    })
                    .unwrap();
                let forged = crate::physics::queue::Payload {
                    collision: j.collision + 1.0,
                    ..j
                };
                let t = s.queue.time(i).min(forged.collision);
                s.queue.update(i, t, &forged);
            },
            "no contact",
        );
    }
}
