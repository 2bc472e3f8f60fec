//! The moments a plan can show, and what each of them shows: the one mapping the window, the
//! snapshot, the films and the C-space view share.

use glam::Vec3;

use super::draw::SceneView;
use super::tool_point;
use super::tree::{TreeDisplay, TreeGeometry, TreeStep};
use crate::collision::CollisionWorld;
use crate::plan::EventLog;
use crate::render::OrbitCamera;
use crate::robot::Robot;
use crate::scene::Scene;
use crate::traj::{PiecewisePoly, Smoothed};

/// Points of the tool-point trail drawn along a trajectory (one more than this, both ends in).
pub const TRAIL_POINTS: usize = 200;

/// One moment of the replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Moment {
    /// The arm at the caller's pose (the pendant's, the scene's start), the trail behind it.
    Pose,
    /// The search after iteration `.0` (clamped to the last): the tree as it stood, the
    /// iteration's sample, extended node and new node marked, the path once the search is over.
    Tree(usize),
    /// The trajectory at `.0` seconds: the arm there, the path and the trail.
    Trajectory(f64),
}

/// What a sequence of moments plays (a film, an auto-play).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Play {
    /// The tree's growth, iteration by iteration.
    Tree,
    /// The trajectory in time.
    Trajectory,
}

/// The tool points a plan is drawn with, computed once per plan: forward kinematics of every
/// tree node is too slow to redo every frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Traces {
    pub tree: TreeGeometry,
    /// The tool point along the trajectory, see [`trail`].
    pub trail: Vec<Vec3>,
}

/// Nothing to draw: the traces of no plan.
static NO_TRACES: Traces = Traces {
    tree: TreeGeometry {
        positions: Vec::new(),
        iterations: Vec::new(),
    },
    trail: Vec::new(),
};

impl Traces {
    /// The traces of a search (`log`) and of its smoothed motion, either of which may be
    /// missing (no plan, or a failed one whose search is still worth replaying).
    pub fn new(robot: &Robot, log: Option<&EventLog>, motion: Option<&Smoothed>) -> Self {
        Self {
            tree: log
                .map(|log| TreeGeometry::new(robot, log))
                .unwrap_or_default(),
            trail: motion
                .map(|m| trail(robot, &m.trajectory))
                .unwrap_or_default(),
        }
    }
}

/// The tool point at [`TRAIL_POINTS`] even steps of `trajectory`'s duration, both ends in.
pub fn trail(robot: &Robot, trajectory: &PiecewisePoly) -> Vec<Vec3> {
    let at = |i: usize| trajectory.duration() * i as f64 / TRAIL_POINTS as f64;
    (0..=TRAIL_POINTS)
        .map(|i| tool_point(robot, &trajectory.eval(at(i)).q))
        .collect()
}

/// What one moment shows, in joint space and as tool-point traces; [`Shown::in_scene`] makes
/// it the input of [`super::build_frame`].
#[derive(Debug, Clone)]
pub struct Shown<'a> {
    /// Where the arm is drawn (a marked tree step moves it on to the step's extension).
    pub q: Vec<f64>,
    pub tree: Option<TreeStep<'a>>,
    pub path: Option<&'a [Vec<f64>]>,
    pub trail: Option<&'a [Vec3]>,
}

impl Shown<'_> {
    /// The view of this moment in `scene` (with its collision world), seen by `camera`, no
    /// obstacle selected.
    pub fn in_scene<'s>(
        &'s self,
        scene: &'s Scene,
        world: &'s CollisionWorld,
        camera: OrbitCamera,
    ) -> SceneView<'s> {
        SceneView {
            scene,
            world,
            q: &self.q,
            camera,
            tree: self.tree,
            tree_display: TreeDisplay::default(),
            path: self.path,
            trail: self.trail,
            selected_obstacle: None,
        }
    }
}

/// A plan's replay: its search log and its smoothed motion (either may be missing) with their
/// [`Traces`]. Cheap to make: it only borrows.
#[derive(Debug, Clone, Copy)]
pub struct Timeline<'a> {
    log: Option<&'a EventLog>,
    motion: Option<&'a Smoothed>,
    traces: &'a Traces,
}

impl Default for Timeline<'_> {
    /// No plan: every moment shows only the arm at the caller's pose.
    fn default() -> Self {
        Self {
            log: None,
            motion: None,
            traces: &NO_TRACES,
        }
    }
}

impl<'a> Timeline<'a> {
    /// `traces` must be those of `log` and `motion` ([`Traces::new`]).
    pub fn new(
        log: Option<&'a EventLog>,
        motion: Option<&'a Smoothed>,
        traces: &'a Traces,
    ) -> Self {
        Self {
            log,
            motion,
            traces,
        }
    }

    /// Iterations of the search (0 without one).
    pub fn iterations(&self) -> usize {
        self.log.map_or(0, |log| log.iterations())
    }

    /// Trajectory duration, seconds (`None` without a trajectory).
    pub fn duration(&self) -> Option<f64> {
        self.motion.map(|m| m.trajectory.duration())
    }

    /// The arm at time `t` of the trajectory.
    pub fn pose_at(&self, t: f64) -> Option<Vec<f64>> {
        self.motion.map(|m| m.trajectory.eval(t).q)
    }

    /// `frames` moments evenly spread over what `play` plays, first and last included (one
    /// frame: the last); none when there is nothing to play.
    pub fn moments(&self, play: Play, frames: usize) -> Vec<Moment> {
        let fraction = |i: usize| {
            if frames > 1 {
                i as f64 / (frames - 1) as f64
            } else {
                1.0
            }
        };
        match play {
            Play::Tree => match self.last_iteration() {
                Some(last) => (0..frames)
                    .map(|i| Moment::Tree((fraction(i) * last as f64).round() as usize))
                    .collect(),
                None => Vec::new(),
            },
            Play::Trajectory => match self.duration() {
                Some(duration) => (0..frames)
                    .map(|i| Moment::Trajectory(fraction(i) * duration))
                    .collect(),
                None => Vec::new(),
            },
        }
    }

    /// What `moment` shows, the arm at `pose` unless the moment places it.
    pub fn show(&self, moment: Moment, pose: &[f64]) -> Shown<'a> {
        let mut shown = Shown {
            q: pose.to_vec(),
            tree: None,
            path: None,
            trail: None,
        };
        match moment {
            Moment::Pose => shown.trail = self.trail(),
            Moment::Tree(k) => {
                if let Some(last) = self.last_iteration() {
                    let iteration = k.min(last);
                    shown.tree = self.tree_after(iteration, true);
                    if iteration == last {
                        shown.path = self.path();
                    }
                }
            }
            Moment::Trajectory(t) => {
                if let Some(q) = self.pose_at(t) {
                    shown.q = q;
                    shown.path = self.path();
                    shown.trail = self.trail();
                }
            }
        }
        shown
    }

    /// `shown` with what the plan ended with behind it, as `armviz snapshot` draws: the whole
    /// tree (unmarked) where the moment shows none, and the path.
    pub fn with_outcome(&self, mut shown: Shown<'a>) -> Shown<'a> {
        if shown.tree.is_none() {
            shown.tree = self
                .last_iteration()
                .and_then(|last| self.tree_after(last, false));
        }
        shown.path = self.path();
        shown
    }

    fn last_iteration(&self) -> Option<usize> {
        self.iterations().checked_sub(1)
    }

    fn tree_after(&self, iteration: usize, mark: bool) -> Option<TreeStep<'a>> {
        self.log.map(|log| TreeStep {
            log,
            geometry: &self.traces.tree,
            iteration,
            mark,
        })
    }

    fn path(&self) -> Option<&'a [Vec<f64>]> {
        self.motion.map(|m| m.waypoints.as_slice())
    }

    fn trail(&self) -> Option<&'a [Vec3]> {
        self.motion.map(|_| self.traces.trail.as_slice())
    }
}
