//! CPU-side description of one frame: plain data the application fills and the renderer
//! draws. World units are metres, Z is up, the table plane is z = 0.
//!
//! Colours ([`Rgba`]) are sRGB-encoded with straight alpha, like CSS or egui colours; the
//! renderer lights in linear space. The instance types that go to the GPU unchanged are
//! `#[repr(C)]` + [`Pod`], so uploading a `Vec` of them is a single copy.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec2, Vec3};

use super::camera::OrbitCamera;

/// sRGB-encoded red, green, blue and straight alpha, each 0..=1.
pub type Rgba = [f32; 4];

/// A solid cylinder with flat caps from `p0` to `p1`; `color[3] < 1` makes it translucent
/// (drawn after opaque geometry, sorted back to front by midpoint, depth-tested without
/// writing depth), e.g. for ghost arms. A highlighted link is just another colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct CylinderInstance {
    pub p0: Vec3,
    pub radius: f32,
    pub p1: Vec3,
    pub color: Rgba,
}

impl CylinderInstance {
    pub fn new(p0: Vec3, p1: Vec3, radius: f32, color: Rgba) -> Self {
        Self {
            p0,
            radius,
            p1,
            color,
        }
    }

    pub fn is_transparent(&self) -> bool {
        self.color[3] < 1.0
    }
}

/// A sphere; `color[3] < 1` makes it transparent (drawn after opaque geometry, sorted).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SphereInstance {
    pub center: Vec3,
    pub radius: f32,
    pub color: Rgba,
}

impl SphereInstance {
    pub fn new(center: Vec3, radius: f32, color: Rgba) -> Self {
        Self {
            center,
            radius,
            color,
        }
    }

    pub fn is_transparent(&self) -> bool {
        self.color[3] < 1.0
    }
}

/// A line segment drawn [`Frame::line_width_px`] pixels wide, depth-tested.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LineSegment {
    pub a: Vec3,
    pub b: Vec3,
    pub color: Rgba,
}

impl LineSegment {
    pub fn new(a: Vec3, b: Vec3, color: Rgba) -> Self {
        Self { a, b, color }
    }
}

/// A coordinate frame: `pose`'s x, y and z axes drawn as red, green and blue rods of `length`
/// metres from its origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxesInstance {
    pub pose: Mat4,
    pub length: f32,
}

/// A screen-space disc of `size_px` diameter with a light outline, drawn on top of everything
/// so start/goal points stay visible inside obstacles.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Marker {
    pub position: Vec3,
    pub size_px: f32,
    pub color: Rgba,
}

impl Marker {
    pub fn new(position: Vec3, size_px: f32, color: Rgba) -> Self {
        Self {
            position,
            size_px,
            color,
        }
    }
}

/// Ground grid and floor in the plane z = 0, fading out towards `half_extent`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Centre of the grid in the xy plane.
    pub center: Vec2,
    /// Half the side of the square grid, metres.
    pub half_extent: f32,
    /// Distance between minor lines, metres.
    pub spacing: f32,
    /// Every how many minor lines a major line is drawn.
    pub major_every: u32,
    pub minor_color: Rgba,
    pub major_color: Rgba,
    /// Floor tint under the grid; its alpha sets how much it covers the background.
    pub floor_color: Rgba,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            center: Vec2::ZERO,
            half_extent: 2.5,
            spacing: 0.1,
            major_every: 5,
            minor_color: palette::GRID_MINOR,
            major_color: palette::GRID_MAJOR,
            floor_color: palette::FLOOR,
        }
    }
}

/// Everything drawn in one frame.
#[derive(Clone, Debug)]
pub struct Frame {
    pub camera: OrbitCamera,
    pub cylinders: Vec<CylinderInstance>,
    pub spheres: Vec<SphereInstance>,
    pub lines: Vec<LineSegment>,
    /// Width of every line segment, pixels.
    pub line_width_px: f32,
    pub axes: Vec<AxesInstance>,
    pub markers: Vec<Marker>,
    pub grid: Option<Grid>,
    pub background: Rgba,
}

impl Frame {
    /// An empty frame with the default grid and background.
    pub fn new(camera: OrbitCamera) -> Self {
        Self {
            camera,
            cylinders: Vec::new(),
            spheres: Vec::new(),
            lines: Vec::new(),
            line_width_px: 1.5,
            axes: Vec::new(),
            markers: Vec::new(),
            grid: Some(Grid::default()),
            background: palette::BACKGROUND,
        }
    }

    /// Appends a polyline (e.g. an end-effector trail or a path) as connected segments.
    pub fn push_polyline(&mut self, points: &[Vec3], color: Rgba) {
        self.lines.extend(
            points
                .windows(2)
                .map(|w| LineSegment::new(w[0], w[1], color)),
        );
    }

    /// Appends the edges of a tree, coloured by iteration; see [`tree_segments`].
    pub fn push_tree(
        &mut self,
        positions: &[Vec3],
        parents: &[Option<usize>],
        iterations: &[u32],
        fade_at: Option<u32>,
    ) {
        extend_tree_segments(&mut self.lines, positions, parents, iterations, fade_at);
    }
}

/// The opacity of an edge `age` iterations old when the newest is `span` old: the square of
/// what is left of the span, so most of the tree is faint and the last growth stands out,
/// never quite invisible.
pub fn faded_alpha(age: u32, span: u32) -> f32 {
    const FAINTEST: f32 = 0.12;
    if span == 0 {
        return 1.0;
    }
    let left = 1.0 - (age.min(span) as f32 / span as f32);
    FAINTEST + (1.0 - FAINTEST) * left * left
}

/// One segment per non-root node, from its parent to it, coloured by the node's iteration
/// through [`tree_colour`] (earliest violet, latest yellow) so growth reads at a glance;
/// with `fade_at` (the current iteration) older edges are also more transparent
/// ([`faded_alpha`]).
///
/// `positions`, `parents` and `iterations` are indexed by node; roots have parent `None`.
/// Panics if the slices differ in length or a parent index is out of range.
pub fn tree_segments(
    positions: &[Vec3],
    parents: &[Option<usize>],
    iterations: &[u32],
    fade_at: Option<u32>,
) -> Vec<LineSegment> {
    let mut out = Vec::new();
    extend_tree_segments(&mut out, positions, parents, iterations, fade_at);
    out
}

fn extend_tree_segments(
    out: &mut Vec<LineSegment>,
    positions: &[Vec3],
    parents: &[Option<usize>],
    iterations: &[u32],
    fade_at: Option<u32>,
) {
    assert_eq!(positions.len(), parents.len(), "one parent per node");
    assert_eq!(positions.len(), iterations.len(), "one iteration per node");
    let (lo, hi) = iterations
        .iter()
        .fold((u32::MAX, 0), |(lo, hi), &i| (lo.min(i), hi.max(i)));
    // 256 steps are indistinguishable on screen and keep the per-edge work to a lookup.
    let lut: [Rgba; 256] = std::array::from_fn(|i| tree_colour(i as f32 / 255.0));
    let scale = if hi > lo {
        255.0 / (hi - lo) as f32
    } else {
        0.0
    };
    out.reserve(positions.len());
    for ((&b, parent), &iteration) in positions.iter().zip(parents).zip(iterations) {
        if let Some(p) = *parent {
            let step = ((iteration - lo) as f32 * scale + 0.5) as usize;
            let mut color = lut[step.min(255)];
            if let Some(now) = fade_at {
                let span = now.saturating_sub(lo.min(now));
                color[3] = faded_alpha(now.saturating_sub(iteration), span);
            }
            out.push(LineSegment::new(positions[p], b, color));
        }
    }
}

/// The colour of a tree edge `age` of the way from the search's first iteration (0) to its
/// last (1), wherever a tree is drawn: [`colormap`] without its darkest end, which vanishes
/// against the dark background.
pub fn tree_colour(age: f32) -> Rgba {
    colormap(0.15 + 0.85 * age.clamp(0.0, 1.0))
}

/// Viridis (perceptually uniform, luminance increasing with `t`) as an sRGB colour;
/// `t` is clamped to 0..=1. Polynomial fit by Matt Zucker (CC0).
pub fn colormap(t: f32) -> Rgba {
    const C: [[f32; 3]; 7] = [
        [0.277_727_33, 0.005_407_344_5, 0.334_099_8],
        [0.105_093_04, 1.404_613_5, 1.384_590_1],
        [-0.330_861_83, 0.214_847_56, 0.095_095_16],
        [-4.634_230_5, -5.799_101, -19.332_441],
        [6.228_27, 14.179_933, 56.690_55],
        [4.776_385, -13.745_145, -65.353_03],
        [-5.435_456, 4.645_852_6, 26.312_435],
    ];
    let t = t.clamp(0.0, 1.0);
    let mut rgb = C[6];
    for c in C[..6].iter().rev() {
        for k in 0..3 {
            rgb[k] = c[k] + t * rgb[k];
        }
    }
    [
        rgb[0].clamp(0.0, 1.0),
        rgb[1].clamp(0.0, 1.0),
        rgb[2].clamp(0.0, 1.0),
        1.0,
    ]
}

/// sRGB transfer function, decoding one channel to linear light.
pub(crate) fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A neutral palette for a dark-graphite scene; colours are sRGB.
pub mod palette {
    use super::Rgba;

    pub const BACKGROUND: Rgba = [0.125, 0.137, 0.157, 1.0];
    pub const FLOOR: Rgba = [0.20, 0.215, 0.24, 0.85];
    pub const GRID_MINOR: Rgba = [0.34, 0.36, 0.40, 0.4];
    pub const GRID_MAJOR: Rgba = [0.46, 0.49, 0.54, 0.75];
    /// Robot links: light brushed aluminium.
    pub const LINK: Rgba = [0.80, 0.82, 0.85, 1.0];
    /// Joints and base: dark anodised grey.
    pub const JOINT: Rgba = [0.30, 0.32, 0.36, 1.0];
    /// Highlight / selection accent.
    pub const ACCENT: Rgba = [1.0, 0.58, 0.20, 1.0];
    pub const COLLISION: Rgba = [0.92, 0.26, 0.24, 1.0];
    /// Obstacles: translucent steel blue.
    pub const OBSTACLE: Rgba = [0.35, 0.62, 0.92, 0.35];
    pub const PATH: Rgba = [1.0, 0.84, 0.32, 1.0];
    pub const START: Rgba = [0.30, 0.82, 0.50, 1.0];
    pub const GOAL: Rgba = [0.95, 0.35, 0.55, 1.0];
    pub const AXIS_X: Rgba = [0.90, 0.28, 0.26, 1.0];
    pub const AXIS_Y: Rgba = [0.38, 0.80, 0.32, 1.0];
    pub const AXIS_Z: Rgba = [0.28, 0.50, 0.96, 1.0];
}

#[cfg(test)]
mod tests {
    use super::*;

    fn luminance(c: Rgba) -> f32 {
        let [r, g, b, _] = c.map(srgb_to_linear);
        0.2126 * r + 0.7152 * g + 0.0722 * b
    }

    #[test]
    fn instance_layouts_are_tightly_packed() {
        // The WGSL vertex attributes assume these strides.
        assert_eq!(size_of::<CylinderInstance>(), 44);
        assert_eq!(size_of::<SphereInstance>(), 32);
        assert_eq!(size_of::<LineSegment>(), 40);
        assert_eq!(size_of::<Marker>(), 32);
    }

    #[test]
    fn tree_segments_follow_parents_and_iterations() {
        // Two roots (0 and 3) and a few children in shuffled iteration order.
        let positions: Vec<Vec3> = (0..7)
            .map(|i| Vec3::new(i as f32, 0.5 * i as f32, 1.0))
            .collect();
        let parents = [None, Some(0), Some(1), None, Some(3), Some(0), Some(4)];
        let iterations = [0, 5, 9, 0, 2, 7, 12];
        let segs = tree_segments(&positions, &parents, &iterations, None);
        assert_eq!(segs.len(), 7 - 2, "one segment per non-root node");
        assert!(
            segs.iter().all(|s| s.color[3] == 1.0),
            "opaque unless faded"
        );
        // Faded at iteration 12: the newest edge opaque, older ones ever fainter.
        let faded = tree_segments(&positions, &parents, &iterations, Some(12));
        let alpha_of = |it: u32| {
            let k = (0..7)
                .filter(|&i| parents[i].is_some())
                .position(|i| iterations[i] == it);
            faded[k.expect("an edge")].color[3]
        };
        assert_eq!(alpha_of(12), 1.0);
        assert!(alpha_of(9) < 1.0 && alpha_of(7) < alpha_of(9) && alpha_of(2) < alpha_of(5));
        assert!(alpha_of(2) >= 0.12, "never invisible");
        for (a, b) in segs.iter().zip(&faded) {
            assert_eq!((a.a, a.b, &a.color[..3]), (b.a, b.b, &b.color[..3]));
        }

        let children: Vec<usize> = (0..7).filter(|&i| parents[i].is_some()).collect();
        for (seg, &child) in segs.iter().zip(&children) {
            assert_eq!(seg.a, positions[parents[child].unwrap()]);
            assert_eq!(seg.b, positions[child]);
        }

        let mut by_iteration: Vec<(u32, f32)> = segs
            .iter()
            .zip(&children)
            .map(|(s, &c)| (iterations[c], luminance(s.color)))
            .collect();
        by_iteration.sort_by_key(|&(it, _)| it);
        for w in by_iteration.windows(2) {
            assert!(
                w[1].1 > w[0].1,
                "later iterations must be brighter: {by_iteration:?}"
            );
        }
    }

    #[test]
    fn colormap_luminance_is_monotone() {
        let lum: Vec<f32> = (0..=100)
            .map(|i| luminance(colormap(i as f32 / 100.0)))
            .collect();
        assert!(lum.windows(2).all(|w| w[1] > w[0]), "{lum:?}");
    }

    #[test]
    fn polyline_connects_consecutive_points() {
        let mut frame = Frame::new(OrbitCamera::default());
        let pts = [Vec3::ZERO, Vec3::X, Vec3::Y];
        frame.push_polyline(&pts, palette::PATH);
        assert_eq!(frame.lines.len(), 2);
        assert_eq!((frame.lines[1].a, frame.lines[1].b), (Vec3::X, Vec3::Y));
    }
}
