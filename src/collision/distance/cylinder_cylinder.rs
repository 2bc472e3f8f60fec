//! Solid cylinder ↔ solid cylinder: GJK (Gilbert, Johnson & Keerthi) on the two exact support
//! maps, in f64, with a certified gap.
//!
//! Every iterate brackets the distance d of the Minkowski difference C = A − B from the origin:
//! the simplex's point v nearest the origin lies in C, so d ≤ |v|; the support point w of C
//! in direction −v minimises v̂·x over C, so d ≥ v̂·w. Iteration stops when the bracket is
//! narrower than [`CYLINDER_DISTANCE_TOLERANCE`]; the reported distance is the lower end, so it
//! never overstates the clearance. Near contact (closer than about 1e-3 m) GJK stalls with the
//! bracket open, as the direction of its tiny v is poorly determined; a last step then tries the
//! cylinders' own normals at the witnesses (see [`polish`]), which keeps the bracket under
//! 1e-7 m in the tests down to 1e-8 m apart. parry3d's GJK is f32 and stops at a relative gap
//! of about 1e-3 (0.7 % seen), too loose for a distance exact to 1e-6 m.
//!
//! A cheap lower bound prunes pairs first: each cylinder lies inside the capsule of its axis
//! segment and radius, so the distance of the two axis segments minus both radii is never more
//! than the cylinders' distance.

use nalgebra::{Point3, Vector3};

use crate::collision::shapes::PosedCylinder;

/// Width of the certified bracket at which iteration stops, metres.
pub const CYLINDER_DISTANCE_TOLERANCE: f64 = 1e-10;
/// Iterations before giving up with the (still certified) lower bound; curved shapes converge
/// linearly, and no pair of the tests needs more than a few dozen.
const MAX_ITERATIONS: usize = 128;

/// A point of C = A − B and the support points of A and B it came from.
#[derive(Debug, Clone, Copy)]
struct Vertex {
    w: Vector3<f64>,
    on_a: Point3<f64>,
    on_b: Point3<f64>,
}

/// The point of the solid cylinder farthest along `n`.
#[inline]
fn support(cylinder: &PosedCylinder, n: &Vector3<f64>) -> Point3<f64> {
    let along = n.dot(&cylinder.axis);
    let end = if along >= 0.0 {
        cylinder.base + cylinder.axis * cylinder.length
    } else {
        cylinder.base
    };
    // A second projection: for n almost along the axis the first leaves rounding noise that,
    // scaled up to the radius, would point out of the end face.
    let mut radial = n - cylinder.axis * along;
    radial -= cylinder.axis * radial.dot(&cylinder.axis);
    let norm = radial.norm();
    if norm > 0.0 {
        end + radial * (cylinder.radius / norm)
    } else {
        end
    }
}

#[inline]
fn cso_support(a: &PosedCylinder, b: &PosedCylinder, n: &Vector3<f64>) -> Vertex {
    let on_a = support(a, n);
    let on_b = support(b, &-n);
    Vertex {
        w: on_a - on_b,
        on_a,
        on_b,
    }
}

/// The simplex: up to four vertices with the barycentric weights of its point nearest the
/// origin.
#[derive(Debug, Clone, Copy)]
struct Simplex {
    vertices: [Vertex; 4],
    weights: [f64; 4],
    len: usize,
    /// The squared norm of the last nearest point.
    last_norm2: f64,
}

/// Nearest point to the origin on a sub-simplex, as weights over the chosen vertices.
#[derive(Debug, Clone, Copy)]
struct Nearest {
    point: Vector3<f64>,
    /// (vertex index, weight) of the vertices that carry the point.
    support: [(usize, f64); 3],
    len: usize,
}

impl Nearest {
    fn vertex(i: usize, p: Vector3<f64>) -> Self {
        Nearest {
            point: p,
            support: [(i, 1.0), (0, 0.0), (0, 0.0)],
            len: 1,
        }
    }

    fn edge(i: usize, j: usize, t: f64, p: Vector3<f64>) -> Self {
        Nearest {
            point: p,
            support: [(i, 1.0 - t), (j, t), (0, 0.0)],
            len: 2,
        }
    }
}

fn nearest_on_segment(w: &[Vector3<f64>; 4], i: usize, j: usize) -> Nearest {
    let (a, b) = (w[i], w[j]);
    let ab = b - a;
    let length2 = ab.norm_squared();
    if length2 == 0.0 {
        return Nearest::vertex(i, a);
    }
    let t = (-a.dot(&ab) / length2).clamp(0.0, 1.0);
    if t <= 0.0 {
        Nearest::vertex(i, a)
    } else if t >= 1.0 {
        Nearest::vertex(j, b)
    } else {
        Nearest::edge(i, j, t, a + ab * t)
    }
}

fn nearer(x: Nearest, y: Nearest) -> Nearest {
    if y.point.norm_squared() < x.point.norm_squared() {
        y
    } else {
        x
    }
}

/// Ericson's closest point on a triangle (Real-Time Collision Detection, 5.1.5) to the origin;
/// a degenerate (flat) triangle is the union of its edges.
fn nearest_on_triangle(w: &[Vector3<f64>; 4], i: usize, j: usize, k: usize) -> Nearest {
    let (a, b, c) = (w[i], w[j], w[k]);
    let ab = b - a;
    let ac = c - a;
    let d1 = -ab.dot(&a);
    let d2 = -ac.dot(&a);
    if d1 <= 0.0 && d2 <= 0.0 {
        return Nearest::vertex(i, a);
    }
    let d3 = -ab.dot(&b);
    let d4 = -ac.dot(&b);
    if d3 >= 0.0 && d4 <= d3 {
        return Nearest::vertex(j, b);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let t = d1 / (d1 - d3);
        return Nearest::edge(i, j, t, a + ab * t);
    }
    let d5 = -ab.dot(&c);
    let d6 = -ac.dot(&c);
    if d6 >= 0.0 && d5 <= d6 {
        return Nearest::vertex(k, c);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let t = d2 / (d2 - d6);
        return Nearest::edge(i, k, t, a + ac * t);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return Nearest::edge(j, k, t, b + (c - b) * t);
    }
    // va + vb + vc is |ab × ac|²: when it vanishes against the edge lengths the triangle is
    // flat and its hull is covered by its edges.
    let area2 = va + vb + vc;
    if area2 <= 1e-14 * ab.norm_squared() * ac.norm_squared() {
        let edges = nearer(nearest_on_segment(w, i, j), nearest_on_segment(w, i, k));
        return nearer(edges, nearest_on_segment(w, j, k));
    }
    let v = vb / area2;
    let t = vc / area2;
    Nearest {
        point: a + ab * v + ac * t,
        support: [(i, 1.0 - v - t), (j, v), (k, t)],
        len: 3,
    }
}

impl Simplex {
    fn new(first: Vertex) -> Self {
        Simplex {
            vertices: [first; 4],
            weights: [1.0, 0.0, 0.0, 0.0],
            len: 1,
            last_norm2: first.w.norm_squared(),
        }
    }

    fn contains(&self, w: &Vector3<f64>) -> bool {
        self.vertices[..self.len].iter().any(|v| v.w == *w)
    }

    /// Adds `vertex` and reduces the simplex to the face carrying its point nearest the origin,
    /// which it returns; `None` when the origin lies inside the tetrahedron (the shapes overlap;
    /// the weights are then the origin's, so the witnesses are one point of both).
    fn push_and_reduce(&mut self, vertex: Vertex) -> Option<Vector3<f64>> {
        self.vertices[self.len] = vertex;
        self.len += 1;
        let w = [
            self.vertices[0].w,
            self.vertices[1].w,
            self.vertices[2].w,
            self.vertices[3].w,
        ];
        let nearest = match self.len {
            2 => nearest_on_segment(&w, 0, 1),
            3 => nearest_on_triangle(&w, 0, 1, 2),
            _ => {
                if let Some(weights) = origin_in_tetrahedron(&w) {
                    self.weights = weights;
                    return None;
                }
                // Outside (or flat): the nearest point is on one of the faces. The old face's
                // nearest point is the last one, and the new vertex lies past its plane towards
                // the origin (else the bracket would have closed), so in exact arithmetic a
                // face through the new vertex holds a nearer point. Near contact, where the
                // points are tiny, rounding can break that; the old face then counts too.
                let through_new = [(0, 1, 3), (0, 2, 3), (1, 2, 3)]
                    .iter()
                    .map(|&(i, j, k)| nearest_on_triangle(&w, i, j, k))
                    .reduce(nearer)
                    .expect("three faces");
                if through_new.point.norm_squared() < self.last_norm2 {
                    through_new
                } else {
                    nearer(nearest_on_triangle(&w, 0, 1, 2), through_new)
                }
            }
        };
        let old = self.vertices;
        for (slot, &(index, weight)) in nearest.support[..nearest.len].iter().enumerate() {
            self.vertices[slot] = old[index];
            self.weights[slot] = weight;
        }
        self.len = nearest.len;
        self.last_norm2 = nearest.point.norm_squared();
        Some(nearest.point)
    }

    /// The points of A and B whose difference is the simplex's nearest point.
    fn witnesses(&self) -> (Point3<f64>, Point3<f64>) {
        let mut on_a = Vector3::zeros();
        let mut on_b = Vector3::zeros();
        for (v, &t) in self.vertices[..self.len].iter().zip(&self.weights) {
            on_a += v.on_a.coords * t;
            on_b += v.on_b.coords * t;
        }
        (Point3::from(on_a), Point3::from(on_b))
    }
}

/// The barycentric coordinates of the origin in the tetrahedron (Cramer's rule) when it lies
/// inside; `None` outside, and for a flat one, whose hull its faces cover.
fn origin_in_tetrahedron(w: &[Vector3<f64>; 4]) -> Option<[f64; 4]> {
    let (e1, e2, e3) = (w[1] - w[0], w[2] - w[0], w[3] - w[0]);
    let det = e1.dot(&e2.cross(&e3));
    let scale = e1.norm() * e2.norm() * e3.norm();
    if det.abs() <= 1e-12 * scale {
        return None;
    }
    let p = -w[0];
    let b1 = p.dot(&e2.cross(&e3)) / det;
    let b2 = e1.dot(&p.cross(&e3)) / det;
    let b3 = e1.dot(&e2.cross(&p)) / det;
    let b0 = 1.0 - b1 - b2 - b3;
    (b0 >= 0.0 && b1 >= 0.0 && b2 >= 0.0 && b3 >= 0.0).then_some([b0, b1, b2, b3])
}

/// A certified bracket on the distance of two solid cylinders, with a pair of points (on A,
/// on B) as far apart as its upper end.
#[derive(Debug, Clone, Copy)]
struct Bracket {
    lower: f64,
    upper: f64,
    on_a: Point3<f64>,
    on_b: Point3<f64>,
}

impl Bracket {
    fn overlap(at: Point3<f64>) -> Self {
        Bracket {
            lower: 0.0,
            upper: 0.0,
            on_a: at,
            on_b: at,
        }
    }

    fn is_tight(&self) -> bool {
        self.upper - self.lower <= CYLINDER_DISTANCE_TOLERANCE
    }

    /// Narrows the upper end with the points `on_a` (in A) and `on_b` (in B).
    fn offer(&mut self, on_a: Point3<f64>, on_b: Point3<f64>) {
        let d = (on_a - on_b).norm();
        if d < self.upper {
            *self = Bracket {
                upper: d,
                on_a,
                on_b,
                ..*self
            };
        }
    }
}

/// The certified bracket on the distance of two solid cylinders. Iteration also stops as soon
/// as `settled(lower, upper)` holds.
fn bracket(a: &PosedCylinder, b: &PosedCylinder, settled: impl Fn(f64, f64) -> bool) -> Bracket {
    let (ca, _) = a.bounding_sphere();
    let (cb, _) = b.bounding_sphere();
    let towards = cb - ca;
    let start = if towards.norm_squared() > 0.0 {
        towards
    } else {
        Vector3::x()
    };
    let first = cso_support(a, b, &start);
    let mut simplex = Simplex::new(first);
    let mut v = first.w;
    let mut lower = 0.0f64;
    let mut upper = f64::INFINITY;
    for _ in 0..MAX_ITERATIONS {
        let norm = v.norm();
        upper = upper.min(norm);
        if norm == 0.0 {
            return Bracket::overlap(simplex.witnesses().0);
        }
        let w = cso_support(a, b, &-v);
        lower = lower.max(v.dot(&w.w) / norm);
        if upper - lower <= CYLINDER_DISTANCE_TOLERANCE
            || settled(lower, upper)
            || simplex.contains(&w.w)
        {
            break;
        }
        match simplex.push_and_reduce(w) {
            Some(nearest) => v = nearest,
            None => return Bracket::overlap(simplex.witnesses().0),
        }
    }
    let (on_a, on_b) = simplex.witnesses();
    let mut found = Bracket {
        lower,
        upper: (on_a - on_b).norm(),
        on_a,
        on_b,
    };
    if !found.is_tight() && !settled(found.lower, found.upper) {
        polish(a, b, &mut found);
    }
    found
}

/// The point of the solid cylinder nearest `p`.
fn project(cylinder: &PosedCylinder, p: &Point3<f64>) -> Point3<f64> {
    let w = p - cylinder.base;
    let h = w.dot(&cylinder.axis);
    let radial = w - cylinder.axis * h;
    let norm = radial.norm();
    let radial = if norm > cylinder.radius {
        radial * (cylinder.radius / norm)
    } else {
        radial
    };
    cylinder.base + cylinder.axis * h.clamp(0.0, cylinder.length) + radial
}

/// Outward direction of the mantle through `p` (its offset from the axis).
fn radial(cylinder: &PosedCylinder, p: &Point3<f64>) -> Vector3<f64> {
    let w = p - cylinder.base;
    w - cylinder.axis * w.dot(&cylinder.axis)
}

/// Closes a bracket that GJK left open. Near contact the direction of v, a tiny difference,
/// is poorly determined, and so are the lower bounds it gives; the contact normal is then one
/// of the cylinders' own normals at the witnesses (a face's axis, a mantle's radial direction,
/// the common normal of two mantles) or the witnesses' difference. Each gives a lower bound by
/// the support functions, and its support points, projected onto the other cylinder, give
/// pairs for the upper bound.
fn polish(a: &PosedCylinder, b: &PosedCylinder, found: &mut Bracket) {
    let normals = [
        found.on_a - found.on_b,
        a.axis,
        b.axis,
        a.axis.cross(&b.axis),
        radial(a, &found.on_a),
        radial(b, &found.on_b),
    ];
    for normal in normals {
        let Some(unit) = normal.try_normalize(0.0) else {
            continue;
        };
        for m in [unit, -unit] {
            // m points from B to A: A's lowest point along m, B's highest.
            let x = support(a, &-m);
            let y = support(b, &m);
            found.lower = found.lower.max(m.dot(&(x - y)));
            let near_x = project(b, &x);
            found.offer(x, near_x);
            found.offer(project(a, &near_x), near_x);
            let near_y = project(a, &y);
            found.offer(near_y, y);
            found.offer(near_y, project(b, &near_y));
        }
    }
}

/// Distance between the two solid cylinders, 0 when they overlap; exact to
/// [`CYLINDER_DISTANCE_TOLERANCE`], never above the true distance.
pub fn cylinder_cylinder_distance(a: &PosedCylinder, b: &PosedCylinder) -> f64 {
    bracket(a, b, |_, _| false).lower
}

/// The distance and the closest points (on `a`, on `b`); when the cylinders overlap the
/// points are where GJK found the overlap.
pub fn cylinder_cylinder_closest(
    a: &PosedCylinder,
    b: &PosedCylinder,
) -> (f64, Point3<f64>, Point3<f64>) {
    let found = bracket(a, b, |_, _| false);
    (found.lower, found.on_a, found.on_b)
}

/// The certified bracket [lower, upper] on the distance, iterating only until it is narrower
/// than [`CYLINDER_DISTANCE_TOLERANCE`], its lower end reaches `stop_above` or its upper end
/// falls below `stop_below`. The lower end only grows, so a bracket that stopped early at
/// `stop_above` proves [`cylinder_cylinder_distance`] ≥ `stop_above` too.
pub fn cylinder_cylinder_bounds(
    a: &PosedCylinder,
    b: &PosedCylinder,
    stop_above: f64,
    stop_below: f64,
) -> (f64, f64) {
    let found = bracket(a, b, |lo, hi| lo >= stop_above || hi < stop_below);
    (found.lower, found.upper)
}

/// Whether [`cylinder_cylinder_distance`] is at least `threshold`, deciding as soon as the
/// bracket does.
pub fn cylinders_at_least(a: &PosedCylinder, b: &PosedCylinder, threshold: f64) -> bool {
    cylinder_cylinder_bounds(a, b, threshold, threshold).0 >= threshold
}

/// A lower bound on the cylinders' distance: their capsules' distance (may be negative).
#[inline]
pub fn capsule_lower_bound(a: &PosedCylinder, b: &PosedCylinder) -> f64 {
    segment_distance(a, b) - a.radius - b.radius
}

/// An upper bound on the cylinders' distance: the distance of two capsules inside them (may
/// be negative, where those overlap and so do the cylinders). Where it is below a threshold
/// the cylinders are closer than it, and no GJK bracket need say so.
#[inline]
pub fn inscribed_capsule_distance(a: &PosedCylinder, b: &PosedCylinder) -> f64 {
    capsule_lower_bound(&inscribed_capsule(a), &inscribed_capsule(b))
}

/// The radius ρ = min(r, 0.45 L) of the capsule inside a cylinder of radius r and length L,
/// its segment the axis less ρ at each end, so its caps end at the discs. At most 0.45 L
/// keeps the segment longer than a point, which [`segment_distance`] needs.
#[inline]
pub(in crate::collision) fn inscribed_inset(radius: f64, length: f64) -> f64 {
    radius.min(0.45 * length)
}

/// The capsule inside `c` along its axis (see [`inscribed_inset`]).
#[inline]
fn inscribed_capsule(c: &PosedCylinder) -> PosedCylinder {
    let inset = inscribed_inset(c.radius, c.length);
    PosedCylinder {
        base: c.base + c.axis * inset,
        axis: c.axis,
        length: c.length - 2.0 * inset,
        radius: inset,
    }
}

/// Distance between the two axis segments (Ericson 5.1.9).
fn segment_distance(a: &PosedCylinder, b: &PosedCylinder) -> f64 {
    let d1 = a.axis * a.length;
    let d2 = b.axis * b.length;
    let r = a.base - b.base;
    let (aa, ee, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let c = d1.dot(&r);
    let bb = d1.dot(&d2);
    // Both lengths are positive (robot files require from < to).
    let denom = aa * ee - bb * bb;
    let mut s = if denom > 0.0 {
        ((bb * f - c * ee) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (bb * s + f) / ee;
    if t < 0.0 {
        t = 0.0;
        s = (-c / aa).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((bb - c) / aa).clamp(0.0, 1.0);
    }
    (r + d1 * s - d2 * t).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tilted() -> PosedCylinder {
        PosedCylinder {
            base: Point3::new(0.1, -0.2, 0.3),
            axis: Vector3::new(0.6, -0.48, 0.64),
            length: 0.5,
            radius: 0.2,
        }
    }

    /// Directions along the axis up to rounding: the support point must stay on the end face
    /// (the first projection's noise, scaled to the radius, once pointed out of it).
    #[test]
    fn support_along_the_axis_stays_on_the_end_face() {
        let c = tilted();
        for k in 0..200 {
            let wobble = Vector3::new(1.0, -2.0, 0.5 + k as f64) * (k as f64 * 1e-18);
            let p = support(&c, &(c.axis + wobble));
            let h = (p - c.base).dot(&c.axis);
            assert!((h - c.length).abs() < 1e-15, "{h}");
            assert!(((p - c.base) - c.axis * h).norm() <= c.radius * (1.0 + 1e-15));
        }
    }

    #[test]
    fn a_flat_triangle_is_the_union_of_its_edges() {
        let w = [
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(3.0, 1.0, 0.0),
            Vector3::zeros(),
        ];
        let nearest = nearest_on_triangle(&w, 0, 1, 2);
        assert_eq!(
            (nearest.point, nearest.len),
            (Vector3::new(1.0, 1.0, 0.0), 1)
        );
    }

    #[test]
    fn the_origin_inside_a_tetrahedron_has_its_barycentric_weights() {
        let w = [
            Vector3::new(1.0, 0.0, -0.5),
            Vector3::new(-1.0, 1.0, -0.5),
            Vector3::new(-1.0, -1.0, -0.5),
            Vector3::new(0.0, 0.0, 1.0),
        ];
        let weights = origin_in_tetrahedron(&w).expect("inside");
        let origin: Vector3<f64> = w.iter().zip(weights).map(|(p, t)| p * t).sum();
        assert!(origin.norm() < 1e-15 && (weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let shifted = w.map(|p| p + Vector3::new(0.0, 0.0, 2.0));
        assert_eq!(origin_in_tetrahedron(&shifted), None);
    }
}
