//! Regressions: inputs that once crashed or exhausted memory, one test each.

mod common;

use armviz::traj::{EndConditions, MAX_SAMPLES, Method, TrajError};

/// A 10 KB `armviz traj` request of 1000 joints at dt = 2 µs asked for 5·10^5 samples of 1000
/// joints (16 GB) and aborted on allocation failure; the sample limit now scales with the
/// joint count (6·10^6 values), so it is refused before anything is allocated.
#[test]
fn many_joints_at_a_tiny_dt_are_refused_before_allocating() {
    let waypoints = [vec![0.0; 1000], vec![1.0; 1000]];
    for method in Method::ALL {
        let traj = method
            .build(&waypoints, &[1.0], &EndConditions::default())
            .expect("a valid trajectory");
        match traj.sample(2e-6) {
            Err(TrajError::TooManySamples { max, .. }) => assert_eq!(max, 6000),
            other => panic!(
                "{}: expected TooManySamples, got {:?}",
                method.name(),
                other.map(|s| s.len())
            ),
        }
        let samples = traj
            .sample(2e-4)
            .expect("5001 samples of 1000 joints are allowed");
        assert_eq!(samples.len(), 5001);
    }
    // Up to six joints keep the documented 10^6 samples; seven get 6·10^6 / 7.
    let refused_max = |dof: usize, dt: f64| {
        let w = [vec![0.0; dof], vec![1.0; dof]];
        let traj = Method::MinJerk
            .build(&w, &[1.0], &EndConditions::default())
            .expect("valid");
        match traj.sample(dt) {
            Err(TrajError::TooManySamples { max, .. }) => Some(max),
            _ => None,
        }
    };
    assert_eq!(refused_max(6, 1e-6), Some(MAX_SAMPLES));
    assert_eq!(refused_max(7, 1.0 / 900_000.0), Some(857_142));
}

/// Fuzzing `armviz traj` found a 2 s trajectory sampled at dt = 4.4e116 s answered with one
/// sample, at t = 2 s: time 0 was lost whenever duration / dt rounded to 0 (within 1e-9).
/// Both ends are sampled.
#[test]
fn a_dt_beyond_the_duration_still_samples_both_ends() {
    use armviz::scene::builtin_scene;
    assert_eq!(
        armviz::traj::sample_times(2.0, 4.4e116).expect("valid"),
        [0.0, 2.0]
    );
    assert_eq!(
        armviz::traj::sample_times(2.0, 3.0).expect("valid"),
        [0.0, 2.0]
    );
    assert_eq!(armviz::traj::sample_times(0.0, 3.0).expect("valid"), [0.0]);
    let request = r#"{"waypoints": [[0,0],[1,0.5],[2,0]], "durations": [1,1],
        "method": "min-jerk", "dt": 4.4e116}"#;
    let scene = builtin_scene("seed").expect("built in");
    let answer = armviz::cli::traj_answer(request, &scene, MAX_SAMPLES).expect("an answer");
    let answer: serde_json::Value = serde_json::from_str(&answer).expect("JSON");
    let samples = answer["samples"].as_array().expect("samples");
    let field = |i: usize, key: &str| samples[i][key].clone();
    assert_eq!(samples.len(), 2);
    assert_eq!(field(0, "t"), 0.0);
    assert_eq!(field(0, "q"), serde_json::json!([0.0, 0.0]));
    assert_eq!(field(1, "t"), 2.0);
    assert_eq!(field(1, "q"), serde_json::json!([2.0, 0.0]));
}

/// Random scene 273 of `tests/random_scenes.rs` (RRT-Connect, min-snap): after three
/// insertion rounds the min-snap QP over durations 0.15–4.3 s stopped at clarabel's iteration
/// limit and `Scene::plan` failed with "QP solver failed on joint 0: MaxIterations" although
/// the path was proven. Smoothing now falls back to min-jerk (and, should that fail too, to
/// stopping at each waypoint), and says which method it used.
#[test]
fn a_stalled_min_snap_qp_falls_back_to_min_jerk() {
    use armviz::collision::{CollisionWorld, balls};
    use armviz::scene::builtin_robot;
    use armviz::traj::{SmoothingOptions, allocate_durations, min_snap, smooth_proven};
    // The QP that stalled: the shortened path of scene 273 after three rounds of insertion.
    let path = scene_273_path();
    let v = vec![1.0; 6];
    let a = vec![2.0; 6];
    let durations = allocate_durations(&path, &v, &a, 1e-3).expect("durations");
    let stalled = min_snap(
        &path,
        &durations,
        &EndConditions::default(),
        &Default::default(),
    );
    assert!(
        matches!(stalled, Err(TrajError::Solver { .. })),
        "the QP solves now: {:?}",
        stalled.map(|t| t.duration())
    );
    // With no obstacles, smoothing the same polyline must still return a trajectory.
    let world = CollisionWorld::new(builtin_robot(), balls(&[]), &[], 0.01);
    let options = SmoothingOptions {
        method: Method::MinSnap,
        v_max: v,
        a_max: a,
        j_max: None,
        max_rounds: armviz::scene::SMOOTHING_ROUNDS,
    };
    let smoothed = smooth_proven(&world, &path, &options).expect("a fallback trajectory");
    assert_eq!(smoothed.method, Method::MinJerk);
    assert!(
        !smoothed.stops_at_waypoints,
        "min-jerk needs no stops without obstacles"
    );
    let start = smoothed.trajectory.eval(0.0);
    assert!(
        start
            .q
            .iter()
            .zip(&path[0])
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
    assert!(start.qd.iter().chain(&start.qdd).all(|v| v.abs() < 1e-9));
    let end = smoothed.trajectory.eval(smoothed.trajectory.duration());
    let goal = &path[path.len() - 1];
    assert!(end.q.iter().zip(goal).all(|(a, b)| (a - b).abs() < 1e-12));
    assert!(end.qd.iter().chain(&end.qdd).all(|v| v.abs() < 1e-9));
}

/// The waypoints of scene 273 (rrt-connect, seed 274) after three rounds of insertion.
fn scene_273_path() -> Vec<Vec<f64>> {
    vec![
        vec![
            -2.4822582181543877,
            -3.1025032153934364,
            -2.77300140998379,
            2.575011687690164,
            3.06013551626017,
            -1.5078756874054762,
        ],
        vec![
            1.0993754971421767,
            0.7173299160252042,
            -1.5797563393872067,
            1.910240748477483,
            1.3244304987016147,
            -1.2747226706860113,
        ],
        vec![
            1.140449196874925,
            0.7613065983316679,
            -1.5662850708818525,
            1.9029011967624991,
            1.3048375736796,
            -1.2722386202228546,
        ],
        vec![
            1.1609860467412993,
            0.7832949394848998,
            -1.5595494366291756,
            1.8992314209050072,
            1.2950411111685929,
            -1.2709965949912763,
        ],
        vec![
            1.1712544716744864,
            0.7942891100615157,
            -1.556181619502837,
            1.8973965329762612,
            1.2901428799130892,
            -1.270375582375487,
        ],
        vec![
            1.1815228966076736,
            0.8052832806381316,
            -1.5528138023764986,
            1.8955616450475152,
            1.2852446486575855,
            -1.269754569759698,
        ],
        vec![
            2.3726748806800453,
            2.293885695158896,
            -1.5600689398333014,
            1.959709201451018,
            0.8223809337753412,
            -1.3565631299531038,
        ],
        vec![
            2.720015842501804,
            3.1045160637040463,
            -2.531986842433064,
            2.314170963360817,
            0.3058687190294558,
            -1.507293726546284,
        ],
    ]
}

/// Runs the binary with `stdin`; returns the exit code and stderr.
fn armviz(args: &[&str], stdin: &str) -> (Option<i32>, String) {
    let out = common::binary::armviz(args, stdin);
    (out.code, out.stderr)
}

fn scratch_file(name: &str, text: &str) -> String {
    common::binary::write(&common::scratch::scratch("regressions"), name, text)
}

/// Found by the `jsonl` and `traj_request` fuzz targets: serde's "unknown field" message
/// quotes the key, and a JSON `\n` escape in it printed a two-line error. The same held for
/// a scene's planner name, method name or scene name (TOML escapes). Every failure is one
/// line (README, "Commands"): line breaks are now escaped.
#[test]
fn messages_quoting_user_text_stay_one_line() {
    let one_line = |(code, err): (Option<i32>, String), needle: &str| {
        assert_eq!(code, Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
        assert!(err.contains(needle), "expected `{needle}` in {err:?}");
    };
    one_line(
        armviz(&["check"], "{\"clear\\nce\":1}\n"),
        "unknown field `clear\\nce`",
    );
    let request = scratch_file(
        "request.json",
        "{\"waypoints\":[[0],[1]],\"durations\":[1],\"dt\":0.1,\"meth\\nod\":1}",
    );
    one_line(armviz(&["traj", &request], ""), "unknown field `meth\\nod`");
    let request = scratch_file(
        "method.json",
        "{\"waypoints\":[[0],[1]],\"durations\":[1],\"dt\":0.1,\"method\":\"min\\njerk\"}",
    );
    one_line(
        armviz(&["traj", &request], ""),
        "unknown method `min\\njerk`",
    );
    let scene = scratch_file("planner.toml", "[planner]\nalgorithm = \"rrt\\nx\"\n");
    one_line(
        armviz(&["plan", &scene], ""),
        "planner.algorithm: unknown planner `rrt\\nx`",
    );
    let scene = scratch_file("name.toml", "name = \"two\\nlines\"\n");
    one_line(
        armviz(&["plan", &scene], ""),
        "scene `two\\nlines` has no [goal]",
    );
}

/// The random-edit GUI test showed `a = -1e300` reported with its 301 digits spelled out;
/// messages now write such numbers in exponent notation (ordinary ones as typed).
#[test]
fn huge_and_tiny_numbers_are_written_in_exponent_notation() {
    use armviz::scene::{Scene, builtin_scene_text};
    let seed = builtin_scene_text("seed").expect("built in");
    let error = |from: &str, to: &str| {
        let text = seed.replacen(from, to, 1);
        assert_ne!(text, seed, "`{from}` is in the seed scene");
        Scene::parse(&text, "edited.toml", None)
            .expect_err("invalid")
            .to_string()
    };
    let message = error("radius = 0.10", "radius = -1e300");
    assert!(message.contains("1e300 is out of range"), "{message}");
    let message = error("radius = 0.10", "radius = -1e-300");
    assert!(message.contains("must be > 0, got -1e-300"), "{message}");
    let message = error("radius = 0.10", "radius = -0.25");
    assert!(message.contains("must be > 0, got -0.25"), "{message}");
}

/// A 20 s RRT* budget was refused (`planner.time_budget_ms: 20000 is out of range (|x| <=
/// 10000)`): every positive number shared the 10⁴ m bound of lengths. Durations now have their
/// own (a day), as angles, rates and lengths have theirs.
#[test]
fn a_twenty_second_time_budget_loads() {
    use armviz::scene::{Scene, builtin_scene_text};
    let seed = builtin_scene_text("seed").expect("built in");
    let with_budget = |ms: &str| {
        let text = seed.replacen(
            "seed = 1\n",
            &format!("seed = 1\ntime_budget_ms = {ms}\n"),
            1,
        );
        assert_ne!(text, seed, "the seed scene has `seed = 1`");
        Scene::parse(&text, "budget.toml", None)
    };
    let scene = with_budget("20000").expect("a 20 s budget is valid");
    assert_eq!(scene.planner.time_budget_ms, Some(20_000.0));
    let day = with_budget("86400000").expect("a day is the longest budget");
    assert_eq!(day.planner.time_budget_ms, Some(86_400_000.0));
    let message = with_budget("1e9").expect_err("past a day").to_string();
    assert!(
        message.contains("budget.toml:33: planner.time_budget_ms: 1000000000 is out of range"),
        "{message}"
    );
    // Lengths keep theirs.
    let text = seed.replacen("clearance = 0.01", "clearance = 20000", 1);
    let message = Scene::parse(&text, "far.toml", None)
        .expect_err("a 20 km clearance")
        .to_string();
    assert!(
        message.contains("far.toml:4: clearance: 20000 is out of range (|x| <= 10000)"),
        "{message}"
    );
}

/// Fuzzing the robot TOML found an 8-joint arm whose joints span up to 10⁴ rad: IK listed
/// every 2π-shift of every solution, 4 per joint, 4⁸ per solution (48 128 solutions, seconds
/// of work; more joints would exhaust memory). Shifts are now the nearest to the reference,
/// at most 64 variants per solution, the nearest always among them.
#[test]
fn joints_spanning_many_turns_do_not_multiply_ik_solutions() {
    use armviz::robot::ik::{NumericIkOptions, pose_error};
    use armviz::robot::solve_ik;
    use armviz::scene::parse_robot;
    let mut text = String::from("name = \"wide\"\nconvention = \"modified\"\n");
    for j in 0..8 {
        let alpha = if j % 2 == 0 {
            -std::f64::consts::FRAC_PI_2
        } else {
            std::f64::consts::FRAC_PI_2
        };
        text.push_str(&format!(
            "[[links]]\nalpha = {alpha}\na = 0.0\nd = 0.15\noffset = 0.0\nlimits = [-4.0, 9987.0]\n"
        ));
    }
    let robot = parse_robot(&text, "wide.toml").expect("a valid robot");
    let q: Vec<f64> = vec![0.3, -0.2, 0.4, 0.1, -0.5, 0.2, 0.3, -0.1];
    let target = robot.tool_pose(&q);
    let near = vec![100.0; 8];
    let solutions = solve_ik(&robot, &target, &near);
    let starts = NumericIkOptions::default().restarts + 1;
    assert!(!solutions.is_empty());
    assert!(
        solutions.len() <= 64 * starts,
        "{} solutions",
        solutions.len()
    );
    for s in &solutions {
        assert!(robot.within_limits(s));
        let (p, r) = pose_error(&robot, s, &target);
        assert!(p.norm() <= 1e-9 && r.norm() <= 1e-9);
    }
    // The solution nearest the reference is shifted next to it: each joint within half a turn.
    let nearest = &solutions[0];
    assert!(
        nearest
            .iter()
            .all(|v| (v - 100.0).abs() <= std::f64::consts::PI + 1e-9),
        "{nearest:?}"
    );
}

/// Found by an adversarial run (issue "time-optimal trajectories", item 5; the balls-only
/// model, as there the start is below the floor): a 7 mm ball beside a link at the middle of a
/// straight edge made shortcutting leave a waypoint 8.5e-6 rad from the start. Its segment got 4 ms, a jerk of 1218 rad/s³, and at dt = 10 ms the samples' qdd
/// no longer agreed with qd. Now every segment lasts at least `MIN_SEGMENT_DURATION` and the
/// samples are consistent.
#[test]
fn waypoints_a_hair_apart_get_no_needle_thin_segment() {
    let text = r#"
name = "adversary"
clearance = 0.01
[[obstacles]]
center = [0.305799035170666, -0.5225614632648274, -0.06414188410815154]
radius = 0.007220475807902422
[start]
q = [2.10013423200564, 2.003306954923425, -1.4883758539397398, 0.783078049262155, -0.21501055831007365, -0.6888735369905294]
[goal]
q = [2.3771331501151174, 2.3198518089118934, -0.9384718898327522, 0.3669674255836321, 0.30788624939399134, -0.6727509858458016]
[planner]
algorithm = "rrt-connect"
seed = 1
[world]
floor = false
self_collision = false
"#;
    let scene = armviz::scene::Scene::parse(text, "adversary.toml", None).expect("valid");
    let planned = scene.plan().expect("solvable");
    let traj = &planned.smoothed.trajectory;
    for h in traj.durations() {
        assert!(*h >= armviz::traj::MIN_SEGMENT_DURATION, "{h} s segment");
    }
    let dt = scene.trajectory.dt;
    let samples = traj.sample(dt).expect("samples");
    let peak_jerk = samples
        .iter()
        .flat_map(|s| s.jerk.iter())
        .fold(0.0_f64, |m, j| m.max(j.abs()));
    assert!(peak_jerk < 100.0, "peak jerk {peak_jerk} rad/s³");
    // Between samples qd changes by qdd·dt up to jerk·dt²/2 (Taylor); twice the sampled
    // peak jerk allows for a peak between samples.
    for pair in samples.windows(2) {
        let h = pair[1].t - pair[0].t;
        for j in 0..traj.dof() {
            let predicted = pair[0].qdd[j] * h;
            let actual = pair[1].qd[j] - pair[0].qd[j];
            assert!(
                (predicted - actual).abs() <= peak_jerk * h * h + 1e-12,
                "t = {}: joint {j} qd changed {actual}, qdd predicts {predicted}",
                pair[0].t
            );
        }
    }
}
