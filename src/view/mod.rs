//! What the user looks at, as the renderer draws it: a scene and its plan at one moment of the
//! replay (the arm at a pose, the search tree after iteration k, the trajectory at time t).
//!
//! [`Timeline`] lists the moments a plan can show and says what each shows ([`Shown`], in joint
//! space, so a C-space view can project what the 3D view draws through FK); [`build_frame`]
//! turns a [`SceneView`] (the scene, the arm's pose, a camera and what is shown) into a
//! [`crate::render::Frame`]. The window, `armviz snapshot` and the films all go through here,
//! so they draw the same picture; this is the one layer that knows both the scene types and
//! the renderer's. [`CSpaceSlice`] and [`SliceOverlay`] are the same moment seen in a plane of
//! two joints, for the window's C-space panel and `armviz cspace`. [`goal_solutions`] and
//! [`ghost_cylinders`] are the goal's IK solutions and other configurations as translucent
//! ghost arms over that picture.

mod cspace;
mod cspace_overlay;
mod draw;
mod film;
mod ghosts;
mod timeline;
mod tree;

#[cfg(test)]
mod tests;

pub use cspace::{CSpaceSlice, MAX_SLICE_SIZE, SlicePlane, most_moved_joints};
pub use cspace_overlay::{SliceEdge, SliceMarks, SliceOverlay, UnitPoint};
pub use draw::{SceneView, build_frame};
pub use film::{Film, FilmError, film_frame};
pub use ghosts::{
    COLLIDING_GHOST, EndGhosts, FREE_GHOST, GOAL_GHOST, IkSolution, START_GHOST, ghost_cylinders,
    goal_solutions, solution_ghosts,
};
pub use timeline::{Moment, Play, Shown, TRAIL_POINTS, Timeline, Traces, trail};
pub use tree::{Extension, Marks, TreeDisplay, TreeEdges, TreeGeometry, TreeStep};

use glam::Vec3;

use crate::plan::Algorithm;
use crate::render::OrbitCamera;
use crate::robot::Robot;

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

/// Each planner's colour wherever planners are compared (`bench --plot`, the Bench panel),
/// sRGB: told apart by hue and by lightness.
pub fn planner_colour(algorithm: Algorithm) -> [u8; 3] {
    match algorithm {
        Algorithm::Rrt => [224, 128, 40],
        Algorithm::RrtConnect => [40, 110, 200],
        Algorithm::RrtStar => [150, 60, 170],
    }
}

/// The tool point (origin of the last frame) at `q`.
pub fn tool_point(robot: &Robot, q: &[f64]) -> Vec3 {
    let p = robot.tool_pose(q).translation.vector;
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}
