//! The interactive visualizer: a window (winit) in which the disk renderer
//! draws the live gas and egui draws the controls and plots over it, fed by
//! the simulation thread.

pub mod gas_view;
pub mod graphics;
pub mod mailbox;
pub mod plots;
pub mod recorder;
pub mod session;
pub mod simulation_thread;
pub mod snapshot;
pub mod ui;
pub mod window;
pub mod worker;
