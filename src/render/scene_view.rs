//! Builds the frame description from the state the user looks at: the robot posed at q, the
//! obstacles, the search tree as it stood after some iteration, the path and the trail.
//!
//! This is the one place that knows both the scene types and the renderer's; it stays free of
//! any UI so the window and `armviz snapshot` draw the same picture.

use glam::{Mat4, Vec3};

use super::camera::OrbitCamera;
use super::frame::{AxesInstance, CylinderInstance, Frame, Marker, SphereInstance, palette};
use crate::collision::CollisionWorld;
use crate::plan::{EventLog, NO_NODE, Outcome};
use crate::robot::{Pose, Robot};
use crate::scene::{Goal, Scene};

/// Tool-point positions of every node of a search, computed once per search so replaying
/// any iteration only slices them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TreeGeometry {
    pub positions: Vec<Vec3>,
    /// The iteration in which each node joined (0 for roots).
    pub iterations: Vec<u32>,
}

/// The tool point (origin of the last frame) at `q`.
pub fn tool_point(robot: &Robot, q: &[f64]) -> Vec3 {
    let p = robot.tool_pose(q).translation.vector;
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

impl TreeGeometry {
    pub fn new(robot: &Robot, log: &EventLog) -> Self {
        let positions = (0..log.node_count())
            .map(|i| tool_point(robot, log.node(i)))
            .collect();
        let mut iterations = vec![0u32; log.node_count()];
        let mut first = 0usize;
        for (k, event) in log.events.iter().enumerate() {
            let end = event.nodes_after as usize;
            for it in iterations.iter_mut().take(end).skip(first) {
                *it = k as u32;
            }
            first = first.max(end);
        }
        Self {
            positions,
            iterations,
        }
    }
}

/// The search tree at one iteration of its replay.
#[derive(Debug, Clone, Copy)]
pub struct TreeStep<'a> {
    pub log: &'a EventLog,
    pub geometry: &'a TreeGeometry,
    pub iteration: usize,
    /// Mark the iteration's sample, extended node and new node.
    pub mark: bool,
}

/// Everything one frame shows.
#[derive(Debug, Clone, Copy)]
pub struct SceneView<'a> {
    pub scene: &'a Scene,
    pub world: &'a CollisionWorld,
    pub q: &'a [f64],
    pub camera: OrbitCamera,
    pub tree: Option<TreeStep<'a>>,
    /// A joint-space polyline (the planned path) drawn at the tool point.
    pub path: Option<&'a [Vec<f64>]>,
    /// Tool-point positions along the trajectory, drawn as a trail.
    pub trail: Option<&'a [Vec3]>,
    /// Highlight the obstacle the user selected.
    pub selected_obstacle: Option<usize>,
}

/// The camera armviz opens with: the whole arm and its reach in view.
pub fn default_camera() -> OrbitCamera {
    OrbitCamera {
        target: Vec3::new(0.25, 0.0, 0.55),
        azimuth: 35f32.to_radians(),
        elevation: 22f32.to_radians(),
        distance: 2.2,
        ..OrbitCamera::default()
    }
}

fn vec3(p: &nalgebra::Point3<f64>) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

fn mat4(pose: &Pose) -> Mat4 {
    let m = pose.to_homogeneous();
    Mat4::from_cols_array(&std::array::from_fn(|i| m[(i % 4, i / 4)] as f32))
}

const PATH_SAMPLES_PER_EDGE: usize = 12;

/// Builds the frame for `view`.
pub fn build_frame(view: &SceneView) -> Frame {
    let mut frame = Frame::new(view.camera);
    let robot = view.world.robot();
    let mut arm_q: Vec<f64> = view.q.to_vec();
    let mut marked_cylinder: Option<usize> = None;

    if let Some(step) = view.tree {
        let snapshot = step.log.snapshot(step.iteration);
        let n = snapshot.node_count.min(step.geometry.positions.len());
        let parents: Vec<Option<usize>> = snapshot.parents[..n]
            .iter()
            .map(|p| (*p != NO_NODE).then_some(*p as usize))
            .collect();
        frame.push_tree(
            &step.geometry.positions[..n],
            &parents,
            &step.geometry.iterations[..n],
        );
        if step.mark && step.iteration < step.log.iterations() {
            let event = step.log.events[step.iteration];
            let sample: Vec<f64> = step
                .log
                .sample(step.iteration)
                .iter()
                .map(|&v| f64::from(v))
                .collect();
            frame.markers.push(Marker::new(
                tool_point(robot, &sample),
                9.0,
                palette::ACCENT,
            ));
            if let Some(near) = step.geometry.positions.get(event.near as usize) {
                frame.markers.push(Marker::new(*near, 9.0, palette::START));
            }
            match event.outcome {
                Outcome::Added | Outcome::Reached => {
                    let new = event.nodes_after as usize - 1;
                    frame.markers.push(Marker::new(
                        step.geometry.positions[new],
                        9.0,
                        palette::PATH,
                    ));
                    arm_q = step.log.node(new).to_vec();
                }
                Outcome::Blocked => {
                    if let Some(target) = step.log.blocked_target(step.iteration) {
                        arm_q = target.iter().map(|&v| f64::from(v)).collect();
                        marked_cylinder = Some(event.cylinder as usize);
                    }
                }
                _ => {}
            }
        }
    }

    // The pedestal under the base: drawn for orientation, not part of the collision model.
    let base = robot.base.translation.vector;
    if base.z > 0.12 {
        let top = Vec3::new(base.x as f32, base.y as f32, base.z as f32 - 0.1);
        let foot = Vec3::new(top.x, top.y, 0.0);
        frame
            .cylinders
            .push(CylinderInstance::new(foot, top, 0.1, palette::JOINT));
    }

    let report = view.world.check(&arm_q);
    let mut scratch = crate::collision::Scratch::default();
    for (k, c) in view
        .world
        .pose_cylinders(&arm_q, &mut scratch)
        .iter()
        .enumerate()
    {
        let colliding =
            marked_cylinder == Some(k) || report.colliding.iter().any(|p| p.cylinder == k);
        let color = if colliding {
            palette::COLLISION
        } else {
            palette::LINK
        };
        let p1 = c.base + c.axis * c.length;
        frame.cylinders.push(CylinderInstance::new(
            vec3(&c.base),
            vec3(&p1),
            c.radius as f32,
            color,
        ));
    }
    if let Some((a, b)) = report.closest_points {
        frame.lines.push(super::frame::LineSegment::new(
            vec3(&a),
            vec3(&b),
            palette::ACCENT,
        ));
    }

    let target = match view.scene.goal {
        Some(Goal::Target(k)) => Some(k),
        _ => None,
    };
    for (j, ball) in view.scene.obstacles.iter().enumerate() {
        let mut color = if Some(j) == target {
            palette::GOAL
        } else {
            palette::OBSTACLE
        };
        if report.colliding.iter().any(|p| p.obstacle == j) {
            color = [
                palette::COLLISION[0],
                palette::COLLISION[1],
                palette::COLLISION[2],
                0.55,
            ];
        }
        if view.selected_obstacle == Some(j) {
            color[3] = (color[3] + 0.3).min(0.9);
        }
        let c = ball.center;
        frame.spheres.push(SphereInstance::new(
            Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32),
            ball.radius as f32,
            color,
        ));
    }

    if let Some(path) = view.path {
        let mut points = Vec::new();
        for w in path.windows(2) {
            for i in 0..PATH_SAMPLES_PER_EDGE {
                let s = i as f64 / PATH_SAMPLES_PER_EDGE as f64;
                let q: Vec<f64> = w[0]
                    .iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + s * (b - a))
                    .collect();
                points.push(tool_point(robot, &q));
            }
        }
        if let Some(last) = path.last() {
            points.push(tool_point(robot, last));
        }
        frame.push_polyline(&points, palette::PATH);
    }
    if let Some(trail) = view.trail {
        frame.push_polyline(trail, palette::START);
    }

    frame.axes.push(AxesInstance {
        pose: mat4(&robot.base),
        length: 0.2,
    });
    frame.axes.push(AxesInstance {
        pose: mat4(&robot.tool_pose(&arm_q)),
        length: 0.12,
    });
    frame
}
