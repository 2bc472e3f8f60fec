//! Scene and robot files (README, "Files"): reading, validation, writing, and the built-in assets.

mod assets;
pub mod bench;
mod check;
mod error;
mod file;
mod plan_json;
mod query;
mod read_robot;
mod validate;
mod write;

use std::path::{Component, Path, PathBuf};

pub use assets::{BUILTIN_SCENES, builtin_robot, builtin_scene, builtin_scene_text};
pub use check::{
    MAX_ANGLE, MAX_DURATION, MAX_JOINTS, MAX_LENGTH, MAX_OBSTACLES, MAX_RATE, MIN_DT,
    MIN_RANGE_DEG, MIN_STEP_DEG, check_robot,
};
pub use error::{
    BaseField, CylinderField, Field, FieldError, LinkField, ObstacleField, PlannerField,
    RobotField, SceneError, TrajectoryField, one_line,
};
pub use plan_json::plan_json;
pub use query::{PlanError, PlanFailure, Planned, SMOOTHING_ROUNDS, Searched};
pub use write::scene_toml;

use crate::collision::{Ball, CollisionWorld, WorldOptions, balls};
use crate::plan::PlannerConfig;
use crate::robot::{Pose, Robot};
use crate::traj::Method;
use error::Source;

/// The seed's clearance, metres.
pub const DEFAULT_CLEARANCE: f64 = 0.01;

/// What the planner should reach.
#[derive(Debug, Clone, PartialEq)]
pub enum Goal {
    Joints(Vec<f64>),
    /// Touch this obstacle (0-based) in the seed's pose; it is left out of collision checks.
    Target(usize),
    Pose(Pose),
}

/// A joint limit as the files give it: one number for every joint, or one per joint.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum JointLimit {
    Same(f64),
    PerJoint(Vec<f64>),
}

impl JointLimit {
    /// The limit of each of `dof` joints (a per-joint list is validated to have `dof`).
    pub fn per_joint(&self, dof: usize) -> Vec<f64> {
        match self {
            JointLimit::Same(v) => vec![*v; dof],
            JointLimit::PerJoint(v) => v.clone(),
        }
    }

    /// The one value when every joint has it, for a single editor field.
    pub fn same(&self) -> Option<f64> {
        match self {
            JointLimit::Same(v) => Some(*v),
            JointLimit::PerJoint(v) => v
                .split_first()
                .filter(|(first, rest)| rest.iter().all(|x| x == *first))
                .map(|(first, _)| *first),
        }
    }

    /// The largest joint's limit.
    pub fn largest(&self) -> f64 {
        match self {
            JointLimit::Same(v) => *v,
            JointLimit::PerJoint(v) => v.iter().copied().fold(0.0, f64::max),
        }
    }
}

/// The `[trajectory]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySettings {
    pub method: Method,
    pub dt: f64,
    /// Joint speed limits, rad/s.
    pub v_max: JointLimit,
    /// Joint acceleration limits, rad/s².
    pub a_max: JointLimit,
    /// Joint jerk limits, rad/s³ (time-optimal only); `None`: jerk is free.
    pub j_max: Option<JointLimit>,
}

impl Default for TrajectorySettings {
    fn default() -> Self {
        Self {
            method: Method::MinJerk,
            dt: 0.01,
            v_max: JointLimit::Same(1.0),
            a_max: JointLimit::Same(2.0),
            j_max: None,
        }
    }
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub clearance: f64,
    pub robot: Robot,
    pub obstacles: Vec<Ball>,
    pub start: Vec<f64>,
    pub goal: Option<Goal>,
    /// With a target or pose goal: the planner goes to its IK solution nearest this
    /// configuration (free ones only); `None`: nearest the start.
    pub goal_near: Option<Vec<f64>>,
    pub planner: PlannerConfig,
    pub trajectory: TrajectorySettings,
    /// The floor and self-collision (`[world]`); balls-only is the seed's model.
    pub world: WorldOptions,
}

impl Scene {
    /// Parses and validates scene text; `name` places errors, `base_dir` resolves robot files.
    pub fn parse(text: &str, name: &str, base_dir: Option<&Path>) -> Result<Scene, SceneError> {
        let src = Source { name, text };
        let parsed: file::SceneFile = toml::from_str(text).map_err(|e| src.toml_error(&e))?;
        let resolve = |relative: &str| resolve_robot_file(base_dir, relative);
        validate::scene_from_file(&src, parsed, &builtin_robot(), &resolve)
    }

    /// Loads a scene file from disk; a path that does not exist but names a built-in scene
    /// (e.g. `seed`) loads that.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let display = path.display().to_string();
        match read_text(path) {
            Ok(text) => Scene::parse(&text, &display, path.parent()),
            Err(err) => {
                let stem = path.to_string_lossy();
                match builtin_scene(stem.trim_end_matches(".toml")) {
                    Some(scene) if !path.exists() => Ok(scene),
                    _ => Err(SceneError {
                        file: display,
                        line: None,
                        field: None,
                        message: format!("cannot read: {err}"),
                    }),
                }
            }
        }
    }

    /// The collision world of the scene (the touched target, if any, left out).
    pub fn collision_world(&self) -> CollisionWorld {
        CollisionWorld::new(
            self.robot.clone(),
            balls(&self.obstacles),
            &self.ignored_obstacles(),
            self.clearance,
        )
        .with_world(self.world)
    }

    /// Obstacles left out of collision checks: the touched target.
    pub fn ignored_obstacles(&self) -> Vec<usize> {
        match self.goal {
            Some(Goal::Target(k)) => vec![k],
            _ => Vec::new(),
        }
    }
}

/// Largest input file read, bytes: far past any scene (100 000 obstacles are some 6 MB), and a
/// bound on what `armviz plan /dev/zero` reads before it says so.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// The text of the file at `path`, refused past [`MAX_FILE_BYTES`].
pub fn read_text(path: &Path) -> std::io::Result<String> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    // The size first: the cut may fall inside a character.
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(past_input_limit("larger than"));
    }
    utf8_text(bytes)
}

/// The error of an input cut at [`MAX_FILE_BYTES`]: `what` ("larger than") the limit.
pub(crate) fn past_input_limit(what: &str) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::FileTooLarge,
        format!("{what} {} MiB", MAX_FILE_BYTES >> 20),
    )
}

/// `bytes` as text, in the words `read_to_string` uses for bytes that are not UTF-8.
pub(crate) fn utf8_text(bytes: Vec<u8>) -> std::io::Result<String> {
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// Reads a robot file named relative to the scene's folder; built-in scenes resolve against
/// the embedded `assets/` tree.
fn resolve_robot_file(base_dir: Option<&Path>, relative: &str) -> Result<(String, String), String> {
    if let Some(dir) = base_dir {
        let path = dir.join(relative);
        return read_text(&path)
            .map(|text| (path.display().to_string(), text))
            .map_err(|e| format!("cannot read robot file {}: {e}", path.display()));
    }
    let normalised = normalise(&Path::new("scenes").join(relative));
    assets::builtin_file(&normalised)
        .map(|text| (format!("assets/{}", normalised.display()), text.to_string()))
        .ok_or_else(|| format!("no built-in robot file `{relative}`"))
}

fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// Validates a robot file on its own.
pub fn parse_robot(text: &str, name: &str) -> Result<Robot, SceneError> {
    let src = Source { name, text };
    let parsed: file::RobotFile = toml::from_str(text).map_err(|e| src.toml_error(&e))?;
    read_robot::robot_from_file(&src, &parsed)
}
