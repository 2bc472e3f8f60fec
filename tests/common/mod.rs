//! The tests' independent references: forward kinematics and a collision check.
//!
//! Nothing here calls the library's kinematics or distance code: forward kinematics is the
//! textbook product of 4×4 elementary transforms, and the cylinder–ball distance is computed
//! as the closest point of the solid (clamp along the axis segment, then clamp radially),
//! not as the library's axial/radial excess norm.

#![allow(dead_code)]

pub mod binary;
pub mod scratch;
pub mod world;

use armviz::collision::Ball;
use armviz::robot::{Axis, Convention, Robot};
use armviz::traj::PiecewisePoly;
use nalgebra::{Matrix4, Rotation3, Vector3};

/// The finest joint step of every dense check: 0.1° per joint.
pub const DENSE_STEP: f64 = 0.1 * std::f64::consts::PI / 180.0;

fn rot_x(a: f64) -> Matrix4<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), a).to_homogeneous()
}

fn rot_z(a: f64) -> Matrix4<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), a).to_homogeneous()
}

fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new_translation(&Vector3::new(x, y, z))
}

/// World transforms of the link frames by products of elementary transforms.
pub fn reference_fk(robot: &Robot, q: &[f64]) -> Vec<Matrix4<f64>> {
    let mut t = robot.base.to_homogeneous();
    let mut out = Vec::with_capacity(q.len());
    for (l, qi) in robot.links.iter().zip(q) {
        let theta = qi + l.offset;
        let step = match robot.convention {
            Convention::Modified => {
                rot_x(l.alpha) * trans(l.a, 0.0, 0.0) * rot_z(theta) * trans(0.0, 0.0, l.d)
            }
            Convention::Standard => {
                rot_z(theta) * trans(0.0, 0.0, l.d) * trans(l.a, 0.0, 0.0) * rot_x(l.alpha)
            }
        };
        t *= step;
        out.push(t);
    }
    out
}

/// A solid cylinder as its axis segment `a`..`b` and radius.
#[derive(Debug, Clone, Copy)]
pub struct Solid {
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub radius: f64,
}

/// The robot's cylinders at `q`, posed by [`reference_fk`].
pub fn solids(robot: &Robot, q: &[f64]) -> Vec<Solid> {
    let frames = reference_fk(robot, q);
    robot
        .cylinders
        .iter()
        .map(|c| {
            // Frame 0 is the base.
            let f = &match c.frame {
                0 => robot.base.to_homogeneous(),
                k => frames[k - 1],
            };
            let col = match c.axis {
                Axis::X => 0,
                Axis::Y => 1,
                Axis::Z => 2,
            };
            let axis = Vector3::new(f[(0, col)], f[(1, col)], f[(2, col)]);
            let origin = Vector3::new(f[(0, 3)], f[(1, 3)], f[(2, 3)]);
            Solid {
                a: origin + axis * c.from,
                b: origin + axis * c.to,
                radius: c.radius,
            }
        })
        .collect()
}

/// The point of the solid cylinder nearest `p`: the nearest point of the axis segment, then
/// the offset from it clamped to the radius within the plane normal to the axis.
pub fn closest_point(solid: &Solid, p: &Vector3<f64>) -> Vector3<f64> {
    let ab = solid.b - solid.a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - solid.a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let on_segment = solid.a + ab * t;
    let offset = p - on_segment;
    let radial = if len2 > 0.0 {
        offset - ab * (offset.dot(&ab) / len2)
    } else {
        offset
    };
    let n = radial.norm();
    let clamped = if n > solid.radius {
        radial * (solid.radius / n)
    } else {
        radial
    };
    on_segment + clamped
}

/// Whether `p` lies in the solid cylinder (boundary included, `slack` metres of tolerance).
pub fn inside(solid: &Solid, p: &Vector3<f64>, slack: f64) -> bool {
    let ab = solid.b - solid.a;
    let len = ab.norm();
    let u = ab / len;
    let h = (p - solid.a).dot(&u);
    let radial = ((p - solid.a) - u * h).norm();
    h >= -slack && h <= len + slack && radial <= solid.radius + slack
}

/// Distance between the solid cylinder and a solid ball; 0 when they overlap.
pub fn solid_ball_distance(solid: &Solid, ball: &Ball) -> f64 {
    let c = Vector3::from(ball.center);
    ((c - closest_point(solid, &c)).norm() - ball.radius).max(0.0)
}

/// The smallest cylinder–ball distance at `q` (infinite with nothing to check).
pub fn min_distance(robot: &Robot, obstacles: &[Ball], ignored: &[usize], q: &[f64]) -> f64 {
    let solids = solids(robot, q);
    let mut best = f64::INFINITY;
    for s in &solids {
        for (j, b) in obstacles.iter().enumerate() {
            if !ignored.contains(&j) {
                best = best.min(solid_ball_distance(s, b));
            }
        }
    }
    best
}

fn max_joint_step(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (y - x).abs())
        .fold(0.0, f64::max)
}

/// The smallest `distance` along the straight joint-space edge `a`..`b`, checked at most
/// [`DENSE_STEP`] apart on every joint, with the configuration where it occurs.
pub fn dense_edge(distance: &dyn Fn(&[f64]) -> f64, a: &[f64], b: &[f64]) -> (f64, Vec<f64>) {
    let n = (max_joint_step(a, b) / DENSE_STEP).ceil().max(1.0) as usize;
    let mut best = (f64::INFINITY, a.to_vec());
    for i in 0..=n {
        let s = i as f64 / n as f64;
        let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect();
        let d = distance(&q);
        if d < best.0 {
            best = (d, q);
        }
    }
    best
}

/// The smallest `distance` along a polyline, every edge checked densely.
pub fn dense_path(distance: &dyn Fn(&[f64]) -> f64, path: &[Vec<f64>]) -> f64 {
    path.windows(2)
        .map(|w| dense_edge(distance, &w[0], &w[1]).0)
        .fold(f64::INFINITY, f64::min)
}

/// The smallest `distance` along a trajectory, evaluated every `dt` (and at the end), and
/// between two evaluations further apart than [`DENSE_STEP`] on some joint at as many
/// intermediate times as that takes. Returns the distance, the time of the minimum and the
/// number of configurations checked.
pub fn dense_trajectory(
    distance: &dyn Fn(&[f64]) -> f64,
    traj: &PiecewisePoly,
    dt: f64,
) -> (f64, f64, usize) {
    let total = traj.duration();
    let steps = (total / dt).ceil() as usize;
    let mut best = (f64::INFINITY, 0.0);
    let mut checked = 0usize;
    let mut check = |t: f64, q: &[f64], best: &mut (f64, f64)| {
        checked += 1;
        let d = distance(q);
        if d < best.0 {
            *best = (d, t);
        }
    };
    let mut t_prev = 0.0;
    let mut q_prev = traj.eval(0.0).q;
    check(0.0, &q_prev, &mut best);
    for i in 1..=steps {
        let t = (i as f64 * dt).min(total);
        let q = traj.eval(t).q;
        let n = (max_joint_step(&q_prev, &q) / DENSE_STEP).ceil() as usize;
        for k in 1..n {
            let tk = t_prev + (t - t_prev) * k as f64 / n as f64;
            let qk = traj.eval(tk).q;
            check(tk, &qk, &mut best);
        }
        check(t, &q, &mut best);
        t_prev = t;
        q_prev = q;
    }
    (best.0, best.1, checked)
}
