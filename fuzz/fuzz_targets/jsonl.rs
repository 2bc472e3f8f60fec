//! The JSON Lines of `armviz fk`, `check` and `ik` on the built-in seed scene, through the
//! commands' own `armviz::cli::LineAnswerer`. The first byte picks the command, the rest is
//! the lines. No panic; a bad line is a one-line error; each answer is one line of JSON that
//! keeps the command's promises (read back from the JSON, as a client would).

#![no_main]

#[path = "common.rs"]
mod common;

use std::sync::OnceLock;

use armviz::cli::{LineAnswerer, LineCommand};
use armviz::robot::Pose;
use armviz::robot::ik::pose_error;
use armviz::scene::{Scene, builtin_scene};
use libfuzzer_sys::fuzz_target;
use nalgebra::{Matrix3, Rotation3, Translation3};
use serde_json::Value;

fn numbers(value: &Value) -> Vec<f64> {
    let list = value.as_array().expect("an array");
    list.iter().map(|v| v.as_f64().expect("a number")).collect()
}

/// A key that is present and not null (serde reads null as an absent optional key).
fn present<'a>(value: &'a Value, key: &str) -> Option<&'a Value> {
    value.get(key).filter(|v| !v.is_null())
}

fn fk(scene: &Scene, request: &Value, answer: &Value) {
    // Echoed as a float (2 comes back as 2.0), to JSON's rounding.
    let (echoed, sent) = (numbers(&answer["q"]), numbers(&request["q"]));
    assert_eq!(echoed.len(), sent.len());
    for (e, s) in echoed.iter().zip(&sent) {
        assert!((e - s).abs() <= 1e-15 * s.abs(), "q echoed as {echoed:?}, sent {sent:?}");
    }
    let frames = answer["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), scene.robot.dof());
    for frame in frames {
        let m = numbers(frame);
        assert_eq!(m[12..], [0.0, 0.0, 0.0, 1.0], "a frame's last row");
    }
    let rows = answer["jacobian"].as_array().expect("jacobian");
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().all(|r| numbers(r).len() == scene.robot.dof()));
}

fn check(scene: &Scene, request: &Value, answer: &Value) {
    let clearance = request["clearance"].as_f64().unwrap_or(scene.clearance);
    let balls: Vec<([f64; 3], f64)> = match present(request, "obstacles") {
        Some(list) => list
            .as_array()
            .expect("obstacles")
            .iter()
            .map(|b| {
                let c = numbers(&b["center"]);
                ([c[0], c[1], c[2]], b["radius"].as_f64().expect("radius"))
            })
            .collect(),
        None => scene
            .obstacles
            .iter()
            .map(|b| (b.center, b.radius))
            .collect(),
    };
    let colliding = answer["colliding"].as_array().expect("colliding");
    let collides = answer["collides"].as_bool().expect("collides");
    assert_eq!(collides, !colliding.is_empty());
    // Huge coordinates may overflow to an infinite distance (JSON null), never below 0.
    if let Some(d) = answer["min_distance"].as_f64() {
        assert!(d >= 0.0, "min_distance {d}");
        assert_eq!(
            collides,
            d < clearance,
            "min_distance {d}, clearance {clearance}"
        );
    }
    if let Some(closest) = present(answer, "closest") {
        let obstacle = closest["obstacle"].as_u64().expect("obstacle") as usize;
        let cylinder = closest["cylinder"].as_u64().expect("cylinder") as usize;
        assert!(obstacle < balls.len() && cylinder < scene.robot.cylinders.len());
    }
    // Left-out obstacles (the scene's target) are never reported.
    let ignored = match present(request, "obstacles") {
        Some(_) => Vec::new(),
        None => scene.ignored_obstacles(),
    };
    for pair in colliding {
        let obstacle = pair["obstacle"].as_u64().expect("obstacle") as usize;
        assert!(
            !ignored.contains(&obstacle),
            "left-out obstacle {obstacle} reported"
        );
        let distance = pair["distance"].as_f64().expect("finite distance");
        assert!(obstacle < balls.len() && distance >= 0.0 && distance < clearance);
        // A ball far beyond the arm's reach (about 1 m) never collides, however far it is.
        let (center, radius) = balls[obstacle];
        let far = center.iter().map(|v| v * v).sum::<f64>().sqrt() - radius;
        assert!(!(far > clearance + 100.0), "a far ball collides: {pair}");
    }
}

fn ik(scene: &Scene, request: &Value, answer: &Value, failed: bool) {
    let robot = &scene.robot;
    let p = numbers(&request["position"]);
    let rows: Vec<Vec<f64>> = request["rotation"]
        .as_array()
        .expect("rotation")
        .iter()
        .map(numbers)
        .collect();
    let target = Pose::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        Rotation3::from_matrix_unchecked(Matrix3::from_fn(|r, c| rows[r][c])),
    );
    let near = match present(request, "near") {
        Some(near) => numbers(near),
        None => scene.start.clone(),
    };
    let solutions: Vec<Vec<f64>> = answer["solutions"]
        .as_array()
        .expect("solutions")
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(failed, solutions.is_empty());
    let d = |s: &[f64]| {
        s.iter()
            .zip(&near)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
    };
    for s in &solutions {
        assert!(robot.within_limits(s));
        let (p, r) = pose_error(robot, s, &target);
        assert!(p.norm() <= 1e-9 && r.norm() <= 1e-9, "residual {p} {r}");
    }
    assert!(
        solutions.windows(2).all(|w| d(&w[0]) <= d(&w[1])),
        "not nearest first"
    );
}

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let Some(text) = common::text(rest) else {
        return;
    };
    static SCENE: OnceLock<Scene> = OnceLock::new();
    let scene = SCENE.get_or_init(|| builtin_scene("seed").expect("built in"));
    let command = match selector % 3 {
        0 => LineCommand::Fk,
        1 => LineCommand::Check,
        _ => LineCommand::Ik,
    };
    let answerer = LineAnswerer::new(command, scene);
    // The command's loop: stdin's lines, blank ones skipped, stop at the first bad one.
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let answer = match answerer.answer(line) {
            Ok(answer) => answer,
            Err(e) => return common::assert_one_line(&e),
        };
        assert!(!answer.json.contains('\n'));
        if let Some(reason) = &answer.failure {
            common::assert_one_line(reason);
        }
        let request: Value = serde_json::from_str(line).expect("an accepted line is JSON");
        let value: Value = serde_json::from_str(&answer.json).expect("the answer is JSON");
        match command {
            LineCommand::Fk => fk(scene, &request, &value),
            LineCommand::Check => check(scene, &request, &value),
            LineCommand::Ik => ik(scene, &request, &value, answer.failure.is_some()),
        }
    }
});
