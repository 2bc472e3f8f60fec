//! `armviz snapshot`: the window's picture rendered headless to a PNG.

use std::path::PathBuf;

use super::CliError;
use crate::render::{Headless, OrbitCamera, RenderError};
use crate::scene::Scene;
use crate::view::{Moment, Timeline, Traces, build_frame, default_camera};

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

/// `WIDTHxHEIGHT` (the renderer rejects a zero or oversized side itself).
pub(super) fn parse_size(text: &str) -> Result<(u32, u32), CliError> {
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
    super::check_output("--out", &args.out, "png")?;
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
    let planned = if wants_plan {
        Some(super::plan::planned(&scene, &args.scene)?)
    } else {
        None
    };
    let log = planned.as_ref().map(|p| &p.search.log);
    let motion = planned.as_ref().map(|p| &p.smoothed);
    let traces = Traces::new(&scene.robot, log, motion);
    let timeline = Timeline::new(log, motion, &traces);
    if let Some(step) = args.tree_step {
        let last = timeline.iterations().saturating_sub(1);
        if step > last {
            return Err(CliError::input(format!(
                "--tree-step {step}: the search has iterations 0..={last}"
            )));
        }
    }
    let pose = args
        .time
        .and_then(|t| timeline.pose_at(t))
        .unwrap_or_else(|| scene.start.clone());
    let moment = args.tree_step.map_or(Moment::Pose, Moment::Tree);
    let shown = timeline.with_outcome(timeline.show(moment, &pose));
    let world = scene.collision_world();
    let frame = build_frame(&shown.in_scene(&scene, &world, camera));
    let mut headless = Headless::new().map_err(|e| CliError::job(format!("snapshot: {e}")))?;
    let image = headless
        .render_png(&frame, width, height)
        .map_err(|e| match e {
            // A size past the device's is bad input; a GPU that fails at a size it allows is not.
            RenderError::InvalidSize { .. } => CliError::input(format!("snapshot: {e}")),
            _ => CliError::job(format!("snapshot: {e}")),
        })?;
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
