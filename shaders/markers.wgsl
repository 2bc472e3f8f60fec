// Screen-space discs with a light outline, drawn over everything (no depth test).

struct VertexIn {
    @builtin(vertex_index) vertex: u32,
    @location(0) position: vec3<f32>,
    @location(1) size_px: f32,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    // Offset from the disc centre in pixels.
    @location(0) offset: vec2<f32>,
    @location(1) radius: f32,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let radius = 0.5 * in.size_px;
    // One pixel of margin leaves room for the anti-aliased edge.
    let offset = corners[in.vertex] * (radius + 1.0);
    let clip = globals.view_proj * vec4<f32>(in.position, 1.0);
    var out: VertexOut;
    out.clip = vec4<f32>(clip.xy + offset / globals.viewport.xy * 2.0 * clip.w, clip.z, clip.w);
    if clip.z < 0.0 {
        // Behind the near plane: clipped away.
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    }
    out.offset = offset;
    out.radius = radius;
    out.color = vec4<f32>(srgb_to_linear(in.color.rgb), in.color.a);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let d = length(in.offset);
    let coverage = clamp(in.radius - d + 0.5, 0.0, 1.0);
    if coverage <= 0.0 {
        discard;
    }
    let outline = min(1.5, 0.25 * in.radius);
    let ring = smoothstep(in.radius - outline - 0.75, in.radius - outline + 0.75, d);
    let rgb = mix(in.color.rgb, vec3<f32>(0.95), ring);
    return output(rgb, in.color.a * coverage);
}
