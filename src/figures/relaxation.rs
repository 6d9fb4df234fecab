//! Relaxation of the temperature to the steady state from `T(0) = 4 T_mf`
//! at δ = 1 (N = 1089), ensemble-averaged, beside the solution of Eq. (3);
//! the fitted rate against the linear mean-field rate `λ = H_dr / 2`.

use std::fmt::Write as _;

use serde_json::json;

use super::ensemble::RunRecord;
use super::plan::{Budget, Point, base, point};
use super::plot::{COLORS, Chart, Panel, Series, finite};
use super::{Figure, Reduced};
use crate::physics::Params;

/// The restitutions.
pub const RESTITUTIONS: [f64; 4] = [0.5, 0.7, 0.9, 0.97];
/// The starting temperature, in units of T_mf.
pub const START: f64 = 4.0;
/// The fit of the rate uses the trace before this time, s.
const FIT_BEFORE: f64 = 5.0;
/// The late plateau (for the steady value of the fit) starts here, s.
const LATE: f64 = 6.0;

/// The relaxation figure.
pub struct Relaxation;

impl Figure for Relaxation {
    fn name(&self) -> &'static str {
        "relaxation"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        RESTITUTIONS
            .into_iter()
            .map(|r| {
                let mut p = Params {
                    r,
                    t_end: 12.0,
                    sample: Some(0.05),
                    transient: Some(6.0),
                    ..base(1089)
                };
                p.t0 = Some(START * p.mean_field().steady_temperature().expect("steady"));
                point(format!("r={r}"), p, b)
            })
            .collect()
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from("r,t,T_over_Tmf_mean,T_over_Tmf_err,mean_field\n");
        let mut rates = Vec::new();
        let mut series = Vec::new();
        let mut fitted = Vec::new();
        let mut eq3 = Vec::new();
        let mut mean_field_rate = f64::NAN;
        for (k, (p, recs)) in runs.iter().enumerate() {
            let mf = p.params.mean_field();
            let t_mf = mf
                .steady_temperature()
                .ok_or("relaxation: no steady state")?;
            let Some(first) = recs.first() else { continue };
            let times: Vec<f64> = first.trace.iter().map(|q| q[0]).collect();
            let mut mean = vec![0.0; times.len()];
            let mut sq = vec![0.0; times.len()];
            for r in recs {
                for (j, q) in r.trace.iter().enumerate().take(times.len()) {
                    mean[j] += q[1] / t_mf / recs.len() as f64;
                    sq[j] += (q[1] / t_mf).powi(2) / recs.len() as f64;
                }
            }
            let ode = mf.solve(p.params.t0.unwrap_or(t_mf), &times);
            let mut pts = Vec::new();
            for j in 0..times.len() {
                let err = ((sq[j] - mean[j] * mean[j]).max(0.0) / recs.len().max(2) as f64).sqrt();
                let _ = writeln!(
                    csv,
                    "{},{},{},{},{}",
                    p.params.r,
                    times[j],
                    mean[j],
                    err,
                    ode[j] / t_mf
                );
                pts.push((times[j], mean[j]));
            }
            let (rate, late) = fitted_rate(&times, &mean);
            let rate_err = bootstrap_rate_error(recs, &times, t_mf, 3000 + k as u64);
            rates.push(json!({"r": p.params.r, "runs": recs.len(), "fitted_rate": rate,
                "fitted_rate_err": rate_err,
                "mean_field_rate": mf.relaxation_rate(),
                "t_eq_over_t_mf_late": late.iter().map(|v| v.powi(-2)).sum::<f64>() / late.len().max(1) as f64}));
            let c = COLORS[k % COLORS.len()];
            series.push(Series::line(
                format!("r = {}, mean of {} runs", p.params.r, recs.len()),
                pts,
                c,
            ));
            fitted.push((p.params.r, rate, finite(rate_err)));
            mean_field_rate = mf.relaxation_rate().unwrap_or(f64::NAN);
            // Eq. 3 in units of T_mf is one curve for every r at δ = 1:
            // drawn once
            if eq3.is_empty() {
                eq3 = times
                    .iter()
                    .zip(&ode)
                    .map(|(&t, &o)| (t, o / t_mf))
                    .collect();
            }
        }
        series.push(Series::dashed(
            "Eq. 3 (one curve for every r at δ = 1)",
            eq3,
            COLORS[6],
        ));
        let rs = (RESTITUTIONS[0], RESTITUTIONS[RESTITUTIONS.len() - 1]);
        let rate_series = vec![
            Series::triples("fitted rate, bootstrap error over runs", &fitted, COLORS[0]),
            Series::line(
                "mean field: H_dr / 2 (Eq. 3 linearised)",
                vec![(rs.0, mean_field_rate), (rs.1, mean_field_rate)],
                COLORS[6],
            ),
        ];
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "rates": rates, "mean_field": "rate (3/2 - δ) G_r A sqrt(T_mf) = H_dr/2 at δ = 1, for every r"}),
            panels: vec![
                Panel {
                    chart: Chart {
                        title: "(a) relaxation of T(t) from 4 T_mf at δ = 1 (N = 1089)",
                        x_label: "t (s)",
                        y_label: "T / T_mf",
                        log_x: false,
                        log_y: true,
                    },
                    series,
                },
                Panel {
                    chart: Chart {
                        title: "(b) fitted relaxation rate against r",
                        x_label: "restitution r",
                        y_label: "rate λ (1/s)",
                        log_x: false,
                        log_y: false,
                    },
                    series: rate_series,
                },
            ],
        })
    }
}

/// The bootstrap error of the fitted rate over the runs `recs` (200
/// resamples with repeats; the runs are independent, their samples not):
/// the scatter of [`fitted_rate`] of each resample's mean trace. NaN with
/// under two runs.
fn bootstrap_rate_error(recs: &[&RunRecord], times: &[f64], t_mf: f64, seed: u64) -> f64 {
    use rand::{RngExt, SeedableRng};
    let n = recs.len();
    if n < 2 {
        return f64::NAN;
    }
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let rates: Vec<f64> = (0..200)
        .map(|_| {
            let mut mean = vec![0.0; times.len()];
            for _ in 0..n {
                let r = recs[rng.random_range(0..n)];
                for (j, q) in r.trace.iter().enumerate().take(times.len()) {
                    mean[j] += q[1] / t_mf / n as f64;
                }
            }
            fitted_rate(times, &mean).0
        })
        .collect();
    let m = rates.iter().sum::<f64>() / rates.len() as f64;
    (rates.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (rates.len() - 1) as f64).sqrt()
}

/// The relaxation rate of the mean trace `T/T_mf` at `times`: for δ = 1 the
/// variable `y = (T/T_mf)^{-1/2}` relaxes as `y_eq - (y_eq - y_0) e^{-λt}`
/// (the logistic solution of Eq. 3), fitted by least squares over
/// `t < 5 s` with `y_eq` the mean over `t ≥ 6 s` (ternary search for
/// λ in [0.01, 10] s⁻¹). Returns λ and the late values of `y`.
fn fitted_rate(times: &[f64], mean: &[f64]) -> (f64, Vec<f64>) {
    let y: Vec<f64> = mean.iter().map(|m| m.powf(-0.5)).collect();
    let late: Vec<f64> = times
        .iter()
        .zip(&y)
        .filter(|(t, _)| **t >= LATE)
        .map(|(_, y)| *y)
        .collect();
    let y_eq = late.iter().sum::<f64>() / late.len().max(1) as f64;
    let cost = |lam: f64| -> f64 {
        times
            .iter()
            .zip(&y)
            .filter(|(t, _)| **t < FIT_BEFORE)
            .map(|(t, yv)| (yv - (y_eq - (y_eq - y[0]) * (-lam * t).exp())).powi(2))
            .sum()
    };
    let (mut lo, mut hi) = (0.01, 10.0);
    for _ in 0..200 {
        let m1 = lo + (hi - lo) / 3.0;
        let m2 = hi - (hi - lo) / 3.0;
        if cost(m1) < cost(m2) {
            hi = m2
        } else {
            lo = m1
        }
    }
    (0.5 * (lo + hi), late)
}
