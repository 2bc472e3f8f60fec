//! Exact distances between a posed robot cylinder and each obstacle shape, another cylinder
//! and the floor, one file per pair (as parry lays out `distance_<a>_<b>`).

mod cylinder_ball;
mod cylinder_cylinder;
mod cylinder_plane;

pub use cylinder_ball::{cylinder_ball_closest, cylinder_ball_distance};
pub(super) use cylinder_cylinder::inscribed_inset;
pub use cylinder_cylinder::{
    CYLINDER_DISTANCE_TOLERANCE, capsule_lower_bound, cylinder_cylinder_bounds,
    cylinder_cylinder_closest, cylinder_cylinder_distance, cylinders_at_least,
    inscribed_capsule_distance,
};
pub use cylinder_plane::cylinder_floor_height;

use super::shapes::{Obstacle, PosedCylinder};

/// Distance between two solid shapes, 0 when they overlap.
pub fn cylinder_obstacle_distance(cylinder: &PosedCylinder, obstacle: &Obstacle) -> f64 {
    match obstacle {
        Obstacle::Ball(ball) => cylinder_ball_distance(cylinder, ball),
    }
}
