//! What the event loop can tell an observer of each event it processes:
//! the record a study of the events' order and places reads (which disks,
//! which cells, when). The plain loop tells no one, at no cost.

/// The kind of an event the loop processed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// Two disks collided.
    Collision,
    /// A prediction whose partner had changed velocity reached the top of
    /// the queue: the disk predicted afresh.
    Stale,
    /// A disk crossed into a neighbouring cell.
    CellCrossing,
    /// The driving kicked every disk.
    Kick,
}

/// One processed event: its time, its disks by identity and their cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRecord {
    /// Time of the event, s.
    pub time: f64,
    /// What happened.
    pub kind: EventKind,
    /// The disk whose prediction came to the top (identity; `u32::MAX` for
    /// a kick).
    pub disk: u32,
    /// Its partner in a collision (identity; otherwise `disk`).
    pub partner: u32,
    /// Column and row of `disk`'s cell (before a crossing).
    pub cell: [u16; 2],
    /// Column and row of the partner's cell in a collision, of the cell
    /// entered in a crossing, otherwise `cell`.
    pub other_cell: [u16; 2],
}

/// An observer of the events [`super::Simulation::advance_observed`]
/// processes.
pub trait EventSink {
    /// Whether the loop makes records for this sink at all (the unit sink
    /// `()` says no, and the loop then compiles to the plain one).
    const WANTS_RECORDS: bool = true;
    /// Called after each event is processed.
    fn event(&mut self, record: &EventRecord);
}

/// No observer: the plain event loop.
impl EventSink for () {
    const WANTS_RECORDS: bool = false;
    #[inline(always)]
    fn event(&mut self, _: &EventRecord) {}
}

/// Records every event.
impl EventSink for Vec<EventRecord> {
    fn event(&mut self, record: &EventRecord) {
        self.push(*record);
    }
}
