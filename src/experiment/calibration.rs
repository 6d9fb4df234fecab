//! The stationarity test calibrated on a gas that is stationary by
//! construction: elastic hard disks without driving keep their energy
//! exactly, and the number of collisions in each sample interval is a
//! stationary series with the correlations of real dynamics (sound modes,
//! long-time tails). A long run is cut into windows; the share of windows
//! the test flags is its false-alarm rate on real data, and a linear drift
//! added to the same windows gives its detection rate
//! ([`crate::analysis::stationarity::calibration`] does the same on
//! synthetic series).

use serde::Serialize;

use super::run::{Progress, RunError, run};
use crate::analysis::autocorrelation_time::integrated_time;
use crate::analysis::stationarity::calibration::{CalibrationRow, Described, rows_from};
use crate::physics::Params;

/// The elastic gas of the calibration and how its run is cut.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ElasticCalibration {
    /// The run: N = 1089 elastic disks at ν = 0.34, T = 1, no driving.
    pub params: Params,
    /// Windows the run is cut into.
    pub windows: usize,
    /// Samples (sample intervals) per window.
    pub samples_per_window: usize,
    /// Integrated autocorrelation time of the collision count per
    /// interval over the whole run, in samples.
    pub tau_int_samples: f64,
    /// The rows: false alarms and detections over the windows.
    pub rows: Vec<CalibrationRow>,
    /// Wall-clock seconds of the run.
    pub wall_s: f64,
}

/// Runs the elastic gas for `windows` windows of `samples_per_window`
/// sample intervals of `sample` s each, and judges every window.
pub fn elastic_gas(
    windows: usize,
    samples_per_window: usize,
    sample: f64,
    progress: &mut dyn FnMut(Progress),
) -> Result<ElasticCalibration, RunError> {
    let t_end = sample * (windows * samples_per_window) as f64;
    let params = Params {
        r: 1.0,
        h_dr: 0.0,
        t_end,
        sample: Some(sample),
        t0: Some(1.0),
        ..Params::default()
    };
    let out = run(&params, progress)?;
    let counts: Vec<f64> = out
        .trace
        .windows(2)
        .map(|w| (w[1].collisions - w[0].collisions) as f64)
        .collect();
    let tau = integrated_time(&counts).map_or(f64::NAN, |a| a.tau);
    let n = samples_per_window;
    let describe = Described {
        process: "elastic gas",
        tau_over_length: tau / n as f64,
        tau_int_over_length: tau / n as f64,
    };
    let rows = rows_from(describe, windows, |k, _| {
        counts[k * n..(k + 1) * n].to_vec()
    });
    Ok(ElasticCalibration {
        params: out.report.params,
        windows,
        samples_per_window,
        tau_int_samples: tau,
        rows,
        wall_s: out.report.wall_s,
    })
}
