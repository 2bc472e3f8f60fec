//! `armviz plan`: the plan JSON of CONTRACT.md.

use std::path::PathBuf;

use serde::Serialize;

use super::CliError;
use crate::plan::{Algorithm, path_length};
use crate::scene::{PlanError, Planned, Scene};
use crate::traj::Sample;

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

/// The arguments of `armviz plan`.
#[derive(clap::Args, Debug)]
pub struct PlanArgs {
    pub scene: PathBuf,
    /// rrt (the seed's), rrt-connect or rrt-star; default: the scene's.
    #[arg(long)]
    pub planner: Option<String>,
    #[arg(long)]
    pub seed: Option<u64>,
    /// Write the plan here instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Fill in plan_ms and smooth_ms (otherwise 0, so output is reproducible byte for byte).
    #[arg(long)]
    pub timings: bool,
}

pub fn load_with_overrides(args: &PlanArgs) -> Result<Scene, CliError> {
    let mut scene = Scene::load(&args.scene).map_err(|e| CliError::input(e.to_string()))?;
    if let Some(p) = &args.planner {
        scene.planner.algorithm = p
            .parse::<Algorithm>()
            .map_err(|e| CliError::input(format!("--planner: {e}")))?;
    }
    if let Some(seed) = args.seed {
        scene.planner.seed = seed;
    }
    Ok(scene)
}

fn to_json(scene: &Scene, planned: &Planned, timings: bool) -> Result<String, CliError> {
    let stats = &planned.search.stats;
    let smoothed = &planned.smoothed;
    let samples = smoothed
        .trajectory
        .sample_pinned(scene.trajectory.dt, &scene.start, &planned.goal)
        .map_err(|e| CliError::input(format!("{}: trajectory.dt: {e}", scene.name)))?;
    let json = PlanJson {
        path: &planned.path,
        waypoints: &smoothed.waypoints,
        trajectory: TrajectoryJson {
            method: scene.trajectory.method.name(),
            durations: smoothed.trajectory.durations().to_vec(),
            samples,
            proven_free: true,
            smoothing: Smoothing {
                inserted_waypoints: smoothed.inserted,
                rounds: smoothed.rounds,
                stops_at_waypoints: smoothed.stops_at_waypoints,
                proof_checks: smoothed.checks,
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
    serde_json::to_string_pretty(&json)
        .map_err(|e| CliError::job(format!("cannot encode the plan: {e}")))
}

pub fn plan(args: &PlanArgs) -> Result<(), CliError> {
    let scene = load_with_overrides(args)?;
    let planned = scene.plan().map_err(|PlanError { failure, .. }| CliError {
        code: failure.exit_code(),
        // The description may quote the scene's own text (its name): one line.
        message: crate::scene::one_line(&format!(
            "{}: {}",
            args.scene.display(),
            failure.describe(&scene)
        ))
        .into_owned(),
    })?;
    let text = to_json(&scene, &planned, args.timings)?;
    match &args.out {
        Some(path) => std::fs::write(path, text + "\n")
            .map_err(|e| CliError::job(format!("{}: cannot write: {e}", path.display()))),
        None => {
            println!("{text}");
            Ok(())
        }
    }
}
