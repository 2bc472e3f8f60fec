//! RRT-Connect (Kuffner & LaValle): two trees, one from each end; each iteration extends one
//! toward a sample and greedily connects the other to the new node, then they swap roles.

use super::config::PlannerConfig;
use super::events::{EventLog, NO_NODE, Outcome};
use super::nearest::NearestIndex;
use super::rrt::{blank_event, rejection};
use super::search::{Failure, Prover, Sampler, SearchResult, SearchStats, branch, distance};
use crate::collision::CollisionWorld;

/// `from` moved toward `to` by at most `range`; `true` when it reached `to`.
fn steer(from: &[f64], to: &[f64], range: f64) -> (Vec<f64>, bool) {
    let d = distance(from, to);
    if d <= range {
        return (to.to_vec(), true);
    }
    let t = range / d;
    (
        from.iter().zip(to).map(|(a, b)| a + t * (b - a)).collect(),
        false,
    )
}

pub fn rrt_connect(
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
    let mut trees = [NearestIndex::new(dof), NearestIndex::new(dof)];
    let roots = [
        log.add_node(start, NO_NODE, 0),
        log.add_node(goal, NO_NODE, 1),
    ];
    trees[0].insert(start, roots[0]);
    trees[1].insert(goal, roots[1]);
    let mut sample = Vec::with_capacity(dof);
    let mut joined: Option<(u32, u32)> = None;
    let mut active = 0usize;

    for _ in 0..config.max_iterations {
        let other_root = log.node(roots[1 - active] as usize).to_vec();
        sampler.biased(config.effective_goal_bias(), &other_root, &mut sample);
        let (near, _) = trees[active].nearest(&sample).expect("trees have roots");
        let q_near = log.node(near as usize).to_vec();
        let (q_new, _) = steer(&q_near, &sample, config.range);
        let mut event = blank_event(near, active as u8);
        if q_new == q_near {
            event.outcome = Outcome::Degenerate;
        } else {
            let report = prover.edge(&q_near, &q_new);
            event.outcome = rejection(&report.verdict, &mut event);
        }
        if event.outcome != Outcome::Added {
            if event.outcome == Outcome::Blocked {
                log.record_blocked_target(&q_new);
            }
            event.nodes_after = log.node_count() as u32;
            log.record(&sample, event);
            active = 1 - active;
            continue;
        }
        let new = log.add_node(&q_new, near, active as u8);
        trees[active].insert(&q_new, new);

        // Connect: step the other tree toward q_new until it arrives or is stopped.
        let other = 1 - active;
        let (mut tip, _) = trees[other].nearest(&q_new).expect("trees have roots");
        loop {
            let q_tip = log.node(tip as usize).to_vec();
            let (q_step, arrived) = steer(&q_tip, &q_new, config.range);
            if !prover.edge(&q_tip, &q_step).is_free() {
                break;
            }
            if arrived {
                joined = Some(if active == 0 { (new, tip) } else { (tip, new) });
                break;
            }
            let id = log.add_node(&q_step, tip, other as u8);
            trees[other].insert(&q_step, id);
            tip = id;
        }
        if joined.is_some() {
            event.outcome = Outcome::Reached;
        }
        event.nodes_after = log.node_count() as u32;
        log.record(&sample, event);
        if joined.is_some() {
            break;
        }
        active = other;
    }

    let stats = SearchStats {
        iterations: log.iterations() as u64,
        nodes: log.node_count() as u64,
        collision_checks: prover.checks,
        edges: prover.edges,
    };
    let path = match joined {
        Some((start_side, goal_side)) => {
            let mut path = branch(&log, &log.first_parent, start_side);
            let mut back = branch(&log, &log.first_parent, goal_side);
            back.reverse();
            // The two sides meet in the same configuration when the connect step arrived.
            if path.last() == back.first() {
                back.remove(0);
            }
            path.extend(back);
            Ok(path)
        }
        None => {
            let (nearest, gap) = trees[0]
                .nearest(goal)
                .map(|(id, d2)| (log.node(id as usize).to_vec(), d2.sqrt()))
                .expect("the start tree has its root");
            Err(Failure::Exhausted {
                iterations: stats.iterations,
                nodes: stats.nodes,
                nearest,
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
