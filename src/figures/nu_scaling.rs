//! The paper's area-fraction scaling: the steady-state temperature against
//! ν at r = 0.9, N = 1089, for δ = 0 and 1, beside the mean-field
//! `T_mf ∝ [ν g(ν)]^{-2/(3-2δ)}` (Eq. 4).

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::mean_err;
use super::ensemble::RunRecord;
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Legend, Panel, Series};
use super::{Curves, Figure, Reduced};
use crate::physics::Params;

/// The area fractions.
pub const AREA_FRACTIONS: [f64; 6] = [0.05, 0.1, 0.2, 0.34, 0.5, 0.6];

/// T_eq against ν.
pub struct NuScaling;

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
        let mut csv = String::from("delta,nu,runs,t_eq,t_eq_err,t_mf\n");
        let mut by_delta = Curves::new();
        for (p, records) in runs {
            let (delta, nu) = (p.params.delta, p.params.nu);
            let t: Vec<f64> = records.iter().filter_map(|x| x.t_eq).collect();
            let (m, e) = mean_err(&t);
            let t_mf = p
                .params
                .mean_field()
                .steady_temperature()
                .unwrap_or(f64::NAN);
            let _ = writeln!(csv, "{delta},{nu},{},{m},{e},{t_mf}", t.len());
            by_delta.push(delta, (nu, m, e, t_mf));
        }
        let mut series = Vec::new();
        for (k, (delta, pts)) in by_delta.0.iter().enumerate() {
            let c = COLORS[k];
            series.push(Series::data(
                format!("δ = {delta}: T_eq"),
                pts.iter().map(|p| (p.0, p.1)).collect(),
                pts.iter()
                    .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                    .collect(),
                c,
            ));
            series.push(Series::dashed(
                format!("δ = {delta}: T_mf ∝ [ν g(ν)]^(-2/(3-2δ))"),
                pts.iter().map(|p| (p.0, p.3)).collect(),
                c,
            ));
        }
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "csv": format!("{}.csv", self.name())}),
            panels: vec![Panel {
                chart: Chart {
                    title: "T_eq against area fraction (r = 0.9, N = 1089)",
                    x_label: "ν",
                    y_label: "T_eq",
                    log_x: false,
                    log_y: true,
                    legend: Legend::UpperRight,
                },
                series,
            }],
        })
    }
}
