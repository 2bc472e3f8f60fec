//! Kinematics of serial revolute chains: DH/MDH forward kinematics, the geometric Jacobian
//! and inverse kinematics.

mod chain;
pub mod ik;
mod jacobian;
pub(crate) mod lanes;
mod trig;

pub use chain::{Axis, Convention, Link, LinkCylinder, Pose, Robot, link_transform, pose_from_rpy};
pub use ik::{solve_ik, touch_pose};
