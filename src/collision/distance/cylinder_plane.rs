//! Solid cylinder ↔ the floor plane z = floor_z, in closed form.
//!
//! A point of the solid cylinder is `base + u h + ρ e` with h in [0, L], ρ in [0, r] and e a
//! unit vector perpendicular to the axis u. Its height is lowest at an end disc (h = 0 or L),
//! on the rim (ρ = r), where e points as far down as a vector perpendicular to u can: e_z =
//! −sqrt(1 − u_z²) = −|(u_x, u_y)|. So the lowest point is
//! `min(base_z, base_z + u_z L) − r |(u_x, u_y)|`, exactly.

use crate::collision::shapes::PosedCylinder;

/// Height of the cylinder's lowest point above the plane z = `floor_z`; negative when it
/// reaches below (by that depth).
#[inline]
pub fn cylinder_floor_height(cylinder: &PosedCylinder, floor_z: f64) -> f64 {
    let top = cylinder.base.z + cylinder.axis.z * cylinder.length;
    // The rim's reach below the axis end; a unit axis cannot overflow (see bounding_sphere).
    let (x, y) = (cylinder.axis.x, cylinder.axis.y);
    let lowest = cylinder.base.z.min(top) - cylinder.radius * (x * x + y * y).sqrt();
    lowest - floor_z
}
