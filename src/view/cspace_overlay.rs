//! What a replay moment shows, projected onto a C-space slice: the tree, the iteration's
//! marks, the path and the trajectory, start and goal. The plan is straight in joint space, so
//! these are its true shadows on (q_I, q_J), unlike the tool-point traces of the 3D view.

use super::cspace::SlicePlane;
use super::timeline::{Shown, TRAIL_POINTS, Timeline};
use super::tree::Extension;
use crate::plan::NO_NODE;

/// A point in the slice's unit coordinates (see [`SlicePlane`]).
pub type UnitPoint = [f64; 2];

/// A tree edge, parent to child, and the share of the search done when the child joined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceEdge {
    pub from: UnitPoint,
    pub to: UnitPoint,
    pub age: f32,
}

/// An iteration's marks in the slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceMarks {
    pub sample: UnitPoint,
    pub near: UnitPoint,
    /// The new node, or where a blocked extension was headed.
    pub reached: Option<UnitPoint>,
    /// Where a blocked extension hit (the colliding configuration its proof found).
    pub hit: Option<UnitPoint>,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct SliceOverlay {
    pub tree: Vec<SliceEdge>,
    pub marks: Option<SliceMarks>,
    pub path: Vec<UnitPoint>,
    pub trajectory: Vec<UnitPoint>,
    pub start: Option<UnitPoint>,
    pub goal: Option<UnitPoint>,
    /// Where `shown` puts the arm.
    pub pose: Option<UnitPoint>,
}

impl SliceOverlay {
    /// `shown` (a moment of `timeline`) on `plane`, with the plan's `start` and `goal`.
    pub fn new(
        plane: &SlicePlane,
        timeline: &Timeline,
        shown: &Shown,
        start: &[f64],
        goal: Option<&[f64]>,
    ) -> Self {
        let unit = |q: &[f64]| plane.unit(q);
        let mut overlay = Self {
            path: shown
                .path
                .map_or(Vec::new(), |p| p.iter().map(|q| unit(q)).collect()),
            start: Some(unit(start)),
            goal: goal.map(unit),
            pose: Some(unit(&shown.q)),
            ..Self::default()
        };
        if let Some(step) = &shown.tree {
            let snapshot = step.log.snapshot(step.iteration);
            let last = step.log.iterations().max(1) as f32;
            overlay.tree = (0..snapshot.node_count)
                .filter(|&k| snapshot.parents[k] != NO_NODE)
                .map(|k| SliceEdge {
                    from: unit(step.log.node(snapshot.parents[k] as usize)),
                    to: unit(step.log.node(k)),
                    age: step
                        .geometry
                        .iterations
                        .get(k)
                        .map_or(0.0, |&i| i as f32 / last),
                })
                .collect();
            overlay.marks = step.marks().map(|marks| {
                let (reached, hit) = match &marks.extension {
                    Extension::Added(node) => (Some(unit(step.log.node(*node))), None),
                    Extension::Blocked { target, hit, .. } => (Some(unit(target)), Some(unit(hit))),
                    Extension::Other => (None, None),
                };
                SliceMarks {
                    sample: unit(&marks.sample),
                    near: unit(step.log.node(marks.near)),
                    reached,
                    hit,
                }
            });
        }
        // The trajectory where the 3D view draws its trail.
        if shown.trail.is_some()
            && let Some(duration) = timeline.duration()
        {
            overlay.trajectory = (0..=TRAIL_POINTS)
                .filter_map(|k| timeline.pose_at(duration * k as f64 / TRAIL_POINTS as f64))
                .map(|q| unit(&q))
                .collect();
        }
        overlay
    }
}
