//! Absurd but valid-looking inputs give a clear error naming the key (exit 2) or a bounded
//! successful run, never a hang or an out-of-memory abort. The limits relied on are the
//! README's: joints <= 64, obstacles <= 100 000, |x| <= 10^4 m, max_iterations <= 10^7,
//! dt >= 1 µs and at most 10^6 samples per trajectory (fewer for more than 6 joints: at most
//! 6·10^6 joint values).
//!
//! Each run has a wall-clock deadline and a 4 GiB address-space cap (`common::binary`).

mod common;

use std::fmt::Write as _;
use std::process::Command;
use std::time::Duration;

use common::binary::{MEMORY_KIB, Run, armviz_with, write};
use common::scratch::scratch;

fn armviz(args: &[&str], stdin: &str, deadline: Duration) -> Run {
    armviz_with(args, stdin, deadline, &[])
}

const SHORT: Duration = Duration::from_secs(60);

/// Exit 2 with one stderr line containing every needle.
fn expect_input_error(run: &Run, needles: &[&str]) {
    assert_eq!(run.code, Some(2), "stderr: {}", run.stderr);
    assert_eq!(run.stderr.trim().lines().count(), 1, "{}", run.stderr);
    for needle in needles {
        assert!(
            run.stderr.contains(needle),
            "expected `{needle}` in: {}",
            run.stderr
        );
    }
}

const SCENE_TAIL: &str =
    "[start]\nq = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n\n[goal]\nq = [0.3, -0.2, 0.2, 0.0, 0.3, 0.0]\n";

fn seed_like(extra: &str) -> String {
    format!("name = \"limits\"\nclearance = 0.01\n{extra}\n{SCENE_TAIL}")
}

/// A robot file with `n` joints on a straight chain and one cylinder per link.
fn chain_robot(n: usize, cylinder: &str) -> String {
    let mut text = String::from("name = \"chain\"\nconvention = \"modified\"\n");
    for _ in 0..n {
        text.push_str("\n[[links]]\nalpha = 0.0\na = 0.05\nd = 0.0\nlimits = [-3.0, 3.0]\n");
    }
    for frame in 1..=n {
        write!(
            text,
            "\n[[cylinders]]\nframe = {frame}\naxis = \"x\"\n{cylinder}\n"
        )
        .unwrap();
    }
    text
}

#[test]
fn a_million_obstacles_is_refused_naming_the_key() {
    let dir = scratch("million");
    let mut text = String::with_capacity(64 << 20);
    text.push_str("name = \"million\"\n");
    for i in 0..1_000_000u32 {
        let x = f64::from(i % 1000) * 0.01;
        writeln!(
            text,
            "[[obstacles]]\ncenter = [{x}, 5.0, 5.0]\nradius = 0.01"
        )
        .unwrap();
    }
    let path = write(&dir, "scene.toml", &text);
    let run = armviz(&["plan", &path], "", SHORT);
    // Obstacle 100 000 (0-based) starts on line 2 + 3 * 100 000.
    expect_input_error(
        &run,
        &[
            "scene.toml:300002: obstacles",
            "at most 100000 obstacles are supported, got 1000000",
        ],
    );
}

#[test]
fn a_million_obstacles_on_a_check_line_is_a_bounded_run() {
    let mut line = String::from("{\"q\":[0,0,0,0,0,0],\"obstacles\":[");
    for i in 0..1_000_000u32 {
        if i > 0 {
            line.push(',');
        }
        let x = f64::from(i % 1000) * 0.01;
        write!(line, "{{\"center\":[{x},5,5],\"radius\":0.01}}").unwrap();
    }
    line.push_str("]}\n");
    let run = armviz(&["check"], &line, SHORT);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let answer: serde_json::Value = serde_json::from_str(run.stdout.trim()).expect("one line");
    assert_eq!(answer["collides"], false);
    let d = answer["min_distance"].as_f64().expect("a distance");
    assert!(d > 5.0 && d < 8.0, "min_distance {d}");
}

#[test]
fn a_radius_of_a_billion_metres_is_refused_in_files_and_measured_on_check_lines() {
    let dir = scratch("radius");
    let scene = seed_like("[[obstacles]]\ncenter = [0.5, 0.0, 0.5]\nradius = 1e9\n");
    let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &[
            "scene.toml:5: obstacles[0].radius (obstacle 0)",
            "1000000000 is out of range (|x| <= 10000)",
        ],
    );
    write(
        &dir,
        "robot.toml",
        &chain_robot(6, "from = 0.0\nto = 0.05\nradius = 1e9"),
    );
    let scene = seed_like("[robot]\nfile = \"robot.toml\"\n");
    let run = armviz(&["plan", &write(&dir, "scene2.toml", &scene)], "", SHORT);
    expect_input_error(&run, &["robot.toml:", "cylinders[0].radius (cylinder 0)"]);
    // On a check line a huge ball is valid: it swallows the arm.
    let run = armviz(
        &["check"],
        "{\"q\":[0,0,0,0,0,0],\"obstacles\":[{\"center\":[0,0,0],\"radius\":1e9}]}\n",
        SHORT,
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let answer: serde_json::Value = serde_json::from_str(run.stdout.trim()).expect("one line");
    assert_eq!(answer["collides"], true);
    assert_eq!(answer["min_distance"].as_f64(), Some(0.0));
}

#[test]
fn a_trillion_iterations_is_refused_naming_the_key() {
    let dir = scratch("iterations");
    let scene = seed_like("[planner]\nmax_iterations = 1000000000000\n");
    let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &[
            "scene.toml:4: planner.max_iterations",
            "must be in 1..=10000000, got 1000000000000",
        ],
    );
}

#[test]
fn a_hundred_joint_chain_is_refused_and_sixty_four_joints_run() {
    let dir = scratch("joints");
    write(
        &dir,
        "robot.toml",
        &chain_robot(100, "from = 0.0\nto = 0.05\nradius = 0.01"),
    );
    let scene = "name = \"chain\"\n[robot]\nfile = \"robot.toml\"\n";
    let path = write(&dir, "scene.toml", scene);
    let run = armviz(&["fk", "--scene", &path], "", SHORT);
    expect_input_error(
        &run,
        &[
            "robot.toml:",
            "links: at most 64 joints are supported, got 100",
        ],
    );

    // 64 joints, the limit: fk answers, and a short plan finishes either way.
    write(
        &dir,
        "robot64.toml",
        &chain_robot(64, "from = 0.0\nto = 0.05\nradius = 0.01"),
    );
    let zeros = vec!["0.0"; 64].join(", ");
    let goal = vec!["0.01"; 64].join(", ");
    let scene = format!(
        "name = \"chain64\"\n[robot]\nfile = \"robot64.toml\"\n[[obstacles]]\ncenter = [1.0, 1.0, 1.0]\nradius = 0.1\n[start]\nq = [{zeros}]\n[goal]\nq = [{goal}]\n[planner]\nalgorithm = \"rrt-connect\"\nmax_iterations = 200\n"
    );
    let path = write(&dir, "scene64.toml", &scene);
    let run = armviz(
        &["fk", "--scene", &path],
        &format!("{{\"q\":[{zeros}]}}\n"),
        SHORT,
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let answer: serde_json::Value = serde_json::from_str(run.stdout.trim()).expect("one line");
    let frames = answer["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 64);
    // A straight chain of 64 links of 0.05 m (modified DH: a_{i-1} places frame i).
    assert!((frames[63][3].as_f64().unwrap() - 3.2).abs() < 1e-9);
    let run = armviz(&["plan", &path], "", SHORT);
    assert!(
        matches!(run.code, Some(0) | Some(1)),
        "exit {:?}: {}",
        run.code,
        run.stderr
    );
    if run.code == Some(0) {
        let plan: serde_json::Value = serde_json::from_str(&run.stdout).expect("plan JSON");
        assert_eq!(plan["goal"].as_array().map(Vec::len), Some(64));
    }
}

#[test]
fn zero_length_and_zero_radius_cylinders_are_refused_naming_the_key() {
    let dir = scratch("cylinders");
    write(
        &dir,
        "robot.toml",
        &chain_robot(6, "from = 0.1\nto = 0.1\nradius = 0.01"),
    );
    let scene = seed_like("[robot]\nfile = \"robot.toml\"\n");
    let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &[
            "robot.toml:",
            "cylinders[0].to (cylinder 0): `from` (0.1) must be < `to` (0.1)",
        ],
    );
    write(
        &dir,
        "robot0.toml",
        &chain_robot(6, "from = 0.0\nto = 0.1\nradius = 0.0"),
    );
    let scene = seed_like("[robot]\nfile = \"robot0.toml\"\n");
    let run = armviz(&["plan", &write(&dir, "scene0.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &["cylinders[0].radius (cylinder 0): must be > 0, got 0"],
    );
}

#[test]
fn a_picosecond_dt_is_refused_by_plan_and_traj() {
    let dir = scratch("dt");
    let scene = seed_like("[trajectory]\ndt = 1e-12\n");
    let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &["scene.toml:4: trajectory.dt", "must be >= 0.000001 s"],
    );
    let request = "{\"waypoints\":[[0,0],[1,0.5],[2,0]],\"durations\":[1,1],\"dt\":1e-12}";
    for method in ["min-jerk", "min-snap", "b-spline"] {
        let with_method = request.replace("\"dt\"", &format!("\"method\":\"{method}\",\"dt\""));
        let path = write(&dir, "request.json", &with_method);
        let run = armviz(&["traj", &path], "", SHORT);
        expect_input_error(
            &run,
            &["request.json: dt = 1e-12 over 2 s gives more than 1000000 samples"],
        );
    }
}

#[test]
fn the_smallest_dt_on_a_plan_is_bounded_by_the_sample_limit() {
    let dir = scratch("dt-min");
    // Valid (1 µs), but the seed plan's trajectory lasts seconds: over 10^6 samples.
    let seed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/scenes/seed.toml"
    ))
    .expect("the seed scene ships");
    assert!(seed.contains("dt = 0.01\n"));
    let scene = seed.replace("dt = 0.01\n", "dt = 1e-6\n");
    let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &[
            "scene.toml: trajectory: dt = 0.000001 over",
            "more than 1000000 samples",
        ],
    );
}

#[test]
fn many_joints_times_many_samples_is_refused_not_an_out_of_memory_abort() {
    // 1000 joints × 5·10^5 samples would be 16 GB of samples (it aborted on allocation
    // failure): the sample limit scales down with the joint count (6·10^6 joint values).
    let dir = scratch("wide");
    let zeros = vec!["0"; 1000].join(",");
    let ones = vec!["1"; 1000].join(",");
    let request = format!("{{\"waypoints\":[[{zeros}],[{ones}]],\"durations\":[1],\"dt\":2.0e-6}}");
    let run = armviz(&["traj", &write(&dir, "request.json", &request)], "", SHORT);
    expect_input_error(
        &run,
        &["request.json: dt = 0.000002 over 1 s gives more than 6000 samples"],
    );
    // Within the scaled limit the same request runs.
    let request = request.replace("2.0e-6", "2.0e-4");
    let run = armviz(&["traj", &write(&dir, "ok.json", &request)], "", SHORT);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let answer: serde_json::Value = serde_json::from_str(run.stdout.trim()).expect("JSON");
    let samples = answer["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 5001);
    assert_eq!(samples[5000]["q"][999].as_f64(), Some(1.0));
}

#[test]
fn the_harness_times_and_caps_its_children() {
    let run = armviz(&["fk"], "{\"q\":[0,0,0,0,0,0]}\n", SHORT);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.elapsed < SHORT);
    // The memory cap is in force: the shell reports it to the child.
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_KIB} && ulimit -v"))
        .output()
        .expect("sh runs");
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        MEMORY_KIB.to_string()
    );
}

/// Byte-identical plans for the same scene and seed, across runs and rayon thread counts.
#[test]
fn the_same_scene_and_seed_give_byte_identical_plans() {
    let dir = scratch("determinism");
    let scene = seed_like(
        "[[obstacles]]\ncenter = [0.6, -0.3, 1.0]\nradius = 0.08\n[[obstacles]]\ncenter = [0.3, -0.5, 0.3]\nradius = 0.1\n",
    );
    let file = write(&dir, "scene.toml", &scene);
    for planner in ["rrt", "rrt-connect", "rrt-star"] {
        for target in ["seed", file.as_str()] {
            let args = ["plan", target, "--planner", planner, "--seed", "7"];
            let runs: Vec<Run> = ["1", "2", "2"]
                .iter()
                .map(|threads| armviz_with(&args, "", SHORT, &[("RAYON_NUM_THREADS", threads)]))
                .collect();
            for run in &runs {
                assert_eq!(run.code, Some(0), "{planner} on {target}: {}", run.stderr);
            }
            let plan: serde_json::Value = serde_json::from_str(&runs[0].stdout).expect("plan JSON");
            assert_eq!(plan["stats"]["seed"], 7);
            assert_eq!(plan["stats"]["plan_ms"].as_f64(), Some(0.0));
            assert!(
                runs.iter().all(|r| r.stdout == runs[0].stdout),
                "{planner} on {target}: output differs between runs or thread counts"
            );
            // Another seed changes the output, so the comparison above can fail.
            let other = armviz(
                &["plan", target, "--planner", planner, "--seed", "8"],
                "",
                SHORT,
            );
            assert_eq!(other.code, Some(0), "{}", other.stderr);
            assert_ne!(other.stdout, runs[0].stdout, "{planner}: seed 8 = seed 7");
        }
    }
}

/// Inputs that once ran for hours: a clearance of 0 (every touching pair of the arm checked at
/// a margin of 0, so no edge could be proven free), a range of 1e-5° (one connect of millions
/// of steps within one iteration) and a step of 1e-300° (no progress at all). Each is refused
/// naming its line and key.
#[test]
fn a_zero_clearance_and_vanishing_steps_are_refused_naming_the_key() {
    let dir = scratch("vanishing");
    let zero_clearance = format!("name = \"limits\"\nclearance = 0.0\n\n{SCENE_TAIL}");
    let range = seed_like("[planner]\nalgorithm = \"rrt-connect\"\nrange_deg = 1e-5\n");
    let step = seed_like("[planner]\nalgorithm = \"rrt\"\nstep_deg = 1e-300\n");
    for (scene, needles) in [
        (
            zero_clearance,
            ["scene.toml:2: clearance", "must be > 0, got 0"],
        ),
        (range, ["scene.toml:5: planner.range_deg", "must be >= 0.5"]),
        (
            step,
            [
                "scene.toml:5: planner.step_deg",
                "must be >= 0.01, got 1e-300",
            ],
        ),
    ] {
        let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
        expect_input_error(&run, &needles);
    }
}

/// serde reads a fixed-length array from the first elements of a longer one, and the TOML
/// reader let the rest pass: a centre of four numbers, a joint limit of three and a rotation
/// row of four are refused with their line.
#[test]
fn arrays_longer_than_their_key_takes_are_refused_with_their_line() {
    let dir = scratch("long-arrays");
    let rotation = "[goal]\npose = { position = [0.45, 0.1, 0.6], \
                    rotation = [[0, 0, 1, 5], [0, -1, 0], [1, 0, 0]] }\n";
    for (scene, line, length) in [
        (
            seed_like("[[obstacles]]\ncenter = [0.5, 0.0, 0.5, 7]\nradius = 0.1\n"),
            4,
            "invalid length 4, expected an array of length 3",
        ),
        (
            seed_like(
                "[robot]\nlimits = [[-3, 3, 77], [-3, 3], [-3, 3], [-3, 3], [-3, 3], [-3, 3]]\n",
            ),
            4,
            "invalid length 3, expected an array of length 2",
        ),
        // A row of a multi-line array is placed on its own line.
        (
            seed_like(
                "[robot]\nlimits = [\n  [-3, 3],\n  [-3, 3, 77],\n  [-3, 3], [-3, 3], [-3, 3], [-3, 3]]\n",
            ),
            6,
            "invalid length 3, expected an array of length 2",
        ),
        (
            format!("name = \"limits\"\n[start]\nq = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n{rotation}"),
            5,
            "invalid length 4, expected an array of length 3",
        ),
    ] {
        let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
        expect_input_error(&run, &[&format!("scene.toml:{line}:"), length]);
    }
}

/// A goal that is the start leaves nothing to plan: said so, naming the goal, where the
/// trajectory's "need at least 2 waypoints" came out before.
#[test]
fn a_goal_that_is_the_start_is_refused_naming_the_goal() {
    let dir = scratch("goal-is-start");
    let scene = format!(
        "name = \"limits\"\n{}",
        SCENE_TAIL.replace(
            "[0.3, -0.2, 0.2, 0.0, 0.3, 0.0]",
            "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"
        )
    );
    let run = armviz(&["plan", &write(&dir, "scene.toml", &scene)], "", SHORT);
    expect_input_error(
        &run,
        &["scene.toml: goal:", "is the start: nothing to plan"],
    );
}

/// Numbers that overflowed into `null` in the output: a check line's ball centred 1e160 m away
/// (its squared distance is infinite) and a trajectory segment of 1e-300 s (its jerk is).
#[test]
fn numbers_that_would_overflow_the_output_are_refused() {
    let run = armviz(
        &["check"],
        "{\"q\":[0,0,0,0,0,0],\"obstacles\":[{\"center\":[1e160,0,0.5],\"radius\":1}]}\n",
        SHORT,
    );
    expect_input_error(&run, &["stdin:1: obstacles[0].center", "within ±10000 m"]);
    let dir = scratch("overflow");
    let request = "{\"waypoints\":[[0,0],[1,1]],\"durations\":[1e-300],\"dt\":0.01}";
    let run = armviz(&["traj", &write(&dir, "request.json", request)], "", SHORT);
    expect_input_error(&run, &["durations[0] = 1e-300 must be >= 0.000001 s"]);
}

/// A file without end (a device) is read only up to the input limit, then refused.
#[test]
fn an_endless_input_file_is_refused_at_the_size_limit() {
    let run = armviz(&["plan", "/dev/zero"], "", SHORT);
    expect_input_error(&run, &["/dev/zero: cannot read: larger than 256 MiB"]);
}

/// An input line without end (`fk < /dev/zero`) is read only up to the input limit, then
/// refused naming the line; it grew until the memory cap aborted the run.
#[test]
fn an_endless_input_line_is_refused_at_the_size_limit() {
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_KIB} && exec \"$0\" fk < /dev/zero"
        ))
        .arg(env!("CARGO_BIN_EXE_armviz"))
        .output()
        .expect("sh runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("stdin:1: cannot read: line longer than 256 MiB"),
        "{stderr}"
    );
}
