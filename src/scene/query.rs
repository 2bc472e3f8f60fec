//! A scene as a planning query: goal resolution, search, shortening.

use std::time::Instant;

use super::{Goal, Scene};
use crate::collision::CollisionWorld;
use crate::plan::{
    Failure, GoalError, GoalSpec, PlannerConfig, Progress, Prover, SHORTCUT_ROUNDS, Sampler,
    SearchResult, resolve_goal, search_reporting, shorten,
};
use crate::robot::{Pose, touch_pose};
use crate::traj::{Smoothed, SmoothingOptions, TrajError, smooth_proven};

/// Rounds of waypoint insertion before smoothing falls back to stopping at each waypoint.
pub const SMOOTHING_ROUNDS: usize = 16;

/// Why a scene could not be planned.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanFailure {
    NoGoal,
    /// The goal configuration is the start: there is no motion to plan or smooth.
    GoalIsStart,
    Goal(String),
    Search(Failure),
    Trajectory(TrajError),
}

/// Why planning stopped, with the search when one ran (the app replays failed searches too).
#[derive(Debug, Clone)]
pub struct PlanError {
    pub failure: PlanFailure,
    pub search: Option<Box<SearchResult>>,
}

impl PlanError {
    fn without_search(failure: PlanFailure) -> Self {
        Self {
            failure,
            search: None,
        }
    }
}

/// A finished search and, when it succeeded, the shortened waypoints.
#[derive(Debug, Clone)]
pub struct Planned {
    pub goal: Vec<f64>,
    pub search: SearchResult,
    /// Start to goal exactly; every edge proven free.
    pub path: Vec<Vec<f64>>,
    /// The shortened path, before smoothing inserted any point.
    pub shortened: Vec<Vec<f64>>,
    /// The proven trajectory and the waypoints it passes through.
    pub smoothed: Smoothed,
    pub plan_ms: f64,
    pub smooth_ms: f64,
}

impl Scene {
    /// The tool pose the goal asks for: the target's touch pose, the goal pose, or where a
    /// joint goal puts the tool; `None` without a goal.
    pub fn goal_pose(&self) -> Option<Pose> {
        Some(match self.goal.as_ref()? {
            Goal::Joints(q) => self.robot.tool_pose(q),
            Goal::Target(k) => touch_pose(self.obstacles[*k].center),
            Goal::Pose(p) => *p,
        })
    }

    /// What the IK solutions of a target or pose goal are sorted by: [`Scene::goal_near`],
    /// else the start.
    pub fn goal_reference(&self) -> &[f64] {
        self.goal_near.as_deref().unwrap_or(&self.start)
    }

    /// The goal configuration the planner should reach: a joint goal itself, else the free IK
    /// solution nearest [`Self::goal_reference`].
    pub fn goal_configuration(&self) -> Result<Vec<f64>, PlanFailure> {
        let world = self.collision_world();
        let spec = match &self.goal {
            None => return Err(PlanFailure::NoGoal),
            Some(Goal::Joints(q)) => GoalSpec::Joints(q.clone()),
            Some(_) => GoalSpec::Pose(self.goal_pose().expect("a goal")),
        };
        resolve_goal(&world, self.goal_reference(), &spec).map_err(|e| {
            let what = match &self.goal {
                Some(Goal::Target(k)) => {
                    let c = self.obstacles[*k].center;
                    format!(
                        "target obstacle {k} at ({:.3}, {:.3}, {:.3})",
                        c[0], c[1], c[2]
                    )
                }
                _ => "goal pose".to_string(),
            };
            PlanFailure::Goal(match e {
                GoalError::Unreachable => {
                    format!("{what} is unreachable: no IK solution within the joint limits")
                }
                GoalError::AllSolutionsCollide { solutions, failure } => format!(
                    "{what}: all {solutions} IK solutions collide; nearest the {}: {}",
                    if self.goal_near.is_some() {
                        "chosen solution"
                    } else {
                        "start"
                    },
                    failure.describe(Some(&world))
                ),
            })
        })
    }

    /// Resolves the goal, searches with the scene's planner, shortens the path and smooths it.
    pub fn plan(&self) -> Result<Planned, PlanError> {
        self.plan_reporting(None)
    }

    /// [`Self::plan`], the search publishing its counters to `progress` as it goes.
    pub fn plan_reporting(&self, progress: Option<&Progress>) -> Result<Planned, PlanError> {
        let began = Instant::now();
        let goal = self
            .goal_configuration()
            .map_err(PlanError::without_search)?;
        if goal == self.start {
            return Err(PlanError::without_search(PlanFailure::GoalIsStart));
        }
        let world = self.collision_world();
        let Searched {
            result, shortened, ..
        } = self.search_reporting(&world, &goal, &self.planner, progress);
        let path = match &result.path {
            Ok(p) => p.clone(),
            Err(f) => {
                return Err(PlanError {
                    failure: PlanFailure::Search(f.clone()),
                    search: Some(Box::new(result)),
                });
            }
        };
        let shortened = shortened.expect("a found path is shortened");
        let plan_ms = began.elapsed().as_secs_f64() * 1e3;
        let began = Instant::now();
        let smoothed = smooth_proven(&world, &shortened, &self.smoothing_options())
            .map_err(|e| PlanError::without_search(PlanFailure::Trajectory(e)))?;
        Ok(Planned {
            goal,
            search: result,
            path,
            shortened,
            smoothed,
            plan_ms,
            smooth_ms: began.elapsed().as_secs_f64() * 1e3,
        })
    }

    /// Searches from the start to `goal` with `config` (the scene's planner, or a variant of
    /// it) and shortens a found path; the search alone is timed.
    pub fn search_to(
        &self,
        world: &CollisionWorld,
        goal: &[f64],
        config: &PlannerConfig,
    ) -> Searched {
        self.search_reporting(world, goal, config, None)
    }

    fn search_reporting(
        &self,
        world: &CollisionWorld,
        goal: &[f64],
        config: &PlannerConfig,
        progress: Option<&Progress>,
    ) -> Searched {
        let began = Instant::now();
        let result = search_reporting(world, &self.start, goal, config, progress);
        let search_ms = began.elapsed().as_secs_f64() * 1e3;
        let shortened = result.path.as_ref().ok().map(|path| {
            let mut prover = Prover::new(world);
            let mut sampler = Sampler::new(config.seed ^ 0x5eed, self.robot.limits());
            shorten(&mut prover, path, &mut sampler, SHORTCUT_ROUNDS)
        });
        Searched {
            result,
            search_ms,
            shortened,
        }
    }
}

/// A search and, when it found a path, the path shortened.
#[derive(Debug, Clone)]
pub struct Searched {
    pub result: SearchResult,
    /// The search alone, without shortening.
    pub search_ms: f64,
    /// The found path shortened, every edge proven.
    pub shortened: Option<Vec<Vec<f64>>>,
}

impl Scene {
    /// The `[trajectory]` section as smoothing options (the same limits on every joint).
    pub fn smoothing_options(&self) -> SmoothingOptions {
        let dof = self.robot.dof();
        SmoothingOptions {
            method: self.trajectory.method,
            v_max: self.trajectory.v_max.per_joint(dof),
            a_max: self.trajectory.a_max.per_joint(dof),
            j_max: self.trajectory.j_max.as_ref().map(|j| j.per_joint(dof)),
            max_rounds: SMOOTHING_ROUNDS,
        }
    }
}

impl PlanFailure {
    pub fn describe(&self, scene: &Scene) -> String {
        match self {
            PlanFailure::NoGoal => format!("scene `{}` has no [goal]", scene.name),
            PlanFailure::GoalIsStart => {
                "goal: the goal configuration is the start: nothing to plan".to_string()
            }
            PlanFailure::Goal(text) => text.clone(),
            PlanFailure::Search(f) => f.describe(Some(&scene.collision_world())),
            PlanFailure::Trajectory(e) => format!("trajectory: {e}"),
        }
    }

    /// Exit status: a missing goal, or one that is the start, is bad input; the rest are jobs
    /// that cannot be done.
    pub fn exit_code(&self) -> u8 {
        match self {
            PlanFailure::NoGoal | PlanFailure::GoalIsStart => 2,
            _ => 1,
        }
    }
}
