//! `armviz bench`: every planner on every scene over many seeds, one query at a time unless
//! `--threads` spreads them over cores (concurrent queries share caches and memory bandwidth,
//! so their times are not those of a query alone).

use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;

use super::CliError;
use super::bench_plot;
use crate::collision::WorldOptions;
use crate::plan::Algorithm;
use crate::scene::bench::{PlannerRuns, QueryOutcome, percentile, run_query};
use crate::scene::{BUILTIN_SCENES, Scene, builtin_scene};

/// One row of the table: a scene and a planner over `queries` seeds.
#[derive(Serialize)]
struct Row {
    scene: String,
    planner: &'static str,
    queries: usize,
    success_rate: f64,
    median_ms: f64,
    p90_ms: f64,
    median_nodes: f64,
    median_checks: f64,
    median_path_length: f64,
    median_shortened_length: f64,
    checks_per_second: f64,
    /// Search time per collision check (configuration checks, edges' included), ns.
    ns_per_check: f64,
    /// Search time per proven edge, µs.
    us_per_edge: f64,
}

impl Row {
    fn of(runs: &PlannerRuns) -> Self {
        let results = &runs.queries;
        let column = |f: &dyn Fn(&QueryOutcome) -> f64, only_solved: bool| -> Vec<f64> {
            results
                .iter()
                .filter(|q| q.solved || !only_solved)
                .map(f)
                .collect()
        };
        let total_ms: f64 = results.iter().map(|q| q.ms).sum();
        let total_checks: u64 = results.iter().map(|q| q.checks).sum();
        let total_edges: u64 = results.iter().map(|q| q.edges).sum();
        Row {
            scene: runs.scene.clone(),
            planner: runs.planner.name(),
            queries: results.len(),
            success_rate: runs.success_rate(),
            median_ms: percentile(&mut column(&|q| q.ms, false), 0.5),
            p90_ms: percentile(&mut column(&|q| q.ms, false), 0.9),
            median_nodes: percentile(&mut column(&|q| q.nodes as f64, false), 0.5),
            median_checks: percentile(&mut column(&|q| q.checks as f64, false), 0.5),
            median_path_length: percentile(&mut column(&|q| q.path_length, true), 0.5),
            median_shortened_length: percentile(&mut column(&|q| q.shortened_length, true), 0.5),
            checks_per_second: total_checks as f64 / (total_ms / 1e3),
            ns_per_check: total_ms * 1e6 / total_checks.max(1) as f64,
            us_per_edge: total_ms * 1e3 / total_edges.max(1) as f64,
        }
    }
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    scenes: Vec<PathBuf>,
    /// Comma-separated planners (default: all three).
    #[arg(long)]
    planners: Option<String>,
    /// Queries (seeds 1..=N) per scene and planner.
    #[arg(long, default_value_t = 20)]
    queries: usize,
    /// Queries run at once, each on its own thread (no more threads than queries).
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Plan with the seed's balls-only model (no floor, no self-collision), whatever the
    /// scenes say: the model OMPL's harness knows.
    #[arg(long)]
    balls_only: bool,
    /// JSON Lines instead of a table.
    #[arg(long)]
    json: bool,
    /// Also draw box plots (search time, path length) per scene and planner to this PNG.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
}

pub fn bench(args: &BenchArgs) -> Result<(), CliError> {
    let (scenes, queries) = (&args.scenes, args.queries);
    let mut loaded: Vec<Scene> = if scenes.is_empty() {
        BUILTIN_SCENES
            .iter()
            .map(|(name, _)| builtin_scene(name).expect("built in"))
            .collect()
    } else {
        scenes
            .iter()
            .map(|p| Scene::load(p).map_err(|e| CliError::input(e.to_string())))
            .collect::<Result<_, _>>()?
    };
    if args.balls_only {
        for scene in &mut loaded {
            scene.world = WorldOptions::BALLS_ONLY;
        }
    }
    let algorithms: Vec<Algorithm> = match &args.planners {
        None => Algorithm::ALL.to_vec(),
        Some(list) => list
            .split(',')
            .map(|p| {
                p.trim()
                    .parse()
                    .map_err(|e| CliError::input(format!("--planners: {e}")))
            })
            .collect::<Result<_, _>>()?,
    };
    if let Some(path) = &args.plot {
        super::check_output("--plot", path, "png")?;
    }
    if queries == 0 {
        return Err(CliError::input("--queries must be at least 1"));
    }
    if args.threads == 0 {
        return Err(CliError::input("--threads must be at least 1"));
    }
    // A thread beyond the queries would only be started and stopped.
    let threads = args.threads.min(queries);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::job(format!("cannot start {threads} threads: {e}")))?;
    let mut runs = Vec::new();
    for scene in &loaded {
        let goal = scene
            .goal_configuration()
            .map_err(|f| CliError::job(format!("{}: {}", scene.name, f.describe(scene))))?;
        let world = scene.collision_world();
        for &algorithm in &algorithms {
            let queries = pool.install(|| {
                (1..=queries as u64)
                    .into_par_iter()
                    .map(|seed| run_query(scene, &world, &goal, algorithm, seed))
                    .collect()
            });
            runs.push(PlannerRuns {
                scene: scene.name.clone(),
                planner: algorithm,
                queries,
            });
        }
    }
    let rows: Vec<Row> = runs.iter().map(Row::of).collect();
    print_rows(&rows, args.json)?;
    // After the figures are out: a plot that cannot be written loses none of them.
    if let Some(path) = &args.plot {
        bench_plot::write(path, &runs)?;
    }
    Ok(())
}

/// The table, or JSON Lines.
fn print_rows(rows: &[Row], json: bool) -> Result<(), CliError> {
    if json {
        for row in rows {
            super::print_line(
                &serde_json::to_string(row).map_err(|e| CliError::job(e.to_string()))?,
            )?;
        }
        return Ok(());
    }
    super::print_line(&format!(
        "{:<10} {:<12} {:>7} {:>10} {:>10} {:>8} {:>9} {:>8} {:>8} {:>10} {:>8}",
        "scene",
        "planner",
        "success",
        "median ms",
        "p90 ms",
        "nodes",
        "checks",
        "path",
        "short",
        "ns/check",
        "µs/edge"
    ))?;
    for r in rows {
        super::print_line(&format!(
            "{:<10} {:<12} {:>6.0}% {:>10.3} {:>10.3} {:>8.0} {:>9.0} {:>8.3} {:>8.3} {:>10.0} {:>8.2}",
            r.scene,
            r.planner,
            r.success_rate * 100.0,
            r.median_ms,
            r.p90_ms,
            r.median_nodes,
            r.median_checks,
            r.median_path_length,
            r.median_shortened_length,
            r.ns_per_check,
            r.us_per_edge
        ))?;
    }
    Ok(())
}
