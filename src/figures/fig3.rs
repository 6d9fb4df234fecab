//! Fig. 3 of the paper: the exponent α of the velocity distribution
//! `f(v_x) ∝ exp(-B |v_x|^α)` against the restitution r at δ = 1, for
//! N = 1089 and N = 11025, by the one fit declared before the data were
//! looked at ([`super::alpha_method::DECLARED`]: count-weighted least
//! squares of ln f over ±8 rms); the other weighting only in `alpha-range`.

use std::fmt::Write as _;

use serde_json::json;

use super::alpha_method::DECLARED;
use super::distribution::{BINS, BOOTSTRAP, RANGE, alpha, paper_style};
use super::ensemble::{RunRecord, Steadiness};
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Fill, Marker, Panel, Series, add_grade_legend};
use super::{Curves, Figure, Reduced};
use crate::analysis::fit::at_search_bound;
use crate::physics::Params;

/// The paper's α at δ = 1 (text of Fig. 3): `(r, α, error)`, 1.05(9) at
/// N = 1089, r = 0.9 and 1.02(6) at N = 11025, r = 0.95.
pub const PAPER_ALPHA: [(f64, f64, f64); 2] = [(0.9, 1.05, 0.09), (0.95, 1.02, 0.06)];
/// The restitutions at N = 1089.
pub const RESTITUTIONS_SMALL: [f64; 7] = [0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99];
/// The restitutions at N = 11025 (runs of at most 60 s).
pub const RESTITUTIONS_LARGE: [f64; 6] = [0.7, 0.8, 0.9, 0.95, 0.97, 0.99];

/// Fig. 3.
pub struct Fig3;

impl Figure for Fig3 {
    fn name(&self) -> &'static str {
        "fig3"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v = Vec::new();
        for r in RESTITUTIONS_SMALL {
            let p = steady_run(Params { r, ..base(1089) }, b);
            v.push(point(format!("N=1089,r={r}"), p, b));
        }
        for r in RESTITUTIONS_LARGE {
            let mut p = steady_run(Params { r, ..base(11025) }, b);
            p.t_end = p.t_end.min(60.0);
            v.push(point(format!("N=11025,r={r}"), p, b));
        }
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let (csv, json, mut series) = alpha_curves(self.name(), runs, |p| p.r);
        series.push(
            Series::triples("paper, N = 1089", &PAPER_ALPHA[..1], COLORS[6])
                .shape(Marker::Triangle),
        );
        series.push(
            Series::triples("paper, N = 11025", &PAPER_ALPHA[1..], COLORS[6])
                .shape(Marker::Square)
                .filled(Fill::Open),
        );
        series.push(Series::dashed(
            "Gaussian α = 2",
            vec![(0.3, 2.0), (1.0, 2.0)],
            COLORS[6],
        ));
        Ok(Reduced {
            csv,
            json,
            panels: vec![Panel {
                chart: Chart {
                    title: "α of f(v_x) against r (δ = 1)",
                    x_label: "restitution r",
                    y_label: "α",
                    log_x: false,
                    log_y: false,
                },
                series,
            }],
        })
    }
}

/// The paper's marker for a gas of `n` disks: triangles at N = 1089,
/// squares at N = 11025 (and above).
pub(super) fn paper_marker(n: usize) -> Marker {
    if n >= 11025 {
        Marker::Square
    } else {
        Marker::Triangle
    }
}

/// α of every point of `runs` (a curve per N, plotted against `x` of the
/// point's parameters), both weightings, bootstrap errors; the table, the
/// JSON and the series of the curves (the chart's frame is the caller's).
pub(super) fn alpha_curves(
    name: &str,
    runs: &[(&Point, Vec<&RunRecord>)],
    x: impl Fn(&Params) -> f64,
) -> (String, serde_json::Value, Vec<Series>) {
    let mut csv = String::from(
        "label,n,r,delta,runs,stationary_runs,alpha,alpha_err,alpha_not_steady,f0,b,f0_b_unit_free,f0_b_unit_free_err,kurtosis,bins_fitted,t_end_s,transient_s,alpha_at_bound\n",
    );
    let mut pts_json = Vec::new();
    let mut by_n = Curves::new();
    let mut at_bound = Curves::new();
    for (k, (p, records)) in runs.iter().enumerate() {
        let Some(a) = alpha(records, 1000 + k as u64) else {
            continue;
        };
        let prm = &p.params;
        let st = Steadiness::of(records);
        // α is a value only where every run passed its stationarity test
        // and the fit ended inside its search range; an unsteady point's
        // fit stands in a column of its own (drawn graded, with no error
        // bar), a fit at the edge of the range is none (not drawn)
        let bound = at_search_bound(a.alpha.0);
        let (value, err, unsteady) = if bound {
            (String::new(), String::new(), String::new())
        } else if st.all_steady() {
            (a.alpha.0.to_string(), a.alpha.1.to_string(), String::new())
        } else {
            (String::new(), String::new(), a.alpha.0.to_string())
        };
        // The label holds commas ("N=1089,r=0.9"): quoted.
        let _ = writeln!(
            csv,
            "\"{}\",{},{},{},{},{},{value},{err},{unsteady},{},{},{},{},{},{},{},{},{bound}",
            p.label,
            prm.n,
            prm.r,
            prm.delta,
            records.len(),
            st.stationary_runs,
            a.fit.f0,
            a.fit.b,
            a.unit_free.0,
            a.unit_free.1,
            a.kurtosis,
            a.fit.bins,
            st.t_end_s,
            st.transient_s
        );
        pts_json.push(json!({
            "label": p.label, "n": prm.n, "r": prm.r, "delta": prm.delta, "runs": records.len(),
            "alpha": (st.all_steady() && !bound).then(|| paper_style(a.alpha.0, a.alpha.1)),
            "alpha_not_steady": (!st.all_steady() && !bound).then_some(a.alpha.0),
            "alpha_at_bound": bound,
            "f0_b_unit_free": paper_style(a.unit_free.0, a.unit_free.1),
            "fit": a.fit, "kurtosis": a.kurtosis, "steadiness": st,
            "prediction_large_velocity": (3.0 - 2.0 * prm.delta) / 2.0,
        }));
        // a fit that ends at the edge of its search range found no α: not
        // drawn, said in the legend (the JSON's fit keeps the edge value)
        if bound {
            at_bound.push(prm.n, x(prm));
            continue;
        }
        // an error bar only where every run passed its test
        let e = if st.all_steady() { a.alpha.1 } else { 0.0 };
        let grade = Fill::grade(st.stationary_runs, st.runs);
        by_n.push(prm.n, (x(prm), a.alpha.0, e, grade));
    }
    let mut series = Vec::new();
    for (k, (n, pts)) in by_n.0.iter().enumerate() {
        let triples: Vec<(f64, f64, f64)> = pts.iter().map(|p| (p.0, p.1, p.2)).collect();
        series.push(
            Series::triples(format!("N = {n}"), &triples, COLORS[k])
                .shape(paper_marker(*n))
                .graded(pts.iter().map(|p| p.3).collect()),
        );
    }
    add_grade_legend(&mut series);
    for (n, xs) in &at_bound.0 {
        let xs: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
        series.push(Series::note(format!(
            "N = {n} at {}: fit at a bound of α's search range, not drawn",
            xs.join(", ")
        )));
    }
    (
        csv,
        json!({"figure": name, "points": pts_json,
            "fit": {"model": "f0 exp(-B |v_x - <v_x>|^alpha), v_x in units of its rms per run",
                    "method": DECLARED.label(),
                    "declared_by": "granular-gas calibrate (alpha-method.json): least worst-case error on samples of known alpha",
                    "pooled": format!("{BINS} bins of width {} over ±{RANGE}", 2.0 * RANGE / BINS as f64),
                    "error": format!("bootstrap over runs, {BOOTSTRAP} resamples")}}),
        series,
    )
}
