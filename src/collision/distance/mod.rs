//! Exact distances between a posed robot cylinder and each obstacle shape, one file per pair
//! (as parry lays out `distance_<a>_<b>`).

mod cylinder_ball;

pub use cylinder_ball::{cylinder_ball_closest, cylinder_ball_distance};

use super::shapes::{Obstacle, PosedCylinder};

/// Distance between two solid shapes, 0 when they overlap.
pub fn cylinder_obstacle_distance(cylinder: &PosedCylinder, obstacle: &Obstacle) -> f64 {
    match obstacle {
        Obstacle::Ball(ball) => cylinder_ball_distance(cylinder, ball),
    }
}
