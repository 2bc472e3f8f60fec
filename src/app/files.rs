//! What the window reads and writes: scene files (written by `scene::scene_toml`) replaced
//! atomically, the trajectory as CSV, and the autosave location.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::scene::{Planned, Scene, scene_toml};

/// Reads a scene file (or a built-in scene's name) into one line of error text on failure.
pub fn open_scene(path: &Path) -> Result<Scene, String> {
    Scene::load(path).map_err(|e| e.to_string())
}

/// Writes `scene` to `path` through a temporary file, so a failed write keeps the old file.
pub fn save_scene(scene: &Scene, path: &Path) -> Result<(), String> {
    write_atomically(path, scene_toml(scene)?.as_bytes())
}

/// `path` as the window names it: absolute, so it says where the file is.
pub fn full(path: &Path) -> String {
    std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("{}: cannot write: {e}", full(path));
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(fail)?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    std::fs::write(&tmp, bytes).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(fail)
}

/// The plan's trajectory sampled every `dt`, its ends exact as in the plan JSON:
/// `t, q1..qn, qd1..qdn, qdd1..qddn`.
pub fn trajectory_csv(planned: &Planned, dt: f64) -> Result<String, String> {
    let trajectory = &planned.smoothed.trajectory;
    let samples = trajectory
        .sample_pinned(dt, &planned.path[0], &planned.goal)
        .map_err(|e| format!("trajectory: {e}"))?;
    let n = trajectory.dof();
    let mut header = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd"] {
        header.extend((1..=n).map(|j| format!("{prefix}{j}")));
    }
    let mut out = header.join(",") + "\n";
    for s in &samples {
        let row: Vec<String> = std::iter::once(s.t)
            .chain(s.q.iter().chain(&s.qd).chain(&s.qdd).copied())
            .map(|v| v.to_string())
            .collect();
        out += &row.join(",");
        out.push('\n');
    }
    Ok(out)
}

/// `$XDG_STATE_HOME/armviz/autosave.toml`, else `~/.local/state/armviz/autosave.toml`.
pub fn default_autosave_path() -> Option<PathBuf> {
    let non_empty = |key| {
        std::env::var_os(key)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    let state = non_empty("XDG_STATE_HOME")
        .or_else(|| non_empty("HOME").map(|h| h.join(".local/state")))?;
    Some(state.join("armviz").join("autosave.toml"))
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// True when an autosave exists and is newer than the opened file (or nothing was opened from
/// disk): a previous session ended without saving.
pub fn autosave_is_newer(autosave: &Path, opened: Option<&Path>) -> bool {
    let Some(saved) = modified(autosave) else {
        return false;
    };
    match opened.and_then(modified) {
        Some(file) => saved > file,
        None => true,
    }
}
