//! The inset of the paper's Fig. 3: the normalised velocity distribution
//! f(v_x) at N = 1089, r = 0.9, δ = 1 on a log scale, with the fitted
//! stretched exponential and the Gaussian of the same width. Its runs are
//! Fig. 3's at that point.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::{alpha, paper_style, pool};
use super::ensemble::RunRecord;
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Panel, Series};
use super::{Figure, Reduced};
use crate::physics::Params;

/// The paper's α of the inset (N = 1089, r = 0.9), with its fit
/// f_0 = 7.6, B = 18.9 (text of Fig. 3).
pub const PAPER_ALPHA: &str = "1.05(9)";

/// The Fig. 3 inset.
pub struct Fig3Inset;

impl Figure for Fig3Inset {
    fn name(&self) -> &'static str {
        "fig3-inset"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let p = steady_run(
            Params {
                r: 0.9,
                ..base(1089)
            },
            b,
        );
        vec![point("N=1089,r=0.9".into(), p, b)]
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let (_, records) = runs.first().ok_or("fig3-inset: no point")?;
        let pooled = pool(records);
        let dens = pooled.density();
        let a = alpha(records, 7).ok_or("fig3-inset: too few data to fit")?;
        let mut csv = String::from("v_over_rms,count,density,fit,gaussian\n");
        let gauss = |v: f64| (-0.5 * v * v).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let mut data = Vec::new();
        for ((&v, &c), &d) in pooled.centers.iter().zip(&pooled.counts).zip(&dens) {
            let _ = writeln!(csv, "{v},{c},{d},{},{}", a.fit.at(v), gauss(v));
            if c >= 1.0 {
                data.push((v, d));
            }
        }
        let grid: Vec<f64> = (0..=320).map(|k| -8.0 + 0.05 * k as f64).collect();
        let series = vec![
            Series::markers("f(v_x), pooled runs", data, COLORS[0]),
            Series::line(
                format!("fit α = {}", paper_style(a.alpha.0, a.alpha.1)),
                grid.iter()
                    .map(|&v| (v, a.fit.at(v)))
                    .filter(|p| p.1 > 1e-7)
                    .collect(),
                COLORS[1],
            ),
            Series::dashed(
                "Gaussian of the same width",
                grid.iter()
                    .map(|&v| (v, gauss(v)))
                    .filter(|p| p.1 > 1e-7)
                    .collect(),
                COLORS[6],
            ),
        ];
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "runs": records.len(), "alpha": a,
                "alpha_paper_style": paper_style(a.alpha.0, a.alpha.1),
                "f0_b_unit_free": paper_style(a.unit_free.0, a.unit_free.1),
                "paper_f0_b_unit_free": 7.6 * 18.9f64.powf(-1.0 / 1.05),
                "method": super::alpha_method::DECLARED.label(),
                "paper": PAPER_ALPHA}),
            panels: vec![Panel {
                chart: Chart {
                    title: "f(v_x) at N = 1089, r = 0.9, δ = 1",
                    x_label: "v_x / rms",
                    y_label: "f",
                    log_x: false,
                    log_y: true,
                },
                series,
            }],
        })
    }
}
