//! Statistics on plain numbers, with no knowledge of the simulation:
//! block-averaged errors, histograms and moments, goodness-of-fit tests,
//! and the local structure of point configurations.

pub mod blocking;
pub mod fit;
pub mod goodness;
pub mod histogram;
pub mod stationarity;
pub mod structure;
