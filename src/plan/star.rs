//! RRT* (Karaman & Frazzoli), started bidirectionally: RRT-Connect's two trees until they
//! meet, joined into one tree from the start; then informed samples, the cheapest
//! proven-free parent within a shrinking radius and rewiring of neighbours through the new
//! node improve the path to the goal until the iteration or time budget is spent (anytime).

use std::f64::consts::PI;
use std::time::Instant;

use super::config::PlannerConfig;
use super::connect::connect_trees;
use super::events::{EventLog, NO_NODE, Refusal};
use super::nearest::NearestIndex;
use super::search::{Progress, Prover, Sampler, SearchResult, SearchRun, branch, distance, steer};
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
    /// RRT-Connect's two trees as one tree from the start: the goal tree is re-rooted at its
    /// node of the joining edge and hung under the start tree's (each parent on that branch
    /// reversed, logged as rewirings), so every node and proven edge of both trees counts.
    fn from_trees(world: &CollisionWorld, log: &mut EventLog, joined: (u32, u32)) -> Self {
        let robot = world.robot();
        let dof = robot.dof();
        // γ > 2 (1 + 1/d)^(1/d) (μ(X)/ζ_d)^(1/d); the limit box bounds μ(X_free).
        let d = dof as f64;
        let volume: f64 = robot.limits().iter().map(|[lo, hi]| hi - lo).product();
        let gamma =
            2.0 * (1.0 + 1.0 / d).powf(1.0 / d) * (volume / unit_ball_volume(dof)).powf(1.0 / d);
        let n = log.node_count();
        let mut parents = log.first_parent.clone();
        let (mut child, mut at) = joined;
        while at != NO_NODE {
            let old = parents[at as usize];
            parents[at as usize] = child;
            log.add_rewire(at, old, child);
            (child, at) = (at, old);
        }
        let mut children = vec![Vec::new(); n];
        for (id, p) in parents.iter().enumerate() {
            if *p != NO_NODE {
                children[*p as usize].push(id as u32);
            }
        }
        let mut cost = vec![0.0; n];
        let mut stack = vec![ROOT];
        while let Some(p) = stack.pop() {
            for &c in &children[p as usize] {
                cost[c as usize] =
                    cost[p as usize] + distance(log.node(p as usize), log.node(c as usize));
                stack.push(c);
            }
        }
        let mut index = NearestIndex::new(dof);
        for id in 0..n {
            index.insert(log.node(id), id as u32);
        }
        Self {
            index,
            parents,
            cost,
            children,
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
    /// otherwise what refused the edge from `near` (the node the log names as extended, so a
    /// blocked edge's parameter is along near → q_new).
    fn choose_parent(
        &self,
        prover: &mut Prover,
        log: &EventLog,
        candidates: &[Candidate],
        near: u32,
        q_new: &[f64],
    ) -> Result<(u32, f64), Refusal> {
        let mut near_refusal = None;
        for candidate in candidates {
            let report = prover.edge_from(log, candidate.node, q_new);
            match Refusal::of(&report.verdict) {
                None => return Ok((candidate.node, candidate.cost)),
                Some(refusal) if candidate.node == near => near_refusal = Some(refusal),
                Some(_) => {}
            }
        }
        Err(near_refusal.expect("the nearest node is a candidate"))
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
                && prover.edge_from(log, new, log.node(id as usize)).is_free()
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

/// Informed sampling (Gammell, Srinivasa & Barfoot): uniform in the part of the limit box
/// where a path through the sample could be shorter than the best, the prolate hyperspheroid
/// |x − start| + |x − goal| ≤ c_best.
struct Informed {
    start: Vec<f64>,
    goal: Vec<f64>,
    centre: Vec<f64>,
    /// Householder vector mapping the first axis onto the start–goal direction.
    axis: Vec<f64>,
    c_min: f64,
    box_volume: f64,
    limits: Vec<[f64; 2]>,
}

/// Draws before an informed sample falls back to a uniform one.
const INFORMED_ATTEMPTS: usize = 100;

impl Informed {
    fn new(world: &CollisionWorld, start: &[f64], goal: &[f64]) -> Self {
        let limits = world.robot().limits();
        let c_min = distance(start, goal);
        let mut axis: Vec<f64> = start
            .iter()
            .zip(goal)
            .map(|(s, g)| if c_min > 0.0 { (s - g) / c_min } else { 0.0 })
            .collect();
        axis[0] += 1.0;
        Self {
            start: start.to_vec(),
            goal: goal.to_vec(),
            centre: start.iter().zip(goal).map(|(s, g)| 0.5 * (s + g)).collect(),
            axis,
            c_min,
            box_volume: limits.iter().map(|[lo, hi]| hi - lo).product(),
            limits,
        }
    }

    fn sample(&self, sampler: &mut Sampler, c_best: f64, out: &mut Vec<f64>) {
        let d = self.centre.len();
        let c_best = c_best.max(self.c_min);
        let r1 = 0.5 * c_best;
        let r2 = 0.5 * (c_best * c_best - self.c_min * self.c_min).sqrt();
        let volume = unit_ball_volume(d) * r1 * r2.powi(d as i32 - 1);
        let vv: f64 = self.axis.iter().map(|a| a * a).sum();
        let mut ball = vec![0.0; d];
        for _ in 0..INFORMED_ATTEMPTS {
            if volume >= self.box_volume {
                // The spheroid is larger than the box: reject uniform samples outside it.
                sampler.uniform(out);
                if distance(out, &self.start) + distance(out, &self.goal) <= c_best {
                    return;
                }
                continue;
            }
            // Uniform in the unit ball: a Gaussian direction, a radius u^(1/d).
            for x in ball.iter_mut() {
                let (u1, u2) = (sampler.unit(), sampler.unit());
                *x = (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            }
            let norm = ball.iter().map(|x| x * x).sum::<f64>().sqrt();
            let radius = sampler.unit().powf(1.0 / d as f64);
            for (j, x) in ball.iter_mut().enumerate() {
                *x *= radius / norm.max(f64::MIN_POSITIVE) * if j == 0 { r1 } else { r2 };
            }
            let dot: f64 = self.axis.iter().zip(&ball).map(|(a, x)| a * x).sum();
            let k = if vv > 1e-18 { 2.0 * dot / vv } else { 0.0 };
            out.clear();
            out.extend(
                self.centre
                    .iter()
                    .zip(&ball)
                    .zip(&self.axis)
                    .map(|((c, x), a)| c + x - k * a),
            );
            if out
                .iter()
                .zip(&self.limits)
                .all(|(v, [lo, hi])| (lo..=hi).contains(&v))
            {
                return;
            }
        }
        sampler.uniform(out);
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
    // Bidirectional first: RRT-Connect finds a first path where RRT*'s single tree would
    // wander, then RRT* improves it within the rest of the budget.
    let trees = match connect_trees(&mut run, start, goal, config) {
        Ok(trees) => trees,
        Err(failure) => return SearchResult::refused(failure, start.len()),
    };
    let Some(joined) = trees.joined else {
        let nearest = trees.nearest_to(&run.log, goal);
        return run.finish(Err(nearest), Vec::new());
    };
    let goal_node = trees.roots[1];
    let mut tree = StarTree::from_trees(world, &mut run.log, joined);
    // The iteration that joined the trees also made them one.
    let joined_at = run.log.iterations() - 1;
    run.log.events[joined_at].rewires_after = run.log.rewires.len() as u32;
    let mut cost_history = vec![(joined_at as u64, tree.cost[goal_node as usize])];
    run.best_cost(tree.cost[goal_node as usize]);

    let informed = Informed::new(world, start, goal);
    let mut sample = Vec::with_capacity(run.log.dof);
    for iteration in run.log.iterations() as u64..config.max_iterations {
        if !run.tick() {
            break;
        }
        if let Some(budget) = config.time_budget_ms
            && began.elapsed().as_secs_f64() * 1e3 > budget
        {
            break;
        }
        let best = tree.cost[goal_node as usize];
        informed.sample(&mut run.sampler, best, &mut sample);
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
            match tree.choose_parent(&mut run.prover, &run.log, &candidates, near, &q_new) {
                Ok(chosen) => chosen,
                Err(refusal) => {
                    run.log.record_refused(&sample, 0, near, &q_new, refusal);
                    continue;
                }
            };
        let new = tree.insert(&mut run.log, &q_new, parent, new_cost);
        // choose_parent's last edge was the free one that ends at q_new.
        run.prover.keep_end(&run.log, new);
        tree.rewire(&mut run.prover, &mut run.log, new, &candidates);
        let best = tree.cost[goal_node as usize];
        if cost_history.last().is_none_or(|(_, c)| best < *c - 1e-12) {
            cost_history.push((iteration, best));
            run.best_cost(best);
        }
        run.log.record_added(&sample, 0, parent, false);
    }

    let found = Ok(branch(&run.log, &tree.parents, goal_node));
    run.finish(found, cost_history)
}
