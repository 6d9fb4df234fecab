//! The egui side of the window: the control panel (sliders, presets,
//! buttons, shortcuts), the live plots and the status line. It turns what
//! the user does into [`Command`]s for the simulation thread and never
//! touches the engine.

use egui::{Color32, RichText};
use egui_plot::{HLine, Legend, Line, Plot, PlotPoints, Points};

use super::simulation_thread::{Command, Snapshot, Status};
use crate::physics::live::{LIVE, LiveField};
use crate::physics::{PRESETS, Params};
use crate::picture::ColorMode;

/// Requests from the panel to the window (not the simulation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowRequests {
    /// Save a screenshot.
    pub screenshot: bool,
    /// Toggle fullscreen.
    pub toggle_fullscreen: bool,
    /// Reset zoom and pan.
    pub reset_view: bool,
}

/// Speed choices: simulated seconds per wall second.
const SPEEDS: [(Option<f64>, &str); 6] = [
    (None, "as fast as possible"),
    (Some(0.1), "0.1 × real time"),
    (Some(0.3), "0.3 × real time"),
    (Some(1.0), "real time"),
    (Some(3.0), "3 × real time"),
    (Some(10.0), "10 × real time"),
];

/// What the controls hold between frames.
pub struct Controls {
    /// Parameters being edited (live ones are sent at once, the rest on reset).
    pub params: Params,
    /// Preset name last chosen.
    pub preset: Option<String>,
    /// Paused?
    pub paused: bool,
    /// Index into the speed choices.
    pub speed: usize,
    /// Colour mode.
    pub color_mode: ColorMode,
    /// Projector colour profile.
    pub projector: bool,
    /// Large interface scale.
    pub large: bool,
    /// Commands to send this frame.
    pub outbox: Vec<Command>,
    /// Window requests this frame.
    pub requests: WindowRequests,
    /// Last message to show (screenshot written, errors).
    pub message: Option<String>,
    /// Frames per second, measured by the window.
    pub fps: f64,
    /// Number of the last refusal shown.
    refusals_seen: u64,
}

impl Controls {
    /// Controls starting from `params`.
    pub fn new(params: Params, preset: Option<String>) -> Self {
        Controls {
            params,
            preset,
            paused: false,
            speed: 0,
            color_mode: ColorMode::Uniform,
            projector: false,
            large: false,
            outbox: Vec::new(),
            requests: WindowRequests::default(),
            message: None,
            fps: 0.0,
            refusals_seen: 0,
        }
    }

    /// Sets a live parameter as its slider would and queues its command.
    pub fn set_live(&mut self, field: LiveField, value: f64) {
        field.set(&mut self.params, value);
        self.outbox.push(Command::SetLive(field, value));
    }

    /// Takes in a new snapshot: a command the simulation refused is shown
    /// as the panel's message, and the panel goes back to the parameters
    /// the simulation holds.
    pub fn receive(&mut self, snapshot: &Snapshot) {
        if let Some((number, message)) = &snapshot.refusal
            && self.refusals_seen < *number
        {
            self.refusals_seen = *number;
            self.message = Some(message.clone());
            self.params = snapshot.params.clone();
        }
    }

    /// Handles the keyboard shortcuts.
    pub fn shortcuts(&mut self, ctx: &egui::Context) {
        let (space, r, s, f, n) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::R),
                i.key_pressed(egui::Key::S),
                i.key_pressed(egui::Key::F) || i.key_pressed(egui::Key::F11),
                i.key_pressed(egui::Key::N),
            )
        });
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        if space {
            self.toggle_pause();
        }
        if r {
            self.reset();
        }
        if s {
            self.requests.screenshot = true;
        }
        if f {
            self.requests.toggle_fullscreen = true;
        }
        if n {
            self.outbox.push(Command::Step);
            self.paused = true;
        }
    }

    fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.outbox.push(Command::SetPaused(self.paused));
    }

    fn reset(&mut self) {
        self.outbox
            .push(Command::Reset(Box::new(self.params.clone())));
        self.outbox.push(Command::SetPaused(self.paused));
    }

    /// The control panel.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("granular-gas");
        ui.label("Driven inelastic hard disks (Cafiero, Luding & Herrmann 2000)");
        ui.separator();

        ui.label(RichText::new("Live physics").strong());
        for live in &LIVE {
            let mut value = live.field.get(&self.params);
            let slider = egui::Slider::new(&mut value, live.slider.0..=live.slider.1)
                .text(live.label())
                .logarithmic(live.logarithmic)
                .step_by(live.step);
            if ui.add(slider).on_hover_text(live.help).changed() {
                self.set_live(live.field, value);
            }
        }
        let p = &mut self.params;

        ui.separator();
        ui.label(RichText::new("On reset").strong());
        let mut n = p.n as u32;
        if ui
            .add(
                egui::Slider::new(&mut n, 16..=102_400)
                    .text("N")
                    .logarithmic(true),
            )
            .on_hover_text("Number of disks. Takes effect when you press Reset.")
            .changed()
        {
            p.n = n as usize;
        }
        ui.add(egui::Slider::new(&mut p.nu, 0.01..=0.8).text("ν"))
            .on_hover_text(
                "Area fraction: the part of the box covered by disks. Takes effect on Reset.",
            );
        ui.add(
            egui::Slider::new(&mut p.f_dr, 1.0..=1000.0)
                .text("f_dr (1/s)")
                .logarithmic(true),
        )
        .on_hover_text("Kicks per second. Takes effect on Reset.");
        ui.horizontal(|ui| {
            ui.label("seed");
            ui.add(egui::DragValue::new(&mut p.seed)).on_hover_text(
                "Random seed: the same seed gives the same run. Takes effect on Reset.",
            );
        });

        ui.separator();
        ui.label(RichText::new("Presets").strong());
        let mut chosen = None;
        ui.horizontal_wrapped(|ui| {
            for preset in PRESETS {
                if ui
                    .selectable_label(self.preset.as_deref() == Some(preset.name), preset.name)
                    .on_hover_text(preset.summary)
                    .clicked()
                {
                    chosen = Some(preset);
                }
            }
        });
        if let Some(preset) = chosen {
            self.params = preset.params();
            self.preset = Some(preset.name.to_string());
            self.reset();
        }

        ui.separator();
        ui.horizontal(|ui| {
            let label = if self.paused { "Run" } else { "Pause" };
            if ui
                .button(label)
                .on_hover_text("Pause or run the simulation (Space)")
                .clicked()
            {
                self.toggle_pause();
            }
            if ui
                .button("Step")
                .on_hover_text("Advance by one kick period and pause (N)")
                .clicked()
            {
                self.outbox.push(Command::Step);
                self.paused = true;
            }
            if ui
                .button("Reset")
                .on_hover_text("Start again with the parameters above (R)")
                .clicked()
            {
                self.reset();
            }
        });
        let before = self.speed;
        egui::ComboBox::from_label("speed")
            .selected_text(SPEEDS[self.speed].1)
            .show_ui(ui, |ui| {
                for (k, (_, name)) in SPEEDS.iter().enumerate() {
                    ui.selectable_value(&mut self.speed, k, *name);
                }
            })
            .response
            .on_hover_text(
                "Simulated seconds per second of your time, or as fast as the computer can",
            );
        if self.speed != before {
            self.outbox.push(Command::SetSpeed(SPEEDS[self.speed].0));
        }
        let before = self.color_mode;
        ui.horizontal(|ui| {
            ui.label("colour");
            ui.selectable_value(&mut self.color_mode, ColorMode::Uniform, "uniform")
                .on_hover_text("All disks alike, like the paper's pictures");
            ui.selectable_value(&mut self.color_mode, ColorMode::Speed, "speed")
                .on_hover_text(
                    "Colour by speed: dark slow, yellow fast (2.5 × the rms speed and above)",
                );
            ui.selectable_value(&mut self.color_mode, ColorMode::Structure, "order")
                .on_hover_text("Colour by hexatic order: yellow inside crystals, dark in the gas");
        });
        if self.color_mode != before {
            self.outbox.push(Command::SetColorMode(self.color_mode));
        }
        match self.color_mode {
            ColorMode::Uniform => {}
            ColorMode::Speed => color_bar(ui, "0", "speed / rms speed", "≥ 2.5"),
            ColorMode::Structure => color_bar(ui, "0 gas", "hexatic order q6", "1 crystal"),
        }

        ui.separator();
        ui.label(RichText::new("Classroom").strong());
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("Screenshot")
                .on_hover_text("Save the window as a PNG (S)")
                .clicked()
            {
                self.requests.screenshot = true;
            }
            if ui
                .button("Fullscreen")
                .on_hover_text("Fill the screen (F or F11)")
                .clicked()
            {
                self.requests.toggle_fullscreen = true;
            }
            if ui
                .button("Fit box")
                .on_hover_text("Undo zoom and pan")
                .clicked()
            {
                self.requests.reset_view = true;
            }
        });
        ui.checkbox(&mut self.large, "large interface")
            .on_hover_text("Bigger text and controls for the back of a room");
        ui.checkbox(&mut self.projector, "projector colours")
            .on_hover_text("Light background and high contrast for a projector; colour maps stay readable for colour-blind viewers");
        ui.label(RichText::new("Keys: Space pause · N step · R reset · S screenshot · F fullscreen · wheel zoom · drag pan").small());

        if let Some(m) = &self.message {
            ui.label(RichText::new(m).small());
        }
    }

    /// The live plots: T(t) and f(v_x), each taking half the height.
    pub fn plots(&self, ui: &mut egui::Ui, snap: Option<&Snapshot>) {
        let Some(s) = snap else {
            ui.label("waiting for the first snapshot…");
            return;
        };
        let height = (0.5 * ui.available_height() - 40.0).max(120.0);
        ui.label(RichText::new("Temperature T(t)").strong())
            .on_hover_text("Measured T, the mean-field steady state T_mf (Eq. 4) and the mean-field solution of Eq. 3 from the last change");
        // About one point per pixel column (the smallest and the largest
        // of each): a line of thousands of points costs the software
        // rasteriser more than the rest of the window.
        let columns = ui.available_width().max(50.0) as usize;
        let history: PlotPoints = decimate(&s.history, columns).into();
        let mf = s.params.mean_field();
        let t_end = s.gas.time.max(s.change[0] + 1e-9);
        let times: Vec<f64> = (0..=100)
            .map(|k| s.change[0] + (t_end - s.change[0]) * k as f64 / 100.0)
            .collect();
        let rel: Vec<f64> = times.iter().map(|t| t - s.change[0]).collect();
        let ode = mf.solve(s.change[1], &rel);
        let ode_points: PlotPoints = times
            .iter()
            .zip(&ode)
            .filter(|(_, y)| y.is_finite())
            .map(|(&t, &y)| [t, y])
            .collect();
        Plot::new("temperature")
            .show_background(false)
            .height(height)
            .legend(Legend::default())
            .x_axis_label("t (s)")
            .allow_scroll(false)
            .include_y(0.0)
            .show(ui, |plot| {
                plot.line(Line::new("T", history).color(Color32::from_rgb(40, 90, 200)));
                plot.line(
                    Line::new("Eq. 3 from last change", ode_points)
                        .color(Color32::from_rgb(220, 120, 0))
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
                if let Some(t_mf) = mf.steady_temperature()
                    && t_mf.is_finite()
                {
                    plot.hline(HLine::new("T_mf", t_mf).color(Color32::from_rgb(200, 30, 30)));
                }
            });

        ui.label(RichText::new("Velocity distribution f(v_x)").strong())
            .on_hover_text("Histogram of v_x over its rms since the last change, log scale; the Gaussian of the same width and the fit f0 exp(-B |v|^α)");
        if let Some(d) = &s.distribution {
            let data: PlotPoints = d
                .centers
                .iter()
                .zip(&d.density)
                .zip(&d.counts)
                .filter(|&((_, &f), &c)| c > 0 && f > 0.0)
                .map(|((&v, &f), _)| [v, f.log10()])
                .collect();
            let gauss: PlotPoints = (0..=80)
                .map(|k| {
                    let v = -8.0 + 0.2 * k as f64;
                    let f = (-0.5 * v * v).exp() / (2.0 * std::f64::consts::PI).sqrt();
                    [v, f.log10()]
                })
                .filter(|p| p[1] > -7.0)
                .collect();
            let fit_label = d
                .fit
                .map(|f| format!("fit α = {:.2}", f.alpha))
                .unwrap_or_else(|| "fit: too few data".into());
            let fit_points: Option<PlotPoints> = d.fit.map(|f| {
                (0..=80)
                    .map(|k| {
                        let v = -8.0 + 0.2 * k as f64;
                        [v, f.at(v).log10()]
                    })
                    .filter(|p| p[1] > -7.0)
                    .collect()
            });
            Plot::new("distribution")
                .show_background(false)
                .height(height)
                .legend(Legend::default())
                .x_axis_label("v_x / rms")
                .y_axis_formatter(|mark, _| format!("1e{}", mark.value.round()))
                .allow_scroll(false)
                .show(ui, |plot| {
                    plot.points(
                        Points::new("f(v_x)", data)
                            .radius(2.0)
                            .color(Color32::from_rgb(40, 90, 200)),
                    );
                    plot.line(Line::new("Gaussian", gauss).color(Color32::from_rgb(120, 120, 120)));
                    if let Some(fp) = fit_points {
                        plot.line(
                            Line::new(fit_label.clone(), fp).color(Color32::from_rgb(220, 120, 0)),
                        );
                    }
                });
            ui.label(format!("{fit_label} from {} samples", d.samples));
        }
    }

    /// The status line.
    pub fn status_line(&self, ui: &mut egui::Ui, snap: Option<&Snapshot>) {
        ui.horizontal_wrapped(|ui| match snap {
            None => {
                ui.label("starting: building and equilibrating the gas…");
            }
            Some(s) => {
                let state = match &s.status {
                    Status::Running => "running",
                    Status::Paused => "paused",
                    Status::Failed(_) => "STOPPED",
                };
                let tc = if s.collisions > 0 {
                    100.0 * s.tc_activations as f64 / s.collisions as f64
                } else {
                    0.0
                };
                ui.label(format!(
                    "{state} · t = {:.3} s · T = {:.3e} · {:.3e} collisions/s · real-time × {:.3} · {:.0} fps · TC {} ({tc:.2}%) · N = {}",
                    s.gas.time,
                    s.temperature,
                    s.collisions_per_s,
                    s.real_time_factor,
                    self.fps,
                    s.tc_activations,
                    s.gas.len()
                ));
            }
        });
    }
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

/// A horizontal viridis bar with labels at both ends and a title.
fn color_bar(ui: &mut egui::Ui, lo: &str, title: &str, hi: &str) {
    let width = ui.available_width().min(300.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, 14.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    let steps = 64;
    for k in 0..steps {
        let t0 = k as f32 / steps as f32;
        let t1 = (k + 1) as f32 / steps as f32;
        let c = crate::render::color::viridis((t0 as f64 + t1 as f64) / 2.0);
        let color = Color32::from_rgb(
            (c[0] * 255.0) as u8,
            (c[1] * 255.0) as u8,
            (c[2] * 255.0) as u8,
        );
        let r = egui::Rect::from_min_max(
            egui::pos2(rect.min.x + t0 * rect.width(), rect.min.y),
            egui::pos2(rect.min.x + t1 * rect.width() + 0.5, rect.max.y),
        );
        painter.rect_filled(r, 0.0, color);
    }
    ui.horizontal(|ui| {
        ui.label(RichText::new(lo).small());
        ui.label(RichText::new(title).small().strong());
        ui.label(RichText::new(hi).small());
    });
}

#[cfg(test)]
mod tests {
    use super::decimate;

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
