//! Headless snapshots of the scene picture, compared with reference PNGs, and proof that the
//! comparison fails when an obstacle moves, a link is missing or a joint turns.
//!
//! Tolerance: a pixel differs when a channel differs by more than `CHANNEL_THRESHOLD`; a
//! snapshot matches when at most `MAX_DIFFERING` of its pixels differ (0.3 %: edge pixels of
//! MSAA may round differently across Mesa versions). `ARMVIZ_UPDATE_SNAPSHOTS=1` rewrites the
//! references; a failure writes `<name>.new.png` and `<name>.diff.png` beside them.

mod common;

use std::path::PathBuf;

use armviz::render::{Frame, Headless, diff_images};
use armviz::scene::{Scene, builtin_scene};
use armviz::view::{SceneView, TreeDisplay, TreeGeometry, TreeStep, build_frame, default_camera};
use common::binary;
use image::RgbaImage;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;
const CHANNEL_THRESHOLD: u8 = 24;
const MAX_DIFFERING: u64 = (WIDTH * HEIGHT) as u64 * 3 / 1000;

fn render(frame: &Frame) -> RgbaImage {
    let mut headless = Headless::new().expect("a graphics adapter (CI installs Mesa's lavapipe)");
    headless.render_png(frame, WIDTH, HEIGHT).expect("renders")
}

fn frame_of(scene: &Scene, q: &[f64]) -> Frame {
    let world = scene.collision_world();
    build_frame(&SceneView {
        scene,
        world: &world,
        q,
        camera: default_camera(),
        tree: None,
        tree_display: TreeDisplay::default(),
        path: None,
        trail: None,
        selected_obstacle: None,
    })
}

fn reference_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(format!("{name}.png"))
}

/// Differing pixels between `image` and the reference `name`.
fn differing_pixels(image: &RgbaImage, name: &str) -> u64 {
    let path = reference_path(name);
    let reference = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run with ARMVIZ_UPDATE_SNAPSHOTS=1 to create it)",
                path.display()
            )
        })
        .to_rgba8();
    diff_images(&reference, image, CHANNEL_THRESHOLD)
        .expect("same size")
        .differing
}

fn assert_snapshot(image: &RgbaImage, name: &str) {
    let path = reference_path(name);
    if std::env::var_os("ARMVIZ_UPDATE_SNAPSHOTS").is_some() {
        image.save(&path).expect("writes the reference");
        return;
    }
    let reference = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run with ARMVIZ_UPDATE_SNAPSHOTS=1 to create it)",
                path.display()
            )
        })
        .to_rgba8();
    let report = diff_images(&reference, image, CHANNEL_THRESHOLD).expect("same size");
    if report.differing > MAX_DIFFERING {
        image
            .save(path.with_extension("new.png"))
            .expect("writes the new image");
        report
            .image
            .save(path.with_extension("diff.png"))
            .expect("writes the diff");
        panic!(
            "{name}: {} pixels differ (> {MAX_DIFFERING}); see {name}.diff.png",
            report.differing
        );
    }
}

#[test]
fn the_seed_scene_matches_its_snapshot() {
    let scene = builtin_scene("seed").unwrap();
    assert_snapshot(&render(&frame_of(&scene, &scene.start)), "seed_start");
}

#[test]
fn the_planned_seed_scene_with_tree_path_and_trail_matches_its_snapshot() {
    let scene = builtin_scene("seed").unwrap();
    let planned = scene.plan().expect("solves");
    let world = scene.collision_world();
    let geometry = TreeGeometry::new(&scene.robot, &planned.search.log);
    let frame = build_frame(&SceneView {
        scene: &scene,
        world: &world,
        q: &planned.goal,
        camera: default_camera(),
        tree: Some(TreeStep {
            log: &planned.search.log,
            geometry: &geometry,
            iteration: 250,
            mark: true,
        }),
        tree_display: TreeDisplay::default(),
        path: Some(&planned.smoothed.waypoints),
        trail: None,
        selected_obstacle: None,
    });
    assert_snapshot(&render(&frame), "seed_tree_step_250");
}

#[test]
fn the_comparison_fails_when_an_obstacle_moves_a_link_is_missing_or_a_joint_turns() {
    if std::env::var_os("ARMVIZ_UPDATE_SNAPSHOTS").is_some() {
        return;
    }
    let scene = builtin_scene("seed").unwrap();
    let same = differing_pixels(&render(&frame_of(&scene, &scene.start)), "seed_start");
    assert!(same <= MAX_DIFFERING);

    let mut moved = scene.clone();
    moved.obstacles[0].center[2] += 0.05;
    let d = differing_pixels(&render(&frame_of(&moved, &moved.start)), "seed_start");
    assert!(
        d > MAX_DIFFERING,
        "moving obstacle 0 by 5 cm changed only {d} pixels"
    );

    let mut missing = scene.clone();
    missing.robot.cylinders.remove(4);
    let d = differing_pixels(&render(&frame_of(&missing, &missing.start)), "seed_start");
    assert!(
        d > MAX_DIFFERING,
        "removing the forearm changed only {d} pixels"
    );

    let mut turned = scene.start.clone();
    turned[1] += 0.1;
    let d = differing_pixels(&render(&frame_of(&scene, &turned)), "seed_start");
    assert!(
        d > MAX_DIFFERING,
        "turning joint 2 by 0.1 rad changed only {d} pixels"
    );
}

#[test]
fn the_frame_places_every_cylinder_on_its_fk_frame() {
    let scene = builtin_scene("seed").unwrap();
    let q = [0.3, -0.5, 0.4, 0.2, 0.6, -0.1];
    let frame = frame_of(&scene, &q);
    let robot = &scene.robot;
    // The robot's cylinders, the base column among them: the model is what is drawn.
    assert_eq!(frame.cylinders.len(), robot.cylinders.len());
    assert_eq!(frame.spheres.len(), scene.obstacles.len());
    let frames = robot.fk(&q);
    for (c, instance) in robot.cylinders.iter().zip(&frame.cylinders) {
        let pose = *robot.frame_pose(&frames, c.frame);
        let axis = pose.rotation.matrix().column(c.axis.index()).into_owned();
        let p0 = pose.translation.vector + axis * c.from;
        let p1 = pose.translation.vector + axis * c.to;
        for (got, want) in [(instance.p0, p0), (instance.p1, p1)] {
            let want = glam::Vec3::new(want.x as f32, want.y as f32, want.z as f32);
            assert!((got - want).length() < 1e-5, "{got} vs {want}");
        }
        assert!((instance.radius - c.radius as f32).abs() < 1e-7);
    }
    for (ball, sphere) in scene.obstacles.iter().zip(&frame.spheres) {
        assert_eq!(sphere.radius, ball.radius as f32);
        assert_eq!(sphere.center.x, ball.center[0] as f32);
    }
}

#[test]
fn the_tree_frame_has_one_segment_per_non_root_node() {
    let scene = builtin_scene("seed").unwrap();
    let planned = scene.plan().expect("solves");
    let log = &planned.search.log;
    let world = scene.collision_world();
    let geometry = TreeGeometry::new(&scene.robot, log);
    let k = log.iterations() / 2;
    let frame = build_frame(&SceneView {
        scene: &scene,
        world: &world,
        q: &scene.start,
        camera: default_camera(),
        tree: Some(TreeStep {
            log,
            geometry: &geometry,
            iteration: k,
            mark: false,
        }),
        tree_display: TreeDisplay::default(),
        path: None,
        trail: None,
        selected_obstacle: None,
    });
    let nodes = log.snapshot(k).node_count;
    // Tree segments plus the closest-pair line.
    assert_eq!(frame.lines.len(), nodes - 1 + 1);
}

#[test]
fn armviz_snapshot_renders_every_shipped_scene() {
    let dir = common::scratch::scratch("snapshots");
    for (name, _) in armviz::scene::BUILTIN_SCENES {
        let out = dir.join(format!("{name}.png"));
        let out_arg = out.to_str().expect("utf-8 path");
        let args = [
            "snapshot", name, "--plan", "--size", "200x150", "--out", out_arg,
        ];
        let run = binary::armviz(&args, "");
        assert!(run.success(), "{name}: {}", run.stderr);
        let image = image::open(&out).expect("a PNG").to_rgba8();
        assert_eq!(image.dimensions(), (200, 150));
        // The arm, balls and grid cover a good part of the picture: not just background.
        let background = image.get_pixel(0, 0);
        let drawn = image.pixels().filter(|p| *p != background).count();
        assert!(drawn > 200 * 150 / 10, "{name}: only {drawn} pixels drawn");
    }
    let bad_out = dir.join("bad.png");
    let bad = binary::armviz(
        &[
            "snapshot",
            "seed",
            "--size",
            "0x10",
            "--out",
            bad_out.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(bad.code, Some(2));
    assert!(bad.stderr.contains("invalid image size 0x10"));
}
