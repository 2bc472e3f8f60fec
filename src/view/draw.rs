//! Builds the frame description from the state the user looks at: the robot posed at q, the
//! obstacles, the search tree as it stood after some iteration, the path and the trail. One
//! function per thing drawn; [`build_frame`] calls them in the order the renderer's lists keep.

use glam::{Mat4, Vec3};

use super::tool_point;
use super::tree::{Extension, Marks, TreeDisplay, TreeEdges, TreeStep};
use crate::collision::{CheckReport, CollisionWorld, Contact, PosedCylinder, Scratch};
use crate::plan::NO_NODE;
use crate::render::{
    AxesInstance, CylinderInstance, Frame, LineSegment, Marker, OrbitCamera, Rgba, SphereInstance,
    palette,
};
use crate::robot::{Pose, Robot};
use crate::scene::{Goal, Scene};

/// Everything one frame shows.
#[derive(Debug, Clone, Copy)]
pub struct SceneView<'a> {
    pub scene: &'a Scene,
    pub world: &'a CollisionWorld,
    pub q: &'a [f64],
    pub camera: OrbitCamera,
    pub tree: Option<TreeStep<'a>>,
    pub tree_display: TreeDisplay,
    /// A joint-space polyline (the planned path) drawn at the tool point.
    pub path: Option<&'a [Vec<f64>]>,
    /// Tool-point positions along the trajectory, drawn as a trail.
    pub trail: Option<&'a [Vec3]>,
    /// Highlight the obstacle the user selected.
    pub selected_obstacle: Option<usize>,
}

const PATH_SAMPLES_PER_EDGE: usize = 12;

/// Size of the replay's marker discs, pixels.
const MARK_PX: f32 = 9.0;

/// Builds the frame for `view`. A marked tree step poses the arm where the iteration's
/// extension went (the new node, or where a blocked extension hit) instead of at `view.q`.
pub fn build_frame(view: &SceneView) -> Frame {
    let mut frame = Frame::new(view.camera);
    let robot = view.world.robot();
    let mut arm_q = view.q;
    let mut blocked_cylinder = None;
    let marks = view.tree.and_then(|step| step.marks());
    if let Some(step) = view.tree {
        draw_tree(&mut frame, step, view.tree_display);
        if let Some(marks) = &marks {
            draw_marks(&mut frame, robot, step, marks);
            match &marks.extension {
                Extension::Added(node) => arm_q = step.log.node(*node),
                Extension::Blocked { hit, cylinder, .. } => {
                    arm_q = hit;
                    blocked_cylinder = Some(*cylinder);
                }
                Extension::Other => {}
            }
        }
    }
    let report = view.world.check(arm_q);
    draw_arm(&mut frame, view.world, arm_q, &report, blocked_cylinder);
    draw_obstacles(&mut frame, view.scene, &report, view.selected_obstacle);
    if let Some(path) = view.path {
        draw_path(&mut frame, robot, path);
    }
    if let Some(trail) = view.trail {
        frame.push_polyline(trail, palette::START);
    }
    draw_axes(&mut frame, robot, arm_q);
    frame
}

pub(super) fn vec3(p: &nalgebra::Point3<f64>) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// A posed link cylinder as the renderer draws it.
pub(super) fn cylinder_instance(c: &PosedCylinder, color: Rgba) -> CylinderInstance {
    let p1 = c.base + c.axis * c.length;
    CylinderInstance::new(vec3(&c.base), vec3(&p1), c.radius as f32, color)
}

fn mat4(pose: &Pose) -> Mat4 {
    let m = pose.to_homogeneous();
    Mat4::from_cols_array(&std::array::from_fn(|i| m[(i % 4, i / 4)] as f32))
}

/// The tree's edges as they stood after the step's iteration, coloured by age; `display`
/// says which, whether old ones fade and how many at most.
fn draw_tree(frame: &mut Frame, step: TreeStep, display: TreeDisplay) {
    if display.edges == TreeEdges::Hidden {
        return;
    }
    let snapshot = step.log.snapshot(step.iteration);
    let n = snapshot.node_count.min(step.geometry.positions.len());
    let mut parents: Vec<Option<usize>> = snapshot.parents[..n]
        .iter()
        .map(|p| (*p != NO_NODE).then_some(*p as usize))
        .collect();
    let mut branch = vec![false; n];
    let mut node = step.current_node().filter(|&k| k < n);
    while let Some(k) = node {
        branch[k] = true;
        node = parents[k];
    }
    if display.edges == TreeEdges::Branch {
        for (parent, &on_branch) in parents.iter_mut().zip(&branch) {
            if !on_branch {
                *parent = None;
            }
        }
    }
    if let Some(limit) = display.max_edges {
        let edges = parents.iter().filter(|p| p.is_some()).count();
        let on_branch = branch.iter().filter(|&&b| b).count();
        // Every k-th node keeps its edge; the branch the replay follows stays whole.
        let every = edges
            .div_ceil(limit.saturating_sub(on_branch).max(1))
            .max(1);
        for (k, parent) in parents.iter_mut().enumerate() {
            if k % every != 0 && !branch[k] {
                *parent = None;
            }
        }
    }
    let fade_after = display.fade_by_age.then_some(step.iteration as u32);
    frame.push_tree(
        &step.geometry.positions[..n],
        &parents,
        &step.geometry.iterations[..n],
        fade_after,
    );
}

/// The iteration's sample, the node it extended and the node it added, as discs.
fn draw_marks(frame: &mut Frame, robot: &Robot, step: TreeStep, marks: &Marks) {
    let positions = &step.geometry.positions;
    let sample = tool_point(robot, &marks.sample);
    frame
        .markers
        .push(Marker::new(sample, MARK_PX, palette::ACCENT));
    if let Some(near) = positions.get(marks.near) {
        frame
            .markers
            .push(Marker::new(*near, MARK_PX, palette::START));
    }
    if let Extension::Added(node) = marks.extension {
        frame
            .markers
            .push(Marker::new(positions[node], MARK_PX, palette::PATH));
    }
}

/// The robot's cylinders at `q` (the base column among them: the model is what is drawn),
/// those in contact with a ball, the floor or each other (or `blocked`) red, and the closest
/// pair between arm and obstacles as a line.
fn draw_arm(
    frame: &mut Frame,
    world: &CollisionWorld,
    q: &[f64],
    report: &CheckReport,
    blocked: Option<usize>,
) {
    let mut scratch = Scratch::default();
    for (k, c) in world.pose_cylinders(q, &mut scratch).iter().enumerate() {
        let colliding = blocked == Some(k)
            || report.violations.iter().any(|contact| match contact {
                Contact::SelfPair(pair) => pair.cylinders.contains(&k),
                other => other.cylinder() == k,
            });
        let color = if colliding {
            palette::COLLISION
        } else {
            palette::LINK
        };
        frame.cylinders.push(cylinder_instance(c, color));
    }
    if let Some((a, b)) = report.closest_points {
        frame
            .lines
            .push(LineSegment::new(vec3(&a), vec3(&b), palette::ACCENT));
    }
}

/// The balls: the target one in the goal colour, colliding ones red, the selected one more
/// opaque.
fn draw_obstacles(frame: &mut Frame, scene: &Scene, report: &CheckReport, selected: Option<usize>) {
    let target = match scene.goal {
        Some(Goal::Target(k)) => Some(k),
        _ => None,
    };
    for (j, ball) in scene.obstacles.iter().enumerate() {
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
        if selected == Some(j) {
            color[3] = (color[3] + 0.3).min(0.9);
        }
        let c = ball.center;
        frame.spheres.push(SphereInstance::new(
            Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32),
            ball.radius as f32,
            color,
        ));
    }
}

/// The joint-space path, each edge sampled and drawn where the tool point goes.
fn draw_path(frame: &mut Frame, robot: &Robot, path: &[Vec<f64>]) {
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

/// Coordinate frames at the base and at the tool.
fn draw_axes(frame: &mut Frame, robot: &Robot, q: &[f64]) {
    frame.axes.push(AxesInstance {
        pose: mat4(&robot.base),
        length: 0.2,
    });
    frame.axes.push(AxesInstance {
        pose: mat4(&robot.tool_pose(q)),
        length: 0.12,
    });
}
