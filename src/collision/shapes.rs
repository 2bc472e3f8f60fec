//! World-space shapes: the robot's cylinders once posed, and the obstacles.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// A solid ball obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ball {
    pub center: [f64; 3],
    pub radius: f64,
}

impl Ball {
    pub fn center_point(&self) -> Point3<f64> {
        Point3::from(self.center)
    }
}

/// An obstacle shape. Adding a shape means one more variant and one distance function in
/// `distance/`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle {
    Ball(Ball),
}

impl Obstacle {
    /// A sphere enclosing the obstacle, for cheap lower bounds on distances.
    #[inline]
    pub fn bounding_sphere(&self) -> (Point3<f64>, f64) {
        match self {
            Obstacle::Ball(ball) => (ball.center_point(), ball.radius),
        }
    }
}

/// A solid finite cylinder in world space: the disc centres `base` and `base + axis * length`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosedCylinder {
    pub base: Point3<f64>,
    /// Unit axis direction.
    pub axis: Vector3<f64>,
    pub length: f64,
    pub radius: f64,
}

impl PosedCylinder {
    /// Centre and radius of the smallest sphere enclosing the cylinder.
    ///
    /// The root of the sum of squares rather than `hypot`: lengths in metres cannot overflow,
    /// and libm's `hypot` was a tenth of a configuration check (it runs per cylinder and
    /// check); both round within an ulp.
    #[inline]
    pub fn bounding_sphere(&self) -> (Point3<f64>, f64) {
        (self.centre(), enclosing_radius(self.length, self.radius))
    }

    /// The point halfway along the axis: the bounding sphere's centre.
    #[inline]
    pub fn centre(&self) -> Point3<f64> {
        self.base + self.axis * (0.5 * self.length)
    }
}

/// The radius of the smallest sphere enclosing a cylinder of this length and radius.
#[inline]
pub(super) fn enclosing_radius(length: f64, radius: f64) -> f64 {
    let half = 0.5 * length;
    (half * half + radius * radius).sqrt()
}
