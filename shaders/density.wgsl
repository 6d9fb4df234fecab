// The box [0, 1]^2 as one textured square: the density image of disks
// smaller than a pixel (src/render/density.rs). Same view uniform as
// disks.wgsl (view.wgsl, prepended); the image's row 0 is the top of the box (y = 1).

@group(1) @binding(0) var image: texture_2d<f32>;
@group(1) @binding(1) var nearest: sampler;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    // Triangle strip over the box's four corners.
    let corner = vec2<f32>(f32(vertex & 1u), f32((vertex >> 1u) & 1u));
    var out: VertexOut;
    out.position = vec4<f32>(corner * view.scale + view.offset, 0.0, 1.0);
    out.uv = vec2<f32>(corner.x, 1.0 - corner.y);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return textureSample(image, nearest, in.uv);
}
