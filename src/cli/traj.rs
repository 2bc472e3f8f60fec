//! `armviz traj REQUEST.json`: joint waypoints (or tool poses) to sampled trajectories.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, IsometryMatrix3, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::CliError;
use super::kinematics::rotation_from_rows;
use super::scene_or_seed;
use crate::robot::solve_ik;
use crate::scene::{Scene, one_line};
use crate::traj::{
    CartesianPath, EndConditions, IkClosures, JointLimits, MAX_SAMPLES, MIN_SEGMENT_DURATION,
    Method, MinSnapOptions, MoveLOptions, Sample, TimeLaw, TrajError, allocate_durations,
    check_sample_count, min_snap, move_l, move_l_duration, time_scale,
};

/// The trajectory request (README, "Trajectory requests"), with its limit and pose keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TrajRequest {
    waypoints: Option<Vec<Vec<f64>>>,
    /// Tool poses instead of joint waypoints: a Cartesian move (MoveL for two, spline +
    /// Squad for more), joints by IK on the scene's robot.
    poses: Option<Vec<PoseRequest>>,
    /// Per segment; allocated from `v_max`/`a_max` when absent.
    durations: Option<Vec<f64>>,
    method: Option<String>,
    dt: f64,
    start_velocity: Option<Vec<f64>>,
    end_velocity: Option<Vec<f64>>,
    start_acceleration: Option<Vec<f64>>,
    end_acceleration: Option<Vec<f64>>,
    start_jerk: Option<Vec<f64>>,
    end_jerk: Option<Vec<f64>>,
    /// Joint speed and acceleration limits (rad/s, rad/s²); min-snap enforces them everywhere
    /// in its QP, the other methods by time scaling.
    v_max: Option<f64>,
    a_max: Option<f64>,
    /// min-snap: joint position limits `[lo, hi]` per joint, enforced everywhere.
    position_limits: Option<Vec<[f64; 2]>>,
    /// Poses: tool speed limits, m/s and rad/s.
    linear_speed: Option<f64>,
    angular_speed: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseRequest {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
}

#[derive(Serialize)]
struct TrajAnswer {
    durations: Vec<f64>,
    samples: Vec<Sample>,
}

#[derive(Serialize)]
struct CartesianSampleJson {
    t: f64,
    s: f64,
    position: [f64; 3],
    q: Vec<f64>,
}

#[derive(Serialize)]
struct CartesianAnswer {
    samples: Vec<CartesianSampleJson>,
}

fn positive(name: &str, v: Option<f64>) -> Result<Option<f64>, String> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => {
            Err(format!("{name} = {x} must be a finite number > 0"))
        }
        other => Ok(other),
    }
}

pub fn traj(request_path: &Path, scene: Option<&PathBuf>) -> Result<(), CliError> {
    let name = request_path.display().to_string();
    let text = std::fs::read_to_string(request_path)
        .map_err(|e| CliError::input(format!("{name}: cannot read: {e}")))?;
    let scene = scene_or_seed(scene)?;
    let answer = traj_answer(&text, &scene, MAX_SAMPLES).map_err(|e| CliError {
        message: format!("{name}: {}", e.message),
        ..e
    })?;
    println!("{answer}");
    Ok(())
}

/// Answers a trajectory request (the text of a request file) on `scene`'s robot: the JSON
/// that `armviz traj` prints, or an error of one line. Requests that would sample more than
/// `max_samples` points are refused before they are sampled (a Cartesian one after the IK of
/// its first pose).
pub fn traj_answer(text: &str, scene: &Scene, max_samples: usize) -> Result<String, CliError> {
    // Messages may quote the request's text (an unknown key, a method name): one line.
    answer(text, scene, max_samples).map_err(|e| CliError {
        message: one_line(&e.message).into_owned(),
        ..e
    })
}

fn answer(text: &str, scene: &Scene, max_samples: usize) -> Result<String, CliError> {
    let request: TrajRequest =
        serde_json::from_str(text).map_err(|e| CliError::input(e.to_string()))?;
    let bad = CliError::input;
    let v_max = positive("v_max", request.v_max).map_err(bad)?;
    let a_max = positive("a_max", request.a_max).map_err(bad)?;
    if !(request.dt.is_finite() && request.dt > 0.0) {
        return Err(bad(format!(
            "dt = {} must be a finite number > 0",
            request.dt
        )));
    }
    let budget = SampleBudget {
        dt: request.dt,
        max_samples,
    };
    match (&request.waypoints, &request.poses) {
        (Some(_), Some(_)) | (None, None) => {
            Err(bad("give exactly one of `waypoints` or `poses`".into()))
        }
        (Some(waypoints), None) => joint_space(&request, waypoints, v_max, a_max, budget),
        (None, Some(poses)) => cartesian(&request, poses, scene, budget),
    }
}

/// The sampling period and the most samples an answer may hold.
#[derive(Clone, Copy)]
struct SampleBudget {
    dt: f64,
    max_samples: usize,
}

impl SampleBudget {
    /// Refuses a motion of `duration` seconds that would need more samples than allowed.
    fn admit(&self, duration: f64) -> Result<(), CliError> {
        check_sample_count(duration, self.dt, self.max_samples).map_err(classify)
    }
}

fn joint_space(
    request: &TrajRequest,
    waypoints: &[Vec<f64>],
    v_max: Option<f64>,
    a_max: Option<f64>,
    budget: SampleBudget,
) -> Result<String, CliError> {
    let bad = CliError::input;
    let method: Method = request
        .method
        .as_deref()
        .unwrap_or("min-jerk")
        .parse()
        .map_err(|e: String| bad(format!("method: {e}")))?;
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
            (Some(v), Some(a)) => allocate_durations(
                waypoints,
                &vec![v; dof],
                &vec![a; dof],
                MIN_SEGMENT_DURATION,
            )
            .map_err(|e| bad(e.to_string()))?,
            _ => {
                return Err(bad(
                    "give `durations`, or `v_max` and `a_max` to allocate them".into(),
                ));
            }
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
            return Err(bad("position_limits are enforced by min-snap only".into()));
        }
        method.build(waypoints, &durations, &ends)
    };
    let trajectory = built.map_err(classify)?;
    let trajectory = match (method, v_max, a_max) {
        (Method::MinSnap, _, _) | (_, None, _) | (_, _, None) => trajectory,
        (_, Some(v), Some(a)) => {
            time_scale(&trajectory, &vec![v; dof], &vec![a; dof])
                .map_err(classify)?
                .0
        }
    };
    budget.admit(trajectory.duration())?;
    let (first, last) = (&waypoints[0], &waypoints[waypoints.len() - 1]);
    let samples = trajectory
        .sample_pinned(budget.dt, first, last)
        .map_err(classify)?;
    serde_json::to_string(&TrajAnswer {
        durations: trajectory.durations().to_vec(),
        samples,
    })
    .map_err(|e| CliError::job(format!("cannot encode: {e}")))
}

/// Infeasible limits and unreachable poses are jobs that cannot be done (1); the rest is input.
fn classify(error: TrajError) -> CliError {
    use TrajError::*;
    let message = error.to_string();
    match error {
        Infeasible { .. }
        | Unreachable { .. }
        | JointJump { .. }
        | Solver { .. }
        | Numerical(_) => CliError::job(message),
        _ => CliError::input(message),
    }
}

fn cartesian(
    request: &TrajRequest,
    poses: &[PoseRequest],
    scene: &Scene,
    budget: SampleBudget,
) -> Result<String, CliError> {
    let bad = CliError::input;
    let robot = &scene.robot;
    let mut isometries = Vec::with_capacity(poses.len());
    for (i, p) in poses.iter().enumerate() {
        let rotation =
            rotation_from_rows(&p.rotation).map_err(|e| bad(format!("poses[{i}]: {e}")))?;
        if p.position.iter().any(|v| !v.is_finite()) {
            return Err(bad(format!("poses[{i}].position is not finite")));
        }
        isometries.push(Isometry3::from_parts(
            Translation3::new(p.position[0], p.position[1], p.position[2]),
            UnitQuaternion::from_rotation_matrix(&rotation),
        ));
    }
    if isometries.len() < 2 {
        return Err(bad("`poses` needs at least 2 poses".into()));
    }
    let ik = |pose: &Isometry3<f64>, near: &[f64]| -> Option<Vec<f64>> {
        let target =
            IsometryMatrix3::from_parts(pose.translation, pose.rotation.to_rotation_matrix());
        solve_ik(robot, &target, near).into_iter().next()
    };
    // More than 0.5 rad on any joint between two samples is a branch switch or a singularity.
    let accept = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.5);
    let first = ik(&isometries[0], &scene.start).ok_or_else(|| {
        CliError::job("poses[0] is unreachable: no IK solution within the joint limits")
    })?;
    let tracker = IkClosures {
        solve_near: ik,
        accept_step: accept,
    };
    let samples = if isometries.len() == 2 && request.durations.is_none() {
        let options = MoveLOptions {
            linear_speed: positive("linear_speed", request.linear_speed)
                .map_err(bad)?
                .unwrap_or(0.25),
            angular_speed: positive("angular_speed", request.angular_speed)
                .map_err(bad)?
                .unwrap_or(1.0),
            time_law: TimeLaw::MinJerk,
            dt: budget.dt,
        };
        budget
            .admit(move_l_duration(&isometries[0], &isometries[1], &options).map_err(classify)?)?;
        move_l(&isometries[0], &isometries[1], &first, &options, tracker)
    } else {
        let durations = request
            .durations
            .clone()
            .ok_or_else(|| bad("a path through more than 2 poses needs `durations`".into()))?;
        let path = CartesianPath::new(&isometries, &durations).map_err(classify)?;
        budget.admit(path.duration())?;
        path.track(budget.dt, &first, tracker)
    }
    .map_err(classify)?;
    serde_json::to_string(&CartesianAnswer {
        samples: samples
            .into_iter()
            .map(|s| CartesianSampleJson {
                t: s.t,
                s: s.s,
                position: s.pose.translation.vector.into(),
                q: s.q,
            })
            .collect(),
    })
    .map_err(|e| CliError::job(format!("cannot encode: {e}")))
}
