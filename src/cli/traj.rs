//! `armviz traj REQUEST.json`: joint waypoints (or tool poses) to sampled trajectories.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, IsometryMatrix3, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::CliError;
use super::kinematics::rotation_from_rows;
use super::line::values_within;
use super::scene_or_seed;
use crate::names::shown;
use crate::robot::solve_ik;
use crate::scene::{JointLimit, MAX_ANGLE, MAX_RATE, Scene, one_line};
use crate::traj::{
    CartesianPath, EndConditions, IkClosures, JointLimits, MAX_SAMPLES, MIN_SEGMENT_DURATION,
    Method, MinSnapOptions, MoveLOptions, PiecewisePoly, RetimeLimits, RetimeOptions, Sample,
    TimeLaw, TrajError, allocate_durations, check_sample_count, jerk_limited_min_jerk, min_snap,
    move_l, move_l_duration, retime, time_scale,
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
    /// Joint speed and acceleration limits (rad/s, rad/s²), a number or one per joint;
    /// min-snap enforces them everywhere in its QP, time-optimal retimes to them, the other
    /// methods scale time to them.
    v_max: Option<JointLimit>,
    a_max: Option<JointLimit>,
    /// Time-optimal only: joint jerk limits (rad/s³), a number or one per joint.
    j_max: Option<JointLimit>,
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
            Err(format!("{name} = {} must be a finite number > 0", shown(x)))
        }
        other => Ok(other),
    }
}

pub fn traj(request_path: &Path, scene: Option<&PathBuf>) -> Result<(), CliError> {
    let name = request_path.display().to_string();
    let text = crate::scene::read_text(request_path)
        .map_err(|e| CliError::input(format!("{name}: cannot read: {e}")))?;
    let scene = scene_or_seed(scene)?;
    let answer = traj_answer(&text, &scene, MAX_SAMPLES).map_err(|e| CliError {
        message: format!("{name}: {}", e.message),
        ..e
    })?;
    super::print_line(&answer)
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

/// A request's joint limit for `dof` joints: every value finite, > 0 and at most `MAX_RATE`.
fn joint_limit(
    name: &str,
    limit: Option<&JointLimit>,
    dof: usize,
) -> Result<Option<Vec<f64>>, String> {
    let Some(limit) = limit else {
        return Ok(None);
    };
    if let JointLimit::PerJoint(v) = limit
        && v.len() != dof
    {
        return Err(format!(
            "{name} has {} values, the waypoints have {dof} joints",
            v.len()
        ));
    }
    let values = limit.per_joint(dof);
    for (j, v) in values.iter().enumerate() {
        let what = match limit {
            JointLimit::Same(_) => name.to_string(),
            JointLimit::PerJoint(_) => format!("{name}[{j}]"),
        };
        positive(&what, Some(*v))?;
        // A scene file's bound: 1e300 overflowed the retiming's squares into "infeasible".
        if *v > MAX_RATE {
            return Err(format!(
                "{what} = {} is out of range (<= {})",
                shown(*v),
                shown(MAX_RATE)
            ));
        }
    }
    Ok(Some(values))
}

fn answer(text: &str, scene: &Scene, max_samples: usize) -> Result<String, CliError> {
    let request: TrajRequest =
        serde_json::from_str(text).map_err(|e| CliError::input(e.to_string()))?;
    let bad = CliError::input;
    if !(request.dt.is_finite() && request.dt > 0.0) {
        return Err(bad(format!(
            "dt = {} must be a finite number > 0",
            shown(request.dt)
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
        (Some(waypoints), None) => {
            refuse_given(
                &[
                    ("linear_speed", request.linear_speed.is_some()),
                    ("angular_speed", request.angular_speed.is_some()),
                ],
                "`poses`",
            )?;
            let dof = waypoints.first().map_or(0, Vec::len);
            let limit = |name, value: Option<&JointLimit>| {
                joint_limit(name, value, dof).map_err(CliError::input)
            };
            let limits = Limits {
                v_max: limit("v_max", request.v_max.as_ref())?,
                a_max: limit("a_max", request.a_max.as_ref())?,
                j_max: limit("j_max", request.j_max.as_ref())?,
            };
            joint_space(&request, waypoints, &limits, budget)
        }
        (None, Some(poses)) => {
            refuse_given(
                &[
                    ("method", request.method.is_some()),
                    ("start_velocity", request.start_velocity.is_some()),
                    ("end_velocity", request.end_velocity.is_some()),
                    ("start_acceleration", request.start_acceleration.is_some()),
                    ("end_acceleration", request.end_acceleration.is_some()),
                    ("start_jerk", request.start_jerk.is_some()),
                    ("end_jerk", request.end_jerk.is_some()),
                    ("v_max", request.v_max.is_some()),
                    ("a_max", request.a_max.is_some()),
                    ("j_max", request.j_max.is_some()),
                    ("position_limits", request.position_limits.is_some()),
                ],
                "`waypoints`",
            )?;
            cartesian(&request, poses, scene, budget)
        }
    }
}

/// Refuses the first key of `keys` (name, given) that the request gives: one that does not
/// apply to its kind of move would otherwise be ignored without a word.
fn refuse_given(keys: &[(&str, bool)], applies_to: &str) -> Result<(), CliError> {
    match keys.iter().find(|(_, given)| *given) {
        Some((key, _)) => Err(CliError::input(format!(
            "`{key}` applies to {applies_to} only"
        ))),
        None => Ok(()),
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

/// A request's joint limits, one value per joint.
struct Limits {
    v_max: Option<Vec<f64>>,
    a_max: Option<Vec<f64>>,
    j_max: Option<Vec<f64>>,
}

fn joint_space(
    request: &TrajRequest,
    waypoints: &[Vec<f64>],
    limits: &Limits,
    budget: SampleBudget,
) -> Result<String, CliError> {
    let bad = CliError::input;
    // A scene file's bounds on angles and rates: past them a segment's derivatives could
    // overflow into `null` (waypoints of 1e307 rad did).
    for (i, w) in waypoints.iter().enumerate() {
        values_within(&format!("waypoints[{i}]"), w, MAX_ANGLE).map_err(bad)?;
    }
    for (key, values) in [
        ("start_velocity", &request.start_velocity),
        ("end_velocity", &request.end_velocity),
        ("start_acceleration", &request.start_acceleration),
        ("end_acceleration", &request.end_acceleration),
        ("start_jerk", &request.start_jerk),
        ("end_jerk", &request.end_jerk),
    ] {
        if let Some(v) = values {
            values_within(key, v, MAX_RATE).map_err(bad)?;
        }
    }
    let (v_max, a_max) = (limits.v_max.as_ref(), limits.a_max.as_ref());
    let method: Method = request
        .method
        .as_deref()
        .unwrap_or("min-jerk")
        .parse()
        .map_err(|e: String| bad(format!("method: {e}")))?;
    if method == Method::TimeOptimal && (v_max.is_none() || a_max.is_none()) {
        return Err(bad("time-optimal needs `v_max` and `a_max`".into()));
    }
    if limits.j_max.is_some() && method != Method::TimeOptimal {
        return Err(bad(
            "j_max is a time-optimal limit (method \"time-optimal\")".into(),
        ));
    }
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
            (Some(v), Some(a)) => allocate_durations(waypoints, v, a, MIN_SEGMENT_DURATION)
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
            velocity: v_max.cloned(),
            acceleration: a_max.cloned(),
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
    let (trajectory, durations) = match (method, v_max, a_max) {
        (Method::TimeOptimal, Some(v), Some(a)) => {
            time_optimal(&trajectory, waypoints, &ends, v, a, limits.j_max.as_deref())
                .map_err(classify)?
        }
        (Method::MinSnap, _, _) | (_, None, _) | (_, _, None) => {
            let durations = trajectory.durations().to_vec();
            (trajectory, durations)
        }
        (_, Some(v), Some(a)) => {
            let scaled = time_scale(&trajectory, v, a).map_err(classify)?.0;
            let durations = scaled.durations().to_vec();
            (scaled, durations)
        }
    };
    budget.admit(trajectory.duration())?;
    let (first, last) = (&waypoints[0], &waypoints[waypoints.len() - 1]);
    let samples = trajectory
        .sample_pinned(budget.dt, first, last)
        .map_err(classify)?;
    serde_json::to_string(&TrajAnswer { durations, samples })
        .map_err(|e| CliError::job(format!("cannot encode: {e}")))
}

/// The min-jerk `curve` through `waypoints` retimed as fast as the limits allow, and its
/// waypoint-to-waypoint durations. End velocities are kept (the path moves at the curve's own
/// speed where one is given); end accelerations cannot be prescribed. With `j_max`: a new
/// min-jerk curve on the retimed waypoint times, scaled to v, a and j (from rest to rest).
fn time_optimal(
    curve: &PiecewisePoly,
    waypoints: &[Vec<f64>],
    ends: &EndConditions,
    v_max: &[f64],
    a_max: &[f64],
    j_max: Option<&[f64]>,
) -> Result<(PiecewisePoly, Vec<f64>), TrajError> {
    let moving = |v: &Option<Vec<f64>>| v.as_ref().is_some_and(|v| v.iter().any(|x| *x != 0.0));
    if [
        &ends.start_acceleration,
        &ends.end_acceleration,
        &ends.start_jerk,
        &ends.end_jerk,
    ]
    .into_iter()
    .any(moving)
    {
        return Err(TrajError::Unsupported(
            "time-optimal cannot prescribe end accelerations or jerks",
        ));
    }
    let (start_moves, end_moves) = (moving(&ends.start_velocity), moving(&ends.end_velocity));
    if j_max.is_some() && (start_moves || end_moves) {
        return Err(TrajError::Unsupported(
            "time-optimal with j_max runs from rest to rest",
        ));
    }
    let limits = RetimeLimits {
        v_max: v_max.to_vec(),
        a_max: a_max.to_vec(),
    };
    let options = RetimeOptions {
        start_path_velocity: f64::from(u8::from(start_moves)),
        end_path_velocity: f64::from(u8::from(end_moves)),
        ..RetimeOptions::default()
    };
    match j_max {
        Some(j_max) => jerk_limited_min_jerk(waypoints, curve, &limits, j_max),
        None => {
            let retimed = retime(curve, &limits, &options)?;
            let durations = retimed.break_durations();
            Ok((retimed.trajectory, durations))
        }
    }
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
    let move_l_only = isometries.len() == 2 && request.durations.is_none();
    if !move_l_only {
        refuse_given(
            &[
                ("linear_speed", request.linear_speed.is_some()),
                ("angular_speed", request.angular_speed.is_some()),
            ],
            "a move between two poses without `durations`",
        )?;
    }
    let samples = if move_l_only {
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
