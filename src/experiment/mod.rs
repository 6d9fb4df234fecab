//! Experiments built on the physics core and the analysis layer: the
//! paper's run protocol with its measurements, and the files they write.

pub mod checkpoint;
pub mod files;
pub mod run;
pub mod soft_run;
pub mod tradeoff;
pub mod trajectory;
