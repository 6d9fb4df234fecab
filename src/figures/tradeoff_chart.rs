//! The chart of `granular-gas tradeoff`: error against cost on log-log
//! axes, one row per scene, three panels per row (the error of `T_eq`
//! against wall seconds per simulated second and per independent sample,
//! and the error of the distribution's shape against wall seconds per
//! simulated second), with the Pareto front drawn through the points no
//! other point beats on both axes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plot::{COLORS, Ticks, register_font, write_png};
use crate::experiment::tradeoff::{Row, SceneResult, pareto_front};

/// The groups of points, with their colours and legend names.
const GROUPS: [(&str, &str, usize); 6] = [
    ("event-driven", "paper", 6),
    ("event-driven", "N", 0),
    ("event-driven", "f_dr", 1),
    ("event-driven", "t_c", 2),
    ("event-driven", "averaging", 3),
    ("soft-disk", "stiffness", 4),
];

fn group_name(method: &str, knob: &str) -> String {
    match (method, knob) {
        ("event-driven", "paper") => "event-driven, paper's settings".into(),
        ("event-driven", k) => format!("event-driven, other {k}"),
        _ => "soft disks (spring-dashpot)".into(),
    }
}

/// What one panel plots.
#[derive(Clone, Copy)]
enum Panel {
    TeqPerSimS,
    TeqPerSample,
    ShapePerSimS,
}

impl Panel {
    fn point(self, r: &Row) -> Option<(f64, f64)> {
        let m = r.measurement?;
        // An error is never claimed below the run's own standard error.
        let e_t = r.error_t_eq.max(r.error_t_eq_err);
        let p = match self {
            Panel::TeqPerSimS => (m.cost_per_sim_s(), e_t),
            Panel::TeqPerSample => (m.cost_per_sample(), e_t),
            Panel::ShapePerSimS => (m.cost_per_sim_s(), r.error_shape.max(r.error_shape_err)),
        };
        (p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite()).then_some(p)
    }

    fn theory_error(self, s: &SceneResult) -> f64 {
        let mf = s.rows.iter().find(|r| r.method == "mean-field");
        mf.map_or(f64::NAN, |r| match self {
            Panel::ShapePerSimS => r.error_shape.max(r.error_shape_err),
            _ => r.error_t_eq.max(r.error_t_eq_err),
        })
    }

    fn reference_error(self, s: &SceneResult) -> f64 {
        let r = &s.reference;
        match self {
            Panel::ShapePerSimS => r.kurtosis_err / r.kurtosis,
            _ => r.t_eq_err / r.t_eq,
        }
    }

    fn labels(self) -> (&'static str, &'static str) {
        match self {
            Panel::TeqPerSimS => ("wall s per simulated s", "error of T_eq (relative)"),
            Panel::TeqPerSample => (
                "wall s per independent sample of T_eq",
                "error of T_eq (relative)",
            ),
            Panel::ShapePerSimS => (
                "wall s per simulated s",
                "error of kurtosis of v_x (relative)",
            ),
        }
    }
}

fn decades(lo: f64, hi: f64) -> (f64, f64) {
    (
        10f64.powf(lo.log10().floor()),
        10f64.powf(hi.log10().ceil()),
    )
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    s: &SceneResult,
    panel: Panel,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let pts: Vec<(f64, f64, usize)> = s
        .rows
        .iter()
        .enumerate()
        .filter_map(|(k, r)| panel.point(r).map(|(x, y)| (x, y, k)))
        .collect();
    let theory = panel.theory_error(s);
    let floor = panel.reference_error(s);
    let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let mut ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    ys.extend(
        [theory, floor]
            .into_iter()
            .filter(|v| v.is_finite() && *v > 0.0),
    );
    if xs.is_empty() {
        return Err(format!("{}: no finished runs to plot", s.scene.name()));
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (x0, x1) = decades(min(&xs), max(&xs));
    let (y0, y1) = decades(min(&ys).max(1e-6), max(&ys));
    let (x_label, y_label) = panel.labels();
    let x_ticks = Ticks::new((x0.log10(), x1.log10()), true);
    let y_ticks = Ticks::new((y0.log10(), y1.log10()), true);
    let mut c = ChartBuilder::on(area)
        .caption(s.scene.title(), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(err)?;
    c.configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .x_label_formatter(&|v| x_ticks.label(v.log10()))
        .y_label_formatter(&|v| y_ticks.label(v.log10()))
        .draw()
        .map_err(err)?;
    if theory.is_finite() && theory > 0.0 {
        let color = COLORS[5];
        c.draw_series(DashedLineSeries::new(
            [(x0, theory), (x1, theory)],
            8,
            6,
            ShapeStyle::from(&color).stroke_width(2),
        ))
        .map_err(err)?;
    }
    if floor.is_finite() && floor > 0.0 {
        let grey = RGBColor(150, 150, 150);
        c.draw_series(DashedLineSeries::new(
            [(x0, floor), (x1, floor)],
            3,
            4,
            ShapeStyle::from(&grey).stroke_width(1),
        ))
        .map_err(err)?;
    }
    let front = pareto_front(&pts);
    let front_color = RGBColor(120, 120, 120);
    c.draw_series(LineSeries::new(
        front.iter().map(|p| (p.0, p.1)),
        ShapeStyle::from(&front_color).stroke_width(2),
    ))
    .map_err(err)?;
    for (method, knob, ci) in GROUPS {
        let color = COLORS[ci];
        let mine: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| s.rows[p.2].method == method && s.rows[p.2].knob == knob)
            .map(|p| (p.0, p.1))
            .collect();
        if mine.is_empty() {
            continue;
        }
        if method == "soft-disk" {
            c.draw_series(
                mine.iter()
                    .map(|&p| TriangleMarker::new(p, 6, color.filled())),
            )
            .map_err(err)?;
        } else {
            c.draw_series(mine.iter().map(|&p| Circle::new(p, 5, color.filled())))
                .map_err(err)?;
        }
    }
    // Name the points on the front, each label where it covers no marker
    // and no other label (pixel boxes; the nearest free offset).
    let font = ("sans-serif", 12).into_font().color(&BLACK);
    let marker_px: Vec<(i32, i32)> = pts.iter().map(|p| c.backend_coord(&(p.0, p.1))).collect();
    let mut taken: Vec<(i32, i32, i32, i32)> = marker_px
        .iter()
        .map(|&(x, y)| (x - 7, y - 7, x + 7, y + 7))
        .collect();
    let (bx, by) = area.get_base_pixel();
    let (ax, ay) = c.plotting_area().get_base_pixel();
    let (aw, ah) = c.plotting_area().dim_in_pixel();
    let fits = |b: (i32, i32, i32, i32)| {
        b.0 >= ax && b.1 >= ay && b.2 <= ax + aw as i32 && b.3 <= ay + ah as i32
    };
    let overlaps = |a: (i32, i32, i32, i32), b: &(i32, i32, i32, i32)| {
        a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
    };
    for p in &front {
        let text = short_setting(&s.rows[p.2]);
        let (tw, th) = area
            .estimate_text_size(&text, &font)
            .map_or((7 * text.len() as i32, 12), |d| (d.0 as i32, d.1 as i32));
        let (px, py) = c.backend_coord(&(p.0, p.1));
        let offsets = (1..=4).flat_map(|k| {
            let d = 8 * k;
            [
                (d, -th - d / 2),
                (d, d / 2),
                (-tw - d, -th - d / 2),
                (-tw - d, d / 2),
                (-tw / 2, -th - d),
                (-tw / 2, d),
            ]
        });
        let placed = offsets
            .map(|(dx, dy)| (px + dx, py + dy, px + dx + tw, py + dy + th))
            .find(|b| fits(*b) && !taken.iter().any(|t| overlaps(*b, t)));
        let Some(b) = placed else { continue };
        taken.push(b);
        area.draw(&Text::new(text, (b.0 - bx, b.1 - by), font.clone()))
            .map_err(err)?;
    }
    Ok(())
}

/// The legend shared by all panels, in a band across the top.
fn draw_legend(area: &DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let font = ("sans-serif", 15).into_font().color(&BLACK);
    let note = ("sans-serif", 14).into_font().color(&RGBColor(60, 60, 60));
    area.draw(&Text::new(
        "Error: |X / X_ref - 1| against the converged reference, never drawn below the run's own \
         standard error. Runs that stopped on a detected failure are listed in tradeoff.csv, not drawn.",
        (20, 8),
        note,
    ))
            .map_err(e)?;
    let mut x = 20;
    let y = 50;
    let lines: [(&str, RGBColor, bool); 3] = [
        ("mean-field theory (no cost)", COLORS[5], true),
        ("reference's own std. error", RGBColor(150, 150, 150), true),
        ("Pareto front", RGBColor(120, 120, 120), false),
    ];
    for (name, color, dashed) in lines {
        if dashed {
            for k in 0..3 {
                area.draw(&PathElement::new(
                    vec![(x + 10 * k, y), (x + 10 * k + 6, y)],
                    ShapeStyle::from(&color).stroke_width(2),
                ))
                .map_err(e)?;
            }
        } else {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 26, y)],
                ShapeStyle::from(&color).stroke_width(2),
            ))
            .map_err(e)?;
        }
        area.draw(&Text::new(name, (x + 34, y - 8), font.clone()))
            .map_err(e)?;
        x += 44 + 8 * name.len() as i32;
    }
    let y = 80;
    x = 20;
    for (method, knob, ci) in GROUPS {
        let color = COLORS[ci];
        if method == "soft-disk" {
            area.draw(&TriangleMarker::new((x + 8, y), 6, color.filled()))
                .map_err(e)?;
        } else {
            area.draw(&Circle::new((x + 8, y), 5, color.filled()))
                .map_err(e)?;
        }
        let name = group_name(method, knob);
        area.draw(&Text::new(name.clone(), (x + 20, y - 8), font.clone()))
            .map_err(e)?;
        x += 34 + 8 * name.len() as i32;
    }
    Ok(())
}

/// A short name for a point's label.
fn short_setting(r: &Row) -> String {
    if r.knob == "paper" {
        return "paper".into();
    }
    if r.method == "soft-disk" {
        // "t_contact=0.1 t_free, 15 steps/contact" → "soft 0.1, 15"
        let parts: Vec<&str> = r.setting.split([',', '=', ' ']).collect();
        let frac = parts.get(1).copied().unwrap_or("?");
        let steps = parts.iter().rev().nth(1).copied().unwrap_or("?");
        return format!("soft {frac}, {steps}");
    }
    r.setting.clone()
}

/// Draws the chart of `results` (one row per scene) into a PNG at `path`.
pub fn draw(path: &Path, results: &[SceneResult]) -> Result<(), String> {
    register_font();
    let band = 100u32;
    let (w, h) = (1800u32, band + 560 * results.len().max(1) as u32);
    let mut buffer = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (top, body) = root.split_vertically(band);
        draw_legend(&top)?;
        let rows = body.split_evenly((results.len().max(1), 3));
        for (k, s) in results.iter().enumerate() {
            for (j, panel) in [Panel::TeqPerSimS, Panel::TeqPerSample, Panel::ShapePerSimS]
                .into_iter()
                .enumerate()
            {
                draw_panel(&rows[3 * k + j], s, panel)?;
            }
        }
        root.present().map_err(|e| e.to_string())?;
    }
    write_png(path, w, h, buffer)
}
