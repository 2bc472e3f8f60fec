//! A compact, indexable log of a search, so the tree's growth can be replayed iteration by
//! iteration, forwards and backwards.
//!
//! Nodes are only ever appended, so the tree after iteration k is a prefix of the node array
//! (`nodes_after`); RRT* rewirings are kept in order and undone or redone to reach any k.

/// Marks "no node" in `u32` node fields.
pub const NO_NODE: u32 = u32::MAX;

/// What one iteration did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Outcome {
    /// A new node joined the tree.
    Added,
    /// The extension's edge hit an obstacle (`cylinder`, `obstacle` say which).
    Blocked,
    /// The edge could be neither proven free nor shown to collide (a grazing contact).
    Unproven,
    /// The extension left the joint limits.
    OutOfLimits,
    /// The sample was too close to the tree to extend it.
    Degenerate,
    /// The goal joined the tree: the search succeeded this iteration.
    Reached,
}

/// One iteration: 20 bytes, plus the sample (4 bytes a joint) in `EventLog::samples`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Event {
    /// Nodes in the trees after this iteration.
    pub nodes_after: u32,
    /// Rewirings done up to and including this iteration.
    pub rewires_after: u32,
    /// The node that was extended.
    pub near: u32,
    /// For `Blocked`: the obstacle hit (0-based, scene order).
    pub obstacle: u32,
    /// For `Blocked`: the robot cylinder that hit it.
    pub cylinder: u16,
    pub outcome: Outcome,
    /// Which tree was extended (RRT-Connect: 0 from the start, 1 from the goal).
    pub tree: u8,
}

/// RRT*: `node`'s parent changed from `old_parent` to `new_parent`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rewire {
    pub node: u32,
    pub old_parent: u32,
    pub new_parent: u32,
}

/// The whole search, replayable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EventLog {
    pub dof: usize,
    pub events: Vec<Event>,
    /// The sample of each iteration (f32 is enough to draw it), `dof` values each.
    pub samples: Vec<f32>,
    /// Node configurations, `dof` values each, in insertion order.
    pub nodes: Vec<f64>,
    /// Each node's parent when it was inserted (`NO_NODE` for roots).
    pub first_parent: Vec<u32>,
    /// Which tree each node belongs to.
    pub node_tree: Vec<u8>,
    pub rewires: Vec<Rewire>,
    /// The configuration a blocked extension tried to reach, by iteration.
    pub blocked_targets: Vec<(u32, Vec<f32>)>,
}

/// The trees as they stood after some iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeSnapshot {
    pub node_count: usize,
    /// Parent of each of the first `node_count` nodes.
    pub parents: Vec<u32>,
}

impl EventLog {
    pub fn new(dof: usize) -> Self {
        Self {
            dof,
            ..Self::default()
        }
    }

    pub fn iterations(&self) -> usize {
        self.events.len()
    }

    pub fn node(&self, i: usize) -> &[f64] {
        &self.nodes[i * self.dof..(i + 1) * self.dof]
    }

    pub fn node_count(&self) -> usize {
        self.first_parent.len()
    }

    pub fn sample(&self, iteration: usize) -> &[f32] {
        &self.samples[iteration * self.dof..(iteration + 1) * self.dof]
    }

    /// The configuration a blocked extension at `iteration` tried to reach.
    pub fn blocked_target(&self, iteration: usize) -> Option<&[f32]> {
        let key = iteration as u32;
        self.blocked_targets
            .binary_search_by_key(&key, |(i, _)| *i)
            .ok()
            .map(|at| self.blocked_targets[at].1.as_slice())
    }

    pub(super) fn add_node(&mut self, q: &[f64], parent: u32, tree: u8) -> u32 {
        let id = self.first_parent.len() as u32;
        self.nodes.extend_from_slice(q);
        self.first_parent.push(parent);
        self.node_tree.push(tree);
        id
    }

    pub(super) fn record(&mut self, sample: &[f64], event: Event) {
        self.samples.extend(sample.iter().map(|&v| v as f32));
        self.events.push(event);
    }

    pub(super) fn record_blocked_target(&mut self, q: &[f64]) {
        let iteration = self.events.len() as u32;
        self.blocked_targets
            .push((iteration, q.iter().map(|&v| v as f32).collect()));
    }

    /// Mean bytes stored per iteration (events, samples, rewirings, blocked targets).
    pub fn bytes_per_iteration(&self) -> f64 {
        if self.events.is_empty() {
            return 0.0;
        }
        let bytes = self.events.len() * size_of::<Event>()
            + self.samples.len() * size_of::<f32>()
            + self.rewires.len() * size_of::<Rewire>()
            + self
                .blocked_targets
                .iter()
                .map(|(_, q)| size_of::<u32>() + q.len() * size_of::<f32>())
                .sum::<usize>();
        bytes as f64 / self.events.len() as f64
    }

    /// The trees after iteration `k` (0-based; clamped to the last iteration). Cost is the
    /// node count plus the rewirings up to k.
    pub fn snapshot(&self, k: usize) -> TreeSnapshot {
        let Some(event) = self.events.get(k.min(self.events.len().saturating_sub(1))) else {
            return TreeSnapshot {
                node_count: self.node_count().min(self.roots()),
                parents: self.first_parent[..self.node_count().min(self.roots())].to_vec(),
            };
        };
        let node_count = event.nodes_after as usize;
        let mut parents = self.first_parent[..node_count].to_vec();
        for rewire in &self.rewires[..event.rewires_after as usize] {
            if let Some(p) = parents.get_mut(rewire.node as usize) {
                *p = rewire.new_parent;
            }
        }
        TreeSnapshot {
            node_count,
            parents,
        }
    }

    /// Nodes that exist before the first iteration (the roots).
    fn roots(&self) -> usize {
        self.first_parent
            .iter()
            .take_while(|p| **p == NO_NODE)
            .count()
    }
}
