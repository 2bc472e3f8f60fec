//! Rendering tests on whatever adapter wgpu finds (lavapipe or llvmpipe in CI). They are
//! skipped, with a message, only when there is no adapter at all.

use std::sync::{Mutex, OnceLock};

use glam::{Mat4, Vec2, Vec3};
use image::RgbaImage;

use super::target::read_texture;
use super::*;

const BG: Rgba = [0.1, 0.1, 0.1, 1.0];
/// `BG` as stored sRGB bytes.
const BG_BYTES: [u8; 4] = [26, 26, 26, 255];

static GPU: OnceLock<Option<Mutex<Headless>>> = OnceLock::new();

/// Runs `f` on the shared headless device; `None` (after printing why) without an adapter.
fn with_gpu<R>(f: impl FnOnce(&mut Headless) -> R) -> Option<R> {
    let gpu = GPU.get_or_init(|| match Headless::new() {
        Ok(h) => {
            eprintln!("render tests on: {}", h.adapter_summary());
            Some(Mutex::new(h))
        }
        Err(RenderError::NoAdapter(why)) => {
            eprintln!("skipping render test, no graphics adapter: {why}");
            None
        }
        Err(e) => panic!("{e}"),
    });
    let gpu = gpu.as_ref()?;
    // A failed test poisons the lock; the device itself is still fine for the others.
    let mut headless = gpu.lock().unwrap_or_else(|p| p.into_inner());
    Some(f(&mut headless))
}

fn render(frame: &Frame, w: u32, h: u32) -> Option<RgbaImage> {
    with_gpu(|gpu| gpu.render_png(frame, w, h).expect("render"))
}

/// Camera on the +x axis looking at the origin, 3 m away.
fn side_camera() -> OrbitCamera {
    OrbitCamera {
        target: Vec3::ZERO,
        azimuth: 0.0,
        elevation: 0.0,
        distance: 3.0,
        ..Default::default()
    }
}

fn bare_frame(camera: OrbitCamera) -> Frame {
    Frame {
        grid: None,
        background: BG,
        ..Frame::new(camera)
    }
}

fn px(img: &RgbaImage, p: Vec2) -> [u8; 4] {
    img.get_pixel(p.x as u32, p.y as u32).0
}

fn delta(a: [u8; 4], b: [u8; 4]) -> u8 {
    (0..4).map(|k| a[k].abs_diff(b[k])).max().unwrap()
}

fn is_bg(p: [u8; 4]) -> bool {
    delta(p, BG_BYTES) <= 1
}

#[test]
fn red_sphere_covers_centre_and_leaves_background() {
    let mut frame = bare_frame(side_camera());
    frame
        .spheres
        .push(SphereInstance::new(Vec3::ZERO, 0.5, [0.9, 0.1, 0.1, 1.0]));
    let Some(img) = render(&frame, 128, 96) else {
        return;
    };
    let [r, g, b, a] = px(&img, Vec2::new(64.0, 48.0));
    assert!(
        r > 120 && r > 2 * g && r > 2 * b && a == 255,
        "centre {:?}",
        [r, g, b, a]
    );
    for corner in [(0, 0), (127, 0), (0, 95), (127, 95)] {
        let p = img.get_pixel(corner.0, corner.1).0;
        assert!(is_bg(p), "corner {corner:?} = {p:?}");
    }
}

#[test]
fn near_opaque_sphere_occludes_far_one_whatever_the_order() {
    let camera = side_camera();
    let near = SphereInstance::new(Vec3::new(1.0, 0.0, 0.0), 0.3, [0.1, 0.9, 0.1, 1.0]);
    let far = SphereInstance::new(Vec3::new(-1.0, 0.0, 0.0), 0.9, [0.9, 0.1, 0.1, 1.0]);
    let size = Vec2::new(160.0, 120.0);
    // Outside the near sphere's silhouette but inside the far one's.
    let ring = camera.project(Vec3::new(-1.0, 0.0, 0.8), size).unwrap();
    for spheres in [vec![near, far], vec![far, near]] {
        let frame = Frame {
            spheres,
            ..bare_frame(camera)
        };
        let Some(img) = render(&frame, 160, 120) else {
            return;
        };
        let [r, g, _, _] = px(&img, size / 2.0);
        assert!(
            g > 2 * r,
            "centre must show the near green sphere, got r={r} g={g}"
        );
        let [r, g, _, _] = px(&img, ring);
        assert!(
            r > 2 * g,
            "far red sphere must show around it, got r={r} g={g}"
        );
    }
}

#[test]
fn cylinder_covers_its_projected_segment() {
    let camera = side_camera();
    let (p0, p1) = (Vec3::new(0.0, -0.8, -0.3), Vec3::new(0.0, 0.7, 0.4));
    let mut frame = bare_frame(camera);
    frame
        .cylinders
        .push(CylinderInstance::new(p0, p1, 0.05, [0.2, 0.4, 0.9, 1.0]));
    let size = Vec2::new(200.0, 150.0);
    let Some(img) = render(&frame, 200, 150) else {
        return;
    };
    let (s0, s1) = (
        camera.project(p0, size).unwrap(),
        camera.project(p1, size).unwrap(),
    );
    let normal = (s1 - s0).perp().normalize();
    for t in [0.1, 0.3, 0.5, 0.7, 0.9] {
        let on = s0.lerp(s1, t);
        let [r, _, b, _] = px(&img, on);
        assert!(
            b > r + 30,
            "segment at t={t} ({on}) not covered: {:?}",
            px(&img, on)
        );
        for off in [on + normal * 25.0, on - normal * 25.0] {
            assert!(
                is_bg(px(&img, off)),
                "pixel {off} off the cylinder is drawn"
            );
        }
    }
}

#[test]
fn transparent_sphere_blends_over_opaque_cylinder() {
    let camera = side_camera();
    let cylinder = CylinderInstance::new(
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::Y,
        0.15,
        [0.1, 0.2, 0.95, 1.0],
    );
    let ball = SphereInstance::new(Vec3::new(0.8, 0.0, 0.0), 0.3, [0.95, 0.1, 0.1, 0.5]);
    let frame_with = |cylinders: Vec<_>, spheres: Vec<_>| Frame {
        cylinders,
        spheres,
        ..bare_frame(camera)
    };
    let centre = Vec2::new(80.0, 60.0);
    let Some(both) = render(&frame_with(vec![cylinder], vec![ball]), 160, 120) else {
        return;
    };
    let cyl_only = render(&frame_with(vec![cylinder], vec![]), 160, 120).unwrap();
    let ball_only = render(&frame_with(vec![], vec![ball]), 160, 120).unwrap();
    let (p, c, s) = (
        px(&both, centre),
        px(&cyl_only, centre),
        px(&ball_only, centre),
    );
    assert!(
        p[0] > c[0] + 40,
        "the ball must tint the cylinder red: {p:?} vs {c:?}"
    );
    assert!(
        p[2] > s[2] + 40,
        "the cylinder must show through the ball: {p:?} vs {s:?}"
    );
    assert!(
        p[2] + 20 < c[2],
        "the ball must not be invisible: {p:?} vs {c:?}"
    );
}

#[test]
fn translucent_cylinder_blends_over_opaque_sphere() {
    let camera = side_camera();
    let ball = SphereInstance::new(Vec3::ZERO, 0.4, [0.1, 0.2, 0.95, 1.0]);
    // In front of the ball (towards the camera on +x), across the view's centre.
    let ghost = CylinderInstance::new(
        Vec3::new(0.8, -1.0, 0.0),
        Vec3::new(0.8, 1.0, 0.0),
        0.1,
        [0.95, 0.1, 0.1, 0.4],
    );
    let opaque_red = CylinderInstance {
        color: [0.95, 0.1, 0.1, 1.0],
        ..ghost
    };
    let frame_with = |cylinders: Vec<_>| Frame {
        cylinders,
        spheres: vec![ball],
        ..bare_frame(camera)
    };
    let centre = Vec2::new(80.0, 60.0);
    let Some(both) = render(&frame_with(vec![ghost]), 160, 120) else {
        return;
    };
    let ball_only = render(&frame_with(vec![]), 160, 120).unwrap();
    let solid = render(&frame_with(vec![opaque_red]), 160, 120).unwrap();
    let (p, s, c) = (
        px(&both, centre),
        px(&ball_only, centre),
        px(&solid, centre),
    );
    // Red rises from the ball's towards the solid cylinder's, blue falls from the ball's
    // towards the cylinder's: strictly between, on both channels.
    for k in [0, 2] {
        let (lo, hi) = (s[k].min(c[k]), s[k].max(c[k]));
        assert!(
            p[k] > lo + 20 && p[k] + 20 < hi,
            "channel {k}: blend {p:?} must lie between ball {s:?} and cylinder {c:?}"
        );
    }
    // Away from the cylinder the ball is untouched.
    let below = camera
        .project(Vec3::new(0.0, 0.0, -0.3), Vec2::new(160.0, 120.0))
        .unwrap();
    assert!(delta(px(&both, below), px(&ball_only, below)) <= 1);
}

#[test]
fn transparent_spheres_are_sorted_whatever_the_order() {
    let camera = side_camera();
    let near = SphereInstance::new(Vec3::new(0.6, 0.1, 0.0), 0.4, [0.95, 0.2, 0.1, 0.5]);
    let far = SphereInstance::new(Vec3::new(-0.4, -0.1, 0.0), 0.6, [0.1, 0.9, 0.3, 0.5]);
    let render_order = |spheres| {
        render(
            &Frame {
                spheres,
                ..bare_frame(camera)
            },
            160,
            120,
        )
    };
    let Some(a) = render_order(vec![near, far]) else {
        return;
    };
    let b = render_order(vec![far, near]).unwrap();
    let report = diff_images(&a, &b, 1).unwrap();
    assert_eq!(
        report.differing, 0,
        "blending must not depend on list order"
    );
    // Both contribute where they overlap (the near ball does not hide the far one).
    let [r, g, _, _] = px(&a, Vec2::new(80.0, 60.0));
    assert!(
        r > 60 && g > 60,
        "overlap should mix red and green: r={r} g={g}"
    );
}

/// Rows in column `x` that are clearly (more than half-way) line-coloured.
fn covered_rows(img: &RgbaImage, x: u32) -> usize {
    (0..img.height())
        .filter(|&y| img.get_pixel(x, y)[1] > 140)
        .count()
}

#[test]
fn lines_have_the_requested_pixel_width() {
    for width in [2.0, 5.0, 8.0] {
        let mut frame = bare_frame(side_camera());
        frame.line_width_px = width;
        frame.lines.push(LineSegment::new(
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::Y,
            [1.0; 4],
        ));
        let Some(img) = render(&frame, 160, 120) else {
            return;
        };
        for x in [40, 80, 120] {
            let rows = covered_rows(&img, x);
            assert!(
                (rows as f32 - width).abs() <= 1.0,
                "width {width}px drew {rows} rows at x={x}"
            );
        }
        assert!(is_bg(img.get_pixel(80, 20).0));
    }
}

#[test]
fn line_crossing_the_near_plane_stays_on_its_side() {
    // From behind the camera to far in front of it, offset sideways: after near-plane
    // clipping the visible part lies right of the centre only.
    let camera = side_camera();
    let mut frame = bare_frame(camera);
    frame.line_width_px = 3.0;
    let eye = camera.eye();
    frame.lines.push(LineSegment::new(
        eye + Vec3::new(1.0, 0.3, 0.0),
        Vec3::new(-2.0, 0.3, 0.0),
        [1.0; 4],
    ));
    let Some(img) = render(&frame, 160, 120) else {
        return;
    };
    let drawn: Vec<u32> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| !is_bg(p.0))
        .map(|(x, _, _)| x)
        .collect();
    assert!(!drawn.is_empty(), "the visible part must be drawn");
    // +y is to the right of a camera on +x looking at the origin.
    assert!(
        drawn.iter().all(|&x| x > 80),
        "segment flipped across the screen"
    );
}

#[test]
fn readback_handles_unaligned_widths() {
    let mut frame = bare_frame(side_camera());
    frame
        .spheres
        .push(SphereInstance::new(Vec3::ZERO, 0.6, [0.9, 0.1, 0.1, 1.0]));
    let Some(img) = render(&frame, 321, 241) else {
        return;
    };
    assert_eq!(img.dimensions(), (321, 241));
    let [r, g, _, _] = img.get_pixel(160, 120).0;
    assert!(r > 2 * g, "centre pixel not on the sphere");
    assert!(is_bg(img.get_pixel(320, 240).0) && is_bg(img.get_pixel(0, 240).0));
    // A wrong row pitch shears the image; the silhouette must stay symmetric about x = 160.
    let mut rows = 0;
    for y in 0..241 {
        let on: Vec<u32> = (0..321)
            .filter(|&x| !is_bg(img.get_pixel(x, y).0))
            .collect();
        if let (Some(&left), Some(&right)) = (on.first(), on.last()) {
            rows += 1;
            let centre = (left + right) as f32 / 2.0;
            assert!((centre - 160.0).abs() <= 1.0, "row {y}: {left}..{right}");
        }
    }
    assert!(rows > 60, "sphere spans only {rows} rows");
}

#[test]
fn markers_draw_on_top() {
    let mut frame = bare_frame(side_camera());
    frame
        .spheres
        .push(SphereInstance::new(Vec3::ZERO, 0.5, [0.9, 0.1, 0.1, 1.0]));
    frame.markers.push(Marker::new(
        Vec3::new(-0.2, 0.0, 0.0),
        14.0,
        [0.1, 0.9, 0.1, 1.0],
    ));
    let Some(img) = render(&frame, 128, 96) else {
        return;
    };
    let [r, g, _, _] = img.get_pixel(64, 48).0;
    assert!(g > 2 * r, "marker hidden by the sphere: r={r} g={g}");
    let [r, g, _, _] = img.get_pixel(64 + 12, 48).0;
    assert!(r > 2 * g, "marker larger than 14px");
}

#[test]
fn grid_draws_the_floor() {
    let camera = OrbitCamera {
        elevation: 1.2,
        ..side_camera()
    };
    let mut frame = bare_frame(camera);
    frame.grid = Some(Grid::default());
    let Some(img) = render(&frame, 160, 120) else {
        return;
    };
    assert!(
        !is_bg(img.get_pixel(80, 60).0),
        "floor missing under the target"
    );
    // Grid lines are brighter than the floor between them.
    let row: Vec<u8> = (0..160).map(|x| img.get_pixel(x, 70)[1]).collect();
    let floor = *row.iter().min().unwrap();
    let on_lines = row.iter().filter(|&&g| g > floor + 8).count();
    assert!(
        (8..120).contains(&on_lines),
        "no grid lines across a row: {row:?}"
    );
}

#[test]
fn bad_sizes_are_errors() {
    let frame = bare_frame(side_camera());
    let Some(errors) = with_gpu(|gpu| {
        let max = gpu.max_size();
        [(0, 10), (10, 0), (max + 1, 4)].map(|(w, h)| gpu.render_png(&frame, w, h))
    }) else {
        return;
    };
    for result in errors {
        let err = result.expect_err("bad size must be an error");
        assert!(matches!(err, RenderError::InvalidSize { .. }), "{err}");
        assert!(err.to_string().starts_with("invalid image size"), "{err}");
    }
}

#[test]
fn blit_matches_readback_for_srgb_and_linear_targets() {
    with_gpu(|gpu| {
        let frame = sample_scene(300);
        let expected = gpu.render_png(&frame, 96, 64).unwrap();
        let device = gpu.device();
        let queue = gpu.queue();
        let mut renderer =
            SceneRenderer::new(device, SCENE_COLOR_FORMAT, gpu.renderer().sample_count());
        let target = SceneTarget::new(device, &renderer, 96, 64);
        target.render(device, queue, &mut renderer, &frame);
        use wgpu::TextureFormat as F;
        for format in [F::Rgba8Unorm, F::Rgba8UnormSrgb, F::Bgra8Unorm] {
            let blit = BlitPipeline::new(device, renderer.color_format(), format);
            let source = blit.bind_group(device, target.view());
            let out = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("blit test"),
                size: target.texture().size(),
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let view = out.create_view(&Default::default());
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                // Like egui's pass: one sample, no depth.
                let mut pass = encoder
                    .begin_render_pass(&wgpu::RenderPassDescriptor {
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        ..Default::default()
                    })
                    .forget_lifetime();
                blit.paint(&mut pass, &source);
            }
            queue.submit([encoder.finish()]);
            let got = read_texture(device, queue, &out).unwrap();
            let report = diff_images(&expected, &got, 1).unwrap();
            assert_eq!(
                report.differing, 0,
                "{format:?}: max delta {}",
                report.max_channel_delta
            );
        }
    });
}

#[test]
fn linear_color_target_looks_like_srgb_one() {
    with_gpu(|gpu| {
        let mut frame = sample_scene(0);
        frame.spheres.retain(|s| !s.is_transparent());
        let expected = gpu.render_png(&frame, 120, 80).unwrap();
        let device = gpu.device();
        let mut renderer = SceneRenderer::new(
            device,
            wgpu::TextureFormat::Rgba8Unorm,
            gpu.renderer().sample_count(),
        );
        let target = SceneTarget::new(device, &renderer, 120, 80);
        target.render(device, gpu.queue(), &mut renderer, &frame);
        let got = target.readback(device, gpu.queue()).unwrap();
        // Edges differ (MSAA resolves and blends in gamma space there); surfaces must not.
        let report = diff_images(&expected, &got, 6).unwrap();
        assert!(
            report.differing < 120 * 80 / 20,
            "{} pixels differ",
            report.differing
        );
    });
}

#[test]
fn sample_scene_renders() {
    let frame = sample_scene(2000);
    let Some(img) = render(&frame, 960, 600) else {
        return;
    };
    let background = [32u8, 35, 40, 255];
    let drawn = img.pixels().filter(|p| delta(p.0, background) > 4).count();
    assert!(
        drawn > img.len() / 4 / 5,
        "scene nearly empty: {drawn} pixels drawn"
    );
    // Set ARMVIZ_SAMPLE_PNG=path to look at it.
    if let Some(path) = std::env::var_os("ARMVIZ_SAMPLE_PNG") {
        img.save(&path).expect("write sample PNG");
        eprintln!("wrote {}", path.display());
    }
}

/// Small deterministic PRNG so the scene is the same every run.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A mock arm among four translucent obstacle balls, with an RRT-like tree of `tree_nodes`
/// nodes, a path, start/goal markers, grid and axes.
fn sample_scene(tree_nodes: usize) -> Frame {
    let mut frame = Frame::new(OrbitCamera {
        target: Vec3::new(0.1, 0.0, 0.35),
        azimuth: 0.65,
        elevation: 0.38,
        distance: 2.3,
        ..Default::default()
    });
    let joints = [
        Vec3::new(0.0, 0.0, 0.12),
        Vec3::new(0.0, 0.0, 0.45),
        Vec3::new(0.28, 0.12, 0.72),
        Vec3::new(0.55, 0.22, 0.58),
    ];
    frame.cylinders.push(CylinderInstance::new(
        Vec3::ZERO,
        joints[0],
        0.13,
        palette::JOINT,
    ));
    for w in joints.windows(2) {
        frame
            .cylinders
            .push(CylinderInstance::new(w[0], w[1], 0.05, palette::LINK));
    }
    for &j in &joints[1..] {
        frame
            .spheres
            .push(SphereInstance::new(j, 0.07, palette::JOINT));
    }
    let tool = joints[3] + Vec3::new(0.08, 0.03, -0.1);
    frame.cylinders.push(CylinderInstance::new(
        joints[3],
        tool,
        0.025,
        palette::ACCENT,
    ));
    frame.axes.push(AxesInstance {
        pose: Mat4::IDENTITY,
        length: 0.3,
    });
    frame.axes.push(AxesInstance {
        pose: Mat4::from_translation(tool) * Mat4::from_rotation_y(0.6),
        length: 0.12,
    });
    for (c, r) in [
        (Vec3::new(0.45, -0.35, 0.35), 0.18),
        (Vec3::new(-0.3, 0.4, 0.5), 0.22),
        (Vec3::new(0.2, 0.5, 0.2), 0.15),
        (Vec3::new(-0.4, -0.3, 0.75), 0.2),
    ] {
        frame
            .spheres
            .push(SphereInstance::new(c, r, palette::OBSTACLE));
    }

    // RRT-like growth: each new node hangs off the nearest existing one.
    let mut rng = XorShift(0x9E37_79B9_7F4A_7C15);
    let mut positions = vec![tool];
    let mut parents = vec![None];
    for _ in 1..tree_nodes {
        let sample = Vec3::new(
            rng.next() * 1.6 - 0.8,
            rng.next() * 1.6 - 0.8,
            rng.next() * 0.9 + 0.05,
        );
        let (nearest, _) = positions
            .iter()
            .map(|p| p.distance_squared(sample))
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let from = positions[nearest];
        positions.push(from + (sample - from).clamp_length_max(0.06));
        parents.push(Some(nearest));
    }
    let iterations: Vec<u32> = (0..positions.len() as u32).collect();
    frame.push_tree(&positions, &parents, &iterations, None);

    let goal = Vec3::new(-0.45, 0.1, 0.3);
    let path = [
        tool,
        Vec3::new(0.3, 0.15, 0.85),
        Vec3::new(-0.1, 0.1, 0.7),
        goal,
    ];
    // The planned path as a tube, so it stands out from the hairline tree.
    for w in path.windows(2) {
        frame
            .cylinders
            .push(CylinderInstance::new(w[0], w[1], 0.008, palette::PATH));
    }
    for &p in &path[1..path.len() - 1] {
        frame
            .spheres
            .push(SphereInstance::new(p, 0.008, palette::PATH));
    }
    frame.markers.push(Marker::new(tool, 11.0, palette::START));
    frame.markers.push(Marker::new(goal, 11.0, palette::GOAL));
    frame
}
