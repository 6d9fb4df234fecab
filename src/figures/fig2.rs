//! Fig. 2 of the paper: the steady-state temperature over the mean-field
//! one, `T_eq / T_mf`, against the restitution r for several driving
//! exponents δ (ν = 0.34), with the Maxwellian-closure correction of the
//! mean-field heating beside it. The paper's two panels at its size,
//! N = 11025 (δ ≥ 0 in (a), δ < 0 in (b), each with its own axis scale),
//! and the same two at N = 1089 below them.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::mean_err;
use super::ensemble::{RunRecord, Steadiness};
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Fill, MARKERS, Panel, Series, add_grade_legend};
use super::{Curves, Figure, Reduced};
use crate::physics::Params;

/// The driving exponents of the figure.
pub const DELTAS: [f64; 5] = [-0.5, -0.25, 0.0, 0.5, 1.0];
/// The restitutions of the figure.
pub const RESTITUTIONS: [f64; 7] = [0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99];
/// The system sizes: the paper's, and the small one.
pub const SIZES: [usize; 2] = [11025, 1089];

/// `T_eq / T_mf` that the mean-field theory predicts when its heating
/// `H_dr <(|v|/v_r)^{2δ}>` is evaluated for a Maxwellian instead of with the
/// paper's closure: the heating carries `Γ(1 + δ)`, and Eq. (4) turns it
/// into the factor `Γ(1 + δ)^{2/(3 - 2δ)}` on `T_mf`.
pub fn maxwellian_closure(delta: f64) -> f64 {
    libm::tgamma(1.0 + delta).powf(2.0 / (3.0 - 2.0 * delta))
}

/// `T_eq / T_mf` of each run of `records` with a steady state, their mean
/// and its standard error, and how many runs failed their own
/// stationarity test.
pub(super) fn t_ratios(records: &[&RunRecord]) -> (Vec<f64>, f64, f64, usize) {
    let ratios: Vec<f64> = records
        .iter()
        .filter_map(|x| Some(x.t_eq? / x.t_mf?))
        .collect();
    let (m, e) = mean_err(&ratios);
    let drifting = records
        .iter()
        .filter(|x| x.stationary == Some(false))
        .count();
    (ratios, m, e, drifting)
}

/// Fig. 2.
pub struct Fig2;

impl Figure for Fig2 {
    fn name(&self) -> &'static str {
        "fig2"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v = Vec::new();
        for n in SIZES {
            for delta in DELTAS {
                for r in RESTITUTIONS {
                    let p = steady_run(
                        Params {
                            delta,
                            r,
                            ..base(n)
                        },
                        b,
                    );
                    v.push(point(format!("N={n},delta={delta},r={r}"), p, b));
                }
            }
        }
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "n,delta,r,runs,stationary_runs,capped_runs,t_ratio,t_ratio_err,t_ratio_not_steady,\
             t_ratio_maxwellian_closure,t_end_s,t_end_max_s,transient_s,tau_int_s\n",
        );
        let mut by_delta = Curves::new();
        let mut points_json = Vec::new();
        for (p, records) in runs {
            let (n, delta, r) = (p.params.n, p.params.delta, p.params.r);
            let (_, m, e, _) = t_ratios(records);
            let st = Steadiness::of(records);
            let closure = maxwellian_closure(delta);
            // a value only where every run passed its test; else the point
            // is tabulated and drawn as not steady, at the mean of its
            // runs' windows (which is no value)
            let (value, err, not_steady) = if st.all_steady() {
                (m.to_string(), e.to_string(), String::new())
            } else {
                (String::new(), String::new(), m.to_string())
            };
            let _ = writeln!(
                csv,
                "{n},{delta},{r},{},{},{},{value},{err},{not_steady},{closure},{},{},{},{}",
                st.runs,
                st.stationary_runs,
                st.capped_runs,
                st.t_end_s,
                st.t_end_max_s,
                st.transient_s,
                st.tau_int_s
            );
            points_json.push(json!({"n": n, "delta": delta, "r": r,
                "t_ratio": st.all_steady().then_some(m), "t_ratio_err": st.all_steady().then_some(e),
                "t_ratio_not_steady": (!st.all_steady()).then_some(m),
                "steadiness": st}));
            let grade = Fill::grade(st.stationary_runs, st.runs);
            let e = if st.all_steady() { e } else { 0.0 };
            by_delta.push((n, delta.to_bits()), (r, m, e, grade));
        }
        // Panels: (N, δ < 0), the paper's size first.
        let title = |n: usize, negative: bool| match (n, negative) {
            (11025, false) => "(a) T_eq / T_mf, N = 11025, δ ≥ 0",
            (11025, true) => "(b) T_eq / T_mf, N = 11025, δ < 0",
            (1089, false) => "(c) T_eq / T_mf, N = 1089, δ ≥ 0",
            (1089, true) => "(d) T_eq / T_mf, N = 1089, δ < 0",
            (_, false) => "T_eq / T_mf, δ ≥ 0",
            (_, true) => "T_eq / T_mf, δ < 0",
        };
        let mut sizes: Vec<usize> = Vec::new();
        for (p, _) in runs {
            if !sizes.contains(&p.params.n) {
                sizes.push(p.params.n);
            }
        }
        let mut panels = Vec::new();
        for n in &sizes {
            for negative in [false, true] {
                let mut series = Vec::new();
                // each δ its own colour and marker in every panel
                for (k, &delta) in DELTAS.iter().enumerate() {
                    if (delta < 0.0) != negative {
                        continue;
                    }
                    let c = COLORS[k];
                    let Some((_, pts)) = by_delta
                        .0
                        .iter()
                        .find(|((pn, bits), _)| pn == n && *bits == delta.to_bits())
                    else {
                        continue;
                    };
                    let triples: Vec<(f64, f64, f64)> =
                        pts.iter().map(|p| (p.0, p.1, p.2)).collect();
                    series.push(
                        Series::triples(format!("δ = {delta}"), &triples, c)
                            .shape(MARKERS[k])
                            .graded(pts.iter().map(|p| p.3).collect()),
                    );
                    let closure = maxwellian_closure(delta);
                    if (closure - 1.0).abs() > 1e-9 {
                        // one legend entry below for all the closure lines
                        series.push(Series::dashed("", vec![(0.3, closure), (1.0, closure)], c));
                    }
                }
                if series.is_empty() {
                    continue;
                }
                series.push(Series::line(
                    "mean field (Eq. 4)",
                    vec![(0.3, 1.0), (1.0, 1.0)],
                    COLORS[6],
                ));
                series.push(Series::dashed(
                    "its Maxwellian closure (δ's colour)",
                    Vec::new(),
                    COLORS[6],
                ));
                add_grade_legend(&mut series);
                panels.push(Panel {
                    chart: Chart {
                        title: title(*n, negative),
                        x_label: "restitution r",
                        y_label: "T_eq / T_mf",
                        log_x: false,
                        log_y: false,
                    },
                    series,
                });
            }
        }
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "points": points_json,
                "maxwellian_closure": "T_mf with the heating times Γ(1+δ): ratio Γ(1+δ)^(2/(3-2δ))"}),
            panels,
        })
    }
}
