//! Whether the cylinders cover the links they bound, and stretching them until they do.
//!
//! A link's bone is the polyline the DH transform T(i-1, i) walks from frame i-1's origin to
//! frame i's: modified DH goes `a` along x(i-1), then `d` along z(i) (the joint's axis);
//! standard DH goes `d` along z(i-1) (the joint's axis), then `a` along x(i). A piece on the
//! joint's axis is fixed in both frames; the other piece only in the frame it is written in.
//! A piece counts as covered where it lies inside a cylinder of a frame it is fixed in, so the
//! answer holds in every configuration, not only at the pose it is computed in (q = 0). The
//! covered part of a straight piece inside one cylinder is an interval, found exactly: the
//! axial bounds are linear in the piece's parameter, the radial bound is quadratic.

use nalgebra::{Point3, Vector3};

use crate::robot::{Convention, LinkCylinder, Pose, Robot};

/// Pieces shorter than this are points, and uncovered stretches shorter than this are
/// rounding, metres.
const NEGLIGIBLE: f64 = 1e-6;

/// A stretch of a link's bone that no cylinder of its frames covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uncovered {
    /// The joint whose transform the bone is (1-based, like link frames).
    pub link: usize,
    /// Uncovered length in all, metres.
    pub length: f64,
    /// The first uncovered stretch, as distances along the bone from frame `link - 1`'s
    /// origin, metres.
    pub from: f64,
    pub to: f64,
}

impl Uncovered {
    /// E.g. "link 3: 0.165 m of the bone is outside every cylinder (from 0.435 m to 0.600 m)".
    pub fn describe(&self) -> String {
        format!(
            "link {}: {:.3} m of the bone is outside every cylinder (from {:.3} m to {:.3} m)",
            self.link, self.length, self.from, self.to
        )
    }
}

/// One straight piece of a bone, in world coordinates at q = 0.
struct Piece {
    start: Point3<f64>,
    end: Point3<f64>,
    /// Distance along the bone at `start`.
    offset: f64,
    /// The frames the piece is fixed in (1-based, 0 the base).
    frames: [Option<usize>; 2],
}

/// The straight pieces of link `link`'s bone (1-based), zero-length ones left out.
fn bone(robot: &Robot, frames: &[Pose], link: usize) -> Vec<Piece> {
    let before = *robot.frame_pose(frames, link - 1);
    let after = robot.frame_pose(frames, link);
    let l = &robot.links[link - 1];
    let origin = Point3::from(before.translation.vector);
    let (corner, first_frames, second_frames) = match robot.convention {
        Convention::Modified => (
            before * Point3::new(l.a, 0.0, 0.0),
            [Some(link - 1), None],
            [Some(link - 1), Some(link)],
        ),
        Convention::Standard => (
            before * Point3::new(0.0, 0.0, l.d),
            [Some(link - 1), Some(link)],
            [Some(link), None],
        ),
    };
    let end = Point3::from(after.translation.vector);
    let first = (corner - origin).norm();
    [
        (origin, corner, 0.0, first_frames),
        (corner, end, first, second_frames),
    ]
    .into_iter()
    .filter(|(a, b, _, _)| (b - a).norm() > NEGLIGIBLE)
    .map(|(start, end, offset, frames)| Piece {
        start,
        end,
        offset,
        frames,
    })
    .collect()
}

/// The piece's points (as parameters in [0, 1]) inside `cylinder`, posed by `frame`.
fn covered_interval(piece: &Piece, cylinder: &LinkCylinder, frame: &Pose) -> Option<[f64; 2]> {
    let to_local = frame.inverse();
    let a = to_local * piece.start;
    let d: Vector3<f64> = to_local * (piece.end - piece.start);
    let k = cylinder.axis.index();
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    // Axial: from <= a_k + t d_k <= to.
    if d[k].abs() > 1e-15 {
        let (t1, t2) = ((cylinder.from - a[k]) / d[k], (cylinder.to - a[k]) / d[k]);
        lo = lo.max(t1.min(t2));
        hi = hi.min(t1.max(t2));
    } else if a[k] < cylinder.from || a[k] > cylinder.to {
        return None;
    }
    // Radial: |a_⊥ + t d_⊥|² <= r², a quadratic α t² + β t + γ <= 0 with α >= 0.
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let alpha = d[i] * d[i] + d[j] * d[j];
    let beta = 2.0 * (a[i] * d[i] + a[j] * d[j]);
    let gamma = a[i] * a[i] + a[j] * a[j] - cylinder.radius * cylinder.radius;
    if alpha > 1e-15 {
        let disc = beta * beta - 4.0 * alpha * gamma;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        lo = lo.max((-beta - root) / (2.0 * alpha));
        hi = hi.min((-beta + root) / (2.0 * alpha));
    } else if gamma > 0.0 {
        return None;
    }
    (hi > lo).then_some([lo, hi])
}

/// The parts of [0, 1] no interval covers, in order.
fn gaps(mut covered: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    covered.sort_by(|x, y| x[0].total_cmp(&y[0]));
    let mut reached = 0.0f64;
    let mut out = Vec::new();
    for [lo, hi] in covered {
        if lo > reached {
            out.push([reached, lo]);
        }
        reached = reached.max(hi);
    }
    if reached < 1.0 {
        out.push([reached, 1.0]);
    }
    out
}

/// The uncovered parts of `piece`, as parameters in [0, 1].
fn piece_gaps(robot: &Robot, frames: &[Pose], piece: &Piece) -> Vec<[f64; 2]> {
    let covered = robot
        .cylinders
        .iter()
        .filter(|c| piece.frames.contains(&Some(c.frame)))
        .filter_map(|c| covered_interval(piece, c, robot.frame_pose(frames, c.frame)))
        .collect();
    let length = (piece.end - piece.start).norm();
    gaps(covered)
        .into_iter()
        .filter(|[lo, hi]| (hi - lo) * length > NEGLIGIBLE)
        .collect()
}

/// The links whose bones are not inside their cylinders, in link order.
pub fn uncovered_links(robot: &Robot) -> Vec<Uncovered> {
    let frames = robot.fk(&vec![0.0; robot.dof()]);
    (1..=robot.dof())
        .filter_map(|link| {
            let stretches: Vec<[f64; 2]> = bone(robot, &frames, link)
                .iter()
                .flat_map(|piece| {
                    let length = (piece.end - piece.start).norm();
                    piece_gaps(robot, &frames, piece)
                        .into_iter()
                        .map(move |[lo, hi]| {
                            [piece.offset + lo * length, piece.offset + hi * length]
                        })
                })
                .collect();
            let first = stretches.first()?;
            Some(Uncovered {
                link,
                length: stretches.iter().map(|[lo, hi]| hi - lo).sum(),
                from: first[0],
                to: first[1],
            })
        })
        .collect()
}

/// Stretches cylinders along their links until every bone is covered, where it can: an
/// uncovered piece is taken by the first cylinder of a frame it is fixed in whose axis runs
/// along it within the radius, and that cylinder's span grows to the piece's ends (it never
/// shrinks). Returns the links left uncovered (no cylinder runs along some piece of theirs).
pub fn fit_cylinders_to_links(robot: &mut Robot) -> Vec<Uncovered> {
    let frames = robot.fk(&vec![0.0; robot.dof()]);
    for link in 1..=robot.dof() {
        for piece in bone(robot, &frames, link) {
            if piece_gaps(robot, &frames, &piece).is_empty() {
                continue;
            }
            let local = |c: &LinkCylinder| {
                let to_local = robot.frame_pose(&frames, c.frame).inverse();
                [to_local * piece.start, to_local * piece.end]
            };
            let holder = robot.cylinders.iter().position(|c| {
                let k = c.axis.index();
                let radial = |p: &Point3<f64>| p[(k + 1) % 3].hypot(p[(k + 2) % 3]);
                piece.frames.contains(&Some(c.frame))
                    && local(c).iter().all(|p| radial(p) <= c.radius)
            });
            if let Some(index) = holder {
                let ends = local(&robot.cylinders[index]);
                let cylinder = &mut robot.cylinders[index];
                let k = cylinder.axis.index();
                for p in ends {
                    cylinder.from = cylinder.from.min(p[k]);
                    cylinder.to = cylinder.to.max(p[k]);
                }
            }
        }
    }
    uncovered_links(robot)
}
