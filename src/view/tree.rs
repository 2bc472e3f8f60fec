//! The search tree as the replay shows it: its nodes' tool points, computed once per search,
//! and what one iteration marks.

use glam::Vec3;

use super::tool_point;
use crate::plan::{EventLog, Outcome};
use crate::robot::Robot;

/// Tool-point positions of every node of a search, computed once per search so replaying
/// any iteration only slices them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TreeGeometry {
    pub positions: Vec<Vec3>,
    /// The iteration in which each node joined (0 for roots).
    pub iterations: Vec<u32>,
}

impl TreeGeometry {
    pub fn new(robot: &Robot, log: &EventLog) -> Self {
        let positions = (0..log.node_count())
            .map(|i| tool_point(robot, log.node(i)))
            .collect();
        let mut iterations = vec![0u32; log.node_count()];
        let mut first = 0usize;
        for (k, event) in log.events.iter().enumerate() {
            let end = event.nodes_after as usize;
            for it in iterations.iter_mut().take(end).skip(first) {
                *it = k as u32;
            }
            first = first.max(end);
        }
        Self {
            positions,
            iterations,
        }
    }
}

/// The search tree at one iteration of its replay.
#[derive(Debug, Clone, Copy)]
pub struct TreeStep<'a> {
    pub log: &'a EventLog,
    pub geometry: &'a TreeGeometry,
    pub iteration: usize,
    /// Mark the iteration's sample, extended node and new node.
    pub mark: bool,
}

/// Which of the tree's edges the 3D view draws: all of them hide the arm in a big search, and
/// the branch to the current node is what the arm would follow back to the start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TreeEdges {
    #[default]
    All,
    /// Only the edges from the current node back to its root.
    Branch,
    /// No edges; the iteration's marks stay.
    Hidden,
}

/// How the 3D view draws the tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TreeDisplay {
    pub edges: TreeEdges,
    /// Older edges fade out, so the growth of the last iterations stands out.
    pub fade_by_age: bool,
    /// Draw at most this many edges: every k-th node's, and the branch to the current node
    /// whole (beyond the budget where the branch alone is longer).
    pub max_edges: Option<usize>,
}

/// What one iteration of the search did, in joint space: the replay marks it.
#[derive(Debug, Clone, PartialEq)]
pub struct Marks {
    /// The iteration's random sample.
    pub sample: Vec<f64>,
    /// The node it extended.
    pub near: usize,
    pub extension: Extension,
}

/// How the extension towards the sample ended, as far as the replay draws it.
#[derive(Debug, Clone, PartialEq)]
pub enum Extension {
    /// It added node `.0`: the arm is drawn there.
    Added(usize),
    /// `cylinder` hit something on the way to `target`, at `hit` (the colliding configuration
    /// the proof found, rebuilt from the log's f32 values): the arm is drawn there.
    Blocked {
        target: Vec<f64>,
        hit: Vec<f64>,
        cylinder: usize,
    },
    /// Nothing to draw (unprovable, out of limits, too close, or no target recorded).
    Other,
}

impl TreeStep<'_> {
    /// The node the step is about: the one its iteration added, else the one it extended,
    /// else (an unmarked step) the newest node.
    pub fn current_node(&self) -> Option<usize> {
        match self.marks() {
            Some(Marks {
                extension: Extension::Added(node),
                ..
            }) => Some(node),
            Some(marks) => Some(marks.near),
            None => self.log.snapshot(self.iteration).node_count.checked_sub(1),
        }
    }

    /// The iteration's marks, if this step is marked and the iteration exists.
    pub fn marks(&self) -> Option<Marks> {
        if !self.mark || self.iteration >= self.log.iterations() {
            return None;
        }
        let widen = |q: &[f32]| q.iter().map(|&v| f64::from(v)).collect::<Vec<f64>>();
        let event = self.log.events[self.iteration];
        let extension = match event.outcome {
            Outcome::Added | Outcome::Reached => Extension::Added(event.nodes_after as usize - 1),
            Outcome::Blocked => match self.log.blocked(self.iteration) {
                Some(blocked) => {
                    let target = widen(&blocked.target);
                    let near = self.log.node(event.near as usize);
                    let s = f64::from(blocked.hit);
                    Extension::Blocked {
                        hit: near
                            .iter()
                            .zip(&target)
                            .map(|(a, b)| a + s * (b - a))
                            .collect(),
                        target,
                        cylinder: event.cylinder as usize,
                    }
                }
                None => Extension::Other,
            },
            _ => Extension::Other,
        };
        Some(Marks {
            sample: widen(self.log.sample(self.iteration)),
            near: event.near as usize,
            extension,
        })
    }
}
