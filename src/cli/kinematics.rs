//! `armviz fk` and `armviz ik`.

use nalgebra::{Matrix3, Rotation3, Translation3};
use serde::{Deserialize, Serialize};

use super::line::{LineAnswer, joint_vector};
use crate::robot::{Pose, Robot, solve_ik};
use crate::scene::Scene;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FkRequest {
    q: Vec<f64>,
}

#[derive(Serialize)]
struct FkAnswer {
    q: Vec<f64>,
    frames: Vec<[f64; 16]>,
    jacobian: Vec<Vec<f64>>,
}

/// A pose as 16 numbers, row-major.
pub fn row_major(pose: &Pose) -> [f64; 16] {
    let m = pose.to_homogeneous();
    let mut out = [0.0; 16];
    for r in 0..4 {
        for c in 0..4 {
            out[r * 4 + c] = m[(r, c)];
        }
    }
    out
}

pub(super) fn fk(robot: &Robot, req: FkRequest) -> Result<LineAnswer, String> {
    joint_vector(&req.q, robot.dof(), "q")?;
    let frames = robot.fk(&req.q);
    let jac = robot.jacobian_from_frames(&frames);
    Ok(LineAnswer::output(&FkAnswer {
        frames: frames.iter().map(row_major).collect(),
        jacobian: (0..6)
            .map(|r| jac.row(r).iter().copied().collect())
            .collect(),
        q: req.q,
    }))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct IkRequest {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
    near: Option<Vec<f64>>,
}

#[derive(Serialize)]
struct IkAnswer {
    solutions: Vec<Vec<f64>>,
}

/// A validated rotation from rows; rejects non-orthonormal input.
pub fn rotation_from_rows(rows: &[[f64; 3]; 3]) -> Result<Rotation3<f64>, String> {
    let m = Matrix3::from_fn(|r, c| rows[r][c]);
    if m.iter().any(|v| !v.is_finite()) {
        return Err("rotation has a non-finite entry".into());
    }
    if (m * m.transpose() - Matrix3::identity()).norm() > 1e-6 || m.determinant() <= 0.0 {
        return Err("rotation is not a rotation matrix (orthonormal rows, det = +1)".into());
    }
    Ok(Rotation3::from_matrix_unchecked(m))
}

pub(super) fn ik(scene: &Scene, req: IkRequest) -> Result<LineAnswer, String> {
    let robot = &scene.robot;
    if req.position.iter().any(|v| !v.is_finite()) {
        return Err("position has a non-finite entry".into());
    }
    let rotation = rotation_from_rows(&req.rotation)?;
    let near = match req.near {
        Some(near) => {
            joint_vector(&near, robot.dof(), "near")?;
            near
        }
        None => scene.start.clone(),
    };
    let target = Pose::from_parts(
        Translation3::new(req.position[0], req.position[1], req.position[2]),
        rotation,
    );
    let answer = IkAnswer {
        solutions: solve_ik(robot, &target, &near),
    };
    Ok(if answer.solutions.is_empty() {
        LineAnswer::failed(
            &answer,
            "pose unreachable: no IK solution within the joint limits",
        )
    } else {
        LineAnswer::output(&answer)
    })
}
