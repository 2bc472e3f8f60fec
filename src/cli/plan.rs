//! `armviz plan`: the plan JSON (README, "Commands").

use std::path::{Path, PathBuf};

use super::CliError;
use crate::plan::Algorithm;
use crate::scene::{PlanError, Planned, Scene, plan_json};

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

/// Plans `scene` (read from `path`); a failure names the file and exits as the contract says.
pub fn planned(scene: &Scene, path: &Path) -> Result<Planned, CliError> {
    scene.plan().map_err(|PlanError { failure, .. }| CliError {
        code: failure.exit_code(),
        // The description may quote the scene's own text (its name): one line.
        message: crate::scene::one_line(&format!(
            "{}: {}",
            path.display(),
            failure.describe(scene)
        ))
        .into_owned(),
    })
}

pub fn plan(args: &PlanArgs) -> Result<(), CliError> {
    let scene = load_with_overrides(args)?;
    let planned = planned(&scene, &args.scene)?;
    let text = plan_json(&scene, &planned, args.timings)
        .map_err(|e| CliError::input(format!("{}: trajectory: {e}", args.scene.display())))?;
    match &args.out {
        Some(path) => std::fs::write(path, text + "\n")
            .map_err(|e| CliError::job(format!("{}: cannot write: {e}", path.display()))),
        None => super::print_line(&text),
    }
}
