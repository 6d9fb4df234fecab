//! The wgpu part: a pipeline that draws a [`Scene`] as instanced quads, each
//! cut into an anti-aliased circle by the fragment shader
//! (`shaders/disks.wgsl`); in a large gas whose disks are smaller than a
//! pixel, as one textured square of its density image instead
//! (`shaders/density.wgsl`, [`super::density`]). Works on any render target
//! (window surface or offscreen texture) of any 8-bit colour format.

use super::color::srgb_to_linear;
use super::density::{DensityImage, draws_as_image};
use super::scene::{Instance, Rgba, Scene};
use super::view::View;

const SHADER: &str = concat!(
    include_str!("../../shaders/view.wgsl"),
    include_str!("../../shaders/disks.wgsl")
);
const DENSITY_SHADER: &str = concat!(
    include_str!("../../shaders/view.wgsl"),
    include_str!("../../shaders/density.wgsl")
);

/// The density image's GPU side: its texture and the bind group that
/// binds it.
struct ImageTexture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

/// The GPU objects that draw disks.
pub struct DiskRenderer {
    pipeline: wgpu::RenderPipeline,
    view_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    instances: wgpu::Buffer,
    capacity: usize,
    count: u32,
    srgb_target: bool,
    scissor: Option<[u32; 4]>,
    viewport: [f32; 4],
    image_pipeline: wgpu::RenderPipeline,
    image_layout: wgpu::BindGroupLayout,
    image: Option<ImageTexture>,
    density: DensityImage,
    /// Whether the last prepared scene is drawn as its density image.
    image_mode: bool,
    /// The scene revision and size in the density image now.
    painted: Option<(u64, u32)>,
}

impl DiskRenderer {
    /// A renderer for targets of `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("disks.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("disks"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        const ATTRIBUTES: [wgpu::VertexAttribute; 4] =
            wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32, 2 => Float32, 3 => Float32x4];
        let pipeline = strip_pipeline(
            device,
            "disks",
            &module,
            &layout,
            &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Instance>() as wgpu::BufferAddress,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &ATTRIBUTES,
            })],
            format,
            Some(wgpu::BlendState::ALPHA_BLENDING),
        );
        let view_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view"),
            size: std::mem::size_of::<super::view::ViewUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view"),
            layout: &bind_group_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: view_buffer.as_entire_binding(),
            }],
        });
        let (image_pipeline, image_layout) =
            Self::image_pipeline(device, format, &bind_group_layout);
        let capacity = 1024;
        DiskRenderer {
            pipeline,
            view_buffer,
            bind_group,
            instances: Self::instance_buffer(device, capacity),
            capacity,
            count: 0,
            srgb_target: format.is_srgb(),
            scissor: None,
            viewport: [0.0; 4],
            image_pipeline,
            image_layout,
            image: None,
            density: DensityImage::default(),
            image_mode: false,
            painted: None,
        }
    }

    /// The pipeline that draws the box as one textured square, and the
    /// layout of its texture's bind group.
    fn image_pipeline(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        view_layout: &wgpu::BindGroupLayout,
    ) -> (wgpu::RenderPipeline, wgpu::BindGroupLayout) {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("density.wgsl"),
            source: wgpu::ShaderSource::Wgsl(DENSITY_SHADER.into()),
        });
        let image_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("density image"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("density image"),
            bind_group_layouts: &[Some(view_layout), Some(&image_layout)],
            immediate_size: 0,
        });
        let pipeline = strip_pipeline(device, "density image", &module, &layout, &[], format, None);
        (pipeline, image_layout)
    }

    /// Paints `scene` into the density image at `side` pixels a side and
    /// uploads it.
    fn upload_image(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        side: u32,
    ) {
        self.density.paint(scene, side);
        if self
            .image
            .as_ref()
            .is_none_or(|i| i.texture.width() != side)
        {
            let format = if self.srgb_target {
                wgpu::TextureFormat::Rgba8UnormSrgb
            } else {
                wgpu::TextureFormat::Rgba8Unorm
            };
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("density image"),
                size: wgpu::Extent3d {
                    width: side,
                    height: side,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("density image"),
                layout: &self.image_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                }],
            });
            self.image = Some(ImageTexture {
                texture,
                bind_group,
            });
        }
        let texture = &self.image.as_ref().expect("made above").texture;
        queue.write_texture(
            texture.as_image_copy(),
            &self.density.rgba,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * side),
                rows_per_image: Some(side),
            },
            texture.size(),
        );
    }

    /// Whether the last prepared scene is drawn as its density image
    /// (disks under a pixel, [`super::density`]).
    pub fn draws_image(&self) -> bool {
        self.image_mode
    }

    fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("disk instances"),
            size: (capacity * std::mem::size_of::<Instance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// The colour to clear the target with (the surround of `scene`), in
    /// the target's encoding.
    pub fn clear_color(&self, scene: &Scene) -> wgpu::Color {
        self.encode_color(scene.surround)
    }

    /// `c` (sRGB-encoded RGBA in [0, 1]) as a clear colour in the target's
    /// encoding.
    pub fn encode_color(&self, c: Rgba) -> wgpu::Color {
        let c = self.encode(c);
        wgpu::Color {
            r: c[0] as f64,
            g: c[1] as f64,
            b: c[2] as f64,
            a: c[3] as f64,
        }
    }

    fn encode(&self, c: Rgba) -> Rgba {
        if self.srgb_target {
            [
                srgb_to_linear(c[0]),
                srgb_to_linear(c[1]),
                srgb_to_linear(c[2]),
                c[3],
            ]
        } else {
            c
        }
    }

    /// Uploads `scene` seen through `view` into a target of
    /// `width × height` pixels, drawn over the whole target.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        view: &View,
        width: u32,
        height: u32,
    ) {
        self.prepare_in(
            device,
            queue,
            scene,
            view,
            [0, 0, width, height],
            [width, height],
        );
    }

    /// Uploads `scene` seen through `view` into the viewport `area`
    /// (`[x, y, width, height]` in pixels, origin top left) of a target of
    /// size `target`.
    pub fn prepare_in(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        view: &View,
        area: [u32; 4],
        target: [u32; 2],
    ) {
        let [ax, ay, aw, ah] = area;
        let (w, h) = (aw.max(1) as f64, ah.max(1) as f64);
        let size = glam::DVec2::new(w, h);
        let mut uniform = view.uniform(size);
        let corner = view.to_pixels(glam::DVec2::new(0.0, 1.0), size);
        uniform.image_origin = (glam::DVec2::new(ax as f64, ay as f64) + corner)
            .round()
            .as_vec2();
        queue.write_buffer(&self.view_buffer, 0, bytemuck::bytes_of(&uniform));
        let pixels_per_unit = view.pixels_per_unit(size);
        let side = pixels_per_unit.round().max(1.0);
        self.image_mode = draws_as_image(scene, pixels_per_unit)
            && side <= device.limits().max_texture_dimension_2d as f64;
        if self.image_mode {
            // Painting is a pass over every disk: only for a scene (or a
            // size) not painted yet, not at every frame that shows it.
            let key = (scene.revision(), side as u32);
            if self.painted != Some(key) {
                self.upload_image(device, queue, scene, side as u32);
                self.painted = Some(key);
            }
            self.count = 0;
        } else {
            self.upload_instances(device, queue, scene);
        }
        self.viewport = [ax as f32, ay as f32, w as f32, h as f32];
        // Cut everything at the box edge, so periodic images show only
        // where they belong (and at the viewport's edge).
        self.scissor = view.box_rect(size).and_then(|r| {
            let x0 = (ax as f64 + r.x.floor().max(0.0)) as u32;
            let y0 = (ay as f64 + r.y.floor().max(0.0)) as u32;
            let x1 = ((ax as f64 + (r.x + r.width).ceil()) as u32)
                .min(target[0])
                .min(ax + aw);
            let y1 = ((ay as f64 + (r.y + r.height).ceil()) as u32)
                .min(target[1])
                .min(ay + ah);
            (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
        });
    }

    /// Uploads the instances of `scene`, encoded for the target.
    fn upload_instances(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        if scene.instances.len() > self.capacity {
            self.capacity = scene.instances.len().next_power_of_two();
            self.instances = Self::instance_buffer(device, self.capacity);
        }
        if self.srgb_target {
            let encoded: Vec<Instance> = scene
                .instances
                .iter()
                .map(|i| Instance {
                    color: self.encode(i.color),
                    ..*i
                })
                .collect();
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&encoded));
        } else {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&scene.instances));
        }
        self.count = scene.instances.len() as u32;
    }

    /// The pixels the last [`DiskRenderer::prepare_in`] draws into
    /// (`[x, y, width, height]`, origin top left): the box within its
    /// viewport; `None` if the box is out of view.
    pub fn drawn_rect(&self) -> Option<[u32; 4]> {
        self.scissor
    }

    /// Records the draw into `pass` (whose target has the size given to
    /// [`DiskRenderer::prepare`]).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        let Some([x, y, w, h]) = self.scissor else {
            return; // the box is outside the viewport
        };
        if w == 0 || h == 0 || (self.count == 0 && !self.image_mode) {
            return;
        }
        let [vx, vy, vw, vh] = self.viewport;
        pass.set_viewport(vx, vy, vw, vh, 0.0, 1.0);
        pass.set_scissor_rect(x, y, w, h);
        if let (true, Some(image)) = (self.image_mode, &self.image) {
            pass.set_pipeline(&self.image_pipeline);
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_bind_group(1, &image.bind_group, &[]);
            pass.draw(0..4, 0..1);
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.instances.slice(..));
        pass.draw(0..4, 0..self.count);
    }
}

/// A render pipeline drawing triangle strips with the entry points
/// `vs_main` and `fs_main` of `module` into targets of `format`.
fn strip_pipeline(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            ..Default::default()
        },
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    })
}
