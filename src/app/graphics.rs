//! The window's GPU side: the surface, device and renderers
//! ([`Graphics`]), and how a frame is encoded into a view (the gas views,
//! then egui's shapes), into an offscreen texture, and read back.

use std::path::PathBuf;
use std::sync::Arc;

use winit::window::Window;

use crate::experiment::files;
use crate::render::DiskRenderer;
use crate::render::headless::Readback;

/// The surface, device, queue and renderers of the window.
pub(super) struct Graphics {
    pub(super) window: Arc<Window>,
    pub(super) surface: wgpu::Surface<'static>,
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) config: wgpu::SurfaceConfiguration,
    /// One disk renderer per side.
    pub(super) disks: [DiskRenderer; 2],
    pub(super) egui: egui_wgpu::Renderer,
    pub(super) state: egui_winit::State,
    pub(super) adapter: String,
}

/// Reads back `r` and writes it as the PNG `path`.
pub(super) fn finish_screenshot(
    gfx: &Graphics,
    r: Readback,
    path: &std::path::Path,
) -> Result<PathBuf, String> {
    let img = r
        .finish(&gfx.device)
        .map_err(|e| format!("screenshot: {e}"))?;
    files::write_png(path, &img.into()).map_err(|e| e.to_string())?;
    Ok(path.to_path_buf())
}

/// The gas views (the sides `drawn`) on the panels' colour `clear`, then,
/// with `ui`, egui's shapes over them, into `view`.
pub(super) fn encode_view(
    encoder: &mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    gfx: &Graphics,
    clear: wgpu::Color,
    drawn: [bool; 2],
    ui: Option<(&[egui::ClippedPrimitive], &egui_wgpu::ScreenDescriptor)>,
) {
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
        for (disks, _) in gfx.disks.iter().zip(drawn).filter(|(_, d)| *d) {
            disks.draw(&mut pass);
        }
    }
    let Some((jobs, screen)) = ui else { return };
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
    gfx.egui.render(&mut pass, jobs, screen);
}

/// A texture of the window's size and format to draw into and read back.
pub(super) fn offscreen(gfx: &Graphics, label: &str) -> wgpu::Texture {
    gfx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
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
    })
}

/// The union of the rectangles the sides `drawn` cover, pixels
/// `[x, y, w, h]`.
pub(super) fn drawn_union(gfx: &Graphics, drawn: [bool; 2]) -> Option<[u32; 4]> {
    gfx.disks
        .iter()
        .zip(drawn)
        .filter(|(_, d)| *d)
        .filter_map(|(disks, _)| disks.drawn_rect())
        .reduce(|[ax, ay, aw, ah], [bx, by, bw, bh]| {
            let (x0, y0) = (ax.min(bx), ay.min(by));
            let (x1, y1) = ((ax + aw).max(bx + bw), (ay + ah).max(by + bh));
            [x0, y0, x1 - x0, y1 - y0]
        })
}
