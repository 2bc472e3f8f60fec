//! The binary end to end: the JSON Lines commands and every kind of bad scene input.

mod common;

use common::binary::{Run, armviz};
use common::scratch::scratch;

fn stdout_lines(out: &Run) -> Vec<serde_json::Value> {
    out.stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("each output line is JSON"))
        .collect()
}

#[test]
fn fk_answers_each_line_in_order() {
    let out = armviz(
        &["fk"],
        "{\"q\":[0,0,0,0,0,0]}\n\n{\"q\":[0.5,0,0,0,0,0]}\n",
    );
    assert!(out.success(), "{}", out.stderr);
    let lines = stdout_lines(&out);
    assert_eq!(lines.len(), 2);
    let frames = lines[0]["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 6);
    let f3: Vec<f64> = frames[2]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(f3.len(), 16);
    assert!(
        (f3[3] - 0.4318).abs() < 1e-12
            && (f3[7] - 0.14909).abs() < 1e-12
            && (f3[11] - 0.62).abs() < 1e-12
    );
    let jac = lines[1]["jacobian"].as_array().expect("jacobian");
    assert_eq!(jac.len(), 6);
    assert_eq!(jac[0].as_array().unwrap().len(), 6);
    // Joint 1 turns about world z: its angular column is (0, 0, 1).
    assert_eq!(jac[5][0].as_f64(), Some(1.0));
}

#[test]
fn a_bad_line_exits_2_naming_its_line_number() {
    let out = armviz(&["fk"], "{\"q\":[0,0,0,0,0,0]}\n{\"q\":[0,0,0]}\n");
    assert_eq!(out.code, Some(2));
    assert!(
        out.stderr
            .contains("stdin:2: q has 3 values, the robot has 6 joints"),
        "{}",
        out.stderr
    );
    let out = armviz(&["check"], "not json\n");
    assert_eq!(out.code, Some(2));
    assert!(out.stderr.contains("stdin:1:"), "{}", out.stderr);
    let out = armviz(&["fk"], "{\"q\":[0,0,0,0,0,0], \"extra\": 1}\n");
    assert_eq!(out.code, Some(2));
    assert!(
        out.stderr.contains("unknown field `extra`"),
        "{}",
        out.stderr
    );
}

#[test]
fn check_reports_distance_and_the_closest_pair() {
    let line = "{\"q\":[0,0,0,0,0,0],\"obstacles\":[{\"center\":[0.2,0.14909,0.774],\"radius\":0.05},{\"center\":[3,3,3],\"radius\":0.1}]}\n";
    let out = armviz(&["check"], line);
    assert!(out.success(), "{}", out.stderr);
    let answer = &stdout_lines(&out)[0];
    assert!((answer["min_distance"].as_f64().unwrap() - 0.004).abs() < 1e-9);
    assert_eq!(answer["collides"], true);
    assert_eq!(answer["closest"]["cylinder"], 2);
    assert_eq!(answer["closest"]["obstacle"], 0);
    let far = armviz(
        &["check"],
        "{\"q\":[0,0,0,0,0,0],\"obstacles\":[{\"center\":[3,3,3],\"radius\":0.1}],\"clearance\":0.0}\n",
    );
    assert_eq!(stdout_lines(&far)[0]["collides"], false);
}

#[test]
fn ik_round_trips_fk_and_reports_unreachable_poses() {
    let q = [0.3, -0.5, 0.4, 0.7, -0.6, 0.2];
    let fk = armviz(&["fk"], &format!("{{\"q\":{q:?}}}\n"));
    let frame: Vec<f64> = stdout_lines(&fk)[0]["frames"][5]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let request = format!(
        "{{\"position\":[{},{},{}],\"rotation\":[[{},{},{}],[{},{},{}],[{},{},{}]],\"near\":{q:?}}}\n",
        frame[3],
        frame[7],
        frame[11],
        frame[0],
        frame[1],
        frame[2],
        frame[4],
        frame[5],
        frame[6],
        frame[8],
        frame[9],
        frame[10]
    );
    let out = armviz(&["ik"], &request);
    assert!(out.success(), "{}", out.stderr);
    let first: Vec<f64> = stdout_lines(&out)[0]["solutions"][0]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    for (a, b) in first.iter().zip(q) {
        assert!((a - b).abs() < 1e-9);
    }
    let far = armviz(
        &["ik"],
        "{\"position\":[5,0,0],\"rotation\":[[1,0,0],[0,1,0],[0,0,1]]}\n",
    );
    assert_eq!(far.code, Some(1));
    assert_eq!(
        stdout_lines(&far)[0]["solutions"].as_array().map(Vec::len),
        Some(0)
    );
    assert!(
        far.stderr.contains("stdin:1: pose unreachable"),
        "{}",
        far.stderr
    );
    let bad = armviz(
        &["ik"],
        "{\"position\":[0.5,0,0.5],\"rotation\":[[2,0,0],[0,1,0],[0,0,1]]}\n",
    );
    assert_eq!(bad.code, Some(2));
    assert!(
        bad.stderr.contains("not a rotation matrix"),
        "{}",
        bad.stderr
    );
}

const VALID_HEAD: &str = "name = \"t\"\nclearance = 0.01\n";

/// Writes a scene (and optionally a robot file beside it) and runs `fk --scene` on it.
fn scene_error(name: &str, scene: &str, robot: Option<&str>) -> (Option<i32>, String) {
    let dir = scratch(name);
    if let Some(robot) = robot {
        std::fs::write(dir.join("robot.toml"), robot).unwrap();
    }
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    let out = armviz(&["fk", "--scene", path.to_str().unwrap()], "");
    (out.code, out.stderr)
}

fn expect_scene_error(name: &str, scene: &str, robot: Option<&str>, line: usize, needle: &str) {
    let (code, err) = scene_error(name, scene, robot);
    assert_eq!(code, Some(2), "{name}: {err}");
    let file = if robot.is_some() && needle.starts_with("robot.toml") {
        "robot.toml"
    } else {
        "scene.toml"
    };
    assert!(
        err.contains(&format!("{file}:{line}:")),
        "{name}: expected {file}:{line} in: {err}"
    );
    assert!(
        err.contains(needle.trim_start_matches("robot.toml ")),
        "{name}: expected `{needle}` in: {err}"
    );
    assert_eq!(
        err.trim().lines().count(),
        1,
        "{name}: one line expected: {err}"
    );
}

const ROBOT: &str = "name = \"two\"\nconvention = \"modified\"\n\n[[links]]\nalpha = 0.0\na = 0.0\nd = 0.0\nlimits = [-3.0, 3.0]\n\n[[links]]\nalpha = 0.0\na = 0.5\nd = 0.0\nlimits = [-3.0, 3.0]\n\n[[cylinders]]\nframe = 2\naxis = \"x\"\nfrom = 0.0\nto = 0.4\nradius = 0.05\n";

#[test]
fn every_kind_of_bad_scene_input_is_one_line_naming_file_line_and_key() {
    let ok_obstacle = "[[obstacles]]\ncenter = [0.5, 0.0, 0.5]\nradius = 0.1\n";
    expect_scene_error(
        "nan",
        &format!("{VALID_HEAD}[[obstacles]]\ncenter = [nan, 0.0, 0.5]\nradius = 0.1\n"),
        None,
        4,
        "obstacles[0].center",
    );
    expect_scene_error(
        "radius",
        &format!(
            "{VALID_HEAD}{ok_obstacle}[[obstacles]]\ncenter = [0.5, 0.0, 0.5]\nradius = -0.1\n"
        ),
        None,
        8,
        "obstacles[1].radius (obstacle 1): must be > 0",
    );
    expect_scene_error(
        "unknown",
        &format!("{VALID_HEAD}[[obstacles]]\ncenter = [0.5, 0.0, 0.5]\nradius = 0.1\ncolour = 3\n"),
        None,
        6,
        "unknown field `colour`",
    );
    expect_scene_error(
        "unknown-top",
        &format!("{VALID_HEAD}speed = 3\n"),
        None,
        3,
        "unknown field `speed`",
    );
    expect_scene_error(
        "start-len",
        &format!("{VALID_HEAD}[start]\nq = [0.0, 0.0]\n"),
        None,
        4,
        "start.q: has 2 values, the robot has 6 joints",
    );
    expect_scene_error(
        "start-limits",
        &format!("{VALID_HEAD}[start]\nq = [0.0, 0.0, 4.0, 0.0, 0.0, 0.0]\n"),
        None,
        4,
        "joint 3 = 4 is outside its limits",
    );
    expect_scene_error(
        "two-goals",
        &format!(
            "{VALID_HEAD}{ok_obstacle}[goal]\nq = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\ntarget = 0\n"
        ),
        None,
        6,
        "give exactly one of `q`, `target` or `pose`",
    );
    expect_scene_error(
        "target",
        &format!("{VALID_HEAD}{ok_obstacle}[goal]\ntarget = 3\n"),
        None,
        7,
        "goal.target: obstacle 3 does not exist",
    );
    expect_scene_error(
        "limits-override",
        &format!(
            "{VALID_HEAD}[robot]\nlimits = [[1.0, -1.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0]]\n"
        ),
        None,
        4,
        "robot.limits[0] (joint 1): lower limit 1 must be < upper limit -1",
    );
    expect_scene_error(
        "planner",
        &format!("{VALID_HEAD}[planner]\nalgorithm = \"prm\"\n"),
        None,
        4,
        "unknown planner `prm`",
    );
    expect_scene_error(
        "step",
        &format!("{VALID_HEAD}[planner]\nstep_deg = 0.0\n"),
        None,
        4,
        "planner.step_deg: must be >= 0.01, got 0",
    );
    expect_scene_error(
        "dt",
        &format!("{VALID_HEAD}[trajectory]\ndt = -0.01\n"),
        None,
        4,
        "trajectory.dt: must be > 0",
    );
    let robot_scene =
        format!("{VALID_HEAD}[robot]\nfile = \"robot.toml\"\n[start]\nq = [0.0, 0.0]\n");
    let (code, err) = scene_error("robot-ok", &robot_scene, Some(ROBOT));
    assert_eq!(code, Some(0), "a valid robot file loads: {err}");
    expect_scene_error(
        "frame",
        &robot_scene,
        Some(&ROBOT.replace("frame = 2", "frame = 3")),
        17,
        "robot.toml cylinders[0].frame (cylinder 0): frame 3 is outside 0..2 (0 is the base)",
    );
    expect_scene_error(
        "axis",
        &robot_scene,
        Some(&ROBOT.replace("axis = \"x\"", "axis = \"w\"")),
        18,
        "robot.toml unknown variant `w`",
    );
    expect_scene_error(
        "from-to",
        &robot_scene,
        Some(&ROBOT.replace("to = 0.4", "to = -0.4")),
        20,
        "robot.toml cylinders[0].to (cylinder 0): `from` (0) must be < `to` (-0.4)",
    );
    expect_scene_error(
        "link-limits",
        &robot_scene,
        Some(&ROBOT.replace(
            "limits = [-3.0, 3.0]\n\n[[cylinders]]",
            "limits = [3.0, 3.0]\n\n[[cylinders]]",
        )),
        14,
        "robot.toml links[1].limits (joint 2)",
    );
    expect_scene_error(
        "cyl-radius",
        &robot_scene,
        Some(&ROBOT.replace("radius = 0.05", "radius = 0.0")),
        21,
        "robot.toml cylinders[0].radius (cylinder 0): must be > 0",
    );
    let (code, err) = scene_error(
        "missing-robot",
        &format!("{VALID_HEAD}[robot]\nfile = \"nope.toml\"\n"),
        None,
    );
    assert_eq!(code, Some(2));
    assert!(
        err.contains("scene.toml:4: robot.file: cannot read robot file"),
        "{err}"
    );
    let (code, err) = scene_error("syntax", &format!("{VALID_HEAD}[[obstacles]\n"), None);
    assert_eq!(code, Some(2));
    assert!(err.contains("scene.toml:3:"), "{err}");
}

#[test]
fn a_missing_scene_file_is_named() {
    let out = armviz(&["fk", "--scene", "/nonexistent/scene.toml"], "");
    assert_eq!(out.code, Some(2));
    assert!(
        out.stderr.contains("/nonexistent/scene.toml: cannot read"),
        "{}",
        out.stderr
    );
}

#[test]
fn bad_arguments_are_one_line_with_the_usage() {
    for (args, reason, usage) in [
        (
            &["plan", "seed", "--bogus"][..],
            "unexpected argument '--bogus'",
            "armviz plan",
        ),
        (
            &["plan"][..],
            "required arguments were not provided: <SCENE>",
            "armviz plan",
        ),
        (&["snapshot", "seed"][..], "--out <OUT>", "armviz snapshot"),
    ] {
        let out = armviz(args, "");
        let text = &out.stderr;
        assert_eq!(out.code, Some(2), "{args:?}: {text}");
        assert_eq!(text.lines().count(), 1, "{args:?}: {text}");
        assert!(
            text.contains(reason) && text.contains(&format!("(usage: {usage}")),
            "{args:?}: {text}"
        );
    }
    // Help is not an error: it prints in full and exits 0.
    let help = armviz(&["--help"], "");
    assert_eq!(help.code, Some(0));
    assert!(help.stdout.lines().count() > 5);
}

/// A scene without `[planner]` plans with rrt-connect (CONTRACT), the seed scene with the
/// `rrt` it names.
#[test]
fn a_scene_without_a_planner_section_plans_with_rrt_connect() {
    let seed = armviz::scene::builtin_scene_text("seed").expect("built in");
    let start = seed.find("[planner]").expect("the seed names its planner");
    let end = seed[start..].find("\n\n").map_or(seed.len(), |e| start + e);
    let bare = format!("{}{}", &seed[..start], &seed[end..]);
    let dir = scratch("default-planner");
    let path = common::binary::write(&dir, "bare.toml", &bare);
    for (scene, planner) in [
        (path.as_str(), "rrt-connect"),
        ("assets/scenes/seed.toml", "rrt"),
    ] {
        let out = armviz(&["plan", scene], "");
        assert!(out.success(), "{scene}: {}", out.stderr);
        let plan: serde_json::Value = serde_json::from_str(&out.stdout).expect("plan JSON");
        assert_eq!(plan["stats"]["planner"], planner, "{scene}");
    }
}

#[test]
fn bench_reports_cost_per_check_and_edge_and_checks_its_arguments() {
    let out = armviz(
        &[
            "bench",
            "assets/scenes/seed.toml",
            "--planners",
            "rrt-connect",
            "--queries",
            "2",
            "--balls-only",
            "--json",
        ],
        "",
    );
    assert!(out.success(), "{}", out.stderr);
    let rows = stdout_lines(&out);
    assert_eq!(rows.len(), 1);
    let row = &rows[0];
    assert_eq!(row["planner"], "rrt-connect");
    assert_eq!(row["success_rate"], 1.0);
    for key in ["ns_per_check", "us_per_edge", "median_ms"] {
        let v = row[key].as_f64().unwrap_or(f64::NAN);
        assert!(v > 0.0 && v.is_finite(), "{key} = {v}");
    }
    let out = armviz(&["bench", "--threads", "0"], "");
    assert_eq!(out.code, Some(2));
    assert!(
        out.stderr.contains("--threads must be at least 1"),
        "{}",
        out.stderr
    );
}

/// A reader that stops early (`armviz plan S | head`) closes the pipe: each command that
/// writes to stdout then fails in one line with exit 1, where `println!` panicked.
#[test]
fn a_closed_stdout_is_one_line_and_exit_1_not_a_panic() {
    let dir = scratch("closed-stdout");
    let request = common::binary::write(
        &dir,
        "request.json",
        r#"{"waypoints": [[0,0,0,0,0,0],[0.1,0,0,0,0,0]], "durations": [1], "method": "min-jerk", "dt": 0.1}"#,
    );
    for (args, stdin) in [
        (&["plan", "assets/scenes/seed.toml"][..], ""),
        (&["fk"][..], "{\"q\":[0,0,0,0,0,0]}\n"),
        (&["traj", request.as_str()][..], ""),
        (
            &[
                "cspace",
                "assets/scenes/seed.toml",
                "--joints",
                "2,3",
                "--size",
                "4",
                "--json",
            ][..],
            "",
        ),
    ] {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        // Closed before the child starts, so its first write fails whatever the timing.
        drop(reader);
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_armviz"))
            .args(args)
            .stdin(std::process::Stdio::piped())
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("the binary runs");
        use std::io::Write;
        child
            .stdin
            .take()
            .expect("stdin is piped")
            .write_all(stdin.as_bytes())
            .expect("stdin takes the line");
        let out = child.wait_with_output().expect("the binary ends");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("armviz: stdout: "), "{args:?}: {err}");
    }
}
