//! The paper's area-fraction scaling: the steady-state temperature against
//! ν at r = 0.9, N = 1089, for δ = 0 and 1, beside the mean-field
//! `T_mf ∝ [ν g(ν)]^{-2/(3-2δ)}` (Eq. 4).

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::mean_err;
use super::ensemble::{RunRecord, Steadiness};
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Fill, MARKERS, Marker, Panel, Series, Stroke, add_grade_legend};
use super::{Curves, Figure, Reduced};
use crate::analysis::fit::weighted_line;
use crate::physics::{Params, theory};

/// The area fractions.
pub const AREA_FRACTIONS: [f64; 6] = [0.05, 0.1, 0.2, 0.34, 0.5, 0.6];

/// T_eq against ν.
pub struct NuScaling;

/// The exponent `x` of `T_eq ∝ [ν g(ν)]^x` fitted to `(ν, T_eq, error)`
/// by weighted least squares of `ln T_eq` against `ln[ν g(ν)]`, its error
/// (scaled by `sqrt(χ²/dof)` where the points scatter more than their
/// errors say) and `χ²/dof`; `None` with under 3 points.
pub fn scaling_exponent(points: &[(f64, f64, f64)]) -> Option<(f64, f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let xy = points.iter().map(|&(nu, t, e)| {
        let x = (nu * theory::contact_value(nu)).ln();
        (x, t.ln(), (t / e).powi(2))
    });
    let line = weighted_line(xy)?;
    let dof = (points.len() - 2) as f64;
    let chi2 = line.residual;
    let (slope, err) = (
        line.slope,
        line.slope_variance.sqrt() * (chi2 / dof).sqrt().max(1.0),
    );
    Some((slope, err, chi2 / dof))
}

impl Figure for NuScaling {
    fn name(&self) -> &'static str {
        "nu-scaling"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v = Vec::new();
        for delta in [0.0, 1.0] {
            for nu in AREA_FRACTIONS {
                let p = steady_run(
                    Params {
                        delta,
                        nu,
                        r: 0.9,
                        ..base(1089)
                    },
                    b,
                );
                v.push(point(format!("delta={delta},nu={nu}"), p, b));
            }
        }
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from("delta,nu,runs,stationary_runs,t_eq,t_eq_err,t_mf\n");
        let mut by_delta = Curves::new();
        let mut steady_by_delta = Curves::new();
        for (p, records) in runs {
            let (delta, nu) = (p.params.delta, p.params.nu);
            let t: Vec<f64> = records.iter().filter_map(|x| x.t_eq).collect();
            let (m, e) = mean_err(&t);
            let st = Steadiness::of(records);
            let t_mf = p
                .params
                .mean_field()
                .steady_temperature()
                .unwrap_or(f64::NAN);
            let _ = writeln!(
                csv,
                "{delta},{nu},{},{},{m},{e},{t_mf}",
                t.len(),
                st.stationary_runs
            );
            by_delta.push(
                delta.to_bits(),
                (nu, m, e, t_mf, Fill::grade(st.stationary_runs, st.runs)),
            );
            if st.all_steady() && e.is_finite() && e > 0.0 {
                steady_by_delta.push(delta.to_bits(), (nu, m, e));
            }
        }
        // The exponent of T_eq ∝ [ν g(ν)]^x over the points whose runs all
        // passed, against the mean field's x = -2/(3 - 2δ).
        let exponents: Vec<serde_json::Value> = steady_by_delta
            .0
            .iter()
            .filter_map(|(bits, pts)| {
                let delta = f64::from_bits(*bits);
                let fit = scaling_exponent(pts)?;
                Some(
                    json!({"delta": delta, "exponent": fit.0, "exponent_err": fit.1,
                    "chi2_per_dof": fit.2, "points": pts.len(),
                    "mean_field": -2.0 / (3.0 - 2.0 * delta)}),
                )
            })
            .collect();
        // (a) the deviation from the mean field, T_eq / T_mf, on a linear
        // axis; (b) the fitted exponents against the mean field's
        let mut ratios = Vec::new();
        for (k, (bits, pts)) in by_delta.0.iter().enumerate() {
            let delta = f64::from_bits(*bits);
            let grades: Vec<Fill> = pts.iter().map(|p| p.4).collect();
            let triples: Vec<(f64, f64, f64)> = pts
                .iter()
                .map(|p| {
                    (
                        p.0,
                        p.1 / p.3,
                        if p.4 == Fill::Full { p.2 / p.3 } else { 0.0 },
                    )
                })
                .collect();
            ratios.push(
                Series::triples(format!("δ = {delta}"), &triples, COLORS[k])
                    .shape(MARKERS[k])
                    .graded(grades)
                    .stroke(Stroke::Dotted),
            );
        }
        let nus = (AREA_FRACTIONS[0], AREA_FRACTIONS[AREA_FRACTIONS.len() - 1]);
        ratios.push(Series::line(
            "mean field, Eq. 4 (T_eq = T_mf)",
            vec![(nus.0, 1.0), (nus.1, 1.0)],
            COLORS[6],
        ));
        add_grade_legend(&mut ratios);
        let mut fitted = Vec::new();
        let mut expected = Vec::new();
        for e in &exponents {
            let delta = e["delta"].as_f64().unwrap_or(f64::NAN);
            fitted.push((
                delta,
                e["exponent"].as_f64().unwrap_or(f64::NAN),
                e["exponent_err"].as_f64().unwrap_or(f64::NAN),
            ));
            expected.push((delta, -2.0 / (3.0 - 2.0 * delta)));
        }
        let exponent_series = vec![
            Series::triples("fitted x of T_eq ∝ [ν g(ν)]^x", &fitted, COLORS[0]),
            Series::markers("mean field x = -2/(3 - 2δ)", expected, COLORS[6])
                .shape(Marker::Diamond)
                .filled(Fill::Open),
        ];
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "csv": format!("{}.csv", self.name()),
                "exponents": exponents,
                "exponent_fit": "weighted least squares of ln T_eq against ln[ν g(ν)] over the points \
                    whose runs all passed their stationarity test; the error scaled by sqrt(χ²/dof) where that exceeds 1"}),
            panels: vec![
                Panel {
                    chart: Chart {
                        title: "(a) T_eq / T_mf against area fraction (r = 0.9, N = 1089)",
                        x_label: "area fraction ν",
                        y_label: "T_eq / T_mf",
                        log_x: false,
                        log_y: false,
                    },
                    series: ratios,
                },
                Panel {
                    chart: Chart {
                        title: "(b) the exponent of T_eq ∝ [ν g(ν)]^x",
                        x_label: "driving exponent δ",
                        y_label: "x",
                        log_x: false,
                        log_y: false,
                    },
                    series: exponent_series,
                },
            ],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fitted_exponent_of_an_exact_power_law_is_its_exponent() {
        // T = 3 [ν g(ν)]^(-2/3) with 1% errors: the fit returns -2/3
        let pts: Vec<(f64, f64, f64)> = [0.05, 0.1, 0.2, 0.34]
            .iter()
            .map(|&nu| {
                let t = 3.0 * (nu * theory::contact_value(nu)).powf(-2.0 / 3.0);
                (nu, t, 0.01 * t)
            })
            .collect();
        let (x, e, chi2) = scaling_exponent(&pts).unwrap();
        assert!((x + 2.0 / 3.0).abs() < 1e-9, "{x}");
        assert!(chi2 < 1e-12 && e > 0.0 && e < 0.05, "{e} {chi2}");
        assert!(scaling_exponent(&pts[..2]).is_none());
    }
}
