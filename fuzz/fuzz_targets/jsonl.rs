//! The JSON Lines of `armviz fk`, `check` and `ik` on the built-in seed scene. The first byte
//! picks the command, the rest is the lines. The handlers in `src/cli` are private, so the
//! request shapes are copied here verbatim (`deny_unknown_fields` included) and each line
//! runs the same validation and library calls as `src/cli/{kinematics,check}.rs`; the
//! answers are serialised as the commands do. No panic; a bad line is a one-line error; the
//! answers keep their promises.

#![no_main]

#[path = "common.rs"]
mod common;

use armviz::collision::{Ball, CollisionWorld, balls};
use armviz::robot::ik::pose_error;
use armviz::robot::{Pose, solve_ik};
use armviz::scene::{Scene, builtin_scene};
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use nalgebra::{Matrix3, Rotation3, Translation3};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FkRequest {
    q: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckRequest {
    q: Vec<f64>,
    obstacles: Option<Vec<BallRequest>>,
    clearance: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BallRequest {
    center: [f64; 3],
    radius: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IkRequest {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
    near: Option<Vec<f64>>,
}

/// `src/cli/jsonl.rs::joint_vector`.
fn joint_vector(q: &[f64], dof: usize, key: &str) -> Result<(), String> {
    if q.len() != dof {
        return Err(format!(
            "{key} has {} values, the robot has {dof} joints",
            q.len()
        ));
    }
    if let Some((j, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(format!("{key}[{j}] = {v} is not a finite number"));
    }
    Ok(())
}

/// `src/cli/kinematics.rs::rotation_from_rows`.
fn rotation_from_rows(rows: &[[f64; 3]; 3]) -> Result<Rotation3<f64>, String> {
    let m = Matrix3::from_fn(|r, c| rows[r][c]);
    if m.iter().any(|v| !v.is_finite()) {
        return Err("rotation has a non-finite entry".into());
    }
    if (m * m.transpose() - Matrix3::identity()).norm() > 1e-6 || m.determinant() <= 0.0 {
        return Err("rotation is not a rotation matrix (orthonormal rows, det = +1)".into());
    }
    Ok(Rotation3::from_matrix_unchecked(m))
}

fn fk(scene: &Scene, line: &str) -> Result<String, String> {
    let req: FkRequest = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let robot = &scene.robot;
    joint_vector(&req.q, robot.dof(), "q")?;
    let frames = robot.fk(&req.q);
    let jac = robot.jacobian_from_frames(&frames);
    assert!(
        frames
            .iter()
            .all(|f| f.to_homogeneous().iter().all(|v| v.is_finite()))
    );
    assert!(jac.iter().all(|v| v.is_finite()));
    let rows: Vec<Vec<f64>> = (0..6)
        .map(|r| jac.row(r).iter().copied().collect())
        .collect();
    Ok(serde_json::to_string(&rows).expect("serialises"))
}

fn check(scene: &Scene, line: &str) -> Result<String, String> {
    let req: CheckRequest = serde_json::from_str(line).map_err(|e| e.to_string())?;
    joint_vector(&req.q, scene.robot.dof(), "q")?;
    let clearance = match req.clearance {
        Some(c) if !c.is_finite() || c < 0.0 => {
            return Err(format!("clearance = {c} must be a finite number >= 0"));
        }
        Some(c) => c,
        None => scene.clearance,
    };
    let world = match &req.obstacles {
        None => CollisionWorld::new(
            scene.robot.clone(),
            balls(&scene.obstacles),
            &scene.ignored_obstacles(),
            clearance,
        ),
        Some(list) => {
            let mut out = Vec::with_capacity(list.len());
            for (i, b) in list.iter().enumerate() {
                if b.center.iter().any(|v| !v.is_finite()) {
                    return Err(format!("obstacles[{i}].center is not finite"));
                }
                if !b.radius.is_finite() || b.radius <= 0.0 {
                    return Err(format!("obstacles[{i}].radius = {} must be > 0", b.radius));
                }
                out.push(Ball {
                    center: b.center,
                    radius: b.radius,
                });
            }
            CollisionWorld::new(scene.robot.clone(), balls(&out), &[], clearance)
        }
    };
    let report = world.check(&req.q);
    let count = world.obstacles().len();
    if let Some(pair) = report.closest {
        // Huge coordinates may overflow to an infinite distance, never to NaN or below 0.
        assert!(pair.distance >= 0.0, "distance {}", pair.distance);
        assert!(pair.obstacle < count && pair.cylinder < world.cylinder_count());
    }
    assert_eq!(report.collides(), !report.colliding.is_empty());
    assert!(report.colliding.iter().all(|p| p.distance < clearance));
    // A ball far beyond the arm's reach (about 1 m) never collides, however far it is.
    for p in &report.colliding {
        let Ball { center, radius } = list_ball(&world, p.obstacle);
        let far = center.iter().map(|v| v * v).sum::<f64>().sqrt() - radius;
        assert!(
            !(far > clearance + 100.0),
            "a ball at {center:?} (radius {radius}) is reported colliding: {p:?}"
        );
    }
    let answer = (
        report.min_distance(),
        report.collides(),
        report.colliding.len(),
    );
    Ok(serde_json::to_string(&answer).expect("serialises"))
}

fn list_ball(world: &CollisionWorld, index: usize) -> Ball {
    match world.obstacles()[index] {
        armviz::collision::Obstacle::Ball(b) => b,
    }
}

fn ik(scene: &Scene, line: &str) -> Result<String, String> {
    let req: IkRequest = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let robot = &scene.robot;
    if req.position.iter().any(|v| !v.is_finite()) {
        return Err("position has a non-finite entry".into());
    }
    let rotation = rotation_from_rows(&req.rotation)?;
    let near = match req.near {
        Some(near) => {
            joint_vector(&near, robot.dof(), "near")?;
            near
        }
        None => scene.start.clone(),
    };
    let target = Pose::from_parts(
        Translation3::new(req.position[0], req.position[1], req.position[2]),
        rotation,
    );
    let solutions = solve_ik(robot, &target, &near);
    let d = |s: &[f64]| {
        s.iter()
            .zip(&near)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
    };
    for s in &solutions {
        assert!(robot.within_limits(s));
        let (p, r) = pose_error(robot, s, &target);
        assert!(p.norm() <= 1e-9 && r.norm() <= 1e-9, "residual {p} {r}");
    }
    assert!(
        solutions.windows(2).all(|w| d(&w[0]) <= d(&w[1])),
        "not nearest first"
    );
    Ok(serde_json::to_string(&solutions).expect("serialises"))
}

fuzz_target!(|data: &[u8]| {
    let Some((&command, rest)) = data.split_first() else {
        return;
    };
    let Some(text) = common::text(rest) else {
        return;
    };
    static SCENE: OnceLock<Scene> = OnceLock::new();
    let scene = SCENE.get_or_init(|| builtin_scene("seed").expect("built in"));
    let handle = match command % 3 {
        0 => fk,
        1 => check,
        _ => ik,
    };
    for line in text.lines() {
        if line.trim().is_empty() {
            continue;
        }
        match handle(scene, line) {
            Ok(answer) => assert!(!answer.contains('\n')),
            Err(e) => {
                // `src/cli/jsonl.rs` escapes line breaks in every message it prints.
                common::assert_one_line(&armviz::scene::one_line(&e));
                break;
            }
        }
    }
});
