//! The physics core: parameters, initial state, two-disk kinematics,
//! driving, the event-driven engine and mean-field theory. No graphics,
//! no I/O.

pub mod cells;
pub mod contact;
pub mod driving;
pub mod engine;
pub mod initial;
pub mod params;
pub mod queue;
pub mod soft_disks;
pub mod theory;

pub use engine::{Disk, EngineError, EventCounts, Geometry, Simulation, Tallies};
pub use params::{PRESETS, Params, Preset};
