//! The command line (README, "Commands"). Exit status: 0 success, 1 the job could not be done,
//! 2 bad input; every failure prints one line on stderr.

mod bench;
mod bench_plot;
mod check;
mod cspace;
mod cspace_png;
mod film;
mod jsonl;
mod kinematics;
mod line;
mod plan;
mod snapshot;
mod traj;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::scene::{Scene, builtin_scene, one_line};
pub use jsonl::{LineAnswerer, LineCommand};
pub use line::LineAnswer;
pub use traj::traj_answer;

/// A failure with its exit status.
#[derive(Debug)]
pub struct CliError {
    pub code: u8,
    pub message: String,
}

impl CliError {
    /// Exit 2: the input is wrong.
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            code: 2,
            message: message.into(),
        }
    }

    /// Exit 1: the input is fine but the job cannot be done.
    pub fn job(message: impl Into<String>) -> Self {
        Self {
            code: 1,
            message: message.into(),
        }
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "armviz",
    version,
    about = "Robot-arm obstacle avoidance and trajectory planning, visualised",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Scene to open in the window (default: the built-in seed scene).
    scene: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Open the window on a scene.
    Gui { scene: Option<PathBuf> },
    /// Forward kinematics and Jacobian of JSON Lines `{"q":[..]}` from stdin.
    Fk {
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Collision distances of JSON Lines `{"q":[..], "obstacles"?:[..], "clearance"?:c}`.
    Check {
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Inverse kinematics of JSON Lines `{"position":[3], "rotation":[[3]x3], "near"?:[..]}`.
    Ik {
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Time every planner on scenes (default: the shipped ones) over many seeds.
    Bench(bench::BenchArgs),
    /// Render the scene headless to a PNG (the window's picture).
    Snapshot(snapshot::SnapshotArgs),
    /// Sample a trajectory request (joint waypoints or tool poses) as JSON.
    Traj {
        request: PathBuf,
        /// The robot for `poses` requests (default: the seed scene's Puma560).
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Plan a scene: path, shortened waypoints, trajectory and statistics as JSON.
    Plan(plan::PlanArgs),
    /// A 2-joint slice of configuration space, free or colliding per cell: PNG and/or JSON.
    Cspace(cspace::CSpaceArgs),
    /// Plan a scene and film its replay (tree or trajectory) as an animated GIF.
    Film(film::FilmArgs),
}

/// A failed write to stdout, such as a pipe its reader has closed (`armviz plan S | head`):
/// one line and exit 1, as every failure, where `println!` would panic.
fn stdout_error(e: std::io::Error) -> CliError {
    CliError::job(format!("stdout: {e}"))
}

/// Writes `text` and a line break to stdout.
fn print_line(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|()| out.flush())
        .map_err(stdout_error)
}

/// Refuses, before any planning or rendering, an output path (`flag`'s value) that cannot
/// become the `extension` file the command writes: a folder, one in a folder that does not
/// exist, or another extension (an image named `.txt` failed only once it was rendered).
fn check_output(flag: &str, path: &Path, extension: &str) -> Result<(), CliError> {
    let shown = path.display();
    if path.is_dir() {
        return Err(CliError::input(format!("{flag} {shown}: is a folder")));
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    if parent.is_some_and(|p| !p.is_dir()) {
        return Err(CliError::input(format!(
            "{flag} {shown}: no such folder to write it in"
        )));
    }
    if !path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(extension))
    {
        return Err(CliError::input(format!(
            "{flag} {shown}: the file written is {}, so its name must end in .{extension}",
            extension.to_uppercase()
        )));
    }
    Ok(())
}

/// Loads `--scene`, or the built-in seed scene.
fn scene_or_seed(path: Option<&PathBuf>) -> Result<Scene, CliError> {
    match path {
        Some(p) => Scene::load(p).map_err(|e| CliError::input(e.to_string())),
        None => Ok(builtin_scene("seed").expect("the seed scene is built in")),
    }
}

fn dispatch(cli: Cli) -> Result<(), CliError> {
    let lines = |command, scene: Option<PathBuf>| {
        jsonl::process(&LineAnswerer::new(command, &scene_or_seed(scene.as_ref())?))
    };
    match cli.command {
        Some(Command::Fk { scene }) => lines(LineCommand::Fk, scene),
        Some(Command::Ik { scene }) => lines(LineCommand::Ik, scene),
        Some(Command::Check { scene }) => lines(LineCommand::Check, scene),
        Some(Command::Plan(args)) => plan::plan(&args),
        Some(Command::Bench(args)) => bench::bench(&args),
        Some(Command::Snapshot(args)) => snapshot::snapshot(&args),
        Some(Command::Cspace(args)) => cspace::cspace(&args),
        Some(Command::Film(args)) => film::film(&args),
        Some(Command::Traj { request, scene }) => traj::traj(&request, scene.as_ref()),
        Some(Command::Gui { scene }) => gui(scene.or(cli.scene)),
        None => gui(cli.scene),
    }
}

fn gui(path: Option<PathBuf>) -> Result<(), CliError> {
    let scene = scene_or_seed(path.as_ref())?;
    // A built-in scene's name is not a file to save back to.
    let file = path.filter(|p| p.exists());
    crate::app::run(scene, file).map_err(CliError::job)
}

/// clap's usage error in one line: its first paragraph (the reason, which may run over lines
/// such as a list of missing arguments) and its usage line.
fn usage_error_line(rendered: &str) -> String {
    let reason: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|line| !line.is_empty())
        .collect();
    let reason = reason.join(" ");
    let reason = reason.strip_prefix("error: ").unwrap_or(&reason);
    match rendered.lines().find_map(|l| l.strip_prefix("Usage: ")) {
        Some(usage) => format!("{reason} (usage: {usage})"),
        None => reason.to_string(),
    }
}

/// Runs the command line and returns the process exit status.
pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version print in full; a usage error is one line, as every failure.
        Err(err) if !err.use_stderr() => {
            let _ = err.print();
            return ExitCode::SUCCESS;
        }
        Err(err) => {
            eprintln!("armviz: {}", usage_error_line(&err.render().to_string()));
            return ExitCode::from(2);
        }
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // A message may quote input (a path, a key) holding a line break.
            eprintln!("armviz: {}", one_line(&err.message));
            ExitCode::from(err.code)
        }
    }
}
