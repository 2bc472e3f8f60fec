//! The rules a model keeps, checked on the model itself: the window checks an edited robot
//! directly, and the file reader checks what it built from a file the same way (adding the
//! file and line). Each kind of number has its own range: a length, an angle, a gain or rate,
//! a duration.

use super::error::{BaseField, CylinderField, FieldError, LinkField, ObstacleField, RobotField};
use crate::collision::Ball;
use crate::names::shown;
use crate::robot::{Link, LinkCylinder, Pose, Robot};

/// Most joints a chain may have; bounds every per-joint allocation.
pub const MAX_JOINTS: usize = 64;
/// Most obstacles a scene may hold.
pub const MAX_OBSTACLES: usize = 100_000;
/// Largest coordinate or length accepted, in metres: beyond it nothing is a robot cell.
pub const MAX_LENGTH: f64 = 1.0e4;
/// Largest angle accepted, in radians (some 1600 turns): a joint that wide still has its
/// sine, cosine and joint-space distances to about 1e-12.
pub const MAX_ANGLE: f64 = 1.0e4;
/// Largest gain or joint rate limit accepted (`kp`; `v_max` in rad/s, `a_max` in rad/s²):
/// far past any arm, and small enough that steering and time allocation stay well inside f64.
pub const MAX_RATE: f64 = 1.0e4;
/// Longest duration accepted, in seconds (a day): the control period and the time budget.
pub const MAX_DURATION: f64 = 86_400.0;
/// Smallest control period accepted, seconds.
pub const MIN_DT: f64 = 1e-6;
/// Smallest RRT step accepted, degrees: the window's lower end, far below any useful step (the
/// seed's is 0.2°); a step of 1e-300° made no progress at all, at 50 ms an iteration.
pub const MIN_STEP_DEG: f64 = 0.01;
/// Smallest RRT-Connect range accepted, degrees: a connect runs step after step within one
/// iteration, so the range bounds how long an iteration can take (3 rad in 344 steps).
pub const MIN_RANGE_DEG: f64 = 0.5;

/// `v`, when it is a finite number.
pub(super) fn finite(v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{v} is not a finite number"))
    }
}

/// `v`, when it is finite and within ±`max`.
pub(super) fn within(v: f64, max: f64) -> Result<f64, String> {
    if finite(v)?.abs() > max {
        return Err(format!(
            "{} is out of range (|x| <= {})",
            shown(v),
            shown(max)
        ));
    }
    Ok(v)
}

/// `v`, when it is within ±`max` and above 0.
pub(super) fn positive(v: f64, max: f64) -> Result<f64, String> {
    if within(v, max)? <= 0.0 {
        return Err(format!("must be > 0, got {}", shown(v)));
    }
    Ok(v)
}

/// `v`, when it is within ±`max` and at least `min` (> 0).
pub(super) fn at_least(v: f64, min: f64, max: f64) -> Result<f64, String> {
    if within(v, max)? < min {
        return Err(format!("must be >= {}, got {}", shown(min), shown(v)));
    }
    Ok(v)
}

/// `v`, when it is within ±`max` and not below 0.
pub(super) fn not_negative(v: f64, max: f64) -> Result<f64, String> {
    if within(v, max)? < 0.0 {
        return Err(format!("must be >= 0, got {}", shown(v)));
    }
    Ok(v)
}

/// `values`, when each is finite and within ±`max`.
pub(super) fn all_within<const N: usize>(values: [f64; N], max: f64) -> Result<[f64; N], String> {
    match values.iter().find(|x| !x.is_finite() || x.abs() > max) {
        Some(bad) => Err(format!("{} is not a finite number in range", shown(*bad))),
        None => Ok(values),
    }
}

/// A 1-based link frame as an index, when the chain has it.
pub(super) fn frame_index<T>(frame: T, dof: usize) -> Result<usize, String>
where
    T: TryInto<usize> + std::fmt::Display + Copy,
{
    frame
        .try_into()
        .ok()
        .filter(|f| (0..=dof).contains(f))
        .ok_or_else(|| format!("frame {frame} is outside 0..{dof} (0 is the base)"))
}

const BASE_NOT_FINITE: &str = "translation and rpy must be finite numbers";

/// The base's roll, pitch and yaw as a file gives them: the pose built from them only shows
/// whether they were finite, not whether they were in range.
pub(super) fn check_rpy(rpy: [f64; 3]) -> Result<[f64; 3], FieldError<BaseField>> {
    all_within(rpy, MAX_ANGLE).map_err(|_| FieldError::new(BaseField::Rotation, BASE_NOT_FINITE))
}

fn check_base(base: &Pose) -> Result<(), FieldError<BaseField>> {
    let translation = base.translation.vector;
    if let Some(axis) = (0..3).find(|&k| within(translation[k], MAX_LENGTH).is_err()) {
        return Err(FieldError::new(
            BaseField::Translation(axis),
            BASE_NOT_FINITE,
        ));
    }
    if base.rotation.matrix().iter().any(|x| !x.is_finite()) {
        return Err(FieldError::new(BaseField::Rotation, BASE_NOT_FINITE));
    }
    Ok(())
}

/// A joint's `[lo, hi]`: two angles in order.
pub(super) fn check_limits([lo, hi]: [f64; 2]) -> Result<(), FieldError<LinkField>> {
    for (v, field) in [(lo, LinkField::LimitLo), (hi, LinkField::LimitHi)] {
        all_within([v], MAX_ANGLE).map_err(|message| FieldError::new(field, message))?;
    }
    if lo >= hi {
        return Err(FieldError::new(
            LinkField::Limits,
            format!(
                "lower limit {} must be < upper limit {}",
                shown(lo),
                shown(hi)
            ),
        ));
    }
    Ok(())
}

fn check_link(link: &Link) -> Result<(), FieldError<LinkField>> {
    let numbers = [
        (link.alpha, MAX_ANGLE, LinkField::Alpha),
        (link.a, MAX_LENGTH, LinkField::A),
        (link.d, MAX_LENGTH, LinkField::D),
        (link.offset, MAX_ANGLE, LinkField::Offset),
    ];
    for (v, max, field) in numbers {
        within(v, max).map_err(|message| FieldError::new(field, message))?;
    }
    check_limits(link.limits)
}

fn check_link_count(count: usize) -> Result<(), String> {
    if count == 0 {
        return Err("the robot needs at least one [[links]] entry".into());
    }
    if count > MAX_JOINTS {
        return Err(format!(
            "at most {MAX_JOINTS} joints are supported, got {count}"
        ));
    }
    Ok(())
}

fn check_cylinder(cylinder: &LinkCylinder, dof: usize) -> Result<(), FieldError<CylinderField>> {
    let at = |field| move |message| FieldError::new(field, message);
    frame_index(cylinder.frame, dof).map_err(at(CylinderField::Frame))?;
    let from = within(cylinder.from, MAX_LENGTH).map_err(at(CylinderField::From))?;
    let to = within(cylinder.to, MAX_LENGTH).map_err(at(CylinderField::To))?;
    if from >= to {
        return Err(FieldError::new(
            CylinderField::FromTo,
            format!("`from` ({}) must be < `to` ({})", shown(from), shown(to)),
        ));
    }
    positive(cylinder.radius, MAX_LENGTH).map_err(at(CylinderField::Radius))?;
    Ok(())
}

/// Checks a robot against the rules of its file, in the file's order: the base, the number
/// of links, each link, each cylinder. The first problem found is returned.
pub fn check_robot(robot: &Robot) -> Result<(), FieldError<RobotField>> {
    check_base(&robot.base).map_err(|e| e.within(RobotField::Base))?;
    check_link_count(robot.dof()).map_err(|message| FieldError::new(RobotField::Links, message))?;
    for (i, link) in robot.links.iter().enumerate() {
        check_link(link).map_err(|e| e.within(|f| RobotField::Link(i, f)))?;
    }
    for (i, cylinder) in robot.cylinders.iter().enumerate() {
        check_cylinder(cylinder, robot.dof())
            .map_err(|e| e.within(|f| RobotField::Cylinder(i, f)))?;
    }
    let count = robot.cylinders.len();
    for (i, [a, b]) in robot.allowed_pairs.iter().flatten().enumerate() {
        if a == b || *a >= count || *b >= count {
            return Err(FieldError::new(
                RobotField::AllowedPair(i),
                format!("[{a}, {b}] must name two different cylinders of 0..{count}"),
            ));
        }
    }
    Ok(())
}

/// Checks an obstacle: a centre in range and a positive radius.
pub(super) fn check_obstacle(ball: &Ball) -> Result<(), FieldError<ObstacleField>> {
    all_within(ball.center, MAX_LENGTH)
        .map_err(|message| FieldError::new(ObstacleField::Center, message))?;
    positive(ball.radius, MAX_LENGTH)
        .map_err(|message| FieldError::new(ObstacleField::Radius, message))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin_robot;

    fn problem(edit: impl FnOnce(&mut Robot)) -> Option<FieldError<RobotField>> {
        let mut robot = builtin_robot();
        edit(&mut robot);
        check_robot(&robot).err()
    }

    #[test]
    fn the_built_in_robot_keeps_the_rules() {
        assert_eq!(problem(|_| {}), None);
    }

    #[test]
    fn each_problem_names_its_field() {
        let field = |edit: fn(&mut Robot)| problem(edit).map(|e| e.field);
        assert_eq!(
            field(|r| r.base.translation.vector.y = f64::NAN),
            Some(RobotField::Base(BaseField::Translation(1)))
        );
        assert_eq!(
            field(|r| r.base = crate::robot::pose_from_rpy([0.0; 3], [0.0, f64::INFINITY, 0.0])),
            Some(RobotField::Base(BaseField::Rotation))
        );
        assert_eq!(field(|r| r.links.clear()), Some(RobotField::Links));
        assert_eq!(
            field(|r| r.links[2].a = 2e4),
            Some(RobotField::Link(2, LinkField::A))
        );
        assert_eq!(
            field(|r| r.links[1].limits[0] = f64::NAN),
            Some(RobotField::Link(1, LinkField::LimitLo))
        );
        assert_eq!(
            field(|r| r.links[1].limits[1] = 1e5),
            Some(RobotField::Link(1, LinkField::LimitHi))
        );
        assert_eq!(
            field(|r| r.links[1].limits = [1.0, -1.0]),
            Some(RobotField::Link(1, LinkField::Limits))
        );
        assert_eq!(
            field(|r| r.cylinders[3].frame = 7),
            Some(RobotField::Cylinder(3, CylinderField::Frame))
        );
        assert_eq!(
            field(|r| r.cylinders[0].from = r.cylinders[0].to),
            Some(RobotField::Cylinder(0, CylinderField::FromTo))
        );
        assert_eq!(
            field(|r| r.cylinders[0].radius = 0.0),
            Some(RobotField::Cylinder(0, CylinderField::Radius))
        );
    }

    #[test]
    fn messages_keep_the_files_wording() {
        let message = |edit: fn(&mut Robot)| problem(edit).map(|e| e.to_string());
        assert_eq!(
            message(|r| r.links[2].limits = [3.5, 1.0]).as_deref(),
            Some("links[2].limits (joint 3): lower limit 3.5 must be < upper limit 1")
        );
        assert_eq!(
            message(|r| r.cylinders[0].radius = -1e300).as_deref(),
            Some("cylinders[0].radius (cylinder 0): -1e300 is out of range (|x| <= 10000)")
        );
        assert_eq!(
            message(|r| r.cylinders[1].frame = 7).as_deref(),
            Some("cylinders[1].frame (cylinder 1): frame 7 is outside 0..6 (0 is the base)")
        );
        assert_eq!(
            message(|r| r.allowed_pairs = Some(vec![[0, 1], [2, 2]])).as_deref(),
            Some("allowed_pairs[1]: [2, 2] must name two different cylinders of 0..9")
        );
    }

    #[test]
    fn each_kind_of_number_has_its_own_range() {
        assert_eq!(within(-1e4, MAX_LENGTH), Ok(-1e4));
        assert_eq!(
            within(1.5e4, MAX_LENGTH),
            Err("15000 is out of range (|x| <= 10000)".to_string())
        );
        assert_eq!(
            finite(f64::NAN),
            Err("NaN is not a finite number".to_string())
        );
        assert_eq!(positive(20_000.0, MAX_DURATION * 1e3), Ok(20_000.0));
        assert_eq!(
            positive(0.0, MAX_RATE),
            Err("must be > 0, got 0".to_string())
        );
        assert_eq!(
            not_negative(-0.5, MAX_LENGTH),
            Err("must be >= 0, got -0.5".to_string())
        );
        assert_eq!(
            frame_index(-1_i64, 6),
            Err("frame -1 is outside 0..6 (0 is the base)".to_string())
        );
        assert_eq!(frame_index(6_i64, 6), Ok(6));
        assert_eq!(frame_index(0_i64, 6), Ok(0));
    }
}
