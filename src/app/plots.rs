//! The window's live plots: T(t) beside the mean field (Eq. 3 from the
//! last change, T_mf of Eq. 4, Haff's law without driving), the velocity
//! distribution with its Gaussian and the declared fit, the crystalline
//! fraction; each plot's key in a row above it, axes whose marks keep
//! their labels at every width and zoom.

use egui::{Color32, RichText};
use egui_plot::{HLine, Line, Plot, PlotPoints, Points};

use super::simulation_thread::{SimCommand, Snapshot};
use super::ui::{Controls, SIDE_COLORS, SIDE_NAMES};

/// The single view's theory line (Eq. 3, the fit).
const ORANGE: Color32 = Color32::from_rgb(220, 120, 0);
/// The single view's T_mf line.
const RED: Color32 = Color32::from_rgb(200, 30, 30);

/// The colour of the plots' reference lines (the Gaussian, T_mf beside
/// each other).
const GREY: Color32 = Color32::from_rgb(150, 150, 150);

/// A plot's key: a row of `(glyph, colour, text)` entries, each glyph in
/// its series' colour.
fn key(ui: &mut egui::Ui, entries: &[(&str, Color32, String)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        for (glyph, color, text) in entries {
            ui.label(RichText::new(*glyph).color(*color).strong());
            ui.label(RichText::new(text.as_str()).small());
            ui.add_space(6.0);
        }
    });
}

/// The label of a log10 axis mark at `v`: `1e{v}` at a decade, none
/// between (every label in the same notation).
fn log_label(v: f64) -> String {
    if (v - v.round()).abs() < 1e-6 {
        format!("1e{}", v.round())
    } else {
        String::new()
    }
}

/// Time windows of the time plots: the last so many simulated seconds, or
/// everything since the reset.
const PLOT_WINDOWS: [(Option<f64>, &str); 4] = [
    (Some(10.0), "last 10 s"),
    (Some(60.0), "last 60 s"),
    (Some(600.0), "last 600 s"),
    (None, "since reset"),
];

impl Controls {
    /// The live plots, each side in its own colour in the compare view:
    /// T(t) with T_mf (Eq. 4) and the solution of Eq. 3 from the last
    /// change; f(v_x) with the Gaussian and the fit; and, while shown, the
    /// crystalline fraction against time. The time plots show the chosen
    /// recent window of simulated time.
    pub fn plots(&mut self, ui: &mut egui::Ui, snaps: &[Option<&Snapshot>]) {
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt("plot window")
                .selected_text(PLOT_WINDOWS[self.plot_window].1)
                .show_ui(ui, |ui| {
                    for (k, (_, name)) in PLOT_WINDOWS.iter().enumerate() {
                        ui.selectable_value(&mut self.plot_window, k, *name);
                    }
                })
                .response
                .on_hover_text("How much simulated time the time plots show");
            ui.checkbox(&mut self.log_temperature, "log T")
                .on_hover_text("Temperature on a logarithmic axis: a cooling gas falls by decades, and Haff's law bends into a straight line at late times");
            if ui
                .checkbox(&mut self.show_clusters, "clusters")
                .on_hover_text("Plot the crystalline fraction (the share of disks with local hexatic order q6 ≥ 0.7) against time; measured only while shown")
                .changed()
            {
                self.send_to_all(SimCommand::SetClusterMeasure(self.show_clusters));
            }
        });
        if snaps.iter().all(Option::is_none) {
            ui.label("waiting for the first snapshot…");
            return;
        }
        let plots = if self.show_clusters { 3.0 } else { 2.0 };
        let now = snaps
            .iter()
            .flatten()
            .map(|s| s.gas.time)
            .fold(0.0, f64::max);
        let layout = PlotLayout {
            snaps,
            compare: snaps.len() > 1,
            height: ((ui.available_height() - 48.0 * plots) / plots - 8.0).max(100.0),
            // About one point per pixel column (the smallest and the
            // largest of each): a line of thousands of points costs the
            // software rasteriser more than the rest of the window.
            columns: ui.available_width().max(50.0) as usize,
            from: PLOT_WINDOWS[self.plot_window].0.map(|w| now - w),
            now,
        };
        temperature_plot(ui, &layout, self.log_temperature);
        distribution_plot(ui, &layout);
        if self.show_clusters {
            clusters_plot(ui, &layout);
        }
    }
}

/// What the three live plots share: the snapshots, their sizes and the
/// simulated time they show.
#[derive(Clone, Copy)]
struct PlotLayout<'a> {
    snaps: &'a [Option<&'a Snapshot>],
    /// Two sides beside each other.
    compare: bool,
    /// Each plot's height, points.
    height: f32,
    /// Pixel columns of a plot (a line gets about one point per column).
    columns: usize,
    /// Start of the time plots' window, s (`None`: all of the history).
    from: Option<f64>,
    /// The latest simulated time of any side, s.
    now: f64,
}

impl PlotLayout<'_> {
    /// A series' name, with the side's in the compare view.
    fn name(&self, base: &str, k: usize) -> String {
        if self.compare {
            format!("{base} {}", SIDE_NAMES[k])
        } else {
            base.to_string()
        }
    }

    /// The points of a time series inside the window, decimated to the
    /// plot's columns.
    fn recent(&self, points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        let start = self
            .from
            .map_or(0, |t0| points.partition_point(|p| p[0] < t0));
        decimate(&points[start..], self.columns)
    }

    /// A time plot's x range and ticks.
    fn x_bounds(&self, plot: Plot<'static>) -> Plot<'static> {
        // the time axis's width in pixels, less the y axis's labels
        let axis_pixels = (self.columns as f32 - 60.0).max(40.0);
        plot.include_x(self.from.map_or(0.0, |t0| t0.max(0.0)))
            .include_x(self.now)
            .x_grid_spacer(move |input| spaced_marks(input, axis_pixels))
            .x_axis_formatter(|mark, _| time_label(mark))
    }
}

/// T(t) with T_mf (Eq. 4) and the solution of Eq. 3 from the last change
/// (each side over its own T_mf beside each other), on a log axis if `log`.
fn temperature_plot(ui: &mut egui::Ui, l: &PlotLayout, log: bool) {
    let PlotLayout {
        snaps,
        compare,
        height,
        from,
        ..
    } = *l;
    let name = |base: &str, k: usize| l.name(base, k);
    // Beside each other, each side's T is shown over its own T_mf
    // (the paper's Fig. 2 ratio): the two gases' temperatures can
    // differ by orders of magnitude.
    let t_mf: Vec<Option<f64>> = snaps
        .iter()
        .map(|s| {
            s.and_then(|s| s.params.mean_field().steady_temperature())
                .filter(|t| t.is_finite() && *t > 0.0)
        })
        .collect();
    let ratio = compare
        && t_mf
            .iter()
            .zip(snaps)
            .all(|(t, s)| t.is_some() || s.is_none());
    if ratio {
        ui.label(RichText::new("Temperature over mean field, T / T_mf").strong())
                .on_hover_text("Each side's measured T over its mean-field steady state T_mf (Eq. 4), with the mean-field solution of Eq. 3 from the last change (dashed); 1 is the mean-field prediction");
    } else {
        ui.label(RichText::new("Temperature T(t)").strong())
                .on_hover_text("Measured T, the mean-field steady state T_mf (Eq. 4, dotted) and the mean-field solution of Eq. 3 from the last change (dashed)");
    }
    // on the log axis the plot holds log10 of each value
    let y_of = move |v: f64| if log { v.log10() } else { v };
    let y_label = match (ratio, log) {
        (true, false) => "T / T_mf",
        (true, true) => "T / T_mf (log scale)",
        (false, false) => "T = E / (N m v_r²)",
        (false, true) => "T = E / (N m v_r²) (log scale)",
    };
    // The keys of the plots are rows of coloured words above them, not
    // legends inside: nothing can hide a datum.
    let haff = !compare && snaps.iter().flatten().any(|s| s.params.h_dr == 0.0);
    let mut t_key: Vec<(&str, Color32, String)> = if compare {
        (0..snaps.len())
            .map(|k| ("—", SIDE_COLORS[k], format!("T {}", SIDE_NAMES[k])))
            .collect()
    } else {
        vec![("—", SIDE_COLORS[0], "T".into())]
    };
    let theory = if haff {
        "Haff's law T₀/(1 + t/τ)² from the change"
    } else if compare {
        "Eq. 3 from last change (each side's colour)"
    } else {
        "Eq. 3 from last change"
    };
    let (theory_color, steady_color, steady) = match (compare, ratio) {
        (true, true) => (GREY, GREY, "T_mf (= 1)"),
        (true, false) => (GREY, GREY, "T_mf (Eq. 4)"),
        (false, _) => (ORANGE, RED, "T_mf (Eq. 4)"),
    };
    t_key.push(("- -", theory_color, theory.into()));
    if !haff {
        t_key.push(("···", steady_color, steady.into()));
    }
    key(ui, &t_key);
    let mut temperature = Plot::new("temperature")
        .show_background(false)
        .height(height)
        .x_axis_label("t (s)")
        .y_axis_label(y_label)
        .allow_scroll(false);
    temperature = if log {
        temperature
            .y_grid_spacer(move |input| decade_marks(input, height))
            .y_axis_formatter(|mark, _| log_label(mark.value))
    } else {
        // round steps, 2-5 labelled marks (egui's own spacer leaves a
        // short plot with two)
        temperature
            .include_y(0.0)
            .y_grid_spacer(time_marks)
            .y_axis_formatter(|mark, _| value_label(mark))
    };
    l.x_bounds(temperature).show(ui, |plot| {
        for (k, s) in snaps.iter().enumerate() {
            let Some(s) = s else { continue };
            let (data, theory, steady) = if compare {
                (SIDE_COLORS[k], SIDE_COLORS[k], SIDE_COLORS[k])
            } else {
                (
                    SIDE_COLORS[0],
                    Color32::from_rgb(220, 120, 0),
                    Color32::from_rgb(200, 30, 30),
                )
            };
            let scale = if ratio {
                t_mf[k].map_or(1.0, |t| 1.0 / t)
            } else {
                1.0
            };
            let mut history = l.recent(&s.history);
            for p in &mut history {
                p[1] = y_of(p[1] * scale);
            }
            history.retain(|p| p[1].is_finite());
            // beside each other the left line is drawn wider, so the
            // right one on top of it never hides it
            let width = if compare { [3.0, 1.5][k] } else { 1.5 };
            plot.line(Line::new(name("T", k), history).color(data).width(width));
            let mf = s.params.mean_field();
            let t_start = from.map_or(s.change[0], |t0| t0.max(s.change[0]));
            let t_end = s.gas.time.max(t_start + 1e-9);
            let times: Vec<f64> = (0..=100)
                .map(|j| t_start + (t_end - t_start) * j as f64 / 100.0)
                .collect();
            let rel: Vec<f64> = times.iter().map(|t| t - s.change[0]).collect();
            let ode = mf.solve(s.change[1], &rel);
            let ode_points: PlotPoints = times
                .iter()
                .zip(&ode)
                .map(|(&t, &y)| [t, y_of(y * scale)])
                .filter(|p| p[1].is_finite())
                .collect();
            // (unnamed beside each other: the legend keeps to the data);
            // without driving Eq. 3 is Haff's law
            let ode_name = if compare {
                String::new()
            } else if s.params.h_dr == 0.0 {
                "Haff's law T₀/(1 + t/τ)² from the change".into()
            } else {
                "Eq. 3 from last change".into()
            };
            plot.line(
                Line::new(ode_name, ode_points)
                    .color(theory)
                    .style(egui_plot::LineStyle::dashed_loose()),
            );
            if ratio {
                if k == 0 {
                    plot.hline(
                        HLine::new("T_mf", y_of(1.0))
                            .color(Color32::from_rgb(150, 150, 150))
                            .style(egui_plot::LineStyle::dotted_dense()),
                    );
                }
            } else if let Some(t_mf) = mf.steady_temperature()
                && t_mf.is_finite()
            {
                plot.hline(
                    HLine::new(name("T_mf", k), y_of(t_mf))
                        .color(steady)
                        .style(egui_plot::LineStyle::dotted_dense()),
                );
            }
        }
    });
}

/// f(v_x) over its rms with the Gaussian and the declared fit, each side's
/// window named under the plot.
fn distribution_plot(ui: &mut egui::Ui, l: &PlotLayout) {
    let PlotLayout {
        snaps,
        compare,
        height,
        ..
    } = *l;
    let name = |base: &str, k: usize| l.name(base, k);
    ui.label(RichText::new("Velocity distribution f(v_x)").strong())
            .on_hover_text("Histogram of v_x over its rms in the steady-state window since the last change, measured as `run` measures it: every disk at each sample instant after the transient (and after the transient its stationarity test finds), log scale; the Gaussian of the same width and the declared fit f0 exp(-B |v|^α), the α `run --json` reports for the same gas, sample interval and end");
    let mut fits = Vec::new();
    let mut f_key: Vec<(&str, Color32, String)> = if compare {
        (0..snaps.len())
            .map(|k| {
                (
                    "●",
                    SIDE_COLORS[k],
                    format!("f(v_x) {} with its fit", SIDE_NAMES[k]),
                )
            })
            .collect()
    } else {
        vec![
            ("●", SIDE_COLORS[0], "f(v_x)".into()),
            (
                "—",
                Color32::from_rgb(220, 120, 0),
                "fit f₀ exp(−B |v|^α)".into(),
            ),
        ]
    };
    f_key.push(("—", GREY, "Gaussian".into()));
    key(ui, &f_key);
    Plot::new("distribution")
            .show_background(false)
            .height(height)
            .x_axis_label("v_x / rms")
            .y_axis_label("f (log₁₀)")
            .y_grid_spacer(move |input| decade_marks(input, height))
            .y_axis_formatter(|mark, _| log_label(mark.value))
            .allow_scroll(false)
            .include_x(-8.0)
            .include_x(8.0)
            .include_y(-7.0)
            .include_y(0.0)
            .show(ui, |plot| {
                let gauss: PlotPoints = (0..=80)
                    .map(|j| {
                        let v = -8.0 + 0.2 * j as f64;
                        let f = (-0.5 * v * v).exp() / (2.0 * std::f64::consts::PI).sqrt();
                        [v, f.log10()]
                    })
                    .filter(|p| p[1] > -7.0)
                    .collect();
                plot.line(Line::new("Gaussian", gauss).color(Color32::from_rgb(120, 120, 120)));
                for (k, s) in snaps.iter().enumerate() {
                    let side = if compare {
                        format!("{}: ", SIDE_NAMES[k])
                    } else {
                        String::new()
                    };
                    let Some(d) = s.and_then(|s| s.distribution.as_ref()) else {
                        if let Some(s) = s {
                            fits.push(format!(
                                "{side}the steady-state window opens at t = {:.1} s (the run's transient after the last change)",
                                s.window_opens_at
                            ));
                        }
                        continue;
                    };
                    let data: PlotPoints = d
                        .centers
                        .iter()
                        .zip(&d.density)
                        .zip(&d.counts)
                        .filter(|&((_, &f), &c)| c > 0.0 && f > 0.0)
                        .map(|((&v, &f), _)| [v, f.log10()])
                        .collect();
                    let (points, fit_color) = if compare {
                        (SIDE_COLORS[k], SIDE_COLORS[k])
                    } else {
                        (SIDE_COLORS[0], Color32::from_rgb(220, 120, 0))
                    };
                    plot.points(
                        Points::new(name("f(v_x)", k), data)
                            .radius(2.0)
                            .color(points),
                    );
                    let fit_label = d
                        .fit
                        .map(|f| format!("fit α = {:.2}", f.alpha))
                        .unwrap_or_else(|| "fit: too few data".into());
                    if let Some(f) = d.fit {
                        let fit_points: PlotPoints = (0..=80)
                            .map(|j| {
                                let v = -8.0 + 0.2 * j as f64;
                                [v, f.at(v).log10()]
                            })
                            .filter(|p| p[1] > -7.0)
                            .collect();
                        // beside each other the fits are named below the
                        // plot, not in its legend (which stays small)
                        let legend_name = if compare {
                            String::new()
                        } else {
                            fit_label.clone()
                        };
                        plot.line(Line::new(legend_name, fit_points).color(fit_color));
                    }
                    fits.push(format!(
                        "{side}{fit_label} ({} v_x, t = {:.1}–{:.1} s{})",
                        d.samples,
                        d.window[0],
                        d.window[1],
                        if d.per_instant {
                            ", each instant over its rms"
                        } else {
                            ""
                        }
                    ));
                }
            });
    for f in fits {
        ui.label(f);
    }
}

/// The crystalline fraction against time.
fn clusters_plot(ui: &mut egui::Ui, l: &PlotLayout) {
    let PlotLayout {
        snaps,
        compare,
        height,
        ..
    } = *l;
    ui.label(RichText::new("Clusters: crystalline fraction").strong())
            .on_hover_text("Share of disks whose local hexatic order q6 is at least 0.7: near 0 in a homogeneous gas, large once crystalline clusters form (Fig. 1)");
    if compare {
        let k: Vec<(&str, Color32, String)> = (0..snaps.len())
            .map(|k| ("—", SIDE_COLORS[k], SIDE_NAMES[k].to_string()))
            .collect();
        key(ui, &k);
    }
    l.x_bounds(
        Plot::new("clusters")
            .show_background(false)
            .height(height)
            .x_axis_label("t (s)")
            .y_axis_label("crystalline fraction")
            .allow_scroll(false)
            .include_y(0.0)
            .include_y(1.0),
    )
    .show(ui, |plot| {
        for (k, s) in snaps.iter().enumerate() {
            let Some(s) = s else { continue };
            plot.line(
                Line::new(l.name("crystalline", k), l.recent(&s.clusters)).color(SIDE_COLORS[k]),
            );
        }
    });
}

/// Grid marks of a time axis: a labelled tick every 1, 2 or 5 × 10^k
/// seconds, three or four across the plot at every zoom (egui_plot labels
/// a time axis only where its ticks are at least 60 points apart, and a
/// plot beside the gas is about 300 points wide).
pub fn time_marks(input: egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let raw = span / 3.5;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    marks_every(lo, hi, step)
}

/// Marks at every multiple of `step` in `[lo, hi]`.
fn marks_every(lo: f64, hi: f64, step: f64) -> Vec<egui_plot::GridMark> {
    ((lo / step).ceil() as i64..=(hi / step).floor() as i64)
        .map(|k| egui_plot::GridMark {
            value: k as f64 * step,
            step_size: step,
        })
        .collect()
}

/// [`time_marks`] on an axis `pixels` wide, thinned to every second or
/// fifth step where they would stand under 64 pixels apart (egui_plot
/// draws an x label only with 60 pixels to itself).
pub fn spaced_marks(input: egui_plot::GridInput, pixels: f32) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let marks = time_marks(input);
    let Some(step) = marks.first().map(|m| m.step_size) else {
        return marks;
    };
    let per_step = pixels as f64 * step / (hi - lo);
    let Some(factor) = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|f| f * per_step >= 64.0)
    else {
        return Vec::new();
    };
    marks_every(lo, hi, step * factor)
}

/// Marks of a log10 axis `height` pixels tall: every decade, or every
/// second or fifth, whichever keeps them 30 pixels apart (closer, egui
/// hides their labels).
pub fn decade_marks(input: egui_plot::GridInput, height: f32) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let per_decade = height as f64 / span;
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|s| s * per_decade >= 30.0)
        .unwrap_or(10.0);
    marks_every(lo, hi, step)
}

/// A tick label of [`time_marks`] on a value axis: as [`time_label`]
/// while the step is at least 10⁻³, `m.me-n` for every mark of an axis of
/// smaller steps.
pub fn value_label(mark: egui_plot::GridMark) -> String {
    if mark.value == 0.0 {
        "0".into()
    } else if mark.step_size >= 1e-3 {
        time_label(mark)
    } else {
        format!("{:.1e}", mark.value)
    }
}

/// A tick label of [`time_marks`]: as many decimals as its step needs
/// (0.5 s steps get one, egui_plot's own rounding would give none).
pub fn time_label(mark: egui_plot::GridMark) -> String {
    let decimals = (-(mark.step_size.log10() + 1e-9).floor()).max(0.0) as usize;
    format!("{:.*}", decimals, mark.value)
}

/// `points` (sorted by x) cut down to the first point, then the smallest
/// and the largest y of each of `columns` equal stretches of x (in x
/// order), then the last point: a line through them looks the same at one
/// stretch per pixel column. Fewer points than twice `columns` are kept
/// as they are.
pub fn decimate(points: &[[f64; 2]], columns: usize) -> Vec<[f64; 2]> {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return Vec::new();
    };
    if points.len() <= 2 * columns.max(1) {
        return points.to_vec();
    }
    let (x0, x1) = (first[0], last[0]);
    let width = (x1 - x0) / columns as f64;
    let mut out = Vec::with_capacity(2 * columns + 2);
    out.push(*first);
    let mut k = 0;
    let n = points.len();
    for c in 0..columns {
        let end = if c + 1 == columns {
            x1
        } else {
            x0 + (c + 1) as f64 * width
        };
        let start = k;
        while k < n && (points[k][0] < end || c + 1 == columns) {
            k += 1;
        }
        let bucket = &points[start..k];
        let lowest = bucket.iter().min_by(|a, b| a[1].total_cmp(&b[1]));
        let highest = bucket.iter().max_by(|a, b| a[1].total_cmp(&b[1]));
        if let (Some(lo), Some(hi)) = (lowest, highest) {
            // In x order, so the line does not double back.
            let (a, b) = if lo[0] <= hi[0] { (lo, hi) } else { (hi, lo) };
            out.push(*a);
            if b != a {
                out.push(*b);
            }
        }
    }
    out.push(*last);
    out
}

#[cfg(test)]
mod tests {
    use super::{decimate, time_label, time_marks};

    #[test]
    fn time_axes_get_a_few_round_labelled_ticks_at_every_zoom() {
        for (lo, hi, step) in [
            (0.0, 8.7, 5.0),
            (0.0, 1.6, 0.5),
            (66.2, 126.2, 20.0),
            (0.0, 0.03, 0.01),
            (1000.0, 1600.0, 200.0),
        ] {
            let marks = time_marks(egui_plot::GridInput {
                bounds: (lo, hi),
                base_step_size: 1e-6,
            });
            let major: Vec<f64> = marks
                .iter()
                .filter(|m| m.step_size == step)
                .map(|m| m.value)
                .collect();
            assert!((2..=5).contains(&major.len()), "{lo}..{hi}: {major:?}");
            for v in &major {
                assert!(
                    (v / step - (v / step).round()).abs() < 1e-9,
                    "{v} is not a multiple of {step}"
                );
                assert!((lo..=hi).contains(v));
            }
            assert_eq!(marks.len(), major.len(), "every mark is a labelled one");
        }
        assert!(
            time_marks(egui_plot::GridInput {
                bounds: (3.0, 3.0),
                base_step_size: 1e-6
            })
            .is_empty()
        );
        let label = |value, step_size| time_label(egui_plot::GridMark { value, step_size });
        assert_eq!(label(1.5, 0.5), "1.5");
        assert_eq!(label(40.0, 20.0), "40");
        assert_eq!(label(0.03, 0.01), "0.03");
        assert_eq!(label(2.0, 1.0), "2");
    }

    #[test]
    fn decimation_keeps_the_ends_and_the_extremes_of_each_column() {
        let points: Vec<[f64; 2]> = (0..10_000)
            .map(|k| {
                let x = k as f64 * 0.01;
                [x, (7.0 * x).sin() + if k == 5_003 { 10.0 } else { 0.0 }]
            })
            .collect();
        let d = decimate(&points, 100);
        assert!(d.len() <= 202, "{}", d.len());
        assert_eq!(d.first(), points.first());
        assert_eq!(d.last(), points.last());
        assert!(d.windows(2).all(|w| w[0][0] <= w[1][0]), "x order");
        // the spike survives, and so do the curve's extremes
        assert!(d.iter().any(|p| p[1] > 9.0));
        let max = d
            .iter()
            .filter(|p| p[1] < 5.0)
            .map(|p| p[1])
            .fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p[1]).fold(f64::MAX, f64::min);
        assert!(max > 0.999 && min < -0.999, "{max} {min}");
        // short series stay as they are
        assert_eq!(decimate(&points[..150], 100), points[..150].to_vec());
    }
}
