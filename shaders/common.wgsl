// Shared prelude of every scene shader (after color.wgsl): globals, output encoding, lighting.

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: camera position
    eye: vec4<f32>,
    // xyz: unit direction towards the key light
    light_dir: vec4<f32>,
    // x, y: viewport size in pixels; z: line width in pixels
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// Set when the colour target is not an sRGB format: the shader then encodes itself so the
// stored bytes are the same as with an sRGB target.
override ENCODE_SRGB: bool = false;

// Final colour for the target from linear light.
fn output(c: vec3<f32>, alpha: f32) -> vec4<f32> {
    let clamped = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    if ENCODE_SRGB {
        return vec4<f32>(linear_to_srgb(clamped), alpha);
    }
    return vec4<f32>(clamped, alpha);
}

// Lambert key light + hemisphere ambient + a soft fill from behind + rim, plus a faint
// specular: reads shape well on both matte links and glossy obstacle balls.
// `base` is linear albedo, `n` and `v` unit normal and unit direction to the eye.
fn shade(base: vec3<f32>, n: vec3<f32>, v: vec3<f32>, gloss: f32) -> vec3<f32> {
    let l = globals.light_dir.xyz;
    let key = max(dot(n, l), 0.0) * 0.95;
    let sky = vec3<f32>(0.36, 0.39, 0.44);
    let ground = vec3<f32>(0.12, 0.12, 0.13);
    let ambient = mix(ground, sky, n.z * 0.5 + 0.5);
    let fill_dir = normalize(vec3<f32>(-l.x, -l.y, 0.25));
    let fill = max(dot(n, fill_dir), 0.0) * 0.18;
    let ndv = max(dot(n, v), 0.0);
    let rim = pow(1.0 - ndv, 3.0) * 0.22;
    let h = normalize(l + v);
    let spec = pow(max(dot(n, h), 0.0), mix(24.0, 80.0, gloss)) * mix(0.12, 0.45, gloss);
    return base * (ambient + key + fill) + vec3<f32>(rim + spec * key);
}
