//! The event queue: an indexed 4-ary min-heap with exactly one entry per
//! disk, keyed by the time of that disk's next event.
//!
//! One entry per disk (rather than one per predicted event) keeps the heap
//! at N entries however many predictions are made; a prediction that became
//! stale is recognised when it reaches the top by its partner's event count
//! (see `engine`), and costs nothing before that.
//!
//! Four children per node rather than two: after an event the disk's new
//! key is usually far in the future and sinks to the bottom, and a 4-ary
//! heap halves the levels it passes while its four children share one or
//! two cache lines (measured with `granular-gas bench`: 8% fewer ns per
//! collision at N = 11025 and 16% at N = 1089 than the binary heap; a
//! calendar queue was no faster, see docs/performance.md).

/// Children per heap node.
const ARITY: usize = 4;

/// Min-heap of `(time, disk)` with O(log N) `update` of any disk's key.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct EventQueue {
    /// Heap-ordered `(time, disk)` pairs.
    heap: Vec<(f64, u32)>,
    /// `slot[disk]` is the disk's position in `heap`.
    slot: Vec<u32>,
}

impl EventQueue {
    /// A queue holding disk `i` with key `times[i]`, built in O(N).
    pub fn build(times: &[f64]) -> Self {
        let mut q = EventQueue {
            heap: times
                .iter()
                .enumerate()
                .map(|(i, &t)| (t, i as u32))
                .collect(),
            slot: (0..times.len() as u32).collect(),
        };
        if q.heap.len() > 1 {
            for p in (0..=(q.heap.len() - 2) / ARITY).rev() {
                q.sift_down(p);
            }
        }
        q
    }

    /// Number of disks in the queue.
    pub fn len(&self) -> usize {
        self.heap.len()
    }

    /// Whether the queue is empty.
    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }

    /// The earliest `(time, disk)`, or `(∞, 0)` for an empty queue.
    #[inline]
    pub fn peek(&self) -> (f64, usize) {
        match self.heap.first() {
            Some(&(t, i)) => (t, i as usize),
            None => (f64::INFINITY, 0),
        }
    }

    /// The key of disk `i`.
    pub fn key(&self, i: usize) -> f64 {
        self.heap[self.slot[i] as usize].0
    }

    /// Sets the key of disk `i` to `t`.
    #[inline]
    pub fn update(&mut self, i: usize, t: f64) {
        debug_assert!(!t.is_nan(), "NaN event time for disk {i}");
        let p = self.slot[i] as usize;
        let old = self.heap[p].0;
        self.heap[p].0 = t;
        if t < old {
            self.sift_up(p);
        } else {
            self.sift_down(p);
        }
    }

    #[inline]
    fn sift_up(&mut self, mut p: usize) {
        let item = self.heap[p];
        while p > 0 {
            let parent = (p - 1) / ARITY;
            let up = self.heap[parent];
            if up.0 <= item.0 {
                break;
            }
            self.heap[p] = up;
            self.slot[up.1 as usize] = p as u32;
            p = parent;
        }
        self.heap[p] = item;
        self.slot[item.1 as usize] = p as u32;
    }

    #[inline]
    fn sift_down(&mut self, mut p: usize) {
        let n = self.heap.len();
        let item = self.heap[p];
        loop {
            let first = ARITY * p + 1;
            if first >= n {
                break;
            }
            let child = if first + ARITY <= n {
                // All four children exist: a branch-free tournament.
                let h = &self.heap[first..first + ARITY];
                let a = if h[1].0 < h[0].0 { 1 } else { 0 };
                let b = if h[3].0 < h[2].0 { 3 } else { 2 };
                first + if h[b].0 < h[a].0 { b } else { a }
            } else {
                let mut c = first;
                for k in first + 1..n {
                    if self.heap[k].0 < self.heap[c].0 {
                        c = k;
                    }
                }
                c
            };
            let down = self.heap[child];
            if item.0 <= down.0 {
                break;
            }
            self.heap[p] = down;
            self.slot[down.1 as usize] = p as u32;
            p = child;
        }
        self.heap[p] = item;
        self.slot[item.1 as usize] = p as u32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn pops_in_order_under_random_updates() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        let n = 500;
        let mut keys: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
        let mut q = EventQueue::build(&keys);
        for _ in 0..20_000 {
            let (t, i) = q.peek();
            let min = keys.iter().cloned().fold(f64::INFINITY, f64::min);
            assert_eq!(t, min);
            assert_eq!(keys[i], t);
            // move the top and one random disk
            let j = rng.random_range(0..n);
            keys[i] = t + rng.random::<f64>();
            q.update(i, keys[i]);
            keys[j] = rng.random::<f64>() * 2.0;
            q.update(j, keys[j]);
            assert_eq!(q.key(j), keys[j]);
        }
    }

    #[test]
    fn infinite_keys_sink() {
        let mut q = EventQueue::build(&[f64::INFINITY, 1.0, f64::INFINITY]);
        assert_eq!(q.peek(), (1.0, 1));
        q.update(1, f64::INFINITY);
        assert!(q.peek().0.is_infinite());
        q.update(2, 0.5);
        assert_eq!(q.peek(), (0.5, 2));
    }
}
