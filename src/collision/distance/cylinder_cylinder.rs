//! Solid cylinder ↔ solid cylinder: GJK (Gilbert, Johnson & Keerthi) on the two exact support
//! maps, in f64, with a certified gap.
//!
//! Every iterate brackets the distance d of the Minkowski difference C = A − B from the origin:
//! the simplex's point v nearest the origin lies in C, so d ≤ |v|; the support point w of C
//! in direction −v minimises v̂·x over C, so d ≥ v̂·w. Iteration stops when the bracket is
//! narrower than [`CYLINDER_DISTANCE_TOLERANCE`]; the reported distance is the lower end, so it
//! never overstates the clearance. parry3d's GJK is f32 and stops at a relative gap of about
//! 1e-3, too loose for a distance exact to 1e-6 m.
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
    let radial = n - cylinder.axis * along;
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
        }
    }

    fn contains(&self, w: &Vector3<f64>) -> bool {
        self.vertices[..self.len].iter().any(|v| v.w == *w)
    }

    /// Adds `vertex` and reduces the simplex to the face carrying its point nearest the origin,
    /// which it returns; `None` when the origin lies inside the tetrahedron (the shapes overlap).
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
                if origin_inside_tetrahedron(&w) {
                    return None;
                }
                // Outside (or flat): the nearest point is on one of the faces.
                [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]
                    .iter()
                    .map(|&(i, j, k)| nearest_on_triangle(&w, i, j, k))
                    .reduce(nearer)
                    .expect("four faces")
            }
        };
        let old = self.vertices;
        for (slot, &(index, weight)) in nearest.support[..nearest.len].iter().enumerate() {
            self.vertices[slot] = old[index];
            self.weights[slot] = weight;
        }
        self.len = nearest.len;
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

/// True when the origin lies in the tetrahedron (barycentric coordinates by Cramer's rule);
/// false for a flat one, whose hull its faces cover.
fn origin_inside_tetrahedron(w: &[Vector3<f64>; 4]) -> bool {
    let (e1, e2, e3) = (w[1] - w[0], w[2] - w[0], w[3] - w[0]);
    let det = e1.dot(&e2.cross(&e3));
    let scale = e1.norm() * e2.norm() * e3.norm();
    if det.abs() <= 1e-12 * scale {
        return false;
    }
    let p = -w[0];
    let b1 = p.dot(&e2.cross(&e3)) / det;
    let b2 = e1.dot(&p.cross(&e3)) / det;
    let b3 = e1.dot(&e2.cross(&p)) / det;
    b1 >= 0.0 && b2 >= 0.0 && b3 >= 0.0 && b1 + b2 + b3 <= 1.0
}

/// The certified bracket [lower, upper] on the distance of two solid cylinders, and the simplex
/// it came from. Iteration also stops as soon as `settled(lower, upper)` holds.
fn bracket(
    a: &PosedCylinder,
    b: &PosedCylinder,
    settled: impl Fn(f64, f64) -> bool,
) -> (f64, f64, Simplex) {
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
            return (0.0, 0.0, simplex);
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
            None => return (0.0, 0.0, simplex),
        }
    }
    (lower, upper, simplex)
}

/// Distance between the two solid cylinders, 0 when they overlap; exact to
/// [`CYLINDER_DISTANCE_TOLERANCE`], never above the true distance.
pub fn cylinder_cylinder_distance(a: &PosedCylinder, b: &PosedCylinder) -> f64 {
    bracket(a, b, |_, _| false).0
}

/// The distance and the closest points (on `a`, on `b`); when the cylinders overlap the
/// points are where GJK found the overlap.
pub fn cylinder_cylinder_closest(
    a: &PosedCylinder,
    b: &PosedCylinder,
) -> (f64, Point3<f64>, Point3<f64>) {
    let (lower, _, simplex) = bracket(a, b, |_, _| false);
    let (on_a, on_b) = simplex.witnesses();
    (lower, on_a, on_b)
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
    let (lower, upper, _) = bracket(a, b, |lo, hi| lo >= stop_above || hi < stop_below);
    (lower, upper)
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
