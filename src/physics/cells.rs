//! The cell list: the periodic box cut into `k × k` square cells of side at
//! least one disk diameter, so that a disk can only touch disks in its own
//! cell and the eight around it.
//!
//! A disk's cell is changed only by its cell-crossing event, never computed
//! from its position, so round-off in positions cannot make the list
//! inconsistent with the event queue.

/// Most cells per box side.
pub const MAX_PER_SIDE: usize = u16::MAX as usize;

/// Cells of the periodic box and the disks in each.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct CellGrid {
    /// Cells per side, at least 3.
    per_side: usize,
    /// Side of one cell, m.
    cell_side: f64,
    /// Box side, m.
    side: f64,
    /// Most disks a cell can hold without overlaps beyond 10% of a diameter.
    capacity: usize,
    /// Cell boundaries along either axis, m: `c × cell_side` for the lower
    /// edge of column/row `c`, and the box side last (`per_side + 1`
    /// values, a table so that a crossing time needs no conversion).
    edges: Vec<f64>,
    /// `per_side² × (1 + capacity)` words: a count, then the disk indices.
    slots: Vec<u32>,
}

impl CellGrid {
    /// A grid for a box of side `side` (m) and disks of diameter `sigma` (m).
    /// Cells are made a hair wider than `sigma` so that round-off in a
    /// position cannot hide a contact two cells away; the box must be at
    /// least three cells wide.
    pub fn new(side: f64, sigma: f64) -> Self {
        // At most 65535 cells per side: the engine keeps a disk's cell
        // coordinates in 16 bits (cells may be wider than a diameter).
        let per_side = ((side / (sigma * (1.0 + 1e-9))).floor() as usize).clamp(1, MAX_PER_SIDE);
        assert!(
            per_side >= 3,
            "box of {side} m holds fewer than 3 cells of {sigma} m"
        );
        let cell_side = side / per_side as f64;
        // Pigeonhole: a square split into k×k sub-squares whose diagonal is
        // under 0.9 σ holds at most k² disks that overlap by less than 10%.
        let k = (cell_side * std::f64::consts::SQRT_2 / (0.9 * sigma)).floor() as usize + 1;
        let capacity = k * k;
        CellGrid {
            per_side,
            cell_side,
            side,
            capacity,
            edges: (0..=per_side)
                .map(|c| {
                    if c == per_side {
                        side
                    } else {
                        c as f64 * cell_side
                    }
                })
                .collect(),
            slots: vec![0; per_side * per_side * (1 + capacity)],
        }
    }

    /// Cells per side.
    pub fn per_side(&self) -> usize {
        self.per_side
    }

    /// Side of one cell, m.
    pub fn cell_side(&self) -> f64 {
        self.cell_side
    }

    /// Capacity of one cell.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Cell coordinates `(cx, cy)` holding the point `(x, y)`; the point is
    /// wrapped into the box first.
    pub fn locate(&self, x: f64, y: f64) -> (usize, usize) {
        let c = |v: f64| {
            let w = v.rem_euclid(self.side);
            ((w / self.cell_side) as usize).min(self.per_side - 1)
        };
        (c(x), c(y))
    }

    /// Checks that this is the grid [`CellGrid::new`] makes for a box of
    /// side `side` and disks of diameter `sigma` (m), with no cell holding
    /// more than its capacity: the part of a state read from a file that
    /// the neighbour scans index with.
    pub fn check(&self, side: f64, sigma: f64) -> Result<(), String> {
        let fresh = CellGrid::new(side, sigma);
        if self.per_side != fresh.per_side
            || self.cell_side != fresh.cell_side
            || self.side != fresh.side
            || self.capacity != fresh.capacity
            || self.edges != fresh.edges
            || self.slots.len() != fresh.slots.len()
        {
            return Err(format!(
                "the cell grid ({} cells per side of {} m) is not the one for a box of {side} m                  and disks of {sigma} m ({} cells of {} m)",
                self.per_side, self.cell_side, fresh.per_side, fresh.cell_side
            ));
        }
        let cells = self.per_side * self.per_side;
        for c in 0..cells {
            let count = self.slots[c * (1 + self.capacity)] as usize;
            if count > self.capacity {
                return Err(format!(
                    "cell {c} holds {count} disks, more than its capacity {}",
                    self.capacity
                ));
            }
        }
        Ok(())
    }

    /// Linear index of cell `(cx, cy)`.
    #[inline]
    pub fn index(&self, cx: usize, cy: usize) -> usize {
        cy * self.per_side + cx
    }

    /// Lower and upper boundary along one axis of cell column/row `c`, m.
    /// The last cell ends exactly at the box side.
    #[inline]
    pub fn bounds(&self, c: usize) -> (f64, f64) {
        (self.edges[c], self.edges[c + 1])
    }

    /// The neighbour of column/row `c` at offset `d` (`|d| < per_side`:
    /// −1, 0, 1 around a disk, up to ±2 around a colliding pair), and the
    /// shift (m) to add to a position in it to bring it next to `c` across
    /// the periodic boundary.
    #[inline]
    pub fn neighbour(&self, c: usize, d: isize) -> (usize, f64) {
        let k = self.per_side as isize;
        let n = c as isize + d;
        if n < 0 {
            ((n + k) as usize, -self.side)
        } else if n >= k {
            ((n - k) as usize, self.side)
        } else {
            (n as usize, 0.0)
        }
    }

    /// The columns (or rows) `c - 1`, `c` and `c + 1` around `c`, with
    /// their periodic shifts: [`CellGrid::neighbour`] at the offsets −1, 0
    /// and 1, written out with one comparison each (the 3×3 scan of every
    /// full prediction reads it; calling `neighbour` there measured 6-13%
    /// slower per collision, A/B on two cores at N = 11025).
    #[inline(always)]
    pub fn around(&self, c: usize) -> [(usize, f64); 3] {
        let (k, l) = (self.per_side, self.side);
        [
            if c == 0 { (k - 1, -l) } else { (c - 1, 0.0) },
            (c, 0.0),
            if c + 1 == k { (0, l) } else { (c + 1, 0.0) },
        ]
    }

    /// The disks in cell `c`.
    #[inline]
    pub fn members(&self, c: usize) -> &[u32] {
        let base = c * (1 + self.capacity);
        let count = self.slots[base] as usize;
        &self.slots[base + 1..base + 1 + count]
    }

    /// The member count of cell `c` and all its `capacity` slots; the slots
    /// past the count hold leftovers and must not be read as members. For
    /// copying whole cells without a loop whose length varies.
    #[inline]
    pub fn slots(&self, c: usize) -> (usize, &[u32]) {
        let base = c * (1 + self.capacity);
        (
            self.slots[base] as usize,
            &self.slots[base + 1..base + 1 + self.capacity],
        )
    }

    /// Adds disk `i` to cell `c` and returns its slot there. Panics if the
    /// cell is full, which only disks overlapping by more than 10% of a
    /// diameter can cause.
    #[inline]
    pub fn insert(&mut self, c: usize, i: u32) -> u8 {
        let base = c * (1 + self.capacity);
        let count = self.slots[base] as usize;
        assert!(
            count < self.capacity,
            "cell {c} already holds {count} disks: disks overlap by more than 10% of a diameter"
        );
        self.slots[base + 1 + count] = i;
        self.slots[base] = count as u32 + 1;
        count as u8
    }

    /// Renumbers the disks cell by cell, the cells along the Z (Morton)
    /// curve of their coordinates and each cell's members in slot order:
    /// they become disks 0, 1, 2, ...; each member is overwritten with its
    /// new number (its slot stays). Returns the old number of each new one,
    /// so that disks that can touch are stored close together (a 3×3
    /// block of cells lies mostly within a few neighbouring stretches of
    /// the curve; measured 7% faster per collision than rows at
    /// N = 102400).
    pub fn renumber(&mut self) -> Vec<u32> {
        let stride = 1 + self.capacity;
        let mut order = Vec::new();
        // cells along the Z (Morton) curve of their coordinates
        let k = self.per_side;
        let bits = usize::BITS - (k - 1).leading_zeros();
        // the even bits of z are the column, the odd ones the row
        let compact = |z: usize| -> usize {
            let mut out = 0;
            for b in 0..bits {
                out |= ((z >> (2 * b)) & 1) << b;
            }
            out
        };
        // (walking the whole power-of-two square, under 4 k² points, and
        // leaving out the points outside the grid: no list of cells)
        for z in 0..1usize << (2 * bits) {
            let (cx, cy) = (compact(z), compact(z >> 1));
            if cx >= k || cy >= k {
                continue;
            }
            let base = (cy * k + cx) * stride;
            let count = self.slots[base] as usize;
            for slot in &mut self.slots[base + 1..base + 1 + count] {
                order.push(*slot);
                *slot = (order.len() - 1) as u32;
            }
        }
        order
    }

    /// Removes the disk in slot `slot` of cell `c`, moving the cell's last
    /// member into that slot, and returns the disk now in it (the removed
    /// one if it was the last): its slot has changed to `slot`.
    #[inline]
    pub fn remove(&mut self, c: usize, slot: usize) -> u32 {
        let base = c * (1 + self.capacity);
        let count = self.slots[base] as usize;
        assert!(slot < count, "slot {slot} of a cell of {count} disks");
        let moved = self.slots[base + count];
        self.slots[base + 1 + slot] = moved;
        self.slots[base] = count as u32 - 1;
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_at_least_one_diameter() {
        for side in [3.01, 3.5, 9.999, 10.0, 317.3] {
            let g = CellGrid::new(side, 1.0);
            assert!(g.cell_side() > 1.0);
            assert!(g.per_side() >= 3);
            assert!(g.cell_side() < 4.0 / 3.0 + 1e-9 || g.per_side() == 3);
        }
    }

    #[test]
    fn capacity_bounds_disks_in_a_cell() {
        // cells under sqrt(2) sigma hold at most 4 disks
        let g = CellGrid::new(10.0, 1.0);
        assert_eq!(g.capacity(), 4);
    }

    #[test]
    fn insert_remove_and_wrap() {
        // 10 / 1 with the 1e-9 margin gives 9 cells of side 10/9
        let mut g = CellGrid::new(10.0, 1.0);
        assert_eq!(g.per_side(), 9);
        let c = g.index(8, 0);
        assert_eq!(g.insert(c, 5), 0);
        assert_eq!(g.insert(c, 7), 1);
        assert_eq!(g.insert(c, 9), 2);
        // the last member takes the removed one's slot
        assert_eq!(g.remove(c, 0), 9);
        assert_eq!(g.members(c), &[9, 7]);
        assert_eq!(g.remove(c, 1), 7);
        assert_eq!(g.members(c), &[9]);
        assert_eq!(g.neighbour(8, 1), (0, 10.0));
        assert_eq!(g.neighbour(0, -1), (8, -10.0));
        assert_eq!(g.neighbour(8, 2), (1, 10.0));
        assert_eq!(g.neighbour(1, -2), (8, -10.0));
        assert_eq!(g.neighbour(6, 2), (8, 0.0));
        assert_eq!(g.locate(-0.5, 10.2), (8, 0));
        // the 3-neighbourhood is `neighbour` at −1, 0, 1, at the edges too
        for c in 0..9 {
            let around = g.around(c);
            for (k, d) in (-1..=1).enumerate() {
                assert_eq!(around[k], g.neighbour(c, d), "column {c}, offset {d}");
            }
        }
        assert_eq!(g.bounds(8).1, 10.0);
    }

    #[test]
    fn renumbering_goes_cell_by_cell_and_keeps_slots() {
        let mut g = CellGrid::new(10.0, 1.0);
        let (a, b) = (g.index(3, 2), g.index(0, 1));
        // disks 0..4, scattered over two cells
        for (i, c) in [(0, a), (1, b), (2, a), (3, b)] {
            g.insert(c, i);
        }
        let order = g.renumber();
        // cell b = (0, 1) is at 2 on the Z curve, cell a = (3, 2) at 13
        assert_eq!(order, vec![1, 3, 0, 2]);
        assert_eq!(g.members(b), &[0, 1]);
        assert_eq!(g.members(a), &[2, 3]);
    }
}
