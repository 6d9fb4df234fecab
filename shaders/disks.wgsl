// Instanced disks: every instance is a quad around one disk (or, with
// kind = 1, the filled square of the box itself); the fragment shader cuts
// an anti-aliased circle out of the quad.
//
// Coordinates: box units, the box is [0, 1]^2; the view uniform
// (view.wgsl, prepended) maps them to clip space.

struct Instance {
    @location(0) center: vec2<f32>,
    @location(1) radius: f32,
    @location(2) kind: f32,
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    // position inside the quad, in units of the radius: [-1, 1]^2 plus margin
    @location(0) local: vec2<f32>,
    @location(1) radius_px: f32,
    @location(2) kind: f32,
    @location(3) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, inst: Instance) -> VertexOut {
    // Triangle strip over the four corners.
    let corner = vec2<f32>(f32(vertex & 1u), f32((vertex >> 1u) & 1u)) * 2.0 - 1.0;
    let radius_px = inst.radius * view.pixels_per_unit;
    // Grow disks' quads by one pixel so the anti-aliased rim is not cut off.
    var grow = 1.0;
    if (inst.kind < 0.5) {
        grow = 1.0 + 1.0 / max(radius_px, 0.5);
    }
    let local = corner * grow;
    let world = inst.center + local * inst.radius;
    var out: VertexOut;
    out.position = vec4<f32>(world * view.scale + view.offset, 0.0, 1.0);
    out.local = local;
    out.radius_px = radius_px;
    out.kind = inst.kind;
    out.color = inst.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    if (in.kind > 0.5) {
        return in.color;
    }
    // Signed distance to the rim in pixels: positive inside.
    let inside_px = (1.0 - length(in.local)) * in.radius_px;
    let coverage = clamp(inside_px + 0.5, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    return vec4<f32>(in.color.rgb, in.color.a * coverage);
}
