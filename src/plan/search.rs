//! What the planners share: the proven-edge checker with its counters, sampling inside the
//! limits, and the outcome types.

use std::cell::Cell;
use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::config::PlannerConfig;
use super::events::EventLog;
use crate::collision::{CollisionWorld, ConfigMargins, Contact, EdgeReport, EdgeScratch};

/// Counts every configuration check and proven edge of one query, and keeps the tree nodes'
/// margins so that an edge from a node does not check it again.
pub struct Prover<'w> {
    pub world: &'w CollisionWorld,
    scratch: EdgeScratch,
    /// By node id, where [`Self::keep_end`] stored them.
    node_margins: Vec<Option<ConfigMargins>>,
    checks: u64,
    edges: u64,
}

impl<'w> Prover<'w> {
    pub fn new(world: &'w CollisionWorld) -> Self {
        Self {
            world,
            scratch: SPARE_SCRATCH.try_with(Cell::take).unwrap_or_default(),
            node_margins: Vec::new(),
            checks: 0,
            edges: 0,
        }
    }

    pub fn edge(&mut self, a: &[f64], b: &[f64]) -> EdgeReport {
        let report = self.world.prove_edge(a, b, &mut self.scratch);
        self.count(report)
    }

    /// The edge from tree node `node` of `log` to `b`.
    pub fn edge_from(&mut self, log: &EventLog, node: u32, b: &[f64]) -> EdgeReport {
        let known = self
            .node_margins
            .get(node as usize)
            .and_then(Option::as_ref);
        let report =
            self.world
                .prove_edge_from(log.node(node as usize), known, b, &mut self.scratch);
        self.count(report)
    }

    fn count(&mut self, report: EdgeReport) -> EdgeReport {
        self.checks += u64::from(report.checks);
        self.edges += 1;
        report
    }

    /// Keeps node `node`'s margins if the last edge proven free ended exactly there.
    pub fn keep_end(&mut self, log: &EventLog, node: u32) {
        let margins = self.scratch.end_margins(log.node(node as usize));
        self.keep(node, margins);
    }

    /// Measures and keeps the margins of a node no edge reached, a root, for edges that move
    /// joint j by up to `joint_reach[j]`: 11–50 % of a search's edges start at one (a third on
    /// narrow, counted on the shipped scenes), and each checked it again. True when the
    /// margins show the root free (a root they do not show free may still be).
    pub fn measure_root(&mut self, log: &EventLog, node: u32, joint_reach: &[f64]) -> bool {
        self.checks += 1;
        let margins =
            self.world
                .margins_at(log.node(node as usize), joint_reach, &mut self.scratch);
        let free = margins.is_some();
        self.keep(node, margins);
        free
    }

    fn keep(&mut self, node: u32, margins: Option<ConfigMargins>) {
        let at = node as usize;
        if self.node_margins.len() <= at {
            self.node_margins.resize(at + 1, None);
        }
        self.node_margins[at] = margins;
    }

    /// The counters of a search whose trees are in `log` and whose edges this prover proved.
    pub fn stats(&self, log: &EventLog) -> SearchStats {
        SearchStats {
            iterations: log.iterations() as u64,
            nodes: log.node_count() as u64,
            collision_checks: self.checks,
            edges: self.edges,
        }
    }
}

thread_local! {
    /// The buffers of the last prover this thread dropped, for the next one: growing them from
    /// empty was a tenth of a seed-scene search (a few dozen checks). Every proof sets what it
    /// reads, so what they held before does not matter.
    static SPARE_SCRATCH: Cell<EdgeScratch> = Cell::new(EdgeScratch::default());
}

impl Drop for Prover<'_> {
    fn drop(&mut self) {
        let scratch = std::mem::take(&mut self.scratch);
        // A thread already tearing down its locals keeps nothing.
        let _ = SPARE_SCRATCH.try_with(|spare| spare.set(scratch));
    }
}

/// Uniform samples inside the joint limits, from a seeded ChaCha stream.
pub struct Sampler {
    rng: ChaCha8Rng,
    limits: Vec<[f64; 2]>,
}

impl Sampler {
    pub fn new(seed: u64, limits: Vec<[f64; 2]>) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            limits,
        }
    }

    pub fn uniform(&mut self, out: &mut Vec<f64>) {
        out.clear();
        for [lo, hi] in &self.limits {
            out.push(self.rng.random_range(*lo..=*hi));
        }
    }

    /// The goal with probability `bias`, else a uniform sample.
    pub fn biased(&mut self, bias: f64, goal: &[f64], out: &mut Vec<f64>) {
        if bias > 0.0 && self.rng.random_bool(bias.min(1.0)) {
            out.clear();
            out.extend_from_slice(goal);
        } else {
            self.uniform(out);
        }
    }

    /// A uniform number in [0, 1), for shortcut positions.
    pub fn unit(&mut self) -> f64 {
        self.rng.random::<f64>()
    }

    pub fn index(&mut self, below: usize) -> usize {
        self.rng.random_range(0..below)
    }
}

/// Euclidean joint-space distance.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// `from` moved toward `to` by at most `range`, written to `out`; `true` when it reached `to`.
/// Into a buffer the caller keeps: a search steers once or twice an iteration.
pub(super) fn steer_into(from: &[f64], to: &[f64], range: f64, out: &mut Vec<f64>) -> bool {
    steer_by(from, to, distance(from, to), range, out)
}

/// [`steer_into`] in any metric: `d` is the distance from `from` to `to` in it, and the step
/// along the straight joint-space line covers at most `range` of it.
pub(super) fn steer_by(from: &[f64], to: &[f64], d: f64, range: f64, out: &mut Vec<f64>) -> bool {
    out.clear();
    if d <= range {
        out.extend_from_slice(to);
        return true;
    }
    let t = range / d;
    out.extend(from.iter().zip(to).map(|(a, b)| a + t * (b - a)));
    false
}

/// [`steer_into`] a new vector.
pub(super) fn steer(from: &[f64], to: &[f64], range: f64) -> (Vec<f64>, bool) {
    let mut out = Vec::with_capacity(from.len());
    let arrived = steer_into(from, to, range, &mut out);
    (out, arrived)
}

/// Counters of one query; times are measured by the caller.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SearchStats {
    pub iterations: u64,
    pub nodes: u64,
    pub collision_checks: u64,
    pub edges: u64,
}

/// Why a search returned no path.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The start violates the world: a ball, the floor or the arm itself; the clearance.
    StartCollides(Contact, f64),
    GoalCollides(Contact, f64),
    StartOutsideLimits(usize),
    GoalOutsideLimits(usize),
    /// The budget ran out; the node nearest the goal (by the planner's own measure) and its
    /// joint-space distance to the goal.
    Exhausted {
        iterations: u64,
        nodes: u64,
        nearest: Vec<f64>,
        gap: f64,
    },
}

impl Failure {
    /// One line for the user; `world` names the link of a cylinder.
    pub fn describe(&self, world: Option<&CollisionWorld>) -> String {
        match self {
            Failure::StartCollides(contact, c) => {
                contact.refusal("start", world.map(CollisionWorld::robot), *c)
            }
            Failure::GoalCollides(contact, c) => {
                contact.refusal("goal", world.map(CollisionWorld::robot), *c)
            }
            Failure::StartOutsideLimits(j) => {
                format!("start: joint {} is outside its limits", j + 1)
            }
            Failure::GoalOutsideLimits(j) => format!("goal: joint {} is outside its limits", j + 1),
            Failure::Exhausted {
                iterations,
                nodes,
                gap,
                ..
            } => format!(
                "no path found after {iterations} iterations ({nodes} nodes); the nearest node is {gap:.4} rad from the goal"
            ),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(None))
    }
}

/// The raw result of a planner run: the path through tree nodes, the log and counters.
#[derive(Debug, Clone)]
pub struct SearchResult {
    pub path: Result<Vec<Vec<f64>>, Failure>,
    pub log: EventLog,
    pub stats: SearchStats,
    /// RRT*: (iteration, best path cost) each time the best improved.
    pub cost_history: Vec<(u64, f64)>,
}

impl SearchResult {
    /// A search refused before it began: nothing logged, nothing counted.
    pub(super) fn refused(failure: Failure, dof: usize) -> Self {
        Self {
            path: Err(failure),
            log: EventLog::new(dof),
            stats: SearchStats::default(),
            cost_history: Vec::new(),
        }
    }
}

/// The node of a failed search that came nearest the goal, and its distance to the goal.
pub(super) struct Nearest {
    pub q: Vec<f64>,
    pub gap: f64,
}

/// Counters a running search publishes for another thread to read (a window's progress
/// bar): a few relaxed stores an iteration, nothing else, so the search is the same search.
/// The other thread may also cancel the search, which then ends as if its budget ran out.
#[derive(Debug)]
pub struct Progress {
    iterations: AtomicU64,
    nodes: AtomicU64,
    /// RRT*: the best path cost so far, as f64 bits; NaN while there is none.
    best_cost: AtomicU64,
    searched: AtomicBool,
    cancelled: AtomicBool,
}

/// What [`Progress`] says at one moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgressSnapshot {
    pub iterations: u64,
    pub nodes: u64,
    /// RRT*: the cost (joint-space length) of the best path so far.
    pub best_cost: Option<f64>,
    /// The search is over (what follows, shortening and smoothing, is not counted).
    pub searched: bool,
}

impl Default for Progress {
    fn default() -> Self {
        Self {
            iterations: AtomicU64::new(0),
            nodes: AtomicU64::new(0),
            best_cost: AtomicU64::new(f64::NAN.to_bits()),
            searched: AtomicBool::new(false),
            cancelled: AtomicBool::new(false),
        }
    }
}

impl Progress {
    /// Asks the search to stop at its next iteration.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
    }

    pub fn snapshot(&self) -> ProgressSnapshot {
        let best = f64::from_bits(self.best_cost.load(Ordering::Relaxed));
        ProgressSnapshot {
            iterations: self.iterations.load(Ordering::Relaxed),
            nodes: self.nodes.load(Ordering::Relaxed),
            best_cost: (!best.is_nan()).then_some(best),
            searched: self.searched.load(Ordering::Relaxed),
        }
    }
}

/// A search in progress: what every planner keeps (the log, the edge prover, the sampler).
pub(super) struct SearchRun<'w> {
    pub log: EventLog,
    pub prover: Prover<'w>,
    pub sampler: Sampler,
    progress: Option<&'w Progress>,
}

impl<'w> SearchRun<'w> {
    pub(super) fn new(
        world: &'w CollisionWorld,
        config: &PlannerConfig,
        progress: Option<&'w Progress>,
    ) -> Self {
        Self {
            log: EventLog::new(world.robot().dof()),
            prover: Prover::new(world),
            sampler: Sampler::new(config.seed, world.robot().limits()),
            progress,
        }
    }

    /// The failure of the first endpoint, start then goal, that collides;
    /// `proven_free[i]`: its root's margins showed endpoint i free, which saves its check (two
    /// were a sixteenth of a short search with the world).
    pub(super) fn colliding_endpoint(
        &self,
        start: &[f64],
        goal: &[f64],
        proven_free: [bool; 2],
    ) -> Option<Failure> {
        let world = self.prover.world;
        let contact = |q: &[f64], proven: bool| (!proven).then(|| world.first_violation(q))?;
        if let Some(contact) = contact(start, proven_free[0]) {
            return Some(Failure::StartCollides(contact, world.clearance()));
        }
        contact(goal, proven_free[1]).map(|c| Failure::GoalCollides(c, world.clearance()))
    }

    /// Publishes the iterations and nodes so far; planners call it once an iteration and stop
    /// when it returns false (cancelled).
    pub(super) fn tick(&self) -> bool {
        let Some(p) = self.progress else {
            return true;
        };
        p.iterations
            .store(self.log.iterations() as u64, Ordering::Relaxed);
        p.nodes
            .store(self.log.node_count() as u64, Ordering::Relaxed);
        !p.cancelled.load(Ordering::Relaxed)
    }

    /// Publishes a new best path cost.
    pub(super) fn best_cost(&self, cost: f64) {
        if let Some(p) = self.progress {
            p.best_cost.store(cost.to_bits(), Ordering::Relaxed);
        }
    }

    /// The result: the path found, or the budget's exhaustion and the nearest node.
    pub(super) fn finish(
        self,
        found: Result<Vec<Vec<f64>>, Nearest>,
        cost_history: Vec<(u64, f64)>,
    ) -> SearchResult {
        self.tick();
        if let Some(p) = self.progress {
            p.searched.store(true, Ordering::Relaxed);
        }
        let stats = self.prover.stats(&self.log);
        let path = found.map_err(|Nearest { q, gap }| Failure::Exhausted {
            iterations: stats.iterations,
            nodes: stats.nodes,
            nearest: q,
            gap,
        });
        SearchResult {
            path,
            log: self.log,
            stats,
            cost_history,
        }
    }
}

/// Walks parents from `node` to its root and returns the configurations root-first.
pub fn branch(log: &EventLog, parents: &[u32], node: u32) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let mut at = node;
    while at != super::events::NO_NODE {
        out.push(log.node(at as usize).to_vec());
        at = parents[at as usize];
    }
    out.reverse();
    out
}
