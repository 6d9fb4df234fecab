//! The disks stored again in the order of their cells: memory locality
//! that changes no number of the run.

use super::{REORDER_COLLISIONS_PER_DISK, Simulation};
use crate::physics::neighbours::Prediction;
use crate::physics::queue::Payload;

impl Simulation {
    /// Stores the disks again in the order of their cells (along the Z
    /// curve of the cells, each cell's members in slot order), so that the
    /// disks an event reads lie together in memory. Nothing else changes:
    /// each disk keeps its own time, position and prediction, the queue
    /// keeps every event time (its entries move with their disks, their
    /// partners renamed), and the gas goes on bit for bit as it would have
    /// without (a permutation, no arithmetic; only sums over all disks in
    /// storage order, the kinetic energy a kick's tallies start from, round
    /// differently).
    pub(super) fn reorder(&mut self) {
        let n = self.disks.len();
        self.reorder_at = self.tallies.counts.collisions + REORDER_COLLISIONS_PER_DISK * n as u64;
        let order = self.cells.renumber();
        debug_assert_eq!(order.len(), n);
        // each disk's queue entry, its partner by identity (the working
        // space of `predict_all`: `crossing` holds the entry's time)
        let mut entries = std::mem::take(&mut self.pending);
        entries.clear();
        entries.reserve_exact(n);
        for place in 0..n {
            let p = self.queue.payload(place);
            let partner = match p.partner {
                u32::MAX => u32::MAX,
                j => self.identity[j as usize],
            };
            entries.push(Prediction {
                collision: p.collision,
                crossing: self.queue.time(place),
                partner,
                partner_events: p.partner_events,
            });
        }
        // in place, cycle by cycle (no second copy of the disks at 10⁶)
        let mut done = vec![false; n];
        for start in 0..n {
            if done[start] {
                continue;
            }
            let (disk, id) = (self.disks[start], self.identity[start]);
            let mut k = start;
            loop {
                done[k] = true;
                let from = order[k] as usize;
                if from == start {
                    self.disks[k] = disk;
                    self.identity[k] = id;
                    break;
                }
                self.disks[k] = self.disks[from];
                self.identity[k] = self.identity[from];
                k = from;
            }
        }
        for (place, &id) in self.identity.iter().enumerate() {
            self.storage[id as usize] = place as u32;
        }
        let storage = &self.storage;
        self.queue.rebuild_with(n, self.time, |place| {
            let e = &entries[order[place] as usize];
            let partner = match e.partner {
                u32::MAX => u32::MAX,
                id => storage[id as usize],
            };
            (
                e.crossing,
                Payload {
                    collision: e.collision,
                    partner,
                    partner_events: e.partner_events,
                },
            )
        });
        self.pending = entries;
        self.tallies.counts.reorders += 1;
    }
}
