//! Statistics on plain numbers, with no knowledge of the simulation:
//! block-averaged errors, histograms and moments, goodness-of-fit tests,
//! the local structure of point configurations, their clusters, time
//! autocorrelations and the integrated autocorrelation time of a series.

pub mod alpha_method;
pub mod autocorrelation_time;
pub mod blocking;
pub mod clusters;
pub mod correlation;
pub mod fit;
pub mod goodness;
pub mod histogram;
pub mod stationarity;
pub mod structure;
