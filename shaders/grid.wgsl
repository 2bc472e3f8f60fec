// Ground grid and floor: one quad in the plane z = 0; lines are computed per pixel with
// screen-space derivatives, so they stay anti-aliased and about a pixel wide at any zoom.

struct GridParams {
    // xy: centre; z: half extent; w: minor spacing
    shape: vec4<f32>,
    // x: major spacing
    major: vec4<f32>,
    minor_color: vec4<f32>,
    major_color: vec4<f32>,
    floor_color: vec4<f32>,
};

@group(1) @binding(0) var<uniform> grid: GridParams;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let world = grid.shape.xy + corners[vertex] * grid.shape.z;
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(world, 0.0, 1.0);
    out.world = world;
    return out;
}

// 1 on a line of the lattice with `spacing`, 0 between lines, about `width` pixels wide.
fn lattice(p: vec2<f32>, spacing: f32, width: f32) -> f32 {
    let coord = p / spacing;
    let fw = max(fwidth(coord), vec2<f32>(1e-6));
    let dist = abs(fract(coord - 0.5) - 0.5) / fw;
    let line = 1.0 - clamp(min(dist.x, dist.y) - 0.5 * width + 0.5, 0.0, 1.0);
    // Where cells shrink below a few pixels the lines would alias into a solid sheet.
    let density = clamp(1.5 - max(fw.x, fw.y) * 4.0, 0.0, 1.0);
    return line * density;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let r = length(in.world - grid.shape.xy) / grid.shape.z;
    let fade = 1.0 - smoothstep(0.35, 1.0, r);
    let minor = lattice(in.world, grid.shape.w, 1.0) * grid.minor_color.a;
    let major = lattice(in.world, grid.major.x, 1.4) * grid.major_color.a;

    var rgb = srgb_to_linear(grid.floor_color.rgb);
    var alpha = grid.floor_color.a;
    // Lines are composited over the floor colour ("over" with straight alpha).
    let minor_rgb = srgb_to_linear(grid.minor_color.rgb);
    let major_rgb = srgb_to_linear(grid.major_color.rgb);
    rgb = mix(rgb, minor_rgb, minor / max(minor + alpha * (1.0 - minor), 1e-4));
    alpha = minor + alpha * (1.0 - minor);
    rgb = mix(rgb, major_rgb, major / max(major + alpha * (1.0 - major), 1e-4));
    alpha = major + alpha * (1.0 - major);
    return output(rgb, alpha * fade);
}
