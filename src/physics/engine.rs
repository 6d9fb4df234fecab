//! The event-driven engine: free flight between events, and four kinds of
//! event — a collision, a cell crossing, a stale prediction, and a kick of
//! the driving.
//!
//! Design (after Lubachevsky and the textbook `CollisionSystem`, made fast):
//! - **Delayed states.** Each disk stores its position at its own time `t`;
//!   a disk is brought to the present only when an event touches it.
//! - **One queue entry per disk**, keyed by the earlier of its best
//!   predicted collision and its next cell crossing ([`EventQueue`]); the
//!   entry carries the collision's partner, so the event at the top comes
//!   with its prediction.
//! - **Stale predictions** are recognised in O(1): a prediction records the
//!   partner's event count, and the partner's count moves on whenever its
//!   velocity changes. A stale prediction reaching the top of the queue makes
//!   its disk predict afresh; until then it stands for a lower bound: every
//!   neighbour that kept its velocity contacts the disk later.
//! - **Cell list** ([`CellGrid`]) with cells of at least one diameter; the
//!   scans that find a disk's candidates are in [`super::neighbours`]: a
//!   full prediction over 3×3 cells, the two disks of a collision together,
//!   the three cells that come into reach at a cell crossing (against the
//!   stored best even when that is stale: its time is still the bound
//!   above).
//! - **Kicks** bring every disk to the present, change all velocities, and
//!   predict everything again with a half stencil (each pair once).
//! - **Locality**: in gases of [`REORDER_MIN_DISKS`] disks or more, every
//!   [`REORDER_COLLISIONS_PER_DISK`] collisions per disk the disks are
//!   stored again in the order of their cells (the Z curve), so that the
//!   disks one event reads lie together in memory whatever the gas did
//!   since: a permutation of the disks and their queue entries that
//!   changes no number of the run (a disk keeps its identity: outputs, and
//!   the kicks' random numbers, go by identity, not by storage place).
//! - **Memory**: a disk is one 64-byte cache line; the loop prefetches the
//!   disks whose events come next, and their partners; coin-toss decisions
//!   (which candidate is earliest, which wall comes first, which axis a
//!   crossing is on) are selects, not branches; positions and velocities
//!   are stored as whole pairs and predictions read only the fields they
//!   need, so that loads right after an event's stores are forwarded from
//!   them (docs/performance.md has the measurements).
//!
//! Why no collision is missed: a disk's prediction is at most the minimum
//! over all disks within reach of its cell neighbourhood (after a
//! collision the two disks take it over a larger block, and leave each
//! other out: they cannot touch again before one of them changes
//! velocity), a real contact, valid until either partner
//! changes velocity (then the changed disk predicts against all its
//! neighbours, this one included) or leaves the neighbourhood (then the
//! crossing disk scans the cells that came into reach). So every contact
//! is in the prediction of one of its two disks until one of them changes
//! velocity. Cells are wider than a diameter, so disks outside the 3×3
//! neighbourhood cannot touch.
//!
//! Failures are detected, not suffered: runaway heating (temperature over a
//! limit or not finite) and an inelastic collapse that the TC model cannot
//! stop (the clock advancing more than 10⁶ times slower than the Enskog
//! collision rate allows) end [`Simulation::advance_to`] with an
//! [`EngineError`].

use rand_pcg::Pcg64Mcg;
use thiserror::Error;

pub use events_seen::{EventKind, EventRecord, EventSink};

use super::cells::CellGrid;
use super::contact::{collide, select, tc_model_is_elastic};
use super::disk::{Disk, Geometry};
use super::driving::Driving;
use super::neighbours::{self, Gas, Mover, Prediction, Scratch};
use super::queue::{EventQueue, Payload};
use super::settings::Settings;
use super::tallies::Tallies;

/// Events the collapse detector looks back over.
const COLLAPSE_WINDOW: u64 = 100_000;
/// A collision rate this many times the Enskog rate is taken as a collapse.
const COLLAPSE_RATE_FACTOR: f64 = 1e6;
/// Gases of at least this many disks are stored again in cell order from
/// time to time; smaller ones fit in the caches anyway.
pub const REORDER_MIN_DISKS: usize = 16_384;
/// Collisions per disk between two reorderings of the storage.
pub const REORDER_COLLISIONS_PER_DISK: u64 = 20;

/// Why a run had to stop.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum EngineError {
    /// The temperature passed its limit or stopped being finite.
    #[error(
        "runaway heating at t = {time:.6} s: the temperature T = {temperature:.6e} exceeds the \
         limit {limit:.3e} (10^4 times the larger of T_mf and the temperature at switch-on or \
         at the last live change) \
         or is not finite; the driving puts in energy faster than the collisions can remove it"
    )]
    RunawayHeating {
        /// Simulated time, s.
        time: f64,
        /// Temperature (paper's units).
        temperature: f64,
        /// The limit it crossed.
        limit: f64,
    },
    /// The driving has no stable steady state (δ ≥ 3/2).
    #[error(
        "runaway heating: the driving exponent delta = {delta} is at or above 3/2, where Eq. (3) \
         has no stable steady state — the heating H_dr T^delta outgrows the collisional loss \
         G_r A T^(3/2), so T either grows without bound or collapses; use delta < 1.5"
    )]
    UnstableDriving {
        /// The driving exponent.
        delta: f64,
    },
    /// Collisions pile up without the clock advancing.
    #[error(
        "inelastic collapse at t = {time:.9} s: {events} events advanced the clock by only \
         {elapsed:.3e} s, more than 10^6 times faster than the Enskog collision rate at \
         T = {temperature:.3e} allows; the TC model (t_c = {t_c:e} s) did not stop it — \
         raise t_c (--t-c, 1e-5 is a good start) or the restitution"
    )]
    InelasticCollapse {
        /// Simulated time, s.
        time: f64,
        /// Events in the window.
        events: u64,
        /// Time those events took, s.
        elapsed: f64,
        /// Temperature at detection (paper's units).
        temperature: f64,
        /// TC-model duration in force, s.
        t_c: f64,
    },
}

/// The event-driven simulation of N smooth inelastic hard disks in a
/// periodic square box.
/// The complete state serialises (checkpoints): restoring it continues
/// the run bit for bit.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Simulation {
    geometry: Geometry,
    sigma2: f64,
    disks: Vec<Disk>,
    cells: CellGrid,
    queue: EventQueue,
    restitution: f64,
    t_c: f64,
    driving: Option<Driving>,
    kick_origin: f64,
    kicks_since_origin: u64,
    next_kick: f64,
    time: f64,
    rng: Pcg64Mcg,
    /// Kinetic energy, J, kept up to date event by event.
    kinetic: f64,
    energy_clock: f64,
    tallies: Tallies,
    runaway_limit: f64,
    /// `G_r / 2`: Enskog collision frequency per sqrt(T), s⁻¹.
    enskog_coefficient: f64,
    watch_events: u64,
    watch_start: f64,
    kick_buffer: Vec<[f64; 2]>,
    /// The identity (number at creation) of the disk stored at each place.
    identity: Vec<u32>,
    /// Where the disk of each identity is stored.
    storage: Vec<u32>,
    /// Collision count at which the storage is put in cell order again.
    reorder_at: u64,
    /// Whether driving with δ ≥ 3/2 (no stable state) is processed rather
    /// than refused: set only to measure the runaway itself (not part of
    /// the state: a checkpoint of it is never written).
    #[serde(skip)]
    unstable_driving_allowed: bool,
    /// Working space of the predictions (not part of the state).
    #[serde(skip)]
    scratch: Box<Scratch>,
    /// Working space of the prediction of all disks (not part of the state).
    #[serde(skip)]
    pending: Vec<Prediction>,
}

/// What the neighbour scans read of simulation `$s` now (a macro, not a
/// method, so that the scratch can be borrowed beside it).
macro_rules! gas {
    ($s:expr) => {
        Gas {
            cells: &$s.cells,
            disks: &$s.disks,
            now: $s.time,
            sigma2: $s.sigma2,
            side: $s.geometry.side,
        }
    };
}

impl Simulation {
    /// Applies `settings`, the one way to change them: the restitution and
    /// the TC model from the next collision on, the driving (the next kick
    /// one period from now, unless a driving of the same period was on,
    /// whose kick schedule is kept: live changes of δ and H_dr), and the
    /// runaway limit.
    pub fn apply(&mut self, settings: &Settings) {
        self.set_restitution(settings.restitution);
        self.set_tc_duration(settings.t_c);
        self.set_driving(settings.driving);
        self.runaway_limit = settings.runaway_limit;
    }

    /// Processes driving with δ ≥ 3/2, which [`Simulation::advance_to`]
    /// otherwise refuses ([`EngineError::UnstableDriving`]): Eq. (3) has no
    /// stable state there, and a run heats until the runaway limit stops
    /// it or cools. For measuring that runaway, nothing else.
    pub fn allow_unstable_driving(&mut self) {
        self.unstable_driving_allowed = true;
    }

    /// The settings in force.
    pub fn settings(&self) -> Settings {
        Settings {
            restitution: self.restitution,
            t_c: self.t_c,
            driving: self.driving,
            runaway_limit: self.runaway_limit,
        }
    }

    /// Sets the normal restitution r ∈ [0, 1]; takes effect at the next collision.
    fn set_restitution(&mut self, r: f64) {
        assert!((0.0..=1.0).contains(&r), "restitution {r} outside [0, 1]");
        self.restitution = r;
    }

    /// Sets the TC-model duration t_c ≥ 0, s (0: off).
    fn set_tc_duration(&mut self, t_c: f64) {
        assert!(t_c >= 0.0, "t_c {t_c} negative");
        self.t_c = t_c;
    }

    /// Sets (or with `None` removes) the driving; the next kick comes one
    /// period from now, unless a driving of the same period was on, whose
    /// kick schedule is then kept (live changes of δ and H_dr).
    fn set_driving(&mut self, driving: Option<Driving>) {
        let same_period =
            matches!((self.driving, driving), (Some(a), Some(b)) if a.period == b.period);
        self.driving = driving;
        if same_period {
            // A live change of delta or H_dr keeps the kick schedule.
            return;
        }
        self.schedule_kicks();
    }

    /// Puts the next kick one driving period from now.
    fn schedule_kicks(&mut self) {
        self.kick_origin = self.time;
        self.kicks_since_origin = 0;
        self.next_kick = match self.driving {
            Some(d) => self.time + d.period,
            None => f64::INFINITY,
        };
    }

    /// Brings every disk to the present and restarts the clock at 0
    /// (the moment dissipation and driving switch on). The driving, if any,
    /// restarts with it; TC stamps keep their age.
    pub fn restart_clock(&mut self) {
        self.sync_all();
        let now = self.time;
        for d in &mut self.disks {
            d.t = 0.0;
            d.last_collision -= now;
        }
        self.time = 0.0;
        self.energy_clock = 0.0;
        self.watch_start = 0.0;
        self.watch_events = 0;
        self.schedule_kicks();
        self.predict_all();
    }

    // ----- the event loop --------------------------------------------------

    /// Processes every event up to and including time `t_stop` (s) and sets
    /// the clock to `t_stop`.
    pub fn advance_to(&mut self, t_stop: f64) -> Result<(), EngineError> {
        self.advance_observed(t_stop, &mut ())
    }

    /// [`Simulation::advance_to`], telling `sink` of every event processed
    /// (the same events: observing changes nothing).
    pub fn advance_observed<S: EventSink>(
        &mut self,
        t_stop: f64,
        sink: &mut S,
    ) -> Result<(), EngineError> {
        if let Some(d) = self.driving
            && d.delta >= 1.5
            && !self.unstable_driving_allowed
        {
            return Err(EngineError::UnstableDriving { delta: d.delta });
        }
        loop {
            let disks = self.disks.as_ptr();
            let (t_event, i) = self.queue.peek_with(|k, partner| {
                prefetch(disks.wrapping_add(k));
                // A prediction without partner (u32::MAX) prefetches `k`
                // again.
                let partner = if partner == u32::MAX {
                    k
                } else {
                    partner as usize
                };
                prefetch(disks.wrapping_add(partner));
            });
            if self.next_kick < t_event {
                if self.next_kick > t_stop {
                    break;
                }
                self.kick(self.next_kick)?;
                if S::WANTS_RECORDS {
                    sink.event(&EventRecord {
                        time: self.time,
                        kind: EventKind::Kick,
                        disk: u32::MAX,
                        partner: u32::MAX,
                        cell: [0; 2],
                        other_cell: [0; 2],
                    });
                }
            } else {
                // No event ever (every disk at rest, no driving): even
                // `t_stop = ∞` is reached without one.
                if t_event > t_stop || t_event == f64::INFINITY {
                    break;
                }
                self.time = t_event;
                self.queue.count_event();
                self.disk_event(i, t_event, sink);
                self.watch_for_collapse()?;
                if self.tallies.counts.collisions >= self.reorder_at {
                    self.reorder();
                }
            }
        }
        if t_stop > self.time {
            self.time = t_stop;
        }
        self.check_temperature()
    }

    /// The event at the top of the queue, for disk `i`, at the present
    /// `t_event`: its collision if that is the time it was queued at (the
    /// earlier of collision and crossing), else its cell crossing.
    #[inline]
    fn disk_event<S: EventSink>(&mut self, i: usize, t_event: f64, sink: &mut S) {
        let p = self.queue.payload(i);
        let cell = if S::WANTS_RECORDS {
            self.disks[i].cell
        } else {
            [0; 2]
        };
        // (a prediction always has a partner; only a state read from a
        // forged file could queue one without, and it is no collision)
        let (kind, j) = if p.collision == t_event && p.partner != u32::MAX {
            let j = p.partner as usize;
            if self.disks[j].events == p.partner_events {
                self.collision(i, j);
                (EventKind::Collision, j)
            } else {
                self.tallies.counts.stale += 1;
                self.sync(i);
                self.predict(i, u32::MAX);
                (EventKind::Stale, i)
            }
        } else {
            self.cell_crossing(i, p);
            (EventKind::CellCrossing, i)
        };
        if S::WANTS_RECORDS {
            sink.event(&EventRecord {
                time: t_event,
                kind,
                disk: self.identity[i],
                partner: self.identity[j],
                cell,
                other_cell: self.disks[j].cell,
            });
        }
    }

    /// Collision of disks `i` and `j` at the present.
    fn collision(&mut self, i: usize, j: usize) {
        let now = self.time;
        self.sync(i);
        self.sync(j);
        // Field by field, not whole disks (see `Mover`).
        let (pi, pj) = (&self.disks[i], &self.disks[j]);
        let (pi, pj) = (
            (pi.pos, pi.vel, pi.last_collision),
            (pj.pos, pj.vel, pj.last_collision),
        );
        let l = self.geometry.side;
        let mut dr = [pi.0[0] - pj.0[0], pi.0[1] - pj.0[1]];
        for c in &mut dr {
            if *c > 0.5 * l {
                *c -= l;
            } else if *c < -0.5 * l {
                *c += l;
            }
        }
        let dv = [pi.1[0] - pj.1[0], pi.1[1] - pj.1[1]];
        let tc = tc_model_is_elastic(now, pi.2, pj.2, self.t_c);
        let e = if tc { 1.0 } else { self.restitution };
        if tc && self.restitution < 1.0 {
            self.tallies.counts.tc_activations += 1;
        }
        let c = collide(dr, dv, e);
        {
            let a = &mut self.disks[i];
            a.vel = [a.vel[0] + c.dv_i[0], a.vel[1] + c.dv_i[1]];
            a.events = a.events.wrapping_add(1);
            a.last_collision = now;
        }
        {
            let b = &mut self.disks[j];
            b.vel = [b.vel[0] - c.dv_i[0], b.vel[1] - c.dv_i[1]];
            b.events = b.events.wrapping_add(1);
            b.last_collision = now;
        }
        let m = self.geometry.mass;
        if c.normal_speed < 0.0 {
            let loss = 0.25 * m * (1.0 - e * e) * c.normal_speed * c.normal_speed;
            self.account_energy();
            self.kinetic -= loss;
            self.tallies.dissipated += loss;
            self.tallies.virial += c.distance * 0.5 * m * (1.0 + e) * (-c.normal_speed);
        }
        let overlap = 2.0 * self.geometry.radius - c.distance;
        if overlap > self.tallies.max_overlap {
            self.tallies.max_overlap = overlap;
        }
        self.tallies.counts.collisions += 1;
        self.predict_partners(i, j);
    }

    /// Full predictions for the two disks `i` and `j` of a collision (at
    /// the present), each leaving the other out: together
    /// ([`neighbours::predict_colliders`]) where the box is at least five
    /// cells wide; one at a time in narrower boxes, where the block around
    /// both could hold a cell twice and reach another image of the partner
    /// (a 3×3 block holds each cell once, and the partner in it is the
    /// image just collided with: any other is two cells away, out of reach
    /// until one of them crosses a cell).
    fn predict_partners(&mut self, i: usize, j: usize) {
        // Two disks in contact are in neighbouring cells; a pair that is
        // not (only a state read from a forged file makes one) gets the
        // separate predictions, which assume nothing about the cells.
        let k = self.cells.per_side();
        let near = |a: u16, b: u16| {
            let d = a.abs_diff(b) as usize;
            d <= 1 || d + 1 == k
        };
        let (ci, cj) = (self.disks[i].cell, self.disks[j].cell);
        if k < 5 || !(near(ci[0], cj[0]) && near(ci[1], cj[1])) {
            self.predict(i, j as u32);
            self.predict(j, i as u32);
            return;
        }
        let (mi, mj) = (Mover::of(&self.disks[i]), Mover::of(&self.disks[j]));
        let (a, b) =
            neighbours::predict_colliders(gas!(self), &mut self.scratch, (i, &mi), (j, &mj));
        self.store(i, &mi, a);
        self.store(j, &mj, b);
    }

    /// Disk `i` leaves its cell at the present.
    ///
    /// Written without branches on the axis and the direction of the
    /// crossing (coin tosses for the branch predictor): the direction is the
    /// sign of the velocity along the axis, which has not changed since the
    /// prediction, and the cells are picked by indexing with the axis.
    fn cell_crossing(&mut self, i: usize, p: Payload) {
        self.sync(i);
        let axis = self.disks[i].crossing_axis as usize;
        let d = &mut self.disks[i];
        let forward = d.vel[axis] > 0.0;
        let step = 2 * forward as isize - 1;
        let (ox, oy) = d.cell();
        let mut cell = [ox, oy];
        // Across the box's edge the disk re-enters on the other side.
        let (along, wrap) = self.cells.neighbour(cell[axis], step);
        // The position in one 16-byte store, not a store into its
        // component `axis` (see `Mover`); subtracting 0 changes nothing.
        let wrap = [select(axis == 0, wrap, 0.0), select(axis == 1, wrap, 0.0)];
        d.pos = [d.pos[0] - wrap[0], d.pos[1] - wrap[1]];
        cell[axis] = along;
        d.cell = [cell[0] as u16, cell[1] as u16];
        let slot = d.slot;
        let mut me = Mover::of(d);
        let moved = self.cells.remove(self.cells.index(ox, oy), slot as usize);
        self.disks[moved as usize].slot = slot;
        me.slot = self
            .cells
            .insert(self.cells.index(cell[0], cell[1]), i as u32);
        self.disks[i].slot = me.slot;
        self.tallies.counts.cell_crossings += 1;

        // A best contact whose partner has since changed velocity is kept
        // as it is: it pops as a stale event at its time and the disk then
        // predicts afresh. Until then no neighbour that kept its velocity
        // can touch the disk (their contacts were all later), and one that
        // changed predicted against the disk itself. Same velocity: only
        // the row or column that came into reach is new.
        let best = neighbours::scan_ahead(gas!(self), &mut self.scratch, &me, (axis, step), p);
        self.store(i, &me, best);
    }

    /// One driving event at time `t`.
    fn kick(&mut self, t: f64) -> Result<(), EngineError> {
        self.time = t;
        self.sync_all();
        let driving = self.driving.expect("kick without driving");
        let mut buffer = std::mem::take(&mut self.kick_buffer);
        // by identity: each disk draws the same random numbers wherever it
        // is stored
        let disks = &self.disks;
        driving.draw(
            self.storage.iter().map(|&k| disks[k as usize].vel),
            &mut self.rng,
            &mut buffer,
        );
        let mut gained = 0.0;
        for (&place, k) in self.storage.iter().zip(&buffer) {
            let d = &mut self.disks[place as usize];
            gained += 2.0 * (d.vel[0] * k[0] + d.vel[1] * k[1]) + k[0] * k[0] + k[1] * k[1];
            d.vel[0] += k[0];
            d.vel[1] += k[1];
            d.events = d.events.wrapping_add(1);
        }
        self.kick_buffer = buffer;
        self.account_energy();
        self.tallies.injected += 0.5 * self.geometry.mass * gained;
        self.kinetic = self.kinetic_energy();
        self.tallies.counts.kicks += 1;
        self.kicks_since_origin += 1;
        self.next_kick = self.kick_origin + (self.kicks_since_origin + 1) as f64 * driving.period;
        self.check_temperature()?;
        self.predict_all();
        Ok(())
    }

    // ----- predictions -------------------------------------------------------

    /// Brings disk `i` to the present.
    #[inline]
    fn sync(&mut self, i: usize) {
        let now = self.time;
        let d = &mut self.disks[i];
        let dt = now - d.t;
        // One 16-byte store for the position (see `Mover`).
        d.pos = [d.pos[0] + d.vel[0] * dt, d.pos[1] + d.vel[1] * dt];
        d.t = now;
    }

    fn sync_all(&mut self) {
        let now = self.time;
        for d in &mut self.disks {
            let dt = now - d.t;
            d.pos[0] += d.vel[0] * dt;
            d.pos[1] += d.vel[1] * dt;
            d.t = now;
        }
    }

    /// Full prediction for disk `i` (at the present) against its 3×3 cells,
    /// leaving out disk `partner` (`u32::MAX`: none), which `i` has just
    /// collided with (see [`Simulation::predict_partners`]).
    fn predict(&mut self, i: usize, partner: u32) {
        let me = Mover::of(&self.disks[i]);
        let best = neighbours::predict_one(gas!(self), &mut self.scratch, i, &me, partner);
        self.store(i, &me, best);
    }

    /// Stores disk `i`'s best collision `p` and its next crossing, and
    /// updates the queue.
    #[inline]
    fn store(&mut self, i: usize, me: &Mover, p: Payload) {
        let (crossing, axis) = self.next_crossing(me);
        // No branch on whether a collision was found: without one, `p` is
        // `(∞, u32::MAX, 0)`, [`Prediction::NONE`]'s collision fields.
        debug_assert!(p.collision.is_finite() || (p.partner, p.partner_events) == (u32::MAX, 0));
        self.disks[i].crossing_axis = axis;
        self.queue.update(i, p.collision.min(crossing), &p);
    }

    /// Absolute time and axis of the next cell crossing of a disk at the
    /// present.
    #[inline(always)]
    fn next_crossing(&self, d: &Mover) -> (f64, u8) {
        let (cx, cy) = d.cell();
        // Branch-free (the signs of the velocity are unpredictable), and
        // both axes as one pair of lanes: one division for the two.
        let (x, y) = (self.cells.bounds(cx), self.cells.bounds(cy));
        let wall = [
            select(d.vel[0] > 0.0, x.1, x.0),
            select(d.vel[1] > 0.0, y.1, y.0),
        ];
        let t = [
            ((wall[0] - d.pos[0]) / d.vel[0]).max(0.0),
            ((wall[1] - d.pos[1]) / d.vel[1]).max(0.0),
        ];
        let tx = select(d.vel[0] != 0.0, t[0], f64::INFINITY);
        let ty = select(d.vel[1] != 0.0, t[1], f64::INFINITY);
        (self.time + tx.min(ty), (ty < tx) as u8)
    }

    /// Predictions for all disks (all at the present), each pair computed
    /// once ([`neighbours::predict_everyone`]), then the queue rebuilt.
    fn predict_all(&mut self) {
        let now = self.time;
        let mut pending = std::mem::take(&mut self.pending);
        pending.clear();
        // At once: growing by doubling would copy it and, at 10⁶ disks,
        // leave the old copies' 12 MB in the heap (peak memory).
        pending.reserve_exact(self.disks.len());
        for i in 0..self.disks.len() {
            let (crossing, axis) = self.next_crossing(&Mover::of(&self.disks[i]));
            self.disks[i].crossing_axis = axis;
            pending.push(Prediction {
                crossing,
                ..Prediction::NONE
            });
        }
        neighbours::predict_everyone(gas!(self), &mut pending);
        self.queue.rebuild_with(pending.len(), now, |i| {
            let p = &pending[i];
            let payload = Payload {
                collision: p.collision,
                partner: p.partner,
                partner_events: p.partner_events,
            };
            (p.key(), payload)
        });
        self.pending = pending;
    }

    // ----- bookkeeping and watchdogs ----------------------------------------

    /// Adds the kinetic energy's time integral up to the present.
    #[inline]
    fn account_energy(&mut self) {
        self.tallies.energy_time += self.kinetic * (self.time - self.energy_clock);
        self.energy_clock = self.time;
    }

    fn check_temperature(&self) -> Result<(), EngineError> {
        let t = self.kinetic / self.energy_unit();
        if t.is_finite() && t <= self.runaway_limit {
            Ok(())
        } else {
            Err(EngineError::RunawayHeating {
                time: self.time,
                temperature: t,
                limit: self.runaway_limit,
            })
        }
    }

    #[inline]
    fn watch_for_collapse(&mut self) -> Result<(), EngineError> {
        self.watch_events += 1;
        if self.watch_events < COLLAPSE_WINDOW {
            return Ok(());
        }
        let elapsed = self.time - self.watch_start;
        let temperature = self.kinetic / self.energy_unit();
        let omega = self.enskog_coefficient * temperature.max(0.0).sqrt();
        let n = self.disks.len() as f64;
        // Enskog time between collisions of the whole gas: 2 / (N ω).
        let expected = COLLAPSE_WINDOW as f64 * 2.0 / (n * omega);
        let events = self.watch_events;
        self.watch_events = 0;
        self.watch_start = self.time;
        if omega > 0.0 && elapsed * COLLAPSE_RATE_FACTOR < expected {
            return Err(EngineError::InelasticCollapse {
                time: self.time,
                events,
                elapsed,
                temperature,
                t_c: self.t_c,
            });
        }
        Ok(())
    }
}

/// Asks the processor to bring the line holding `*p` into its caches: a
/// hint that reads nothing and never faults (no effect off x86-64).
#[inline(always)]
fn prefetch<T>(p: *const T) {
    // SAFETY: a prefetch reads no memory and cannot fault, whatever the
    // address; SSE is part of every x86-64 processor.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(p.cast())
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

mod build;
mod check;
mod events_seen;
mod storage_order;
pub use check::OVERLAP_TOLERANCE;
mod observe;
#[cfg(test)]
mod tests;
