//! α of the velocity distribution in consecutive time windows of the
//! paper's N = 11025, r = 0.95, δ = 1 gas, with its crystalline fraction
//! beside it: whether the paper's α = 1.02(6) is the gas before the
//! clusters condense or after.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::{Pooled, alpha_by, mean_err, paper_style};
use super::ensemble::{RunRecord, timelines};
use super::fig3::PAPER_ALPHA;
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Marker, Panel, Series, finite};
use super::{Figure, Reduced};
use crate::experiment::timeline;
use crate::physics::Params;

/// Simulated time of the runs, s: the gas condenses at about 20-40 s.
pub const T_END: f64 = 100.0;
/// The restitution (the paper's quoted point at N = 11025).
pub const R: f64 = 0.95;

// The windows are pooled in the layout of the figures' distributions.
const _: () = assert!(timeline::BINS == super::distribution::BINS);
const _: () = assert!(timeline::RANGE == super::distribution::RANGE);

/// α in windows.
pub struct AlphaWindow;

impl Figure for AlphaWindow {
    fn name(&self) -> &'static str {
        "alpha-window"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut p = steady_run(
            Params {
                r: R,
                ..base(11025)
            },
            b,
        );
        // a fixed course, cut into windows: no extension
        p.t_end = T_END;
        p.t_max = None;
        vec![point(format!("N=11025,r={R}"), p, b)]
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "t_start,t_end,runs,alpha,alpha_err,alpha_at_bound,crystalline,crystalline_err\n",
        );
        let mut rows = Vec::new();
        let (mut a_u, mut cryst) = (Vec::new(), Vec::new());
        let (mut e_u, mut e_c) = (Vec::new(), Vec::new());
        for (p, records) in runs {
            let tl = timelines(&p.label, records)?;
            let windows = tl.iter().map(|t| t.windows.len()).min().unwrap_or(0);
            for w in 0..windows {
                let pool = |idx: &[usize]| {
                    let mut counts = vec![0.0; timeline::BINS];
                    for &k in idx {
                        for (c, &x) in counts.iter_mut().zip(&tl[k].windows[w].counts) {
                            *c += x as f64;
                        }
                    }
                    Pooled::from_counts(counts)
                };
                let t = tl[0].windows[w].t;
                let c: Vec<f64> = tl.iter().map(|x| x.windows[w].crystalline).collect();
                let (cm, ce) = mean_err(&c);
                let Some(fit) = alpha_by(tl.len(), pool, timeline::RANGE, 2000 + w as u64) else {
                    continue;
                };
                let mid = 0.5 * (t[0] + t[1]);
                // The fit searches α in [0.2, 5]: at its end no stretched
                // exponential fits the core (a cold cluster's peak).
                let at_bound = crate::analysis::fit::at_search_bound(fit.alpha.0);
                let _ = writeln!(
                    csv,
                    "{},{},{},{},{},{at_bound},{cm},{ce}",
                    t[0],
                    t[1],
                    tl.len(),
                    fit.alpha.0,
                    fit.alpha.1,
                );
                rows.push(
                    json!({"t": t, "alpha": paper_style(fit.alpha.0, fit.alpha.1),
                    "alpha_at_bound": at_bound, "crystalline": cm, "crystalline_err": ce}),
                );
                if !at_bound {
                    a_u.push((mid, fit.alpha.0));
                    e_u.push(finite(fit.alpha.1));
                }
                cryst.push((mid, cm));
                e_c.push(finite(ce));
            }
        }
        let paper = PAPER_ALPHA[1];
        let series_alpha = vec![
            Series::data(
                "α (none where the fit ends at α = 0.2)",
                a_u,
                e_u,
                COLORS[0],
            ),
            Series::dashed(
                format!(
                    "paper, N = 11025, r = 0.95: {}",
                    paper_style(paper.1, paper.2)
                ),
                vec![(0.0, paper.1), (T_END, paper.1)],
                COLORS[6],
            ),
        ];
        let series_cryst = vec![
            Series::data("crystalline fraction (q6 ≥ 0.7)", cryst, e_c, COLORS[2])
                .shape(Marker::Square),
        ];
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "windows": rows,
                "method": format!("f(v_x) of the instants in each window, each instant scaled by its own rms, pooled over runs; \
                    α fitted both ways as in fig3; errors: bootstrap over runs; {} instants per run", timeline::INSTANTS)}),
            panels: vec![
                Panel {
                    chart: Chart {
                        title: "α of f(v_x) in consecutive windows (N = 11025, r = 0.95, δ = 1)",
                        x_label: "t (s), middle of the window",
                        y_label: "α",
                        log_x: false,
                        log_y: false,
                    },
                    series: series_alpha,
                },
                Panel {
                    chart: Chart {
                        title: "crystalline fraction in the same windows",
                        x_label: "t (s), middle of the window",
                        y_label: "fraction of disks with q6 ≥ 0.7",
                        log_x: false,
                        log_y: false,
                    },
                    series: series_cryst,
                },
            ],
        })
    }
}
