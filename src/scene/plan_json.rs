//! The plan as JSON (README, "Commands"), for the command line and the window alike.

use serde::Serialize;

use super::{Planned, Scene};
use crate::plan::path_length;
use crate::traj::{Sample, TrajError};

#[derive(Serialize)]
struct Stats<'a> {
    planner: String,
    iterations: u64,
    nodes: u64,
    collision_checks: u64,
    edges_proven: u64,
    plan_ms: f64,
    smooth_ms: f64,
    path_length: f64,
    waypoints_length: f64,
    seed: u64,
    /// RRT*: (iteration, best path cost) each time the best improved.
    best_cost_history: &'a [(u64, f64)],
}

#[derive(Serialize)]
struct Smoothing {
    /// Path points inserted where the smoothed curve collided.
    inserted_waypoints: usize,
    rounds: usize,
    /// Smoothing kept colliding: the trajectory stops at every waypoint instead.
    stops_at_waypoints: bool,
    proof_checks: u64,
    /// Time-optimal: how the trajectory was timed; absent for the other methods.
    #[serde(skip_serializing_if = "Option::is_none")]
    retimed: Option<RetimedJson>,
}

#[derive(Serialize)]
struct RetimedJson {
    /// The curve's duration before retiming, s.
    duration_before: f64,
    /// "the curve's": the configurations are the proven curve's, only their times changed;
    /// "its own" (with j_max): a new min-jerk curve on the retimed waypoint times, proven anew.
    proof: &'static str,
    jerk_limited: bool,
}

#[derive(Serialize)]
struct TrajectoryJson {
    method: &'static str,
    durations: Vec<f64>,
    samples: Vec<Sample>,
    proven_free: bool,
    smoothing: Smoothing,
}

#[derive(Serialize)]
struct PlanJson<'a> {
    path: &'a [Vec<f64>],
    waypoints: &'a [Vec<f64>],
    trajectory: TrajectoryJson,
    goal: &'a [f64],
    shortened: &'a [Vec<f64>],
    stats: Stats<'a>,
}

/// The plan JSON (README, "Commands"): what `armviz plan` writes and the window exports. Timings
/// are written only when `timings` is set; otherwise they are 0, so the same scene and seed
/// give byte-identical output. Fails only when the scene's `dt` cannot sample the trajectory.
pub fn plan_json(scene: &Scene, planned: &Planned, timings: bool) -> Result<String, TrajError> {
    let stats = &planned.search.stats;
    let smoothed = &planned.smoothed;
    let samples =
        smoothed
            .trajectory
            .sample_pinned(scene.trajectory.dt, &planned.path[0], &planned.goal)?;
    let json = PlanJson {
        path: &planned.path,
        waypoints: &smoothed.waypoints,
        trajectory: TrajectoryJson {
            method: smoothed.method.name(),
            durations: smoothed.durations.clone(),
            samples,
            proven_free: true,
            smoothing: Smoothing {
                inserted_waypoints: smoothed.inserted,
                rounds: smoothed.rounds,
                stops_at_waypoints: smoothed.stops_at_waypoints,
                proof_checks: smoothed.checks,
                retimed: smoothed.retiming.as_ref().map(|r| RetimedJson {
                    duration_before: r.duration_before,
                    proof: if r.curve.is_some() {
                        "the curve's"
                    } else {
                        "its own"
                    },
                    jerk_limited: scene.trajectory.j_max.is_some(),
                }),
            },
        },
        goal: &planned.goal,
        shortened: &planned.shortened,
        stats: Stats {
            planner: scene.planner.algorithm.name().to_string(),
            iterations: stats.iterations,
            nodes: stats.nodes,
            collision_checks: stats.collision_checks,
            edges_proven: stats.edges,
            // Times vary run to run; they are written only on request so that the same scene
            // and seed give byte-identical output.
            plan_ms: if timings { planned.plan_ms } else { 0.0 },
            smooth_ms: if timings { planned.smooth_ms } else { 0.0 },
            path_length: path_length(&planned.path),
            waypoints_length: path_length(&planned.shortened),
            seed: scene.planner.seed,
            best_cost_history: &planned.search.cost_history,
        },
    };
    Ok(serde_json::to_string_pretty(&json).expect("the plan holds only serialisable values"))
}
