//! Turning a goal pose into a goal configuration.

use super::search::Failure;
use crate::collision::CollisionWorld;
use crate::robot::{Pose, solve_ik};

/// A goal before IK.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalSpec {
    Joints(Vec<f64>),
    /// Any IK branch of this tool pose; the collision-free one nearest the start is used.
    Pose(Pose),
}

/// Why no goal configuration exists.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalError {
    Unreachable,
    /// Every IK solution collides; the first one's worst pair.
    AllSolutionsCollide {
        solutions: usize,
        failure: Failure,
    },
}

/// The goal configuration: the given joints, or the collision-free IK solution nearest `near`
/// (the start, unless a scene picked a solution).
pub fn resolve_goal(
    world: &CollisionWorld,
    near: &[f64],
    spec: &GoalSpec,
) -> Result<Vec<f64>, GoalError> {
    match spec {
        GoalSpec::Joints(q) => Ok(q.clone()),
        GoalSpec::Pose(pose) => {
            let solutions = solve_ik(world.robot(), pose, near);
            if solutions.is_empty() {
                return Err(GoalError::Unreachable);
            }
            let mut first_failure = None;
            for q in &solutions {
                match world.first_violation(q) {
                    None => return Ok(q.clone()),
                    Some(contact) => {
                        first_failure
                            .get_or_insert(Failure::GoalCollides(contact, world.clearance()));
                    }
                }
            }
            Err(GoalError::AllSolutionsCollide {
                solutions: solutions.len(),
                failure: first_failure.expect("there was at least one solution"),
            })
        }
    }
}
