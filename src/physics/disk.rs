//! A disk as the event-driven engine stores it, and the geometry and units
//! of the box it moves in.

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
    pub fn cell(&self) -> (usize, usize) {
        (self.cell[0] as usize, self.cell[1] as usize)
    }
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
