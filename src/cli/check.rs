//! `armviz check`.

use serde::{Deserialize, Serialize};

use super::line::{LineAnswer, joint_vector};
use crate::collision::{Ball, CollisionWorld, PairDistance};
use crate::names::shown;
use crate::scene::{MAX_LENGTH, Scene};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CheckRequest {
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

#[derive(Serialize)]
struct Pair {
    cylinder: usize,
    obstacle: usize,
}

#[derive(Serialize)]
struct PairWithDistance {
    cylinder: usize,
    obstacle: usize,
    distance: f64,
}

impl From<PairDistance> for PairWithDistance {
    fn from(p: PairDistance) -> Self {
        Self {
            cylinder: p.cylinder,
            obstacle: p.obstacle,
            distance: p.distance,
        }
    }
}

#[derive(Serialize)]
struct CheckAnswer {
    q: Vec<f64>,
    min_distance: Option<f64>,
    collides: bool,
    closest: Option<Pair>,
    /// Every pair under the clearance (an addition to the contract's keys).
    colliding: Vec<PairWithDistance>,
    /// The closest checked pair of the robot's own cylinders; null with self-collision off.
    self_distance: Option<f64>,
    self_closest: Option<[usize; 2]>,
    /// The lowest point of the moving cylinders above the floor; null with the floor off.
    floor_distance: Option<f64>,
}

/// `scene_world` is the scene's own world, used when the request keeps its obstacles and
/// clearance.
pub(super) fn check(
    scene: &Scene,
    scene_world: &CollisionWorld,
    req: CheckRequest,
) -> Result<LineAnswer, String> {
    joint_vector(&req.q, scene.robot.dof(), "q")?;
    let clearance = match req.clearance {
        Some(c) if !(0.0..=MAX_LENGTH).contains(&c) => {
            return Err(format!(
                "clearance = {} must be in [0, {}] m",
                shown(c),
                shown(MAX_LENGTH)
            ));
        }
        Some(c) => c,
        None => scene.clearance,
    };
    let world = match &req.obstacles {
        None if clearance == scene.clearance => None,
        None => Some(
            CollisionWorld::new(
                scene.robot.clone(),
                scene_world.obstacles().to_vec(),
                &scene.ignored_obstacles(),
                clearance,
            )
            .with_world(scene.world),
        ),
        Some(balls) => {
            let mut list = Vec::with_capacity(balls.len());
            for (i, b) in balls.iter().enumerate() {
                // A scene file's limit on coordinates (past 1e154 the squared distances
                // overflow); a ball of any size is valid here, one that swallows the arm.
                if b.center
                    .iter()
                    .any(|v| !v.is_finite() || v.abs() > MAX_LENGTH)
                {
                    return Err(format!(
                        "obstacles[{i}].center must be finite numbers within ±{} m",
                        shown(MAX_LENGTH)
                    ));
                }
                if !b.radius.is_finite() || b.radius <= 0.0 {
                    return Err(format!(
                        "obstacles[{i}].radius = {} must be > 0",
                        shown(b.radius)
                    ));
                }
                list.push(Ball {
                    center: b.center,
                    radius: b.radius,
                });
            }
            Some(
                CollisionWorld::new(
                    scene.robot.clone(),
                    crate::collision::balls(&list),
                    &[],
                    clearance,
                )
                .with_world(scene.world),
            )
        }
    };
    let report = world.as_ref().unwrap_or(scene_world).check(&req.q);
    Ok(LineAnswer::output(&CheckAnswer {
        min_distance: report.min_distance(),
        collides: report.collides(),
        closest: report.closest.map(|p| Pair {
            cylinder: p.cylinder,
            obstacle: p.obstacle,
        }),
        colliding: report.colliding.iter().copied().map(Into::into).collect(),
        self_distance: report.self_distance(),
        self_closest: report.self_closest.map(|s| s.cylinders),
        floor_distance: report.floor_distance(),
        q: req.q,
    }))
}
