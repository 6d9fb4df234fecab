//! Experiments built on the physics core and the analysis layer: the
//! paper's run protocol and its driver, the measurements of a finished run,
//! and the files they write.

pub mod calibration;
pub mod checkpoint;
pub mod dynamics;
pub mod files;
pub mod gsd;
pub mod live_gas;
pub mod live_window;
pub mod report;
pub mod run;
pub mod runaway;
pub mod soft_run;
pub mod timeline;
pub mod tradeoff;
pub mod trajectory;
