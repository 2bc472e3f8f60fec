//! `armviz film`: the replay of a plan (the tree's growth or the trajectory) rendered headless
//! frame by frame into an animated GIF.

use std::path::PathBuf;

use super::CliError;
use super::snapshot::parse_size;
use crate::render::{Headless, RenderError};
use crate::scene::Scene;
use crate::view::{EndGhosts, Film, FilmError, Play, Timeline, Traces};

/// Most frames a film may have: at the default size a frame takes a few tenths of a second
/// to render and quantise in software.
const MAX_FRAMES: usize = 1000;
/// Fastest frame rate: GIF delays are whole hundredths of a second, and viewers slow down
/// anything faster than about 50 fps.
const MAX_FPS: f64 = 50.0;

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum What {
    Tree,
    Trajectory,
}

/// The arguments of `armviz film`.
#[derive(clap::Args, Debug)]
pub struct FilmArgs {
    pub scene: PathBuf,
    #[arg(long)]
    pub out: PathBuf,
    /// What to play: the search tree's growth or the trajectory.
    #[arg(long, value_enum, default_value_t = What::Trajectory)]
    pub what: What,
    #[arg(long, default_value_t = 48)]
    pub frames: usize,
    /// WIDTHxHEIGHT in pixels (default 480x360).
    #[arg(long)]
    pub size: Option<String>,
    /// Frames per second.
    #[arg(long, default_value_t = 12.0)]
    pub fps: f64,
}

pub fn film(args: &FilmArgs) -> Result<(), CliError> {
    let scene = Scene::load(&args.scene).map_err(|e| CliError::input(e.to_string()))?;
    super::check_output("--out", &args.out, "gif")?;
    let (width, height) = parse_size(args.size.as_deref().unwrap_or("480x360"))?;
    if !(1..=MAX_FRAMES).contains(&args.frames) {
        return Err(CliError::input(format!(
            "--frames {}: must be 1..={MAX_FRAMES}",
            args.frames
        )));
    }
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= MAX_FPS) {
        return Err(CliError::input(format!(
            "--fps {}: must be above 0 and at most {MAX_FPS}",
            args.fps
        )));
    }
    let planned = super::plan::planned(&scene, &args.scene)?;
    let log = Some(&planned.search.log);
    let motion = Some(&planned.smoothed);
    let traces = Traces::new(&scene.robot, log, motion);
    let timeline = Timeline::new(log, motion, &traces);
    let film = Film {
        play: match args.what {
            What::Tree => Play::Tree,
            What::Trajectory => Play::Trajectory,
        },
        frames: args.frames,
        width,
        height,
        fps: args.fps,
    };
    let ghosts = EndGhosts {
        start: &scene.start,
        goal: Some(&planned.goal),
    };
    let mut headless = Headless::new().map_err(|e| CliError::job(format!("film: {e}")))?;
    let gif = film
        .gif(&mut headless, &scene, &timeline, Some(ghosts), |_, _| {})
        .map_err(|e| match e {
            FilmError::Render(size @ RenderError::InvalidSize { .. }) => {
                CliError::input(format!("film: {size}"))
            }
            other => CliError::job(format!("{}: {other}", args.scene.display())),
        })?;
    std::fs::write(&args.out, gif)
        .map_err(|e| CliError::job(format!("{}: cannot write: {e}", args.out.display())))?;
    eprintln!(
        "armviz: {} ({} frames, {width}x{height}, {} fps) on {}",
        args.out.display(),
        args.frames,
        args.fps,
        headless.adapter_summary()
    );
    Ok(())
}
