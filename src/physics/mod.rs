//! The physics core: parameters, initial state, two-disk kinematics,
//! driving, the event-driven engine and mean-field theory. No graphics,
//! no I/O.

pub mod cells;
pub mod contact;
pub mod disk;
pub mod driving;
pub mod engine;
pub mod initial;
pub mod live;
pub mod monte_carlo;
mod neighbours;
pub mod params;
pub mod queue;
pub mod settings;
pub mod soft_disks;
pub mod state;
pub mod tallies;
pub mod theory;

pub use disk::{Disk, Geometry};
pub use engine::{EngineError, Simulation};
pub use params::{PRESETS, Params, Preset};
pub use state::GasState;
pub use tallies::{EventCounts, Tallies};
