//! Damped-least-squares IK for any chain, with joint limits and seeded restarts.

use nalgebra::{DVector, Matrix6, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{dedupe_and_sort, limit_shifts, pose_error_of, reaches};
use crate::robot::chain::{Pose, Robot};

/// Budget of the numeric solver.
#[derive(Debug, Clone)]
pub struct NumericIkOptions {
    /// Starts besides the reference configuration, drawn uniformly inside the limits.
    pub restarts: usize,
    pub max_iterations: usize,
    /// Seed of the restart sampler, so that results are reproducible.
    pub seed: u64,
}

impl Default for NumericIkOptions {
    fn default() -> Self {
        Self {
            restarts: 48,
            max_iterations: 200,
            seed: 0x1c,
        }
    }
}

/// Every distinct solution found from `near` and the restarts, nearest `near` first.
pub fn solve_numeric(
    robot: &Robot,
    target: &Pose,
    near: &[f64],
    options: &NumericIkOptions,
) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut solutions = Vec::new();
    let clamp_start = clamp_to_limits(robot, near.to_vec());
    let mut starts = vec![clamp_start];
    for _ in 0..options.restarts {
        starts.push(
            robot
                .links
                .iter()
                .map(|l| rng.random_range(l.limits[0]..=l.limits[1]))
                .collect(),
        );
    }
    for start in starts {
        if let Some(q) = descend(robot, target, start, options.max_iterations) {
            solutions.extend(
                limit_shifts(robot, &q, near)
                    .into_iter()
                    .filter(|s| reaches(robot, s, target)),
            );
        }
    }
    dedupe_and_sort(solutions, near)
}

/// A few Newton steps from a nearly exact configuration.
pub(super) fn polish(robot: &Robot, target: &Pose, q: Vec<f64>) -> Option<Vec<f64>> {
    descend(robot, target, q, 20)
}

fn clamp_to_limits(robot: &Robot, mut q: Vec<f64>) -> Vec<f64> {
    q.resize(robot.dof(), 0.0);
    for (v, l) in q.iter_mut().zip(&robot.links) {
        *v = v.clamp(l.limits[0], l.limits[1]);
    }
    q
}

fn error_vector(robot: &Robot, q: &[f64], target: &Pose) -> Vector6<f64> {
    let (p, r) = pose_error_of(&robot.tool_pose(q), target);
    Vector6::new(p.x, p.y, p.z, r.x, r.y, r.z)
}

/// Levenberg–Marquardt on the pose error; steps are clamped to the limits.
fn descend(robot: &Robot, target: &Pose, mut q: Vec<f64>, iterations: usize) -> Option<Vec<f64>> {
    let mut error = error_vector(robot, &q, target);
    let mut damping = 1e-3;
    for _ in 0..iterations {
        if error.fixed_rows::<3>(0).norm() < 1e-12 && error.fixed_rows::<3>(3).norm() < 1e-12 {
            break;
        }
        let jac = robot.jacobian(&q);
        let jjt: Matrix6<f64> = (&jac * jac.transpose())
            .fixed_view::<6, 6>(0, 0)
            .into_owned();
        let mut improved = false;
        for _ in 0..8 {
            let damped = jjt + Matrix6::identity() * (damping * damping);
            let Some(chol) = damped.cholesky() else {
                damping *= 4.0;
                continue;
            };
            let step: DVector<f64> =
                jac.transpose() * DVector::from_column_slice(chol.solve(&error).as_slice());
            let candidate = clamp_to_limits(
                robot,
                q.iter().zip(step.iter()).map(|(a, b)| a + b).collect(),
            );
            let candidate_error = error_vector(robot, &candidate, target);
            if candidate_error.norm() < error.norm() {
                q = candidate;
                error = candidate_error;
                damping = (damping * 0.3).max(1e-9);
                improved = true;
                break;
            }
            damping *= 4.0;
        }
        if !improved {
            break;
        }
    }
    reaches(robot, &q, target).then_some(q)
}
