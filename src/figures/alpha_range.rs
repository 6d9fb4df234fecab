//! How α depends on the range of the fit: α against the largest `|v_x|`
//! (in rms) of the bins fitted, from 3 to 8, both weightings, at the
//! points where the paper quotes α (Fig. 3: N = 1089, r = 0.9 and
//! N = 11025, r = 0.95; r = 0.2, N = 1089 for δ = -0.5, -0.25, 0.5). The
//! runs are those of `fig3` and `alpha-r02`.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::{RANGE, alpha_by, paper_style, pool};
use super::ensemble::{RunRecord, Steadiness};
use super::plan::{Budget, Point};
use super::plot::{COLORS, Chart, Fill, Marker, Panel, Series, finite};
use super::{Figure, Reduced, alpha_r02, fig3};
use crate::analysis::fit::at_search_bound;

/// The largest `|v_x|/rms` fitted.
pub const V_MAX: [f64; 11] = [3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0];

/// α against the fit's range.
pub struct AlphaRange;

/// The paper's α at point `p`, if it quotes one.
fn quoted(p: &Point) -> Option<(f64, f64)> {
    let prm = &p.params;
    if prm.r == 0.2 {
        alpha_r02::PAPER_ALPHA
            .iter()
            .find(|q| q.0 == prm.delta)
            .map(|q| (q.1, q.2))
    } else {
        // Fig. 3's labels name N (a smoke budget shrinks the gas itself).
        let n = if prm.r == 0.9 { 1089 } else { 11025 };
        (p.label == format!("N={n},r={}", prm.r))
            .then(|| fig3::PAPER_ALPHA.iter().find(|q| q.0 == prm.r))
            .flatten()
            .map(|q| (q.1, q.2))
    }
}

impl Figure for AlphaRange {
    fn name(&self) -> &'static str {
        "alpha-range"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v: Vec<Point> = fig3::Fig3
            .points(b)
            .into_iter()
            .filter(|p| quoted(p).is_some())
            .collect();
        v.extend(alpha_r02::AlphaR02.points(b));
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "label,n,r,delta,runs,stationary_runs,capped_runs,v_max,alpha,alpha_err,alpha_weighted,alpha_weighted_err,paper_alpha,paper_alpha_err\n",
        );
        let mut panels_series = [Vec::new(), Vec::new()];
        let mut points_json = Vec::new();
        for (k, (p, records)) in runs.iter().enumerate() {
            let Some(paper) = quoted(p) else { continue };
            let prm = &p.params;
            // a value only where every run passed its stationarity test;
            // a fit at the search's bound found no α and is no value either
            let st = Steadiness::of(records);
            let steady = st.all_steady();
            let value = |a: (f64, f64)| {
                if steady && !at_search_bound(a.0) {
                    (a.0.to_string(), a.1.to_string())
                } else {
                    (String::new(), String::new())
                }
            };
            let (mut u, mut eu, mut w, mut ew) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let by_index = |idx: &[usize]| {
                let chosen: Vec<&RunRecord> = idx.iter().map(|&j| records[j]).collect();
                pool(&chosen)
            };
            for v_max in V_MAX {
                let Some(fit) = alpha_by(records.len(), by_index, v_max, 3000 + k as u64) else {
                    continue;
                };
                let ((ua, ue), (wa, we)) = (value(fit.unweighted), value(fit.weighted));
                let _ = writeln!(
                    csv,
                    "\"{}\",{},{},{},{},{},{},{v_max},{ua},{ue},{wa},{we},{},{}",
                    p.label,
                    prm.n,
                    prm.r,
                    prm.delta,
                    records.len(),
                    st.stationary_runs,
                    st.capped_runs,
                    paper.0,
                    paper.1
                );
                let shown = |a: (f64, f64)| {
                    (steady && !at_search_bound(a.0)).then(|| paper_style(a.0, a.1))
                };
                points_json.push(json!({"label": p.label, "v_max": v_max,
                    "steadiness": st,
                    "alpha_unweighted": shown(fit.unweighted),
                    "alpha_count_weighted": shown(fit.weighted),
                    "paper": paper_style(paper.0, paper.1)}));
                if !steady {
                    continue;
                }
                if !at_search_bound(fit.unweighted.0) {
                    u.push((v_max, fit.unweighted.0));
                    eu.push(finite(fit.unweighted.1));
                }
                if !at_search_bound(fit.weighted.0) {
                    w.push((v_max, fit.weighted.0));
                    ew.push(finite(fit.weighted.1));
                }
            }
            let panel = usize::from(prm.r == 0.2);
            let j = panels_series[panel].len() / 3;
            let (c, cw) = (COLORS[2 * j % 6], COLORS[(2 * j + 1) % 6]);
            let s = &mut panels_series[panel];
            let name = if prm.r == 0.2 {
                format!("δ = {}", prm.delta)
            } else {
                format!("N = {}, r = {}", prm.n, prm.r)
            };
            if !steady {
                // said in the legend, not drawn
                s.push(
                    Series::data(
                        format!(
                            "{name}: not steady ({} of {} runs), not drawn",
                            st.stationary_runs, st.runs
                        ),
                        Vec::new(),
                        Vec::new(),
                        c,
                    )
                    .filled(Fill::Open),
                );
                s.push(Series::dashed("", Vec::new(), cw));
                s.push(Series::dashed(
                    "",
                    vec![(V_MAX[0], paper.0), (RANGE, paper.0)],
                    c,
                ));
                continue;
            }
            // The paper's value is the dashed line in the unweighted
            // colour, one legend entry per panel for all (the legends fit
            // the gaps).
            // a weighting whose every fit ends at the search's bound has
            // no point to draw: its legend entry says so
            let label = |weighting: &str, pts: &[(f64, f64)]| {
                if pts.is_empty() {
                    format!("{name}: {weighting}: at the bound of α's search everywhere, not drawn")
                } else {
                    format!("{name}: {weighting}")
                }
            };
            s.push(Series::data(label("unweighted", &u), u, eu, c));
            s.push(Series::data(label("count-weighted", &w), w, ew, cw).shape(Marker::Square));
            s.push(Series::dashed(
                "",
                vec![(V_MAX[0], paper.0), (RANGE, paper.0)],
                c,
            ));
        }
        for s in &mut panels_series {
            s.push(Series::dashed(
                "dashed: the paper's α",
                Vec::new(),
                COLORS[6],
            ));
        }
        let [fig3_series, r02_series] = panels_series;
        // The legends sit in the gaps the data leave: below the paper's
        // lines and above N = 11025's points (Fig. 3), above δ = -0.5's
        // unweighted fall (r = 0.2).
        let chart = |title| Chart {
            title,
            x_label: "largest |v_x| / rms fitted",
            y_label: "α",
            log_x: false,
            log_y: false,
        };
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "points": points_json,
                "method": "the pooled distributions of fig3 and alpha-r02, fitted over the bins with |v_x|/rms ≤ v_max (and at least 10 counts); bootstrap errors over runs"}),
            panels: vec![
                Panel {
                    chart: chart("α against the fit's range: Fig. 3's quoted points (δ = 1)"),
                    series: fig3_series,
                },
                Panel {
                    chart: chart("α against the fit's range: r = 0.2, N = 1089"),
                    series: r02_series,
                },
            ],
        })
    }
}
