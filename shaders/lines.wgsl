// Instanced line segments expanded to screen-space quads of `globals.viewport.z` pixels
// width: 6 vertices (two triangles) per segment, depth-tested like any other geometry.

struct VertexIn {
    @builtin(vertex_index) vertex: u32,
    @location(0) a: vec3<f32>,
    @location(1) b: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var ca = globals.view_proj * vec4<f32>(in.a, 1.0);
    var cb = globals.view_proj * vec4<f32>(in.b, 1.0);
    var out: VertexOut;
    out.color = vec4<f32>(srgb_to_linear(in.color.rgb), in.color.a);
    if ca.z < 0.0 && cb.z < 0.0 {
        // Entirely in front of the near plane: emit a degenerate, clipped-away vertex.
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        return out;
    }
    // Clip to the near plane (z = 0 in wgpu clip space) before the perspective divide, so a
    // segment passing beside the camera does not flip to the other side of the screen.
    if ca.z < 0.0 {
        ca = mix(ca, cb, ca.z / (ca.z - cb.z));
    }
    if cb.z < 0.0 {
        cb = mix(cb, ca, cb.z / (cb.z - ca.z));
    }

    let screen = globals.viewport.xy;
    let half_width = 0.5 * globals.viewport.z;
    let delta = (cb.xy / cb.w - ca.xy / ca.w) * screen * 0.5;
    let dir = select(vec2<f32>(1.0, 0.0), normalize(delta), length(delta) > 1e-4);
    let side = vec2<f32>(-dir.y, dir.x);

    // Quad corners as (end: 0 = a, 1 = b; side: -1 / +1).
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let corner = corners[in.vertex];
    let at_b = corner.x > 0.5;
    let end = select(ca, cb, at_b);
    // Extending each end by half the width (square caps) closes the gaps at polyline joints.
    let along = select(-1.0, 1.0, at_b);
    let offset_px = side * corner.y * half_width + dir * along * half_width;
    out.clip = vec4<f32>(end.xy + offset_px / screen * 2.0 * end.w, end.z, end.w);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return output(in.color.rgb, in.color.a);
}
