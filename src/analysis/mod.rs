//! Statistics on plain numbers, with no knowledge of the simulation:
//! block-averaged errors, histograms and moments, goodness-of-fit tests.

pub mod blocking;
pub mod goodness;
pub mod histogram;
