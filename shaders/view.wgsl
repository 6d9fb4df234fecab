// The view uniform of both shaders (prepended to disks.wgsl and
// density.wgsl by src/render/gpu.rs): box units to clip space, and how many
// pixels one box unit spans.

struct View {
    // clip = box * scale + offset
    scale: vec2<f32>,
    offset: vec2<f32>,
    // pixels per box unit (for the 1-pixel anti-aliasing ramp)
    pixels_per_unit: f32,
    _pad0: f32,
    // the box's top left corner in the target's pixels, whole pixels
    // (density.wgsl reads its image texel by texel from there)
    image_origin: vec2<f32>,
};

@group(0) @binding(0) var<uniform> view: View;

