//! RRT* (Karaman & Frazzoli): choose the cheapest proven-free parent within a shrinking
//! radius, rewire neighbours through the new node, and keep improving the best path to the
//! goal until the iteration or time budget is spent (anytime).

use std::f64::consts::PI;
use std::time::Instant;

use super::config::PlannerConfig;
use super::events::{EventLog, NO_NODE, Outcome, Rewire};
use super::nearest::NearestIndex;
use super::rrt::{blank_event, rejection};
use super::search::{Failure, Prover, Sampler, SearchResult, SearchStats, branch, distance};
use crate::collision::CollisionWorld;

/// Volume of the unit ball in `d` dimensions.
fn unit_ball_volume(d: usize) -> f64 {
    // V_d = π^(d/2) / Γ(d/2 + 1), with Γ by the recurrence on half-integers.
    let half = d as f64 / 2.0;
    let mut gamma = if d.is_multiple_of(2) {
        1.0
    } else {
        PI.sqrt() / 2.0
    };
    let mut x = if d.is_multiple_of(2) { 1.0 } else { 1.5 };
    while x < half + 1.0 - 1e-9 {
        gamma *= x;
        x += 1.0;
    }
    PI.powf(half) / gamma
}

/// The rewiring radius of Karaman–Frazzoli's RRT* for `n` nodes, capped at `range`.
fn rewire_radius(gamma: f64, n: usize, d: usize, range: f64) -> f64 {
    let n = n.max(2) as f64;
    (gamma * (n.ln() / n).powf(1.0 / d as f64)).min(range)
}

pub fn rrt_star(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
) -> SearchResult {
    let began = Instant::now();
    let robot = world.robot();
    let dof = robot.dof();
    let mut log = EventLog::new(dof);
    let mut prover = Prover::new(world);
    let mut sampler = Sampler::new(config.seed, robot.limits());
    let mut index = NearestIndex::new(dof);
    let root = log.add_node(start, NO_NODE, 0);
    index.insert(start, root);
    let mut parents = vec![NO_NODE];
    let mut cost = vec![0.0];
    let mut children: Vec<Vec<u32>> = vec![Vec::new()];

    // γ > 2 (1 + 1/d)^(1/d) (μ(X)/ζ_d)^(1/d); the limit box bounds μ(X_free).
    let d = dof as f64;
    let volume: f64 = robot.limits().iter().map(|[lo, hi]| hi - lo).product();
    let gamma =
        2.0 * (1.0 + 1.0 / d).powf(1.0 / d) * (volume / unit_ball_volume(dof)).powf(1.0 / d);

    let mut goal_node: Option<u32> = None;
    let mut cost_history = Vec::new();
    let mut sample = Vec::with_capacity(dof);

    for iteration in 0..config.max_iterations {
        if let Some(budget) = config.time_budget_ms
            && goal_node.is_some()
            && began.elapsed().as_secs_f64() * 1e3 > budget
        {
            break;
        }
        sampler.goal_region(
            config.effective_goal_bias(),
            goal,
            config.range,
            &mut sample,
        );
        let (near, _) = index.nearest(&sample).expect("the tree has its root");
        let q_near = log.node(near as usize).to_vec();
        let dist = distance(&q_near, &sample);
        let q_new: Vec<f64> = if dist <= config.range {
            sample.clone()
        } else {
            let t = config.range / dist;
            q_near
                .iter()
                .zip(&sample)
                .map(|(a, b)| a + t * (b - a))
                .collect()
        };
        let mut event = blank_event(near, 0);
        if q_new == q_near {
            event.outcome = Outcome::Degenerate;
            event.nodes_after = log.node_count() as u32;
            event.rewires_after = log.rewires.len() as u32;
            log.record(&sample, event);
            continue;
        }

        // Cheapest proven-free parent among the neighbours, tried in order of cost.
        let radius = rewire_radius(gamma, index.len(), dof, config.range);
        // Within the radius, at most k_n = ⌈2e ln n⌉ nearest (the k-nearest form of RRT*,
        // Karaman & Frazzoli): dense regions near the goal would otherwise return thousands.
        let k = (2.0 * std::f64::consts::E * (index.len().max(2) as f64).ln()).ceil() as usize;
        let mut neighbours = index.nearest_k(&q_new, k, radius);
        if !neighbours.iter().any(|(id, _)| *id == near) {
            neighbours.push((near, distance(&q_near, &q_new).powi(2)));
        }
        let mut candidates: Vec<(u32, f64, f64)> = neighbours
            .iter()
            .map(|&(id, d2)| (id, d2.sqrt(), cost[id as usize] + d2.sqrt()))
            .collect();
        candidates.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
        let mut parent = None;
        let mut first_rejection = None;
        for &(id, _, total) in &candidates {
            let report = prover.edge(log.node(id as usize), &q_new);
            if report.is_free() {
                parent = Some((id, total));
                break;
            }
            if first_rejection.is_none() {
                first_rejection = Some(report.verdict);
            }
        }
        let Some((parent_id, new_cost)) = parent else {
            let verdict = first_rejection.expect("at least the nearest node was tried");
            event.outcome = rejection(&verdict, &mut event);
            if event.outcome == Outcome::Blocked {
                log.record_blocked_target(&q_new);
            }
            event.nodes_after = log.node_count() as u32;
            event.rewires_after = log.rewires.len() as u32;
            log.record(&sample, event);
            continue;
        };
        event.near = parent_id;
        let new = log.add_node(&q_new, parent_id, 0);
        index.insert(&q_new, new);
        parents.push(parent_id);
        cost.push(new_cost);
        children.push(Vec::new());
        children[parent_id as usize].push(new);

        // Rewire: neighbours that become cheaper through the new node.
        for &(id, d, _) in &candidates {
            if id == parent_id || id == root {
                continue;
            }
            let through = new_cost + d;
            if through + 1e-12 < cost[id as usize]
                && prover.edge(&q_new, log.node(id as usize)).is_free()
            {
                let old = parents[id as usize];
                children[old as usize].retain(|c| *c != id);
                children[new as usize].push(id);
                parents[id as usize] = new;
                log.rewires.push(Rewire {
                    node: id,
                    old_parent: old,
                    new_parent: new,
                });
                let delta = cost[id as usize] - through;
                let mut stack = vec![id];
                while let Some(n) = stack.pop() {
                    cost[n as usize] -= delta;
                    stack.extend_from_slice(&children[n as usize]);
                }
            }
        }

        // The goal joins once, as a node; later rewiring improves its parent.
        if goal_node.is_none() {
            let d_goal = distance(&q_new, goal);
            if d_goal <= config.range && prover.edge(&q_new, goal).is_free() {
                let g = log.add_node(goal, new, 0);
                index.insert(goal, g);
                parents.push(new);
                cost.push(new_cost + d_goal);
                children.push(Vec::new());
                children[new as usize].push(g);
                goal_node = Some(g);
                event.outcome = Outcome::Reached;
            }
        }
        if let Some(g) = goal_node {
            let best = cost[g as usize];
            if cost_history.last().is_none_or(|(_, c)| best < *c - 1e-12) {
                cost_history.push((iteration, best));
            }
        }
        event.nodes_after = log.node_count() as u32;
        event.rewires_after = log.rewires.len() as u32;
        log.record(&sample, event);
    }

    let stats = SearchStats {
        iterations: log.iterations() as u64,
        nodes: log.node_count() as u64,
        collision_checks: prover.checks,
        edges: prover.edges,
    };
    let path = match goal_node {
        Some(g) => Ok(branch(&log, &parents, g)),
        None => {
            let (id, d2) = index.nearest(goal).expect("the tree has its root");
            Err(Failure::Exhausted {
                iterations: stats.iterations,
                nodes: stats.nodes,
                nearest: log.node(id as usize).to_vec(),
                gap: d2.sqrt(),
            })
        }
    };
    SearchResult {
        path,
        log,
        stats,
        cost_history,
    }
}
