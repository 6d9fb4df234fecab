//! Charts with plotters, in the font shipped in `assets/` (nothing depends
//! on system fonts), written as PNG atomically.
//!
//! The legend is placed by construction where nothing is drawn: the chart
//! is first drawn without grid and legend into a scratch buffer, every
//! non-white pixel of its plotting area is data (markers, error bars,
//! lines), and the legend goes to the first place (corners, edge middles,
//! then a scan of the area) whose box, with a margin, holds none of them;
//! where no such place exists the plot narrows and the legend goes to its
//! right, outside the axes. Series are told apart by colour (Okabe–Ito)
//! and by marker shape; a marker's fill grades a point (filled, half,
//! open), a line's stroke shows in its legend entry as drawn.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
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

/// The shape of a series' markers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// A disk.
    Circle,
    /// A triangle, apex up (the paper's N = 1089).
    Triangle,
    /// A square (the paper's N = 11025).
    Square,
    /// A diamond.
    Diamond,
    /// A triangle, apex down.
    InvertedTriangle,
}

/// Marker shapes of successive series, beside [`COLORS`].
pub const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::InvertedTriangle,
];

/// How much of a marker is filled: the grade of a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fill {
    /// Filled: all of the point's runs passed their stationarity test.
    Full,
    /// Lower half filled: some did.
    Half,
    /// Outline only: none did.
    Open,
}

impl Fill {
    /// The grade of a point of which `passed` of `runs` runs passed their
    /// stationarity test.
    pub fn grade(passed: usize, runs: usize) -> Fill {
        if runs > 0 && passed == runs {
            Fill::Full
        } else if passed > 0 {
            Fill::Half
        } else {
            Fill::Open
        }
    }
}

/// Line styles of successive line series.
pub const STROKES: [Stroke; 3] = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted];

/// How a series' points are joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line.
    Solid,
    /// Dashes of 8 px, gaps of 6 px.
    Dashed,
    /// Dots of 2 px, gaps of 4 px.
    Dotted,
}

/// One data set of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (none if empty).
    pub name: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
    /// Symmetric error bars on y, if any (0: no bar).
    pub errors: Option<Vec<f64>>,
    /// The line through the points, if any.
    pub stroke: Option<Stroke>,
    /// The markers at the points, if any.
    pub marker: Option<Marker>,
    /// The markers' fill (and the legend entry's).
    pub fill: Fill,
    /// Each point's fill, where points differ (overrides `fill`).
    pub fills: Option<Vec<Fill>>,
    /// Colour.
    pub color: RGBColor,
}

impl Series {
    /// Filled circles with error bars.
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
            stroke: None,
            marker: Some(Marker::Circle),
            fill: Fill::Full,
            fills: None,
            color,
        }
    }

    /// [`Series::data`] from `(x, y, error)` triples; an error that is not
    /// finite draws no bar.
    pub fn triples(name: impl Into<String>, triples: &[(f64, f64, f64)], color: RGBColor) -> Self {
        Series::data(
            name,
            triples.iter().map(|p| (p.0, p.1)).collect(),
            triples.iter().map(|p| finite(p.2)).collect(),
            color,
        )
    }

    /// Filled circles without error bars.
    pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            errors: None,
            ..Series::data(name, points, Vec::new(), color)
        }
    }

    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            name: name.into(),
            points,
            errors: None,
            stroke: Some(Stroke::Solid),
            marker: None,
            fill: Fill::Full,
            fills: None,
            color,
        }
    }

    /// A dashed line.
    pub fn dashed(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series::line(name, points, color).stroke(Stroke::Dashed)
    }

    /// A dotted line.
    pub fn dotted(name: impl Into<String>, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series::line(name, points, color).stroke(Stroke::Dotted)
    }

    /// A legend entry of words only (nothing drawn in the plot).
    pub fn note(text: impl Into<String>) -> Self {
        Series {
            marker: None,
            ..Series::markers(text, Vec::new(), COLORS[6])
        }
    }

    /// The same with markers of `shape`.
    pub fn shape(self, shape: Marker) -> Self {
        Series {
            marker: Some(shape),
            ..self
        }
    }

    /// The same with markers filled as `fill`.
    pub fn filled(self, fill: Fill) -> Self {
        Series { fill, ..self }
    }

    /// The same with each point's own fill (its grade).
    pub fn graded(self, fills: Vec<Fill>) -> Self {
        Series {
            fills: Some(fills),
            ..self
        }
    }

    /// The same joined by a line of `stroke`.
    pub fn stroke(self, stroke: Stroke) -> Self {
        Series {
            stroke: Some(stroke),
            ..self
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

/// The colours of the grid lines (nothing else is drawn in them).
pub const GRID: [RGBColor; 2] = [RGBColor(214, 214, 214), RGBColor(236, 236, 236)];

/// Appends to `series` the legend entries that explain the fill grades
/// present in it (black circles).
pub fn add_grade_legend(series: &mut Vec<Series>) {
    let present = |f: Fill| {
        series.iter().any(|s| {
            s.marker.is_some()
                && !s.points.is_empty()
                && match &s.fills {
                    Some(v) => v.contains(&f),
                    None => s.fill == f,
                }
        })
    };
    // only worth explaining when some point is not filled
    if !present(Fill::Half) && !present(Fill::Open) {
        return;
    }
    let entries: Vec<Series> = [
        (Fill::Full, "filled: all runs steady"),
        (Fill::Half, "half-filled: some runs steady (no value)"),
        (Fill::Open, "open: no runs steady (no value)"),
    ]
    .into_iter()
    .filter(|&(fill, _)| present(fill))
    .map(|(fill, text)| Series::markers(text, Vec::new(), COLORS[6]).filled(fill))
    .collect();
    series.extend(entries);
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
}

/// One chart of a figure: its frame and its data.
pub struct Panel {
    /// The frame.
    pub chart: Chart<'static>,
    /// The curves and points.
    pub series: Vec<Series>,
}

impl Panel {
    /// A chart titled `title` with axis labels `x_label`, `y_label`, log
    /// axes where `(log_x, log_y)` say, and `series` in it.
    pub fn new(
        title: &'static str,
        (x_label, y_label): (&'static str, &'static str),
        (log_x, log_y): (bool, bool),
        series: Vec<Series>,
    ) -> Self {
        Panel {
            chart: Chart {
                title,
                x_label,
                y_label,
                log_x,
                log_y,
            },
            series,
        }
    }
}

/// A rectangle of pixels, `[x0, x1) × [y0, y1)` from the image's top left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge (exclusive).
    pub x1: i32,
    /// Bottom edge (exclusive).
    pub y1: i32,
}

/// What to draw.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Draw the legends (their places are found either way).
    pub legends: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { legends: true }
    }
}

/// A figure drawn into memory.
pub struct Rendered {
    /// The picture.
    pub image: image::RgbImage,
    /// Where each panel's legend is (or would be), panels in order; None
    /// for a panel with no legend entry.
    pub legends: Vec<Option<Rect>>,
    /// Each panel's plotting area (inside the axes).
    pub plots: Vec<Option<Rect>>,
}

/// Pixel size of a figure of `panels` panels: one panel 900 × 620, more
/// in rows of two panels of 800 × 580.
fn layout(panels: usize) -> (usize, usize, u32, u32) {
    let (cols, rows) = match panels {
        1 => (1, 1),
        n => (2, n.div_ceil(2)),
    };
    let (pw, ph) = if cols == 1 {
        (900u32, 620u32)
    } else {
        (800, 580)
    };
    (cols, rows, pw, ph)
}

/// Draws `panels` into memory (see [`draw`]).
pub fn render(panels: &[Panel], options: Options) -> Result<Rendered, String> {
    register_font();
    if panels.is_empty() {
        return Err("no panel".into());
    }
    let (cols, rows, pw, ph) = layout(panels.len());
    let (w, h) = (pw * cols as u32, ph * rows as u32);
    let mut buffer = vec![255u8; (w * h * 3) as usize];
    let mut legends = Vec::new();
    let mut plots = Vec::new();
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(&areas) {
            let (legend, plot) = draw_panel(area, &panel.chart, &panel.series, options)?;
            let (bx, by) = area.get_base_pixel();
            let shift = |r: Rect| Rect {
                x0: r.x0 + bx,
                x1: r.x1 + bx,
                y0: r.y0 + by,
                y1: r.y1 + by,
            };
            legends.push(legend.map(shift));
            plots.push(plot.map(shift));
        }
        root.present().map_err(|e| e.to_string())?;
    }
    let image = image::RgbImage::from_raw(w, h, buffer).ok_or("bad buffer")?;
    Ok(Rendered {
        image,
        legends,
        plots,
    })
}

/// Draws `panels` into a PNG at `path`: one panel 900 × 620, more in rows
/// of two panels of 800 × 580.
pub fn draw(path: &Path, panels: &[Panel]) -> Result<(), String> {
    let rendered =
        render(panels, Options::default()).map_err(|e| format!("{}: {e}", path.display()))?;
    files::write_png(path, &rendered.image.into()).map_err(|e| e.to_string())
}

/// A chart's transforms and ranges (in plotted coordinates: log10 where
/// an axis is logarithmic).
struct Frame<'a> {
    chart: &'a Chart<'a>,
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame<'_> {
    fn tx(&self, x: f64) -> f64 {
        if self.chart.log_x { x.log10() } else { x }
    }
    fn ty(&self, y: f64) -> f64 {
        if self.chart.log_y { y.log10() } else { y }
    }
    fn usable(&self, x: f64, y: f64) -> bool {
        x.is_finite()
            && y.is_finite()
            && (!self.chart.log_y || y > 0.0)
            && (!self.chart.log_x || x > 0.0)
    }
}

type Cartesian<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The axes of `frame` on `area` (with the grid or without).
fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    frame: &Frame<'_>,
    grid: bool,
) -> Result<Cartesian<'a, DB>, String> {
    let xf = Ticks::new(frame.x, frame.chart.log_x);
    let yf = Ticks::new(frame.y, frame.chart.log_y);
    // m×10ⁿ tick labels are wider than plain numbers: room for them and
    // the axis description beside them
    let y_area = if yf.scientific { 104 } else { 76 };
    let mut c = ChartBuilder::on(area)
        .caption(frame.chart.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(y_area)
        .build_cartesian_2d(frame.x.0..frame.x.1, frame.y.0..frame.y.1)
        .map_err(|e| e.to_string())?;
    let x_label = |v: &f64| xf.label(*v);
    let y_label = |v: &f64| yf.label(*v);
    let mut mesh = c.configure_mesh();
    mesh.x_desc(frame.chart.x_label)
        .y_desc(frame.chart.y_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .bold_line_style(GRID[0])
        .light_line_style(GRID[1])
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label);
    if !grid {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(|e| e.to_string())?;
    Ok(c)
}

/// Vertices of a marker of `shape` about the origin (pixels, y down).
fn outline(shape: Marker) -> Vec<(f64, f64)> {
    const R: f64 = 6.0;
    match shape {
        Marker::Circle => (0..24)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 24.0;
                (R * a.cos(), R * a.sin())
            })
            .collect(),
        Marker::Square => {
            let s = 0.88 * R;
            vec![(-s, -s), (s, -s), (s, s), (-s, s)]
        }
        Marker::Triangle => vec![(0.0, -1.2 * R), (1.1 * R, 0.75 * R), (-1.1 * R, 0.75 * R)],
        Marker::InvertedTriangle => {
            vec![(0.0, 1.2 * R), (-1.1 * R, -0.75 * R), (1.1 * R, -0.75 * R)]
        }
        Marker::Diamond => vec![(0.0, -1.3 * R), (R, 0.0), (0.0, 1.3 * R), (-R, 0.0)],
    }
}

/// The part of a convex polygon below its centre (`y ≥ 0`).
fn lower_half(poly: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        if a.1 >= 0.0 {
            out.push(a);
        }
        if (a.1 >= 0.0) != (b.1 >= 0.0) {
            let t = a.1 / (a.1 - b.1);
            out.push((a.0 + t * (b.0 - a.0), 0.0));
        }
    }
    out
}

/// Draws a marker at pixel `(x, y)` of `area`.
fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    shape: Marker,
    fill: Fill,
    color: RGBColor,
) -> Result<(), String> {
    let poly = outline(shape);
    let px = |v: &[(f64, f64)]| -> Vec<(i32, i32)> {
        v.iter()
            .map(|p| (x + p.0.round() as i32, y + p.1.round() as i32))
            .collect()
    };
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    match fill {
        Fill::Full => area
            .draw(&Polygon::new(px(&poly), color.filled()))
            .map_err(err)?,
        Fill::Half => {
            area.draw(&Polygon::new(px(&poly), WHITE.filled()))
                .map_err(err)?;
            area.draw(&Polygon::new(px(&lower_half(&poly)), color.filled()))
                .map_err(err)?;
        }
        Fill::Open => area
            .draw(&Polygon::new(px(&poly), WHITE.filled()))
            .map_err(err)?,
    }
    let mut ring = px(&poly);
    ring.push(ring[0]);
    area.draw(&PathElement::new(ring, color.stroke_width(2)))
        .map_err(err)
}

/// The pieces `(from, to)` of a `length`-pixel line drawn as `stroke`.
fn dashes(length: i32, stroke: Stroke) -> Vec<(i32, i32)> {
    let (on, off) = match stroke {
        Stroke::Solid => return vec![(0, length)],
        Stroke::Dashed => (8, 6),
        Stroke::Dotted => (2, 4),
    };
    (0..length)
        .step_by((on + off) as usize)
        .map(|a| (a, (a + on).min(length)))
        .collect()
}

/// Draws `series` into the axes `c` of `frame`.
fn draw_series<DB: DrawingBackend>(
    c: &mut Cartesian<'_, DB>,
    frame: &Frame<'_>,
    series: &[Series],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    for s in series {
        let style = ShapeStyle::from(&s.color).stroke_width(2);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|&&(x, y)| frame.usable(x, y))
            .map(|&(x, y)| (frame.tx(x), frame.ty(y)))
            .collect();
        match s.stroke {
            Some(Stroke::Solid) => {
                c.draw_series(LineSeries::new(pts.clone(), style))
                    .map_err(err)?;
            }
            Some(Stroke::Dashed) => {
                c.draw_series(DashedLineSeries::new(pts.clone(), 8, 6, style))
                    .map_err(err)?;
            }
            Some(Stroke::Dotted) => {
                c.draw_series(DashedLineSeries::new(pts.clone(), 2, 4, style))
                    .map_err(err)?;
            }
            None => {}
        }
        if let Some(errors) = &s.errors {
            let bars = s.points.iter().zip(errors).filter_map(|(&(x, y), &e)| {
                let ok = frame.usable(x, y) && e > 0.0 && (!frame.chart.log_y || y - e > 0.0);
                ok.then(|| {
                    ErrorBar::new_vertical(
                        frame.tx(x),
                        frame.ty(y - e),
                        frame.ty(y),
                        frame.ty(y + e),
                        style,
                        8,
                    )
                })
            });
            c.draw_series(bars).map_err(err)?;
        }
        if let Some(shape) = s.marker {
            let area = c.plotting_area().strip_coord_spec();
            let (bx, by) = area.get_base_pixel();
            for (k, &(x, y)) in s.points.iter().enumerate() {
                if !frame.usable(x, y) {
                    continue;
                }
                let (px, py) = c.backend_coord(&(frame.tx(x), frame.ty(y)));
                let fill = s.fills.as_ref().map_or(s.fill, |f| f[k]);
                marker(&area, (px - bx, py - by), shape, fill, s.color)?;
            }
        }
    }
    Ok(())
}

/// Legend geometry: entry height, sample width, padding (pixels).
const ENTRY: i32 = 22;
const SAMPLE: i32 = 32;
const PAD: i32 = 8;
/// Free margin kept around a legend's box (pixels).
const CLEARANCE: i32 = 4;

/// Width and height of the legend of `entries` on `area`.
fn legend_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Series],
) -> (i32, i32) {
    let font: TextStyle = ("sans-serif", 16).into();
    let text = entries
        .iter()
        .map(|s| {
            area.estimate_text_size(&s.name, &font)
                .map_or(8 * s.name.len() as u32, |d| d.0)
        })
        .max()
        .unwrap_or(0) as i32;
    (
        PAD + SAMPLE + 8 + text + PAD,
        PAD + ENTRY * entries.len() as i32 + PAD / 2,
    )
}

/// Draws the legend of `entries` with its top left corner at `(x, y)` of
/// `area`.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    (w, h): (i32, i32),
    entries: &[&Series],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))
        .map_err(err)?;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], BLACK))
        .map_err(err)?;
    for (k, s) in entries.iter().enumerate() {
        let cy = y + PAD + ENTRY * k as i32 + ENTRY / 2 - 2;
        let x0 = x + PAD;
        if let Some(stroke) = s.stroke {
            for (a, b) in dashes(SAMPLE, stroke) {
                area.draw(&PathElement::new(
                    vec![(x0 + a, cy), (x0 + b, cy)],
                    s.color.stroke_width(2),
                ))
                .map_err(err)?;
            }
        }
        if s.errors
            .as_ref()
            .is_some_and(|e| e.iter().any(|&v| v > 0.0))
        {
            let mx = x0 + SAMPLE / 2;
            for seg in [
                [(mx, cy - 8), (mx, cy + 8)],
                [(mx - 4, cy - 8), (mx + 4, cy - 8)],
                [(mx - 4, cy + 8), (mx + 4, cy + 8)],
            ] {
                area.draw(&PathElement::new(seg.to_vec(), s.color.stroke_width(2)))
                    .map_err(err)?;
            }
        }
        if let Some(shape) = s.marker {
            marker(area, (x0 + SAMPLE / 2, cy), shape, s.fill, s.color)?;
        }
        area.draw(&Text::new(
            s.name.clone(),
            (x0 + SAMPLE + 8, cy - 9),
            ("sans-serif", 16),
        ))
        .map_err(err)?;
    }
    Ok(())
}

/// Summed-area table of a mask of `w × h` pixels: counts of set pixels in
/// any rectangle in constant time.
struct Occupancy {
    w: i32,
    h: i32,
    sums: Vec<u32>,
}

impl Occupancy {
    fn new(mask: &[bool], w: i32, h: i32) -> Self {
        let stride = (w + 1) as usize;
        let mut sums = vec![0u32; stride * (h + 1) as usize];
        for y in 0..h as usize {
            let mut row = 0;
            for x in 0..w as usize {
                row += mask[y * w as usize + x] as u32;
                sums[(y + 1) * stride + x + 1] = sums[y * stride + x + 1] + row;
            }
        }
        Occupancy { w, h, sums }
    }

    /// Set pixels in `[x0, x1) × [y0, y1)`, clipped to the mask.
    fn count(&self, x0: i32, y0: i32, x1: i32, y1: i32) -> u32 {
        let (x0, x1) = (x0.clamp(0, self.w) as usize, x1.clamp(0, self.w) as usize);
        let (y0, y1) = (y0.clamp(0, self.h) as usize, y1.clamp(0, self.h) as usize);
        if x0 >= x1 || y0 >= y1 {
            return 0;
        }
        let s = (self.w + 1) as usize;
        self.sums[y1 * s + x1] + self.sums[y0 * s + x0]
            - self.sums[y0 * s + x1]
            - self.sums[y1 * s + x0]
    }
}

/// The top left corner (in the plotting area's pixels) of the first box of
/// `w × h` inside a `pw × ph` plotting area that is clear of data, with
/// the corners and edge middles tried first.
fn free_place(occupancy: &Occupancy, (w, h): (i32, i32)) -> Option<(i32, i32)> {
    let (pw, ph) = (occupancy.w, occupancy.h);
    let inset = 10;
    if w + 2 * inset > pw || h + 2 * inset > ph {
        return None;
    }
    let (left, right) = (inset, pw - w - inset);
    let (top, bottom) = (inset, ph - h - inset);
    let (mid_x, mid_y) = ((pw - w) / 2, (ph - h) / 2);
    let anchored = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (mid_x, top),
        (mid_x, bottom),
        (right, mid_y),
        (left, mid_y),
    ];
    let clear = |&(x, y): &(i32, i32)| {
        occupancy.count(
            x - CLEARANCE,
            y - CLEARANCE,
            x + w + CLEARANCE,
            y + h + CLEARANCE,
        ) == 0
    };
    if let Some(p) = anchored.iter().find(|p| clear(p)) {
        return Some(*p);
    }
    (0..)
        .map(|k| top + 6 * k)
        .take_while(|&y| y <= bottom)
        .flat_map(|y| {
            (0..)
                .map(move |k| right - 6 * k)
                .take_while(move |&x| x >= left)
                .map(move |x| (x, y))
        })
        .find(clear)
}

/// Draws one chart into `root`; returns where its legend is and its
/// plotting area (pixels of `root`).
fn draw_panel(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    chart: &Chart<'_>,
    series: &[Series],
    options: Options,
) -> Result<(Option<Rect>, Option<Rect>), String> {
    let probe = Frame {
        chart,
        x: (0.0, 1.0),
        y: (0.0, 1.0),
    };
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for s in series {
        for (k, &(x, y)) in s.points.iter().enumerate() {
            let e = s.errors.as_ref().map_or(0.0, |e| e[k]);
            if !probe.usable(x, y) {
                continue;
            }
            xs.push(probe.tx(x));
            ys.push(probe.ty(y));
            if e > 0.0 && (!chart.log_y || y - e > 0.0) {
                ys.push(probe.ty(y - e));
                ys.push(probe.ty(y + e));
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
        return Ok((None, None));
    }
    let frame = Frame {
        chart,
        x: bounds(&xs),
        y: bounds(&ys),
    };
    let entries: Vec<&Series> = series.iter().filter(|s| !s.name.is_empty()).collect();
    let size = legend_size(root, &entries);
    // Where the data are: the chart drawn alone, without grid or legend.
    let (w, h) = root.dim_in_pixel();
    let mut scratch = vec![255u8; (w * h * 3) as usize];
    let (plot, inside) = {
        let area = BitMapBackend::with_buffer(&mut scratch, (w, h)).into_drawing_area();
        let mut c = axes(&area, &frame, false)?;
        draw_series(&mut c, &frame, series)?;
        let (x0, y0) = c.plotting_area().get_base_pixel();
        let (pw, ph) = c.plotting_area().dim_in_pixel();
        area.present().map_err(|e| e.to_string())?;
        drop(c);
        drop(area);
        let (pw, ph) = (pw as i32, ph as i32);
        let mut mask = vec![false; (pw * ph) as usize];
        for y in 0..ph {
            for x in 0..pw {
                let i = (((y0 + y) as u32 * w + (x0 + x) as u32) * 3) as usize;
                mask[(y * pw + x) as usize] = scratch[i..i + 3] != [255, 255, 255];
            }
        }
        let place = if entries.is_empty() {
            None
        } else {
            free_place(&Occupancy::new(&mask, pw, ph), size)
        };
        (
            Rect {
                x0,
                y0,
                x1: x0 + pw,
                y1: y0 + ph,
            },
            place,
        )
    };
    let (bx, by) = root.get_base_pixel();
    let legend_at;
    let plot_rect;
    if entries.is_empty() || inside.is_some() {
        let mut c = axes(root, &frame, true)?;
        draw_series(&mut c, &frame, series)?;
        legend_at = inside.map(|(x, y)| (plot.x0 + x, plot.y0 + y));
        plot_rect = plot;
    } else {
        // no free place inside: the plot narrows and the legend goes to
        // its right, or the plot shortens and it goes below, whichever
        // keeps more of the plot
        let below = (size.1 + 12) as f64 / h as f64 <= (size.0 + 12) as f64 / w as f64;
        let (plot_area, _) = if below {
            root.split_vertically(h as i32 - size.1 - 12)
        } else {
            root.split_horizontally(w as i32 - size.0 - 12)
        };
        let mut c = axes(&plot_area, &frame, true)?;
        draw_series(&mut c, &frame, series)?;
        let (x0, y0) = c.plotting_area().get_base_pixel();
        let (pw, ph) = c.plotting_area().dim_in_pixel();
        plot_rect = Rect {
            x0: x0 - bx,
            y0: y0 - by,
            x1: x0 - bx + pw as i32,
            y1: y0 - by + ph as i32,
        };
        legend_at = Some(if below {
            (x0 - bx + (pw as i32 - size.0) / 2, h as i32 - size.1 - 6)
        } else {
            (w as i32 - size.0 - 6, y0 - by)
        });
    }
    if let (Some(at), true) = (legend_at, options.legends) {
        draw_legend(root, at, size, &entries)?;
    }
    let legend = legend_at.map(|(x, y)| Rect {
        x0: x,
        y0: y,
        x1: x + size.0 + 1,
        y1: y + size.1 + 1,
    });
    Ok((legend, Some(plot_rect)))
}

fn bounds(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let pad = ((hi - lo) * 0.06).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// One tick formatter for every axis: plain numbers while the axis spans
/// values between 10⁻² and 10⁴, `m×10ⁿ` for every tick of an axis that
/// reaches beyond (so 0.01 never sits beside 1×10⁻³). Log axes are
/// plotted in log10 and labelled by the value.
#[derive(Clone, Copy, Debug)]
pub struct Ticks {
    log: bool,
    scientific: bool,
    /// Decades a log axis spans.
    decades: f64,
}

impl Ticks {
    /// The labels of an axis spanning `range` (plotted coordinates).
    pub fn new(range: (f64, f64), log: bool) -> Self {
        let value = |v: f64| if log { 10f64.powf(v) } else { v };
        let (a, b) = (value(range.0).abs(), value(range.1).abs());
        let big = a.max(b);
        // the smallest non-zero magnitude a tick can take
        let small = if log {
            a.min(b)
        } else {
            (range.1 - range.0).abs() / 10.0
        };
        Ticks {
            log,
            scientific: big >= 1e4 || small < 1e-2,
            decades: if log { (range.1 - range.0).abs() } else { 0.0 },
        }
    }

    /// The label of the tick at plotted coordinate `v`.
    pub fn label(&self, v: f64) -> String {
        let value = if self.log { 10f64.powf(v) } else { v };
        let value = if self.log { round_to(value, 2) } else { value };
        if value.abs() < 1e-12 * (1.0 + v.abs()) && !self.log {
            return "0".into();
        }
        if self.scientific {
            // a log axis of a decade or more labels its decades and half
            // decades only: m×10ⁿ labels at finer steps would overlap
            if self.log && self.decades >= 1.0 {
                let m = value.abs() / 10f64.powf(value.abs().log10().floor());
                let coarse = (m - 1.0).abs() < 1e-6 || (m - 3.2).abs() < 0.05;
                if !coarse {
                    return String::new();
                }
            }
            scientific(value)
        } else {
            let s = format!("{value:.4}");
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        }
    }
}

/// `v` to `digits` significant digits.
fn round_to(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(v.abs().log10().floor() as i32 - digits + 1);
    (v / scale).round() * scale
}

/// `v` as `m×10ⁿ` (`10ⁿ` when the mantissa is 1).
fn scientific(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let n = v.abs().log10().floor() as i32;
    let m = round_to(v / 10f64.powi(n), 2);
    let (m, n) = if m.abs() >= 10.0 {
        (m / 10.0, n + 1)
    } else {
        (m, n)
    };
    let power = format!("10{}", superscript(n));
    if (m.abs() - 1.0).abs() < 1e-9 {
        if m < 0.0 { format!("-{power}") } else { power }
    } else {
        let ms = format!("{m:.1}");
        format!("{}×{power}", ms.trim_end_matches('0').trim_end_matches('.'))
    }
}

fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// An error bar, 0 where undefined (one run).
pub fn finite(e: f64) -> f64 {
    if e.is_finite() { e } else { 0.0 }
}

/// Pixels inside `r` of `img` that are neither white nor a grid line's
/// colour: data (or legend) pixels.
pub fn data_pixels(img: &image::RgbImage, r: Rect) -> usize {
    let mut n = 0;
    for y in r.y0.max(0)..r.y1.min(img.height() as i32) {
        for x in r.x0.max(0)..r.x1.min(img.width() as i32) {
            let p = img.get_pixel(x as u32, y as u32).0;
            let grid = GRID.iter().any(|g| [g.0, g.1, g.2] == p);
            if p != [255, 255, 255] && !grid {
                n += 1;
            }
        }
    }
    n
}

/// Writes an RGB buffer of `w × h` pixels as a PNG file.
pub(crate) fn write_png(path: &Path, w: u32, h: u32, buffer: Vec<u8>) -> Result<(), String> {
    let img = image::RgbImage::from_raw(w, h, buffer).ok_or("bad buffer")?;
    files::write_png(path, &img.into()).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(log_y: bool) -> Chart<'static> {
        Chart {
            title: "test",
            x_label: "x",
            y_label: "y",
            log_x: false,
            log_y,
        }
    }

    /// Data that leave no corner free (a dense grid of markers with error
    /// bars and a line through everything), data in one corner only, and
    /// many entries: the legend never lies over a datum.
    #[test]
    fn legend_covers_no_data() {
        let grid: Vec<(f64, f64, f64)> = (0..15)
            .flat_map(|i| (0..12).map(move |j| (i as f64, 1.0 + j as f64, 0.3)))
            .collect();
        let diagonal: Vec<(f64, f64)> = (0..50)
            .map(|k| (k as f64 * 0.3, 1.0 + k as f64 * 0.22))
            .collect();
        let corner: Vec<(f64, f64)> = (0..30)
            .map(|k| (10.0 + 0.1 * k as f64, 10.0 + 0.05 * k as f64))
            .collect();
        let cases = vec![
            vec![
                Series::triples("dense grid", &grid, COLORS[0]),
                Series::dashed("a dashed line", diagonal.clone(), COLORS[1]),
            ],
            vec![
                Series::markers("upper right only", corner.clone(), COLORS[2]),
                Series::markers("", vec![(0.0, 0.0)], COLORS[3]),
                Series::line("diagonal", diagonal.clone(), COLORS[4]),
            ],
            (0..9)
                .map(|k| {
                    Series::line(
                        format!("series number {k} with a long name"),
                        diagonal.clone(),
                        COLORS[k % 7],
                    )
                    .shape(MARKERS[k % 5])
                })
                .collect(),
        ];
        for (k, series) in cases.into_iter().enumerate() {
            for log_y in [false, true] {
                let panels = [Panel {
                    chart: chart(log_y),
                    series: series.clone(),
                }];
                let bare = render(&panels, Options { legends: false }).unwrap();
                let full = render(&panels, Options::default()).unwrap();
                let r = bare.legends[0].expect("a legend");
                assert_eq!(Some(r), full.legends[0]);
                assert_eq!(
                    data_pixels(&bare.image, r),
                    0,
                    "case {k}: legend over data at {r:?}"
                );
                // and the legend is really drawn there
                assert!(
                    data_pixels(&full.image, r) > 200,
                    "case {k}: no legend drawn"
                );
            }
        }
    }

    #[test]
    fn a_crowded_plot_puts_its_legend_outside_the_axes() {
        let grid: Vec<(f64, f64)> = (0..40)
            .flat_map(|i| (0..30).map(move |j| (i as f64, j as f64)))
            .collect();
        let panels = [Panel {
            chart: chart(false),
            series: vec![Series::markers("everywhere", grid, COLORS[0])],
        }];
        let r = render(&panels, Options::default()).unwrap();
        let (l, p) = (r.legends[0].unwrap(), r.plots[0].unwrap());
        assert!(
            l.x0 >= p.x1 || l.y0 >= p.y1,
            "legend {l:?} neither right of nor below the plot {p:?}"
        );
    }

    #[test]
    fn one_tick_format_per_axis() {
        let plain = Ticks::new((0.0, 1.0), false);
        assert_eq!(plain.label(0.25), "0.25");
        assert_eq!(plain.label(0.0), "0");
        let small = Ticks::new((0.0, 0.004), false);
        assert_eq!(small.label(0.002), "2×10⁻³");
        let big = Ticks::new((0.0, 20000.0), false);
        assert_eq!(big.label(10000.0), "10⁴");
        assert_eq!(big.label(5000.0), "5×10³");
        // a log axis from 10⁻³ to 10 labels every tick the same way
        let log = Ticks::new((-3.0, 1.0), true);
        assert_eq!(log.label(-2.0), "10⁻²");
        assert_eq!(log.label(0.0), "10⁰");
        // ... its decades and half decades only: finer m×10ⁿ would overlap
        assert_eq!(log.label(-1.5), "3.2×10⁻²");
        assert_eq!(log.label(-1.8), "");
        let log_plain = Ticks::new((-1.0, 2.0), true);
        assert_eq!(log_plain.label(0.0), "1");
        assert_eq!(log_plain.label(-1.0), "0.1");
    }

    #[test]
    fn fill_grades_a_point_by_its_steady_runs() {
        assert_eq!(Fill::grade(8, 8), Fill::Full);
        assert_eq!(Fill::grade(3, 8), Fill::Half);
        assert_eq!(Fill::grade(0, 8), Fill::Open);
        assert_eq!(Fill::grade(0, 0), Fill::Open);
    }
}
