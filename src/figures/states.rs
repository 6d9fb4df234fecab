//! The states of the paper's text that have no figure there: the
//! homogeneous gas at very weak dissipation (r = 0.999, δ = 1) and the
//! inhomogeneous state of singular driving (δ = -1), beside the clustered
//! δ = 1, r = 0.97 gas and the homogeneous-driving δ = 0 gas: their
//! crystalline fraction and density fluctuations over the run.

use std::fmt::Write as _;

use serde_json::json;

use super::cluster_lifetime::lifetime_run;
use super::distribution::mean_err;
use super::ensemble::{RunRecord, steady_after, timelines};
use super::fig2::t_ratios;
use super::plan::{Budget, Point, base, point};
use super::plot::{COLORS, Chart, Panel, STROKES, Series};
use super::{Figure, Reduced};
use crate::physics::Params;

/// The states, with the paper's words for each.
pub fn states() -> Vec<(&'static str, Params)> {
    vec![
        (
            "r = 0.999, δ = 1 (paper: homogeneous)",
            Params {
                r: 0.999,
                delta: 1.0,
                t_end: 100.0,
                transient: Some(40.0),
                ..base(11025)
            },
        ),
        (
            "r = 0.97, δ = 1 (paper: persistent crystalline clusters)",
            lifetime_run(11025, 0.97, 1.0),
        ),
        (
            "r = 0.9, δ = 0 (paper: transient clusters)",
            lifetime_run(11025, 0.9, 0.0),
        ),
        (
            "r = 0.9, δ = -1 (paper: inhomogeneous, singular driving)",
            singular_driving(),
        ),
    ]
}

/// The δ = -1 gas (N = 11025, r = 0.9): 5 s, the first second transient.
pub fn singular_driving() -> Params {
    Params {
        r: 0.9,
        delta: -1.0,
        t_end: 5.0,
        transient: Some(1.0),
        ..base(11025)
    }
}

/// The states.
pub struct States;

impl Figure for States {
    fn name(&self) -> &'static str {
        "states"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        states()
            .into_iter()
            .map(|(label, p)| point(label.to_string(), p, b))
            .collect()
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "state,r,delta,n,runs,t_ratio,t_ratio_err,crystalline_end,crystalline_end_err,\
             density_fluctuation_end,density_fluctuation_end_err,not_stationary,density_steady_runs\n",
        );
        let mut points_json = Vec::new();
        let (mut cryst, mut dens) = (Vec::new(), Vec::new());
        for (k, (p, records)) in runs.iter().enumerate() {
            let tl = timelines(&p.label, records)?;
            let prm = &p.params;
            // The last fifth of each run.
            let tail = |v: &[f64]| {
                let from = v.len() * 4 / 5;
                v[from..].iter().sum::<f64>() / (v.len() - from).max(1) as f64
            };
            let (c, ce) = mean_err(&tl.iter().map(|t| tail(&t.crystalline)).collect::<Vec<_>>());
            let (d, de) = mean_err(
                &tl.iter()
                    .map(|t| tail(&t.density_fluctuation))
                    .collect::<Vec<_>>(),
            );
            let (_, t, te, drifting) = t_ratios(records);
            // the observable of the claim, tested as T is: the density
            // fluctuation after the transient, by the stationarity test
            let from = prm.transient_time();
            let density_steady = tl
                .iter()
                .filter(|t| steady_after(t, &t.density_fluctuation, from))
                .count();
            let _ = writeln!(
                csv,
                "\"{}\",{},{},{},{},{t},{te},{c},{ce},{d},{de},{drifting},{density_steady}",
                p.label,
                prm.r,
                prm.delta,
                prm.n,
                records.len()
            );
            points_json.push(json!({"state": p.label, "r": prm.r, "delta": prm.delta, "n": prm.n,
                "runs": records.len(), "t_ratio": t, "t_ratio_err": te,
                "crystalline_end": c, "crystalline_end_err": ce,
                "density_fluctuation_end": d, "density_fluctuation_end_err": de, "not_stationary": drifting,
                "density_steady_runs": density_steady}));
            // Run-averaged curves against the time since switch-on (log
            // axis: the runs last 2-100 s), from the first instant.
            let dt = tl[0].dt;
            let curve = |get: fn(&crate::experiment::timeline::TimelineRecord) -> &Vec<f64>| {
                let len = tl.iter().map(|t| get(t).len()).min().unwrap_or(0);
                (1..len)
                    .map(|j| {
                        let m = tl.iter().map(|t| get(t)[j]).sum::<f64>() / tl.len() as f64;
                        (j as f64 * dt, m)
                    })
                    .collect::<Vec<_>>()
            };
            let (color, stroke) = (COLORS[k % 6], STROKES[k % STROKES.len()]);
            cryst.push(
                Series::line(p.label.clone(), curve(|t| &t.crystalline), color).stroke(stroke),
            );
            dens.push(
                Series::line(p.label.clone(), curve(|t| &t.density_fluctuation), color)
                    .stroke(stroke),
            );
        }
        let chart = |title, y_label, log_y| Chart {
            title,
            x_label: "time since the driving started, t (s)",
            y_label,
            log_x: true,
            log_y,
        };
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "points": points_json,
                "method": "crystalline fraction (q6 ≥ 0.7) and variance/mean of the disk counts in cells of 8 diameters \
                    at 600 instants per run, run-averaged; _end: mean over the last fifth of each run, errors over runs"}),
            panels: vec![
                Panel {
                    chart: chart(
                        "crystalline fraction (N = 11025)",
                        "fraction of disks with q6 ≥ 0.7",
                        false,
                    ),
                    series: cryst,
                },
                Panel {
                    chart: chart(
                        "density fluctuations (N = 11025)",
                        "variance / mean of cell counts",
                        true,
                    ),
                    series: dens,
                },
            ],
        })
    }
}
