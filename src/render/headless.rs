//! Offscreen rendering: a GPU device without a window, a render into a
//! texture, and the read-back of its pixels into an image.

use std::time::Duration;

use image::RgbaImage;
use thiserror::Error;

use super::gpu::DiskRenderer;
use super::scene::Scene;
use super::view::View;

/// What can go wrong on the way to pixels.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No adapter at all.
    #[error(
        "no graphics adapter found ({0}). Install a driver that wgpu can use: on Debian or Ubuntu \
         `apt-get install mesa-vulkan-drivers` (Vulkan on the CPU, lavapipe) or `libegl1 \
         libgl1-mesa-dri` (OpenGL on the CPU, llvmpipe); set WGPU_BACKEND=vulkan or gl to choose"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the graphics adapter {adapter} refused a device: {error}")]
    NoDevice {
        /// Adapter name and backend.
        adapter: String,
        /// wgpu's message.
        error: String,
    },
    /// The requested image is too large for the device.
    #[error(
        "an image of {width} × {height} pixels exceeds this adapter's limit of {limit} pixels per side"
    )]
    TooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The device's largest texture side.
        limit: u32,
    },
    /// Reading the pixels back failed.
    #[error("reading the image back from the GPU failed: {0}")]
    Readback(String),
}

/// A device and queue for offscreen work, with the adapter's description.
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name, backend and driver, for the user.
    pub adapter: String,
}

impl Gpu {
    /// Opens the first adapter wgpu finds (all native backends; restrict with
    /// `WGPU_BACKEND`), preferring a real GPU but taking a software one.
    pub fn headless() -> Result<Gpu, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if wgpu::Backends::from_env().is_none() {
            desc.backends = wgpu::Backends::PRIMARY | wgpu::Backends::GL;
        }
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(format!("backends {backends:?}: {e}")))?;
        let (name, device, queue) = open_device(&adapter)?;
        Ok(Gpu {
            device,
            queue,
            adapter: name,
        })
    }

    /// Renders `scene` through `view` into a `width × height` image.
    pub fn render(
        &self,
        renderer: &mut DiskRenderer,
        scene: &Scene,
        view: &View,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        let limit = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > limit || height > limit {
            return Err(RenderError::TooLarge {
                width,
                height,
                limit,
            });
        }
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("snapshot"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OFFSCREEN_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let target = texture.create_view(&wgpu::TextureViewDescriptor::default());
        renderer.prepare(&self.device, &self.queue, scene, view, width, height);

        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("snapshot"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("disks"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(renderer.clear_color(scene)),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            renderer.draw(&mut pass);
        }
        let readback = Readback::record(&self.device, &mut encoder, &texture);
        self.queue.submit(std::iter::once(encoder.finish()));
        readback.finish(&self.device)
    }
}

/// Name (with backend and driver), device and queue of `adapter`, with
/// limits a software GL adapter also grants.
pub fn open_device(
    adapter: &wgpu::Adapter,
) -> Result<(String, wgpu::Device, wgpu::Queue), RenderError> {
    let info = adapter.get_info();
    let name = format!("{} ({:?}, {})", info.name, info.backend, info.driver);
    let limits = if info.backend == wgpu::Backend::Gl {
        wgpu::Limits::downlevel_webgl2_defaults()
    } else {
        wgpu::Limits::default()
    }
    .using_resolution(adapter.limits());
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("granular-gas"),
        required_features: wgpu::Features::empty(),
        required_limits: limits,
        ..Default::default()
    }))
    .map_err(|e| RenderError::NoDevice {
        adapter: name.clone(),
        error: e.to_string(),
    })?;
    Ok((name, device, queue))
}

/// Reading an 8-bit RGBA or BGRA texture back into an image: the copy is
/// recorded into the frame's encoder, the pixels taken once it is submitted.
pub struct Readback {
    buffer: wgpu::Buffer,
    padded: u32,
    width: u32,
    height: u32,
    bgra: bool,
}

impl Readback {
    /// Records the copy of `texture` into a buffer whose rows are padded to
    /// the 256 bytes wgpu requires.
    pub fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
    ) -> Self {
        let (width, height) = (texture.width(), texture.height());
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded = (width * 4).div_ceil(align) * align;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded as u64 * height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: None,
                },
            },
            texture.size(),
        );
        let bgra = matches!(
            texture.format(),
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        Readback {
            buffer,
            padded,
            width,
            height,
            bgra,
        }
    }

    /// Waits for the submitted copy and returns the pixels as RGBA.
    pub fn finish(self, device: &wgpu::Device) -> Result<RgbaImage, RenderError> {
        let fail = |e: String| RenderError::Readback(e);
        let (tx, rx) = std::sync::mpsc::channel();
        self.buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| drop(tx.send(r)));
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: Some(Duration::from_secs(600)),
            })
            .map_err(|e| fail(e.to_string()))?;
        rx.recv()
            .map_err(|e| fail(e.to_string()))?
            .map_err(|e| fail(e.to_string()))?;
        let row = (self.width * 4) as usize;
        let mut pixels = Vec::with_capacity(row * self.height as usize);
        {
            let data = self
                .buffer
                .slice(..)
                .get_mapped_range()
                .map_err(|e| fail(e.to_string()))?;
            for padded_row in data.chunks_exact(self.padded as usize) {
                pixels.extend_from_slice(&padded_row[..row]);
            }
        }
        self.buffer.unmap();
        if self.bgra {
            for px in pixels.chunks_exact_mut(4) {
                px.swap(0, 2);
            }
        }
        RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| fail("wrong number of pixels".into()))
    }
}

/// Format of offscreen targets: 8-bit RGBA holding sRGB values as given
/// (no conversion), which is what a PNG stores.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
