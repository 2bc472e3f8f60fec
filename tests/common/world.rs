//! The tests' independent floor and self-collision model.
//!
//! Nothing here calls the library's distance code. The floor height is the lowest of densely
//! sampled points on both rim circles (the lowest point of a solid cylinder lies on a rim), or
//! for dense checks the rim's lowest point through a basis (e1, e2) of the rim's plane: the
//! rim's height is c_z + r (e1_z cos t + e2_z sin t), lowest at c_z − r |(e1_z, e2_z)|.
//! The distance of two solid cylinders is found by alternating projections (von Neumann;
//! Cheney & Goldstein: they converge to a closest pair of two convex sets), each projection
//! the clamp of [`super::closest_point`], and certified from below by the separating plane of
//! the current pair through the support functions h(n) = max(n·a, n·b) + r |n⊥|.

use armviz::collision::{Ball, WorldOptions};
use armviz::robot::Robot;
use nalgebra::Vector3;

use super::{Solid, min_distance, solids};

/// Rim samples per circle: the sampled minimum is at most r (1 − cos(π / n)) ≈ 4e-8 m high.
const RIM_SAMPLES: usize = 4096;
/// Projection rounds before a distance query gives up (and fails the test).
const MAX_ROUNDS: usize = 200_000;

fn perpendicular_basis(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = u.cross(&helper).normalize();
    (e1, u.cross(&e1))
}

/// Height above z = `floor_z` of the lowest sampled rim point of the solid.
pub fn sampled_floor_height(solid: &Solid, floor_z: f64) -> f64 {
    let u = (solid.b - solid.a).normalize();
    let (e1, e2) = perpendicular_basis(&u);
    let mut lowest = f64::INFINITY;
    for end in [solid.a, solid.b] {
        for i in 0..RIM_SAMPLES {
            let t = i as f64 * std::f64::consts::TAU / RIM_SAMPLES as f64;
            let p = end + (e1 * t.cos() + e2 * t.sin()) * solid.radius;
            lowest = lowest.min(p.z);
        }
    }
    lowest - floor_z
}

/// Height above z = `floor_z` of the solid's lowest point (the rim formula of the header).
pub fn rim_floor_height(solid: &Solid, floor_z: f64) -> f64 {
    let u = (solid.b - solid.a).normalize();
    let (e1, e2) = perpendicular_basis(&u);
    solid.a.z.min(solid.b.z) - solid.radius * e1.z.hypot(e2.z) - floor_z
}

/// Support function: max over the solid of n·x.
fn support_value(solid: &Solid, n: &Vector3<f64>) -> f64 {
    let u = (solid.b - solid.a).normalize();
    let radial = n - u * n.dot(&u);
    n.dot(&solid.a).max(n.dot(&solid.b)) + solid.radius * radial.norm()
}

/// A certified bracket [lower, upper] on the distance of two solids, refined until it is
/// narrower than `width` or `decided(lower, upper)` holds. Panics when it does not converge.
pub fn solid_distance_bracket(
    s1: &Solid,
    s2: &Solid,
    width: f64,
    decided: impl Fn(f64, f64) -> bool,
) -> (f64, f64) {
    let mut x = (s1.a + s1.b) * 0.5;
    let mut lower = 0.0f64;
    let mut upper = f64::INFINITY;
    for _ in 0..MAX_ROUNDS {
        let y = super::closest_point(s2, &x);
        x = super::closest_point(s1, &y);
        let gap = y - x;
        let d = gap.norm();
        upper = upper.min(d);
        if d <= width {
            return (0.0, upper);
        }
        let n = gap / d;
        // min over s2 of n·y minus max over s1 of n·x: the slab between the two.
        lower = lower.max(-support_value(s2, &-n) - support_value(s1, &n));
        if upper - lower <= width || decided(lower, upper) {
            return (lower, upper);
        }
    }
    panic!("alternating projections did not converge: [{lower}, {upper}] for {s1:?} {s2:?}");
}

/// The distance of two solid cylinders to within `width`.
pub fn solid_distance(s1: &Solid, s2: &Solid, width: f64) -> f64 {
    let (lower, upper) = solid_distance_bracket(s1, s2, width, |_, _| false);
    0.5 * (lower + upper)
}

/// Whether two solids are at least `threshold` apart (decided by the certified bracket; a
/// bracket that closes on the threshold itself counts as apart).
pub fn solids_at_least(s1: &Solid, s2: &Solid, threshold: f64) -> bool {
    let (lower, upper) =
        solid_distance_bracket(s1, s2, 1e-12, |lo, hi| lo >= threshold || hi < threshold);
    lower >= threshold || upper >= threshold
}

/// The pairs of cylinders on different frames that self-collision checks: every such pair
/// not in `robot.allowed_pairs` when the robot lists them, else those at least `clearance`
/// apart at q = 0 by the independent distance.
pub fn independently_checked_pairs(robot: &Robot, clearance: f64) -> Vec<[usize; 2]> {
    let home = solids(robot, &vec![0.0; robot.dof()]);
    let n = robot.cylinders.len();
    (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| [a, b]))
        .filter(|&[a, b]| robot.cylinders[a].frame != robot.cylinders[b].frame)
        .filter(|&[a, b]| match &robot.allowed_pairs {
            Some(allowed) => !allowed.iter().any(|p| p == &[a, b] || p == &[b, a]),
            None => solids_at_least(&home[a], &home[b], clearance),
        })
        .collect()
}

/// A whole world by the independent models: the balls, the floor (static cylinders stand
/// on it and are not checked against it) and the checked self pairs.
pub struct IndependentWorld<'a> {
    pub robot: &'a Robot,
    pub obstacles: &'a [Ball],
    pub ignored: &'a [usize],
    pub floor_z: Option<f64>,
    pub pairs: Vec<[usize; 2]>,
}

impl<'a> IndependentWorld<'a> {
    pub fn new(
        robot: &'a Robot,
        obstacles: &'a [Ball],
        ignored: &'a [usize],
        options: WorldOptions,
        clearance: f64,
    ) -> Self {
        let pairs = if options.self_collision {
            independently_checked_pairs(robot, clearance)
        } else {
            Vec::new()
        };
        Self {
            robot,
            obstacles,
            ignored,
            floor_z: options.floor,
            pairs,
        }
    }

    /// The smallest of the ball distance, the floor height and the self distance at `q`.
    /// Below `threshold` exactly when one of them is (up to a 1e-12 m bracket); a self
    /// distance is then an upper bound, and above `threshold` a lower bound, of the true one.
    pub fn distance(&self, q: &[f64], threshold: f64) -> f64 {
        let posed = solids(self.robot, q);
        let mut best = min_distance(self.robot, self.obstacles, self.ignored, q);
        if let Some(floor_z) = self.floor_z {
            for (solid, cylinder) in posed.iter().zip(&self.robot.cylinders) {
                if cylinder.frame != 0 {
                    best = best.min(rim_floor_height(solid, floor_z));
                }
            }
        }
        for &[a, b] in &self.pairs {
            let (lower, upper) = solid_distance_bracket(&posed[a], &posed[b], 1e-12, |lo, hi| {
                lo >= threshold || hi < threshold
            });
            best = best.min(if lower >= threshold { lower } else { upper });
        }
        best
    }
}
