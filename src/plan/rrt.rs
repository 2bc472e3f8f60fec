//! The seed blog's goal-steered RRT (README, How it works: Planners), with proven-free edges
//! and samples inside the joint limits.

use super::config::PlannerConfig;
use super::events::{NO_NODE, Refusal};
use super::nearest::NearestIndex;
use super::search::{Nearest, Progress, SearchResult, SearchRun, branch, distance};
use crate::collision::CollisionWorld;

fn unit(v: &[f64]) -> Vec<f64> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n > 0.0 {
        v.iter().map(|x| x / n).collect()
    } else {
        vec![0.0; v.len()]
    }
}

/// The blog's failure metric: joints 1–3 weigh 100 times the others (squared).
fn arm_weighted_gap(q: &[f64], goal: &[f64]) -> f64 {
    q.iter()
        .zip(goal)
        .enumerate()
        .map(|(j, (a, b))| {
            let w = if j < 3 { 100.0 } else { 1.0 };
            w * (a - b) * (a - b)
        })
        .sum()
}

/// Runs the goal-steered RRT from `start` to `goal` (both within the limits).
pub fn goal_steered_rrt(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
    progress: Option<&Progress>,
) -> SearchResult {
    let robot = world.robot();
    let mut run = SearchRun::new(world, config, progress);
    let mut index = NearestIndex::new(robot.dof());
    let root = run.log.add_node(start, NO_NODE, 0);
    index.insert(start, root);
    // A step is `step` times the sum of two unit vectors, one scaled by Kp.
    let reach = vec![config.step * (1.0 + config.kp.abs()); robot.dof()];
    let start_free = run.prover.measure_root(&run.log, root, &reach);
    if let Some(failure) = run.colliding_endpoint(start, goal, [start_free, false]) {
        return SearchResult::refused(failure, start.len());
    }

    let goal_direction = unit(
        &start
            .iter()
            .zip(goal)
            .map(|(s, g)| g - s)
            .collect::<Vec<_>>(),
    );
    let tolerance = config.goal_tolerance(robot.dof());
    let mut sample = Vec::with_capacity(robot.dof());
    let mut found = None;

    for _ in 0..config.max_iterations {
        if !run.tick() {
            break;
        }
        run.sampler
            .biased(config.effective_goal_bias(), goal, &mut sample);
        let (near, _) = index.nearest(&sample).expect("the tree has its root");
        let q_near = run.log.node(near as usize).to_vec();
        let random_direction = unit(
            &sample
                .iter()
                .zip(&q_near)
                .map(|(s, n)| s - n)
                .collect::<Vec<_>>(),
        );
        let q_new: Vec<f64> = q_near
            .iter()
            .zip(random_direction.iter().zip(&goal_direction))
            .map(|(n, (r, g))| n + config.step * (r + config.kp * g))
            .collect();
        let refusal = if !robot.within_limits(&q_new) {
            Some(Refusal::OutOfLimits)
        } else if q_new == q_near {
            Some(Refusal::Degenerate)
        } else {
            Refusal::of(&run.prover.edge_from(&run.log, near, &q_new).verdict)
        };
        if let Some(refusal) = refusal {
            run.log.record_refused(&sample, 0, near, &q_new, refusal);
            continue;
        }
        let new = run.log.add_node(&q_new, near, 0);
        run.prover.keep_end(&run.log, new);
        index.insert(&q_new, new);
        // The blog tests q_near (not q_new) against the goal tolerance, then links q_new.
        let near_goal = q_near
            .iter()
            .zip(goal)
            .zip(&tolerance)
            .all(|((q, g), t)| (g - q).abs() < *t);
        if near_goal && run.prover.edge_from(&run.log, new, goal).is_free() {
            found = Some(run.log.add_node(goal, new, 0));
        }
        run.log.record_added(&sample, 0, near, found.is_some());
        if found.is_some() {
            break;
        }
    }

    let log = &run.log;
    let found = match found {
        Some(goal_node) => Ok(branch(log, &log.first_parent, goal_node)),
        None => {
            let nearest = (0..log.node_count())
                .min_by(|&a, &b| {
                    arm_weighted_gap(log.node(a), goal)
                        .total_cmp(&arm_weighted_gap(log.node(b), goal))
                })
                .unwrap_or(0);
            let q = log.node(nearest).to_vec();
            let gap = distance(&q, goal);
            Err(Nearest { q, gap })
        }
    };
    run.finish(found, Vec::new())
}
