// Instanced spheres: a unit icosphere scaled and moved per instance. `fs_opaque` for solid
// spheres, `fs_transparent` for obstacle balls (drawn sorted, back to front, no depth write).

struct VertexIn {
    // On the unit sphere the position is also the normal.
    @location(0) position: vec3<f32>,
    @location(1) center: vec3<f32>,
    @location(2) radius: f32,
    @location(3) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let world = in.center + in.position * in.radius;
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = in.position;
    out.color = vec4<f32>(srgb_to_linear(in.color.rgb), in.color.a);
    return out;
}

@fragment
fn fs_opaque(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(globals.eye.xyz - in.world);
    return output(shade(in.color.rgb, n, v, 0.5), 1.0);
}

@fragment
fn fs_transparent(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(globals.eye.xyz - in.world);
    // Fresnel-like: the silhouette is more opaque than the middle, as with a glass shell
    // seen edge-on, so the ball's outline reads even at low alpha.
    let edge = pow(1.0 - max(dot(n, v), 0.0), 2.0);
    let alpha = clamp(in.color.a + (1.0 - in.color.a) * edge * 0.55, 0.0, 1.0);
    return output(shade(in.color.rgb, n, v, 1.0), alpha);
}
