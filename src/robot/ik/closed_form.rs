//! Closed-form IK for Puma-type arms in modified DH: joint 1 about the base z, joints 2 and 3
//! parallel, and a spherical wrist (axes 4, 5, 6 meet in one point). Up to eight branches:
//! shoulder left/right × elbow up/down × wrist flip.

use nalgebra::{Matrix3, Rotation3};

use super::{dedupe_and_sort, limit_shifts, numeric, reaches};
use crate::robot::chain::{Convention, Link, Pose, Robot, link_transform};

/// Structural tolerance for "this DH value is zero / a right angle".
const STRUCTURE_EPS: f64 = 1e-9;

fn is_zero(x: f64) -> bool {
    x.abs() < STRUCTURE_EPS
}

fn is_right_angle(alpha: f64) -> bool {
    is_zero(alpha.cos()) && is_zero(alpha.sin().abs() - 1.0)
}

/// True when the DH table has the Puma structure this solver assumes.
pub fn puma_closed_form_applies(robot: &Robot) -> bool {
    let l = &robot.links;
    robot.convention == Convention::Modified
        && l.len() == 6
        && is_zero(l[0].alpha.sin())
        && l[0].alpha.cos() > 0.0
        && is_zero(l[0].a)
        && is_right_angle(l[1].alpha)
        && is_zero(l[1].a)
        && is_zero(l[2].alpha.sin())
        && l[2].alpha.cos() > 0.0
        && !is_zero(l[2].a)
        && is_right_angle(l[3].alpha)
        && (!is_zero(l[3].a) || !is_zero(l[3].d))
        && is_right_angle(l[4].alpha)
        && is_zero(l[4].a)
        && is_zero(l[4].d)
        && is_right_angle(l[5].alpha)
        && is_zero(l[5].a)
}

fn rot_x(alpha: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), alpha).matrix()
}

fn rot_z(theta: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), theta).matrix()
}

fn sign(x: f64) -> f64 {
    if x < 0.0 { -1.0 } else { 1.0 }
}

/// Joint angles theta (offsets included) of every branch; not yet limit-checked.
fn branches(links: &[Link], target_in_base: &Pose, theta4_reference: f64) -> Vec<[f64; 6]> {
    let rot = target_in_base.rotation.matrix();
    let wrist = target_in_base.translation.vector - links[5].d * rot.column(2);
    let (px, py, pz) = (wrist.x, wrist.y, wrist.z);

    let s1 = sign(links[1].alpha.sin());
    let shoulder_offset = -s1 * (links[1].d + links[2].d);
    let height = s1 * (pz - links[0].d);
    let a2 = links[2].a;
    let u = links[3].a;
    let v = -sign(links[3].alpha.sin()) * links[3].d;
    let rho = u.hypot(v);
    let phi = v.atan2(u);

    let radial_sq = px * px + py * py - shoulder_offset * shoulder_offset;
    if radial_sq < -1e-12 {
        return Vec::new();
    }
    let radial = radial_sq.max(0.0).sqrt();

    let mut out = Vec::with_capacity(8);
    for r in [radial, -radial] {
        let theta1 = py.atan2(px) - shoulder_offset.atan2(r);
        let k = (r * r + height * height - a2 * a2 - rho * rho) / (2.0 * a2);
        let cos_arg = k / rho;
        if cos_arg.abs() > 1.0 + 1e-12 {
            continue;
        }
        let elbow = cos_arg.clamp(-1.0, 1.0).acos();
        for theta3 in [-phi + elbow, -phi - elbow] {
            let (s3, c3) = theta3.sin_cos();
            let x = a2 + u * c3 - v * s3;
            let y = u * s3 + v * c3;
            let theta2 = height.atan2(r) - y.atan2(x);
            let r03 = *link_transform(Convention::Modified, &links[0], theta1)
                .rotation
                .matrix()
                * link_transform(Convention::Modified, &links[1], theta2)
                    .rotation
                    .matrix()
                * link_transform(Convention::Modified, &links[2], theta3)
                    .rotation
                    .matrix();
            let m = rot_x(links[3].alpha).transpose() * r03.transpose() * rot;
            let s4 = sign(links[4].alpha.sin());
            let s5 = sign(links[5].alpha.sin());
            let c5 = (-s4 * s5 * m[(2, 2)]).clamp(-1.0, 1.0);
            let sin5 = (1.0 - c5 * c5).sqrt();
            for s5_value in [sin5, -sin5] {
                let theta5 = s5_value.atan2(c5);
                let theta4 = if s5_value.abs() > 1e-12 {
                    (s5 * m[(1, 2)] / s5_value).atan2(s5 * m[(0, 2)] / s5_value)
                } else {
                    // Wrist singularity: only theta4 + theta6 matters; keep the reference's theta4.
                    theta4_reference
                };
                let before6 =
                    rot_z(theta4) * rot_x(links[4].alpha) * rot_z(theta5) * rot_x(links[5].alpha);
                let n = before6.transpose() * m;
                let theta6 = n[(1, 0)].atan2(n[(0, 0)]);
                out.push([theta1, theta2, theta3, theta4, theta5, theta6]);
            }
        }
    }
    out
}

/// Every closed-form solution within limits that reproduces `target`, nearest `near` first.
pub fn solve(robot: &Robot, target: &Pose, near: &[f64]) -> Vec<Vec<f64>> {
    let target_in_base = robot.base.inverse() * target;
    let theta4_reference = near.get(3).copied().unwrap_or(0.0) + robot.links[3].offset;
    let mut solutions = Vec::new();
    for theta in branches(&robot.links, &target_in_base, theta4_reference) {
        let q: Vec<f64> = theta
            .iter()
            .zip(&robot.links)
            .map(|(t, l)| wrap_to_pi(t - l.offset))
            .collect();
        // Rounding near the wrist singularity can leave ~1e-9; a Newton polish removes it.
        let q = if reaches(robot, &q, target) {
            q
        } else {
            match numeric::polish(robot, target, q) {
                Some(polished) => polished,
                None => continue,
            }
        };
        solutions.extend(limit_shifts(robot, &q, near));
    }
    dedupe_and_sort(solutions, near)
}

/// The angle in [-π, π).
fn wrap_to_pi(angle: f64) -> f64 {
    (angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}
