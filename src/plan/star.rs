//! RRT* (Karaman & Frazzoli): choose the cheapest proven-free parent within a shrinking
//! radius, rewire neighbours through the new node, and keep improving the best path to the
//! goal until the iteration or time budget is spent (anytime).

use std::f64::consts::PI;
use std::time::Instant;

use super::config::PlannerConfig;
use super::events::{EventLog, NO_NODE, Refusal};
use super::nearest::NearestIndex;
use super::search::{Nearest, Progress, Prover, SearchResult, SearchRun, branch, distance, steer};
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

/// A neighbour of a new node: a possible parent, and a possible child after rewiring.
struct Candidate {
    node: u32,
    /// Joint-space distance to the new node.
    distance: f64,
    /// The new node's cost through this one.
    cost: f64,
}

/// The RRT* tree: the nodes (kept in the log) with their current parents and costs from the
/// root, and each node's children, to pass a cheaper cost on to a rewired subtree.
struct StarTree {
    index: NearestIndex,
    parents: Vec<u32>,
    cost: Vec<f64>,
    children: Vec<Vec<u32>>,
    /// γ of the rewiring radius (Karaman & Frazzoli).
    gamma: f64,
}

/// The start node, which never moves.
const ROOT: u32 = 0;

impl StarTree {
    fn new(world: &CollisionWorld, log: &mut EventLog, start: &[f64]) -> Self {
        let robot = world.robot();
        let dof = robot.dof();
        // γ > 2 (1 + 1/d)^(1/d) (μ(X)/ζ_d)^(1/d); the limit box bounds μ(X_free).
        let d = dof as f64;
        let volume: f64 = robot.limits().iter().map(|[lo, hi]| hi - lo).product();
        let gamma =
            2.0 * (1.0 + 1.0 / d).powf(1.0 / d) * (volume / unit_ball_volume(dof)).powf(1.0 / d);
        let mut index = NearestIndex::new(dof);
        index.insert(start, log.add_node(start, NO_NODE, 0));
        Self {
            index,
            parents: vec![NO_NODE],
            cost: vec![0.0],
            children: vec![Vec::new()],
            gamma,
        }
    }

    /// Adds `q` under `parent` at `cost`; returns its id.
    fn insert(&mut self, log: &mut EventLog, q: &[f64], parent: u32, cost: f64) -> u32 {
        let id = log.add_node(q, parent, 0);
        self.index.insert(q, id);
        self.parents.push(parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent as usize].push(id);
        id
    }

    /// The neighbours of `q_new` (always including `near`, the node it was steered from),
    /// cheapest first.
    fn candidates(&self, log: &EventLog, near: u32, q_new: &[f64], range: f64) -> Vec<Candidate> {
        let n = self.index.len();
        let radius = rewire_radius(self.gamma, n, log.dof, range);
        // Within the radius, at most k_n = ⌈2e ln n⌉ nearest (the k-nearest form of RRT*,
        // Karaman & Frazzoli): dense regions near the goal would otherwise return thousands.
        let k = (2.0 * std::f64::consts::E * (n.max(2) as f64).ln()).ceil() as usize;
        let mut neighbours = self.index.nearest_k(q_new, k, radius);
        if !neighbours.iter().any(|(id, _)| *id == near) {
            neighbours.push((near, distance(log.node(near as usize), q_new).powi(2)));
        }
        let mut candidates: Vec<Candidate> = neighbours
            .iter()
            .map(|&(node, d2)| Candidate {
                node,
                distance: d2.sqrt(),
                cost: self.cost[node as usize] + d2.sqrt(),
            })
            .collect();
        candidates.sort_by(|a, b| a.cost.total_cmp(&b.cost).then(a.node.cmp(&b.node)));
        candidates
    }

    /// The cheapest candidate with a proven-free edge to `q_new`, and the cost through it;
    /// otherwise what refused the first (cheapest) one.
    fn choose_parent(
        &self,
        prover: &mut Prover,
        log: &EventLog,
        candidates: &[Candidate],
        q_new: &[f64],
    ) -> Result<(u32, f64), Refusal> {
        let mut first_refusal = None;
        for candidate in candidates {
            let report = prover.edge(log.node(candidate.node as usize), q_new);
            match Refusal::of(&report.verdict) {
                None => return Ok((candidate.node, candidate.cost)),
                Some(refusal) => {
                    first_refusal.get_or_insert(refusal);
                }
            }
        }
        Err(first_refusal.expect("at least the nearest node was tried"))
    }

    /// Moves under `new` every candidate that becomes cheaper through it, with a proven-free
    /// edge, and passes the saving on to its subtree.
    fn rewire(
        &mut self,
        prover: &mut Prover,
        log: &mut EventLog,
        new: u32,
        candidates: &[Candidate],
    ) {
        let parent = self.parents[new as usize];
        let new_cost = self.cost[new as usize];
        for candidate in candidates {
            let id = candidate.node;
            if id == parent || id == ROOT {
                continue;
            }
            let through = new_cost + candidate.distance;
            if through + 1e-12 < self.cost[id as usize]
                && prover
                    .edge(log.node(new as usize), log.node(id as usize))
                    .is_free()
            {
                let old = self.parents[id as usize];
                self.children[old as usize].retain(|c| *c != id);
                self.children[new as usize].push(id);
                self.parents[id as usize] = new;
                log.add_rewire(id, old, new);
                let delta = self.cost[id as usize] - through;
                let mut stack = vec![id];
                while let Some(n) = stack.pop() {
                    self.cost[n as usize] -= delta;
                    stack.extend_from_slice(&self.children[n as usize]);
                }
            }
        }
    }
}

pub fn rrt_star(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    config: &PlannerConfig,
    progress: Option<&Progress>,
) -> SearchResult {
    let began = Instant::now();
    let mut run = SearchRun::new(world, config, progress);
    let mut tree = StarTree::new(world, &mut run.log, start);
    let mut goal_node: Option<u32> = None;
    let mut cost_history = Vec::new();
    let mut sample = Vec::with_capacity(run.log.dof);

    for iteration in 0..config.max_iterations {
        if !run.tick() {
            break;
        }
        if let Some(budget) = config.time_budget_ms
            && goal_node.is_some()
            && began.elapsed().as_secs_f64() * 1e3 > budget
        {
            break;
        }
        run.sampler.goal_region(
            config.effective_goal_bias(),
            goal,
            config.range,
            &mut sample,
        );
        let (near, _) = tree.index.nearest(&sample).expect("the tree has its root");
        let q_near = run.log.node(near as usize).to_vec();
        let (q_new, _) = steer(&q_near, &sample, config.range);
        if q_new == q_near {
            run.log
                .record_refused(&sample, 0, near, &q_new, Refusal::Degenerate);
            continue;
        }
        let candidates = tree.candidates(&run.log, near, &q_new, config.range);
        let (parent, new_cost) =
            match tree.choose_parent(&mut run.prover, &run.log, &candidates, &q_new) {
                Ok(chosen) => chosen,
                Err(refusal) => {
                    run.log.record_refused(&sample, 0, near, &q_new, refusal);
                    continue;
                }
            };
        let new = tree.insert(&mut run.log, &q_new, parent, new_cost);
        tree.rewire(&mut run.prover, &mut run.log, new, &candidates);

        // The goal joins once, as a node; later rewiring improves its parent.
        let mut reached = false;
        if goal_node.is_none() {
            let d_goal = distance(&q_new, goal);
            if d_goal <= config.range && run.prover.edge(&q_new, goal).is_free() {
                goal_node = Some(tree.insert(&mut run.log, goal, new, new_cost + d_goal));
                reached = true;
            }
        }
        if let Some(g) = goal_node {
            let best = tree.cost[g as usize];
            if cost_history.last().is_none_or(|(_, c)| best < *c - 1e-12) {
                cost_history.push((iteration, best));
                run.best_cost(best);
            }
        }
        run.log.record_added(&sample, 0, parent, reached);
    }

    let found = match goal_node {
        Some(g) => Ok(branch(&run.log, &tree.parents, g)),
        None => Err(Nearest::in_index(&tree.index, &run.log, goal)),
    };
    run.finish(found, cost_history)
}
