//! `armviz cspace`: a 2-joint slice of configuration space as a PNG and/or JSON (CONTRACT).

use std::path::PathBuf;

use serde_json::json;

use super::CliError;
use super::cspace_png;
use crate::scene::Scene;
use crate::view::{CSpaceSlice, MAX_SLICE_SIZE, Moment, SliceOverlay, Timeline, Traces};

/// The arguments of `armviz cspace`.
#[derive(clap::Args, Debug)]
pub struct CSpaceArgs {
    pub scene: PathBuf,
    /// I,J: the two joints (1-based) spanning the slice.
    #[arg(long)]
    pub joints: String,
    /// Cells per side.
    #[arg(long, default_value_t = 128)]
    pub size: usize,
    /// Plan first and draw the tree, the path and the trajectory over the map.
    #[arg(long)]
    pub plan: bool,
    /// Write the map as a PNG.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the map as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `I,J` as 0-based joints of a `dof`-joint robot.
fn parse_joints(text: &str, dof: usize) -> Result<[usize; 2], CliError> {
    let bad = |why: String| CliError::input(format!("--joints `{text}`: {why}"));
    let parts: Vec<usize> = text
        .split(',')
        .map(|p| p.trim().parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad("expected I,J, two joint numbers such as 2,3".into()))?;
    let [i, j] = parts[..] else {
        return Err(bad("expected I,J, two joint numbers such as 2,3".into()));
    };
    for k in [i, j] {
        if !(1..=dof).contains(&k) {
            return Err(bad(format!(
                "joint {k} is not one of the robot's 1..={dof}"
            )));
        }
    }
    if i == j {
        return Err(bad("I and J must be two different joints".into()));
    }
    Ok([i - 1, j - 1])
}

pub fn cspace(args: &CSpaceArgs) -> Result<(), CliError> {
    let scene = Scene::load(&args.scene).map_err(|e| CliError::input(e.to_string()))?;
    let [i, j] = parse_joints(&args.joints, scene.robot.dof())?;
    if !(1..=MAX_SLICE_SIZE).contains(&args.size) {
        return Err(CliError::input(format!(
            "--size {}: must be 1..={MAX_SLICE_SIZE} cells per side",
            args.size
        )));
    }
    if args.out.is_none() && !args.json {
        return Err(CliError::input(
            "nothing to write: give --out FILE.png and/or --json",
        ));
    }
    if let Some(out) = &args.out {
        super::check_output("--out", out, "png")?;
    }
    let planned = if args.plan {
        Some(super::plan::planned(&scene, &args.scene)?)
    } else {
        None
    };
    let world = scene.collision_world();
    let slice = CSpaceSlice::compute(&world, &scene.start, i, j, args.size);
    if let Some(out) = &args.out {
        let overlay = planned.as_ref().map(|planned| {
            let traces = Traces::new(&scene.robot, Some(&planned.search.log), None);
            let timeline =
                Timeline::new(Some(&planned.search.log), Some(&planned.smoothed), &traces);
            let shown = timeline.with_outcome(timeline.show(Moment::Pose, &scene.start));
            SliceOverlay::new(
                &slice.plane,
                &timeline,
                &shown,
                &scene.start,
                Some(&planned.goal),
            )
        });
        cspace_png::picture(&slice, overlay.as_ref())
            .save(out)
            .map_err(|e| CliError::job(format!("{}: cannot write: {e}", out.display())))?;
        eprintln!(
            "armviz: {} ({size}x{size} cells, {free:.0} % free)",
            out.display(),
            size = args.size,
            free = 100.0 * slice.free_fraction()
        );
    }
    if args.json {
        let rows: Vec<Vec<u8>> = slice
            .free
            .chunks(slice.size)
            .map(|row| row.iter().map(|&f| u8::from(f)).collect())
            .collect();
        let answer = json!({
            "joints": [i + 1, j + 1],
            "lo": slice.plane.lo,
            "hi": slice.plane.hi,
            "size": slice.size,
            "free": rows,
        });
        super::print_line(&answer.to_string())?;
    }
    Ok(())
}
