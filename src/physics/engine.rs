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
//! - **Cell list** ([`CellGrid`]) with cells of at least one diameter: a full
//!   prediction scans 3×3 cells, the disk itself left out (it knows its
//!   slot in its cell); the two disks of a collision predict together, in
//!   one pass over the 3×3 to 4×4 cells around both, each candidate's two
//!   contact times computed side by side; after a cell crossing only the
//!   three cells that came into reach are scanned, since the disk's
//!   velocity did not change, and against the stored best even when that
//!   is stale (its time is still the bound above).
//! - **Kicks** bring every disk to the present, change all velocities, and
//!   predict everything again with a half stencil (each pair once).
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

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use thiserror::Error;

use super::cells::CellGrid;
use super::contact::{collide, contact_time, select};
use super::driving::Driving;
use super::queue::{EventQueue, Payload};
use super::theory::MeanField;

/// Events the collapse detector looks back over.
const COLLAPSE_WINDOW: u64 = 100_000;
/// A collision rate this many times the Enskog rate is taken as a collapse.
const COLLAPSE_RATE_FACTOR: f64 = 1e6;

/// One disk, as the engine stores it: one 64-byte cache line, so that
/// reading a neighbour during a prediction touches one line, never two.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[repr(C, align(64))]
pub struct Disk {
    /// Position at time `t`, m.
    pub pos: [f64; 2],
    /// Velocity, m/s.
    pub vel: [f64; 2],
    /// Time at which `pos` is valid, s.
    pub t: f64,
    /// Time of the disk's last collision, s (−∞: none yet); the TC model's
    /// clock.
    pub last_collision: f64,
    /// Number of velocity changes so far (wraps); predictions made with an
    /// older count are stale.
    pub events: u32,
    /// Column and row of the cell holding the disk (one field, written
    /// and read whole).
    pub cell: [u16; 2],
    /// Axis of the next cell crossing: 0 = x, 1 = y (its direction is the
    /// sign of the velocity along it).
    pub crossing_axis: u8,
    /// The disk's slot in its cell's member list.
    pub slot: u8,
}

impl Disk {
    /// `(column, row)` of the disk's cell.
    #[inline(always)]
    fn cell(&self) -> (usize, usize) {
        (self.cell[0] as usize, self.cell[1] as usize)
    }
}

/// What a prediction needs of the predicting disk, read field by field: a
/// copy of the whole 64-byte disk just after its position, time or velocity
/// were written would stall, because a load that spans several recent
/// smaller stores cannot take its data from them.
#[derive(Clone, Copy, Debug)]
struct Mover {
    /// Position at the present, m.
    pos: [f64; 2],
    /// Velocity, m/s.
    vel: [f64; 2],
    /// Column and row of the disk's cell.
    cell: [u16; 2],
    /// The disk's slot in its cell.
    slot: u8,
}

impl Mover {
    #[inline(always)]
    fn of(d: &Disk) -> Self {
        Mover {
            pos: d.pos,
            vel: d.vel,
            cell: d.cell,
            slot: d.slot,
        }
    }

    #[inline(always)]
    fn cell(&self) -> (usize, usize) {
        (self.cell[0] as usize, self.cell[1] as usize)
    }
}

/// A disk's predicted next events, as the prediction of all disks after a
/// kick gathers them (the event loop keeps them in the queue's nodes and
/// the disks).
#[derive(Clone, Copy, Debug)]
struct Prediction {
    /// Absolute time of the earliest predicted collision, s (∞: none).
    collision: f64,
    /// Absolute time of the next cell crossing, s (∞: none).
    crossing: f64,
    /// Collision partner.
    partner: u32,
    /// The partner's event count when the prediction was made.
    partner_events: u32,
}

impl Prediction {
    const NONE: Prediction = Prediction {
        collision: f64::INFINITY,
        crossing: f64::INFINITY,
        partner: u32::MAX,
        partner_events: 0,
    };

    #[inline]
    fn key(&self) -> f64 {
        self.collision.min(self.crossing)
    }
}

/// Counts of everything the engine did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct EventCounts {
    /// Collisions (each pair collision once).
    pub collisions: u64,
    /// Cell crossings.
    pub cell_crossings: u64,
    /// Driving events (each kicks every disk).
    pub kicks: u64,
    /// Stale predictions that reached the top of the queue and were discarded.
    pub stale: u64,
    /// Dissipative collisions the TC model made elastic.
    pub tc_activations: u64,
}

/// Running sums for the observables, since the engine was built.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tallies {
    /// Event counts.
    pub counts: EventCounts,
    /// Kinetic energy lost in collisions, J (`Σ (m/4)(1 - e²) v_n²`).
    pub dissipated: f64,
    /// Kinetic energy put in by kicks, J.
    pub injected: f64,
    /// Collision virial `Σ |r_ij| (m/2)(1 + e)|v_n|`, J·s (momentum × length).
    pub virial: f64,
    /// Time integral of the kinetic energy, J·s.
    pub energy_time: f64,
    /// Largest overlap at a collision, m.
    pub max_overlap: f64,
}

/// Why a run had to stop.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum EngineError {
    /// The temperature passed its limit or stopped being finite.
    #[error(
        "runaway heating at t = {time:.6} s: the temperature T = {temperature:.6e} exceeds the \
         limit {limit:.3e} (10^4 times the larger of the starting and mean-field temperatures) \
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

/// Geometry and units of a simulation.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Geometry {
    /// Box side L, m.
    pub side: f64,
    /// Disk radius a, m.
    pub radius: f64,
    /// Disk mass m, kg.
    pub mass: f64,
    /// Reference speed v_r, m/s (unit of temperature `m v_r²`).
    pub v_r: f64,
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
    /// Working space of the predictions (not part of the state).
    #[serde(skip)]
    scratch: Box<Scratch>,
    /// Working space of the prediction of all disks: the predictions, and
    /// the queue's keys and payloads made from them (not part of the state).
    #[serde(skip)]
    pending: (Vec<Prediction>, Vec<f64>, Vec<Payload>),
}

impl Simulation {
    /// A simulation of disks at `positions` (m, inside the box) with
    /// `velocities` (m/s) at time 0, elastic and undriven until told
    /// otherwise. `rng` drives the kicks.
    ///
    /// Panics if the slices differ in length, fewer than two disks are given
    /// or the box is under three diameters wide ([`Params::validate`]
    /// rejects such input first).
    ///
    /// [`Params::validate`]: super::params::Params::validate
    pub fn new(
        geometry: Geometry,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        rng: Pcg64Mcg,
    ) -> Self {
        assert_eq!(positions.len(), velocities.len());
        let n = positions.len();
        assert!(n >= 2, "need at least two disks");
        let sigma = 2.0 * geometry.radius;
        let mut cells = CellGrid::new(geometry.side, sigma);
        // Only a box over 65535 diameters wide has wider cells, and its grid
        // of 4 × 10⁹ cells does not fit in memory anyway.
        assert!(
            9 * cells.capacity() <= MAX_CANDIDATES,
            "cells of {} m hold up to {} disks, more than the {MAX_CANDIDATES} candidates of a \
             prediction allow",
            cells.cell_side(),
            cells.capacity()
        );
        let disks: Vec<Disk> = positions
            .iter()
            .zip(velocities)
            .enumerate()
            .map(|(i, (p, v))| {
                // Into [0, L): `rem_euclid` of a tiny negative number rounds
                // to L itself, which would put the disk on the far edge of
                // cell 0.
                let wrap = |x: f64| {
                    let w = x.rem_euclid(geometry.side);
                    if w < geometry.side { w } else { 0.0 }
                };
                let pos = [wrap(p[0]), wrap(p[1])];
                let (cx, cy) = cells.locate(pos[0], pos[1]);
                let slot = cells.insert(cells.index(cx, cy), i as u32);
                Disk {
                    pos,
                    vel: *v,
                    t: 0.0,
                    last_collision: f64::NEG_INFINITY,
                    events: 0,
                    cell: [cx as u16, cy as u16],
                    crossing_axis: 0,
                    slot,
                }
            })
            .collect();
        let nu = n as f64 * std::f64::consts::PI * geometry.radius * geometry.radius
            / (geometry.side * geometry.side);
        let enskog_coefficient =
            MeanField::new(nu, geometry.radius, geometry.v_r, 1.0, 0.0, 0.0).g_r / 2.0;
        let mut sim = Simulation {
            geometry,
            sigma2: sigma * sigma,
            cells,
            queue: EventQueue::default(),
            restitution: 1.0,
            t_c: 0.0,
            driving: None,
            kick_origin: 0.0,
            kicks_since_origin: 0,
            next_kick: f64::INFINITY,
            time: 0.0,
            rng,
            kinetic: 0.0,
            energy_clock: 0.0,
            tallies: Tallies::default(),
            runaway_limit: f64::INFINITY,
            enskog_coefficient,
            watch_events: 0,
            watch_start: 0.0,
            kick_buffer: Vec::with_capacity(n),
            scratch: Box::default(),
            pending: Default::default(),
            disks,
        };
        sim.kinetic = sim.kinetic_energy();
        sim.predict_all();
        sim
    }

    /// A simulation seeded from an integer (convenience for tests and tools).
    pub fn with_seed(
        geometry: Geometry,
        positions: &[[f64; 2]],
        velocities: &[[f64; 2]],
        seed: u64,
    ) -> Self {
        Self::new(
            geometry,
            positions,
            velocities,
            Pcg64Mcg::seed_from_u64(seed),
        )
    }

    // ----- settings -------------------------------------------------------

    /// Sets the normal restitution r ∈ [0, 1]; takes effect at the next collision.
    pub fn set_restitution(&mut self, r: f64) {
        assert!((0.0..=1.0).contains(&r), "restitution {r} outside [0, 1]");
        self.restitution = r;
    }

    /// Sets the TC-model duration t_c ≥ 0, s (0: off).
    pub fn set_tc_duration(&mut self, t_c: f64) {
        assert!(t_c >= 0.0, "t_c {t_c} negative");
        self.t_c = t_c;
    }

    /// Sets (or with `None` removes) the driving; the next kick comes one
    /// period from now, unless a driving of the same period was on, whose
    /// kick schedule is then kept (live changes of δ and H_dr).
    pub fn set_driving(&mut self, driving: Option<Driving>) {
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

    /// Sets the temperature above which the run stops as runaway heating.
    pub fn set_runaway_limit(&mut self, limit: f64) {
        self.runaway_limit = limit;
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

    // ----- state ------------------------------------------------------------

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.disks.len()
    }

    /// Whether there are no disks (never: at least two).
    pub fn is_empty(&self) -> bool {
        self.disks.is_empty()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Geometry and units.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    /// Cells per box side.
    pub fn cells_per_side(&self) -> usize {
        self.cells.per_side()
    }

    /// Current restitution.
    pub fn restitution(&self) -> f64 {
        self.restitution
    }

    /// Current TC duration, s.
    pub fn tc_duration(&self) -> f64 {
        self.t_c
    }

    /// Current driving.
    pub fn driving(&self) -> Option<Driving> {
        self.driving
    }

    /// The disks as stored (positions at their own times).
    pub fn disks(&self) -> &[Disk] {
        &self.disks
    }

    /// Positions at the present, wrapped into the box, m.
    pub fn positions(&self) -> Vec<[f64; 2]> {
        let l = self.geometry.side;
        self.disks
            .iter()
            .map(|d| {
                let dt = self.time - d.t;
                [
                    (d.pos[0] + d.vel[0] * dt).rem_euclid(l),
                    (d.pos[1] + d.vel[1] * dt).rem_euclid(l),
                ]
            })
            .collect()
    }

    /// Velocities, m/s.
    pub fn velocities(&self) -> Vec<[f64; 2]> {
        self.disks.iter().map(|d| d.vel).collect()
    }

    /// Kinetic energy `E = (m/2) Σ v²`, summed afresh, J.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.geometry.mass
            * self
                .disks
                .iter()
                .map(|d| d.vel[0] * d.vel[0] + d.vel[1] * d.vel[1])
                .sum::<f64>()
    }

    /// Temperature `T = E / (N m v_r²)` (paper's units), summed afresh.
    pub fn temperature(&self) -> f64 {
        self.kinetic_energy() / self.energy_unit()
    }

    /// `N m v_r²`, J: the energy of temperature 1.
    pub fn energy_unit(&self) -> f64 {
        self.disks.len() as f64 * self.geometry.mass * self.geometry.v_r * self.geometry.v_r
    }

    /// Total momentum `m Σ v`, kg·m/s.
    pub fn momentum(&self) -> [f64; 2] {
        let s = self
            .disks
            .iter()
            .fold([0.0, 0.0], |a, d| [a[0] + d.vel[0], a[1] + d.vel[1]]);
        [s[0] * self.geometry.mass, s[1] * self.geometry.mass]
    }

    /// Running sums up to the present.
    pub fn tallies(&self) -> Tallies {
        let mut t = self.tallies;
        t.energy_time += self.kinetic * (self.time - self.energy_clock);
        t
    }

    /// Smallest centre distance over all touching-range pairs at the
    /// present, in diameters (1 or more when no disks overlap). O(N).
    pub fn min_pair_distance(&self) -> f64 {
        let pos = self.positions();
        let l = self.geometry.side;
        let mut best = f64::INFINITY;
        for (i, d) in self.disks.iter().enumerate() {
            let (cx, cy) = d.cell();
            for oy in -1..=1 {
                let (ny, _) = self.cells.neighbour(cy, oy);
                for ox in -1..=1 {
                    let (nx, _) = self.cells.neighbour(cx, ox);
                    for &k in self.cells.members(self.cells.index(nx, ny)) {
                        let k = k as usize;
                        if k <= i {
                            continue;
                        }
                        let mut dx = (pos[i][0] - pos[k][0]).abs();
                        let mut dy = (pos[i][1] - pos[k][1]).abs();
                        dx = dx.min(l - dx);
                        dy = dy.min(l - dy);
                        best = best.min(dx * dx + dy * dy);
                    }
                }
            }
        }
        best.sqrt() / (2.0 * self.geometry.radius)
    }

    // ----- the event loop --------------------------------------------------

    /// Processes every event up to and including time `t_stop` (s) and sets
    /// the clock to `t_stop`.
    pub fn advance_to(&mut self, t_stop: f64) -> Result<(), EngineError> {
        if let Some(d) = self.driving
            && d.delta >= 1.5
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
            } else {
                // No event ever (every disk at rest, no driving): even
                // `t_stop = ∞` is reached without one.
                if t_event > t_stop || t_event == f64::INFINITY {
                    break;
                }
                self.time = t_event;
                self.disk_event(i, t_event);
                self.watch_for_collapse()?;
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
    fn disk_event(&mut self, i: usize, t_event: f64) {
        let p = self.queue.payload(i);
        if p.collision == t_event {
            let j = p.partner as usize;
            if self.disks[j].events == p.partner_events {
                self.collision(i, j);
            } else {
                self.tallies.counts.stale += 1;
                self.sync(i);
                self.predict(i, u32::MAX);
            }
        } else {
            self.cell_crossing(i, p);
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
        let tc = now - pi.2 < self.t_c || now - pj.2 < self.t_c;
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
    /// the present), in one pass over the cells around both: the block of
    /// 3×3, 3×4 or 4×4 cells that covers both disks' 3×3 blocks is
    /// gathered once, and each candidate's contact times with both disks
    /// are computed side by side (two lanes of the same arithmetic).
    /// Candidates outside a disk's own 3×3 block cannot touch it before
    /// one of the two crosses a cell, but their contacts are real ones, so
    /// taking the earliest over more disks keeps every prediction valid.
    /// A disk with itself has `dr = dv = 0` and never contacts; the two
    /// disks are left out of each other's lane: after their collision they
    /// cannot touch again in free flight, but round-off (restitution 0, or
    /// a graze in which [`collide`] exchanged nothing) could give them a
    /// contact at once, again and again, with the clock standing still.
    fn predict_partners(&mut self, i: usize, j: usize) {
        let k = self.cells.per_side();
        // In boxes under five cells wide the block could hold a cell twice
        // and reach another image of the partner: one disk at a time, each
        // leaving the other out (a 3×3 block holds each cell once, and the
        // partner in it is the image just collided with: any other is two
        // cells away, out of reach until one of them crosses a cell).
        if k < 5 {
            self.predict(i, j as u32);
            self.predict(j, i as u32);
            return;
        }
        let (mi, mj) = (Mover::of(&self.disks[i]), Mover::of(&self.disks[j]));
        let l = self.geometry.side;
        // j's cell relative to i's, in −1..=1 per axis (periodic), and the
        // shift that brings j next to i when that offset wraps.
        let offset = |a: u16, b: u16| -> (isize, f64) {
            let d = b as isize - a as isize;
            if d > 1 {
                (d - k as isize, -l)
            } else if d < -1 {
                (d + k as isize, l)
            } else {
                (d, 0.0)
            }
        };
        let (dx, jsx) = offset(mi.cell[0], mj.cell[0]);
        let (dy, jsy) = offset(mi.cell[1], mj.cell[1]);
        let (cx, cy) = mi.cell();
        // The block's columns and rows relative to i's cell.
        let (x0, x1) = (dx.min(0) - 1, dx.max(0) + 1);
        let (y0, y1) = (dy.min(0) - 1, dy.max(0) + 1);
        let scratch = &mut self.scratch;
        let mut len = 0;
        let interior = cx >= 2 && cy >= 2 && cx + 2 < k && cy + 2 < k;
        let (disks, now, sigma2) = (&self.disks, self.time, self.sigma2);
        // Away from the edges j's shift is 0 (both disks are interior).
        let pair = Pair {
            a: &mi,
            b: &mj,
            ids: [i as u32, j as u32],
            b_shift: [jsx, jsy],
        };
        let (a, b) = if interior {
            let corner = self
                .cells
                .index((cx as isize + x0) as usize, (cy as isize + y0) as usize);
            let width = (x1 - x0 + 1) as usize;
            for row in 0..(y1 - y0 + 1) as usize {
                for col in 0..width {
                    len = scratch.add(len, &self.cells, corner + row * k + col, 0);
                }
            }
            scratch.earliest_pair::<false>(len, disks, &pair, &[[0.0; 2]; 16], now, sigma2)
        } else {
            let mut shifts = [[0.0; 2]; 16];
            let mut image = 0;
            for oy in y0..=y1 {
                let (ny, sy) = self.cells.neighbour(cy, oy);
                for ox in x0..=x1 {
                    let (nx, sx) = self.cells.neighbour(cx, ox);
                    shifts[image] = [sx, sy];
                    len = scratch.add(len, &self.cells, self.cells.index(nx, ny), image as u8);
                    image += 1;
                }
            }
            scratch.earliest_pair::<true>(len, disks, &pair, &shifts, now, sigma2)
        };
        self.store(i, &mi, after(now, a));
        self.store(j, &mj, after(now, b));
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
        let other = 1 - axis;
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
        // changed predicted against the disk itself.
        // Same velocity: only the row or column that came into reach is new.
        let best = (p.collision - self.time, p.partner, p.partner_events);
        let (ahead, ahead_shift) = self.cells.neighbour(along, step);
        // Three of the nine shifts are used.
        let mut shifts = [[0.0; 2]; 9];
        let scratch = &mut self.scratch;
        let mut len = 0;
        for (image, o) in (-1..=1).enumerate() {
            let (side, side_shift) = self.cells.neighbour(cell[other], o);
            let mut c = [0; 2];
            c[axis] = ahead;
            c[other] = side;
            shifts[image][axis] = ahead_shift;
            shifts[image][other] = side_shift;
            len = scratch.add(len, &self.cells, self.cells.index(c[0], c[1]), image as u8);
        }
        let (delay, partner, partner_events, found) =
            scratch.earliest::<true>(len, &self.disks, &me, &shifts, self.time, self.sigma2, best);
        // The kept contact keeps its time exactly: `now + (t − now)` can be
        // an ulp off `t`.
        let collision = select(found, self.time + delay, p.collision);
        let p = Payload {
            collision,
            partner,
            partner_events,
        };
        self.store(i, &me, p);
    }

    /// One driving event at time `t`.
    fn kick(&mut self, t: f64) -> Result<(), EngineError> {
        self.time = t;
        self.sync_all();
        let driving = self.driving.expect("kick without driving");
        let mut buffer = std::mem::take(&mut self.kick_buffer);
        driving.draw(self.disks.iter().map(|d| d.vel), &mut self.rng, &mut buffer);
        let mut gained = 0.0;
        for (d, k) in self.disks.iter_mut().zip(&buffer) {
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
        let (cx, cy) = me.cell();
        let k = self.cells.per_side();
        let none = (f64::INFINITY, u32::MAX, 0);
        let scratch = &mut self.scratch;
        let mut len = 0;
        let l = self.geometry.side;
        // Columns and rows of the 3×3 block, with their periodic shifts:
        // `CellGrid::neighbour` written out, which measured 6-13% faster per
        // collision than calling it (A/B on the two cores, N = 11025).
        let cols = [
            if cx == 0 { (k - 1, -l) } else { (cx - 1, 0.0) },
            (cx, 0.0),
            if cx + 1 == k { (0, l) } else { (cx + 1, 0.0) },
        ];
        let rows = [
            if cy == 0 { (k - 1, -l) } else { (cy - 1, 0.0) },
            (cy, 0.0),
            if cy + 1 == k { (0, l) } else { (cy + 1, 0.0) },
        ];
        let mut shifts = [[0.0; 2]; 9];
        let mut image = 0;
        let mut own = 0;
        for (ny, sy) in rows {
            for (nx, sx) in cols {
                shifts[image] = [sx, sy];
                if image == 4 {
                    own = len;
                }
                len = scratch.add(len, &self.cells, self.cells.index(nx, ny), image as u8);
                image += 1;
            }
        }
        // The disk itself needs no contact time: the last candidate takes
        // its place.
        debug_assert_eq!(scratch.disk[own + me.slot as usize], i as u32);
        len = scratch.remove(len, own + me.slot as usize);
        if partner != u32::MAX
            && let Some(at) = scratch.disk[..len].iter().position(|&k| k == partner)
        {
            len = scratch.remove(len, at);
        }
        let (disks, now, sigma2) = (&self.disks, self.time, self.sigma2);
        // Away from the box's edges no candidate needs a shift.
        let (delay, partner, partner_events, _) =
            if cx.wrapping_sub(1) < k - 2 && cy.wrapping_sub(1) < k - 2 {
                scratch.earliest::<false>(len, disks, &me, &shifts, now, sigma2, none)
            } else {
                scratch.earliest::<true>(len, disks, &me, &shifts, now, sigma2, none)
            };
        self.store(i, &me, after(now, (delay, partner, partner_events)));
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
    /// once over a half stencil of neighbour cells, then the queue rebuilt.
    fn predict_all(&mut self) {
        let now = self.time;
        let (mut pending, mut keys, mut payloads) = std::mem::take(&mut self.pending);
        pending.clear();
        for i in 0..self.disks.len() {
            let (crossing, axis) = self.next_crossing(&Mover::of(&self.disks[i]));
            self.disks[i].crossing_axis = axis;
            pending.push(Prediction {
                crossing,
                ..Prediction::NONE
            });
        }
        let k = self.cells.per_side();
        const HALF: [(isize, isize); 4] = [(1, 0), (1, 1), (0, 1), (-1, 1)];
        let (cells, disks, predictions) = (&self.cells, &self.disks, &mut pending);
        let sigma2 = self.sigma2;
        let mut others = Scratch::default();
        for cy in 0..k {
            for cx in 0..k {
                let c = cells.index(cx, cy);
                let members = cells.members(c);
                // Most cells are empty (0.44 disks per cell on average at
                // ν = 0.34, fewer in the voids between clusters).
                if members.is_empty() {
                    continue;
                }
                for (a, &i) in members.iter().enumerate() {
                    for &j in &members[a + 1..] {
                        predict_pair(disks, predictions, i, j, [0.0, 0.0], now, sigma2);
                    }
                }
                // The disks of the four cells of the half stencil in one
                // list, with their periodic shifts: one loop per disk
                // instead of four of varying length.
                let mut shifts = [[0.0; 2]; 4];
                let mut len = 0;
                for (image, (ox, oy)) in HALF.into_iter().enumerate() {
                    let (nx, sx) = cells.neighbour(cx, ox);
                    let (ny, sy) = cells.neighbour(cy, oy);
                    shifts[image] = [sx, sy];
                    len = others.add(len, cells, cells.index(nx, ny), image as u8);
                }
                for &i in members {
                    for (&j, &image) in others.disk[..len].iter().zip(&others.image) {
                        let shift = shifts[image as usize];
                        predict_pair(disks, predictions, i, j, shift, now, sigma2);
                    }
                }
            }
        }
        keys.clear();
        keys.extend(pending.iter().map(Prediction::key));
        payloads.clear();
        payloads.extend(pending.iter().map(|p| Payload {
            collision: p.collision,
            partner: p.partner,
            partner_events: p.partner_events,
        }));
        self.queue.rebuild(&keys, &payloads, now);
        self.pending = (pending, keys, payloads);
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

/// Most candidates of a 3×3 neighbourhood: nine cells of at most nine
/// slots ([`CellGrid::capacity`] is 4 or 9 for cells under 4/3 diameters).
const MAX_CANDIDATES: usize = 81;
/// Candidate arrays are this long: the 4×4 cells around two colliding
/// disks in diagonal cells, copied whole.
const SCRATCH_LEN: usize = 16 * 9;

/// Working space of one prediction, kept by the simulation so that it is
/// never zero-filled or allocated in the event loop.
///
/// The disks of up to nine cells are gathered into one list, each with the
/// index of its cell's periodic shift; cells are copied whole, all their
/// slots at once, and the length advanced by the member count (one loop of
/// varying length per prediction instead of nine, whose exits the branch
/// predictor cannot guess).
#[derive(Clone, Debug)]
struct Scratch {
    disk: [u32; SCRATCH_LEN],
    image: [u8; SCRATCH_LEN],
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            disk: [0; SCRATCH_LEN],
            image: [0; SCRATCH_LEN],
        }
    }
}

impl Scratch {
    /// Appends the members of cell `c`, seen through periodic image
    /// `image`, to the `len` candidates gathered so far; returns the new
    /// count. (The count is passed around, not kept in the scratch, so that
    /// it stays in a register.)
    #[inline(always)]
    fn add(&mut self, len: usize, cells: &CellGrid, c: usize, image: u8) -> usize {
        let (count, slots) = cells.slots(c);
        let n = len;
        // Whole cells, all their slots at once (four: cells under √2 σ).
        if let Ok(four) = <&[u32; 4]>::try_from(slots) {
            self.disk[n..n + 4].copy_from_slice(four);
            self.image[n..n + 4].copy_from_slice(&[image; 4]);
        } else {
            self.disk[n..n + slots.len()].copy_from_slice(slots);
            self.image[n..n + slots.len()].fill(image);
        }
        n + count
    }

    /// Takes candidate `k` out of `len`, moving the last one into its
    /// place; returns the new count.
    #[inline(always)]
    fn remove(&mut self, len: usize, k: usize) -> usize {
        let last = len - 1;
        self.disk[k] = self.disk[last];
        self.image[k] = self.image[last];
        last
    }

    /// The earliest contact of disk `me` (at the present `now`) with the
    /// gathered candidates, whose positions are shifted by `shifts[image]`
    /// (m; not at all unless `SHIFTED`), if earlier than `best`: `(delay,
    /// partner, partner's events, whether a candidate beat `best`)`.
    /// Ties go to the candidate first in the list (exact ties of contact
    /// times do not happen in practice). The disk itself, if among the
    /// candidates, has `dr = dv = 0` and so never contacts.
    ///
    /// The running minimum is kept by selects, not branches: whether a
    /// candidate beats it is a coin toss for the branch predictor.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn earliest<const SHIFTED: bool>(
        &self,
        len: usize,
        disks: &[Disk],
        me: &Mover,
        shifts: &[[f64; 2]; 9],
        now: f64,
        sigma2: f64,
        best: (f64, u32, u32),
    ) -> (f64, u32, u32, bool) {
        let (mut t, mut partner) = (best.0, u32::MAX);
        for (&k, &image) in self.disk[..len].iter().zip(&self.image) {
            let o = &disks[k as usize];
            let p = present::<SHIFTED, _>(o, now, shifts, image);
            let dr = [p[0] - me.pos[0], p[1] - me.pos[1]];
            let dv = [o.vel[0] - me.vel[0], o.vel[1] - me.vel[1]];
            let tk = contact_time(dr, dv, sigma2);
            let better = tk < t;
            t = select(better, tk, t);
            partner = select(better, k, partner);
        }
        // Without a branch on whether a candidate won (a coin toss): read
        // some disk's count either way, and keep `best`'s if none did.
        let found = partner != u32::MAX;
        let events = disks[select(found, partner, 0) as usize].events;
        (
            t,
            select(found, partner, best.1),
            select(found, events, best.2),
            found,
        )
    }

    /// [`Scratch::earliest`] for the two disks of `pair` at once (both at
    /// the present), with no earlier bound and each left out of the
    /// other's candidates: `(delay, partner, partner's events)` for each.
    /// The two contact times of a candidate are the same arithmetic on two
    /// lanes. Without `SHIFTED`, `shifts` and `pair.b_shift` are not read.
    #[inline(always)]
    fn earliest_pair<const SHIFTED: bool>(
        &self,
        len: usize,
        disks: &[Disk],
        pair: &Pair,
        shifts: &[[f64; 2]; 16],
        now: f64,
        sigma2: f64,
    ) -> ((f64, u32, u32), (f64, u32, u32)) {
        let (a, b, b_shift) = (pair.a, pair.b, pair.b_shift);
        let mut t = [f64::INFINITY; 2];
        let mut partner = [u32::MAX; 2];
        let me = [a, b];
        let base = if SHIFTED {
            [a.pos, [b.pos[0] + b_shift[0], b.pos[1] + b_shift[1]]]
        } else {
            [a.pos, b.pos]
        };
        for (&k, &image) in self.disk[..len].iter().zip(&self.image) {
            let o = &disks[k as usize];
            let p = present::<SHIFTED, _>(o, now, shifts, image);
            for lane in 0..2 {
                let dr = [p[0] - base[lane][0], p[1] - base[lane][1]];
                let dv = [o.vel[0] - me[lane].vel[0], o.vel[1] - me[lane].vel[1]];
                let tk = contact_time(dr, dv, sigma2);
                let tk = select(k == pair.ids[1 - lane], f64::INFINITY, tk);
                let better = tk < t[lane];
                t[lane] = select(better, tk, t[lane]);
                partner[lane] = select(better, k, partner[lane]);
            }
        }
        let result = |lane: usize| {
            let found = partner[lane] != u32::MAX;
            let events = disks[select(found, partner[lane], 0) as usize].events;
            (t[lane], partner[lane], select(found, events, 0))
        };
        (result(0), result(1))
    }
}

/// Position (m) of candidate `o` at the present `now`, plus its periodic
/// shift `shifts[image]` if `SHIFTED` (without, `shifts` is not read and the
/// numbers are those of a shift of +0.0 but for the sign of a zero, which no
/// contact time depends on).
#[inline(always)]
fn present<const SHIFTED: bool, const M: usize>(
    o: &Disk,
    now: f64,
    shifts: &[[f64; 2]; M],
    image: u8,
) -> [f64; 2] {
    let dt = now - o.t;
    let p = [o.pos[0] + o.vel[0] * dt, o.pos[1] + o.vel[1] * dt];
    if SHIFTED {
        let shift = shifts[image as usize];
        [p[0] + shift[0], p[1] + shift[1]]
    } else {
        p
    }
}

/// The payload of a best collision `(delay, partner, partner's events)`
/// found at the present `now` (an infinite delay: none).
#[inline(always)]
fn after(now: f64, best: (f64, u32, u32)) -> Payload {
    Payload {
        collision: now + best.0,
        partner: best.1,
        partner_events: best.2,
    }
}

/// The two disks of a collision, as [`Scratch::earliest_pair`] predicts
/// them.
struct Pair<'a> {
    /// Disk `ids[0]`, at the present.
    a: &'a Mover,
    /// Disk `ids[1]`, at the present.
    b: &'a Mover,
    ids: [u32; 2],
    /// Shift (m) that brings `b` next to `a` across the periodic boundary.
    b_shift: [f64; 2],
}

/// Contact of disks `i` and `j` (both at the present `now`; `j` shifted by
/// `shift`), offered to both disks' predictions.
#[inline]
fn predict_pair(
    disks: &[Disk],
    predictions: &mut [Prediction],
    i: u32,
    j: u32,
    shift: [f64; 2],
    now: f64,
    sigma2: f64,
) {
    let (a, b) = (&disks[i as usize], &disks[j as usize]);
    let dr = [
        b.pos[0] + shift[0] - a.pos[0],
        b.pos[1] + shift[1] - a.pos[1],
    ];
    let dv = [b.vel[0] - a.vel[0], b.vel[1] - a.vel[1]];
    let dt = contact_time(dr, dv, sigma2);
    if dt.is_finite() {
        let t = now + dt;
        let pa = &mut predictions[i as usize];
        if t < pa.collision {
            pa.collision = t;
            pa.partner = j;
            pa.partner_events = b.events;
        }
        let pb = &mut predictions[j as usize];
        if t < pb.collision {
            pb.collision = t;
            pb.partner = i;
            pb.partner_events = a.events;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            s.set_restitution(0.0);
            s.set_tc_duration(0.0);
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
        s.set_restitution(0.5);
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
        s.set_driving(Some(d));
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
        s.set_driving(Some(Driving { delta: 0.5, ..d }));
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
        let mut s =
            Simulation::with_seed(g, &[[0.6, 5.0], [9.4, 5.0]], &[[-0.1, 0.0], [0.1, 0.0]], 1);
        s.advance_to(2.0).unwrap();
        assert_eq!(s.tallies().counts.collisions, 1);
        assert!(s.velocities()[0][0] > 0.0);
    }
}
