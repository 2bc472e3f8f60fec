//! Turns parsed TOML into validated models; every error names the file, the line and the key.

use std::ops::Range;

use nalgebra::{Matrix3, Rotation3, Translation3};
use toml::Spanned;

use super::file::{
    CylinderFile, GoalFile, LinkFile, ObstacleFile, PlannerFile, RobotFile, RobotSection,
    SceneFile, TrajectoryFile,
};
use super::{Goal, Scene, SceneError, TrajectorySettings};
use crate::collision::Ball;
use crate::plan::{Algorithm, MAX_ITERATIONS, PlannerConfig};
use crate::robot::{Convention, Link, LinkCylinder, Pose, Robot, pose_from_rpy};

/// Default joint limits when a link gives none: the seed samples [-π, π].
const DEFAULT_LIMITS: [f64; 2] = [-std::f64::consts::PI, std::f64::consts::PI];
/// Most joints a chain may have; bounds every per-joint allocation.
pub const MAX_JOINTS: usize = 64;
/// Most obstacles a scene may hold.
pub const MAX_OBSTACLES: usize = 100_000;
/// Largest coordinate or length accepted, in metres: beyond it nothing is a robot cell.
pub const MAX_LENGTH: f64 = 1.0e4;

/// Where the text being validated came from, to place errors.
pub struct Source<'a> {
    pub name: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    pub fn error(
        &self,
        span: Option<Range<usize>>,
        key: &str,
        message: impl Into<String>,
    ) -> SceneError {
        SceneError {
            file: self.name.to_string(),
            line: span.map(|s| self.line(&s)),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn at<T>(&self, value: &Spanned<T>, key: &str, message: impl Into<String>) -> SceneError {
        self.error(Some(value.span()), key, message)
    }

    /// A TOML or serde error as one line.
    pub fn toml_error(&self, error: &toml::de::Error) -> SceneError {
        let message = error.message().trim().replace('\n', " ");
        self.error(error.span(), "", message)
    }

    fn finite(&self, value: &Spanned<f64>, key: &str) -> Result<f64, SceneError> {
        let v = *value.get_ref();
        if !v.is_finite() {
            return Err(self.at(value, key, format!("{v} is not a finite number")));
        }
        if v.abs() > MAX_LENGTH {
            return Err(self.at(
                value,
                key,
                format!("{} is out of range (|x| <= {MAX_LENGTH})", shown(v)),
            ));
        }
        Ok(v)
    }

    fn finite_all<const N: usize>(
        &self,
        value: &Spanned<[f64; N]>,
        key: &str,
    ) -> Result<[f64; N], SceneError> {
        let v = *value.get_ref();
        if let Some(bad) = v.iter().find(|x| !x.is_finite() || x.abs() > MAX_LENGTH) {
            let bad = shown(*bad);
            return Err(self.at(value, key, format!("{bad} is not a finite number in range")));
        }
        Ok(v)
    }

    fn positive(&self, value: &Spanned<f64>, key: &str) -> Result<f64, SceneError> {
        let v = self.finite(value, key)?;
        if v <= 0.0 {
            return Err(self.at(value, key, format!("must be > 0, got {}", shown(v))));
        }
        Ok(v)
    }

    fn limits(&self, value: &Spanned<[f64; 2]>, key: &str) -> Result<[f64; 2], SceneError> {
        let [lo, hi] = self.finite_all(value, key)?;
        if lo >= hi {
            return Err(self.at(
                value,
                key,
                format!(
                    "lower limit {} must be < upper limit {}",
                    shown(lo),
                    shown(hi)
                ),
            ));
        }
        Ok([lo, hi])
    }
}

/// Validates a robot file's content.
pub fn robot_from_file(src: &Source, file: RobotFile) -> Result<Robot, SceneError> {
    build_robot(
        src,
        file.name,
        file.convention,
        file.base,
        Some(file.links),
        Some(file.cylinders),
        None,
    )
}

#[allow(clippy::too_many_arguments)]
fn build_robot(
    src: &Source,
    name: Option<String>,
    convention: Option<Convention>,
    base: Option<Spanned<super::file::BaseFile>>,
    links: Option<Vec<Spanned<LinkFile>>>,
    cylinders: Option<Vec<Spanned<CylinderFile>>>,
    section_span: Option<Range<usize>>,
) -> Result<Robot, SceneError> {
    let base_pose = match &base {
        Some(b) => {
            let value = b.get_ref();
            let check = |v: [f64; 3]| v.iter().all(|x| x.is_finite() && x.abs() <= MAX_LENGTH);
            if !check(value.translation) || !check(value.rpy) {
                return Err(src.at(b, "base", "translation and rpy must be finite numbers"));
            }
            pose_from_rpy(value.translation, value.rpy)
        }
        None => Pose::identity(),
    };
    let links = links.unwrap_or_default();
    if links.is_empty() {
        return Err(src.error(
            section_span,
            "links",
            "the robot needs at least one [[links]] entry",
        ));
    }
    if links.len() > MAX_JOINTS {
        return Err(src.error(
            Some(links[MAX_JOINTS].span()),
            "links",
            format!(
                "at most {MAX_JOINTS} joints are supported, got {}",
                links.len()
            ),
        ));
    }
    let mut chain = Vec::with_capacity(links.len());
    for (i, link) in links.iter().enumerate() {
        let key = |field: &str| format!("links[{i}].{field} (joint {})", i + 1);
        let l = link.get_ref();
        chain.push(Link {
            alpha: src.finite(&l.alpha, &key("alpha"))?,
            a: src.finite(&l.a, &key("a"))?,
            d: src.finite(&l.d, &key("d"))?,
            offset: match &l.offset {
                Some(o) => src.finite(o, &key("offset"))?,
                None => 0.0,
            },
            limits: match &l.limits {
                Some(lim) => src.limits(lim, &key("limits"))?,
                None => DEFAULT_LIMITS,
            },
        });
    }
    let dof = chain.len();
    let mut bodies = Vec::new();
    for (i, cylinder) in cylinders.unwrap_or_default().iter().enumerate() {
        let key = |field: &str| format!("cylinders[{i}].{field} (cylinder {i})");
        let c = cylinder.get_ref();
        let frame = *c.frame.get_ref();
        if frame < 1 || frame as usize > dof {
            return Err(src.at(
                &c.frame,
                &key("frame"),
                format!("frame {frame} is outside 1..{dof}"),
            ));
        }
        let from = src.finite(&c.from, &key("from"))?;
        let to = src.finite(&c.to, &key("to"))?;
        if from >= to {
            return Err(src.at(
                &c.to,
                &key("to"),
                format!("`from` ({}) must be < `to` ({})", shown(from), shown(to)),
            ));
        }
        bodies.push(LinkCylinder {
            frame: frame as usize,
            axis: c.axis,
            from,
            to,
            radius: src.positive(&c.radius, &key("radius"))?,
        });
    }
    Ok(Robot {
        name: name.unwrap_or_else(|| "robot".to_string()),
        convention: convention.unwrap_or_default(),
        base: base_pose,
        links: chain,
        cylinders: bodies,
        allowed_pairs: None,
    })
}

/// Resolves `[robot] file = ...` to the file's name and text.
pub type RobotResolver<'r> = dyn Fn(&str) -> Result<(String, String), String> + 'r;

fn robot_from_section(
    src: &Source,
    section: &Spanned<RobotSection>,
    builtin: &Robot,
    resolve: &RobotResolver,
) -> Result<Robot, SceneError> {
    let s = section.get_ref();
    let mut robot = match (&s.file, s.has_inline_robot()) {
        (Some(file), true) => {
            return Err(src.at(
                file,
                "robot.file",
                "give either `file` or the robot's keys inline, not both",
            ));
        }
        (Some(file), false) => {
            let (name, text) =
                resolve(file.get_ref()).map_err(|e| src.at(file, "robot.file", e))?;
            let robot_src = Source {
                name: &name,
                text: &text,
            };
            let parsed: RobotFile = toml::from_str(&text).map_err(|e| robot_src.toml_error(&e))?;
            robot_from_file(&robot_src, parsed)?
        }
        (None, true) => build_robot(
            src,
            s.name.clone(),
            s.convention,
            s.base.clone(),
            s.links.clone(),
            s.cylinders.clone(),
            Some(section.span()),
        )?,
        (None, false) => builtin.clone(),
    };
    if let Some(limits) = &s.limits {
        if limits.get_ref().len() != robot.dof() {
            return Err(src.at(
                limits,
                "robot.limits",
                format!(
                    "has {} entries, the robot has {} joints",
                    limits.get_ref().len(),
                    robot.dof()
                ),
            ));
        }
        for (i, (lim, link)) in limits
            .get_ref()
            .iter()
            .zip(robot.links.iter_mut())
            .enumerate()
        {
            link.limits = src.limits(lim, &format!("robot.limits[{i}] (joint {})", i + 1))?;
        }
    }
    Ok(robot)
}

fn joint_vector(
    src: &Source,
    value: &Spanned<Vec<f64>>,
    key: &str,
    robot: &Robot,
) -> Result<Vec<f64>, SceneError> {
    let q = value.get_ref();
    if q.len() != robot.dof() {
        return Err(src.at(
            value,
            key,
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
                key,
                format!("joint {} is {v}, not a finite number", j + 1),
            ));
        }
        let [lo, hi] = link.limits;
        if *v < lo || *v > hi {
            return Err(src.at(
                value,
                key,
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
    let key = |field: &str| format!("obstacles[{index}].{field} (obstacle {index})");
    Ok(Ball {
        center: src.finite_all(&o.center, &key("center"))?,
        radius: src.positive(&o.radius, &key("radius"))?,
    })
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
            "goal",
            format!("give exactly one of `q`, `target` or `pose` (got {given})"),
        ));
    }
    if let Some(q) = &v.q {
        return Ok(Goal::Joints(joint_vector(src, q, "goal.q", robot)?));
    }
    if let Some(t) = &v.target {
        let index = *t.get_ref();
        if index < 0 || index as usize >= obstacles {
            return Err(src.at(
                t,
                "goal.target",
                format!("obstacle {index} does not exist (the scene has {obstacles}, 0-based)"),
            ));
        }
        return Ok(Goal::Target(index as usize));
    }
    let pose = v.pose.as_ref().expect("one goal form is present");
    let p = pose.get_ref();
    let flat: Vec<f64> = p
        .position
        .iter()
        .chain(p.rotation.iter().flatten())
        .copied()
        .collect();
    if flat.iter().any(|x| !x.is_finite()) {
        return Err(src.at(
            pose,
            "goal.pose",
            "position and rotation must be finite numbers",
        ));
    }
    let r = p.rotation;
    let m = Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    );
    let orthonormal =
        (m * m.transpose() - Matrix3::identity()).norm() < 1e-6 && m.determinant() > 0.0;
    if !orthonormal {
        return Err(src.at(
            pose,
            "goal.pose.rotation",
            "is not a rotation matrix (orthonormal, det = +1)",
        ));
    }
    Ok(Goal::Pose(Pose::from_parts(
        Translation3::new(p.position[0], p.position[1], p.position[2]),
        Rotation3::from_matrix_unchecked(m),
    )))
}

fn planner(src: &Source, p: Option<&PlannerFile>) -> Result<PlannerConfig, SceneError> {
    let mut config = PlannerConfig::default();
    let Some(p) = p else {
        return Ok(config);
    };
    if let Some(a) = &p.algorithm {
        config.algorithm = a
            .get_ref()
            .parse::<Algorithm>()
            .map_err(|e| src.at(a, "planner.algorithm", e))?;
    }
    if let Some(s) = &p.step_deg {
        config.step = src.positive(s, "planner.step_deg")?.to_radians();
    }
    if let Some(k) = &p.kp {
        let kp = src.finite(k, "planner.kp")?;
        if kp < 0.0 {
            return Err(src.at(k, "planner.kp", format!("must be >= 0, got {}", shown(kp))));
        }
        config.kp = kp;
    }
    if let Some(m) = &p.max_iterations {
        let v = *m.get_ref();
        if v < 1 || v as u64 > MAX_ITERATIONS {
            return Err(src.at(
                m,
                "planner.max_iterations",
                format!("must be in 1..={MAX_ITERATIONS}, got {v}"),
            ));
        }
        config.max_iterations = v as u64;
    }
    if let Some(s) = &p.seed {
        let v = *s.get_ref();
        if v < 0 {
            return Err(src.at(s, "planner.seed", format!("must be >= 0, got {v}")));
        }
        config.seed = v as u64;
    }
    if let Some(b) = &p.goal_bias {
        let v = src.finite(b, "planner.goal_bias")?;
        if !(0.0..=1.0).contains(&v) {
            return Err(src.at(
                b,
                "planner.goal_bias",
                format!("must be in [0, 1], got {}", shown(v)),
            ));
        }
        config.goal_bias = Some(v);
    }
    if let Some(r) = &p.range_deg {
        config.range = src.positive(r, "planner.range_deg")?.to_radians();
    }
    if let Some(t) = &p.time_budget_ms {
        config.time_budget_ms = Some(src.positive(t, "planner.time_budget_ms")?);
    }
    Ok(config)
}

fn trajectory(src: &Source, t: Option<&TrajectoryFile>) -> Result<TrajectorySettings, SceneError> {
    let mut settings = TrajectorySettings::default();
    let Some(t) = t else {
        return Ok(settings);
    };
    if let Some(m) = &t.method {
        settings.method = m
            .get_ref()
            .parse::<crate::traj::Method>()
            .map_err(|e| src.at(m, "trajectory.method", e))?;
    }
    if let Some(dt) = &t.dt {
        let v = src.positive(dt, "trajectory.dt")?;
        if v < super::MIN_DT {
            return Err(src.at(
                dt,
                "trajectory.dt",
                format!("must be >= {} s, got {}", super::MIN_DT, shown(v)),
            ));
        }
        settings.dt = v;
    }
    if let Some(v) = &t.v_max {
        settings.v_max = src.positive(v, "trajectory.v_max")?;
    }
    if let Some(a) = &t.a_max {
        settings.a_max = src.positive(a, "trajectory.a_max")?;
    }
    Ok(settings)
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
        Some(c) => {
            let v = src.finite(c, "clearance")?;
            if v < 0.0 {
                return Err(src.at(c, "clearance", format!("must be >= 0, got {}", shown(v))));
            }
            v
        }
        None => super::DEFAULT_CLEARANCE,
    };
    if file.obstacles.len() > MAX_OBSTACLES {
        return Err(src.at(
            &file.obstacles[MAX_OBSTACLES],
            "obstacles",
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
        Some(s) => joint_vector(src, &s.get_ref().q, "start.q", &robot)?,
        None => {
            let zero = vec![0.0; robot.dof()];
            if !robot.within_limits(&zero) {
                return Err(src.error(
                    None,
                    "start",
                    "missing, and the zero configuration is outside the limits",
                ));
            }
            zero
        }
    };
    let goal = match &file.goal {
        Some(g) => Some(goal(src, g, &robot, obstacles.len())?),
        None => None,
    };
    Ok(Scene {
        name: file.name.unwrap_or_else(|| "scene".to_string()),
        clearance,
        robot,
        obstacles,
        start,
        goal,
        planner: planner(src, file.planner.as_ref())?,
        trajectory: trajectory(src, file.trajectory.as_ref())?,
    })
}

/// A number for a message: as Display writes it, but in exponent notation where Display would
/// spell out hundreds of digits (1e300) or leading zeros (1e-300).
fn shown(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
