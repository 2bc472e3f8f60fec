//! Smoothing that stays proven: the waypoint-insertion loop on a scene built to make the
//! smoothed curve collide; plan trajectories at rest at their ends; `armviz traj` inputs.

mod common;

use armviz::collision::{Ball, CollisionWorld, balls};
use armviz::scene::{BUILTIN_SCENES, builtin_robot, builtin_scene};
use armviz::traj::{
    EndConditions, Method, SmoothingOptions, allocate_durations, prove_trajectory, smooth_proven,
    time_scale,
};
use common::binary;

fn options(method: Method) -> SmoothingOptions {
    SmoothingOptions {
        method,
        v_max: vec![1.0; 6],
        a_max: vec![2.0; 6],
        j_max: None,
        max_rounds: armviz::scene::SMOOTHING_ROUNDS,
    }
}

/// The unrefined smoothed curve through `polyline` (what smoothing starts from).
fn raw_curve(polyline: &[Vec<f64>], o: &SmoothingOptions) -> armviz::traj::PiecewisePoly {
    let durations = allocate_durations(polyline, &o.v_max, &o.a_max, 1e-3).unwrap();
    let built = o
        .method
        .build(polyline, &durations, &EndConditions::default())
        .unwrap();
    time_scale(&built, &o.v_max, &o.a_max).unwrap().0
}

#[test]
fn waypoint_insertion_turns_a_colliding_smoothed_curve_into_a_proven_one() {
    let robot = builtin_robot();
    let polyline = vec![
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        vec![1.6, 0.0, 0.0, 0.0, 0.0, 0.0],
        vec![1.6, -1.0, 0.0, 0.0, 0.0, 0.0],
        vec![0.4, -1.0, 0.0, 0.0, 0.0, 0.0],
    ];
    let o = options(Method::MinJerk);
    let raw = raw_curve(&polyline, &o);
    // Where the curve strays farthest from the polyline (in joint space), put a small ball on
    // its wrist: the curve hits it, the straight segments do not.
    let distance_to_polyline = |q: &[f64]| -> f64 {
        polyline
            .windows(2)
            .flat_map(|w| {
                (0..=200).map(move |i| {
                    let s = i as f64 / 200.0;
                    w[0].iter()
                        .zip(&w[1])
                        .map(|(a, b)| a + s * (b - a))
                        .collect::<Vec<_>>()
                })
            })
            .map(|p| {
                p.iter()
                    .zip(q)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (worst_t, _) = (0..=400)
        .map(|i| raw.duration() * i as f64 / 400.0)
        .map(|t| (t, distance_to_polyline(&raw.eval(t).q)))
        .fold(
            (0.0, 0.0),
            |best, cur| if cur.1 > best.1 { cur } else { best },
        );
    let wrist = robot.tool_pose(&raw.eval(worst_t).q).translation.vector;
    let world = CollisionWorld::new(
        robot,
        balls(&[Ball {
            center: [wrist.x, wrist.y, wrist.z],
            radius: 0.01,
        }]),
        &[],
        0.01,
    );
    let mut scratch = armviz::collision::EdgeScratch::default();
    for w in polyline.windows(2) {
        assert!(
            world.prove_edge(&w[0], &w[1], &mut scratch).is_free(),
            "the polyline must be free"
        );
    }
    assert!(
        !prove_trajectory(&world, &raw).is_free(),
        "the raw smoothed curve must collide"
    );

    for method in Method::ALL {
        let smoothed = smooth_proven(&world, &polyline, &options(method)).expect("smooths");
        assert!(
            prove_trajectory(&world, &smoothed.trajectory).is_free(),
            "{method:?}"
        );
        let inserted = smoothed.inserted;
        if method == Method::MinJerk {
            assert!(inserted > 0, "min-jerk needed no insertion");
        }
        assert_eq!(smoothed.waypoints.len(), polyline.len() + inserted);
        // Every original waypoint is still passed through.
        for p in &polyline {
            assert!(smoothed.waypoints.contains(p));
        }
    }
}

#[test]
fn every_plan_trajectory_starts_and_ends_at_rest_at_start_and_goal() {
    for (name, _) in BUILTIN_SCENES {
        let scene = builtin_scene(name).unwrap();
        let planned = scene.plan().expect("solves");
        let traj = &planned.smoothed.trajectory;
        let samples = traj.sample(scene.trajectory.dt).unwrap();
        let (first, last) = (&samples[0], samples.last().unwrap());
        assert_eq!(first.t, 0.0);
        assert!((last.t - traj.duration()).abs() < 1e-12);
        for (a, b) in first.q.iter().zip(&scene.start) {
            assert!((a - b).abs() < 1e-9, "{name}: start");
        }
        for (a, b) in last.q.iter().zip(&planned.goal) {
            assert!((a - b).abs() < 1e-9, "{name}: goal");
        }
        for v in first
            .qd
            .iter()
            .chain(&first.qdd)
            .chain(&last.qd)
            .chain(&last.qdd)
        {
            assert!(v.abs() < 1e-9, "{name}: not at rest");
        }
        // Limits of [trajectory] hold between samples (guaranteed bounds).
        let vb = traj.derivative_bound(1);
        assert!(
            vb.iter()
                .all(|v| *v <= scene.trajectory.v_max.largest() * (1.0 + 1e-9)),
            "{name}: {vb:?}"
        );
        let world = scene.collision_world();
        assert!(prove_trajectory(&world, traj).is_free(), "{name}");
    }
}

fn traj_command(request: &str) -> (Option<i32>, String, String) {
    let name = format!(
        "{:x}.json",
        request.len() * 7919 + request.bytes().map(u64::from).sum::<u64>() as usize
    );
    let path = binary::write(&common::scratch::scratch("traj"), &name, request);
    let out = binary::armviz(&["traj", &path], "");
    (out.code, out.stdout, out.stderr)
}

/// Each bad request exits 2 with one line containing its needle.
fn assert_refused_in_one_line(cases: &[(&str, &str)]) {
    for (request, needle) in cases {
        let (code, _, err) = traj_command(request);
        assert_eq!(code, Some(2), "{request}: {err}");
        assert!(
            err.contains(needle),
            "{request}: expected `{needle}` in {err}"
        );
        assert_eq!(err.trim().lines().count(), 1);
    }
}

#[test]
fn traj_requests_follow_the_contract_and_bad_ones_exit_2() {
    let (code, out, err) = traj_command(
        r#"{"waypoints": [[0,0],[1,0.5],[2,0]], "durations": [1,1.5], "method": "min-jerk", "dt": 0.1}"#,
    );
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 26, "0 to 2.5 s every 0.1 s, end included");
    assert_eq!(samples[25]["t"].as_f64(), Some(2.5));
    assert_eq!(samples[25]["q"][0].as_f64(), Some(2.0));
    assert_refused_in_one_line(&[
        (
            r#"{"waypoints": [[0],[1]], "durations": [0], "dt": 0.1}"#,
            "durations[0] = 0 must be > 0",
        ),
        (
            r#"{"waypoints": [[0],[1],[2]], "durations": [1], "dt": 0.1}"#,
            "durations has 1 values, expected 2",
        ),
        (
            r#"{"waypoints": [[0],[1, 2]], "durations": [1], "dt": 0.1}"#,
            "waypoints[1]",
        ),
        (
            r#"{"waypoints": [[0],[NaN]], "durations": [1], "dt": 0.1}"#,
            "expected value",
        ),
        (
            r#"{"waypoints": [[0],[1]], "durations": [1], "dt": 0.0}"#,
            "dt = 0 must be",
        ),
        (
            r#"{"waypoints": [[0],[1]], "durations": [1], "dt": 0.1, "method": "spline"}"#,
            "unknown method `spline`",
        ),
        // Keys for another kind of move, once ignored without a word.
        (
            r#"{"waypoints": [[0],[1]], "durations": [1], "dt": 0.1, "linear_speed": -5}"#,
            "`linear_speed` applies to `poses` only",
        ),
        (
            r#"{"poses": [{"position": [0.4, 0.1, 0.5], "rotation": [[1,0,0],[0,1,0],[0,0,1]]},
                         {"position": [0.4, 0.2, 0.5], "rotation": [[1,0,0],[0,1,0],[0,0,1]]}],
                "dt": 0.1, "method": "foo"}"#,
            "`method` applies to `waypoints` only",
        ),
        (
            r#"{"poses": [{"position": [0.4, 0.1, 0.5], "rotation": [[1,0,0],[0,1,0],[0,0,1]]},
                         {"position": [0.4, 0.2, 0.5], "rotation": [[1,0,0],[0,1,0],[0,0,1]]}],
                "durations": [1], "dt": 0.1, "angular_speed": 2}"#,
            "`angular_speed` applies to a move between two poses without `durations` only",
        ),
        // A scene file's bounds on angles and rates (waypoints of 1e307 wrote a null jerk).
        (
            r#"{"waypoints": [[0],[1e307]], "durations": [1], "dt": 0.1}"#,
            "waypoints[1][0] = 1e307 is out of range (|x| <= 10000)",
        ),
        (
            r#"{"waypoints": [[0],[1]], "durations": [1], "dt": 0.1, "end_jerk": [1e20]}"#,
            "end_jerk[0] = 1e20 is out of range (|x| <= 10000)",
        ),
        // A joint limit on a Cartesian move is refused as such, not counted against joints.
        (
            r#"{"poses": [{"position": [0.4, 0.1, 0.5], "rotation": [[1,0,0],[0,1,0],[0,0,1]]},
                         {"position": [0.4, 0.2, 0.5], "rotation": [[1,0,0],[0,1,0],[0,0,1]]}],
                "dt": 0.1, "v_max": [1, 2]}"#,
            "`v_max` applies to `waypoints` only",
        ),
        // A scene file's bound on rates (1e300 came out as an infeasible limit).
        (
            r#"{"waypoints": [[0],[1]], "dt": 0.1, "method": "time-optimal",
                "v_max": 1e300, "a_max": 1}"#,
            "v_max = 1e300 is out of range (<= 10000)",
        ),
        // One [lo, hi] per joint, counted as such.
        (
            r#"{"waypoints": [[0,0],[1,1]], "durations": [1], "dt": 0.1, "method": "min-snap",
                "position_limits": [[-5, 5]]}"#,
            "position limits has 1 values, expected 2",
        ),
    ]);
    let (code, _, err) = traj_command(
        r#"{"waypoints": [[0],[3]], "durations": [1], "method": "min-snap", "v_max": 0.5, "dt": 0.1}"#,
    );
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("velocity limit 0.5 rad/s on joint 0 infeasible"),
        "{err}"
    );
}

#[test]
fn time_optimal_requests_take_the_trapezoid_time_and_refuse_what_they_cannot_do() {
    // One straight segment: joint 0 moves 1 rad (joint 1 0.5 rad) under v 1 rad/s, a 2 rad/s²:
    // a trapezoid of 1/v + v/a = 1.5 s, joint 0 being the slower.
    let (code, out, err) = traj_command(
        r#"{"waypoints": [[0,0],[1,0.5]], "method": "time-optimal", "v_max": 1, "a_max": 2, "dt": 0.001}"#,
    );
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let durations = v["durations"].as_array().unwrap();
    assert_eq!(durations.len(), 1, "one waypoint-to-waypoint time");
    let total = durations[0].as_f64().unwrap();
    assert!((1.5..1.5 * 1.005).contains(&total), "{total}");
    let samples = v["samples"].as_array().unwrap();
    let peak = |key: &str| {
        samples
            .iter()
            .map(|s| s[key][0].as_f64().unwrap().abs())
            .fold(0.0, f64::max)
    };
    // Both limits reached, neither exceeded.
    assert!((0.99..=1.0).contains(&peak("qd")), "{}", peak("qd"));
    assert!((1.98..=2.0).contains(&peak("qdd")), "{}", peak("qdd"));
    // Per-joint limits, joint 1 at 0.25 rad/s: along the segment the path fraction σ has
    // σ̇ <= min(1 / 1, 0.25 / 0.5) = 0.5 and σ̈ <= min(2 / 1, 2 / 0.5) = 2, so the trapezoid
    // takes 1 / 0.5 + 0.5 / 2 = 2.25 s.
    let (code, out, err) = traj_command(
        r#"{"waypoints": [[0,0],[1,0.5]], "method": "time-optimal", "v_max": [1, 0.25], "a_max": 2, "dt": 0.01}"#,
    );
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let total = v["durations"][0].as_f64().unwrap();
    assert!((2.25..2.25 * 1.005).contains(&total), "{total}");
    // A jerk limit: continuous accelerations, within it, and slower than without.
    let (code, out, err) = traj_command(
        r#"{"waypoints": [[0,0],[1,0.5]], "method": "time-optimal", "v_max": 1, "a_max": 2, "j_max": 10, "dt": 0.001}"#,
    );
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let samples = v["samples"].as_array().unwrap();
    let jerk = samples
        .iter()
        .map(|s| s["jerk"][0].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(jerk <= 10.0 && jerk > 5.0, "{jerk}");
    let total = v["durations"][0].as_f64().unwrap();
    assert!(total > 1.5 * 1.005, "{total}");
    assert_refused_in_one_line(&[
        (
            r#"{"waypoints": [[0],[1]], "method": "time-optimal", "dt": 0.1}"#,
            "time-optimal needs `v_max` and `a_max`",
        ),
        (
            r#"{"waypoints": [[0],[1]], "method": "min-jerk", "durations": [1], "j_max": 5, "dt": 0.1}"#,
            "j_max is a time-optimal limit",
        ),
        (
            r#"{"waypoints": [[0,0],[1,1]], "method": "time-optimal", "v_max": [1], "a_max": 1, "dt": 0.1}"#,
            "v_max has 1 values, the waypoints have 2 joints",
        ),
        (
            r#"{"waypoints": [[0,0],[1,1]], "method": "time-optimal", "v_max": [1, -1], "a_max": 1, "dt": 0.1}"#,
            "v_max[1] = -1 must be a finite number > 0",
        ),
        (
            r#"{"waypoints": [[0],[1]], "method": "time-optimal", "v_max": 1, "a_max": 1, "end_acceleration": [1], "dt": 0.1}"#,
            "time-optimal cannot prescribe end accelerations",
        ),
    ]);
}
