// The box [0, 1]^2 as one textured square: the density image of disks
// smaller than a pixel (src/render/density.rs). Same view uniform as
// disks.wgsl (view.wgsl, prepended); the image's row 0 is the top of the box (y = 1).

@group(1) @binding(0) var image: texture_2d<f32>;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    // Triangle strip over the box's four corners.
    let corner = vec2<f32>(f32(vertex & 1u), f32((vertex >> 1u) & 1u));
    var out: VertexOut;
    out.position = vec4<f32>(corner * view.scale + view.offset, 0.0, 1.0);
    return out;
}

// Each pixel reads one texel, counted in whole pixels from the box's
// corner: the image is painted at the box's size in pixels, so it maps onto
// the screen one to one. (Sampling at texture coordinates across the square
// put pixel centres on texel edges wherever the box's corner fell near half
// a pixel, and rounding then took the texel left or right of them at
// random: bands of doubled and dropped columns on the screen.)
@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(image));
    let texel = clamp(
        vec2<i32>(floor(in.position.xy - view.image_origin)),
        vec2<i32>(0),
        size - vec2<i32>(1),
    );
    return textureLoad(image, texel, 0);
}
