//! The seed's goal-steered RRT (SEED.md §3), with proven-free edges and samples inside the
//! joint limits.

use super::config::PlannerConfig;
use super::events::{Event, EventLog, NO_NODE, Outcome};
use super::nearest::NearestIndex;
use super::search::{Failure, Prover, Sampler, SearchResult, SearchStats, branch};
use crate::collision::{CollisionWorld, Contact, EdgeVerdict};

fn unit(v: &[f64]) -> Vec<f64> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n > 0.0 {
        v.iter().map(|x| x / n).collect()
    } else {
        vec![0.0; v.len()]
    }
}

/// The seed's failure metric: joints 1–3 weigh 100 times the others (squared).
fn seed_gap(q: &[f64], goal: &[f64]) -> f64 {
    q.iter()
        .zip(goal)
        .enumerate()
        .map(|(j, (a, b))| {
            let w = if j < 3 { 100.0 } else { 1.0 };
            w * (a - b) * (a - b)
        })
        .sum()
}

/// Fills an event's blocking fields from an edge verdict; returns the outcome.
pub(super) fn rejection(verdict: &EdgeVerdict, event: &mut Event) -> Outcome {
    match verdict {
        EdgeVerdict::Collides { contact, .. } => {
            event.cylinder = contact.cylinder() as u16;
            event.obstacle = match contact {
                Contact::Obstacle(pair) => pair.obstacle as u32,
                Contact::Floor(_) | Contact::SelfPair(_) => u32::MAX,
            };
            Outcome::Blocked
        }
        EdgeVerdict::Unproven { .. } => Outcome::Unproven,
        EdgeVerdict::Free => Outcome::Added,
    }
}

pub(super) fn blank_event(near: u32, tree: u8) -> Event {
    Event {
        nodes_after: 0,
        rewires_after: 0,
        near,
        obstacle: u32::MAX,
        cylinder: u16::MAX,
        outcome: Outcome::Added,
        tree,
    }
}

/// Runs the seed's RRT from `start` to `goal` (both already checked free).
pub fn seed_rrt(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
) -> SearchResult {
    let robot = world.robot();
    let dof = robot.dof();
    let mut log = EventLog::new(dof);
    let mut prover = Prover::new(world);
    let mut sampler = Sampler::new(config.seed, robot.limits());
    let mut index = NearestIndex::new(dof);
    let root = log.add_node(start, NO_NODE, 0);
    index.insert(start, root);

    let goal_direction = unit(
        &start
            .iter()
            .zip(goal)
            .map(|(s, g)| g - s)
            .collect::<Vec<_>>(),
    );
    let tolerance = config.goal_tolerance(dof);
    let mut sample = Vec::with_capacity(dof);
    let mut found = None;

    for _ in 0..config.max_iterations {
        sampler.biased(config.effective_goal_bias(), goal, &mut sample);
        let (near, _) = index.nearest(&sample).expect("the tree has its root");
        let q_near = log.node(near as usize).to_vec();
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
        let mut event = blank_event(near, 0);
        event.outcome = if !robot.within_limits(&q_new) {
            Outcome::OutOfLimits
        } else if q_new == q_near {
            Outcome::Degenerate
        } else {
            let report = prover.edge(&q_near, &q_new);
            rejection(&report.verdict, &mut event)
        };
        if event.outcome != Outcome::Added {
            if event.outcome == Outcome::Blocked {
                log.record_blocked_target(&q_new);
            }
            event.nodes_after = log.node_count() as u32;
            log.record(&sample, event);
            continue;
        }
        let new = log.add_node(&q_new, near, 0);
        index.insert(&q_new, new);
        // The seed tests q_near (not q_new) against the goal tolerance, then links q_new.
        let near_goal = q_near
            .iter()
            .zip(goal)
            .zip(&tolerance)
            .all(|((q, g), t)| (g - q).abs() < *t);
        if near_goal && prover.edge(&q_new, goal).is_free() {
            let goal_node = log.add_node(goal, new, 0);
            event.outcome = Outcome::Reached;
            found = Some(goal_node);
        }
        event.nodes_after = log.node_count() as u32;
        log.record(&sample, event);
        if found.is_some() {
            break;
        }
    }

    let stats = SearchStats {
        iterations: log.iterations() as u64,
        nodes: log.node_count() as u64,
        collision_checks: prover.checks,
        edges: prover.edges,
    };
    let path = match found {
        Some(goal_node) => Ok(branch(&log, &log.first_parent, goal_node)),
        None => {
            let nearest = (0..log.node_count())
                .min_by(|&a, &b| {
                    seed_gap(log.node(a), goal).total_cmp(&seed_gap(log.node(b), goal))
                })
                .unwrap_or(0);
            let q = log.node(nearest).to_vec();
            let gap = super::search::distance(&q, goal);
            Err(Failure::Exhausted {
                iterations: stats.iterations,
                nodes: stats.nodes,
                nearest: q,
                gap,
            })
        }
    };
    SearchResult {
        path,
        log,
        stats,
        cost_history: Vec::new(),
    }
}
