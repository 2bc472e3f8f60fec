//! `armviz snapshot`: the window's picture rendered headless to a PNG.

use std::path::PathBuf;

use glam::Vec3;

use super::CliError;
use crate::render::scene_view::{
    SceneView, TreeGeometry, TreeStep, build_frame, default_camera, tool_point,
};
use crate::render::{Headless, OrbitCamera};
use crate::scene::{PlanError, Scene};

/// The arguments of `armviz snapshot`.
#[derive(clap::Args, Debug)]
pub struct SnapshotArgs {
    pub scene: PathBuf,
    #[arg(long)]
    pub out: PathBuf,
    /// WIDTHxHEIGHT in pixels (default 960x720).
    #[arg(long)]
    pub size: Option<String>,
    /// Plan first and draw the tree, the path and the trajectory trail.
    #[arg(long)]
    pub plan: bool,
    /// Pose the arm at this trajectory time, seconds (implies --plan).
    #[arg(long)]
    pub time: Option<f64>,
    /// Draw the tree as it stood after this iteration, its sample marked (implies --plan).
    #[arg(long)]
    pub tree_step: Option<usize>,
    /// AZIMUTH_DEG,ELEVATION_DEG,DISTANCE_M of the orbit camera.
    #[arg(long, allow_hyphen_values = true)]
    pub camera: Option<String>,
}

fn parse_size(text: &str) -> Result<(u32, u32), CliError> {
    let bad = || {
        CliError::input(format!(
            "--size `{text}`: expected WIDTHxHEIGHT, e.g. 640x480"
        ))
    };
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    Ok((
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    ))
}

fn parse_camera(text: &str) -> Result<OrbitCamera, CliError> {
    let bad = || {
        CliError::input(format!(
            "--camera `{text}`: expected AZIMUTH_DEG,ELEVATION_DEG,DISTANCE_M"
        ))
    };
    let parts: Vec<f32> = text
        .split(',')
        .map(|p| p.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let [az, el, dist] = parts[..] else {
        return Err(bad());
    };
    if !(az.is_finite() && el.is_finite() && dist.is_finite() && dist > 0.0) {
        return Err(bad());
    }
    Ok(OrbitCamera {
        azimuth: az.to_radians(),
        elevation: el.to_radians(),
        distance: dist,
        ..default_camera()
    })
}

pub fn snapshot(args: &SnapshotArgs) -> Result<(), CliError> {
    let scene = Scene::load(&args.scene).map_err(|e| CliError::input(e.to_string()))?;
    let (width, height) = parse_size(args.size.as_deref().unwrap_or("960x720"))?;
    let camera = match &args.camera {
        Some(text) => parse_camera(text)?,
        None => default_camera(),
    };
    if let Some(t) = args.time
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(CliError::input(format!(
            "--time {t}: must be a finite time >= 0 s"
        )));
    }
    let wants_plan = args.plan || args.time.is_some() || args.tree_step.is_some();
    let world = scene.collision_world();
    let mut q = scene.start.clone();
    let planned = if wants_plan {
        let planned = scene
            .plan()
            .map_err(|PlanError { failure: f, .. }| CliError {
                code: f.exit_code(),
                message: format!("{}: {}", args.scene.display(), f.describe(&scene)),
            })?;
        if let Some(t) = args.time {
            q = planned.smoothed.trajectory.eval(t).q;
        }
        Some(planned)
    } else {
        None
    };
    let geometry = planned
        .as_ref()
        .map(|p| TreeGeometry::new(&scene.robot, &p.search.log));
    let trail: Option<Vec<Vec3>> = planned.as_ref().map(|p| {
        let traj = &p.smoothed.trajectory;
        let steps = 200;
        (0..=steps)
            .map(|i| {
                tool_point(
                    &scene.robot,
                    &traj.eval(traj.duration() * i as f64 / steps as f64).q,
                )
            })
            .collect()
    });
    let tree = match (&planned, &geometry) {
        (Some(p), Some(g)) => {
            let last = p.search.log.iterations().saturating_sub(1);
            if let Some(step) = args.tree_step
                && step > last
            {
                return Err(CliError::input(format!(
                    "--tree-step {step}: the search has iterations 0..={last}"
                )));
            }
            Some(TreeStep {
                log: &p.search.log,
                geometry: g,
                iteration: args.tree_step.unwrap_or(last),
                mark: args.tree_step.is_some(),
            })
        }
        _ => None,
    };
    let frame = build_frame(&SceneView {
        scene: &scene,
        world: &world,
        q: &q,
        camera,
        tree,
        path: planned.as_ref().map(|p| p.smoothed.waypoints.as_slice()),
        trail: if args.tree_step.is_some() {
            None
        } else {
            trail.as_deref()
        },
        selected_obstacle: None,
    });
    let mut headless = Headless::new().map_err(|e| CliError::job(format!("snapshot: {e}")))?;
    let image = headless
        .render_png(&frame, width, height)
        .map_err(|e| CliError::input(format!("snapshot: {e}")))?;
    image
        .save(&args.out)
        .map_err(|e| CliError::job(format!("{}: cannot write: {e}", args.out.display())))?;
    eprintln!(
        "armviz: {} ({}x{}) on {}",
        args.out.display(),
        width,
        height,
        headless.adapter_summary()
    );
    Ok(())
}
