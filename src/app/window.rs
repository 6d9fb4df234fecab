//! The window: winit's event loop ([`ApplicationHandler`]), a wgpu surface
//! on which the disk renderer draws the gas (one side, or two side by side
//! in the compare view, each fed by its own simulation thread) and egui
//! draws the panel over it in the same frame, zoom and pan, screenshots,
//! GIF recordings, and the frame counter that scripted runs
//! (`--frames N --screenshot FILE`) stop on.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Fullscreen, Window, WindowId};

use super::gas_view::gas_views;
use super::graphics::{Graphics, drawn_union, encode_view, finish_screenshot, offscreen};
use super::recorder::{Recorder, Recording};
pub use super::session::{SideReport, WindowError, WindowOptions, WindowReport};
use super::simulation_thread::{Pace, SimCommand, SimulationHandle, Snapshot, Status, spawn_paced};
use super::ui::{Controls, SIDE_NAMES, SideControls, WindowRequests, contrast};
use crate::physics::Params;
use crate::picture::{self, ColorMode};
use crate::render::color::Palette;
use crate::render::headless::Readback;
use crate::render::{DiskRenderer, RenderError, Scene, View};

/// One gas on screen: its simulation thread, its newest snapshot, the
/// scene drawn from it, and where on screen.
struct Side {
    sim: SimulationHandle,
    latest: Option<Snapshot>,
    scene: Option<Scene>,
    scene_dirty: bool,
    area: egui::Rect,
}

impl Side {
    /// Starts the simulation thread of `params` as side `k` of `pace`.
    fn spawn(
        params: Params,
        color_mode: ColorMode,
        clusters: bool,
        until: Option<f64>,
        pace: &Arc<Pace>,
        k: usize,
    ) -> Side {
        let sim = spawn_paced(params, Some((Arc::clone(pace), k)));
        if color_mode != ColorMode::Uniform {
            let _ = sim.commands.send(SimCommand::SetColorMode(color_mode));
        }
        let _ = sim.commands.send(SimCommand::SetClusterMeasure(clusters));
        if let Some(t) = until {
            let _ = sim.commands.send(SimCommand::StopAt(t));
        }
        Side {
            sim,
            latest: None,
            scene: None,
            scene_dirty: false,
            area: egui::Rect::NOTHING,
        }
    }

    /// What the session showed of this side.
    fn report(&self, k: usize, controls: &Controls) -> SideReport {
        let latest = self.latest.as_ref();
        let p = latest.map_or_else(|| controls.sides[k].params.clone(), |s| s.params.clone());
        SideReport {
            side: SIDE_NAMES[k].into(),
            preset: controls.sides.get(k).and_then(|c| c.preset.clone()),
            r: p.r,
            delta: p.delta,
            n: p.n,
            time: latest.map_or(0.0, |s| s.gas.time),
            temperature: latest.map_or(f64::NAN, |s| s.temperature),
            crystalline_fraction: latest.and_then(|s| s.crystalline_fraction),
            collisions_per_s: latest.map_or(0.0, |s| s.collisions_per_s),
            real_time_factor: latest.map_or(0.0, |s| s.real_time_factor),
            alpha: latest
                .and_then(|s| s.distribution.as_ref())
                .and_then(|d| d.fit)
                .map(|f| f.alpha),
            distribution_window_s: latest
                .and_then(|s| s.distribution.as_ref())
                .map(|d| d.window),
            steady: latest.and_then(|s| s.steady).map(|e| e.stationary),
            window_opens_at_s: latest.map(|s| s.window_opens_at),
            engine: latest.map(|s| s.engine),
            failure: latest.and_then(|s| match &s.status {
                Status::Failed(m) => Some(m.clone()),
                _ => None,
            }),
        }
    }
}

struct App {
    options: WindowOptions,
    sides: Vec<Side>,
    /// The sides' shared clock.
    pace: Arc<Pace>,
    controls: Controls,
    view: View,
    egui_ctx: egui::Context,
    recorder: Option<Recorder>,
    recording: Option<Recording>,
    gfx: Option<Graphics>,
    frames: u64,
    opened: Instant,
    first_frame: Option<Instant>,
    fps_clock: (Instant, u64),
    fullscreen: bool,
    error: Option<WindowError>,
    screenshot_written: Option<PathBuf>,
    styled: Option<(bool, bool)>,
}

/// Opens the window and runs until it is closed (or `frames` are drawn).
pub fn run_window(options: WindowOptions) -> Result<WindowReport, WindowError> {
    let event_loop = EventLoop::new().map_err(|e| WindowError::NoDisplay(e.to_string()))?;
    let mut controls = Controls::new(options.params.clone(), options.preset.clone());
    controls.large = options.large;
    controls.projector = options.projector;
    controls.color_mode = options.color_mode;
    let pace = Pace::new(2);
    let mut sides = vec![Side::spawn(
        options.params.clone(),
        options.color_mode,
        controls.show_clusters,
        options.until,
        &pace,
        0,
    )];
    if let Some((params, preset)) = &options.compare {
        controls.open_second(SideControls::new(params.clone(), preset.clone()));
        sides.push(Side::spawn(
            params.clone(),
            options.color_mode,
            controls.show_clusters,
            options.until,
            &pace,
            1,
        ));
    }
    let recorder = match &options.record {
        Some(path) => {
            Some(Recorder::start(path, options.record_fps).map_err(WindowError::Recording)?)
        }
        None => None,
    };
    controls.recording = recorder.is_some();
    if let Some(x) = options.speed {
        controls.set_speed(x);
    }
    controls.log_temperature = options.log_temperature;
    let egui_ctx = egui::Context::default();
    install_fonts(&egui_ctx);
    let mut app = App {
        fullscreen: options.fullscreen,
        options,
        sides,
        pace,
        controls,
        view: View::default(),
        egui_ctx,
        recorder,
        recording: None,
        gfx: None,
        frames: 0,
        opened: Instant::now(),
        first_frame: None,
        fps_clock: (Instant::now(), 0),
        error: None,
        screenshot_written: None,
        styled: None,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| WindowError::NoDisplay(e.to_string()))?;
    // clocks first: stopping the thread may wait for an equilibration
    let wall_s = app.opened.elapsed().as_secs_f64();
    let fps = match app.first_frame {
        Some(t) if app.frames > 1 => (app.frames - 1) as f64 / t.elapsed().as_secs_f64(),
        _ => 0.0,
    };
    for side in &mut app.sides {
        side.sim.stop();
    }
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    if let Some(r) = app.recorder.take() {
        let done = r.finish().map_err(WindowError::Recording)?;
        eprintln!(
            "recording saved: {} ({} frames)",
            done.path.display(),
            done.frames
        );
        app.recording = Some(done);
    }
    let sides: Vec<SideReport> = app
        .sides
        .iter()
        .enumerate()
        .map(|(k, s)| s.report(k, &app.controls))
        .collect();
    // the fields of the first side, at the top for scripts of one gas
    let first = sides[0].clone();
    Ok(WindowReport {
        frames: app.frames,
        wall_s,
        fps,
        adapter: app
            .gfx
            .as_ref()
            .map(|g| g.adapter.clone())
            .unwrap_or_default(),
        screenshot: app.screenshot_written.clone(),
        time: first.time,
        temperature: first.temperature,
        real_time_factor: first.real_time_factor,
        collisions_per_s: first.collisions_per_s,
        engine: first.engine,
        failure: first.failure,
        sides,
        recording: app.recording.take(),
    })
}

/// DejaVu Sans (shipped in `assets/`) behind egui's own fonts, so Greek
/// letters and symbols never show as empty boxes.
pub fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::default();
    fonts.font_data.insert(
        "DejaVuSans".into(),
        Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/DejaVuSans.ttf"
        ))),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .entry(family)
            .or_default()
            .push("DejaVuSans".into());
    }
    ctx.set_fonts(fonts);
}

impl App {
    fn palette(&self) -> Palette {
        if self.controls.projector {
            Palette::PROJECTOR
        } else {
            Palette::PAPER
        }
    }

    fn init_graphics(&mut self, event_loop: &ActiveEventLoop) -> Result<Graphics, WindowError> {
        let mut attributes = Window::default_attributes()
            .with_title("granular-gas: driven granular gas")
            .with_inner_size(LogicalSize::new(1280.0, 800.0));
        if self.fullscreen {
            attributes = attributes.with_fullscreen(Some(Fullscreen::Borderless(None)));
        }
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| WindowError::NoDisplay(e.to_string()))?,
        );
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        if wgpu::Backends::from_env().is_none() {
            desc.backends = wgpu::Backends::PRIMARY | wgpu::Backends::GL;
        }
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(Arc::clone(&window))
            .map_err(|e| WindowError::Graphics(e.to_string()))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|e| {
            WindowError::Graphics(format!(
                "no adapter can draw in this window ({e}); install Mesa's drivers \
                 (apt-get install mesa-vulkan-drivers libegl1 libgl1-mesa-dri)"
            ))
        })?;
        if adapter.get_info().device_type == wgpu::DeviceType::Cpu {
            // On a software rasteriser (llvmpipe) the anti-aliasing fringe
            // egui puts around every shape costs a quarter of the frame
            // (docs/performance.md); edges are a pixel harder without it.
            self.egui_ctx
                .tessellation_options_mut(|o| o.feathering = false);
        }
        let (adapter_name, device, queue) = crate::render::headless::open_device(&adapter)
            .map_err(|e| WindowError::Graphics(e.to_string()))?;
        let size = window.inner_size();
        let mut config = surface
            .get_default_config(&adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| {
                WindowError::Graphics("the surface is not supported by the adapter".into())
            })?;
        // egui draws in gamma space: prefer a non-sRGB surface format.
        let caps = surface.get_capabilities(&adapter);
        // (8-bit only: the screenshot read-back and the renderer expect it)
        if let Some(f) = caps.formats.iter().find(|f| {
            matches!(
                f,
                wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
            )
        }) {
            config.format = *f;
        }
        config.usage |= wgpu::TextureUsages::RENDER_ATTACHMENT;
        config.present_mode = wgpu::PresentMode::AutoVsync;
        surface.configure(&device, &config);
        let disks = [
            DiskRenderer::new(&device, config.format),
            DiskRenderer::new(&device, config.format),
        ];
        let egui = egui_wgpu::Renderer::new(
            &device,
            config.format,
            egui_wgpu::RendererOptions::default(),
        );
        let state = egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &*window,
            Some(window.scale_factor() as f32),
            None,
            Some(device.limits().max_texture_dimension_2d as usize),
        );
        eprintln!("window: drawing on {adapter_name}");
        Ok(Graphics {
            window,
            surface,
            device,
            queue,
            config,
            disks,
            egui,
            state,
            adapter: adapter_name,
        })
    }

    /// The scenes of the sides whose snapshot changed.
    fn rebuild_scenes(&mut self) {
        let palette = self.palette();
        for side in &mut self.sides {
            if !side.scene_dirty {
                continue;
            }
            side.scene_dirty = false;
            let Some(s) = &side.latest else { continue };
            side.scene = Some(picture::scene(
                &s.gas,
                &s.color_values,
                s.color_mode,
                &palette,
            ));
        }
    }

    /// Opens or closes the right side of the compare view.
    fn set_compare(&mut self, on: bool) {
        if on && self.sides.len() == 1 {
            let left = &self.controls.sides[0];
            let params = contrast(&left.params);
            self.controls
                .open_second(SideControls::new(params.clone(), None));
            let side = Side::spawn(
                params,
                self.controls.color_mode,
                self.controls.show_clusters,
                self.options.until,
                &self.pace,
                1,
            );
            let _ = side
                .sim
                .commands
                .send(SimCommand::SetSpeed(self.controls.speed_setting()));
            if self.controls.paused {
                let _ = side.sim.commands.send(SimCommand::SetPaused(true));
            }
            self.sides.push(side);
            // both start from switch-on together
            self.controls.reset_all();
        } else if !on && self.sides.len() > 1 {
            self.controls.close_second();
            self.sides.truncate(1);
        }
    }

    /// Starts recording into a time-stamped GIF, or ends the recording.
    fn toggle_recording(&mut self) {
        match self.recorder.take() {
            Some(r) => match r.finish() {
                Ok(done) => {
                    self.controls.message = Some(format!(
                        "recording saved: {} ({} frames)",
                        done.path.display(),
                        done.frames
                    ));
                    self.recording = Some(done);
                }
                Err(e) => self.controls.message = Some(e),
            },
            None => match Recorder::start(&stamped("gif"), self.options.record_fps) {
                Ok(r) => {
                    self.controls.message = Some(format!("recording {}…", r.path().display()));
                    self.recorder = Some(r);
                }
                Err(e) => self.controls.message = Some(e),
            },
        }
        self.controls.recording = self.recorder.is_some();
    }

    fn style(&mut self) {
        let want = (self.controls.large, self.controls.projector);
        if self.styled == Some(want) {
            return;
        }
        self.styled = Some(want);
        self.egui_ctx
            .set_zoom_factor(if self.controls.large { 1.5 } else { 1.0 });
        if self.controls.projector {
            let mut v = egui::Visuals::light();
            v.override_text_color = Some(egui::Color32::BLACK);
            self.egui_ctx.set_visuals(v);
        } else {
            self.egui_ctx.set_visuals(egui::Visuals::dark());
        }
        for side in &mut self.sides {
            side.scene_dirty = true;
        }
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        for (k, side) in self.sides.iter_mut().enumerate() {
            if let Some(s) = side.sim.snapshots.take() {
                self.controls.receive(k, &s);
                if let Some(old) = side.latest.replace(s) {
                    // its memory goes back to the simulation for the next one
                    let _ = side.sim.spent.try_publish(old);
                }
                side.scene_dirty = true;
            }
        }
        if self.frames == 2 {
            for (field, value) in self.options.live.clone() {
                self.controls.set_live(field, value);
            }
        }
        self.style();
        self.rebuild_scenes();
        let Some(gfx) = self.gfx.as_mut() else { return };
        let raw = gfx.state.take_egui_input(&gfx.window);
        let latest: Vec<Option<&Snapshot>> = self.sides.iter().map(|s| s.latest.as_ref()).collect();
        let controls = &mut self.controls;
        let mut areas: Vec<egui::Rect> = self.sides.iter().map(|s| s.area).collect();
        let mut view = self.view;
        let output = self.egui_ctx.run_ui(raw, |ui| {
            controls.shortcuts(ui.ctx());
            // The panels leave their fill to the frame's clear colour: on a
            // software rasteriser egui's fragment shader costs about 70 ns a
            // pixel, and the panels' fills were half the frame
            // (docs/performance.md).
            let clear_panel =
                egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
            egui::Panel::bottom("status")
                .frame(clear_panel)
                .show(ui, |ui| {
                    controls.status_line(ui, &latest);
                });
            egui::Panel::right("plots")
                .frame(clear_panel)
                .resizable(true)
                .default_size(380.0)
                .show(ui, |ui| controls.plots(ui, &latest));
            egui::Panel::left("controls")
                .frame(clear_panel)
                .resizable(true)
                .default_size(340.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| controls.panel(ui));
                });
            egui::CentralPanel::default()
                .frame(egui::Frame::NONE)
                .show(ui, |ui| {
                    let rect = ui.max_rect();
                    gas_views(ui, rect, &latest, controls, &mut areas, &mut view);
                });
        });
        for (side, area) in self.sides.iter_mut().zip(&areas) {
            side.area = *area;
        }
        self.view = view;
        gfx.state
            .handle_platform_output(&gfx.window, output.platform_output.clone());
        for (k, c) in self.controls.outbox.drain(..) {
            if let Some(side) = self.sides.get(k) {
                let _ = side.sim.commands.send(c);
            }
        }
        let requests = std::mem::take(&mut self.controls.requests);
        if requests.reset_view {
            self.view = View::default();
        }
        if requests.toggle_fullscreen {
            self.fullscreen = !self.fullscreen;
            gfx.window
                .set_fullscreen(self.fullscreen.then_some(Fullscreen::Borderless(None)));
        }

        self.draw(output, &requests);

        // ---- requests that change the sides or the recording ----
        if let Some(on) = requests.compare {
            self.set_compare(on);
        }
        if requests.toggle_recording {
            self.toggle_recording();
        }

        self.count_frame(event_loop);
    }

    /// Draws the frame egui laid out (`output`) and the gas under it, takes
    /// the screenshot asked for and the recording's frame.
    fn draw(&mut self, output: egui::FullOutput, requests: &WindowRequests) {
        let Some(gfx) = self.gfx.as_mut() else { return };
        let ppp = output.pixels_per_point;
        let jobs = self.egui_ctx.tessellate(output.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [gfx.config.width, gfx.config.height],
            pixels_per_point: ppp,
        };
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                gfx.egui.update_texture(&gfx.device, &gfx.queue, *id, delta);
            }
        }
        let pixels = |r: egui::Rect| {
            [
                (r.min.x * ppp).round().max(0.0) as u32,
                (r.min.y * ppp).round().max(0.0) as u32,
                (r.width() * ppp).round().max(1.0) as u32,
                (r.height() * ppp).round().max(1.0) as u32,
            ]
        };
        let target = [gfx.config.width, gfx.config.height];
        let mut drawn = [false; 2];
        for (k, side) in self.sides.iter().enumerate() {
            if let Some(scene) = &side.scene {
                gfx.disks[k].prepare_in(
                    &gfx.device,
                    &gfx.queue,
                    scene,
                    &self.view,
                    pixels(side.area),
                    target,
                );
                drawn[k] = true;
            }
        }
        let mut encoder = gfx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let extra = gfx
            .egui
            .update_buffers(&gfx.device, &gfx.queue, &mut encoder, &jobs, &screen);
        let frame = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => Some(f),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gfx.surface.configure(&gfx.device, &gfx.config);
                None
            }
            _ => None,
        };
        let want_shot = requests.screenshot
            || (self.options.screenshot.is_some()
                && (self.options.frames.is_some_and(|n| self.frames + 1 >= n)
                    || reached(self.options.until, &self.sides)));
        // the panels' colour: they are drawn without a fill of their own
        let clear = gfx.disks[0].encode_color(
            self.egui_ctx
                .global_style()
                .visuals
                .panel_fill
                .to_normalized_gamma_f32(),
        );
        let draw = |encoder: &mut wgpu::CommandEncoder,
                    view: &wgpu::TextureView,
                    gfx: &Graphics,
                    with_egui: bool| {
            let ui = with_egui.then_some((&jobs[..], &screen));
            encode_view(encoder, view, gfx, clear, drawn, ui);
        };
        if let Some(f) = &frame {
            let view = f
                .texture
                .create_view(&wgpu::TextureViewDescriptor::default());
            draw(&mut encoder, &view, gfx, true);
        }
        let mut pending_shot = None;
        if want_shot {
            let texture = offscreen(gfx, "screenshot");
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            draw(&mut encoder, &view, gfx, true);
            pending_shot = Some(Readback::record(&gfx.device, &mut encoder, &texture));
        }
        // a recorded frame: the gas view alone, the sides' union
        let mut pending_frame = None;
        if let Some(recorder) = &self.recorder
            && recorder.due()
            && drawn[..self.sides.len()].iter().all(|&d| d)
        {
            let texture = offscreen(gfx, "recording");
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            draw(&mut encoder, &view, gfx, false);
            let union = drawn_union(gfx, drawn);
            pending_frame =
                union.map(|u| (Readback::record(&gfx.device, &mut encoder, &texture), u));
        }
        gfx.queue
            .submit(extra.into_iter().chain(std::iter::once(encoder.finish())));
        for id in &output.textures_delta.free {
            gfx.egui.free_texture(id);
        }
        if let Some(f) = frame {
            gfx.window.pre_present_notify();
            gfx.queue.present(f);
        }
        let shot = pending_shot.map(|readback| {
            let path = requests_path(&self.options, requests.screenshot);
            finish_screenshot(gfx, readback, &path)
        });
        let recorded = pending_frame.map(|(readback, rect)| (readback.finish(&gfx.device), rect));
        if let Some(done) = shot {
            self.screenshot_saved(done, requests.screenshot);
        }
        if let Some((img, rect)) = recorded {
            self.record_frame(img, rect);
        }
    }

    /// Reports a screenshot written (or not): in the window, and for a
    /// scripted one as the session's result.
    fn screenshot_saved(&mut self, done: Result<PathBuf, String>, by_user: bool) {
        match done {
            Ok(path) => {
                self.controls.message = Some(format!("screenshot saved: {}", path.display()));
                eprintln!("screenshot saved: {}", path.display());
                self.screenshot_written = Some(path);
            }
            Err(e) => {
                self.controls.message = Some(e.clone());
                if !by_user {
                    self.error = Some(WindowError::Screenshot(e));
                }
            }
        }
    }

    /// Adds a read-back frame, cut to the gas view `[x, y, w, h]`, to the
    /// recording.
    fn record_frame(&mut self, img: Result<image::RgbaImage, RenderError>, [x, y, w, h]: [u32; 4]) {
        let Some(recorder) = self.recorder.as_mut() else {
            return;
        };
        match img {
            Ok(img) => {
                let (w, h) = (
                    w.min(img.width().saturating_sub(x)),
                    h.min(img.height().saturating_sub(y)),
                );
                if w > 0 && h > 0 {
                    recorder.push(image::imageops::crop_imm(&img, x, y, w, h).to_image());
                }
            }
            Err(e) => self.controls.message = Some(format!("recording: {e}")),
        }
    }

    /// Counts the frame (from the first state shown, for scripted runs),
    /// measures the frame rate and closes a scripted run when it is done.
    fn count_frame(&mut self, event_loop: &ActiveEventLoop) {
        // scripted runs count frames from the first state shown
        let scripted = self.options.frames.is_some() || self.options.until.is_some();
        if scripted && self.sides.iter().any(|s| s.latest.is_none()) {
            return;
        }
        self.frames += 1;
        if self.first_frame.is_none() {
            self.first_frame = Some(Instant::now());
        }
        let (since, count) = self.fps_clock;
        let dt = since.elapsed().as_secs_f64();
        if dt > 0.5 {
            self.controls.fps = (self.frames - count) as f64 / dt;
            self.fps_clock = (Instant::now(), self.frames);
        }
        if self.options.frames.is_some_and(|n| self.frames >= n)
            || reached(self.options.until, &self.sides)
        {
            event_loop.exit();
        }
    }
}

/// Whether every side's latest state is at `until` (`--until`) or later.
fn reached(until: Option<f64>, sides: &[Side]) -> bool {
    until.is_some_and(|t| {
        sides
            .iter()
            .all(|s| s.latest.as_ref().is_some_and(|l| l.gas.time >= t))
    })
}

/// Where a screenshot goes: the `--screenshot` file for scripted runs, a
/// time-stamped file in the working folder for the button.
fn requests_path(options: &WindowOptions, by_user: bool) -> PathBuf {
    match (&options.screenshot, by_user) {
        (Some(p), false) => p.clone(),
        _ => stamped("png"),
    }
}

/// `granular-gas-<seconds since 1970>.<extension>` in the working folder.
fn stamped(extension: &str) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    PathBuf::from(format!("granular-gas-{stamp}.{extension}"))
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.init_graphics(event_loop) {
            Ok(g) => {
                g.window.request_redraw();
                self.gfx = Some(g);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if let Some(gfx) = self.gfx.as_mut() {
            let _ = gfx.state.on_window_event(&gfx.window, &event);
        }
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                if let Some(gfx) = self.gfx.as_mut()
                    && size.width > 0
                    && size.height > 0
                {
                    gfx.config.width = size.width;
                    gfx.config.height = size.height;
                    gfx.surface.configure(&gfx.device, &gfx.config);
                }
            }
            WindowEvent::RedrawRequested => {
                let minimised = self
                    .gfx
                    .as_ref()
                    .is_some_and(|g| g.window.is_minimized() == Some(true));
                if !minimised {
                    self.frame(event_loop);
                } else {
                    std::thread::sleep(std::time::Duration::from_millis(50));
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }
}
