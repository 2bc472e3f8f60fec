//! The trajectory request of `armviz traj` (joint waypoints or tool poses). `src/cli/traj.rs`
//! is private, so its request shape is copied here verbatim and each request runs the same
//! validation and library calls. No panic; an error is one line; a sampled trajectory runs
//! from 0 to its duration with finite values.
//!
//! Bounded work: inputs over 4 KiB are skipped; joint trajectories are sampled only up to
//! 50 000 samples (beyond 10^6 the sampler's own refusal is exercised instead); Cartesian
//! moves stop after 20 000 IK calls (reported as unreachable).

#![no_main]

#[path = "common.rs"]
mod common;

use std::cell::Cell;
use std::sync::OnceLock;

use armviz::robot::solve_ik;
use armviz::scene::{Scene, builtin_scene};
use armviz::traj::{
    CartesianPath, EndConditions, JointLimits, MAX_SAMPLES, Method, MinSnapOptions, MoveLOptions,
    TimeLaw, TrajError, allocate_durations, min_snap, move_l, sample_times, time_scale,
};
use libfuzzer_sys::fuzz_target;
use nalgebra::{Isometry3, IsometryMatrix3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use serde::Deserialize;

const MAX_FUZZ_SAMPLES: f64 = 50_000.0;
const MAX_IK_CALLS: usize = 20_000;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrajRequest {
    waypoints: Option<Vec<Vec<f64>>>,
    poses: Option<Vec<PoseRequest>>,
    durations: Option<Vec<f64>>,
    method: Option<String>,
    dt: f64,
    start_velocity: Option<Vec<f64>>,
    end_velocity: Option<Vec<f64>>,
    start_acceleration: Option<Vec<f64>>,
    end_acceleration: Option<Vec<f64>>,
    start_jerk: Option<Vec<f64>>,
    end_jerk: Option<Vec<f64>>,
    v_max: Option<f64>,
    a_max: Option<f64>,
    position_limits: Option<Vec<[f64; 2]>>,
    linear_speed: Option<f64>,
    angular_speed: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseRequest {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
}

fn positive(name: &str, v: Option<f64>) -> Result<Option<f64>, String> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(format!("{name} = {x} must be a finite number > 0"))
        }
        other => Ok(other),
    }
}

fn rotation_from_rows(rows: &[[f64; 3]; 3]) -> Result<Rotation3<f64>, String> {
    let m = Matrix3::from_fn(|r, c| rows[r][c]);
    if m.iter().any(|v| !v.is_finite()) {
        return Err("rotation has a non-finite entry".into());
    }
    if (m * m.transpose() - Matrix3::identity()).norm() > 1e-6 || m.determinant() <= 0.0 {
        return Err("rotation is not a rotation matrix (orthonormal rows, det = +1)".into());
    }
    Ok(Rotation3::from_matrix_unchecked(m))
}

fn run(text: &str) -> Result<(), String> {
    let request: TrajRequest = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let v_max = positive("v_max", request.v_max)?;
    let a_max = positive("a_max", request.a_max)?;
    if !(request.dt.is_finite() && request.dt > 0.0) {
        return Err(format!("dt = {} must be a finite number > 0", request.dt));
    }
    match (&request.waypoints, &request.poses) {
        (Some(_), Some(_)) | (None, None) => {
            Err("give exactly one of `waypoints` or `poses`".into())
        }
        (Some(waypoints), None) => joint_space(&request, waypoints, v_max, a_max),
        (None, Some(poses)) => cartesian(&request, poses),
    }
}

fn joint_space(
    request: &TrajRequest,
    waypoints: &[Vec<f64>],
    v_max: Option<f64>,
    a_max: Option<f64>,
) -> Result<(), String> {
    let method: Method = request
        .method
        .as_deref()
        .unwrap_or("min-jerk")
        .parse()
        .map_err(|e: String| format!("method: {e}"))?;
    let dof = waypoints.first().map(Vec::len).unwrap_or(0);
    let ends = EndConditions {
        start_velocity: request.start_velocity.clone(),
        end_velocity: request.end_velocity.clone(),
        start_acceleration: request.start_acceleration.clone(),
        end_acceleration: request.end_acceleration.clone(),
        start_jerk: request.start_jerk.clone(),
        end_jerk: request.end_jerk.clone(),
    };
    let durations = match &request.durations {
        Some(d) => d.clone(),
        None => match (v_max, a_max) {
            (Some(v), Some(a)) => allocate_durations(waypoints, &vec![v; dof], &vec![a; dof], 1e-3)
                .map_err(|e| e.to_string())?,
            _ => return Err("give `durations`, or `v_max` and `a_max` to allocate them".into()),
        },
    };
    let built = if method == Method::MinSnap {
        let limits = JointLimits {
            position: request.position_limits.clone(),
            velocity: v_max.map(|v| vec![v; dof]),
            acceleration: a_max.map(|a| vec![a; dof]),
        };
        min_snap(
            waypoints,
            &durations,
            &ends,
            &MinSnapOptions {
                limits,
                ..MinSnapOptions::default()
            },
        )
    } else {
        if request.position_limits.is_some() {
            return Err("position_limits are enforced by min-snap only".into());
        }
        method.build(waypoints, &durations, &ends)
    };
    let trajectory = built.map_err(|e| e.to_string())?;
    let trajectory = match (method, v_max, a_max) {
        (Method::MinSnap, _, _) | (_, None, _) | (_, _, None) => trajectory,
        (_, Some(v), Some(a)) => {
            time_scale(&trajectory, &vec![v; dof], &vec![a; dof])
                .map_err(|e| e.to_string())?
                .0
        }
    };
    let total = trajectory.duration();
    assert!(total.is_finite() && total > 0.0, "duration {total}");
    let ratio = total / request.dt;
    if ratio > MAX_SAMPLES as f64 + 2.0 {
        let refused = trajectory.sample(request.dt);
        assert!(matches!(refused, Err(TrajError::TooManySamples { .. })));
        return Err(refused.unwrap_err().to_string());
    }
    if ratio > MAX_FUZZ_SAMPLES {
        return Ok(());
    }
    let samples = trajectory.sample(request.dt).map_err(|e| e.to_string())?;
    let (first, last) = (&samples[0], &samples[samples.len() - 1]);
    assert_eq!(first.t, 0.0);
    assert_eq!(last.t, total);
    assert!(
        samples.windows(2).all(|w| w[0].t < w[1].t),
        "times not increasing"
    );
    let json = serde_json::to_string(&samples).expect("serialises");
    assert!(!json.contains("null"), "a sample value is not finite");
    Ok(())
}

fn cartesian(request: &TrajRequest, poses: &[PoseRequest]) -> Result<(), String> {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    let scene = SCENE.get_or_init(|| builtin_scene("seed").expect("built in"));
    let robot = &scene.robot;
    let mut isometries = Vec::with_capacity(poses.len());
    for (i, p) in poses.iter().enumerate() {
        let rotation = rotation_from_rows(&p.rotation).map_err(|e| format!("poses[{i}]: {e}"))?;
        if p.position.iter().any(|v| !v.is_finite()) {
            return Err(format!("poses[{i}].position is not finite"));
        }
        isometries.push(Isometry3::from_parts(
            Translation3::new(p.position[0], p.position[1], p.position[2]),
            UnitQuaternion::from_rotation_matrix(&rotation),
        ));
    }
    if isometries.len() < 2 {
        return Err("`poses` needs at least 2 poses".into());
    }
    let calls = Cell::new(0usize);
    let ik = |pose: &Isometry3<f64>, near: &[f64]| -> Option<Vec<f64>> {
        calls.set(calls.get() + 1);
        if calls.get() > MAX_IK_CALLS {
            return None;
        }
        let target =
            IsometryMatrix3::from_parts(pose.translation, pose.rotation.to_rotation_matrix());
        solve_ik(robot, &target, near).into_iter().next()
    };
    let accept = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.5);
    let first = ik(&isometries[0], &scene.start)
        .ok_or_else(|| "poses[0] is unreachable: no IK solution within the joint limits")?;
    let samples = if isometries.len() == 2 && request.durations.is_none() {
        let options = MoveLOptions {
            linear_speed: positive("linear_speed", request.linear_speed)?.unwrap_or(0.25),
            angular_speed: positive("angular_speed", request.angular_speed)?.unwrap_or(1.0),
            time_law: TimeLaw::MinJerk,
            dt: request.dt,
        };
        move_l(&isometries[0], &isometries[1], &first, &options, ik, accept)
    } else {
        let durations = request
            .durations
            .clone()
            .ok_or("a path through more than 2 poses needs `durations`")?;
        CartesianPath::new(&isometries, &durations)
            .and_then(|path| path.track(request.dt, &first, ik, accept))
    }
    .map_err(|e| e.to_string())?;
    assert!(!samples.is_empty());
    assert_eq!(samples[0].t, 0.0);
    for s in &samples {
        assert!(robot.within_limits(&s.q));
        assert!(s.t.is_finite() && s.s.is_finite());
    }
    // The sampler's own times agree with what was tracked.
    let end = samples[samples.len() - 1].t;
    assert_eq!(
        sample_times(end, request.dt).map(|t| t.len()).ok(),
        Some(samples.len())
    );
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    if let Err(e) = run(text) {
        // `src/cli/traj.rs` escapes line breaks in every message it prints.
        common::assert_one_line(&armviz::scene::one_line(&e));
    }
});
