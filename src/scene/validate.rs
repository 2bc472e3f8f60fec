//! Turns parsed TOML into validated models; every error names the file, the line and the key.
//! Robots are read by `read_robot`; the rest of the scene here.

use nalgebra::{Matrix3, Rotation3, Translation3};
use toml::Spanned;

use super::check::{
    MAX_ANGLE, MAX_DURATION, MAX_LENGTH, MAX_OBSTACLES, MAX_RATE, MIN_DT, MIN_RANGE_DEG,
    MIN_STEP_DEG, at_least, check_obstacle, finite, not_negative, positive, within,
};
use super::error::{
    Field, FieldError, ObstacleField, PlannerField, SceneError, Source, TrajectoryField,
};
use super::file::{GoalFile, ObstacleFile, PlannerFile, SceneFile, TrajectoryFile, WorldFile};
use super::read_robot::{RobotResolver, robot_from_section};
use super::{Goal, JointLimit, Scene, TrajectorySettings};
use crate::collision::{Ball, WorldOptions};
use crate::names::shown;
use crate::plan::{Algorithm, MAX_ITERATIONS, PlannerConfig};
use crate::robot::{Pose, Robot};
use crate::traj::Method;

fn joint_vector(
    src: &Source,
    value: &Spanned<Vec<f64>>,
    field: Field,
    robot: &Robot,
) -> Result<Vec<f64>, SceneError> {
    let q = value.get_ref();
    if q.len() != robot.dof() {
        return Err(src.at(
            value,
            field,
            format!(
                "has {} values, the robot has {} joints",
                q.len(),
                robot.dof()
            ),
        ));
    }
    for (j, (v, link)) in q.iter().zip(&robot.links).enumerate() {
        if !v.is_finite() {
            return Err(src.at(
                value,
                field,
                format!("joint {} is {v}, not a finite number", j + 1),
            ));
        }
        let [lo, hi] = link.limits;
        if *v < lo || *v > hi {
            return Err(src.at(
                value,
                field,
                format!(
                    "joint {} = {} is outside its limits [{}, {}]",
                    j + 1,
                    shown(*v),
                    shown(lo),
                    shown(hi)
                ),
            ));
        }
    }
    Ok(q.clone())
}

fn obstacle(src: &Source, index: usize, o: &ObstacleFile) -> Result<Ball, SceneError> {
    let ball = Ball {
        center: o.center.get_ref().0,
        radius: *o.radius.get_ref(),
    };
    check_obstacle(&ball).map_err(|e| {
        let span = match e.field {
            ObstacleField::Center => o.center.span(),
            ObstacleField::Radius => o.radius.span(),
        };
        src.place(Some(span), e.within(|f| Field::Obstacle(index, f)))
    })?;
    Ok(ball)
}

fn goal(
    src: &Source,
    g: &Spanned<GoalFile>,
    robot: &Robot,
    obstacles: usize,
) -> Result<Goal, SceneError> {
    let v = g.get_ref();
    let given = [v.q.is_some(), v.target.is_some(), v.pose.is_some()]
        .iter()
        .filter(|b| **b)
        .count();
    if given != 1 {
        return Err(src.at(
            g,
            Field::Goal,
            format!("give exactly one of `q`, `target` or `pose` (got {given})"),
        ));
    }
    if let Some(q) = &v.q {
        return Ok(Goal::Joints(joint_vector(src, q, Field::GoalQ, robot)?));
    }
    if let Some(t) = &v.target {
        let index = *t.get_ref();
        if index < 0 || index as usize >= obstacles {
            return Err(src.at(
                t,
                Field::GoalTarget,
                format!("obstacle {index} does not exist (the scene has {obstacles}, 0-based)"),
            ));
        }
        return Ok(Goal::Target(index as usize));
    }
    let pose = v.pose.as_ref().expect("one goal form is present");
    let p = pose.get_ref();
    let (position, r) = (p.position.0, p.rotation.0.map(|row| row.0));
    let flat: Vec<f64> = position.iter().chain(r.iter().flatten()).copied().collect();
    if flat.iter().any(|x| !x.is_finite()) {
        return Err(src.at(
            pose,
            Field::GoalPose,
            "position and rotation must be finite numbers",
        ));
    }
    let m = Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    );
    let orthonormal =
        (m * m.transpose() - Matrix3::identity()).norm() < 1e-6 && m.determinant() > 0.0;
    if !orthonormal {
        return Err(src.at(
            pose,
            Field::GoalRotation,
            "is not a rotation matrix (orthonormal, det = +1)",
        ));
    }
    Ok(Goal::Pose(Pose::from_parts(
        Translation3::new(position[0], position[1], position[2]),
        Rotation3::from_matrix_unchecked(m),
    )))
}

fn planner(src: &Source, p: Option<&PlannerFile>) -> Result<PlannerConfig, SceneError> {
    let mut config = PlannerConfig::default();
    let Some(p) = p else {
        return Ok(config);
    };
    let key = Field::Planner;
    // Steps and extensions are angles, written in degrees.
    let max_degrees = MAX_ANGLE.to_degrees();
    if let Some(a) = &p.algorithm {
        config.algorithm = a
            .get_ref()
            .parse::<Algorithm>()
            .map_err(|e| src.at(a, key(PlannerField::Algorithm), e))?;
    }
    if let Some(s) = &p.step_deg {
        let step = src.number(s, key(PlannerField::StepDeg), |v| {
            at_least(v, MIN_STEP_DEG, max_degrees)
        })?;
        config.step = step.to_radians();
    }
    if let Some(k) = &p.kp {
        config.kp = src.number(k, key(PlannerField::Kp), |v| not_negative(v, MAX_RATE))?;
    }
    if let Some(m) = &p.max_iterations {
        let v = *m.get_ref();
        if v < 1 || v as u64 > MAX_ITERATIONS {
            return Err(src.at(
                m,
                key(PlannerField::MaxIterations),
                format!("must be in 1..={MAX_ITERATIONS}, got {v}"),
            ));
        }
        config.max_iterations = v as u64;
    }
    if let Some(s) = &p.seed {
        let v = *s.get_ref();
        if v < 0 {
            return Err(src.at(s, key(PlannerField::Seed), format!("must be >= 0, got {v}")));
        }
        config.seed = v as u64;
    }
    if let Some(b) = &p.goal_bias {
        let bias = src.number(b, key(PlannerField::GoalBias), |v| {
            let v = finite(v)?;
            if (0.0..=1.0).contains(&v) {
                Ok(v)
            } else {
                Err(format!("must be in [0, 1], got {}", shown(v)))
            }
        })?;
        config.goal_bias = Some(bias);
    }
    if let Some(r) = &p.range_deg {
        let range = src.number(r, key(PlannerField::RangeDeg), |v| {
            at_least(v, MIN_RANGE_DEG, max_degrees)
        })?;
        config.range = range.to_radians();
    }
    if let Some(t) = &p.time_budget_ms {
        let budget = src.number(t, key(PlannerField::TimeBudgetMs), |v| {
            positive(v, MAX_DURATION * 1e3)
        })?;
        config.time_budget_ms = Some(budget);
    }
    Ok(config)
}

/// A joint limit: a number or one per joint, each > 0 and at most `MAX_RATE`.
fn joint_limit(
    src: &Source,
    value: &Spanned<JointLimit>,
    field: Field,
    dof: usize,
) -> Result<JointLimit, SceneError> {
    let limit = value.get_ref();
    let values = match limit {
        JointLimit::Same(v) => vec![*v],
        JointLimit::PerJoint(v) if v.len() != dof => {
            let message = format!("has {} values, the robot has {dof} joints", v.len());
            return Err(src.at(value, field, message));
        }
        JointLimit::PerJoint(v) => v.clone(),
    };
    for (j, v) in values.iter().enumerate() {
        positive(*v, MAX_RATE).map_err(|message| match limit {
            JointLimit::Same(_) => src.at(value, field, message),
            JointLimit::PerJoint(_) => src.at(value, field, format!("joint {}: {message}", j + 1)),
        })?;
    }
    Ok(limit.clone())
}

fn trajectory(
    src: &Source,
    t: Option<&TrajectoryFile>,
    dof: usize,
) -> Result<TrajectorySettings, SceneError> {
    let mut settings = TrajectorySettings::default();
    let Some(t) = t else {
        return Ok(settings);
    };
    let key = Field::Trajectory;
    if let Some(m) = &t.method {
        settings.method = m
            .get_ref()
            .parse::<Method>()
            .map_err(|e| src.at(m, key(TrajectoryField::Method), e))?;
    }
    if let Some(dt) = &t.dt {
        settings.dt = src.number(dt, key(TrajectoryField::Dt), |v| {
            let v = positive(v, MAX_DURATION)?;
            if v < MIN_DT {
                return Err(format!("must be >= {} s, got {}", MIN_DT, shown(v)));
            }
            Ok(v)
        })?;
    }
    if let Some(v) = &t.v_max {
        settings.v_max = joint_limit(src, v, key(TrajectoryField::VMax), dof)?;
    }
    if let Some(a) = &t.a_max {
        settings.a_max = joint_limit(src, a, key(TrajectoryField::AMax), dof)?;
    }
    if let Some(j) = &t.j_max {
        if settings.method != Method::TimeOptimal {
            let message = "limits jerk only with method = \"time-optimal\"";
            return Err(src.at(j, key(TrajectoryField::JMax), message));
        }
        settings.j_max = Some(joint_limit(src, j, key(TrajectoryField::JMax), dof)?);
    }
    Ok(settings)
}

/// `[world]`: without the section, or a key of it, the physical world (floor at z = 0,
/// self-collision on).
fn world(src: &Source, w: Option<&WorldFile>) -> Result<WorldOptions, SceneError> {
    let Some(w) = w else {
        return Ok(WorldOptions::PHYSICAL);
    };
    let floor_z = match &w.floor_z {
        Some(z) => src.number(z, Field::FloorZ, |v| within(v, MAX_LENGTH))?,
        None => 0.0,
    };
    Ok(WorldOptions {
        floor: w.floor.unwrap_or(true).then_some(floor_z),
        self_collision: w.self_collision.unwrap_or(true),
    })
}

/// Validates a whole scene file.
pub fn scene_from_file(
    src: &Source,
    file: SceneFile,
    builtin_robot: &Robot,
    resolve: &RobotResolver,
) -> Result<Scene, SceneError> {
    let robot = match &file.robot {
        Some(section) => robot_from_section(src, section, builtin_robot, resolve)?,
        None => builtin_robot.clone(),
    };
    let clearance = match &file.clearance {
        // Distances are 0 for any overlap, so a clearance of 0 could not tell touching from
        // piercing, and no edge could be proven free next to a touching pair.
        Some(c) => src.number(c, Field::Clearance, |v| positive(v, MAX_LENGTH))?,
        None => super::DEFAULT_CLEARANCE,
    };
    if file.obstacles.len() > MAX_OBSTACLES {
        return Err(src.at(
            &file.obstacles[MAX_OBSTACLES],
            Field::Obstacles,
            format!(
                "at most {MAX_OBSTACLES} obstacles are supported, got {}",
                file.obstacles.len()
            ),
        ));
    }
    let obstacles = file
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| obstacle(src, i, o.get_ref()))
        .collect::<Result<Vec<_>, _>>()?;
    let start = match &file.start {
        Some(s) => joint_vector(src, &s.get_ref().q, Field::StartQ, &robot)?,
        None => {
            let zero = vec![0.0; robot.dof()];
            if !robot.within_limits(&zero) {
                return Err(src.place(
                    None,
                    FieldError::new(
                        Field::Start,
                        "missing, and the zero configuration is outside the limits",
                    ),
                ));
            }
            zero
        }
    };
    let goal = match &file.goal {
        Some(g) => Some(goal(src, g, &robot, obstacles.len())?),
        None => None,
    };
    let goal_near = match file.goal.as_ref().and_then(|g| g.get_ref().near.as_ref()) {
        Some(near) if matches!(goal, Some(Goal::Joints(_))) => {
            return Err(src.at(
                near,
                Field::GoalNear,
                "picks among the IK solutions of a `target` or `pose`; a `q` goal has none",
            ));
        }
        Some(near) => Some(joint_vector(src, near, Field::GoalNear, &robot)?),
        None => None,
    };
    let trajectory = trajectory(src, file.trajectory.as_ref(), robot.dof())?;
    Ok(Scene {
        name: file.name.unwrap_or_else(|| "scene".to_string()),
        clearance,
        robot,
        obstacles,
        start,
        goal,
        goal_near,
        planner: planner(src, file.planner.as_ref())?,
        trajectory,
        world: world(src, file.world.as_ref())?,
    })
}
