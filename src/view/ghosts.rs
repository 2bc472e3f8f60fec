//! Ghost arms: configurations other than the one posed, drawn as translucent cylinders over the
//! scene. The goal pose's IK solutions (each coloured free or colliding, named by its branch)
//! and, during a replay, the plan's start and goal (as RViz shows them).

use crate::collision::{CheckReport, CollisionWorld, Scratch};
use crate::render::{CylinderInstance, Rgba, palette};
use crate::robot::ik::{Branch, puma_branch};
use crate::robot::solve_ik;
use crate::scene::Scene;

use super::draw::cylinder_instance;

/// Opacity of a ghost; a highlighted one (the row under the pointer) is more solid.
const GHOST_ALPHA: f32 = 0.28;
const HIGHLIGHT_ALPHA: f32 = 0.65;
/// Opacity of the replay's start and goal ghosts: faint, the replayed arm is what moves.
const REPLAY_ALPHA: f32 = 0.18;

/// A collision-free IK solution's ghost colour: the start's green.
pub const FREE_GHOST: Rgba = with_alpha(palette::START, GHOST_ALPHA);
/// A colliding IK solution's ghost colour.
pub const COLLIDING_GHOST: Rgba = with_alpha(palette::COLLISION, GHOST_ALPHA);
/// The replay's start ghost.
pub const START_GHOST: Rgba = with_alpha(palette::START, REPLAY_ALPHA);
/// The replay's goal ghost.
pub const GOAL_GHOST: Rgba = with_alpha(palette::GOAL, REPLAY_ALPHA);

const fn with_alpha(c: Rgba, alpha: f32) -> Rgba {
    [c[0], c[1], c[2], alpha]
}

/// The moving links' cylinders of each configuration in its colour. The base column is left
/// out: it stands where the posed arm's does, and eight translucent copies would only darken it.
/// A configuration of the wrong length (a plan made for an edited robot) is skipped.
pub fn ghost_cylinders(world: &CollisionWorld, ghosts: &[(&[f64], Rgba)]) -> Vec<CylinderInstance> {
    let robot = world.robot();
    let mut scratch = Scratch::default();
    let mut out = Vec::new();
    for (q, color) in ghosts {
        if q.len() != robot.dof() {
            continue;
        }
        let posed = world.pose_cylinders(q, &mut scratch);
        for (c, slot) in posed.iter().zip(&robot.cylinders) {
            if slot.frame == 0 {
                continue;
            }
            out.push(cylinder_instance(c, *color));
        }
    }
    out
}

/// A plan's ends as the replay and films show them: the start's ghost, and the goal's where
/// known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndGhosts<'g> {
    pub start: &'g [f64],
    pub goal: Option<&'g [f64]>,
}

impl EndGhosts<'_> {
    pub fn cylinders(&self, world: &CollisionWorld) -> Vec<CylinderInstance> {
        let mut poses = vec![(self.start, START_GHOST)];
        poses.extend(self.goal.map(|goal| (goal, GOAL_GHOST)));
        ghost_cylinders(world, &poses)
    }
}

/// One IK solution of the scene's goal pose and its collision state.
#[derive(Debug, Clone)]
pub struct IkSolution {
    pub q: Vec<f64>,
    /// The closed form's branch; `None` for a robot solved numerically.
    pub branch: Option<Branch>,
    /// Under the whole model (balls, floor, column, self), the target left out.
    pub report: CheckReport,
}

impl IkSolution {
    pub fn collides(&self) -> bool {
        self.report.collides()
    }

    /// The branch in words, or "solution n" (1-based) where the robot has no branches.
    pub fn label(&self, index: usize) -> String {
        match self.branch {
            Some(branch) => branch.to_string(),
            None => format!("solution {}", index + 1),
        }
    }

    pub fn ghost_color(&self, highlighted: bool) -> Rgba {
        let base = if self.collides() {
            COLLIDING_GHOST
        } else {
            FREE_GHOST
        };
        if highlighted {
            with_alpha(base, HIGHLIGHT_ALPHA)
        } else {
            base
        }
    }
}

/// Every IK solution of the goal pose ([`Scene::goal_pose`]) within the limits, nearest the
/// start first (so picking one does not reorder them); empty without a goal or when it is
/// out of reach.
pub fn goal_solutions(scene: &Scene, world: &CollisionWorld) -> Vec<IkSolution> {
    let Some(pose) = scene.goal_pose() else {
        return Vec::new();
    };
    solve_ik(&scene.robot, &pose, &scene.start)
        .into_iter()
        .map(|q| IkSolution {
            branch: puma_branch(&scene.robot, &q),
            report: world.check(&q),
            q,
        })
        .collect()
}

/// The ghosts of `solutions`, `highlighted` (an index) more solid.
pub fn solution_ghosts(
    world: &CollisionWorld,
    solutions: &[IkSolution],
    highlighted: Option<usize>,
) -> Vec<CylinderInstance> {
    let ghosts: Vec<(&[f64], Rgba)> = solutions
        .iter()
        .enumerate()
        .map(|(k, s)| (s.q.as_slice(), s.ghost_color(highlighted == Some(k))))
        .collect();
    ghost_cylinders(world, &ghosts)
}
