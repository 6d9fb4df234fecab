//! Charts with plotters, in the font shipped in `assets/` (nothing depends
//! on system fonts), written as PNG atomically.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

use crate::experiment::files;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the shipped font parses"));
    });
}

/// One data set of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (none if empty).
    pub name: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
    /// Symmetric error bars on y, if any.
    pub errors: Option<Vec<f64>>,
    /// Draw as a line (else markers).
    pub line: bool,
    /// Dashed line.
    pub dashed: bool,
    /// Markers as rings around other markers (a flag on those points).
    pub ring: bool,
    /// Colour.
    pub color: RGBColor,
}

impl Series {
    /// Markers with error bars.
    pub fn data(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        errors: Vec<f64>,
        color: RGBColor,
    ) -> Self {
        Series {
            name: name.into(),
            points,
            errors: Some(errors),
            line: false,
            dashed: false,
            ring: false,
            color,
        }
    }

    /// [`Series::data`] from `(x, y, error)` triples; an error that is not
    /// finite draws no bar.
    pub fn triples(name: impl Into<String>, triples: &[(f64, f64, f64)], color: RGBColor) -> Self {
        Series::data(
            name,
            triples.iter().map(|p| (p.0, p.1)).collect(),
            triples
                .iter()
                .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                .collect(),
            color,
        )
    }

    /// Markers without error bars.
    pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            errors: None,
            ..Series::data(name, points, Vec::new(), color)
        }
    }

    /// Rings around the points `points` (a flag on another series' markers).
    pub fn rings(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            ring: true,
            ..Series::markers(name, points, color)
        }
    }

    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            name: name.into(),
            points,
            errors: None,
            line: true,
            dashed: false,
            ring: false,
            color,
        }
    }

    /// A dashed line.
    pub fn dashed(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            dashed: true,
            ..Series::line(name, points, color)
        }
    }
}

/// The colours of successive series (Okabe–Ito, readable with colour blindness).
pub const COLORS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Where a chart's legend goes (inside the plotting area, off the data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Legend {
    /// Upper left corner.
    UpperLeft,
    /// Top, centred.
    UpperMiddle,
    /// Upper right corner.
    UpperRight,
    /// Right edge, centred.
    MiddleRight,
    /// Lower left corner.
    LowerLeft,
    /// Lower right corner.
    LowerRight,
    /// Its upper left corner at this point of the data `(x, y)` (where no
    /// corner is free of data).
    At(f64, f64),
    /// The corner (of the six above) whose box, sized from the number of
    /// entries, holds the fewest data points.
    Emptiest,
}

/// The legend corner whose box (60% of the width, 6% of the height an
/// entry plus a margin) holds the fewest of `points` (in the chart's
/// coordinates), the first in the order upper left, upper right, lower
/// left, lower right, upper middle, middle right on a tie.
fn emptiest_corner(
    points: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    entries: usize,
) -> SeriesLabelPosition {
    let (w, h) = (0.6, (0.06 * entries as f64 + 0.04).min(0.9));
    let boxes = [
        (SeriesLabelPosition::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - w, 1.0),
            (1.0 - h, 1.0),
        ),
        (SeriesLabelPosition::LowerLeft, (0.0, w), (0.0, h)),
        (SeriesLabelPosition::LowerRight, (1.0 - w, 1.0), (0.0, h)),
        (
            SeriesLabelPosition::UpperMiddle,
            (0.5 - w / 2.0, 0.5 + w / 2.0),
            (1.0 - h, 1.0),
        ),
        (
            SeriesLabelPosition::MiddleRight,
            (1.0 - w, 1.0),
            (0.5 - h / 2.0, 0.5 + h / 2.0),
        ),
    ];
    let inside = |(a, b): (f64, f64), (c, d): (f64, f64)| {
        points
            .iter()
            .filter(|&&(x, y)| {
                let (u, v) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
                (a..=b).contains(&u) && (c..=d).contains(&v)
            })
            .count()
    };
    boxes
        .into_iter()
        .min_by_key(|(_, bx, by)| inside(*bx, *by))
        .map(|(p, _, _)| p)
        .expect("six corners")
}

/// A chart's frame.
pub struct Chart<'a> {
    /// Title.
    pub title: &'a str,
    /// x axis label.
    pub x_label: &'a str,
    /// y axis label.
    pub y_label: &'a str,
    /// Plot log10 of x, labelled as powers of ten.
    pub log_x: bool,
    /// Plot log10 of y, labelled as powers of ten.
    pub log_y: bool,
    /// Where the legend goes.
    pub legend: Legend,
}

/// One chart of a figure: its frame and its data.
pub struct Panel {
    /// The frame.
    pub chart: Chart<'static>,
    /// The curves and points.
    pub series: Vec<Series>,
}

/// Draws `panels` into a PNG at `path`: one panel 900 × 620, more in rows
/// of two panels of 800 × 580.
pub fn draw(path: &Path, panels: &[Panel]) -> Result<(), String> {
    register_font();
    let (cols, rows) = match panels.len() {
        0 => return Err(format!("{}: no panel", path.display())),
        1 => (1, 1),
        n => (2, n.div_ceil(2)),
    };
    let (pw, ph) = if cols == 1 {
        (900u32, 620u32)
    } else {
        (800, 580)
    };
    let (w, h) = (pw * cols as u32, ph * rows as u32);
    let mut buffer = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(&areas) {
            draw_panel(area, &panel.chart, &panel.series)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    write_png(path, w, h, buffer)
}

/// Draws one chart into `root`.
fn draw_panel(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    chart: &Chart<'_>,
    series: &[Series],
) -> Result<(), String> {
    let tx = |x: f64| if chart.log_x { x.log10() } else { x };
    let tf = |y: f64| if chart.log_y { y.log10() } else { y };
    let usable = |x: f64, y: f64| {
        x.is_finite() && y.is_finite() && (!chart.log_y || y > 0.0) && (!chart.log_x || x > 0.0)
    };
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for s in series {
        for (k, &(x, y)) in s.points.iter().enumerate() {
            let e = s.errors.as_ref().map_or(0.0, |e| e[k]);
            if !usable(x, y) {
                continue;
            }
            xs.push(tx(x));
            ys.push(tf(y));
            if e > 0.0 && (!chart.log_y || y - e > 0.0) {
                ys.push(tf(y - e));
                ys.push(tf(y + e));
            }
        }
    }
    if xs.is_empty() {
        // A measurement that found nothing (no clusters in a short run,
        // say) still gets its panel, saying so; the CSV has the zeros.
        root.titled(chart.title, ("sans-serif", 24))
            .and_then(|a| {
                let (w, h) = a.dim_in_pixel();
                a.draw(&Text::new(
                    "nothing to plot: no data points (see the CSV)",
                    (w as i32 / 2 - 190, h as i32 / 2),
                    ("sans-serif", 18),
                ))
            })
            .map_err(|e| e.to_string())?;
        return Ok(());
    }
    let (x0, x1) = bounds(&xs);
    let (y0, y1) = bounds(&ys);
    {
        let mut c = ChartBuilder::on(root)
            .caption(chart.title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let (log_x, log_y) = (chart.log_x, chart.log_y);
        c.configure_mesh()
            .x_desc(chart.x_label)
            .y_desc(chart.y_label)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .y_label_formatter(&|v| {
                if log_y {
                    two_digits(10f64.powf(*v))
                } else {
                    short(*v)
                }
            })
            .x_label_formatter(&|v| {
                if log_x {
                    two_digits(10f64.powf(*v))
                } else {
                    short(*v)
                }
            })
            .draw()
            .map_err(|e| e.to_string())?;
        for s in series {
            let style = ShapeStyle::from(&s.color).stroke_width(2);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(|&&(x, y)| usable(x, y))
                .map(|&(x, y)| (tx(x), tf(y)))
                .collect();
            let color = s.color;
            if s.line {
                let anno = if s.dashed {
                    c.draw_series(DashedLineSeries::new(pts, 8, 6, style))
                } else {
                    c.draw_series(LineSeries::new(pts, style))
                }
                .map_err(|e| e.to_string())?;
                if !s.name.is_empty() {
                    anno.label(&s.name)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
                }
            } else if s.ring {
                let ring = ShapeStyle::from(&color).stroke_width(2);
                let anno = c
                    .draw_series(pts.iter().map(|&(x, y)| Circle::new((x, y), 8, ring)))
                    .map_err(|e| e.to_string())?;
                if !s.name.is_empty() {
                    anno.label(&s.name)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 8, ring));
                }
            } else {
                let anno = c
                    .draw_series(
                        pts.iter()
                            .map(|&(x, y)| Circle::new((x, y), 4, color.filled())),
                    )
                    .map_err(|e| e.to_string())?;
                if !s.name.is_empty() {
                    anno.label(&s.name)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
                }
                if let Some(errors) = &s.errors {
                    let bars = s.points.iter().zip(errors).filter_map(|(&(x, y), &e)| {
                        let ok = usable(x, y) && e > 0.0 && (!log_y || y - e > 0.0);
                        ok.then(|| {
                            ErrorBar::new_vertical(tx(x), tf(y - e), tf(y), tf(y + e), color, 8)
                        })
                    });
                    c.draw_series(bars).map_err(|e| e.to_string())?;
                }
            }
        }
        let position = match chart.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::UpperMiddle => SeriesLabelPosition::UpperMiddle,
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
            Legend::At(x, y) => {
                let (px, py) = c.backend_coord(&(tx(x), tf(y)));
                let (bx, by) = c.plotting_area().get_base_pixel();
                SeriesLabelPosition::Coordinate(px - bx, py - by)
            }
            Legend::Emptiest => {
                let entries = series.iter().filter(|s| !s.name.is_empty()).count();
                let points: Vec<(f64, f64)> = series
                    .iter()
                    .flat_map(|s| s.points.iter())
                    .filter(|&&(x, y)| usable(x, y))
                    .map(|&(x, y)| (tx(x), tf(y)))
                    .collect();
                emptiest_corner(&points, (x0, x1), (y0, y1), entries)
            }
        };
        c.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .position(position)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Writes an RGB buffer of `w × h` pixels as a PNG file.
pub(crate) fn write_png(path: &Path, w: u32, h: u32, buffer: Vec<u8>) -> Result<(), String> {
    let img = image::RgbImage::from_raw(w, h, buffer).ok_or("bad buffer")?;
    files::write_png(path, &img.into()).map_err(|e| e.to_string())
}

fn bounds(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let pad = ((hi - lo) * 0.06).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// `v` to two significant digits (the ticks of a log axis fall between
/// powers of ten).
fn two_digits(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return short(v);
    }
    let scale = 10f64.powi(v.log10().floor() as i32 - 1);
    short((v / scale).round() * scale)
}

fn short(v: f64) -> String {
    if v.abs() < 1e-9 {
        "0".into()
    } else if (1e-2..1e4).contains(&v.abs()) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// An error bar, 0 where undefined (one run).
pub fn finite(e: f64) -> f64 {
    if e.is_finite() { e } else { 0.0 }
}
