//! Fig. 2 of the paper: the steady-state temperature over the mean-field
//! one, `T_eq / T_mf`, against the restitution r for several driving
//! exponents δ (N = 1089, ν = 0.34), with the Maxwellian-closure
//! correction of the mean-field heating beside it.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::mean_err;
use super::ensemble::RunRecord;
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Series};
use super::{Curves, Figure, Reduced};
use crate::physics::Params;

/// The driving exponents of the figure.
pub const DELTAS: [f64; 5] = [-0.5, -0.25, 0.0, 0.5, 1.0];
/// The restitutions of the figure.
pub const RESTITUTIONS: [f64; 7] = [0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99];

/// `T_eq / T_mf` that the mean-field theory predicts when its heating
/// `H_dr <(|v|/v_r)^{2δ}>` is evaluated for a Maxwellian instead of with the
/// paper's closure: the heating carries `Γ(1 + δ)`, and Eq. (4) turns it
/// into the factor `Γ(1 + δ)^{2/(3 - 2δ)}` on `T_mf`.
pub fn maxwellian_closure(delta: f64) -> f64 {
    libm::tgamma(1.0 + delta).powf(2.0 / (3.0 - 2.0 * delta))
}

/// Fig. 2.
pub struct Fig2;

impl Figure for Fig2 {
    fn name(&self) -> &'static str {
        "fig2"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v = Vec::new();
        for delta in DELTAS {
            for r in RESTITUTIONS {
                let p = steady_run(Params {
                    delta,
                    r,
                    ..base(1089)
                });
                v.push(point(format!("delta={delta},r={r}"), p, b));
            }
        }
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "delta,r,runs,t_ratio,t_ratio_err,t_ratio_maxwellian_closure,not_stationary\n",
        );
        let mut by_delta = Curves::new();
        let mut points_json = Vec::new();
        let mut flagged = Vec::new();
        for (p, records) in runs {
            let (delta, r) = (p.params.delta, p.params.r);
            let ratios: Vec<f64> = records
                .iter()
                .filter_map(|x| Some(x.t_eq? / x.t_mf?))
                .collect();
            let (m, e) = mean_err(&ratios);
            let closure = maxwellian_closure(delta);
            // runs whose window failed its own stationarity test
            let drifting = records
                .iter()
                .filter(|x| x.stationary == Some(false))
                .count();
            let _ = writeln!(
                csv,
                "{delta},{r},{},{m},{e},{closure},{drifting}",
                ratios.len()
            );
            points_json.push(json!({"delta": delta, "r": r, "runs": ratios.len(), "t_ratio": m, "t_ratio_err": e, "not_stationary": drifting}));
            by_delta.push(delta, (r, m, e));
            if drifting > 0 {
                flagged.push((r, m));
            }
        }
        let mut series = Vec::new();
        for (k, (delta, pts)) in by_delta.0.iter().enumerate() {
            let c = COLORS[k % COLORS.len()];
            series.push(Series::data(
                format!("δ = {delta}"),
                pts.iter().map(|p| (p.0, p.1)).collect(),
                pts.iter()
                    .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                    .collect(),
                c,
            ));
            let closure = maxwellian_closure(*delta);
            if (closure - 1.0).abs() > 1e-9 {
                series.push(Series::dashed(
                    format!("δ = {delta}: Maxwellian closure"),
                    vec![(0.3, closure), (1.0, closure)],
                    c,
                ));
            }
        }
        if !flagged.is_empty() {
            series.push(Series::rings(
                "a run failed its stationarity test",
                flagged,
                COLORS[6],
            ));
        }
        series.push(Series::line(
            "mean field (Eq. 4)",
            vec![(0.3, 1.0), (1.0, 1.0)],
            COLORS[6],
        ));
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "points": points_json,
                "maxwellian_closure": "T_mf with the heating times Γ(1+δ): ratio Γ(1+δ)^(2/(3-2δ))"}),
            chart: Chart {
                title: "T_eq / T_mf against r (N = 1089)",
                x_label: "restitution r",
                y_label: "T_eq / T_mf",
                log_y: false,
                legend_left: false,
            },
            series,
        })
    }
}
