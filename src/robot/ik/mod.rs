//! Inverse kinematics: the Puma closed form where the DH table allows it, else a numeric
//! damped-least-squares solver with restarts. Both return every solution found within the
//! joint limits, nearest to a reference configuration first.

mod branch;
mod closed_form;
mod numeric;

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

pub use branch::{Branch, Elbow, Shoulder, puma_branch};
pub use closed_form::puma_closed_form_applies;
pub use numeric::{NumericIkOptions, solve_numeric};

use super::chain::{Pose, Robot};

/// Position (m) and orientation (rad) residual a solution must reach to be returned.
pub const IK_TOLERANCE: f64 = 1e-9;

/// The seed's "touch ball" orientation: the tool's z axis points along world +x.
pub fn touch_rotation() -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(Matrix3::new(
        0.0, 0.0, 1.0, //
        0.0, -1.0, 0.0, //
        1.0, 0.0, 0.0,
    ))
}

/// The seed's goal pose for touching a ball centred at `center`.
pub fn touch_pose(center: [f64; 3]) -> Pose {
    Pose::from_parts(
        Translation3::new(center[0], center[1], center[2]),
        touch_rotation(),
    )
}

/// Position and orientation error of the tool at `q` against `target`, world frame.
pub fn pose_error(robot: &Robot, q: &[f64], target: &Pose) -> (Vector3<f64>, Vector3<f64>) {
    let tool = robot.tool_pose(q);
    pose_error_of(&tool, target)
}

/// Twist-like error from `current` to `target`: translation and rotation vector (world frame).
pub fn pose_error_of(current: &Pose, target: &Pose) -> (Vector3<f64>, Vector3<f64>) {
    let position = target.translation.vector - current.translation.vector;
    // Through a quaternion: the matrix log's acos loses half the digits for small angles.
    let delta = target.rotation * current.rotation.inverse();
    let rotation = UnitQuaternion::from_rotation_matrix(&delta).scaled_axis();
    (position, rotation)
}

/// All IK solutions within limits that reproduce `target`, nearest to `near` first.
pub fn solve_ik(robot: &Robot, target: &Pose, near: &[f64]) -> Vec<Vec<f64>> {
    if puma_closed_form_applies(robot) {
        closed_form::solve(robot, target, near)
    } else {
        solve_numeric(robot, target, near, &NumericIkOptions::default())
    }
}

/// Most 2π-shifted variants of one solution: every joint whose limits span more than a turn
/// would otherwise multiply them (4 shifts on each of 8 joints gave 65 536 variants).
const MAX_SHIFT_VARIANTS: usize = 64;

/// The 2π-shifts of `q` (joint by joint) within the limits: per joint the shift nearest
/// `near` and, while fewer than [`MAX_SHIFT_VARIANTS`] variants are held, the next nearest.
/// The variant nearest `near` is always among them.
fn limit_shifts(robot: &Robot, q: &[f64], near: &[f64]) -> Vec<Vec<f64>> {
    // The common case: limits narrower than a turn leave at most one shift per joint.
    let narrow = robot.links.iter().all(|l| l.limits[1] - l.limits[0] < TAU);
    if narrow {
        let mut single = Vec::with_capacity(q.len());
        for (link, &value) in robot.links.iter().zip(q) {
            let [lo, hi] = link.limits;
            let shifted = value + ((lo - value) / TAU).ceil() * TAU;
            if shifted > hi {
                return Vec::new();
            }
            single.push(shifted);
        }
        return vec![single];
    }
    let mut out = vec![Vec::with_capacity(q.len())];
    for (j, (link, &value)) in robot.links.iter().zip(q).enumerate() {
        let [lo, hi] = link.limits;
        let reference = near.get(j).copied().unwrap_or(value);
        let nearest = ((reference - value) / TAU).round();
        let mut shifts: Vec<f64> = [nearest - 1.0, nearest, nearest + 1.0]
            .iter()
            .map(|k| value + k * TAU)
            .filter(|v| *v >= lo && *v <= hi)
            .collect();
        if shifts.is_empty() {
            // The reference lies far outside the limits: the shift nearest it is at a limit.
            let first = value + ((lo - value) / TAU).ceil() * TAU;
            let last = value + ((hi - value) / TAU).floor() * TAU;
            shifts = [first, last]
                .into_iter()
                .filter(|v| *v >= lo && *v <= hi)
                .collect();
        }
        shifts.sort_by(|a, b| (a - reference).abs().total_cmp(&(b - reference).abs()));
        shifts.dedup();
        let keep = if out.len() * 2 <= MAX_SHIFT_VARIANTS {
            2
        } else {
            1
        };
        shifts.truncate(keep);
        if shifts.is_empty() {
            return Vec::new();
        }
        out = out
            .into_iter()
            .flat_map(|prefix| {
                shifts.iter().map(move |&v| {
                    let mut next = prefix.clone();
                    next.push(v);
                    next
                })
            })
            .collect();
    }
    out
}

/// Removes near-duplicates and sorts by Euclidean joint distance to `near`.
fn dedupe_and_sort(mut solutions: Vec<Vec<f64>>, near: &[f64]) -> Vec<Vec<f64>> {
    let distance = |q: &[f64]| -> f64 {
        q.iter()
            .zip(near)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
    };
    solutions.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
    let mut unique: Vec<Vec<f64>> = Vec::with_capacity(solutions.len());
    for candidate in solutions {
        let duplicate = unique
            .iter()
            .any(|u| u.iter().zip(&candidate).all(|(a, b)| (a - b).abs() < 1e-7));
        if !duplicate {
            unique.push(candidate);
        }
    }
    unique
}

/// Residual norms (position m, orientation rad) of `q` against `target`.
fn residual(robot: &Robot, q: &[f64], target: &Pose) -> (f64, f64) {
    let (p, r) = pose_error(robot, q, target);
    (p.norm(), r.norm())
}

fn reaches(robot: &Robot, q: &[f64], target: &Pose) -> bool {
    let (p, r) = residual(robot, q, target);
    p <= IK_TOLERANCE && r <= IK_TOLERANCE
}
