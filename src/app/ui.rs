//! The egui side of the window: the control panel (sliders, presets,
//! buttons, shortcuts), the live plots and the status line. It turns what
//! the user does into [`SimCommand`]s for the simulation thread and never
//! touches the engine.

use egui::{Color32, RichText};

use super::simulation_thread::{SimCommand, Snapshot, Status};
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
    pub outbox: Vec<(usize, SimCommand)>,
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
    pub(super) fn send_to_all(&mut self, command: SimCommand) {
        for k in 0..self.sides.len() {
            self.outbox.push((k, command.clone()));
        }
    }

    /// Sets a live parameter as its slider would, on the sides the
    /// controls act on, and queues its commands.
    pub fn set_live(&mut self, field: LiveField, value: f64) {
        for k in self.targets() {
            field.set(&mut self.sides[k].params, value);
            self.outbox.push((k, SimCommand::SetLive(field, value)));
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
        self.send_to_all(SimCommand::SetPaused(self.paused));
    }

    fn step(&mut self) {
        self.send_to_all(SimCommand::Step);
        self.paused = true;
    }

    /// Chooses the speed `x` (simulated seconds per wall second, one of
    /// [`SPEEDS`]) and queues it for every side; `false` if `x` is not one.
    pub fn set_speed(&mut self, x: f64) -> bool {
        match speed_choice(x) {
            Some(k) => {
                self.speed = k;
                self.send_to_all(SimCommand::SetSpeed(Some(x)));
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
            self.outbox.push((k, SimCommand::Reset(p)));
            self.outbox.push((k, SimCommand::SetPaused(self.paused)));
        }
    }

    /// The control panel: which side the controls act on, the live
    /// parameters, those applied on reset, the presets, running, colour
    /// and the classroom tools, each in its own section.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("granular-gas");
        ui.label("Driven inelastic hard disks (Cafiero, Luding & Herrmann 2000)");
        ui.separator();
        self.side_choice(ui);
        self.live_physics(ui);
        self.on_reset(ui);
        self.presets(ui);
        self.running(ui);
        self.classroom(ui);
        if let Some(m) = &self.message {
            ui.label(RichText::new(m).small());
        }
    }

    /// In the compare view: which side the controls act on.
    fn side_choice(&mut self, ui: &mut egui::Ui) {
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
    }

    /// One slider per live parameter (`physics::live`), sent at once.
    fn live_physics(&mut self, ui: &mut egui::Ui) {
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
    }

    /// N, ν, f_dr and the seed, applied on Reset (and to the linked sides).
    fn on_reset(&mut self, ui: &mut egui::Ui) {
        let shown = self.shown();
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
    }

    /// The paper's presets, and the compare view's switch.
    fn presets(&mut self, ui: &mut egui::Ui) {
        let shown = self.shown();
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
    }

    /// Pause, Step, Reset, the speed and the colour mode.
    fn running(&mut self, ui: &mut egui::Ui) {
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
            self.send_to_all(SimCommand::SetSpeed(SPEEDS[self.speed].0));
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
            self.send_to_all(SimCommand::SetColorMode(self.color_mode));
        }
        match self.color_mode {
            ColorMode::Uniform => {}
            ColorMode::Speed => color_bar(ui, "0", "speed / rms speed", "≥ 2.5"),
            ColorMode::Structure => color_bar(ui, "0 gas", "hexatic order q6", "1 crystal"),
        }
    }

    /// Screenshot, fullscreen, fit, record, and the classroom's display options.
    fn classroom(&mut self, ui: &mut egui::Ui) {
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
    use super::contrast;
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
}
