//! The egui side of the window: the control panel (sliders, presets,
//! buttons, shortcuts), the live plots and the status line. It turns what
//! the user does into [`Command`]s for the simulation thread and never
//! touches the engine.

use egui::{Color32, RichText};
use egui_plot::{HLine, Line, Plot, PlotPoints, Points};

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
    /// Open (`Some(true)`) or close the second side of the compare view.
    pub compare: Option<bool>,
    /// Start or stop recording the gas view.
    pub toggle_recording: bool,
}

/// Which sides of the compare view the controls act on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Linked {
    /// Both sides (a live change reaches both, each keeps its other values).
    Both,
    /// The left side only.
    Left,
    /// The right side only.
    Right,
}

/// The parameters of one side, as the controls edit them.
#[derive(Clone, Debug)]
pub struct SideControls {
    /// Parameters being edited (live ones are sent at once, the rest on reset).
    pub params: Params,
    /// Preset name last chosen.
    pub preset: Option<String>,
    /// Number of the last refusal shown.
    refusals_seen: u64,
}

impl SideControls {
    /// A side starting from `params`.
    pub fn new(params: Params, preset: Option<String>) -> Self {
        SideControls {
            params,
            preset,
            refusals_seen: 0,
        }
    }

    /// How the side is named on screen: its preset, or its δ, r and H_dr.
    pub fn label(&self) -> String {
        let p = &self.params;
        match &self.preset {
            Some(name) => format!("{name} · δ = {} · r = {}", p.delta, p.r),
            None => format!(
                "δ = {} · r = {} · H_dr = {} /s",
                p.delta,
                p.r,
                three_digits(p.h_dr)
            ),
        }
    }
}

/// The paper's contrast to `p`: the same gas driven homogeneously (δ = 0),
/// or multiplicatively (δ = 1) when `p` is driven homogeneously already,
/// with the driving rate H_dr that gives it the same mean-field
/// temperature (Eq. 4), so both sides make about as many collisions per
/// simulated second and cost the same to run.
///
/// Eq. (4), `T_mf = (H_dr / (G_r A))^(2/(3-2δ))`, at `H_dr = 1` gives
/// `G_r A = T₁^(-(3-2δ)/2)`; the rate for the target `T` is then
/// `(T / T₁)^((3-2δ)/2)` 1/s. Without a steady state on either side (r = 1,
/// δ ≥ 3/2) H_dr stays.
pub fn contrast(p: &Params) -> Params {
    let mut q = p.clone();
    q.delta = if p.delta != 0.0 { 0.0 } else { 1.0 };
    let target = p.mean_field().steady_temperature();
    let unit = Params {
        h_dr: 1.0,
        ..q.clone()
    }
    .mean_field()
    .steady_temperature();
    if let (Some(t), Some(t1)) = (target, unit) {
        let h = (t / t1).powf((3.0 - 2.0 * q.delta) / 2.0);
        if h.is_finite() && h > 0.0 {
            q.h_dr = h;
        }
    }
    q
}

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

/// `v` to three significant digits, plain from 0.01 up, `m e±n` below.
pub fn three_digits(v: f64) -> String {
    if v == 0.0 || v.abs() >= 0.01 {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// The names of the sides, left to right.
pub const SIDE_NAMES: [&str; 2] = ["left", "right"];

/// Each side's colour in the plots of the compare view.
pub const SIDE_COLORS: [Color32; 2] = [
    Color32::from_rgb(40, 90, 200),
    Color32::from_rgb(230, 110, 0),
];

/// Time windows of the time plots: the last so many simulated seconds, or
/// everything since the reset.
const PLOT_WINDOWS: [(Option<f64>, &str); 4] = [
    (Some(10.0), "last 10 s"),
    (Some(60.0), "last 60 s"),
    (Some(600.0), "last 600 s"),
    (None, "since reset"),
];

/// Speed choices: simulated seconds per wall second.
const SPEEDS: [(Option<f64>, &str); 6] = [
    (None, "as fast as possible"),
    (Some(0.1), "0.1 × real time"),
    (Some(0.3), "0.3 × real time"),
    (Some(1.0), "real time"),
    (Some(3.0), "3 × real time"),
    (Some(10.0), "10 × real time"),
];

/// The index in [`SPEEDS`] of the speed `x` (simulated seconds per wall
/// second), if it is one of them.
pub fn speed_choice(x: f64) -> Option<usize> {
    SPEEDS.iter().position(|(v, _)| *v == Some(x))
}

/// What the controls hold between frames.
pub struct Controls {
    /// One entry per gas on screen (two in the compare view).
    pub sides: Vec<SideControls>,
    /// Which sides the controls act on in the compare view.
    pub linked: Linked,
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
    /// Commands to send this frame, each with the side it is for.
    pub outbox: Vec<(usize, Command)>,
    /// Show the crystalline fraction against time (measured only while shown).
    pub show_clusters: bool,
    /// Index into the time windows of the time plots.
    pub plot_window: usize,
    /// The temperature plot on a log10 axis (a cooling gas falls by
    /// decades).
    pub log_temperature: bool,
    /// Whether the gas view is being recorded (set by the window).
    pub recording: bool,
    /// Window requests this frame.
    pub requests: WindowRequests,
    /// Last message to show (screenshot written, errors).
    pub message: Option<String>,
    /// Frames per second, measured by the window.
    pub fps: f64,
}

impl Controls {
    /// Controls starting from `params`.
    pub fn new(params: Params, preset: Option<String>) -> Self {
        Controls {
            sides: vec![SideControls::new(params, preset)],
            linked: Linked::Both,
            paused: false,
            speed: 0,
            color_mode: ColorMode::Uniform,
            projector: false,
            large: false,
            outbox: Vec::new(),
            show_clusters: true,
            plot_window: 1,
            log_temperature: false,
            recording: false,
            requests: WindowRequests::default(),
            message: None,
            fps: 0.0,
        }
    }

    /// The sides the controls act on now.
    pub fn targets(&self) -> Vec<usize> {
        match (self.sides.len(), self.linked) {
            (1, _) | (_, Linked::Left) => vec![0],
            (_, Linked::Right) => vec![1],
            (n, Linked::Both) => (0..n).collect(),
        }
    }

    /// The side whose values the sliders show.
    fn shown(&self) -> usize {
        if self.sides.len() > 1 && self.linked == Linked::Right {
            1
        } else {
            0
        }
    }

    /// Queues `command` for every side.
    fn send_to_all(&mut self, command: Command) {
        for k in 0..self.sides.len() {
            self.outbox.push((k, command.clone()));
        }
    }

    /// Sets a live parameter as its slider would, on the sides the
    /// controls act on, and queues its commands.
    pub fn set_live(&mut self, field: LiveField, value: f64) {
        for k in self.targets() {
            field.set(&mut self.sides[k].params, value);
            self.outbox.push((k, Command::SetLive(field, value)));
        }
    }

    /// Adds the right side of the compare view (the window starts its
    /// simulation).
    pub fn open_second(&mut self, side: SideControls) {
        self.sides.truncate(1);
        self.sides.push(side);
        self.linked = Linked::Both;
    }

    /// Removes the right side.
    pub fn close_second(&mut self) {
        self.sides.truncate(1);
    }

    /// Takes in a new snapshot of side `k`: a command the simulation
    /// refused is shown as the panel's message, and the side's controls go
    /// back to the parameters the simulation holds.
    pub fn receive(&mut self, k: usize, snapshot: &Snapshot) {
        let many = self.sides.len() > 1;
        let Some(side) = self.sides.get_mut(k) else {
            return;
        };
        if let Some((number, message)) = &snapshot.refusal
            && side.refusals_seen < *number
        {
            side.refusals_seen = *number;
            self.message = Some(if many {
                format!("{}: {message}", SIDE_NAMES[k])
            } else {
                message.clone()
            });
            side.params = snapshot.params.clone();
        }
    }

    /// Handles the keyboard shortcuts.
    pub fn shortcuts(&mut self, ctx: &egui::Context) {
        let (space, r, s, f, n, g) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::R),
                i.key_pressed(egui::Key::S),
                i.key_pressed(egui::Key::F) || i.key_pressed(egui::Key::F11),
                i.key_pressed(egui::Key::N),
                i.key_pressed(egui::Key::G),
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
            self.step();
        }
        if g {
            self.requests.toggle_recording = true;
        }
    }

    fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.send_to_all(Command::SetPaused(self.paused));
    }

    fn step(&mut self) {
        self.send_to_all(Command::Step);
        self.paused = true;
    }

    /// Chooses the speed `x` (simulated seconds per wall second, one of
    /// [`SPEEDS`]) and queues it for every side; `false` if `x` is not one.
    pub fn set_speed(&mut self, x: f64) -> bool {
        match speed_choice(x) {
            Some(k) => {
                self.speed = k;
                self.send_to_all(Command::SetSpeed(Some(x)));
                true
            }
            None => false,
        }
    }

    /// The speed chosen: simulated seconds per wall second, or `None` for
    /// as fast as possible.
    pub fn speed_setting(&self) -> Option<f64> {
        SPEEDS[self.speed].0
    }

    /// Starts every side again from its parameters (as the Reset button).
    pub fn reset_all(&mut self) {
        self.reset();
    }

    /// Every side starts again from its parameters (together, so the
    /// sides of the compare view keep the same simulated time).
    fn reset(&mut self) {
        for k in 0..self.sides.len() {
            let p = Box::new(self.sides[k].params.clone());
            self.outbox.push((k, Command::Reset(p)));
            self.outbox.push((k, Command::SetPaused(self.paused)));
        }
    }

    /// The control panel.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("granular-gas");
        ui.label("Driven inelastic hard disks (Cafiero, Luding & Herrmann 2000)");
        ui.separator();

        if self.sides.len() > 1 {
            ui.horizontal(|ui| {
                ui.label("controls act on");
                for (choice, name) in [
                    (Linked::Both, "both"),
                    (Linked::Left, "left"),
                    (Linked::Right, "right"),
                ] {
                    ui.selectable_value(&mut self.linked, choice, name)
                        .on_hover_text("Which gas the sliders and presets change; Pause, Step and Reset act on both");
                }
            });
        }
        let shown = self.shown();
        ui.label(RichText::new("Live physics").strong());
        for live in &LIVE {
            let mut value = live.field.get(&self.sides[shown].params);
            let slider = egui::Slider::new(&mut value, live.slider.0..=live.slider.1)
                .text(live.label())
                .logarithmic(live.logarithmic)
                .step_by(live.step);
            if ui.add(slider).on_hover_text(live.help).changed() {
                self.set_live(live.field, value);
            }
        }
        let before = self.sides[shown].params.clone();
        let p = &mut self.sides[shown].params;

        ui.separator();
        ui.label(RichText::new("On reset").strong());
        let mut n = p.n as u32;
        if ui
            .add(
                egui::Slider::new(&mut n, 16..=1_048_576)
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

        // linked: what changed on the side shown changes on the others
        let edited = self.sides[shown].params.clone();
        for k in self.targets() {
            let q = &mut self.sides[k].params;
            if edited.n != before.n {
                q.n = edited.n;
            }
            if edited.nu != before.nu {
                q.nu = edited.nu;
            }
            if edited.f_dr != before.f_dr {
                q.f_dr = edited.f_dr;
            }
            if edited.seed != before.seed {
                q.seed = edited.seed;
            }
        }

        ui.separator();
        ui.label(RichText::new("Presets").strong());
        let mut chosen = None;
        let current = self.sides[shown].preset.clone();
        ui.horizontal_wrapped(|ui| {
            for preset in PRESETS {
                if ui
                    .selectable_label(current.as_deref() == Some(preset.name), preset.name)
                    .on_hover_text(preset.summary)
                    .clicked()
                {
                    chosen = Some(preset);
                }
            }
        });
        if let Some(preset) = chosen {
            let name = Some(preset.name.to_string());
            let targets = self.targets();
            if targets.len() > 1 {
                // both: the preset beside its contrast, the paper's point
                self.sides[0] = SideControls::new(preset.params(), name);
                self.sides[1] = SideControls::new(contrast(&preset.params()), None);
            } else {
                self.sides[targets[0]] = SideControls::new(preset.params(), name);
            }
            self.reset();
        }
        let mut compare = self.sides.len() > 1;
        if ui
            .checkbox(&mut compare, "compare side by side")
            .on_hover_text("A second gas beside the first, on its own thread: the same scene with the other kind of driving (δ = 0 against δ = 1), the paper's contrast")
            .changed()
        {
            self.requests.compare = Some(compare);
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
                self.step();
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
            self.send_to_all(Command::SetSpeed(SPEEDS[self.speed].0));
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
            self.send_to_all(Command::SetColorMode(self.color_mode));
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
            let record = if self.recording {
                "Stop recording"
            } else {
                "Record"
            };
            if ui
                .button(record)
                .on_hover_text("Record the gas as an animated GIF in the working folder (G)")
                .clicked()
            {
                self.requests.toggle_recording = true;
            }
        });
        ui.checkbox(&mut self.large, "large interface")
            .on_hover_text("Bigger text and controls for the back of a room");
        ui.checkbox(&mut self.projector, "projector colours")
            .on_hover_text("Light background and high contrast for a projector; colour maps stay readable for colour-blind viewers");
        ui.label(RichText::new("Keys: Space pause · N step · R reset · S screenshot · G record · F fullscreen · wheel zoom · drag pan").small());

        if let Some(m) = &self.message {
            ui.label(RichText::new(m).small());
        }
    }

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
                self.send_to_all(Command::SetClusterMeasure(self.show_clusters));
            }
        });
        if snaps.iter().all(Option::is_none) {
            ui.label("waiting for the first snapshot…");
            return;
        }
        let compare = snaps.len() > 1;
        let name = |base: &str, k: usize| {
            if compare {
                format!("{base} {}", SIDE_NAMES[k])
            } else {
                base.to_string()
            }
        };
        let plots = if self.show_clusters { 3.0 } else { 2.0 };
        let height = ((ui.available_height() - 48.0 * plots) / plots - 8.0).max(100.0);
        // About one point per pixel column (the smallest and the largest
        // of each): a line of thousands of points costs the software
        // rasteriser more than the rest of the window.
        let columns = ui.available_width().max(50.0) as usize;
        let now = snaps
            .iter()
            .flatten()
            .map(|s| s.gas.time)
            .fold(0.0, f64::max);
        let from = PLOT_WINDOWS[self.plot_window].0.map(|w| now - w);
        let recent = |points: &[[f64; 2]]| -> Vec<[f64; 2]> {
            let start = from.map_or(0, |t0| points.partition_point(|p| p[0] < t0));
            decimate(&points[start..], columns)
        };
        // the time axis's width in pixels, less the y axis's labels
        let axis_pixels = (columns as f32 - 60.0).max(40.0);
        let x_bounds = |plot: Plot<'static>, from: Option<f64>, now: f64| -> Plot<'static> {
            plot.include_x(from.map_or(0.0, |t0| t0.max(0.0)))
                .include_x(now)
                .x_grid_spacer(move |input| spaced_marks(input, axis_pixels))
                .x_axis_formatter(|mark, _| time_label(mark))
        };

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
        let log = self.log_temperature;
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
        x_bounds(temperature, from, now).show(ui, |plot| {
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
                let mut history = recent(&s.history);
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

        ui.label(RichText::new("Velocity distribution f(v_x)").strong())
            .on_hover_text("Histogram of v_x over its rms since the last change, log scale; the Gaussian of the same width and the fit f0 exp(-B |v|^α)");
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
                    let Some(d) = s.and_then(|s| s.distribution.as_ref()) else {
                        continue;
                    };
                    let data: PlotPoints = d
                        .centers
                        .iter()
                        .zip(&d.density)
                        .zip(&d.counts)
                        .filter(|&((_, &f), &c)| c > 0 && f > 0.0)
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
                        "{}{fit_label} from {} samples",
                        if compare {
                            format!("{}: ", SIDE_NAMES[k])
                        } else {
                            String::new()
                        },
                        d.samples
                    ));
                }
            });
        for f in fits {
            ui.label(f);
        }

        if self.show_clusters {
            ui.label(RichText::new("Clusters: crystalline fraction").strong())
                .on_hover_text("Share of disks whose local hexatic order q6 is at least 0.7: near 0 in a homogeneous gas, large once crystalline clusters form (Fig. 1)");
            if compare {
                let k: Vec<(&str, Color32, String)> = (0..snaps.len())
                    .map(|k| ("—", SIDE_COLORS[k], SIDE_NAMES[k].to_string()))
                    .collect();
                key(ui, &k);
            }
            x_bounds(
                Plot::new("clusters")
                    .show_background(false)
                    .height(height)
                    .x_axis_label("t (s)")
                    .y_axis_label("crystalline fraction")
                    .allow_scroll(false)
                    .include_y(0.0)
                    .include_y(1.0),
                from,
                now,
            )
            .show(ui, |plot| {
                for (k, s) in snaps.iter().enumerate() {
                    let Some(s) = s else { continue };
                    plot.line(
                        Line::new(name("crystalline", k), recent(&s.clusters))
                            .color(SIDE_COLORS[k]),
                    );
                }
            });
        }
    }

    /// The status line of each side.
    pub fn status_line(&self, ui: &mut egui::Ui, snaps: &[Option<&Snapshot>]) {
        for (k, snap) in snaps.iter().enumerate() {
            let prefix = if snaps.len() > 1 {
                format!("{}: ", SIDE_NAMES[k])
            } else {
                String::new()
            };
            ui.horizontal_wrapped(|ui| match snap {
                None => {
                    ui.label(format!("{prefix}starting: building and equilibrating the gas…"));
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
                    let crystal = s
                        .crystalline_fraction
                        .map(|f| format!(" · crystalline {:.1}%", 100.0 * f))
                        .unwrap_or_default();
                    // the run protocol's own test of T since the last change
                    let steady = match &s.steady {
                        None => " · relaxing".to_string(),
                        Some(e) if e.stationary => format!(" · steady (drift z = {:.1})", e.drift_z),
                        Some(e) if e.transient_unsettled => " · still relaxing".to_string(),
                        Some(e) => format!(" · drifting (z = {:.1})", e.drift_z),
                    };
                    ui.label(format!(
                        "{prefix}{state} · t = {:.3} s · T = {:.3e} · {:.3e} collisions/s · real-time × {:.3} · {:.0} fps · TC {} ({tc:.2}%) · N = {}{crystal}{steady}",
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
    use super::{contrast, decimate, time_label, time_marks};
    use crate::physics::Preset;

    #[test]
    fn the_contrast_side_has_the_same_mean_field_temperature() {
        for name in ["fig1a", "fig3", "homogeneous"] {
            let p = Preset::find(name).unwrap().params();
            let q = contrast(&p);
            assert_ne!(p.delta, q.delta);
            let (t, u) = (
                p.mean_field().steady_temperature().unwrap(),
                q.mean_field().steady_temperature().unwrap(),
            );
            assert!((t / u - 1.0).abs() < 1e-9, "{name}: T_mf {t} against {u}");
        }
        // fig1a (δ = 1, r = 0.97, T_mf ≈ 5.1e-4) needs H_dr ≈ 5.1e-4 /s at δ = 0
        let q = contrast(&Preset::find("fig1a").unwrap().params());
        assert!((q.h_dr / 5.1e-4 - 1.0).abs() < 0.05, "H_dr = {}", q.h_dr);
    }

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
