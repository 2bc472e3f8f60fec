//! The teaching views through the binary: `armviz cspace` agrees cell by cell with the
//! independent model, and `armviz film` writes a GIF of the asked frames and size.

mod common;

use std::io::Cursor;

use armviz::scene::{Scene, builtin_scene};
use common::binary::{self, Run};
use common::world::IndependentWorld;
use image::AnimationDecoder;
use image::codecs::gif::GifDecoder;

/// Cells whose independent distance is this close to the clearance may fall either way.
const BOUNDARY: f64 = 1e-6;

fn cspace_json(scene: &str, joints: &str, size: usize) -> serde_json::Value {
    let run = binary::armviz(
        &[
            "cspace",
            scene,
            "--joints",
            joints,
            "--size",
            &size.to_string(),
            "--json",
        ],
        "",
    );
    assert!(run.success(), "{scene} {joints}: {}", run.stderr);
    serde_json::from_str(run.stdout.trim()).expect("one JSON object")
}

/// Checks the slice `joints` (1-based) of `scene` against the independent model; returns
/// (free, colliding) cell counts.
fn agrees_with_the_independent_model(name: &str, joints: [usize; 2], size: usize) -> [usize; 2] {
    let scene: Scene = builtin_scene(name).expect("built in");
    let answer = cspace_json(name, &format!("{},{}", joints[0], joints[1]), size);
    let [i, j] = joints.map(|k| k - 1);
    assert_eq!(answer["joints"], serde_json::json!(joints));
    assert_eq!(answer["size"], size);
    let limits = [scene.robot.links[i].limits, scene.robot.links[j].limits];
    for k in 0..2 {
        assert_eq!(answer["lo"][k].as_f64(), Some(limits[k][0]));
        assert_eq!(answer["hi"][k].as_f64(), Some(limits[k][1]));
    }
    let rows = answer["free"].as_array().expect("rows");
    assert_eq!(rows.len(), size);
    let ignored = scene.ignored_obstacles();
    let world = IndependentWorld::new(
        &scene.robot,
        &scene.obstacles,
        &ignored,
        scene.world,
        scene.clearance,
    );
    let centre = |[lo, hi]: [f64; 2], k: usize| lo + (k as f64 + 0.5) * (hi - lo) / size as f64;
    let mut counts = [0, 0];
    for (r, row) in rows.iter().enumerate() {
        let row = row.as_array().expect("a row");
        assert_eq!(row.len(), size);
        for (c, cell) in row.iter().enumerate() {
            let mut q = scene.start.clone();
            q[i] = centre(limits[0], c);
            q[j] = centre(limits[1], r);
            let distance = world.distance(&q, scene.clearance);
            let free = cell.as_u64().expect("0 or 1");
            assert!(free <= 1, "{name} cell ({r}, {c}) = {free}");
            counts[1 - free as usize] += 1;
            if (distance - scene.clearance).abs() < BOUNDARY {
                continue;
            }
            assert_eq!(
                free == 1,
                distance >= scene.clearance,
                "{name} joints {joints:?} cell row {r} column {c} (q = {q:?}): independent \
                 distance {distance} m, clearance {} m",
                scene.clearance
            );
        }
    }
    counts
}

#[test]
fn cspace_json_agrees_cell_by_cell_with_the_independent_model() {
    // Shoulder and elbow of the seed: balls, floor, column and self-collision all cut in.
    let [free, colliding] = agrees_with_the_independent_model("seed", [2, 3], 24);
    assert!(
        free > 0 && colliding > 0,
        "{free} free, {colliding} colliding"
    );
    // Waist and shoulder among the shelf's balls.
    let [free, colliding] = agrees_with_the_independent_model("shelf", [1, 2], 20);
    assert!(
        free > 0 && colliding > 0,
        "{free} free, {colliding} colliding"
    );
}

fn assert_one_line_exit_2(run: &Run, needle: &str) {
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert_eq!(run.stderr.trim().lines().count(), 1, "{}", run.stderr);
    assert!(run.stderr.contains(needle), "{}", run.stderr);
}

#[test]
fn bad_cspace_input_exits_2_in_one_line() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["--joints", "0,2"],
            "joint 0 is not one of the robot's 1..=6",
        ),
        (
            &["--joints", "2,7"],
            "joint 7 is not one of the robot's 1..=6",
        ),
        (&["--joints", "3,3"], "I and J must be two different joints"),
        (&["--joints", "2"], "expected I,J"),
        (
            &["--joints", "1,2", "--size", "0"],
            "--size 0: must be 1..=1024",
        ),
        (&["--joints", "1,2", "--size", "5000"], "--size 5000"),
        (&["--joints", "1,2", "--size", "1e99"], "--size"),
    ];
    for (args, needle) in cases {
        let mut all = vec!["cspace", "seed", "--json"];
        all.extend_from_slice(args);
        assert_one_line_exit_2(&binary::armviz(&all, ""), needle);
    }
    let nothing = binary::armviz(&["cspace", "seed", "--joints", "1,2"], "");
    assert_one_line_exit_2(&nothing, "nothing to write");
}

#[test]
fn cspace_png_has_both_colours_and_the_plan_over_them() {
    let dir = common::scratch::scratch("cspace");
    let bare = dir.join("bare.png");
    let planned = dir.join("planned.png");
    for (out, plan) in [(&bare, false), (&planned, true)] {
        let mut args = vec!["cspace", "seed", "--joints", "2,3", "--size", "64"];
        args.extend(["--out", out.to_str().expect("utf-8 path")]);
        if plan {
            args.push("--plan");
        }
        let run = binary::armviz(&args, "");
        assert!(run.success(), "{}", run.stderr);
    }
    let bare = image::open(&bare).expect("a PNG").to_rgba8();
    let planned = image::open(&planned).expect("a PNG").to_rgba8();
    // 64 cells drawn 8 pixels each.
    assert_eq!(bare.dimensions(), (512, 512));
    let mut colours: Vec<_> = bare.pixels().copied().collect();
    colours.sort_by_key(|p| p.0);
    colours.dedup();
    assert_eq!(colours.len(), 2, "free and colliding only: {colours:?}");
    let drawn = bare.pixels().zip(planned.pixels()).filter(|(a, b)| a != b);
    assert!(drawn.count() > 100, "the plan is drawn over the map");
}

fn film(args: &[&str]) -> Vec<image::RgbaImage> {
    let dir = common::scratch::scratch("film");
    let out = dir.join(format!("{}.gif", args.join("_")));
    let mut all = vec!["film", "seed", "--out", out.to_str().expect("utf-8 path")];
    all.extend_from_slice(args);
    let run = binary::armviz(&all, "");
    assert!(run.success(), "{args:?}: {}", run.stderr);
    let bytes = std::fs::read(&out).expect("the GIF");
    let decoder = GifDecoder::new(Cursor::new(bytes)).expect("a GIF");
    decoder
        .into_frames()
        .map(|frame| frame.expect("a frame").into_buffer())
        .collect()
}

#[test]
fn films_decode_with_the_asked_frames_and_size_and_move() {
    for what in ["trajectory", "tree"] {
        let frames = film(&["--what", what, "--frames", "5", "--size", "120x90"]);
        assert_eq!(frames.len(), 5, "{what}");
        for frame in &frames {
            assert_eq!(frame.dimensions(), (120, 90), "{what}");
        }
        for pair in frames.windows(2) {
            assert_ne!(pair[0], pair[1], "{what}: consecutive frames differ");
        }
    }
    let bad = binary::armviz(&["film", "seed", "--out", "x.gif", "--frames", "0"], "");
    assert_one_line_exit_2(&bad, "--frames 0");
    let bad = binary::armviz(&["film", "seed", "--out", "x.gif", "--fps", "0"], "");
    assert_one_line_exit_2(&bad, "--fps 0");
}

/// Rows of `image` between columns `from..to` holding the exact colour `rgb`.
fn rows_with(image: &image::RgbImage, from: u32, to: u32, rgb: [u8; 3]) -> Vec<u32> {
    (0..image.height())
        .filter(|&y| (from..to).any(|x| image.get_pixel(x, y).0 == rgb))
        .collect()
}

#[test]
fn bench_plot_draws_a_box_per_planner_placed_by_its_values() {
    let dir = common::scratch::scratch("bench-plot");
    let out = dir.join("bench.png");
    let args = [
        "bench",
        "seed",
        "narrow",
        "--planners",
        "rrt,rrt-connect",
        "--queries",
        "4",
        "--json",
        "--plot",
        out.to_str().expect("utf-8 path"),
    ];
    let run = binary::armviz(&args, "");
    assert!(run.success(), "{}", run.stderr);
    let rows: Vec<serde_json::Value> = run
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    let picture = image::open(&out).expect("a PNG").to_rgb8();
    // One row of two charts per scene.
    assert_eq!(picture.dimensions(), (1000, 600));
    let [rrt, connect, star] = ["rrt", "rrt-connect", "rrt-star"]
        .map(|p| armviz::view::planner_colour(p.parse().expect("a planner")));
    for (scene, band) in [("seed", 0..300), ("narrow", 300..600)] {
        let median = |planner: &str| {
            let row = rows
                .iter()
                .find(|r| r["scene"] == scene && r["planner"] == planner)
                .expect("a row");
            row["median_path_length"].as_f64().expect("solved")
        };
        // The path-length chart (right half): each planner's box outline is there, in this
        // scene's band, and the longer median sits higher (smaller y).
        let middle = |rgb| {
            let ys: Vec<u32> = rows_with(&picture, 500, 1000, rgb)
                .into_iter()
                .filter(|y| band.contains(y))
                .collect();
            assert!(!ys.is_empty(), "{scene}: a box of {rgb:?}");
            (ys[0] + ys[ys.len() - 1]) as f64 / 2.0
        };
        let (rrt_y, connect_y) = (middle(rrt), middle(connect));
        assert_eq!(
            median("rrt") > median("rrt-connect"),
            rrt_y < connect_y,
            "{scene}: medians {} and {}, boxes at y {rrt_y} and {connect_y}",
            median("rrt"),
            median("rrt-connect")
        );
        assert!(
            rows_with(&picture, 0, 1000, star).is_empty(),
            "rrt-star was not asked for"
        );
    }
    // A path that cannot become a file is refused before any planning.
    let folder = dir.to_str().expect("utf-8 path");
    let bad = binary::armviz(&["bench", "seed", "--queries", "1", "--plot", folder], "");
    assert_one_line_exit_2(&bad, "is a folder");
    let nowhere = dir.join("no-such-folder").join("bench.png");
    let nowhere = nowhere.to_str().expect("utf-8 path");
    let bad = binary::armviz(&["bench", "seed", "--queries", "1", "--plot", nowhere], "");
    assert_one_line_exit_2(&bad, "no such folder");
}

/// An image named for another format is refused before anything is planned or rendered: the
/// name `.txt` of a PNG once failed only after the picture was drawn, and a film was written
/// as a GIF whatever its name.
#[test]
fn outputs_named_for_another_format_are_refused_before_any_work() {
    let dir = common::scratch::scratch("extensions");
    // (the command before its output, the output's name, what the refusal says)
    let cases: [(&[&str], &str, &str); 4] = [
        (&["snapshot", "seed", "--out"], "s.txt", "must end in .png"),
        (&["film", "seed", "--out"], "f.png", "must end in .gif"),
        (
            &["cspace", "seed", "--joints", "2,3", "--out"],
            "c.jpg",
            "must end in .png",
        ),
        (
            &["bench", "seed", "--queries", "1", "--plot"],
            "b.gif",
            "must end in .png",
        ),
    ];
    for (command, name, needle) in cases {
        let out = dir.join(name);
        let args: Vec<&str> = command
            .iter()
            .copied()
            .chain([out.to_str().expect("utf-8 path")])
            .collect();
        let run = binary::armviz(&args, "");
        assert_one_line_exit_2(&run, needle);
        assert!(
            std::fs::read_dir(&dir).expect("scratch").next().is_none(),
            "{args:?} wrote"
        );
    }
}
