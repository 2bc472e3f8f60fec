//! Time-optimal retiming against references written here: the closed-form trapezoid on one
//! straight joint-space segment, its sum over segments that stop at corners, and a
//! brute-force phase-plane integration on a curved path; limits at and between samples;
//! the retimed trajectory stays on the curve.

use armviz::traj::{
    EndConditions, PiecewisePoly, RetimeLimits, RetimeOptions, Retimed, TrajError, min_jerk, retime,
};

fn limits(v_max: &[f64], a_max: &[f64]) -> RetimeLimits {
    RetimeLimits {
        v_max: v_max.to_vec(),
        a_max: a_max.to_vec(),
    }
}

fn rest_to_rest(a: &[f64], b: &[f64], duration: f64) -> PiecewisePoly {
    min_jerk(&[a, b], &[duration], &EndConditions::default()).expect("two waypoints")
}

/// The fastest rest-to-rest motion along the straight segment a -> b: with the path
/// fraction σ in [0, 1], joint j moves d_j σ, so σ̇ <= V = min v_j / |d_j| and
/// |σ̈| <= A = min a_j / |d_j|: a trapezoid in σ, or a triangle when 1 <= V² / A.
fn trapezoid_duration(a: &[f64], b: &[f64], v_max: &[f64], a_max: &[f64]) -> f64 {
    let (mut v, mut acc) = (f64::INFINITY, f64::INFINITY);
    for j in 0..a.len() {
        let d = (b[j] - a[j]).abs();
        if d > 0.0 {
            v = v.min(v_max[j] / d);
            acc = acc.min(a_max[j] / d);
        }
    }
    if v * v >= acc {
        2.0 / acc.sqrt()
    } else {
        1.0 / v + v / acc
    }
}

/// A guaranteed bound of |d^order q_j / dt^order| over one piece: the Bernstein bound, or
/// where that is not tight enough, the largest of dense samples plus the linear
/// interpolation error between them, spacing² / 8 times the Bernstein bound of the
/// derivative two orders up.
fn piece_peak(traj: &PiecewisePoly, piece: usize, order: usize, j: usize, limit: f64) -> f64 {
    let hull = traj.piece_derivative_bound(piece, order)[j];
    if hull <= limit {
        return hull;
    }
    let (h, samples) = (traj.durations()[piece], 4096);
    let sampled = (0..=samples)
        .map(|m| traj.piece_derivative(piece, h * m as f64 / samples as f64, order)[j].abs())
        .fold(0.0, f64::max);
    let curvature = traj.piece_derivative_bound(piece, order + 2)[j];
    hull.min(sampled + (h / samples as f64).powi(2) / 8.0 * curvature)
}

/// Largest ratio |qd| / v_max and |qdd| / a_max over samples every `dt`, and over every
/// piece's guaranteed bound.
fn peak_ratios(traj: &PiecewisePoly, v_max: &[f64], a_max: &[f64], dt: f64) -> (f64, f64) {
    let mut sampled = 0.0_f64;
    for s in traj.sample(dt).expect("sampling") {
        for j in 0..traj.dof() {
            sampled = sampled
                .max(s.qd[j].abs() / v_max[j])
                .max(s.qdd[j].abs() / a_max[j]);
        }
    }
    let mut bounded = 0.0_f64;
    for piece in 0..traj.durations().len() {
        for j in 0..traj.dof() {
            bounded = bounded
                .max(piece_peak(traj, piece, 1, j, v_max[j]) / v_max[j])
                .max(piece_peak(traj, piece, 2, j, a_max[j]) / a_max[j]);
        }
    }
    (sampled, bounded)
}

fn assert_within_limits(r: &Retimed, v_max: &[f64], a_max: &[f64]) {
    let (sampled, bounded) = peak_ratios(&r.trajectory, v_max, a_max, 1e-4);
    assert!(sampled <= 1.0 && bounded <= 1.0, "{sampled} {bounded}");
    // Time-optimal: some limit is reached.
    assert!(sampled > 0.999, "{sampled}");
}

/// From, to, v_max, a_max.
type SegmentCase<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a [f64]);

#[test]
fn one_straight_segment_takes_the_trapezoid_time() {
    let cases: [SegmentCase; 4] = [
        // Long move: trapezoid, joint 0 limits both.
        (&[0.0, 0.0], &[3.0, 1.0], &[1.0, 1.0], &[2.0, 2.0]),
        // Short move: triangle.
        (&[0.0, 0.0], &[0.3, -0.2], &[1.0, 1.0], &[2.0, 2.0]),
        // Joint 1 limits the speed, joint 0 the acceleration.
        (&[0.0, 1.0], &[2.0, -1.5], &[3.0, 0.8], &[1.0, 4.0]),
        // Six joints, one of them still.
        (
            &[0.1, -0.4, 1.0, 0.0, 0.3, 2.0],
            &[1.3, 0.9, -0.2, 0.0, -0.9, 2.5],
            &[1.0, 0.8, 1.2, 1.0, 2.0, 0.5],
            &[2.0, 1.5, 3.0, 1.0, 2.5, 2.0],
        ),
    ];
    for (a, b, v_max, a_max) in cases {
        // The curve's own duration is irrelevant: only its shape counts.
        for curve_time in [0.7, 4.0] {
            let curve = rest_to_rest(a, b, curve_time);
            let r = retime(&curve, &limits(v_max, a_max), &RetimeOptions::default()).unwrap();
            let optimum = trapezoid_duration(a, b, v_max, a_max);
            let ratio = r.duration() / optimum;
            assert!(
                (1.0 - 1e-6..1.003).contains(&ratio),
                "{a:?} -> {b:?}: {} vs {optimum}",
                r.duration()
            );
            assert_eq!(r.duration_before, curve_time);
            assert_within_limits(&r, v_max, a_max);
        }
    }
}

#[test]
fn segments_stopping_at_corners_take_the_sum_of_trapezoids() {
    let w = [
        vec![0.0, 0.0, 0.0],
        vec![1.5, 0.5, -0.2],
        vec![1.5, -0.7, 0.4],
        vec![0.2, 0.1, 0.1],
    ];
    let (v_max, a_max) = ([1.0, 0.7, 1.5], [2.0, 1.0, 3.0]);
    let segments: Vec<PiecewisePoly> = w
        .windows(2)
        .zip([1.0, 0.4, 2.5])
        .map(|(pair, h)| rest_to_rest(&pair[0], &pair[1], h))
        .collect();
    let curve = PiecewisePoly::concatenate(&segments).unwrap();
    let r = retime(&curve, &limits(&v_max, &a_max), &RetimeOptions::default()).unwrap();
    let each: Vec<f64> = w
        .windows(2)
        .map(|pair| trapezoid_duration(&pair[0], &pair[1], &v_max, &a_max))
        .collect();
    for (got, want) in r.break_durations().iter().zip(&each) {
        assert!(
            (1.0 - 1e-6..1.003).contains(&(got / want)),
            "{got} vs {want}"
        );
    }
    let total: f64 = each.iter().sum();
    assert!((1.0 - 1e-6..1.003).contains(&(r.duration() / total)));
    assert_eq!(r.break_times.len(), 4);
    assert_eq!(*r.break_times.last().unwrap(), r.duration());
    // It stops at every corner.
    for &t in &r.break_times {
        assert!(r.trajectory.derivative(t, 1).iter().all(|v| v.abs() < 1e-9));
        assert!((r.time_at(curve.breaks()[1]) - r.break_times[1]).abs() < 1e-9);
    }
    assert_within_limits(&r, &v_max, &a_max);
}

/// The curved 2-joint path of the phase-plane test: min-jerk through four waypoints.
fn curved_path() -> PiecewisePoly {
    let w = [[0.0, 0.0], [1.0, 0.8], [1.6, -0.3], [0.5, -1.0]];
    min_jerk(&w, &[1.0, 1.2, 0.9], &EndConditions::default()).unwrap()
}

/// The time-optimal duration along `curve` by brute force on `steps` equal steps of u:
/// the maximum velocity curve, a backward integration of the largest deceleration from the
/// end (each point as fast as still lets it brake to the next), then a forward integration
/// of the largest acceleration below it. Constraints are checked at the steps only.
fn phase_plane_duration(curve: &PiecewisePoly, v_max: &[f64], a_max: &[f64], steps: usize) -> f64 {
    let du = curve.duration() / steps as f64;
    let at: Vec<(Vec<f64>, Vec<f64>)> = (0..=steps)
        .map(|k| {
            let u = (k as f64 * du).min(curve.duration());
            (curve.derivative(u, 1), curve.derivative(u, 2))
        })
        .collect();
    // The range of ü allowed at step k with u̇² = x.
    let controls = |k: usize, x: f64| -> (f64, f64) {
        let (d1, d2) = &at[k];
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for j in 0..d1.len() {
            let (p, c) = (d1[j], d2[j] * x);
            if p != 0.0 {
                let (a, b) = ((-a_max[j] - c) / p, (a_max[j] - c) / p);
                lo = lo.max(a.min(b));
                hi = hi.min(a.max(b));
            } else if c.abs() > a_max[j] {
                return (1.0, -1.0);
            }
        }
        (lo, hi)
    };
    // The largest x in [0, top] with `ok(x)`, for `ok` true on an interval from 0.
    let largest = |top: f64, ok: &dyn Fn(f64) -> bool| -> f64 {
        if ok(top) {
            return top;
        }
        let (mut lo, mut hi) = (0.0, top);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if ok(mid) { lo = mid } else { hi = mid }
        }
        lo
    };
    let mvc: Vec<f64> = (0..=steps)
        .map(|k| {
            let speed = (0..v_max.len())
                .map(|j| (v_max[j] / at[k].0[j].abs()).powi(2))
                .fold(1e12, f64::min);
            largest(speed, &|x| {
                let (lo, hi) = controls(k, x);
                lo <= hi
            })
        })
        .collect();
    let mut backward = vec![0.0; steps + 1];
    for k in (0..steps).rev() {
        let next = backward[k + 1];
        backward[k] = largest(mvc[k], &|x| {
            let (lo, hi) = controls(k, x);
            lo <= hi && x + 2.0 * du * lo <= next
        });
    }
    let mut x = 0.0;
    let mut time = 0.0;
    for k in 0..steps {
        let (_, hi) = controls(k, x);
        let next = (x + 2.0 * du * hi).min(backward[k + 1]).max(0.0);
        time += 2.0 * du / (x.sqrt() + next.sqrt());
        x = next;
    }
    time
}

#[test]
fn a_curved_path_agrees_with_brute_force_phase_plane_integration() {
    let curve = curved_path();
    let (v_max, a_max) = ([1.0, 0.8], [2.0, 1.5]);
    let reference = phase_plane_duration(&curve, &v_max, &a_max, 200_000);
    let r = retime(&curve, &limits(&v_max, &a_max), &RetimeOptions::default()).unwrap();
    let ratio = r.duration() / reference;
    assert!(
        (0.999..1.003).contains(&ratio),
        "{} vs {reference}",
        r.duration()
    );
    // A coarse grid is slower, never faster, and still within limits.
    let coarse = RetimeOptions {
        grid_intervals: 100,
        ..Default::default()
    };
    let c = retime(&curve, &limits(&v_max, &a_max), &coarse).unwrap();
    assert!(c.duration() > r.duration() && c.duration() < 1.05 * reference);
    assert_within_limits(&c, &v_max, &a_max);
    assert_within_limits(&r, &v_max, &a_max);
}

#[test]
fn the_retimed_trajectory_runs_through_the_curve() {
    let curve = curved_path();
    let r = retime(
        &curve,
        &limits(&[1.0, 0.8], &[2.0, 1.5]),
        &RetimeOptions::default(),
    )
    .unwrap();
    let mut last_u = 0.0;
    for s in r.trajectory.sample(1e-3).unwrap() {
        let u = r.time_law.eval(s.t).q[0];
        assert!(u >= last_u - 1e-12, "the path parameter never goes back");
        last_u = u;
        let on_curve = curve.eval(u).q;
        for (a, b) in s.q.iter().zip(&on_curve) {
            assert!((a - b).abs() < 1e-9, "t = {}: {a} vs {b}", s.t);
        }
        // Chain rule: q̇ = q'(u) u̇.
        let u_dot = r.time_law.eval(s.t).qd[0];
        for (a, b) in s.qd.iter().zip(curve.eval(u).qd) {
            assert!((a - b * u_dot).abs() < 1e-8);
        }
    }
    assert!((last_u - curve.duration()).abs() < 1e-12);
    let end = r.trajectory.eval(r.duration()).q;
    assert!(
        end.iter()
            .zip([0.5, -1.0])
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
    // Knots: the grid, from rest to rest.
    assert_eq!(
        r.knots.first().map(|k| (k.t, k.u, k.u_dot)),
        Some((0.0, 0.0, 0.0))
    );
    let last = r.knots.last().unwrap();
    assert!((last.t - r.duration()).abs() < 1e-12 && last.u_dot == 0.0);
}

#[test]
fn boundary_path_velocities_are_honoured_or_refused_by_joint() {
    // The curve leaves its start at q' = (0.5, 2) and comes to rest.
    let start = EndConditions {
        start_velocity: Some(vec![0.5, 2.0]),
        ..Default::default()
    };
    let curve = min_jerk(&[[0.0, 0.0], [1.0, 3.0]], &[2.0], &start).unwrap();
    let at = |u_dot: f64| RetimeOptions {
        start_path_velocity: u_dot,
        ..Default::default()
    };
    let lim = limits(&[1.0, 1.0], &[3.0, 3.0]);
    let r = retime(&curve, &lim, &at(0.4)).unwrap();
    let qd = r.trajectory.derivative(0.0, 1);
    assert!(
        (qd[0] - 0.2).abs() < 1e-9 && (qd[1] - 0.8).abs() < 1e-9,
        "{qd:?}"
    );
    assert_within_limits(&r, &[1.0, 1.0], &[3.0, 3.0]);
    match retime(&curve, &lim, &at(0.6)) {
        Err(TrajError::Infeasible { limit, joint, .. }) => {
            assert_eq!((limit.as_str(), joint), ("velocity limit 1 rad/s", 1));
        }
        other => panic!("{other:?}"),
    }
    // Fast but short: no way to brake before the end.
    let short = min_jerk(
        &[[0.0, 0.0], [0.05, 0.02]],
        &[0.1],
        &EndConditions {
            start_velocity: Some(vec![1.0, 0.1]),
            ..Default::default()
        },
    )
    .unwrap();
    match retime(&short, &limits(&[2.0, 2.0], &[1.0, 5.0]), &at(0.9)) {
        Err(e @ TrajError::Infeasible { .. }) => {
            let text = e.to_string();
            assert!(
                text.starts_with("acceleration limit 1 rad/s² on joint 0"),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_limits_and_still_paths_are_refused() {
    let curve = curved_path();
    let options = RetimeOptions::default();
    let e = retime(&curve, &limits(&[1.0, 0.0], &[1.0, 1.0]), &options).unwrap_err();
    assert_eq!(e.to_string(), "v_max[1] = 0 must be > 0");
    let e = retime(&curve, &limits(&[1.0, 1.0], &[f64::NAN, 1.0]), &options).unwrap_err();
    assert_eq!(e.to_string(), "a_max[0] = NaN must be finite");
    let e = retime(&curve, &limits(&[1.0], &[1.0, 1.0]), &options).unwrap_err();
    assert_eq!(e.to_string(), "v_max has 1 values, expected 2");
    let backwards = RetimeOptions {
        end_path_velocity: -1.0,
        ..Default::default()
    };
    assert!(matches!(
        retime(&curve, &limits(&[1.0, 1.0], &[1.0, 1.0]), &backwards),
        Err(TrajError::Invalid { .. })
    ));
    let still = rest_to_rest(&[0.3, 0.3], &[0.3, 0.3], 1.0);
    let e = retime(&still, &limits(&[1.0, 1.0], &[1.0, 1.0]), &options).unwrap_err();
    assert_eq!(
        e.to_string(),
        "path length = 0 must be > 0 (the curve never moves)"
    );
}

#[test]
fn repeated_waypoints_take_no_time() {
    let (a, b, c) = ([0.0, 0.0], [1.0, 0.5], [0.0, 1.0]);
    let parts = [
        rest_to_rest(&a, &b, 1.0),
        rest_to_rest(&b, &b, 0.5),
        rest_to_rest(&b, &c, 1.0),
    ];
    let curve = PiecewisePoly::concatenate(&parts).unwrap();
    let (v_max, a_max) = ([1.0, 1.0], [2.0, 2.0]);
    let r = retime(&curve, &limits(&v_max, &a_max), &RetimeOptions::default()).unwrap();
    let d = r.break_durations();
    assert_eq!(d[1], 0.0);
    let want = [
        trapezoid_duration(&a, &b, &v_max, &a_max),
        trapezoid_duration(&b, &c, &v_max, &a_max),
    ];
    assert!((1.0..1.003).contains(&(d[0] / want[0])) && (1.0..1.003).contains(&(d[2] / want[1])));
    assert_within_limits(&r, &v_max, &a_max);
}

/// The time-optimal method on every shipped scene: within 2% of the brute-force optimum along
/// the very curve it retimes, limits held at and between samples, faster than the curve's own
/// timing; with a jerk limit, jerk held too. Prints the before/after table of the README.
#[test]
fn every_shipped_scene_plans_time_optimal_within_2_percent_of_the_optimum() {
    use armviz::scene::{BUILTIN_SCENES, JointLimit, builtin_scene};
    use armviz::traj::Method;
    for (name, _) in BUILTIN_SCENES {
        let mut scene = builtin_scene(name).expect("built in");
        scene.trajectory.method = Method::TimeOptimal;
        let dof = scene.robot.dof();
        let (v_max, a_max) = (
            scene.trajectory.v_max.per_joint(dof),
            scene.trajectory.a_max.per_joint(dof),
        );
        let planned = scene.plan().unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let smoothed = &planned.smoothed;
        assert_eq!(smoothed.method, Method::TimeOptimal, "{name}");
        let retiming = smoothed.retiming.as_ref().expect("retimed");
        let curve = retiming.curve.as_ref().expect("the curve retimed");
        let duration = smoothed.trajectory.duration();
        let optimum = phase_plane_duration(curve, &v_max, &a_max, 100_000);
        let ratio = duration / optimum;
        assert!(
            (0.999..=1.02).contains(&ratio),
            "{name}: {duration} vs {optimum}"
        );
        assert!(duration < retiming.duration_before, "{name}");
        let total: f64 = smoothed.durations.iter().sum();
        assert!(
            (total - duration).abs() < 1e-9,
            "{name}: durations sum to {total}"
        );
        assert_eq!(smoothed.durations.len(), smoothed.waypoints.len() - 1);
        let (sampled, bounded) = peak_ratios(&smoothed.trajectory, &v_max, &a_max, 1e-3);
        assert!(
            sampled <= 1.0 && bounded <= 1.0,
            "{name}: {sampled} {bounded}"
        );
        assert!(sampled > 0.999, "{name}: a limit is reached ({sampled})");

        scene.trajectory.j_max = Some(JointLimit::Same(10.0));
        let jerky = scene
            .plan()
            .unwrap_or_else(|e| panic!("{name} with j_max: {e:?}"));
        let traj = &jerky.smoothed.trajectory;
        for piece in 0..traj.durations().len() {
            for j in 0..dof {
                assert!(
                    piece_peak(traj, piece, 3, j, 10.0) <= 10.0,
                    "{name}: jerk, joint {j}"
                );
            }
        }
        let (sampled, bounded) = peak_ratios(traj, &v_max, &a_max, 1e-3);
        assert!(
            sampled <= 1.0 && bounded <= 1.0,
            "{name} with j_max: {sampled} {bounded}"
        );
        println!(
            "{name}: {:.2} s before, {duration:.2} s time-optimal ({:.3} of the optimum), \
             {:.2} s with j_max 10",
            retiming.duration_before,
            ratio,
            traj.duration()
        );
    }
}
