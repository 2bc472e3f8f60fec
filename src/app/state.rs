//! The document the window edits: the scene, its revision, the pendant's pose, the selection
//! and the last plan. Every edit goes through [`Model::edit`] so the revision, the dirty flag,
//! the collision world and the undo history stay in step.

use std::path::PathBuf;
use std::time::Instant;

use super::history::{History, Step};
use crate::collision::{Ball, CheckReport, CollisionWorld, balls};
use crate::names::fmt_fixed;
use crate::plan::{EventLog, Progress, SearchResult};
use crate::robot::Robot;
use crate::scene::{Goal, Planned, Scene};
use crate::traj::Sample;
use crate::view::{Timeline, Traces};

/// Points of the plotted curves per trajectory.
const CURVE_POINTS: usize = 600;

pub struct Model {
    pub scene: Scene,
    /// The scene's collision world, rebuilt on every edit.
    pub world: CollisionWorld,
    /// Bumped by every edit; a plan records the revision it was made for.
    pub revision: u64,
    saved_revision: u64,
    /// Bumped when the scene is replaced wholesale (open, recover, undo), so editors resync.
    pub generation: u64,
    /// The file the scene came from and is saved to.
    pub path: Option<PathBuf>,
    /// The pendant's pose.
    pub q: Vec<f64>,
    pub selected: Option<usize>,
    pub plan: Option<PlanView>,
    pub history: History,
}

impl Model {
    pub fn new(scene: Scene, path: Option<PathBuf>) -> Self {
        Self {
            world: scene.collision_world(),
            q: scene.start.clone(),
            scene,
            revision: 0,
            saved_revision: 0,
            generation: 0,
            path,
            selected: None,
            plan: None,
            history: History::default(),
        }
    }

    /// Applies an edit to the scene and records it; an edit that changes nothing is no step.
    pub fn edit(&mut self, change: impl FnOnce(&mut Scene)) {
        let before = self.scene.clone();
        change(&mut self.scene);
        if self.scene == before {
            return;
        }
        let selected = self.selected;
        self.history.record(|| Step {
            scene: before,
            selected,
        });
        self.changed();
    }

    fn changed(&mut self) {
        self.revision += 1;
        self.world = self.scene.collision_world();
    }

    /// Takes back the last edit (a drag or a typed value as a whole); false when there is none.
    pub fn undo(&mut self) -> bool {
        let now = self.step();
        match self.history.undo(now) {
            Some(step) => self.restore(step),
            None => false,
        }
    }

    /// Redoes the last undone edit; false when there is none.
    pub fn redo(&mut self) -> bool {
        let now = self.step();
        match self.history.redo(now) {
            Some(step) => self.restore(step),
            None => false,
        }
    }

    fn step(&self) -> Step {
        Step {
            scene: self.scene.clone(),
            selected: self.selected,
        }
    }

    fn restore(&mut self, step: Step) -> bool {
        self.scene = step.scene;
        self.selected = step.selected;
        self.q = clamp_to_limits(&self.scene.robot, std::mem::take(&mut self.q));
        // The robot editor's cells show the robot as it was typed: refill them.
        self.generation += 1;
        self.changed();
        true
    }

    /// Removes the selected obstacle (the Delete key); false when none is selected.
    pub fn remove_selected(&mut self) -> bool {
        let Some(k) = self.selected else {
            return false;
        };
        self.remove_obstacle(k);
        true
    }

    /// Replaces the whole scene (open, recover); the plan, selection and undo history go with
    /// the old one.
    pub fn replace(&mut self, scene: Scene, path: Option<PathBuf>, dirty: bool) {
        *self = Self {
            generation: self.generation + 1,
            revision: self.revision + 1,
            ..Self::new(scene, path)
        };
        self.saved_revision = if dirty { 0 } else { self.revision };
    }

    pub fn is_dirty(&self) -> bool {
        self.revision != self.saved_revision
    }

    pub fn mark_saved(&mut self, path: PathBuf) {
        self.path = Some(path);
        self.saved_revision = self.revision;
    }

    /// The collision state of the pendant's pose.
    pub fn check(&self) -> CheckReport {
        self.world.check(&self.q)
    }

    /// True when the scene changed after the shown plan was requested.
    pub fn plan_outdated(&self) -> bool {
        self.plan
            .as_ref()
            .is_some_and(|p| p.revision != self.revision)
    }

    /// Moves the pendant, clamped into the joint limits.
    pub fn set_q(&mut self, q: Vec<f64>) {
        self.q = clamp_to_limits(&self.scene.robot, q);
    }

    /// Installs an edited robot unless the start or a joint goal falls outside its limits.
    pub fn set_robot(&mut self, robot: Robot) -> Result<(), String> {
        let outside = |what: &str, q: &[f64]| {
            robot
                .links
                .iter()
                .zip(q)
                .enumerate()
                .find_map(|(j, (link, v))| {
                    let [lo, hi] = link.limits;
                    (*v < lo || *v > hi).then(|| {
                        let [v, lo, hi] = [*v, lo, hi].map(|x| fmt_fixed(x.to_degrees(), 1));
                        format!(
                            "{what} joint {} = {v}° is outside the new limits [{lo}°, {hi}°]",
                            j + 1
                        )
                    })
                })
        };
        if let Some(message) = outside("start", &self.scene.start) {
            return Err(message);
        }
        if let Some(Goal::Joints(goal)) = &self.scene.goal
            && let Some(message) = outside("goal", goal)
        {
            return Err(message);
        }
        self.q = clamp_to_limits(&robot, std::mem::take(&mut self.q));
        // A picked IK solution only means something for the robot it was picked on.
        let keeps_pick = self
            .scene
            .goal_near
            .as_ref()
            .is_some_and(|near| robot.within_limits(near));
        self.edit(|scene| {
            scene.robot = robot;
            if !keeps_pick {
                scene.goal_near = None;
            }
        });
        Ok(())
    }

    /// Adds an obstacle in free space in front of the arm and selects it.
    pub fn add_obstacle(&mut self) {
        let ball = free_ball(&self.scene, &self.q);
        self.edit(|scene| scene.obstacles.push(ball));
        self.selected = Some(self.scene.obstacles.len() - 1);
    }

    /// Copies obstacle `k` a little to the side and selects the copy.
    pub fn duplicate_obstacle(&mut self, k: usize) {
        let Some(&ball) = self.scene.obstacles.get(k) else {
            return;
        };
        let mut copy = ball;
        copy.center[1] += 2.0 * ball.radius + 0.02;
        self.edit(|scene| scene.obstacles.push(copy));
        self.selected = Some(self.scene.obstacles.len() - 1);
    }

    /// Removes obstacle `k`, renumbering a target goal behind it; removing the target itself
    /// leaves the scene without a goal.
    pub fn remove_obstacle(&mut self, k: usize) {
        if k >= self.scene.obstacles.len() {
            return;
        }
        self.edit(|scene| {
            scene.obstacles.remove(k);
            scene.goal = match scene.goal.take() {
                Some(Goal::Target(t)) if t == k => None,
                Some(Goal::Target(t)) if t > k => Some(Goal::Target(t - 1)),
                other => other,
            };
        });
        self.selected = match self.selected {
            Some(s) if s == k => None,
            Some(s) if s > k => Some(s - 1),
            other => other,
        };
    }
}

/// Radius of a new obstacle, metres.
const NEW_BALL_RADIUS: f64 = 0.08;
/// How far a new obstacle keeps from the arm and from the other obstacles, metres.
const NEW_BALL_GAP: f64 = 0.05;

/// A ball in front of the arm (along the base's x axis) that touches neither the arm at the
/// start, the pendant's pose or a joint goal, nor another obstacle; the nearest such place to
/// the front, or the front itself when everything near is taken.
fn free_ball(scene: &Scene, pendant: &[f64]) -> Ball {
    let mut poses = vec![scene.start.as_slice(), pendant];
    if let Some(Goal::Joints(q)) = &scene.goal {
        poses.push(q);
    }
    let base = scene.robot.base;
    let ball_at = |[x, y, z]: [f64; 3]| {
        let c = base * nalgebra::Point3::new(x, y, z);
        Ball {
            center: [c.x, c.y, c.z].map(|v| (v * 1e3).round() / 1e3),
            radius: NEW_BALL_RADIUS,
        }
    };
    let free = |ball: &Ball| {
        let apart = scene.obstacles.iter().all(|o| {
            let d = nalgebra::distance(&o.center.into(), &ball.center.into());
            d > o.radius + ball.radius + NEW_BALL_GAP
        });
        let world = CollisionWorld::new(scene.robot.clone(), balls(&[*ball]), &[], 0.0);
        apart
            && poses.iter().all(|q| {
                world
                    .check(q)
                    .min_distance()
                    .is_none_or(|d| d > NEW_BALL_GAP)
            })
    };
    let mut places = Vec::new();
    for forward in [0.55, 0.7, 0.4, 0.85] {
        for up in [0.0, 0.25, -0.25, 0.45] {
            for side in [0.0, 0.25, -0.25, 0.5, -0.5] {
                places.push([forward, side, up]);
            }
        }
    }
    places
        .iter()
        .map(|&p| ball_at(p))
        .find(free)
        .unwrap_or_else(|| ball_at(places[0]))
}

fn clamp_to_limits(robot: &Robot, mut q: Vec<f64>) -> Vec<f64> {
    q.resize(robot.dof(), 0.0);
    for (v, link) in q.iter_mut().zip(&robot.links) {
        *v = v.clamp(link.limits[0], link.limits[1]);
    }
    q
}

/// A finished planning run, with everything the window draws from it computed once (on the
/// worker thread).
pub struct PlanView {
    /// Which request this answers, counted from 1 in the session.
    pub number: u64,
    /// The scene revision the plan was made for, and that scene (exports describe it, not
    /// later edits).
    pub revision: u64,
    pub scene: Scene,
    pub outcome: Result<Planned, String>,
    /// The search of a failed run, still worth replaying (e.g. an exhausted budget).
    pub failed_search: Option<Box<SearchResult>>,
    /// The configuration the plan went to (or, failing, was to go to), for the replay's goal
    /// ghost; `None` when the goal could not be resolved.
    pub goal: Option<Vec<f64>>,
    /// Tool points of the search's nodes and along the trajectory.
    pub traces: Traces,
    /// The trajectory sampled evenly for the plots.
    pub curves: Vec<Sample>,
    /// Wall-clock time of the whole request (search, shortening, smoothing, proof).
    pub elapsed_ms: f64,
    /// Made while an obstacle was dragged.
    pub live: bool,
}

impl PlanView {
    /// Plans `scene` (blocking), the search publishing to `progress`, and derives what the
    /// window needs.
    pub fn compute(
        planned_scene: Scene,
        number: u64,
        revision: u64,
        live: bool,
        progress: &Progress,
    ) -> Self {
        let scene = &planned_scene;
        let began = Instant::now();
        let result = scene.plan_reporting(Some(progress));
        let (outcome, failed_search) = match result {
            Ok(planned) => (Ok(planned), None),
            Err(e) => (Err(e.failure.describe(scene)), e.search),
        };
        let log = match (&outcome, &failed_search) {
            (Ok(p), _) => Some(&p.search.log),
            (Err(_), search) => search.as_ref().map(|s| &s.log),
        };
        let goal = match &outcome {
            Ok(p) => Some(p.goal.clone()),
            Err(_) => scene.goal_configuration().ok(),
        };
        let motion = outcome.as_ref().ok().map(|p| &p.smoothed);
        let traces = Traces::new(&scene.robot, log, motion);
        let curves = match motion {
            Some(m) => {
                let traj = &m.trajectory;
                (0..=CURVE_POINTS)
                    .map(|i| traj.eval(traj.duration() * i as f64 / CURVE_POINTS as f64))
                    .collect()
            }
            None => Vec::new(),
        };
        Self {
            number,
            revision,
            scene: planned_scene,
            outcome,
            failed_search,
            goal,
            traces,
            curves,
            elapsed_ms: began.elapsed().as_secs_f64() * 1e3,
            live,
        }
    }

    /// The search log to replay, if the run got as far as searching.
    pub fn log(&self) -> Option<&EventLog> {
        match &self.outcome {
            Ok(p) => Some(&p.search.log),
            Err(_) => self.failed_search.as_ref().map(|s| &s.log),
        }
    }

    pub fn planned(&self) -> Option<&Planned> {
        self.outcome.as_ref().ok()
    }

    /// The search and the trajectory as the views replay them.
    pub fn timeline(&self) -> Timeline<'_> {
        let motion = self.planned().map(|p| &p.smoothed);
        Timeline::new(self.log(), motion, &self.traces)
    }

    /// Trajectory duration, seconds.
    pub fn duration(&self) -> Option<f64> {
        self.planned().map(|p| p.smoothed.trajectory.duration())
    }
}
