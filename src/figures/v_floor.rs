//! What depends on the floor of singular driving: the kicks of δ < 0 use
//! `max(|v|, v_floor)^δ` (Eq. 1 gives a disk at rest an infinite kick), so
//! the states of δ = -1 (N = 11025, r = 0.9, the `states` run) and of
//! δ = -0.5 at r = 0.2 (N = 1089, the `alpha-r02` run) are measured at
//! three floors over two decades: T_eq / T_mf, the kurtosis of v_x and α
//! (the declared fit).

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::{alpha, mean_err};
use super::ensemble::{RunRecord, Steadiness};
use super::fig2::t_ratios;
use super::output::number;
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Fill, MARKERS, Panel, Series, add_grade_legend};
use super::states::singular_driving;
use super::{Curves, Figure, Reduced};
use crate::analysis::fit::at_search_bound;
use crate::physics::Params;

/// The floors, m/s (the default, 10⁻³ m/s, in the middle).
pub const FLOORS: [f64; 3] = [1e-4, 1e-3, 1e-2];

/// The two singular drivings: (label, parameters at the default floor).
fn gases(b: Budget) -> [(&'static str, Params); 2] {
    [
        ("δ = -1, r = 0.9, N = 11025", singular_driving()),
        (
            "δ = -0.5, r = 0.2, N = 1089",
            steady_run(
                Params {
                    r: 0.2,
                    delta: -0.5,
                    ..base(1089)
                },
                b,
            ),
        ),
    ]
}

/// The floor study.
pub struct VFloor;

impl Figure for VFloor {
    fn name(&self) -> &'static str {
        "v-floor"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        gases(b)
            .into_iter()
            .flat_map(|(label, p)| {
                FLOORS.map(|v_floor| {
                    point(
                        format!("{label}, v_floor = {v_floor:e} m/s"),
                        Params {
                            v_floor,
                            ..p.clone()
                        },
                        b,
                    )
                })
            })
            .collect()
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "delta,r,n,v_floor,runs,stationary_runs,t_ratio,t_ratio_err,kurtosis,kurtosis_err,\
             alpha,alpha_err\n",
        );
        let mut rows = Vec::new();
        let (mut ratios, mut kurtoses, mut alphas) = (Curves::new(), Curves::new(), Curves::new());
        for (k, (p, recs)) in runs.iter().enumerate() {
            let q = &p.params;
            let st = Steadiness::of(recs);
            let (_, ratio, ratio_err, _) = t_ratios(recs);
            let kurt: Vec<f64> = recs.iter().filter_map(|r| r.kurtosis).collect();
            let (kurtosis, kurtosis_err) = mean_err(&kurt);
            let fit = alpha(recs, 5000 + k as u64);
            let (a, a_err) = fit.as_ref().map_or((f64::NAN, f64::NAN), |f| f.alpha);
            // values only where every run passed its test (as in Fig. 2);
            // the others are drawn graded and tabulated with their count
            let steady = st.all_steady();
            let cell = |v: f64| if steady { v.to_string() } else { String::new() };
            let value = |v: f64| if steady { number(v) } else { None };
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                q.delta,
                q.r,
                q.n,
                q.v_floor,
                recs.len(),
                st.stationary_runs,
                cell(ratio),
                cell(ratio_err),
                cell(kurtosis),
                cell(kurtosis_err),
                cell(a),
                cell(a_err)
            );
            rows.push(json!({
                "label": p.label, "delta": q.delta, "r": q.r, "n": q.n, "v_floor": q.v_floor,
                "steadiness": st, "t_ratio": value(ratio), "t_ratio_err": value(ratio_err),
                "kurtosis": value(kurtosis), "kurtosis_err": value(kurtosis_err),
                "alpha": value(a), "alpha_err": value(a_err),
                "alpha_at_search_bound": at_search_bound(a),
            }));
            let grade = Fill::grade(st.stationary_runs, st.runs);
            let e = |err: f64| if steady { err } else { 0.0 };
            let key = (q.delta.to_bits(), q.n);
            ratios.push(key, (q.v_floor, ratio, e(ratio_err), grade));
            kurtoses.push(key, (q.v_floor, kurtosis, e(kurtosis_err), grade));
            if !at_search_bound(a) {
                alphas.push(key, (q.v_floor, a, e(a_err), grade));
            }
        }
        let series = |curves: &Curves<(u64, usize), (f64, f64, f64, Fill)>| {
            let mut out: Vec<Series> = curves
                .0
                .iter()
                .enumerate()
                .map(|(k, ((delta, n), pts))| {
                    let triples: Vec<(f64, f64, f64)> =
                        pts.iter().map(|p| (p.0, p.1, p.2)).collect();
                    Series::triples(
                        format!("δ = {}, N = {n}", f64::from_bits(*delta)),
                        &triples,
                        COLORS[k],
                    )
                    .shape(MARKERS[k])
                    .graded(pts.iter().map(|p| p.3).collect())
                })
                .collect();
            add_grade_legend(&mut out);
            out
        };
        let panel = |title, y_label, log_y, series| {
            Panel::new(title, ("v_floor (m/s)", y_label), (true, log_y), series)
        };
        Ok(Reduced {
            csv,
            json: json!({
                "figure": self.name(),
                "floors_m_per_s": FLOORS,
                "driving": "kicks max(|v|, v_floor)^δ v_r^(1-δ) ξ for δ < 0 (Eq. 1 with a floor)",
                "points": rows,
            }),
            panels: vec![
                panel(
                    "(a) T_eq / T_mf against the floor",
                    "T_eq / T_mf",
                    false,
                    series(&ratios),
                ),
                panel("(b) kurtosis of v_x", "kurtosis", true, series(&kurtoses)),
                panel("(c) α, the declared fit", "α", false, series(&alphas)),
            ],
        })
    }
}
