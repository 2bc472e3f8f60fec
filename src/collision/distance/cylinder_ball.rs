//! Solid cylinder ↔ solid ball.
//!
//! The distance from a point to a solid finite cylinder splits into the axial excess beyond the
//! caps and the radial excess beyond the mantle; the two are orthogonal, so the distance is
//! their Euclidean norm. This is exact on the caps' faces, on the rim and on the mantle, unlike
//! the seed's formula, which measures to the rim circle whenever the point is past a cap.

use nalgebra::Point3;

use crate::collision::shapes::{Ball, PosedCylinder};

/// Axial and radial excess of `point` over the solid cylinder, and its axial coordinate.
#[inline(always)]
fn excess(cylinder: &PosedCylinder, point: &Point3<f64>) -> (f64, f64, f64) {
    let w = point - cylinder.base;
    let h = w.dot(&cylinder.axis);
    let radial = (w - cylinder.axis * h).norm();
    let axial_excess = (-h).max(h - cylinder.length).max(0.0);
    let radial_excess = (radial - cylinder.radius).max(0.0);
    (axial_excess, radial_excess, h)
}

/// Distance between the solid cylinder and the solid ball; 0 when they overlap.
#[inline]
pub fn cylinder_ball_distance(cylinder: &PosedCylinder, ball: &Ball) -> f64 {
    let (axial, radial, _) = excess(cylinder, &ball.center_point());
    ((axial * axial + radial * radial).sqrt() - ball.radius).max(0.0)
}

/// The distance and the closest points (on the cylinder, on the ball). When the shapes
/// overlap both points are the cylinder point nearest the ball's centre.
pub fn cylinder_ball_closest(
    cylinder: &PosedCylinder,
    ball: &Ball,
) -> (f64, Point3<f64>, Point3<f64>) {
    let center = ball.center_point();
    let (axial, radial, h) = excess(cylinder, &center);
    let along = h.clamp(0.0, cylinder.length);
    let on_axis = cylinder.base + cylinder.axis * along;
    let offset = center - on_axis;
    let radial_vec = offset - cylinder.axis * offset.dot(&cylinder.axis);
    let radial_len = radial_vec.norm();
    let on_cylinder = if radial_len > cylinder.radius {
        on_axis + radial_vec * (cylinder.radius / radial_len)
    } else {
        on_axis + radial_vec
    };
    let gap = (axial * axial + radial * radial).sqrt();
    let distance = (gap - ball.radius).max(0.0);
    if distance == 0.0 || gap == 0.0 {
        return (0.0, on_cylinder, on_cylinder);
    }
    let on_ball = on_cylinder + (center - on_cylinder) * ((gap - ball.radius) / gap);
    (distance, on_cylinder, on_ball)
}
