// Draws the resolved scene texture over the whole viewport (e.g. an egui callback rect).
// Prepended with color.wgsl.

@group(0) @binding(0) var source: texture_2d<f32>;
@group(0) @binding(1) var source_sampler: sampler;

// 0: copy; 1: sampled values are linear, the target wants sRGB-encoded values (linear
// target, sRGB source); 2: sampled values are encoded, the target encodes itself (sRGB
// target, linear source holding encoded values).
override MODE: u32 = 0u;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    // One triangle that covers the viewport: (-1,-1), (3,-1), (-1,3).
    let xy = vec2<f32>(f32((vertex << 1u) & 2u), f32(vertex & 2u)) * 2.0 - 1.0;
    var out: VertexOut;
    out.clip = vec4<f32>(xy, 0.0, 1.0);
    out.uv = vec2<f32>(0.5 * xy.x + 0.5, 0.5 - 0.5 * xy.y);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var rgb = textureSample(source, source_sampler, in.uv).rgb;
    if MODE == 1u {
        rgb = linear_to_srgb(rgb);
    } else if MODE == 2u {
        rgb = srgb_to_linear(rgb);
    }
    // The scene is opaque; a stray alpha below 1 would let egui's backdrop show through.
    return vec4<f32>(rgb, 1.0);
}
