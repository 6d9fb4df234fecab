//! The window: winit's event loop ([`ApplicationHandler`]), a wgpu surface
//! on which the disk renderer draws the gas and egui draws the panel over
//! it in the same frame, zoom and pan, screenshots, and the frame counter
//! that scripted runs (`--frames N --screenshot FILE`) stop on.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Fullscreen, Window, WindowId};

use super::simulation_thread::{Command, SimulationHandle, Snapshot, Status, spawn};
use super::ui::Controls;
use crate::experiment::files;
use crate::physics::Params;
use crate::physics::live::LiveField;
use crate::picture::{self, ColorMode};
use crate::render::color::Palette;
use crate::render::headless::Readback;
use crate::render::{DiskRenderer, Scene, View};

/// How the window is started.
#[derive(Clone, Debug)]
pub struct WindowOptions {
    /// Parameters of the first run.
    pub params: Params,
    /// Preset they came from.
    pub preset: Option<String>,
    /// Stop after this many frames.
    pub frames: Option<u64>,
    /// Save what the window shows as this PNG before stopping.
    pub screenshot: Option<PathBuf>,
    /// Live changes applied at the third frame, as the sliders would.
    pub live: Vec<(LiveField, f64)>,
    /// Large interface.
    pub large: bool,
    /// Projector colours.
    pub projector: bool,
    /// Start in fullscreen.
    pub fullscreen: bool,
    /// First colour mode.
    pub color_mode: ColorMode,
}

/// What a window session did, for scripts.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WindowReport {
    /// Frames drawn.
    pub frames: u64,
    /// Wall-clock seconds the window was open.
    pub wall_s: f64,
    /// Frames per second over the session (after the first frame).
    pub fps: f64,
    /// Adapter used.
    pub adapter: String,
    /// Screenshot written.
    pub screenshot: Option<PathBuf>,
    /// Last snapshot's simulated time, s.
    pub time: f64,
    /// Last snapshot's temperature.
    pub temperature: f64,
    /// Simulated seconds per wall second, recently.
    pub real_time_factor: f64,
    /// Collisions per wall second, recently.
    pub collisions_per_s: f64,
    /// Settings the engine held at the end.
    pub engine: Option<super::simulation_thread::EngineSettings>,
    /// Failure message of the simulation, if it stopped.
    pub failure: Option<String>,
}

/// Why the window could not be used.
#[derive(Debug, thiserror::Error)]
pub enum WindowError {
    /// No display to open a window on.
    #[error("cannot open a window: {0}")]
    NoDisplay(String),
    /// The GPU setup failed.
    #[error("cannot draw in the window: {0}")]
    Graphics(String),
    /// Writing the screenshot failed.
    #[error("{0}")]
    Screenshot(String),
}

struct Graphics {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    disks: DiskRenderer,
    egui: egui_wgpu::Renderer,
    state: egui_winit::State,
    adapter: String,
}

struct App {
    options: WindowOptions,
    sim: SimulationHandle,
    controls: Controls,
    latest: Option<Snapshot>,
    scene: Option<Scene>,
    scene_dirty: bool,
    view: View,
    disk_area: egui::Rect,
    egui_ctx: egui::Context,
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
    let sim = spawn(options.params.clone());
    let mut controls = Controls::new(options.params.clone(), options.preset.clone());
    controls.large = options.large;
    controls.projector = options.projector;
    controls.color_mode = options.color_mode;
    if options.color_mode != ColorMode::Uniform {
        let _ = sim.commands.send(Command::SetColorMode(options.color_mode));
    }
    let egui_ctx = egui::Context::default();
    install_fonts(&egui_ctx);
    let mut app = App {
        fullscreen: options.fullscreen,
        options,
        sim,
        controls,
        latest: None,
        scene: None,
        scene_dirty: false,
        view: View::default(),
        disk_area: egui::Rect::NOTHING,
        egui_ctx,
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
    app.sim.stop();
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    let latest = app.latest.as_ref();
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
        time: latest.map_or(0.0, |s| s.gas.time),
        temperature: latest.map_or(f64::NAN, |s| s.temperature),
        real_time_factor: latest.map_or(0.0, |s| s.real_time_factor),
        collisions_per_s: latest.map_or(0.0, |s| s.collisions_per_s),
        engine: latest.map(|s| s.engine),
        failure: latest.and_then(|s| match &s.status {
            Status::Failed(m) => Some(m.clone()),
            _ => None,
        }),
    })
}

/// DejaVu Sans (shipped in `assets/`) behind egui's own fonts, so Greek
/// letters and symbols never show as empty boxes.
fn install_fonts(ctx: &egui::Context) {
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
        let disks = DiskRenderer::new(&device, config.format);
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

    fn rebuild_scene(&mut self) {
        let Some(s) = &self.latest else { return };
        let palette = self.palette();
        self.scene = Some(picture::scene(
            &s.gas,
            &s.color_values,
            s.color_mode,
            &palette,
        ));
        self.scene_dirty = false;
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
        self.scene_dirty = true;
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(s) = self.sim.snapshots.take() {
            self.controls.receive(&s);
            if let Some(old) = self.latest.replace(s) {
                // its memory goes back to the simulation for the next one
                let _ = self.sim.spent.try_publish(old);
            }
            self.scene_dirty = true;
        }
        if self.frames == 2 {
            for (field, value) in self.options.live.clone() {
                self.controls.set_live(field, value);
            }
        }
        self.style();
        if self.scene_dirty {
            self.rebuild_scene();
        }
        let Some(gfx) = self.gfx.as_mut() else { return };
        let raw = gfx.state.take_egui_input(&gfx.window);
        let latest = self.latest.as_ref();
        let controls = &mut self.controls;
        let mut disk_area = self.disk_area;
        let mut view = self.view;
        let output = self.egui_ctx.run_ui(raw, |ui| {
            controls.shortcuts(ui.ctx());
            // The panels leave their fill to the frame's clear colour: on a
            // software rasteriser egui's fragment shader costs about 70 ns a
            // pixel, and the panels' fills were half the frame
            // (docs/performance.md).
            let clear_panel = egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT);
            egui::Panel::bottom("status")
                .frame(clear_panel)
                .show(ui, |ui| {
                    controls.status_line(ui, latest);
                });
            egui::Panel::right("plots")
                .frame(clear_panel)
                .resizable(true)
                .default_size(380.0)
                .show(ui, |ui| controls.plots(ui, latest));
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
                    disk_area = rect;
                    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
                    let (w, h) = (rect.width() as f64, rect.height() as f64);
                    if response.dragged() {
                        let d = response.drag_delta();
                        view.pan_pixels(d.x as f64, d.y as f64, w, h);
                    }
                    if response.hovered() {
                        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
                        if scroll != 0.0
                            && let Some(p) = response.hover_pos()
                        {
                            let q = [(p.x - rect.min.x) as f64, (p.y - rect.min.y) as f64];
                            view.zoom_about((scroll as f64 / 200.0).exp(), q, w, h);
                        }
                    }
                    if let Some(Snapshot {
                        status: Status::Failed(message),
                        ..
                    }) = latest
                    {
                        egui::Frame::new()
                            .fill(egui::Color32::from_rgb(150, 20, 20))
                            .inner_margin(12.0)
                            .show(ui, |ui| {
                                ui.label(
                                    egui::RichText::new(format!(
                                        "The simulation stopped: {message}\nChange the parameters and press Reset (R)."
                                    ))
                                    .color(egui::Color32::WHITE)
                                    .strong(),
                                );
                            });
                    }
                    if latest.is_none() {
                        ui.label("building and equilibrating the gas…");
                    }
                });
        });
        self.disk_area = disk_area;
        self.view = view;
        gfx.state
            .handle_platform_output(&gfx.window, output.platform_output.clone());
        for c in self.controls.outbox.drain(..) {
            let _ = self.sim.commands.send(c);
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

        // ---- draw ----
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
        let area = [
            (self.disk_area.min.x * ppp).round().max(0.0) as u32,
            (self.disk_area.min.y * ppp).round().max(0.0) as u32,
            (self.disk_area.width() * ppp).round().max(1.0) as u32,
            (self.disk_area.height() * ppp).round().max(1.0) as u32,
        ];
        let target = [gfx.config.width, gfx.config.height];
        if let Some(scene) = &self.scene {
            gfx.disks
                .prepare_in(&gfx.device, &gfx.queue, scene, &self.view, area, target);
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
                && self.options.frames.is_some_and(|n| self.frames + 1 >= n));
        // the panels' colour: they are drawn without a fill of their own
        let clear = gfx.disks.encode_color(
            self.egui_ctx
                .global_style()
                .visuals
                .panel_fill
                .to_normalized_gamma_f32(),
        );
        let draw = |encoder: &mut wgpu::CommandEncoder,
                    view: &wgpu::TextureView,
                    gfx: &Graphics,
                    scene: bool| {
            {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("disks"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(clear),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    ..Default::default()
                });
                if scene {
                    gfx.disks.draw(&mut pass);
                }
            }
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("egui"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Load,
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    ..Default::default()
                })
                .forget_lifetime();
            gfx.egui.render(&mut pass, &jobs, &screen);
        };
        let has_scene = self.scene.is_some();
        if let Some(f) = &frame {
            let view = f
                .texture
                .create_view(&wgpu::TextureViewDescriptor::default());
            draw(&mut encoder, &view, gfx, has_scene);
        }
        let shot = want_shot.then(|| {
            let texture = gfx.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("screenshot"),
                size: wgpu::Extent3d {
                    width: gfx.config.width,
                    height: gfx.config.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: gfx.config.format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            draw(&mut encoder, &view, gfx, has_scene);
            texture
        });
        let mut pending_shot = None;
        if let Some(texture) = &shot {
            pending_shot = Some(Readback::record(&gfx.device, &mut encoder, texture));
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
        if let Some(readback) = pending_shot {
            let path = requests_path(&self.options, requests.screenshot);
            match finish_screenshot(gfx, readback, &path) {
                Ok(()) => {
                    self.controls.message = Some(format!("screenshot saved: {}", path.display()));
                    eprintln!("screenshot saved: {}", path.display());
                    self.screenshot_written = Some(path);
                }
                Err(e) => {
                    self.controls.message = Some(e.clone());
                    if !requests.screenshot {
                        self.error = Some(WindowError::Screenshot(e));
                    }
                }
            }
        }

        // ---- bookkeeping ----
        // scripted runs count frames from the first state shown
        if self.options.frames.is_some() && self.latest.is_none() {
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
        if self.options.frames.is_some_and(|n| self.frames >= n) {
            event_loop.exit();
        }
    }
}

/// Where a screenshot goes: the `--screenshot` file for scripted runs, a
/// time-stamped file in the working folder for the button.
fn requests_path(options: &WindowOptions, by_user: bool) -> PathBuf {
    match (&options.screenshot, by_user) {
        (Some(p), false) => p.clone(),
        _ => {
            let stamp = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs());
            PathBuf::from(format!("granular-gas-{stamp}.png"))
        }
    }
}

fn finish_screenshot(gfx: &Graphics, r: Readback, path: &std::path::Path) -> Result<(), String> {
    let img = r
        .finish(&gfx.device)
        .map_err(|e| format!("screenshot: {e}"))?;
    files::write_png(path, &img.into()).map_err(|e| e.to_string())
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
