//! Free radii of four configurations at once: the edge proof's hot path in f64 lanes.
//!
//! FK, the cylinders' poses, the obstacle and floor distances and the self pairs' sphere and
//! capsule screens run side by side for the four configurations (VAMP's lanes across
//! configurations; AVX2 chosen at run time, the same code and the same bits without it). A
//! lane measures what `free_radius` measures, with the same lower bounds, and only the GJK
//! bracket of a pair whose capsules come closer than the clearance runs one lane at a time.
//! A lane that collides says what hit ([`LaneHit`]); the contact a caller reports is then
//! measured by the reference functions on that lane's poses ([`CollisionWorld::lane_contact`]).
//!
//! The lanes' sums run in another order than the reference's, so a radius differs from it by
//! rounding (≈1e-15 m of margin), the same slack the cover already allows.

use nalgebra::{Point3, Vector3};

use super::contact::{Contact, SelfDistance};
use super::distance::{cylinder_cylinder_bounds, cylinder_cylinder_distance, inscribed_inset};
use super::shapes::{Obstacle, PosedCylinder};
use super::world::{CollisionWorld, CylinderSlot};
use crate::robot::lanes::{self, F4, LANES, LanePose, V4};

/// A robot cylinder in each lane: the first disc's centre, the unit axis and the bounding
/// sphere's centre.
#[derive(Debug, Clone, Copy, Default)]
struct LaneCylinder {
    base: V4,
    axis: V4,
    centre: V4,
}

/// Why a lane may come closer than the clearance: a cylinder against the static world, or a
/// checked self pair (its index); [`CollisionWorld::lane_contact`] measures the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum LaneHit {
    Static(usize),
    Pair(usize),
}

/// What one batch measures: four configurations (`q[j]`: joint j in each lane), how far each
/// lane's radius is needed, and the edge's cylinder and pair weights.
#[derive(Debug, Clone, Copy)]
pub(super) struct BatchInput<'a> {
    pub q: &'a [F4],
    pub need: F4,
    pub weights: &'a [f64],
    pub pair_weights: &'a [f64],
    /// Stop at the first cylinder or pair that makes any lane collide: the lanes found
    /// colliding by then say what hit, and every other lane gets radius 0, which covers
    /// nothing and so is sound. For an edge proof, which ends at any collision.
    pub first_hit_ends: bool,
}

/// Configurations [`CollisionWorld::are_free`] checks at once.
pub const BATCH: usize = LANES;

/// Reusable buffers for the batch ([`CollisionWorld::are_free`]), one per thread.
#[derive(Debug, Clone, Default)]
pub struct BatchScratch {
    frames: Vec<LanePose>,
    cylinders: Vec<LaneCylinder>,
    /// [`CollisionWorld::are_free`]'s configurations, joint by joint in lanes.
    lane_q: Vec<F4>,
    /// Zero weights for [`CollisionWorld::are_free`]: no motion, so no radius to measure.
    zeros: Vec<f64>,
}

impl CollisionWorld {
    /// [`Self::is_free`] of four configurations at once, lane by lane: the batch with zero
    /// weights, which measures nothing beyond the clearance. The decisions are `is_free`'s
    /// but for rounding (≈1e-15 m) of a distance within that much of the clearance.
    pub fn are_free(&self, configs: [&[f64]; BATCH], scratch: &mut BatchScratch) -> [bool; BATCH] {
        let dof = self.robot().dof();
        let mut lane_q = std::mem::take(&mut scratch.lane_q);
        lane_q.clear();
        lane_q.extend((0..dof).map(|joint| F4(configs.map(|q| q[joint]))));
        let mut zeros = std::mem::take(&mut scratch.zeros);
        zeros.resize(self.cylinder_count().max(self.pairs().len()), 0.0);
        let input = BatchInput {
            q: &lane_q,
            need: F4::splat(0.0),
            weights: &zeros[..self.cylinder_count()],
            pair_weights: &zeros[..self.pairs().len()],
            first_hit_ends: false,
        };
        let radii = self.batch_radii(input, scratch);
        (scratch.lane_q, scratch.zeros) = (lane_q, zeros);
        radii.map(|r| r.is_ok())
    }

    /// `free_radius` of the input's four configurations, each up to its lane of `need`: the
    /// radius of a lane that keeps the clearance, what hit one that does not. With
    /// `first_hit_ends`, once a lane has hit, `Ok(0.0)` of another says nothing of whether it
    /// is free: only that its radius covers nothing.
    pub(super) fn batch_radii(
        &self,
        input: BatchInput,
        scratch: &mut BatchScratch,
    ) -> [Result<f64, LaneHit>; LANES] {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, the one feature the function is compiled for.
            return unsafe { self.batch_radii_avx2(input, scratch) };
        }
        // SAFETY: without AVX2 the lanes need nothing of the CPU.
        unsafe { self.batch_radii_lanes::<false>(input, scratch) }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn batch_radii_avx2(
        &self,
        input: BatchInput,
        scratch: &mut BatchScratch,
    ) -> [Result<f64, LaneHit>; LANES] {
        // SAFETY: this function runs only where the CPU has AVX2 (`batch_radii` checks).
        unsafe { self.batch_radii_lanes::<true>(input, scratch) }
    }

    /// The batch; with `AVX2` the sphere screens use AVX2 instructions directly
    /// (`lanes::shorter_mask`), inlined into [`Self::batch_radii_avx2`]. Without it, whatever
    /// the CPU has, for the tests that hold the two to the same bits.
    ///
    /// # Safety
    /// With `AVX2` the CPU must have AVX2.
    #[inline(always)]
    pub(super) unsafe fn batch_radii_lanes<const AVX2: bool>(
        &self,
        input: BatchInput,
        scratch: &mut BatchScratch,
    ) -> [Result<f64, LaneHit>; LANES] {
        let BatchInput {
            q,
            need,
            weights,
            pair_weights,
            first_hit_ends,
        } = input;
        let clearance = F4::splat(self.clearance());
        self.pose_lanes(q, scratch);
        let mut collides = [false; LANES];
        // Per lane, the first cylinder closer than the clearance, as `static_margins` reports
        // it with a radius to measure (in the same order, distal first).
        let mut first_static: [Option<usize>; LANES] = [None; LANES];
        let mut radius = need;
        let floor = self.options().floor;
        // The distal cylinders first: they move fastest, so the radius falls soonest.
        for (k, (cylinder, slot)) in scratch.cylinders.iter().zip(self.slots()).enumerate().rev() {
            let w = weights[k];
            // Obstacles farther than this are not measured: they cannot lower the radius so
            // far. It is below 0 only in a lane that already collides, and the limit stays at
            // least the clearance, so a negative margin always has a contact behind it.
            let mut nearest = clearance + radius.max(F4::splat(0.0)) * F4::splat(w);
            match self.fixed_nearest(k) {
                Some(fixed) => {
                    if let Some(pair) = fixed {
                        nearest = nearest.min(F4::splat(pair.distance));
                    }
                }
                None => {
                    let reach = F4::splat(slot.bounding_radius);
                    for (_, obstacle) in self.active_obstacles() {
                        let Obstacle::Ball(ball) = obstacle;
                        let centre = lanes::splat_point(ball.center);
                        let offset = lanes::sub(centre, cylinder.centre);
                        let bound = nearest + reach + F4::splat(ball.radius);
                        // One test for the four lanes, without a branch per lane.
                        // SAFETY: this function's own contract.
                        if unsafe { lanes::shorter_mask::<AVX2>(offset, bound) } == 0 {
                            continue;
                        }
                        let distance =
                            ball_distance(cylinder, slot.length, slot.radius, centre, ball.radius);
                        nearest = nearest.min(distance);
                    }
                }
            }
            if let Some(z) = floor
                && !slot.is_static()
            {
                nearest = nearest.min(floor_height(cylinder, slot.length, slot.radius, z));
            }
            let margin = nearest - clearance;
            if margin.least() < 0.0 {
                for (lane, m) in margin.0.into_iter().enumerate() {
                    if m < 0.0 && first_static[lane].is_none() {
                        first_static[lane] = Some(k);
                        collides[lane] = true;
                    }
                }
                if first_hit_ends {
                    return first_static
                        .map(|hit| hit.map_or(Ok(0.0), |k| Err(LaneHit::Static(k))));
                }
            }
            if w > 0.0 {
                radius = radius.min(margin / F4::splat(w));
            }
        }
        let mut first_pair: [Option<usize>; LANES] = [None; LANES];
        for (index, (pair, &w)) in self.pairs().iter().zip(pair_weights).enumerate() {
            let [a, b] = pair.cylinders;
            let (ca, cb) = (&scratch.cylinders[a], &scratch.cylinders[b]);
            let (slot_a, slot_b) = (&self.slots()[a], &self.slots()[b]);
            // Past this distance the pair neither collides nor shortens the radius.
            let enough = clearance
                + if w > 0.0 {
                    radius * F4::splat(w)
                } else {
                    F4::splat(0.0)
                };
            let apart = enough + F4::splat(slot_a.bounding_radius + slot_b.bounding_radius);
            let offset = lanes::sub(ca.centre, cb.centre);
            // SAFETY: this function's own contract.
            let near = unsafe { lanes::shorter_mask::<AVX2>(offset, apart) };
            if near == 0 {
                continue;
            }
            let far = [0, 1, 2, 3].map(|lane| near & (1 << lane) == 0);
            let capsule = segment_distance(ca, slot_a.length, cb, slot_b.length)
                - F4::splat(slot_a.radius + slot_b.radius);
            // Read only in the lanes that are not far.
            let mut margin = capsule - clearance;
            // A lane that already collides has its contact.
            let open = [0, 1, 2, 3]
                .map(|lane| !(far[lane] || collides[lane] || capsule.0[lane] >= self.clearance()));
            // Where the capsules inside the cylinders come within the clearance, so do the
            // cylinders: no bracket needed.
            let inscribed = if open.contains(&true) {
                inscribed_capsule_distance(ca, slot_a, cb, slot_b).max(F4::splat(0.0))
            } else {
                F4::splat(f64::INFINITY)
            };
            for lane in (0..LANES).filter(|&lane| open[lane]) {
                if inscribed.0[lane] < self.clearance() {
                    collides[lane] = true;
                    first_pair[lane] = Some(index);
                    if first_hit_ends {
                        break;
                    }
                    continue;
                }
                let (pa, pb) = (
                    posed(ca, lane, slot_a.length, slot_a.radius),
                    posed(cb, lane, slot_b.length, slot_b.radius),
                );
                let (lower, _) =
                    cylinder_cylinder_bounds(&pa, &pb, enough.0[lane], self.clearance());
                if lower < self.clearance() {
                    collides[lane] = true;
                    first_pair[lane] = Some(index);
                    if first_hit_ends {
                        break;
                    }
                }
                margin.0[lane] = lower - self.clearance();
            }
            if first_hit_ends && collides.contains(&true) {
                break;
            }
            if w > 0.0 {
                radius = F4::select(far, radius, radius.min(margin / F4::splat(w)));
            }
        }
        let verdict = |lane: usize| match (first_static[lane], first_pair[lane]) {
            _ if first_hit_ends && collides.contains(&true) && !collides[lane] => Ok(0.0),
            (Some(k), _) => Err(LaneHit::Static(k)),
            (None, Some(index)) => Err(LaneHit::Pair(index)),
            (None, None) => Ok(radius.0[lane]),
        };
        [verdict(0), verdict(1), verdict(2), verdict(3)]
    }

    /// The contact behind lane `lane`'s hit in the last batch `scratch` holds, measured one
    /// lane at a time by the reference's functions on the lane's poses (only the contact a
    /// caller reports is measured). `None` only for a cylinder against a world with neither
    /// obstacles nor floor, where no static margin is below 0.
    pub(super) fn lane_contact(
        &self,
        hit: LaneHit,
        lane: usize,
        scratch: &BatchScratch,
    ) -> Option<Contact> {
        let cylinder = |c: usize| {
            let slot = &self.slots()[c];
            posed(&scratch.cylinders[c], lane, slot.length, slot.radius)
        };
        match hit {
            // Measured all the way: its nearest obstacle or the floor, as `static_margins`
            // reports it.
            LaneHit::Static(k) => self.static_margin(k, &cylinder(k), f64::INFINITY).1,
            LaneHit::Pair(index) => {
                let [a, b] = self.pairs()[index].cylinders;
                Some(Contact::SelfPair(SelfDistance {
                    cylinders: [a, b],
                    distance: cylinder_cylinder_distance(&cylinder(a), &cylinder(b)),
                }))
            }
        }
    }

    /// Every cylinder posed in each lane into `scratch.cylinders`.
    #[inline(always)]
    fn pose_lanes(&self, q: &[F4], scratch: &mut BatchScratch) {
        let robot = self.robot();
        scratch.frames.resize(robot.dof(), LanePose::default());
        let base = LanePose::splat(&robot.base);
        robot.fk_lanes(&base, self.twists(), q, &mut scratch.frames);
        scratch
            .cylinders
            .resize(self.cylinder_count(), LaneCylinder::default());
        for (slot, cylinder) in self.slots().iter().zip(&mut scratch.cylinders) {
            let frame = match slot.frame {
                0 => &base,
                f => &scratch.frames[f - 1],
            };
            // Field by field, in place: a pushed cylinder was copied whole.
            cylinder.axis = frame.column(slot.axis);
            cylinder.base = lanes::add(
                frame.translation,
                lanes::scale(cylinder.axis, F4::splat(slot.from)),
            );
            cylinder.centre = lanes::add(
                cylinder.base,
                lanes::scale(cylinder.axis, F4::splat(0.5 * slot.length)),
            );
        }
    }
}

/// `cylinder_ball_distance` in lanes: the axial and radial excess of the ball's centre over
/// the solid cylinder, their norm, less the ball's radius, at least 0.
#[inline(always)]
fn ball_distance(cylinder: &LaneCylinder, length: f64, radius: f64, centre: V4, ball: f64) -> F4 {
    let zero = F4::splat(0.0);
    let w = lanes::sub(centre, cylinder.base);
    let h = lanes::dot(w, cylinder.axis);
    let across = lanes::sub(w, lanes::scale(cylinder.axis, h));
    let radial = lanes::dot(across, across).sqrt();
    let axial_excess = (-h).max(h - F4::splat(length)).max(zero);
    let radial_excess = (radial - F4::splat(radius)).max(zero);
    ((axial_excess * axial_excess + radial_excess * radial_excess).sqrt() - F4::splat(ball))
        .max(zero)
}

/// `cylinder_floor_height` in lanes: the lower disc's lowest rim point above z = `floor`.
#[inline(always)]
fn floor_height(cylinder: &LaneCylinder, length: f64, radius: f64, floor: f64) -> F4 {
    let [x, y, z] = cylinder.axis;
    let top = cylinder.base[2] + z * F4::splat(length);
    let lowest = cylinder.base[2].min(top) - F4::splat(radius) * (x * x + y * y).sqrt();
    lowest - F4::splat(floor)
}

/// The distance between two cylinders' axis segments in lanes, as the reference's
/// `segment_distance` (Ericson 5.1.9) with its branches as selects.
#[inline(always)]
fn segment_distance(a: &LaneCylinder, length_a: f64, b: &LaneCylinder, length_b: f64) -> F4 {
    let zero = F4::splat(0.0);
    let d1 = lanes::scale(a.axis, F4::splat(length_a));
    let d2 = lanes::scale(b.axis, F4::splat(length_b));
    let r = lanes::sub(a.base, b.base);
    let (aa, ee, f) = (lanes::dot(d1, d1), lanes::dot(d2, d2), lanes::dot(d2, r));
    let c = lanes::dot(d1, r);
    let bb = lanes::dot(d1, d2);
    let denom = aa * ee - bb * bb;
    let s = F4::select(denom.gt(zero), ((bb * f - c * ee) / denom).clamp01(), zero);
    let t = (bb * s + f) / ee;
    let (below, above) = (t.lt(zero), t.gt(F4::splat(1.0)));
    let s = F4::select(
        below,
        (-c / aa).clamp01(),
        F4::select(above, ((bb - c) / aa).clamp01(), s),
    );
    let t = F4::select(below, zero, F4::select(above, F4::splat(1.0), t));
    let gap = lanes::sub(lanes::add(r, lanes::scale(d1, s)), lanes::scale(d2, t));
    lanes::dot(gap, gap).sqrt()
}

/// `inscribed_capsule_distance` in lanes: the capsules inside the two cylinders.
#[inline(always)]
fn inscribed_capsule_distance(
    a: &LaneCylinder,
    slot_a: &CylinderSlot,
    b: &LaneCylinder,
    slot_b: &CylinderSlot,
) -> F4 {
    let inner = |c: &LaneCylinder, slot: &CylinderSlot| {
        let inset = inscribed_inset(slot.radius, slot.length);
        let cylinder = LaneCylinder {
            base: lanes::add(c.base, lanes::scale(c.axis, F4::splat(inset))),
            ..*c
        };
        (cylinder, slot.length - 2.0 * inset, inset)
    };
    let ((ia, length_a, inset_a), (ib, length_b, inset_b)) = (inner(a, slot_a), inner(b, slot_b));
    segment_distance(&ia, length_a, &ib, length_b) - F4::splat(inset_a + inset_b)
}

/// Lane `lane` of a lane cylinder as a posed cylinder, for the one-lane GJK bracket.
fn posed(cylinder: &LaneCylinder, lane: usize, length: f64, radius: f64) -> PosedCylinder {
    let at = |v: V4| [v[0].0[lane], v[1].0[lane], v[2].0[lane]];
    PosedCylinder {
        base: Point3::from(at(cylinder.base)),
        axis: Vector3::from(at(cylinder.axis)),
        length,
        radius,
    }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::collision::{Scratch, WorldOptions};
    use crate::scene::{BUILTIN_SCENES, builtin_scene};

    /// Random configurations on every built-in scene, with the physical world and balls only:
    /// each lane of `are_free` decides as `is_free` does; both decisions are common, and so are
    /// configurations that only the floor or the arm itself blocks.
    #[test]
    fn the_batched_check_decides_as_is_free() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let (mut seen, mut blocked_by_the_world) = ([0; 2], 0);
        for (name, _) in BUILTIN_SCENES {
            let scene = builtin_scene(name).expect("built in");
            let balls_only = scene.collision_world().with_world(WorldOptions::BALLS_ONLY);
            for options in [WorldOptions::PHYSICAL, WorldOptions::BALLS_ONLY] {
                let world = scene.collision_world().with_world(options);
                let limits = world.robot().limits();
                let (mut scratch, mut batch) = (Scratch::default(), BatchScratch::default());
                for _ in 0..500 {
                    let configs = [(); BATCH].map(|_| {
                        limits
                            .iter()
                            .map(|[lo, hi]| rng.random_range(*lo..*hi))
                            .collect::<Vec<f64>>()
                    });
                    let found = world.are_free(configs.each_ref().map(Vec::as_slice), &mut batch);
                    for (config, free) in configs.iter().zip(found) {
                        assert_eq!(
                            free,
                            world.is_free(config, &mut scratch),
                            "{name}: {config:?}"
                        );
                        seen[usize::from(free)] += 1;
                        if !free && balls_only.is_free(config, &mut scratch) {
                            blocked_by_the_world += 1;
                        }
                    }
                }
            }
        }
        assert!(seen.iter().all(|&n| n > 2000), "colliding, free: {seen:?}");
        assert!(blocked_by_the_world > 500, "{blocked_by_the_world}");
    }
}
