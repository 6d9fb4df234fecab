//! How long clusters last: the time autocorrelation of each disk's
//! crystalline label (how long a disk stays in a crystal) and of the
//! coarse-grained density field (how long the pattern of clusters and voids
//! lasts), at N = 11025 for δ = 1 against δ = 0, -0.25, -0.5 and r = 0.97
//! and 0.9, beside an elastic, undriven gas of the same size and density
//! (the baseline: how long the density fluctuations of a fluid last). The
//! paper: at δ = 1 the clusters persist, at δ ≤ 0 they appear and disappear.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::mean_err;
use super::ensemble::{RunRecord, timelines};
use super::plan::{Budget, Point, base, point};
use super::plot::{COLORS, Chart, Panel, Series, Stroke};
use super::{Figure, Reduced};
use crate::analysis::correlation::{Decay, decay_time};
use crate::experiment::report::collision_frequency;
use crate::physics::Params;

/// The driving exponents compared.
pub const DELTAS: [f64; 4] = [1.0, 0.0, -0.25, -0.5];
/// The restitutions.
pub const RESTITUTIONS: [f64; 2] = [0.97, 0.9];

/// The runs of the study: at δ = 1 the clusters condense within about
/// 40 s (`alpha-window`), so 100 s with the correlations taken after 40 s;
/// at δ ≤ 0 the gas relaxes within 0.3 s (5 relaxation times), and its
/// density pattern lasts tens of milliseconds, so 2 s after a transient of
/// 0.5 s (instants 3.3 ms apart).
pub fn lifetime_run(n: usize, r: f64, delta: f64) -> Params {
    let (t_end, transient) = if delta >= 1.0 {
        (100.0, 40.0)
    } else {
        (2.0, 0.5)
    };
    Params {
        r,
        delta,
        t_end,
        transient: Some(transient),
        ..base(n)
    }
}

/// The elastic baseline: N = 11025 hard disks at ν = 0.34, r = 1 and no
/// driving, at the temperature of the δ = 0, r = 0.9 gas (Eq. 4), on the
/// course of the δ ≤ 0 runs (2 s, correlations after 0.5 s). In collisions
/// per disk its lifetimes do not depend on the temperature.
pub fn elastic_baseline(n: usize) -> Params {
    let driven = lifetime_run(n, 0.9, 0.0);
    Params {
        r: 1.0,
        h_dr: 0.0,
        t0: driven.mean_field().steady_temperature(),
        ..driven
    }
}

/// The lags a lifetime is read from: up to a third of the window after the
/// transient (a decay slower than that is only a bound, `longer`).
fn within_a_third_of_the_window(acf: &[Option<f64>], dt: f64, window: f64) -> &[Option<f64>] {
    // (a lag of exactly a third counts: 0.5 s / 0.01 s is 49.999...)
    let lags = ((window / 3.0 / dt * (1.0 + 1e-9)).floor() as usize + 1).min(acf.len());
    &acf[..lags]
}

/// The cluster-lifetime study.
pub struct ClusterLifetime;

/// Decay time of an autocorrelation with gaps as NaN.
fn decay(acf: &[Option<f64>], dt: f64) -> Option<Decay> {
    let c: Vec<f64> = acf.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
    decay_time(&c, dt)
}

/// The run-averaged autocorrelation (lag by lag over the runs that have it).
fn mean_acf(acfs: &[&[Option<f64>]]) -> Vec<Option<f64>> {
    let lags = acfs.iter().map(|a| a.len()).max().unwrap_or(0);
    (0..lags)
        .map(|k| {
            let v: Vec<f64> = acfs
                .iter()
                .filter_map(|a| a.get(k).copied().flatten())
                .collect();
            (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
        })
        .collect()
}

/// A decay time for the table: the value; which bound it is, if only a
/// bound (`longer`: the correlation stays above 1/e to the longest lag;
/// `shorter`: it falls below within the first lag); the error from the
/// runs' own decay times (none for a bound).
fn lifetime(acfs: &[&[Option<f64>]], dt: f64) -> (f64, &'static str, f64) {
    let (value, bound) = match decay(&mean_acf(acfs), dt) {
        Some(Decay::At(t)) => (t, ""),
        Some(Decay::Within(t)) => (t, "shorter"),
        Some(Decay::Beyond(t)) => (t, "longer"),
        None => (f64::NAN, ""),
    };
    let per_run: Vec<f64> = acfs
        .iter()
        .filter_map(|a| decay(a, dt))
        .map(Decay::time)
        .collect();
    let err = if bound.is_empty() {
        mean_err(&per_run).1
    } else {
        f64::NAN
    };
    (value, bound, err)
}

impl Figure for ClusterLifetime {
    fn name(&self) -> &'static str {
        "cluster-lifetime"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v = Vec::new();
        for r in RESTITUTIONS {
            for delta in DELTAS {
                let p = lifetime_run(11025, r, delta);
                v.push(point(format!("N=11025,r={r},delta={delta}"), p, b));
            }
        }
        v.push(point(
            "N=11025,elastic".to_string(),
            elastic_baseline(11025),
            b,
        ));
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "delta,r,n,runs,lifetime_s,lifetime_err_s,lifetime_bound,lifetime_collisions,\
             density_lifetime_s,density_lifetime_err_s,density_lifetime_bound,crystalline_mean,collision_frequency,lag_s,longest_lag_s\n",
        );
        let mut points_json = Vec::new();
        let (mut label_series, mut density_series) = (Vec::new(), Vec::new());
        for (k, (p, records)) in runs.iter().enumerate() {
            let tl = timelines(&p.label, records)?;
            if tl.is_empty() {
                continue;
            }
            let prm = &p.params;
            let dt = tl[0].dt;
            let window = prm.t_end - tl[0].steady_from;
            let labels: Vec<&[Option<f64>]> = tl
                .iter()
                .map(|t| within_a_third_of_the_window(&t.label_acf, dt, window))
                .collect();
            let fields: Vec<&[Option<f64>]> = tl
                .iter()
                .map(|t| within_a_third_of_the_window(&t.density_acf, dt, window))
                .collect();
            let longest = labels
                .first()
                .map_or(0.0, |a| a.len().saturating_sub(1) as f64 * dt);
            let (life, bound, life_err) = lifetime(&labels, dt);
            let (d_life, d_bound, d_err) = lifetime(&fields, dt);
            // Over the window (the gas after the transient), else the run.
            let omega: Vec<f64> = records
                .iter()
                .map(|r| {
                    r.collision_frequency
                        .unwrap_or_else(|| collision_frequency(r.collisions, prm.n, prm.t_end))
                })
                .collect();
            let omega = mean_err(&omega).0;
            let cryst = mean_err(&tl.iter().map(|t| t.label_mean).collect::<Vec<_>>()).0;
            let _ = writeln!(
                csv,
                "{},{},{},{},{life},{life_err},{bound},{},{d_life},{d_err},{d_bound},{cryst},{omega},{dt},{longest}",
                prm.delta,
                prm.r,
                prm.n,
                records.len(),
                life * omega
            );
            points_json.push(
                json!({"delta": prm.delta, "r": prm.r, "n": prm.n, "runs": records.len(),
                "lifetime_s": life, "lifetime_err_s": life_err, "lifetime_bound": bound,
                "lifetime_collisions": life * omega, "density_lifetime_s": d_life,
                "density_lifetime_err_s": d_err, "density_lifetime_bound": d_bound,
                "crystalline_mean": cryst, "collision_frequency": omega,
                "steady_from_s": tl[0].steady_from, "lag_s": dt, "longest_lag_s": longest}),
            );
            let curve = |acf: Vec<Option<f64>>| -> Vec<(f64, f64)> {
                acf.iter()
                    .enumerate()
                    .filter_map(|(j, c)| c.map(|c| (j as f64 * dt * omega, c)))
                    .collect()
            };
            let elastic = prm.r == 1.0;
            let c = if elastic { COLORS[6] } else { COLORS[k % 4] };
            // one legend entry per δ (solid r = 0.97); r = 0.9 dashed; the
            // elastic baseline dotted
            let name = if elastic {
                "elastic, undriven (baseline)".to_string()
            } else if prm.r == RESTITUTIONS[0] {
                format!("δ = {}", prm.delta)
            } else {
                String::new()
            };
            let line = |name: String, pts| {
                if elastic {
                    Series::line(name, pts, c).stroke(Stroke::Dotted)
                } else if prm.r == RESTITUTIONS[0] {
                    Series::line(name, pts, c)
                } else {
                    Series::dashed(name, pts, c)
                }
            };
            label_series.push(line(name.clone(), curve(mean_acf(&labels))));
            density_series.push(line(name, curve(mean_acf(&fields))));
        }
        for s in [&mut label_series, &mut density_series] {
            s.push(Series::dashed(
                format!(
                    "solid: r = {}, dashed: r = {}",
                    RESTITUTIONS[0], RESTITUTIONS[1]
                ),
                Vec::new(),
                COLORS[6],
            ));
            let xs = s.iter().flat_map(|c| c.points.iter().map(|p| p.0));
            let (lo, hi) = xs
                .filter(|&x| x > 0.0)
                .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
            if hi > lo {
                let level = (-1.0f64).exp();
                s.push(Series::dashed(
                    "1/e (the lifetime's level)",
                    vec![(lo, level), (hi, level)],
                    COLORS[6],
                ));
            }
        }
        let chart = |title, y_label| Chart {
            title,
            x_label: "lag in collisions per disk (lag × collision frequency)",
            y_label,
            log_x: true,
            log_y: false,
        };
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "points": points_json,
                "method": "C(τ) of each disk's crystalline label (q6 ≥ 0.7) and of the density field (cells of 8 diameters), \
                    over the instants after the transient; lifetime: where the run-averaged C falls below 1/e \
                    (bound longer: it stays above 1/e to the longest lag, a third of the window after the transient; bound shorter: it falls below \
                    within the first lag, lag_s); error: standard error of the runs' own decay times (none for a bound)"}),
            panels: vec![
                Panel {
                    chart: chart(
                        "how long a disk stays crystalline (N = 11025)",
                        "C(τ) of the crystalline label",
                    ),
                    series: label_series,
                },
                Panel {
                    chart: chart(
                        "how long the density pattern lasts (N = 11025)",
                        "C(τ) of the density field",
                    ),
                    series: density_series,
                },
            ],
        })
    }
}
