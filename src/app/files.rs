//! What the window reads and writes: scene TOML in the CONTRACT.md format (robot inline so the
//! file stands alone), the trajectory as CSV, the plan as JSON, and the autosave location.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use toml::{Table, Value};

use crate::robot::{Convention, Robot};
use crate::scene::{Goal, Planned, Scene};

fn floats<const N: usize>(v: [f64; N]) -> Value {
    Value::Array(v.iter().map(|&x| Value::Float(x)).collect())
}

fn float_list(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| Value::Float(x)).collect())
}

fn table<const N: usize>(entries: [(&str, Value); N]) -> Value {
    Value::Table(
        entries
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
    )
}

/// Degrees that convert back to exactly `rad`, so a saved `_deg` key reloads bit for bit.
fn exact_degrees(rad: f64) -> f64 {
    let d = rad.to_degrees();
    [d, d.next_up(), d.next_down()]
        .into_iter()
        .find(|c| c.to_radians() == rad)
        .unwrap_or(d)
}

/// The robot's keys as CONTRACT.md's robot file spells them.
pub fn robot_table(robot: &Robot) -> Table {
    let (roll, pitch, yaw) = robot.base.rotation.euler_angles();
    let t = robot.base.translation.vector;
    let convention = match robot.convention {
        Convention::Modified => "modified",
        Convention::Standard => "standard",
    };
    let links = robot
        .links
        .iter()
        .map(|l| {
            table([
                ("alpha", Value::Float(l.alpha)),
                ("a", Value::Float(l.a)),
                ("d", Value::Float(l.d)),
                ("offset", Value::Float(l.offset)),
                ("limits", floats(l.limits)),
            ])
        })
        .collect();
    let cylinders = robot
        .cylinders
        .iter()
        .map(|c| {
            table([
                ("frame", Value::Integer(c.frame as i64)),
                (
                    "axis",
                    Value::String(["x", "y", "z"][c.axis.index()].to_string()),
                ),
                ("from", Value::Float(c.from)),
                ("to", Value::Float(c.to)),
                ("radius", Value::Float(c.radius)),
            ])
        })
        .collect();
    let mut out = Table::new();
    out.insert("name".into(), Value::String(robot.name.clone()));
    out.insert("convention".into(), Value::String(convention.into()));
    out.insert(
        "base".into(),
        table([
            ("translation", floats([t.x, t.y, t.z])),
            ("rpy", floats([roll, pitch, yaw])),
        ]),
    );
    out.insert("links".into(), Value::Array(links));
    out.insert("cylinders".into(), Value::Array(cylinders));
    out
}

/// The scene as TOML that `Scene::parse` (and so `armviz plan`) reads back. Sections are
/// written one by one to keep CONTRACT.md's order (a TOML table would sort them).
pub fn scene_toml(scene: &Scene) -> Result<String, String> {
    let obstacles = scene
        .obstacles
        .iter()
        .map(|b| {
            table([
                ("center", floats(b.center)),
                ("radius", Value::Float(b.radius)),
            ])
        })
        .collect::<Vec<_>>();
    let goal = match &scene.goal {
        Some(Goal::Joints(q)) => Some(table([("q", float_list(q))])),
        Some(Goal::Target(k)) => Some(table([("target", Value::Integer(*k as i64))])),
        Some(Goal::Pose(p)) => {
            let t = p.translation.vector;
            let m = p.rotation.matrix();
            let rows = (0..3)
                .map(|r| floats([m[(r, 0)], m[(r, 1)], m[(r, 2)]]))
                .collect();
            let pose = table([
                ("position", floats([t.x, t.y, t.z])),
                ("rotation", Value::Array(rows)),
            ]);
            Some(table([("pose", pose)]))
        }
        None => None,
    };
    let p = &scene.planner;
    let mut planner = Table::new();
    planner.insert("algorithm".into(), Value::String(p.algorithm.name().into()));
    planner.insert("step_deg".into(), Value::Float(exact_degrees(p.step)));
    planner.insert("kp".into(), Value::Float(p.kp));
    planner.insert(
        "max_iterations".into(),
        Value::Integer(p.max_iterations as i64),
    );
    planner.insert("seed".into(), Value::Integer(p.seed as i64));
    planner.insert("range_deg".into(), Value::Float(exact_degrees(p.range)));
    if let Some(bias) = p.goal_bias {
        planner.insert("goal_bias".into(), Value::Float(bias));
    }
    if let Some(ms) = p.time_budget_ms {
        planner.insert("time_budget_ms".into(), Value::Float(ms));
    }
    let t = &scene.trajectory;
    let trajectory = table([
        ("method", Value::String(t.method.name().into())),
        ("dt", Value::Float(t.dt)),
        ("v_max", Value::Float(t.v_max)),
        ("a_max", Value::Float(t.a_max)),
    ]);
    let sections = [
        ("name", Some(Value::String(scene.name.clone()))),
        ("clearance", Some(Value::Float(scene.clearance))),
        ("robot", Some(Value::Table(robot_table(&scene.robot)))),
        // An empty `obstacles = []` would land in the table before it: leave the key out.
        (
            "obstacles",
            (!obstacles.is_empty()).then_some(Value::Array(obstacles)),
        ),
        ("start", Some(table([("q", float_list(&scene.start))]))),
        ("goal", goal),
        ("planner", Some(Value::Table(planner))),
        ("trajectory", Some(trajectory)),
    ];
    let mut out = String::from("# Written by armviz.\n");
    for (key, value) in sections {
        let Some(value) = value else { continue };
        let section: Table = [(key.to_string(), value)].into_iter().collect();
        out += &toml::to_string(&section).map_err(|e| format!("cannot encode `{key}`: {e}"))?;
        // A blank line between sections; the two top-level keys stay together.
        if key != "name" {
            out.push('\n');
        }
    }
    Ok(out)
}

/// Reads a scene file (or a built-in scene's name) into one line of error text on failure.
pub fn open_scene(path: &Path) -> Result<Scene, String> {
    Scene::load(path).map_err(|e| e.to_string())
}

/// Writes `scene` to `path` through a temporary file, so a failed write keeps the old file.
pub fn save_scene(scene: &Scene, path: &Path) -> Result<(), String> {
    write_atomically(path, scene_toml(scene)?.as_bytes())
}

pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("{}: cannot write: {e}", path.display());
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
