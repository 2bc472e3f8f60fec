//! The trajectory request of `armviz traj` (joint waypoints or tool poses), through the
//! command's own `armviz::cli::traj_answer` on the seed scene's robot. No panic; an error is
//! one line with exit status 1 or 2; an answer is JSON whose samples run from 0 to the
//! trajectory's end with finite values, pinned to the end waypoints, joints within limits.
//!
//! Bounded work: inputs over 4 KiB are skipped, and answers are held to 20 000 samples (the
//! command's own cap is 10^6; the refusal path is the same).

#![no_main]

#[path = "common.rs"]
mod common;

use std::sync::OnceLock;

use armviz::cli::traj_answer;
use armviz::scene::{Scene, builtin_scene};
use armviz::traj::sample_times;
use libfuzzer_sys::fuzz_target;
use serde_json::Value;

const MAX_FUZZ_SAMPLES: usize = 20_000;

fn numbers(value: &Value) -> Vec<f64> {
    let list = value.as_array().expect("an array");
    // A non-finite value would have been written as null.
    list.iter()
        .map(|v| v.as_f64().expect("a finite number"))
        .collect()
}

/// Times are `i dt` (up to JSON's rounding) but the last, which ends the motion, and increase
/// strictly; returns the last.
fn check_times(samples: &[Value], dt: f64) -> f64 {
    let times: Vec<f64> = samples
        .iter()
        .map(|s| s["t"].as_f64().expect("t"))
        .collect();
    assert_eq!(times.first(), Some(&0.0));
    assert!(
        times.windows(2).all(|w| w[0] < w[1]),
        "times not increasing"
    );
    for (i, t) in times[..times.len() - 1].iter().enumerate() {
        let regular = i as f64 * dt;
        assert!(
            (t - regular).abs() <= 1e-12 * regular,
            "sample {i} at {t}, not {regular}"
        );
    }
    let end = times[times.len() - 1];
    assert_eq!(
        sample_times(end, dt).map(|t| t.len()).ok(),
        Some(times.len())
    );
    end
}

fn joint_space(request: &Value, answer: &Value) {
    let samples = answer["samples"].as_array().expect("samples");
    assert!(samples.len() <= MAX_FUZZ_SAMPLES);
    let end = check_times(samples, request["dt"].as_f64().expect("dt"));
    let total: f64 = numbers(&answer["durations"]).iter().sum();
    assert!(total.is_finite() && total > 0.0, "duration {total}");
    assert!(
        (end - total).abs() <= 1e-9 * total.max(1.0),
        "ends at {end}, not {total}"
    );
    for s in samples {
        for key in ["q", "qd", "qdd"] {
            numbers(&s[key]);
        }
    }
    let waypoints: Vec<Vec<f64>> = request["waypoints"]
        .as_array()
        .expect("waypoints")
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(numbers(&samples[0]["q"]), waypoints[0]);
    assert_eq!(
        numbers(&samples[samples.len() - 1]["q"]),
        waypoints[waypoints.len() - 1]
    );
}

fn cartesian(scene: &Scene, request: &Value, answer: &Value) {
    let samples = answer["samples"].as_array().expect("samples");
    assert!(!samples.is_empty() && samples.len() <= MAX_FUZZ_SAMPLES);
    check_times(samples, request["dt"].as_f64().expect("dt"));
    // The motion runs from the first pose's position to the last one's.
    let poses = request["poses"].as_array().expect("poses");
    for (sample, pose) in [
        (&samples[0], &poses[0]),
        (&samples[samples.len() - 1], &poses[poses.len() - 1]),
    ] {
        let (got, want) = (numbers(&sample["position"]), numbers(&pose["position"]));
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() <= 1e-9 * (1.0 + w.abs()),
                "position {got:?}, not {want:?}"
            );
        }
    }
    for s in samples {
        let q = numbers(&s["q"]);
        assert!(scene.robot.within_limits(&q));
        let path_parameter = s["s"].as_f64().expect("s");
        assert!((-1e-12..=1.0 + 1e-12).contains(&path_parameter));
        assert_eq!(numbers(&s["position"]).len(), 3);
    }
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    static SCENE: OnceLock<Scene> = OnceLock::new();
    let scene = SCENE.get_or_init(|| builtin_scene("seed").expect("built in"));
    match traj_answer(text, scene, MAX_FUZZ_SAMPLES) {
        Ok(json) => {
            let request: Value = serde_json::from_str(text).expect("an accepted request is JSON");
            let answer: Value = serde_json::from_str(&json).expect("the answer is JSON");
            if request.get("poses").is_some_and(|p| !p.is_null()) {
                cartesian(scene, &request, &answer);
            } else {
                joint_space(&request, &answer);
            }
        }
        Err(e) => {
            assert!(e.code == 1 || e.code == 2, "exit status {}", e.code);
            common::assert_one_line(&e.message);
        }
    }
});
