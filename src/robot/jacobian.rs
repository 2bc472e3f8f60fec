//! The world-frame geometric Jacobian at the origin of the last frame.

use nalgebra::{DMatrix, Vector3};

use super::chain::{Pose, Robot};

impl Robot {
    /// Rows vx, vy, vz, wx, wy, wz; one column per joint, from precomputed FK frames.
    pub fn jacobian_from_frames(&self, frames: &[Pose]) -> DMatrix<f64> {
        let n = self.dof();
        let mut jac = DMatrix::zeros(6, n);
        let Some(tool) = frames.last() else {
            return jac;
        };
        let tip = tool.translation.vector;
        for joint in 0..n {
            let axis_frame = self.joint_axis_frame(frames, joint);
            let z: Vector3<f64> = axis_frame.rotation.matrix().column(2).into_owned();
            let linear = z.cross(&(tip - axis_frame.translation.vector));
            jac.fixed_view_mut::<3, 1>(0, joint).copy_from(&linear);
            jac.fixed_view_mut::<3, 1>(3, joint).copy_from(&z);
        }
        jac
    }

    /// The world-frame geometric Jacobian at configuration `q`.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        self.jacobian_from_frames(&self.fk(q))
    }
}
