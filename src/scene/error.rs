//! Validation errors as data: the field a problem is in, as a path of enums, and the message.
//! The TOML key a message names (`links[2].a (joint 3)`) is written from the field, so the
//! window can point at the cell and a file error at the line without reading the text back.

use std::fmt;
use std::ops::Range;

use toml::Spanned;

/// A field of a robot: a robot file's keys, or those of a scene's inline `[robot]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotField {
    Base(BaseField),
    /// The list of links as a whole (none, or too many).
    Links,
    Link(usize, LinkField),
    Cylinder(usize, CylinderField),
    /// `allowed_pairs[i]`.
    AllowedPair(usize),
}

/// A part of the base transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseField {
    /// Component x, y or z (0, 1, 2) of the translation.
    Translation(usize),
    /// The rotation (`rpy` in files).
    Rotation,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkField {
    Alpha,
    A,
    D,
    Offset,
    LimitLo,
    LimitHi,
    /// Both limits: they are out of order.
    Limits,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CylinderField {
    Frame,
    From,
    To,
    /// `from` and `to`: they are out of order (files report it at `to`).
    FromTo,
    Radius,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObstacleField {
    Center,
    Radius,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerField {
    Algorithm,
    StepDeg,
    Kp,
    MaxIterations,
    Seed,
    GoalBias,
    RangeDeg,
    TimeBudgetMs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajectoryField {
    Method,
    Dt,
    VMax,
    AMax,
    JMax,
}

/// A field of a scene file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    Clearance,
    /// A key of the robot, in a robot file or inline in `[robot]`.
    Robot(RobotField),
    /// `[robot] file`.
    RobotFile,
    /// `[robot] limits` as a whole (its length).
    RobotLimits,
    /// One joint's entry of `[robot] limits`.
    RobotLimit(usize),
    /// The list of obstacles as a whole (too many).
    Obstacles,
    Obstacle(usize, ObstacleField),
    /// `[start]` as a whole (missing).
    Start,
    StartQ,
    /// `[goal]` as a whole (not exactly one form).
    Goal,
    GoalQ,
    GoalTarget,
    GoalNear,
    GoalPose,
    GoalRotation,
    Planner(PlannerField),
    Trajectory(TrajectoryField),
    /// `[world] floor_z`.
    FloorZ,
}

impl fmt::Display for LinkField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LinkField::Alpha => "alpha",
            LinkField::A => "a",
            LinkField::D => "d",
            LinkField::Offset => "offset",
            LinkField::LimitLo | LinkField::LimitHi | LinkField::Limits => "limits",
        })
    }
}

impl fmt::Display for CylinderField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CylinderField::Frame => "frame",
            CylinderField::From => "from",
            CylinderField::To | CylinderField::FromTo => "to",
            CylinderField::Radius => "radius",
        })
    }
}

impl fmt::Display for RobotField {
    /// The key as the robot file spells it, with the 1-based joint or 0-based cylinder.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RobotField::Base(_) => f.write_str("base"),
            RobotField::Links => f.write_str("links"),
            RobotField::Link(i, field) => write!(f, "links[{i}].{field} (joint {})", i + 1),
            RobotField::Cylinder(i, field) => write!(f, "cylinders[{i}].{field} (cylinder {i})"),
            RobotField::AllowedPair(i) => write!(f, "allowed_pairs[{i}]"),
        }
    }
}

impl fmt::Display for PlannerField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PlannerField::Algorithm => "algorithm",
            PlannerField::StepDeg => "step_deg",
            PlannerField::Kp => "kp",
            PlannerField::MaxIterations => "max_iterations",
            PlannerField::Seed => "seed",
            PlannerField::GoalBias => "goal_bias",
            PlannerField::RangeDeg => "range_deg",
            PlannerField::TimeBudgetMs => "time_budget_ms",
        })
    }
}

impl fmt::Display for TrajectoryField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TrajectoryField::Method => "method",
            TrajectoryField::Dt => "dt",
            TrajectoryField::VMax => "v_max",
            TrajectoryField::AMax => "a_max",
            TrajectoryField::JMax => "j_max",
        })
    }
}

impl fmt::Display for Field {
    /// The key as the scene file spells it, e.g. `obstacles[1].radius (obstacle 1)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Field::Clearance => f.write_str("clearance"),
            Field::Robot(field) => field.fmt(f),
            Field::RobotFile => f.write_str("robot.file"),
            Field::RobotLimits => f.write_str("robot.limits"),
            Field::RobotLimit(i) => write!(f, "robot.limits[{i}] (joint {})", i + 1),
            Field::Obstacles => f.write_str("obstacles"),
            Field::Obstacle(i, field) => {
                let key = match field {
                    ObstacleField::Center => "center",
                    ObstacleField::Radius => "radius",
                };
                write!(f, "obstacles[{i}].{key} (obstacle {i})")
            }
            Field::Start => f.write_str("start"),
            Field::StartQ => f.write_str("start.q"),
            Field::Goal => f.write_str("goal"),
            Field::GoalQ => f.write_str("goal.q"),
            Field::GoalTarget => f.write_str("goal.target"),
            Field::GoalNear => f.write_str("goal.near"),
            Field::GoalPose => f.write_str("goal.pose"),
            Field::GoalRotation => f.write_str("goal.pose.rotation"),
            Field::Planner(field) => write!(f, "planner.{field}"),
            Field::Trajectory(field) => write!(f, "trajectory.{field}"),
            Field::FloorZ => f.write_str("world.floor_z"),
        }
    }
}

impl From<RobotField> for Field {
    fn from(field: RobotField) -> Self {
        Field::Robot(field)
    }
}

/// What is wrong with one field of a model, before any file places it: `key: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct FieldError<F = Field> {
    pub field: F,
    pub message: String,
}

impl<F> FieldError<F> {
    pub fn new(field: F, message: impl Into<String>) -> Self {
        Self {
            field,
            message: message.into(),
        }
    }

    /// The same problem, its field seen from a larger model (a link's field as a robot's).
    pub fn within<G>(self, outer: impl FnOnce(F) -> G) -> FieldError<G> {
        FieldError {
            field: outer(self.field),
            message: self.message,
        }
    }
}

/// One line naming the file, line, key and reason: `file:line: key: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SceneError {
    pub file: String,
    pub line: Option<usize>,
    /// None where the problem is not in one field (TOML syntax, an unreadable file).
    pub field: Option<Field>,
    pub message: String,
}

impl fmt::Display for SceneError {
    /// One line: line breaks that the file's text put into a name or message are escaped.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", one_line(&self.file))?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": {field}")?;
        }
        write!(f, ": {}", one_line(&self.message))
    }
}

/// `text` with `\n` and `\r` escaped, so that a message quoting user text stays one line.
pub fn one_line(text: &str) -> std::borrow::Cow<'_, str> {
    if text.contains(['\n', '\r']) {
        text.replace('\n', "\\n").replace('\r', "\\r").into()
    } else {
        text.into()
    }
}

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

    /// `error` placed in this file, at the line of `span`.
    pub(super) fn place(&self, span: Option<Range<usize>>, error: FieldError) -> SceneError {
        SceneError {
            file: self.name.to_string(),
            line: span.map(|s| self.line(&s)),
            field: Some(error.field),
            message: error.message,
        }
    }

    pub(super) fn at<T>(
        &self,
        value: &Spanned<T>,
        field: Field,
        message: impl Into<String>,
    ) -> SceneError {
        self.place(Some(value.span()), FieldError::new(field, message))
    }

    /// A TOML or serde error as one line.
    pub fn toml_error(&self, error: &toml::de::Error) -> SceneError {
        SceneError {
            file: self.name.to_string(),
            line: error.span().map(|s| self.line(&s)),
            field: None,
            message: error.message().trim().replace('\n', " "),
        }
    }

    /// The number at `value`, when `check` accepts it.
    pub(super) fn number(
        &self,
        value: &Spanned<f64>,
        field: Field,
        check: impl FnOnce(f64) -> Result<f64, String>,
    ) -> Result<f64, SceneError> {
        check(*value.get_ref()).map_err(|message| self.at(value, field, message))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_spelled_as_the_files_spell_them() {
        let cases = [
            (
                Field::Robot(RobotField::Link(2, LinkField::LimitHi)),
                "links[2].limits (joint 3)",
            ),
            (
                Field::Robot(RobotField::Cylinder(0, CylinderField::FromTo)),
                "cylinders[0].to (cylinder 0)",
            ),
            (
                Field::Robot(RobotField::Base(BaseField::Translation(1))),
                "base",
            ),
            (
                Field::Obstacle(1, ObstacleField::Radius),
                "obstacles[1].radius (obstacle 1)",
            ),
            (Field::RobotLimit(0), "robot.limits[0] (joint 1)"),
            (
                Field::Planner(PlannerField::TimeBudgetMs),
                "planner.time_budget_ms",
            ),
            (Field::Trajectory(TrajectoryField::VMax), "trajectory.v_max"),
            (Field::GoalRotation, "goal.pose.rotation"),
        ];
        for (field, key) in cases {
            assert_eq!(field.to_string(), key);
        }
    }

    #[test]
    fn a_scene_error_is_one_line_with_file_line_and_key() {
        let error = SceneError {
            file: "a\nb.toml".into(),
            line: Some(4),
            field: Some(Field::Clearance),
            message: "must be >= 0, got -1".into(),
        };
        assert_eq!(
            error.to_string(),
            "a\\nb.toml:4: clearance: must be >= 0, got -1"
        );
        let unplaced = SceneError {
            line: None,
            field: None,
            ..error
        };
        assert_eq!(unplaced.to_string(), "a\\nb.toml: must be >= 0, got -1");
        let field = FieldError::new(LinkField::A, "1e300 is out of range")
            .within(|f| RobotField::Link(0, f));
        assert_eq!(
            field.to_string(),
            "links[0].a (joint 1): 1e300 is out of range"
        );
    }
}
