//! The neighbour scans of the event-driven engine: which disks a
//! prediction looks at, and the earliest contact among them.
//!
//! A cell of the [`CellGrid`] is at least one diameter wide, so a disk can
//! only touch disks in its own cell and the eight around it. Four scans
//! cover every case:
//! - [`predict_one`]: a disk against its 3×3 cells (after a stale
//!   prediction pops, and for the two disks of a collision in small boxes);
//! - [`predict_colliders`]: the two disks of a collision together, over the
//!   3×3 to 4×4 cells around both, each candidate's two contact times side
//!   by side (two lanes of the same arithmetic);
//! - [`scan_ahead`]: after a cell crossing, only the three cells that came
//!   into reach (the velocity did not change);
//! - [`predict_everyone`]: every pair once, over a half stencil of cells,
//!   after a kick changed every velocity.
//!
//! Candidates are gathered into one list ([`Scratch`]), each with the index
//! of the periodic shift of its cell ([`CellGrid::neighbour`] and
//! [`CellGrid::around`] give cells and shifts); away from the box's edges
//! no shift is needed and the scans take a path without them. Everything
//! here is inlined into the event loop: the scans are most of the engine's
//! instructions (docs/performance.md).

use super::cells::CellGrid;
use super::contact::{contact_time, select};
use super::disk::Disk;
use super::queue::Payload;

/// What a scan reads of the gas: its cells and disks at the present.
#[derive(Clone, Copy)]
pub(super) struct Gas<'a> {
    /// The cell list.
    pub cells: &'a CellGrid,
    /// The disks (positions at their own times).
    pub disks: &'a [Disk],
    /// The present, s.
    pub now: f64,
    /// Squared contact distance σ², m².
    pub sigma2: f64,
    /// Box side L, m.
    pub side: f64,
}

/// What a prediction needs of the predicting disk, read field by field: a
/// copy of the whole 64-byte disk just after its position, time or velocity
/// were written would stall, because a load that spans several recent
/// smaller stores cannot take its data from them.
#[derive(Clone, Copy, Debug)]
pub(super) struct Mover {
    /// Position at the present, m.
    pub pos: [f64; 2],
    /// Velocity, m/s.
    pub vel: [f64; 2],
    /// Column and row of the disk's cell.
    pub cell: [u16; 2],
    /// The disk's slot in its cell.
    pub slot: u8,
}

impl Mover {
    /// The fields of `d` a prediction reads.
    #[inline(always)]
    pub fn of(d: &Disk) -> Self {
        Mover {
            pos: d.pos,
            vel: d.vel,
            cell: d.cell,
            slot: d.slot,
        }
    }

    /// `(column, row)` of the disk's cell.
    #[inline(always)]
    pub fn cell(&self) -> (usize, usize) {
        (self.cell[0] as usize, self.cell[1] as usize)
    }
}

/// A disk's predicted next events, as the prediction of all disks after a
/// kick gathers them (the event loop keeps them in the queue's nodes and
/// the disks).
#[derive(Clone, Copy, Debug)]
pub(super) struct Prediction {
    /// Absolute time of the earliest predicted collision, s (∞: none).
    pub collision: f64,
    /// Absolute time of the next cell crossing, s (∞: none).
    pub crossing: f64,
    /// Collision partner.
    pub partner: u32,
    /// The partner's event count when the prediction was made.
    pub partner_events: u32,
}

impl Prediction {
    /// No collision and no crossing.
    pub const NONE: Prediction = Prediction {
        collision: f64::INFINITY,
        crossing: f64::INFINITY,
        partner: u32::MAX,
        partner_events: 0,
    };

    /// The time the queue sorts it by: the earlier of the two.
    #[inline]
    pub fn key(&self) -> f64 {
        self.collision.min(self.crossing)
    }
}

/// Most candidates of a 3×3 neighbourhood: nine cells of at most nine
/// slots ([`CellGrid::capacity`] is 4 or 9 for cells under 4/3 diameters).
pub(super) const MAX_CANDIDATES: usize = 81;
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
pub(super) struct Scratch {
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
pub(super) fn after(now: f64, best: (f64, u32, u32)) -> Payload {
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
fn offer_pair(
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

/// The best collision of disk `i` (at the present, its fields `me`)
/// against its 3×3 cells, leaving out disk `exclude` (`u32::MAX`: none),
/// which `i` has just collided with (see [`predict_colliders`]).
#[inline]
pub(super) fn predict_one(
    gas: Gas<'_>,
    scratch: &mut Scratch,
    i: usize,
    me: &Mover,
    exclude: u32,
) -> Payload {
    let (cx, cy) = me.cell();
    let k = gas.cells.per_side();
    let none = (f64::INFINITY, u32::MAX, 0);
    let mut len = 0;
    let (cols, rows) = (gas.cells.around(cx), gas.cells.around(cy));
    let mut shifts = [[0.0; 2]; 9];
    let mut image = 0;
    let mut own = 0;
    for (ny, sy) in rows {
        for (nx, sx) in cols {
            shifts[image] = [sx, sy];
            if image == 4 {
                own = len;
            }
            len = scratch.add(len, gas.cells, gas.cells.index(nx, ny), image as u8);
            image += 1;
        }
    }
    // The disk itself needs no contact time: the last candidate takes
    // its place.
    debug_assert_eq!(scratch.disk[own + me.slot as usize], i as u32);
    len = scratch.remove(len, own + me.slot as usize);
    if exclude != u32::MAX
        && let Some(at) = scratch.disk[..len].iter().position(|&k| k == exclude)
    {
        len = scratch.remove(len, at);
    }
    let (disks, now, sigma2) = (gas.disks, gas.now, gas.sigma2);
    // Away from the box's edges no candidate needs a shift.
    let (delay, partner, partner_events, _) =
        if cx.wrapping_sub(1) < k - 2 && cy.wrapping_sub(1) < k - 2 {
            scratch.earliest::<false>(len, disks, me, &shifts, now, sigma2, none)
        } else {
            scratch.earliest::<true>(len, disks, me, &shifts, now, sigma2, none)
        };
    after(now, (delay, partner, partner_events))
}

/// The best collisions of the two disks `i` and `j` of a collision (at the
/// present, their fields `mi` and `mj`), in one pass over the cells around
/// both: the block of 3×3, 3×4 or 4×4 cells that covers both disks' 3×3
/// blocks is gathered once, and each candidate's contact times with both
/// disks are computed side by side. Candidates outside a disk's own 3×3
/// block cannot touch it before one of the two crosses a cell, but their
/// contacts are real ones, so taking the earliest over more disks keeps
/// every prediction valid. A disk with itself has `dr = dv = 0` and never
/// contacts; the two disks are left out of each other's lane: after their
/// collision they cannot touch again in free flight, but round-off
/// (restitution 0, or a graze in which the collision rule exchanged
/// nothing) could give them a contact at once, again and again, with the
/// clock standing still.
///
/// Needs a box at least five cells wide, where the block holds each cell
/// once and only the image of the partner just collided with.
#[inline]
pub(super) fn predict_colliders(
    gas: Gas<'_>,
    scratch: &mut Scratch,
    (i, mi): (usize, &Mover),
    (j, mj): (usize, &Mover),
) -> (Payload, Payload) {
    let cells = gas.cells;
    let k = cells.per_side();
    debug_assert!(k >= 5);
    let l = gas.side;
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
    let mut len = 0;
    let interior = cx >= 2 && cy >= 2 && cx + 2 < k && cy + 2 < k;
    let (disks, now, sigma2) = (gas.disks, gas.now, gas.sigma2);
    // Away from the edges j's shift is 0 (both disks are interior).
    let pair = Pair {
        a: mi,
        b: mj,
        ids: [i as u32, j as u32],
        b_shift: [jsx, jsy],
    };
    let (a, b) = if interior {
        let corner = cells.index((cx as isize + x0) as usize, (cy as isize + y0) as usize);
        let width = (x1 - x0 + 1) as usize;
        for row in 0..(y1 - y0 + 1) as usize {
            for col in 0..width {
                len = scratch.add(len, cells, corner + row * k + col, 0);
            }
        }
        scratch.earliest_pair::<false>(len, disks, &pair, &[[0.0; 2]; 16], now, sigma2)
    } else {
        let mut shifts = [[0.0; 2]; 16];
        let mut image = 0;
        for oy in y0..=y1 {
            let (ny, sy) = cells.neighbour(cy, oy);
            for ox in x0..=x1 {
                let (nx, sx) = cells.neighbour(cx, ox);
                shifts[image] = [sx, sy];
                len = scratch.add(len, cells, cells.index(nx, ny), image as u8);
                image += 1;
            }
        }
        scratch.earliest_pair::<true>(len, disks, &pair, &shifts, now, sigma2)
    };
    (after(now, a), after(now, b))
}

/// After disk `me` crossed into cell `cell` along `axis` (direction
/// `step`, ±1) with its velocity unchanged: its best contact among the
/// three cells that came into reach, if earlier than the one it had,
/// `best` (whose time bounds the contacts of every neighbour that kept its
/// velocity, even when its partner has moved on since). Keeps `best`'s
/// time bit for bit when nothing beats it (`now + (t − now)` can be an ulp
/// off `t`).
#[inline(always)]
pub(super) fn scan_ahead(
    gas: Gas<'_>,
    scratch: &mut Scratch,
    me: &Mover,
    (axis, step): (usize, isize),
    best: Payload,
) -> Payload {
    let cells = gas.cells;
    let other = 1 - axis;
    let cell = [me.cell[0] as usize, me.cell[1] as usize];
    let (ahead, ahead_shift) = cells.neighbour(cell[axis], step);
    // Three of the nine shifts are used.
    let mut shifts = [[0.0; 2]; 9];
    let mut len = 0;
    for (image, o) in (-1..=1).enumerate() {
        let (side, side_shift) = cells.neighbour(cell[other], o);
        let mut c = [0; 2];
        c[axis] = ahead;
        c[other] = side;
        shifts[image][axis] = ahead_shift;
        shifts[image][other] = side_shift;
        len = scratch.add(len, cells, cells.index(c[0], c[1]), image as u8);
    }
    let now = gas.now;
    let bound = (best.collision - now, best.partner, best.partner_events);
    let (delay, partner, partner_events, found) =
        scratch.earliest::<true>(len, gas.disks, me, &shifts, now, gas.sigma2, bound);
    Payload {
        collision: select(found, now + delay, best.collision),
        partner,
        partner_events,
    }
}

/// Offers every pair of disks within reach (all at the present) to both
/// disks' `predictions`, each pair once: a cell's own pairs, then its disks
/// against the four cells of the half stencil (right, upper right, up,
/// upper left) gathered into one list with their periodic shifts, one loop
/// per disk instead of four of varying length. Empty cells are skipped
/// (0.44 disks per cell on average at ν = 0.34, fewer in the voids
/// between clusters).
pub(super) fn predict_everyone(gas: Gas<'_>, predictions: &mut [Prediction]) {
    const HALF: [(isize, isize); 4] = [(1, 0), (1, 1), (0, 1), (-1, 1)];
    let (cells, disks, now, sigma2) = (gas.cells, gas.disks, gas.now, gas.sigma2);
    let k = cells.per_side();
    let mut others = Scratch::default();
    for cy in 0..k {
        for cx in 0..k {
            let members = cells.members(cells.index(cx, cy));
            if members.is_empty() {
                continue;
            }
            for (a, &i) in members.iter().enumerate() {
                for &j in &members[a + 1..] {
                    offer_pair(disks, predictions, i, j, [0.0, 0.0], now, sigma2);
                }
            }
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
                    offer_pair(disks, predictions, i, j, shift, now, sigma2);
                }
            }
        }
    }
}
