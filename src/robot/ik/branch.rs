//! Which of the closed form's eight branches a Puma-type configuration lies on, read back from
//! the configuration itself (the solver returns bare joint vectors, nearest first).
//!
//! All three are read in the base frame, whose z is joint 1's axis ("up"):
//! - shoulder: seen from the base axis towards the wrist centre (the origin of frame 5, where
//!   the wrist axes meet), the shoulder offset (frame 2's origin) lies to the left or right;
//! - elbow: in the arm's vertical plane, with the reach direction to the right, the elbow
//!   (frame 3's origin) lies above (left of) or below the line from the shoulder to the wrist
//!   centre; for a wrist straight above the shoulder "up" is the side towards the base axis,
//!   so the label changes only where the solver's branch does;
//! - wrist: flipped when sin θ5 < 0 (θ5 = q5 + its offset), the closed form's second root.

use std::fmt;

use nalgebra::Vector3;

use super::closed_form::puma_closed_form_applies;
use crate::robot::chain::Robot;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shoulder {
    Left,
    Right,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Elbow {
    Up,
    Down,
}

/// One of the eight closed-form branches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Branch {
    pub shoulder: Shoulder,
    pub elbow: Elbow,
    pub wrist_flipped: bool,
}

impl fmt::Display for Branch {
    /// E.g. "left, elbow up, wrist flipped".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let shoulder = match self.shoulder {
            Shoulder::Left => "left",
            Shoulder::Right => "right",
        };
        let elbow = match self.elbow {
            Elbow::Up => "up",
            Elbow::Down => "down",
        };
        let wrist = if self.wrist_flipped {
            "flipped"
        } else {
            "not flipped"
        };
        write!(f, "{shoulder}, elbow {elbow}, wrist {wrist}")
    }
}

/// The branch `q` lies on; `None` when the robot is not of the closed form's Puma type (its
/// solutions come from the numeric solver and have no such names) or `q` has the wrong length.
pub fn puma_branch(robot: &Robot, q: &[f64]) -> Option<Branch> {
    if !puma_closed_form_applies(robot) || q.len() != robot.dof() {
        return None;
    }
    let to_base = robot.base.inverse();
    let origin = |frame: &crate::robot::Pose| (to_base * frame).translation.vector;
    let frames = robot.fk(q);
    let axis = origin(&frames[0]);
    let shoulder = origin(&frames[1]);
    let elbow = origin(&frames[2]);
    let wrist = origin(&frames[4]);
    let up = Vector3::z();
    let horizontal = |v: Vector3<f64>| v - up * v.dot(&up);

    // Towards the wrist, level; the shoulder offset is to its left when their cross is up.
    let offset = horizontal(shoulder - axis);
    let mut reach = horizontal(wrist - axis) - offset;
    if reach.norm() < 1e-12 {
        // The wrist centre on the shoulder's vertical: any level direction in the arm's plane.
        reach = up.cross(&offset);
    }
    let shoulder_side = if reach.cross(&offset).dot(&up) > 0.0 {
        Shoulder::Left
    } else {
        Shoulder::Right
    };

    // 2D in the arm's plane: (along the reach, up).
    let reach = reach.normalize();
    let flat = |v: Vector3<f64>| (v.dot(&reach), v.dot(&up));
    let (ax, az) = flat(wrist - shoulder);
    let (bx, bz) = flat(elbow - shoulder);
    let elbow_side = if ax * bz - az * bx >= 0.0 {
        Elbow::Up
    } else {
        Elbow::Down
    };

    let theta5 = q[4] + robot.links[4].offset;
    Some(Branch {
        shoulder: shoulder_side,
        elbow: elbow_side,
        wrist_flipped: theta5.sin() < 0.0,
    })
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use nalgebra::{Rotation3, Translation3};

    use super::*;
    use crate::robot::{Pose, solve_ik};
    use crate::scene::builtin_robot;

    #[test]
    fn the_eight_solutions_lie_on_eight_branches() {
        let robot = builtin_robot();
        let target = Pose::from_parts(
            Translation3::new(0.45, 0.2, 0.7),
            Rotation3::from_euler_angles(0.3, 1.1, -0.4),
        );
        let solutions = solve_ik(&robot, &target, &[0.0; 6]);
        assert_eq!(solutions.len(), 8, "a pose well inside the reach");
        let branches: HashSet<Branch> = solutions
            .iter()
            .map(|q| puma_branch(&robot, q).expect("the Puma has branches"))
            .collect();
        assert_eq!(branches.len(), 8, "{branches:?}");
    }

    #[test]
    fn the_home_pose_and_its_mirror_images() {
        let robot = builtin_robot();
        // Home: the upper arm level ahead, the forearm hanging down (d4 along -z3), the
        // shoulder offset (+y of frame 1) to the left of the reach.
        let home = puma_branch(&robot, &[0.0; 6]).unwrap();
        assert_eq!(
            home,
            Branch {
                shoulder: Shoulder::Left,
                elbow: Elbow::Up,
                wrist_flipped: false,
            }
        );
        assert_eq!(home.to_string(), "left, elbow up, wrist not flipped");
        // A bent wrist the other way only flips the wrist.
        let flipped = puma_branch(&robot, &[0.0, 0.0, 0.0, 0.0, -0.5, 0.0]).unwrap();
        assert_eq!(
            flipped,
            Branch {
                wrist_flipped: true,
                ..home
            }
        );
        // Elbow bent the other way (forearm folded up past the shoulder-wrist line).
        let down = puma_branch(&robot, &[0.0, 0.0, -2.0, 0.0, 0.5, 0.0]).unwrap();
        assert_eq!(down.elbow, Elbow::Down);
        assert_eq!(down.shoulder, Shoulder::Left);
    }

    #[test]
    fn robots_without_the_closed_form_have_no_branches() {
        let mut robot = builtin_robot();
        robot.links[2].alpha = 0.3;
        assert_eq!(puma_branch(&robot, &[0.0; 6]), None);
        assert_eq!(puma_branch(&builtin_robot(), &[0.0; 5]), None);
    }
}
