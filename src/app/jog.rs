//! Teach-pendant motions: Cartesian steps of the tool through IK.

use nalgebra::{Rotation3, Translation3, Vector3};

use crate::robot::{Pose, Robot, solve_ik};

/// Largest joint change one Cartesian step may cause: more means the arm is near a
/// singularity (or would switch branch), where a small tool motion needs a big joint motion.
pub const MAX_JUMP_RAD: f64 = 0.3;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JogFrame {
    World,
    Tool,
}

/// One Cartesian direction: a translation (0..3 = x, y, z) or a rotation (3..6 = rx, ry, rz).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Direction {
    pub axis: usize,
    pub negative: bool,
}

impl Direction {
    pub const NAMES: [&'static str; 6] = ["X", "Y", "Z", "Rx", "Ry", "Rz"];

    pub fn label(self) -> String {
        let sign = if self.negative { '-' } else { '+' };
        format!("{sign}{}", Self::NAMES[self.axis])
    }
}

/// The tool pose after a step of `linear_m` metres or `angular_rad` radians along `dir`,
/// expressed in `frame`. Rotations turn about the tool point.
pub fn stepped_pose(
    tool: &Pose,
    dir: Direction,
    linear_m: f64,
    angular_rad: f64,
    frame: JogFrame,
) -> Pose {
    let sign = if dir.negative { -1.0 } else { 1.0 };
    let mut unit = Vector3::zeros();
    unit[dir.axis % 3] = sign;
    if dir.axis < 3 {
        let step = Translation3::from(unit * linear_m);
        match frame {
            JogFrame::World => step * *tool,
            JogFrame::Tool => *tool * step,
        }
    } else {
        let turn = Rotation3::from_scaled_axis(unit * angular_rad);
        let rotation = match frame {
            JogFrame::World => turn * tool.rotation,
            JogFrame::Tool => tool.rotation * turn,
        };
        Pose::from_parts(tool.translation, rotation)
    }
}

/// The joint configuration that puts the tool at `target`, nearest `q`; refused when there is
/// none within the limits or it would jump more than [`MAX_JUMP_RAD`] in a joint.
pub fn reach(robot: &Robot, q: &[f64], target: &Pose) -> Result<Vec<f64>, String> {
    let Some(next) = solve_ik(robot, target, q).into_iter().next() else {
        return Err("no IK solution within the joint limits there".to_string());
    };
    let (joint, jump) = next
        .iter()
        .zip(q)
        .map(|(a, b)| (a - b).abs())
        .enumerate()
        .fold(
            (0, 0.0),
            |best, (j, d)| if d > best.1 { (j, d) } else { best },
        );
    if jump > MAX_JUMP_RAD {
        return Err(format!(
            "refused: joint {} would jump {:.0}° (near a singularity or a limit)",
            joint + 1,
            jump.to_degrees()
        ));
    }
    Ok(next)
}

/// Roll, pitch, yaw (degrees) of a pose, in the convention of `pose_from_rpy`.
pub fn rpy_deg(pose: &Pose) -> [f64; 3] {
    let (r, p, y) = pose.rotation.euler_angles();
    [r.to_degrees(), p.to_degrees(), y.to_degrees()]
}
