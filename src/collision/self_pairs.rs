//! Which pairs of the robot's own cylinders are checked, and how fast a pair's distance can
//! change when the joints move.
//!
//! Pairs on one frame are one rigid body and never checked. Of the others, the robot's
//! `allowed_pairs` are left out, or without that list every pair closer than the clearance at
//! q = 0 (the cylinders of a joint housing that touch by design).
//!
//! Motion bound. Frame f (1-based, 0 the base) is moved by the joints j < f (0-based), in
//! modified and standard DH alike. For cylinders a on frame fa and b on frame fb > fa, the pose
//! of b seen from a is the product of the link transforms fa+1..fb, so only the joints
//! j in [fa, fb) move one relative to the other. Pick any frame m in [fa, fb] as reference:
//! seen from it, a moves by the joints in [fa, m) and b by those in [m, fb), and a point x
//! turning about joint j's axis at rate |q̇_j| moves at most |q̇_j| dist(x, axis_j). The
//! distance of two moving solids changes no faster than the sum of their points' speeds
//! (move both closest points with their bodies: the distance can grow or shrink by no more),
//! so for a change Δq along a straight edge, with
//!   Ra_j ≥ dist(points of a, axis of joint j) = (chain lengths from frame fa to the frame
//!          whose origin lies on axis j) + a's reach from its frame origin, and
//!   Rb_j ≥ dist(points of b, axis of joint j) (the world's per-cylinder motion radius; 0
//!          for the joint that turns b about its own axis, which leaves the solid in place,
//!          and distances depend on solids only),
//! the pair's distance moves by at most
//!   w_ab = min over m in [fa, fb] of Σ_{j in [fa, m)} |Δq_j| Ra_j + Σ_{j in [m, fb)} |Δq_j| Rb_j
//! per unit of edge parameter. Joints below fa move both together and do not count. The
//! bounds hold for every configuration, so w_ab holds along the whole edge.
//!
//! A joint that turns one of the two cylinders about that cylinder's own axis changes
//! nothing the distance depends on and counts with both radii 0: one whose axis is a's axis
//! in every configuration (it turns everything past a about a solid of revolution's axis, as
//! the first joint turns the arm about the base column's: joint fa, or in standard DH also
//! fa+1 when link fa has neither length nor twist), and one that turns b about b's axis (a
//! joint housing turning on its own joint). A pair all of whose joints are such is still: its
//! distance is the same in every configuration (the shoulder housing and the column).

use super::distance::cylinder_cylinder_distance;
use super::shapes::PosedCylinder;
use crate::robot::lanes::{self, F4};
use crate::robot::{Axis, Convention, Robot};

/// A checked pair and the radii of its motion bound.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct CheckedPair {
    /// 0-based cylinder indices, the lower first.
    pub cylinders: [usize; 2],
    /// The first joint that moves one cylinder relative to the other; the radii cover the
    /// joints from here to the upper frame.
    first_joint: usize,
    /// Ra_j and Rb_j of the module comment for those joints ("a" the cylinder on the lower
    /// frame, "b" the one on the higher).
    lower_radius: Vec<f64>,
    upper_radius: Vec<f64>,
}

impl CheckedPair {
    /// Whether no joint changes the pair's distance (see the module comment).
    pub fn is_still(&self) -> bool {
        self.lower_radius
            .iter()
            .chain(&self.upper_radius)
            .all(|&r| r == 0.0)
    }

    /// The module comment's w_ab for joint changes (or speeds) `delta` (absolute values).
    ///
    /// One pass back for the upper sums of every split and one forward for the lower: the
    /// minimum over splits summed split by split was a fifteenth of a search's time (it runs
    /// for every pair of every edge). The upper sums sit on the stack for chains of fewer than
    /// `ON_STACK` joints.
    pub fn weight(&self, delta: &[f64]) -> f64 {
        let moving = &delta[self.first_joint..self.first_joint + self.upper_radius.len()];
        if moving.len() < ON_STACK {
            self.weight_with(moving, &mut [0.0; ON_STACK][..=moving.len()])
        } else {
            self.weight_with(moving, &mut vec![0.0; moving.len() + 1])
        }
    }

    /// [`Self::weight`] of the moving joints' changes, with `suffix` (one longer) to hold the
    /// upper sums.
    fn weight_with(&self, moving: &[f64], suffix: &mut [f64]) -> f64 {
        let mut by_upper = 0.0;
        suffix[moving.len()] = by_upper;
        for i in (0..moving.len()).rev() {
            by_upper += moving[i] * self.upper_radius[i];
            suffix[i] = by_upper;
        }
        let mut by_lower = 0.0;
        let mut least = suffix[0];
        for (i, (v, r)) in moving.iter().zip(&self.lower_radius).enumerate() {
            by_lower += v * r;
            least = least.min(by_lower + suffix[i + 1]);
        }
        least
    }
}

/// The checked pairs' radii padded to every joint of the chain (0 where a joint does not move
/// the pair), four pairs side by side, so that [`PairRadii::weights`] bounds every pair at once:
/// an edge needs all its pairs' weights, and one call per pair was a thirteenth of a search
/// with the world (perf). The padding changes no bit: a padded joint adds an exact 0 to each
/// sum, and its splits give the value of the first or last split of the pair's own joints.
#[derive(Debug, Clone)]
pub(super) struct PairRadii {
    pairs: usize,
    dof: usize,
    /// `lower[group * dof + joint]`: Ra of that joint for the group's four pairs.
    lower: Vec<F4>,
    upper: Vec<F4>,
}

impl PairRadii {
    pub fn new(pairs: &[CheckedPair], dof: usize) -> Self {
        let padded = |radii: fn(&CheckedPair) -> &[f64]| -> Vec<Vec<f64>> {
            pairs
                .iter()
                .map(|pair| {
                    let mut row = vec![0.0; dof];
                    let own = radii(pair);
                    row[pair.first_joint..pair.first_joint + own.len()].copy_from_slice(own);
                    row
                })
                .collect()
        };
        Self {
            pairs: pairs.len(),
            dof,
            lower: lanes::rows_side_by_side(&padded(|p| &p.lower_radius), dof),
            upper: lanes::rows_side_by_side(&padded(|p| &p.upper_radius), dof),
        }
    }

    /// [`CheckedPair::weight`] of every pair, in order, into `out`, bit for bit.
    pub fn weights(&self, delta: &[f64], out: &mut Vec<f64>) {
        debug_assert_eq!(delta.len(), self.dof);
        out.clear();
        if self.dof == 0 {
            out.resize(self.pairs, 0.0);
            return;
        }
        let (mut on_stack, mut on_heap) = ([F4::default(); ON_STACK + 1], Vec::new());
        let suffix = if self.dof <= ON_STACK {
            &mut on_stack[..=self.dof]
        } else {
            on_heap.resize(self.dof + 1, F4::default());
            &mut on_heap[..]
        };
        for (lower, upper) in self
            .lower
            .chunks_exact(self.dof)
            .zip(self.upper.chunks_exact(self.dof))
        {
            // The upper sums of every split from the last joint back, then the lower sums
            // forward, as `weight_with` adds them (the last entry stays the empty sum).
            let mut by_upper = F4::splat(0.0);
            for j in (0..self.dof).rev() {
                by_upper = by_upper + F4::splat(delta[j]) * upper[j];
                suffix[j] = by_upper;
            }
            let mut by_lower = F4::splat(0.0);
            let mut least = suffix[0];
            for j in 0..self.dof {
                by_lower = by_lower + F4::splat(delta[j]) * lower[j];
                least = least.min(by_lower + suffix[j + 1]);
            }
            out.extend_from_slice(&least.0);
        }
        out.truncate(self.pairs);
    }
}

/// Chains of fewer joints than this (`weight`), or up to this many (`PairRadii`), keep their
/// sums on the stack.
const ON_STACK: usize = 16;

/// The 1-based frame whose origin lies on joint `joint`'s axis (0 is the base).
pub(super) fn axis_frame(convention: Convention, joint: usize) -> usize {
    match convention {
        // Joint j turns frame j+1 about its own z.
        Convention::Modified => joint + 1,
        // Joint j turns about frame j's z (the base's for j = 0).
        Convention::Standard => joint,
    }
}

/// Upper bound on the distance between the origins of frames `from` ≤ `to` (1-based, 0 the
/// base), over every configuration: the lengths of the link translations between them.
pub(super) fn chain_length(robot: &Robot, from: usize, to: usize) -> f64 {
    robot.links[from.min(to)..to]
        .iter()
        .map(|l| l.a.hypot(l.d))
        .sum()
}

/// Whether frames `f` and `g` (1-based, 0 the base) share their z line in every
/// configuration: one frame, or neighbours whose link has neither length nor twist, as the
/// joint between them then only turns about that line and slides along it (exactly, in FK's
/// arithmetic too: a twist of 0 has the sine 0 and the cosine 1).
fn share_z_line(robot: &Robot, f: usize, g: usize) -> bool {
    f == g || {
        let link = &robot.links[f.min(g)];
        f.abs_diff(g) == 1 && link.a == 0.0 && link.alpha == 0.0
    }
}

/// Whether joint `joint`'s axis is the axis of `cylinder` (one on frame `frame`, along
/// `axis`) in every configuration: turning about it leaves the cylinder, as a solid, where it
/// is.
pub(super) fn turns_about_axis_of(robot: &Robot, joint: usize, frame: usize, axis: usize) -> bool {
    axis == Axis::Z.index() && share_z_line(robot, frame, axis_frame(robot.convention, joint))
}

/// Bound on the distance of a cylinder's points from its frame's origin.
pub(super) fn reach(from: f64, to: f64, radius: f64) -> f64 {
    from.abs().max(to.abs()).hypot(radius)
}

/// Pairs on different frames of `robot`, lower index first.
fn pairs_on_different_frames(robot: &Robot) -> impl Iterator<Item = [usize; 2]> + '_ {
    let cylinders = &robot.cylinders;
    (0..cylinders.len()).flat_map(move |a| {
        (a + 1..cylinders.len())
            .filter(move |&b| cylinders[a].frame != cylinders[b].frame)
            .map(move |b| [a, b])
    })
}

/// The pairs on different frames that are not checked: `robot.allowed_pairs` when given,
/// else those closer than `clearance` with the cylinders `at_zero` (posed at q = 0).
pub(super) fn allowed_pairs_at_zero(
    robot: &Robot,
    at_zero: &[PosedCylinder],
    clearance: f64,
) -> Vec<[usize; 2]> {
    let candidates = pairs_on_different_frames(robot);
    match &robot.allowed_pairs {
        Some(list) => candidates
            .filter(|[a, b]| list.iter().any(|p| p == &[*a, *b] || p == &[*b, *a]))
            .collect(),
        None => candidates
            .filter(|&[a, b]| cylinder_cylinder_distance(&at_zero[a], &at_zero[b]) < clearance)
            .collect(),
    }
}

/// Every checked pair of `robot` with its motion-bound radii; `motion_radius[k][j]` bounds
/// the distance of cylinder k's points from joint j's axis (the world's table).
pub(super) fn checked_pairs(
    robot: &Robot,
    motion_radius: &[Vec<f64>],
    allowed: &[[usize; 2]],
) -> Vec<CheckedPair> {
    pairs_on_different_frames(robot)
        .filter(|pair| !allowed.contains(pair))
        .map(|[a, b]| {
            let (lower, upper) = if robot.cylinders[a].frame < robot.cylinders[b].frame {
                (a, b)
            } else {
                (b, a)
            };
            let (low, high) = (&robot.cylinders[lower], &robot.cylinders[upper]);
            let joints = low.frame..high.frame;
            let low_reach = reach(low.from, low.to, low.radius);
            // Joints that leave the distance as it is count with neither radius.
            let counts = |j: usize| {
                !turns_about_axis_of(robot, j, low.frame, low.axis.index())
                    && !turns_about_axis_of(robot, j, high.frame, high.axis.index())
            };
            CheckedPair {
                cylinders: [a, b],
                first_joint: low.frame,
                lower_radius: joints
                    .clone()
                    .map(|j| {
                        let radius =
                            chain_length(robot, low.frame, axis_frame(robot.convention, j))
                                + low_reach;
                        if counts(j) { radius } else { 0.0 }
                    })
                    .collect(),
                upper_radius: joints
                    .map(|j| {
                        if counts(j) {
                            motion_radius[upper][j]
                        } else {
                            0.0
                        }
                    })
                    .collect(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use crate::collision::WorldOptions;
    use crate::robot::Convention;
    use crate::robot::lanes::LANES;
    use crate::scene::{BUILTIN_SCENES, builtin_scene};

    /// On every built-in robot, and the seed's read as standard DH, the tables side by side
    /// give each cylinder's and each pair's own weight bit for bit, rates of 0 included.
    #[test]
    fn the_tables_of_radii_give_each_weight_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut compared = 0;
        for (name, _) in BUILTIN_SCENES {
            let scene = builtin_scene(name).expect("built in");
            let mut standard = scene.robot.clone();
            standard.convention = Convention::Standard;
            for robot in [scene.robot.clone(), standard] {
                let world = crate::collision::CollisionWorld::new(robot, Vec::new(), &[], 0.01)
                    .with_world(WorldOptions::PHYSICAL);
                assert!(
                    world.pairs().len() > LANES,
                    "{name}: more than one group of lanes"
                );
                let mut weights = Vec::new();
                for _ in 0..200 {
                    let rates: Vec<f64> = (0..world.robot().dof())
                        .map(|_| {
                            if rng.random_bool(0.2) {
                                0.0
                            } else {
                                rng.random_range(0.0..2.0)
                            }
                        })
                        .collect();
                    world.cylinder_weights(&rates, &mut weights);
                    assert_eq!(weights.len(), world.cylinder_count());
                    for (k, w) in weights.iter().enumerate() {
                        let mut one = 0.0;
                        for (j, rate) in rates.iter().enumerate() {
                            one += rate * world.motion_radius(k, j);
                        }
                        assert_eq!(w.to_bits(), one.to_bits(), "{name}: cylinder {k}");
                    }
                    world.pair_radii().weights(&rates, &mut weights);
                    assert_eq!(weights.len(), world.pairs().len());
                    for (pair, w) in world.pairs().iter().zip(&weights) {
                        assert_eq!(w.to_bits(), pair.weight(&rates).to_bits(), "{name}");
                        compared += 1;
                    }
                }
            }
        }
        assert!(compared > 10_000, "{compared}");
    }
}
