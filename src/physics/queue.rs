//! The event queue: each disk's next event time, earliest first, in a
//! calendar of buckets with O(1) cost per update (after G. Paul, J. Comput.
//! Phys. 221, 615 (2007)).
//!
//! Time is cut into a *year* of `B` buckets of equal width, each a doubly
//! linked list threaded through one node per disk; a node also carries the
//! disk's predicted collision ([`Payload`]), so that the event at the top
//! of the queue comes with its prediction in the same cache line. An
//! update unlinks the disk's node from its bucket and links it at the head
//! of the bucket its new time falls in, or of the *far* list beyond the
//! year: nothing is searched or moved. Each list starts at a head word of
//! its own and ends at a shared end node, and a node records the word that
//! links to it, so that linking and unlinking need no branches (whose
//! outcomes, list end or not, the processor cannot predict). The
//! earliest event is found by scanning the current bucket, which holds
//! about [`PER_BUCKET`] events. When the year is used up,
//! the far list is spread over a new year whose bucket width is re-tuned to
//! the measured event rate, so the buckets stay that full whether the gas is
//! hot, cold or cooling (Haff's law) and after the rate jumps (kicks).
//!
//! Why not a heap: after an event a disk's new time is usually far in the
//! future, and a heap of N disks moves it through log N levels, each a
//! dependent load; the 4-ary heap this replaced spent some 250 instructions
//! per update, a quarter of the engine's instructions at N = 11025, and the
//! engine is 17% faster per collision without it (docs/performance.md).
//!
//! **Exact order.** A time's bucket is `floor((t - base) / width)`, computed
//! in floating point by one subtraction and one multiplication by a positive
//! constant, both monotone: a later time never lands in an earlier bucket,
//! so the minimum of the current bucket is the earliest time of the whole
//! queue, not only up to round-off. Times that map to the current bucket or
//! before go into the current bucket. `base` and `width` change only between
//! years, when every bucket is empty. Ties go to the first disk in the
//! bucket's list; the same updates give the same order.

/// Target number of events per bucket.
const PER_BUCKET: f64 = 2.0;
/// Buckets per disk (rounded up to a power of two).
const BUCKETS_PER_DISK: usize = 2;
/// `prev` of a disk without event (time ∞), in no list.
const UNQUEUED: u32 = u32::MAX;

/// Words (u32) per node.
const NODE_WORDS: usize = 8;
/// Word offsets in a node: the event time (two words), the word that links
/// to this node (the `NEXT` word of the node before, or a list's head),
/// the next node, and the prediction carried along (collision time, two
/// words; partner; partner's event count).
const TIME: usize = 0;
const PREV: usize = 2;
const NEXT: usize = 3;
const COLLISION: usize = 4;
const PARTNER: usize = 6;
const PARTNER_EVENTS: usize = 7;

/// What a disk's queue entry carries besides its time: its best predicted
/// collision. The queue only stores it, next to the time it sorts by, so
/// that the event at the top comes with its prediction in the same cache
/// line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// Absolute time of the predicted collision, s (∞: none).
    pub collision: f64,
    /// Collision partner (`u32::MAX`: none).
    pub partner: u32,
    /// The partner's event count when the prediction was made.
    pub partner_events: u32,
}

/// Each disk's next event time, earliest first, with its [`Payload`].
///
/// Storage is one array of 32-bit words: a node of [`NODE_WORDS`] words
/// per disk, one end node, then **one word per list head** (the first
/// node's index). A node's `PREV` is the index of the *word* that links to
/// it, a head or another node's `NEXT`, so unlinking writes through it
/// without asking which of the two it is (no branch), and the heads take a
/// quarter of the memory that whole head nodes would.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct EventQueue {
    /// Nodes `0..n` (disks) and `n` (the end node every list ends at),
    /// then the heads of the `B` buckets and of the far list.
    words: Vec<u32>,
    /// Disks.
    n: usize,
    /// Buckets per year, `B`.
    buckets: usize,
    /// Start of the current year, s.
    base: f64,
    /// Bucket width, s.
    width: f64,
    /// `1 / width`, s⁻¹.
    inv_width: f64,
    /// The bucket being drained.
    current: usize,
    /// Disks in the buckets (not the far list).
    in_buckets: usize,
    /// Peeks this year (about the events taken from it; for the width).
    year_events: u64,
    /// Nothing is queued: the next update starts a new year at its time.
    exhausted: bool,
}

impl Default for EventQueue {
    fn default() -> Self {
        EventQueue::build(&[], &[], 0.0)
    }
}

impl EventQueue {
    /// A queue holding disk `i` with key `times[i]` (s, none earlier than
    /// `now`; ∞ for a disk without event) and payload `payloads[i]`, in O(N).
    pub fn build(times: &[f64], payloads: &[Payload], now: f64) -> Self {
        let mut q = EventQueue {
            words: Vec::new(),
            n: 0,
            buckets: 0,
            base: now,
            width: 1.0,
            inv_width: 1.0,
            current: 0,
            in_buckets: 0,
            year_events: 0,
            exhausted: false,
        };
        q.rebuild(times, payloads, now);
        q
    }

    /// Empties the queue and fills it as [`EventQueue::build`] does,
    /// reusing its memory.
    pub fn rebuild(&mut self, times: &[f64], payloads: &[Payload], now: f64) {
        assert_eq!(times.len(), payloads.len());
        self.rebuild_with(times.len(), now, |i| (times[i], payloads[i]));
    }

    /// [`EventQueue::rebuild`] for `n` disks whose times and payloads
    /// `entry(i)` gives (asked twice per disk), without lists of them.
    pub fn rebuild_with(&mut self, n: usize, now: f64, entry: impl Fn(usize) -> (f64, Payload)) {
        self.n = n;
        self.buckets = (BUCKETS_PER_DISK * self.n).max(1).next_power_of_two();
        assert!(self.buckets <= 1 << 28, "too many disks for the queue");
        let end = self.end();
        self.words.clear();
        self.words
            .resize((self.n + 1) * NODE_WORDS + self.buckets + 1, end);
        for i in 0..=self.n {
            self.words[i * NODE_WORDS + PREV] = UNQUEUED;
        }
        self.in_buckets = 0;
        // Event rate ≈ Σ 1 / (mean wait of a disk) ≈ count / mean residual.
        let (mut count, mut sum) = (0usize, 0.0);
        for i in 0..n {
            let t = entry(i).0;
            if t.is_finite() {
                count += 1;
                sum += t - now;
            }
        }
        let width = if count > 0 && sum > 0.0 {
            PER_BUCKET * sum / (count as f64 * count as f64)
        } else {
            1.0
        };
        self.start_year(now, width);
        for i in 0..n {
            let (t, p) = entry(i);
            self.set_payload(i, &p);
            self.link(i as u32, t);
        }
        self.exhausted = self.in_buckets == 0 && self.words[self.far_head()] == end;
    }

    /// Word of bucket `b`'s head.
    #[inline(always)]
    fn head(&self, b: usize) -> usize {
        (self.n + 1) * NODE_WORDS + b
    }

    /// Word of the far list's head.
    #[inline(always)]
    fn far_head(&self) -> usize {
        self.head(self.buckets)
    }

    /// The node every list ends at.
    #[inline(always)]
    fn end(&self) -> u32 {
        self.n as u32
    }

    /// Word `w` of node `k`.
    #[inline(always)]
    fn word(k: u32, w: usize) -> usize {
        k as usize * NODE_WORDS + w
    }

    /// The words of node `k` (one bounds check for all of them).
    #[inline(always)]
    fn node(&self, k: u32) -> &[u32; NODE_WORDS] {
        let at = k as usize * NODE_WORDS;
        self.words[at..at + NODE_WORDS].try_into().unwrap()
    }

    /// The words of node `k`, to change.
    #[inline(always)]
    fn node_mut(&mut self, k: u32) -> &mut [u32; NODE_WORDS] {
        let at = k as usize * NODE_WORDS;
        (&mut self.words[at..at + NODE_WORDS]).try_into().unwrap()
    }

    /// The f64 stored as two words, low word first.
    #[inline(always)]
    fn join(low: u32, high: u32) -> f64 {
        f64::from_bits(u64::from(low) | (u64::from(high) << 32))
    }

    #[inline(always)]
    fn read_f64(&self, at: usize) -> f64 {
        Self::join(self.words[at], self.words[at + 1])
    }

    #[inline(always)]
    fn write_f64(&mut self, at: usize, x: f64) {
        let bits = x.to_bits();
        self.words[at] = bits as u32;
        self.words[at + 1] = (bits >> 32) as u32;
    }

    /// Event time of disk `i`, s (∞: none).
    #[inline(always)]
    pub fn time(&self, i: usize) -> f64 {
        self.read_f64(Self::word(i as u32, TIME))
    }

    /// The payload stored with disk `i`'s event.
    #[inline(always)]
    pub fn payload(&self, i: usize) -> Payload {
        let k = i as u32;
        Payload {
            collision: self.read_f64(Self::word(k, COLLISION)),
            partner: self.words[Self::word(k, PARTNER)],
            partner_events: self.words[Self::word(k, PARTNER_EVENTS)],
        }
    }

    #[inline(always)]
    fn set_payload(&mut self, i: usize, p: &Payload) {
        let k = i as u32;
        self.write_f64(Self::word(k, COLLISION), p.collision);
        self.words[Self::word(k, PARTNER)] = p.partner;
        self.words[Self::word(k, PARTNER_EVENTS)] = p.partner_events;
    }

    /// The earliest `(time, disk)`, or `(∞, 0)` when no disk has an event
    /// (the tests' [`EventQueue::peek_with`] without prefetching, the
    /// event then counted as taken, as the engine does).
    #[cfg(test)]
    fn peek(&mut self) -> (f64, usize) {
        let top = self.peek_with(|_, _| {});
        self.count_event();
        top
    }

    /// [`EventQueue::peek`], calling `touch(disk, partner)` for the other
    /// disks of the current bucket and the first of the next, whose events
    /// come soon, with their payloads' partners (to prefetch their data).
    #[inline]
    pub fn peek_with(&mut self, mut touch: impl FnMut(usize, u32)) -> (f64, usize) {
        let end = self.end();
        loop {
            let mut k = self.words[self.head(self.current)];
            if k != end {
                if self.current + 1 < self.buckets {
                    let after = self.words[self.head(self.current + 1)];
                    if after != end {
                        touch(after as usize, self.words[Self::word(after, PARTNER)]);
                    }
                }
                // The minimum of the current bucket; the first one met wins ties.
                let mut best = (self.time(k as usize), k);
                k = self.node(k)[NEXT];
                while k != end {
                    let node = self.node(k);
                    touch(k as usize, node[PARTNER]);
                    let t = Self::join(node[TIME], node[TIME + 1]);
                    if t < best.0 {
                        best = (t, k);
                    }
                    k = node[NEXT];
                }
                return (best.0, best.1 as usize);
            }
            if self.in_buckets > 0 {
                self.current += 1;
                debug_assert!(self.current < self.buckets);
            } else if !self.new_year() {
                return (f64::INFINITY, 0);
            }
        }
    }

    /// Counts an event taken from the top of the queue (the width of the
    /// next year is tuned to the events of this one). Counted where an event
    /// is processed, not where the queue is peeked: a peek that finds the
    /// next event beyond a stop (the end of [`crate::physics::Simulation::advance_to`])
    /// takes none, so a run goes the same however it is cut into stretches.
    #[inline]
    pub fn count_event(&mut self) {
        self.year_events += 1;
    }

    /// Sets disk `i`'s next event to time `t` (s, not before the last
    /// time peeked; ∞: none), carrying `payload`.
    #[inline]
    pub fn update(&mut self, i: usize, t: f64, payload: &Payload) {
        debug_assert!(!t.is_nan(), "NaN event time for disk {i}");
        self.unlink(i as u32);
        if self.exhausted && t < f64::INFINITY {
            self.start_year(t, self.width);
        }
        self.set_payload(i, payload);
        self.link(i as u32, t);
    }

    /// The list of finite time `t` in the current year: its bucket, or `B`
    /// (the far list) past the year. One monotone map for linking and
    /// unlinking: the current bucket takes everything up to its end.
    #[inline(always)]
    fn bucket(&self, t: f64) -> usize {
        let x = (t - self.base) * self.inv_width;
        // Bucket numbers fit in 32 bits (`B ≤ 2²⁸`), whose conversions to
        // and from f64 are one instruction each, unlike 64-bit ones.
        if x < (self.current + 1) as u32 as f64 {
            self.current
        } else {
            x.min(self.buckets as u32 as f64) as u32 as usize
        }
    }

    /// Takes disk `i`'s node out of its list.
    #[inline]
    fn unlink(&mut self, i: u32) {
        let node = self.node(i);
        let (prev, next) = (node[PREV], node[NEXT]);
        if prev == UNQUEUED {
            return;
        }
        let time = self.time(i as usize);
        self.words[prev as usize] = next;
        self.node_mut(next)[PREV] = prev;
        // In the far list exactly when `bucket(time)` is `B`: its `x` at or
        // past `B` (then also past the current bucket).
        let far = (time - self.base) * self.inv_width >= self.buckets as u32 as f64;
        self.in_buckets -= (!far) as usize;
        self.node_mut(i)[PREV] = UNQUEUED;
    }

    /// Puts disk `i`'s node (in no list) at the head of the list for time `t`.
    #[inline]
    fn link(&mut self, i: u32, t: f64) {
        self.write_f64(Self::word(i, TIME), t);
        if t == f64::INFINITY {
            self.words[Self::word(i, PREV)] = UNQUEUED;
            return;
        }
        let bucket = self.bucket(t);
        let head = self.head(bucket);
        let next = self.words[head];
        self.words[head] = i;
        self.node_mut(next)[PREV] = Self::word(i, NEXT) as u32;
        let node = self.node_mut(i);
        node[PREV] = head as u32;
        node[NEXT] = next;
        self.in_buckets += (bucket != self.buckets) as usize;
    }

    /// Spreads the far list over a new year; false if it is empty.
    fn new_year(&mut self) -> bool {
        let end = self.end();
        let far_head = self.far_head();
        let mut k = self.words[far_head];
        if k == end {
            self.exhausted = true;
            return false;
        }
        let mut start = f64::INFINITY;
        while k != end {
            start = start.min(self.time(k as usize));
            k = self.words[Self::word(k, NEXT)];
        }
        // The year just ended spanned B widths and gave `year_events`
        // events: re-tune the width to that rate, by at most 8× per year.
        let span = self.buckets as f64 * self.width;
        let ideal = if self.year_events > 0 {
            PER_BUCKET * span / self.year_events as f64
        } else {
            f64::INFINITY
        };
        self.start_year(start, ideal.clamp(self.width / 8.0, self.width * 8.0));
        let mut k = std::mem::replace(&mut self.words[far_head], end);
        while k != end {
            let next = self.words[Self::word(k, NEXT)];
            let t = self.time(k as usize);
            self.link(k, t);
            k = next;
        }
        true
    }

    /// Checks that the queue is one a run could have made, for `n` disks
    /// at time `now` (s): sizes, the year (finite base, positive width,
    /// current bucket in range), every list walked from its head to the
    /// end node without a cycle and each node in the list its time maps
    /// to, with its back link, every disk with a finite time in exactly one
    /// list and none earlier than `now` by more than `tolerance` s, and the
    /// count of the buckets right. A state read from a file passes this
    /// before any event is taken from it.
    pub fn check(&self, n: usize, now: f64, tolerance: f64) -> Result<(), String> {
        let buckets = (BUCKETS_PER_DISK * n).max(1).next_power_of_two();
        if self.n != n || self.buckets != buckets {
            return Err(format!(
                "the event queue is for {} disks in {} buckets, the gas has {n} (expected {buckets} buckets)",
                self.n, self.buckets
            ));
        }
        if self.words.len() != (n + 1) * NODE_WORDS + buckets + 1 {
            return Err(format!(
                "the event queue has {} words, not {}",
                self.words.len(),
                (n + 1) * NODE_WORDS + buckets + 1
            ));
        }
        let year = self.base.is_finite() && self.width.is_finite() && self.width > 0.0;
        if !year || self.inv_width != 1.0 / self.width || self.current >= buckets {
            return Err(format!(
                "the event queue's year is not one a run makes (base {} s, width {} s, bucket {})",
                self.base, self.width, self.current
            ));
        }
        let end = self.end();
        let mut seen = vec![false; n];
        let mut in_buckets = 0;
        for list in 0..=buckets {
            let mut link = self.head(list);
            let mut k = self.words[link];
            while k != end {
                let i = k as usize;
                if i > n || seen.get(i).copied().unwrap_or(true) {
                    return Err(format!(
                        "the event queue's list {list} links to node {k} twice or out of range"
                    ));
                }
                seen[i] = true;
                let t = self.time(i);
                if self.words[Self::word(k, PREV)] as usize != link {
                    return Err(format!("disk {i}'s queue node has a wrong back link"));
                }
                if !t.is_finite() || t < now - tolerance || self.bucket(t) != list {
                    return Err(format!(
                        "disk {i}'s event time {t} s does not belong in queue list {list} at t = {now} s"
                    ));
                }
                in_buckets += (list != buckets) as usize;
                link = Self::word(k, NEXT);
                k = self.words[link];
            }
        }
        for (i, seen) in seen.iter().enumerate() {
            let t = self.time(i);
            let listed = self.words[Self::word(i as u32, PREV)] != UNQUEUED;
            if !seen && (t != f64::INFINITY || listed) {
                return Err(format!(
                    "disk {i}'s event (time {t} s) is in no list of the event queue"
                ));
            }
            let partner = self.payload(i).partner;
            if partner != u32::MAX && partner as usize >= n {
                return Err(format!(
                    "disk {i}'s predicted partner {partner} is not a disk"
                ));
            }
            // a collision has a time and a partner; none is (∞, none, 0)
            let p = self.payload(i);
            let none = p.collision == f64::INFINITY && partner == u32::MAX && p.partner_events == 0;
            let collision = p.collision.is_finite() && partner != u32::MAX;
            if !(none || collision) {
                return Err(format!(
                    "disk {i}'s predicted collision at {} s (partner {partner}, its event {}) \
                     has no partner or no time",
                    p.collision, p.partner_events
                ));
            }
        }
        if in_buckets != self.in_buckets {
            return Err(format!(
                "the event queue counts {} events in its buckets and holds {in_buckets}",
                self.in_buckets
            ));
        }
        // a queue found empty stays so until an event is queued
        let queued = seen.iter().filter(|&&s| s).count();
        if self.exhausted && queued > 0 {
            return Err(format!(
                "the event queue is marked empty and holds {queued} events"
            ));
        }
        Ok(())
    }

    /// Starts an empty year at `base` (s) with buckets `width` wide (s).
    fn start_year(&mut self, base: f64, width: f64) {
        debug_assert!(self.in_buckets == 0);
        // A width so small that its inverse overflows would map times to NaN.
        let width = if width.is_finite() && width >= f64::MIN_POSITIVE {
            width
        } else {
            1.0
        };
        self.base = base;
        self.width = width;
        self.inv_width = 1.0 / width;
        self.current = 0;
        self.year_events = 0;
        self.exhausted = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// A payload that names its disk and time, to check it travels along.
    fn tag(i: usize, t: f64) -> Payload {
        Payload {
            collision: t,
            partner: i as u32,
            partner_events: 7,
        }
    }

    fn queue(keys: &[f64]) -> EventQueue {
        let payloads: Vec<Payload> = keys.iter().enumerate().map(|(i, &t)| tag(i, t)).collect();
        EventQueue::build(keys, &payloads, 0.0)
    }

    fn set(q: &mut EventQueue, i: usize, t: f64) {
        q.update(i, t, &tag(i, t));
    }

    /// Pops in exact order under random updates, over rates that change by
    /// orders of magnitude (re-tuned widths, far lists, empty years).
    #[test]
    fn pops_in_order_under_random_updates() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        let n = 500;
        let mut keys: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
        let mut q = queue(&keys);
        let mut now = 0.0;
        let mut years = 0;
        let mut last_base = q.base;
        for step in 0..200_000 {
            // the scale of waiting times drifts over six decades and back
            let scale = 10f64.powf(3.0 * ((step as f64) * 1e-4).sin());
            let (t, i) = q.peek();
            let min = keys.iter().cloned().fold(f64::INFINITY, f64::min);
            assert_eq!(t, min, "step {step}");
            assert_eq!(keys[i], t);
            assert_eq!(q.payload(i), tag(i, t));
            assert_eq!(q.time(i), t);
            assert!(t >= now);
            now = t;
            if q.base != last_base {
                years += 1;
                last_base = q.base;
            }
            // move the top and one random disk, sometimes to no event
            keys[i] = now + scale * rng.random::<f64>().powi(3);
            set(&mut q, i, keys[i]);
            let j = rng.random_range(0..n);
            keys[j] = if rng.random::<f64>() < 0.01 {
                f64::INFINITY
            } else {
                now + scale * 2.0 * rng.random::<f64>()
            };
            set(&mut q, j, keys[j]);
        }
        assert!(years > 20, "only {years} years: the far list went untested");
    }

    #[test]
    fn a_queue_a_run_made_passes_its_check_and_a_damaged_one_does_not() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let keys: Vec<f64> = (0..200).map(|_| rng.random_range(0.0..10.0)).collect();
        let mut q = queue(&keys);
        let mut now = 0.0;
        for _ in 0..500 {
            let (t, i) = q.peek();
            now = t;
            set(&mut q, i, t + rng.random_range(0.0..5.0));
        }
        q.check(200, now, 0.0).unwrap();
        assert!(q.check(201, now, 0.0).is_err());
        // a cycle, a wrong time, a partner out of range
        let mut cyc = q.clone();
        let head = cyc.words[cyc.head(cyc.current)];
        if head != cyc.end() {
            cyc.words[EventQueue::word(head, NEXT)] = head;
            assert!(cyc.check(200, now, 0.0).is_err());
        }
        let mut late = q.clone();
        late.write_f64(EventQueue::word(0, TIME), f64::NAN);
        assert!(late.check(200, now, 0.0).is_err());
        let mut partner = q.clone();
        partner.words[EventQueue::word(5, PARTNER)] = 900;
        assert!(
            partner
                .check(200, now, 0.0)
                .unwrap_err()
                .contains("partner")
        );
    }

    #[test]
    fn infinite_keys_never_pop() {
        let mut q = queue(&[f64::INFINITY, 1.0, f64::INFINITY]);
        assert_eq!(q.peek(), (1.0, 1));
        set(&mut q, 1, f64::INFINITY);
        assert!(q.peek().0.is_infinite());
        // an exhausted queue starts afresh at the next update
        set(&mut q, 2, 1.5);
        assert_eq!(q.peek(), (1.5, 2));
        set(&mut q, 0, 1.5);
        set(&mut q, 2, 7.0);
        assert_eq!(q.peek(), (1.5, 0));
        let mut empty = queue(&[f64::INFINITY; 4]);
        assert!(empty.peek().0.is_infinite());
        set(&mut empty, 3, 1e9);
        assert_eq!(empty.peek(), (1e9, 3));
    }

    #[test]
    fn equal_times_and_repeated_updates() {
        let mut q = queue(&[2.0, 2.0, 2.0]);
        let mut seen = Vec::new();
        for _ in 0..3 {
            let (t, i) = q.peek();
            assert_eq!(t, 2.0);
            seen.push(i);
            set(&mut q, i, 3.0);
        }
        seen.sort();
        assert_eq!(seen, [0, 1, 2]);
        set(&mut q, 0, 3.5);
        set(&mut q, 0, 3.0);
        let (t, i) = q.peek();
        assert_eq!(t, 3.0);
        set(&mut q, i, 10.0);
        let (t2, i2) = q.peek();
        assert_eq!(t2, 3.0);
        assert_ne!(i2, i);
    }
}
