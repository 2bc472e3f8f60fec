//! A compact, indexable log of a search, so the tree's growth can be replayed iteration by
//! iteration, forwards and backwards.
//!
//! Nodes are only ever appended, so the tree after iteration k is a prefix of the node array
//! (`nodes_after`); RRT* rewirings are kept in order and undone or redone to reach any k.

use crate::collision::{Contact, EdgeVerdict};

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

/// Why an extension added no node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Refusal {
    OutOfLimits,
    Degenerate,
    /// The edge could be neither proven free nor shown to collide.
    Unproven,
    /// The edge hits something (a ball, the floor or the arm itself) at edge parameter `s`,
    /// the colliding configuration the proof found (not necessarily the first along it).
    Blocked {
        contact: Contact,
        s: f64,
    },
}

impl Refusal {
    /// What an edge verdict refuses; `None` for a free edge.
    pub(super) fn of(verdict: &EdgeVerdict) -> Option<Refusal> {
        match verdict {
            EdgeVerdict::Free => None,
            EdgeVerdict::Collides { s, contact } => Some(Refusal::Blocked {
                contact: *contact,
                s: *s,
            }),
            EdgeVerdict::Unproven { .. } => Some(Refusal::Unproven),
        }
    }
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
    /// The blocked extensions, by iteration.
    pub blocked: Vec<BlockedExtension>,
}

/// An extension that hit something, from the iteration's `near` node toward `target`.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockedExtension {
    pub iteration: u32,
    /// The configuration it tried to reach.
    pub target: Vec<f32>,
    /// Edge parameter of the colliding configuration the proof found: near + hit (target − near),
    /// to f32 precision (enough to draw it).
    pub hit: f32,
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

    /// The extension of `iteration` if it was blocked.
    pub fn blocked(&self, iteration: usize) -> Option<&BlockedExtension> {
        let key = iteration as u32;
        self.blocked
            .binary_search_by_key(&key, |b| b.iteration)
            .ok()
            .map(|at| &self.blocked[at])
    }

    pub(super) fn add_node(&mut self, q: &[f64], parent: u32, tree: u8) -> u32 {
        let id = self.first_parent.len() as u32;
        self.nodes.extend_from_slice(q);
        self.first_parent.push(parent);
        self.node_tree.push(tree);
        id
    }

    /// RRT*: `node` moves from `old_parent` to `new_parent`.
    pub(super) fn add_rewire(&mut self, node: u32, old_parent: u32, new_parent: u32) {
        self.rewires.push(Rewire {
            node,
            old_parent,
            new_parent,
        });
    }

    /// Logs an iteration whose extension from `near` in `tree` added a node; `reached`: the
    /// goal joined the tree too.
    pub(super) fn record_added(&mut self, sample: &[f64], tree: u8, near: u32, reached: bool) {
        let outcome = if reached {
            Outcome::Reached
        } else {
            Outcome::Added
        };
        self.record(sample, tree, near, outcome, None);
    }

    /// Logs an iteration whose extension from `near` in `tree` toward `target` added nothing.
    pub(super) fn record_refused(
        &mut self,
        sample: &[f64],
        tree: u8,
        near: u32,
        target: &[f64],
        refusal: Refusal,
    ) {
        let (outcome, blocker) = match refusal {
            Refusal::OutOfLimits => (Outcome::OutOfLimits, None),
            Refusal::Degenerate => (Outcome::Degenerate, None),
            Refusal::Unproven => (Outcome::Unproven, None),
            Refusal::Blocked { contact, s } => {
                self.blocked.push(BlockedExtension {
                    iteration: self.events.len() as u32,
                    target: target.iter().map(|&v| v as f32).collect(),
                    hit: s as f32,
                });
                (Outcome::Blocked, Some(contact))
            }
        };
        self.record(sample, tree, near, outcome, blocker);
    }

    /// Appends one iteration; the node and rewiring counters are the log's own.
    fn record(
        &mut self,
        sample: &[f64],
        tree: u8,
        near: u32,
        outcome: Outcome,
        blocker: Option<Contact>,
    ) {
        self.samples.extend(sample.iter().map(|&v| v as f32));
        self.events.push(Event {
            nodes_after: self.node_count() as u32,
            rewires_after: self.rewires.len() as u32,
            near,
            // The floor and the arm's own cylinders are no obstacle: `NO_NODE` marks them.
            obstacle: match blocker {
                Some(Contact::Obstacle(pair)) => pair.obstacle as u32,
                _ => u32::MAX,
            },
            cylinder: blocker.map_or(u16::MAX, |c| c.cylinder() as u16),
            outcome,
            tree,
        });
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
                .blocked
                .iter()
                .map(|b| size_of::<u32>() + (1 + b.target.len()) * size_of::<f32>())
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::PairDistance;

    #[test]
    fn the_log_counts_nodes_and_rewirings_and_keeps_blocked_targets() {
        let mut log = EventLog::new(2);
        let root = log.add_node(&[0.0, 0.0], NO_NODE, 0);
        let pair = PairDistance {
            cylinder: 3,
            obstacle: 5,
            distance: 0.001,
        };
        log.record_refused(
            &[1.0, 1.0],
            1,
            root,
            &[0.5, 0.25],
            Refusal::Blocked {
                contact: Contact::Obstacle(pair),
                s: 0.75,
            },
        );
        let a = log.add_node(&[0.1, 0.0], root, 0);
        log.record_added(&[0.2, 0.0], 0, root, false);
        let b = log.add_node(&[0.1, 0.1], root, 0);
        log.add_rewire(b, root, a);
        log.record_added(&[0.2, 0.2], 0, a, true);
        log.record_refused(&[0.3, 0.3], 0, b, &[0.3, 0.3], Refusal::Degenerate);

        assert_eq!(
            log.events[0],
            Event {
                nodes_after: 1,
                rewires_after: 0,
                near: root,
                obstacle: 5,
                cylinder: 3,
                outcome: Outcome::Blocked,
                tree: 1,
            }
        );
        let counters = |e: &Event| (e.nodes_after, e.rewires_after, e.outcome, e.obstacle);
        assert_eq!(counters(&log.events[1]), (2, 0, Outcome::Added, u32::MAX));
        assert_eq!(counters(&log.events[2]), (3, 1, Outcome::Reached, u32::MAX));
        assert_eq!(
            counters(&log.events[3]),
            (3, 1, Outcome::Degenerate, u32::MAX)
        );
        // Only the blocked iteration keeps its target and where it hit.
        let blocked = log.blocked(0).expect("iteration 0 was blocked");
        assert_eq!(
            (blocked.target.as_slice(), blocked.hit),
            (&[0.5_f32, 0.25][..], 0.75)
        );
        assert_eq!(log.blocked(3), None);
        assert_eq!(log.sample(2), &[0.2_f32, 0.2]);
        assert_eq!(log.snapshot(1).parents, vec![NO_NODE, root]);
        assert_eq!(log.snapshot(2).parents, vec![NO_NODE, root, a]);
    }

    #[test]
    fn an_edge_verdict_names_its_refusal() {
        let pair = PairDistance {
            cylinder: 1,
            obstacle: 2,
            distance: 0.0,
        };
        let contact = Contact::Obstacle(pair);
        let collides = EdgeVerdict::Collides { s: 0.5, contact };
        assert_eq!(
            Refusal::of(&collides),
            Some(Refusal::Blocked { contact, s: 0.5 })
        );
        let unproven = EdgeVerdict::Unproven { s: 0.5 };
        assert_eq!(Refusal::of(&unproven), Some(Refusal::Unproven));
        assert_eq!(Refusal::of(&EdgeVerdict::Free), None);
    }
}
