//! The paper's α at strong dissipation (r = 0.2, N = 1089) for δ = -0.5,
//! -0.25 and 0.5, against the large-velocity theory α = (3 - 2δ)/2.

use super::ensemble::RunRecord;
use super::fig3::alpha_curves;
use super::plan::{Budget, Point, base, point, steady_run};
use super::plot::{COLORS, Chart, Marker, Panel, Series};
use super::{Figure, Reduced};
use crate::physics::Params;

/// How far right of its δ each of the paper's points is drawn.
const PAPER_OFFSET: f64 = 0.03;

/// The paper's α at r = 0.2, N = 1089 (text after Fig. 3): `(δ, α, error)`
/// = 2.10(9), 1.90(9), 1.10(7).
pub const PAPER_ALPHA: [(f64, f64, f64); 3] =
    [(-0.5, 2.10, 0.09), (-0.25, 1.90, 0.09), (0.5, 1.10, 0.07)];

/// α at r = 0.2.
pub struct AlphaR02;

impl Figure for AlphaR02 {
    fn name(&self) -> &'static str {
        "alpha-r02"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        PAPER_ALPHA
            .iter()
            .map(|&(delta, _, _)| {
                let p = steady_run(
                    Params {
                        r: 0.2,
                        delta,
                        ..base(1089)
                    },
                    b,
                );
                point(format!("delta={delta}"), p, b)
            })
            .collect()
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let (csv, json, mut series) = alpha_curves(self.name(), runs, |p| p.delta);
        // the paper's points drawn beside ours, not over them
        let paper: Vec<(f64, f64, f64)> = PAPER_ALPHA
            .iter()
            .map(|p| (p.0 + PAPER_OFFSET, p.1, p.2))
            .collect();
        series.push(
            Series::triples(
                format!("paper (drawn {PAPER_OFFSET} to the right)"),
                &paper,
                COLORS[6],
            )
            .shape(Marker::Diamond),
        );
        series.push(Series::dashed(
            "large-velocity theory (3 - 2δ)/2",
            vec![(-0.5, 2.0), (0.5, 1.0)],
            COLORS[6],
        ));
        Ok(Reduced {
            csv,
            json,
            panels: vec![Panel {
                chart: Chart {
                    title: "α at r = 0.2, N = 1089",
                    x_label: "δ",
                    y_label: "α",
                    log_x: false,
                    log_y: false,
                },
                series,
            }],
        })
    }
}
