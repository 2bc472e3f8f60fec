// Instanced cylinders: a unit cylinder (radius 1, z from 0 to 1, with caps) stretched
// between two world points per instance. `fs_main` for solid links, `fs_transparent` for
// translucent ones (drawn sorted, back to front, no depth write).

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) p0: vec3<f32>,
    @location(3) radius: f32,
    @location(4) p1: vec3<f32>,
    @location(5) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    let axis = in.p1 - in.p0;
    let len = length(axis);
    let w = select(vec3<f32>(0.0, 0.0, 1.0), axis / len, len > 1e-7);
    // Branchless orthonormal basis around w (Duff et al. 2017): no seam or flip as the
    // axis rotates, unlike cross products with a fixed helper vector.
    let s = select(-1.0, 1.0, w.z >= 0.0);
    let a = -1.0 / (s + w.z);
    let b = w.x * w.y * a;
    let u = vec3<f32>(1.0 + s * w.x * w.x * a, s * b, -s * w.x);
    let v = vec3<f32>(b, s + w.y * w.y * a, -w.y);

    let world = in.p0 + (u * in.position.x + v * in.position.y) * in.radius + axis * in.position.z;
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = u * in.normal.x + v * in.normal.y + w * in.normal.z;
    out.color = vec4<f32>(srgb_to_linear(in.color.rgb), in.color.a);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(globals.eye.xyz - in.world);
    return output(shade(in.color.rgb, n, v, 0.3), 1.0);
}

@fragment
fn fs_transparent(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(globals.eye.xyz - in.world);
    return output(shade(in.color.rgb, n, v, 0.3), in.color.a);
}
