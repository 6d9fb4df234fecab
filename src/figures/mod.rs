//! The paper's measurements, headless: ensembles of independent runs for
//! each figure ([`plan`]), run in parallel and resumable ([`ensemble`]),
//! reduced to data, fits and charts ([`report`], [`plot`]).

pub mod ensemble;
pub mod plan;
pub mod plot;
pub mod report;
pub mod tradeoff_chart;
