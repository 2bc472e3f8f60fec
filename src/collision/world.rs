//! The robot's cylinder model and what it must avoid: obstacles, and optionally the floor and
//! its own cylinders.

use nalgebra::Point3;

use super::contact::{PairDistance, SelfDistance};
use super::distance::cylinder_cylinder_distance;
use super::self_pairs::{
    self, CheckedPair, PairRadii, axis_frame, chain_length, reach, turns_about_axis_of,
};
use super::shapes::{Ball, Obstacle, PosedCylinder, enclosing_radius};
use crate::robot::lanes::{self, F4};
use crate::robot::{Pose, Robot};

/// What besides the obstacles the robot must keep the clearance from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldOptions {
    /// Height of the floor plane z = floor_z; `None`: no floor.
    pub floor: Option<f64>,
    /// Whether the robot's own cylinders (the base column included) are checked pairwise.
    pub self_collision: bool,
}

impl WorldOptions {
    /// The seed's model: the balls and nothing else.
    pub const BALLS_ONLY: WorldOptions = WorldOptions {
        floor: None,
        self_collision: false,
    };
    /// A physical world: the floor at z = 0 and self-collision (the scenes' default).
    pub const PHYSICAL: WorldOptions = WorldOptions {
        floor: Some(0.0),
        self_collision: true,
    };
}

/// A cylinder of the robot file, resolved against the chain.
#[derive(Debug, Clone, Copy)]
pub(super) struct CylinderSlot {
    /// 1-based frame; 0 is the static base.
    pub frame: usize,
    pub axis: usize,
    pub from: f64,
    pub length: f64,
    pub radius: f64,
    /// The radius of the smallest sphere enclosing the cylinder (see
    /// [`PosedCylinder::bounding_sphere`]), kept: a root per cylinder and check otherwise.
    pub bounding_radius: f64,
}

impl CylinderSlot {
    /// On the base: no joint moves it, and it stands on the floor rather than avoiding it.
    pub fn is_static(&self) -> bool {
        self.frame == 0
    }
}

/// Reusable buffers for the hot path, one per thread.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    frames: Vec<Pose>,
    pub(super) cylinders: Vec<PosedCylinder>,
    /// The posed cylinders' bounding spheres, where a check screens pairs with them.
    pub(super) spheres: Vec<(Point3<f64>, f64)>,
}

/// A robot, its cylinders, the obstacles it must avoid and the clearance; with
/// [`CollisionWorld::with_world`] also the floor and its own cylinders.
#[derive(Debug, Clone)]
pub struct CollisionWorld {
    robot: Robot,
    /// The robot's [`Robot::twist_sin_cos`], for every check's FK.
    twists: Vec<(f64, f64)>,
    slots: Vec<CylinderSlot>,
    obstacles: Vec<Obstacle>,
    /// The obstacles that are checked (the touched target is left out) with their indices
    /// into `obstacles`: copies side by side, so the hot loops read them without indirection.
    active: Vec<(usize, Obstacle)>,
    /// Per cylinder that no joint moves (all its motion radii 0: those on the base, and a
    /// housing on the first joint's own axis, whose pose FK gives bit for bit the same at
    /// every configuration; see `self_pairs::turns_about_axis_of`), its nearest active
    /// obstacle, found once (`Some(None)` without obstacles); `None` for the cylinders that
    /// move.
    fixed_nearest: Vec<Option<Option<PairDistance>>>,
    clearance: f64,
    /// `motion_radius[k][j]`: bound on how far any point of cylinder k can be from joint j's
    /// axis, for every configuration, so a change dq of joint j moves the solid (as a set) by
    /// at most |dq| times that; 0 where joint j does not move the solid (see `motion_radii`:
    /// a housing's points turn about its own axis, the solid stays).
    motion_radius: Vec<Vec<f64>>,
    /// The same radii four cylinders side by side, `[group * dof + joint]`, for every edge's
    /// cylinder weights ([`Self::cylinder_weights`]).
    motion_lanes: Vec<F4>,
    options: WorldOptions,
    /// The robot's pairs that are not checked (derived or from the robot file).
    allowed: Vec<[usize; 2]>,
    /// Every checked self pair (lower index first), for the exact reports; empty when
    /// self-collision is off.
    checked: Vec<[usize; 2]>,
    /// The checked pairs that the hot path measures: all but the still ones that keep the
    /// clearance.
    pairs: Vec<CheckedPair>,
    /// The checked pairs whose distance no joint changes (see `self_pairs`) and that keep the
    /// clearance, with that distance, measured once: they can never collide, and one of them
    /// (the shoulder housing over the column, whose capsules touch) had run the cylinders'
    /// GJK in every check.
    still_pairs: Vec<SelfDistance>,
    /// Their motion-bound radii side by side, for every edge's pair weights.
    pair_radii: PairRadii,
}

impl CollisionWorld {
    /// The seed's balls-only model. `ignored` lists obstacle indices left out of every check.
    pub fn new(robot: Robot, obstacles: Vec<Obstacle>, ignored: &[usize], clearance: f64) -> Self {
        let slots: Vec<CylinderSlot> = robot
            .cylinders
            .iter()
            .map(|c| CylinderSlot {
                frame: c.frame,
                axis: c.axis.index(),
                from: c.from,
                length: c.to - c.from,
                radius: c.radius,
                bounding_radius: enclosing_radius(c.to - c.from, c.radius),
            })
            .collect();
        let active = active_obstacles(&obstacles, ignored);
        let motion_radius: Vec<Vec<f64>> = slots.iter().map(|s| motion_radii(&robot, s)).collect();
        let motion_lanes = lanes::rows_side_by_side(&motion_radius, robot.dof());
        // No checked pairs until `with_world` asks for self-collision.
        let pair_radii = PairRadii::new(&[], robot.dof());
        let mut world = Self {
            fixed_nearest: Vec::new(),
            twists: robot.twist_sin_cos(),
            robot,
            slots,
            obstacles,
            active,
            clearance,
            motion_radius,
            motion_lanes,
            options: WorldOptions::BALLS_ONLY,
            allowed: Vec::new(),
            checked: Vec::new(),
            pairs: Vec::new(),
            still_pairs: Vec::new(),
            pair_radii,
        };
        world.fixed_nearest = world.nearest_to_fixed();
        world
    }

    /// The same world with the floor and self-collision set by `options`.
    pub fn with_world(mut self, options: WorldOptions) -> Self {
        self.options = options;
        self.allowed.clear();
        self.checked.clear();
        self.pairs.clear();
        self.still_pairs.clear();
        if options.self_collision {
            let at_zero = self.cylinders_at_zero();
            self.allowed = self_pairs::allowed_pairs_at_zero(&self.robot, &at_zero, self.clearance);
            for pair in self_pairs::checked_pairs(&self.robot, &self.motion_radius, &self.allowed) {
                self.checked.push(pair.cylinders);
                // A still pair's distance at q = 0 is its distance everywhere.
                let still = pair.is_still().then(|| {
                    let [a, b] = pair.cylinders;
                    cylinder_cylinder_distance(&at_zero[a], &at_zero[b])
                });
                match still {
                    Some(distance) if distance >= self.clearance => {
                        self.still_pairs.push(SelfDistance {
                            cylinders: pair.cylinders,
                            distance,
                        })
                    }
                    _ => self.pairs.push(pair),
                }
            }
        }
        self.pair_radii = PairRadii::new(&self.pairs, self.robot.dof());
        self
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    pub fn options(&self) -> WorldOptions {
        self.options
    }

    pub fn cylinder_count(&self) -> usize {
        self.slots.len()
    }

    /// The self pairs that are checked (lower index first); empty when self-collision is off.
    pub fn checked_pairs(&self) -> impl Iterator<Item = [usize; 2]> + '_ {
        self.checked.iter().copied()
    }

    /// The pairs on different frames that are not checked; empty when self-collision is off.
    pub fn allowed_pairs(&self) -> &[[usize; 2]] {
        &self.allowed
    }

    /// Bound on how fast the distance of checked pair `index` (in [`Self::checked_pairs`]
    /// order) changes when joint j changes by at most `joint_rates[j]` per unit: the bound
    /// the edge proofs divide that pair's margin by (derived in `self_pairs`).
    pub fn self_pair_rate(&self, index: usize, joint_rates: &[f64]) -> f64 {
        let cylinders = self.checked[index];
        self.pairs
            .iter()
            .find(|p| p.cylinders == cylinders)
            .map_or(0.0, |p| p.weight(joint_rates))
    }

    /// Bound on how far cylinder k (the solid) moves per radian of joint j: the distance of
    /// its points from the joint's axis, or 0 where the joint leaves the solid in place (see
    /// the field's comment). A bound on the motion of solids, not of every point.
    pub fn motion_radius(&self, cylinder: usize, joint: usize) -> f64 {
        self.motion_radius[cylinder][joint]
    }

    /// Each cylinder's `Σ_j rates[j] motion_radius(k, j)` into `out`, summed over j in order as
    /// one cylinder at a time would (the same bits), four cylinders at once.
    pub(super) fn cylinder_weights(&self, rates: &[f64], out: &mut Vec<f64>) {
        let dof = self.robot.dof();
        out.clear();
        if dof == 0 {
            out.resize(self.slots.len(), 0.0);
            return;
        }
        for group in self.motion_lanes.chunks_exact(dof) {
            let sum = group
                .iter()
                .zip(rates)
                .fold(F4::splat(0.0), |sum, (radii, &rate)| {
                    sum + F4::splat(rate) * *radii
                });
            out.extend_from_slice(&sum.0);
        }
        out.truncate(self.slots.len());
    }

    /// The same world with another obstacle set (the indices of `ignored` refer to it).
    pub fn with_obstacles(&self, obstacles: Vec<Obstacle>, ignored: &[usize]) -> Self {
        let mut world = Self {
            active: active_obstacles(&obstacles, ignored),
            obstacles,
            ..self.clone()
        };
        world.fixed_nearest = world.nearest_to_fixed();
        world
    }

    /// [`Self::fixed_nearest`] of the current obstacles.
    fn nearest_to_fixed(&self) -> Vec<Option<Option<PairDistance>>> {
        self.cylinders_at_zero()
            .iter()
            .zip(&self.motion_radius)
            .enumerate()
            .map(|(k, (cylinder, radii))| {
                radii
                    .iter()
                    .all(|&r| r == 0.0)
                    .then(|| self.nearest_obstacle(k, cylinder, f64::INFINITY))
            })
            .collect()
    }

    pub(super) fn twists(&self) -> &[(f64, f64)] {
        &self.twists
    }

    pub(super) fn slots(&self) -> &[CylinderSlot] {
        &self.slots
    }

    pub(super) fn active_obstacles(&self) -> impl Iterator<Item = (usize, &Obstacle)> + '_ {
        self.active.iter().map(|(j, obstacle)| (*j, obstacle))
    }

    /// Cylinder k's nearest active obstacle if no joint moves it (see the field).
    pub(super) fn fixed_nearest(&self, k: usize) -> Option<Option<PairDistance>> {
        self.fixed_nearest[k]
    }

    /// The checked pairs the hot path measures (see the field).
    pub(super) fn pairs(&self) -> &[CheckedPair] {
        &self.pairs
    }

    /// The still pairs that keep the clearance, with their distance (see the field).
    pub(super) fn still_pairs(&self) -> &[SelfDistance] {
        &self.still_pairs
    }

    pub(super) fn pair_radii(&self) -> &PairRadii {
        &self.pair_radii
    }

    /// Every cylinder posed at q = 0, where the world finds what no joint can change.
    fn cylinders_at_zero(&self) -> Vec<PosedCylinder> {
        let mut scratch = Scratch::default();
        self.pose_cylinders(&vec![0.0; self.robot.dof()], &mut scratch)
            .to_vec()
    }

    /// Poses every cylinder at `q` into `scratch`.
    pub fn pose_cylinders<'s>(&self, q: &[f64], scratch: &'s mut Scratch) -> &'s [PosedCylinder] {
        scratch.frames.resize(self.robot.dof(), Pose::identity());
        self.robot
            .fk_into_with_twists(&self.twists, q, &mut scratch.frames);
        scratch.cylinders.clear();
        for slot in &self.slots {
            let frame = self.robot.frame_pose(&scratch.frames, slot.frame);
            let axis = frame.rotation.matrix().column(slot.axis).into_owned();
            scratch.cylinders.push(PosedCylinder {
                base: Point3::from(frame.translation.vector + axis * slot.from),
                axis,
                length: slot.length,
                radius: slot.radius,
            });
        }
        &scratch.cylinders
    }

    /// The bounding spheres of `cylinders` (posed by [`Self::pose_cylinders`]) into
    /// `spheres`: [`PosedCylinder::bounding_sphere`] with each slot's kept radius.
    pub(super) fn pose_spheres(
        &self,
        cylinders: &[PosedCylinder],
        spheres: &mut Vec<(Point3<f64>, f64)>,
    ) {
        spheres.clear();
        spheres.extend(
            cylinders
                .iter()
                .zip(&self.slots)
                .map(|(cylinder, slot)| (cylinder.centre(), slot.bounding_radius)),
        );
    }
}

/// The pairs of `robot`'s cylinders on different frames that are not checked:
/// `robot.allowed_pairs` when given, else those closer than `clearance` at q = 0 (the
/// cylinders of a joint housing that touch by design).
pub fn allowed_pairs(robot: &Robot, clearance: f64) -> Vec<[usize; 2]> {
    let world = CollisionWorld::new(robot.clone(), Vec::new(), &[], clearance);
    self_pairs::allowed_pairs_at_zero(robot, &world.cylinders_at_zero(), clearance)
}

/// The obstacles not in `ignored`, with their indices.
fn active_obstacles(obstacles: &[Obstacle], ignored: &[usize]) -> Vec<(usize, Obstacle)> {
    obstacles
        .iter()
        .enumerate()
        .filter(|(i, _)| !ignored.contains(i))
        .map(|(i, obstacle)| (i, *obstacle))
        .collect()
}

/// Upper bounds, per joint, on the distance from the joint's axis to any point of the
/// cylinder, valid for every configuration: the chain's translation lengths from the axis
/// point to the cylinder's frame plus the cylinder's reach from that frame's origin. Joints
/// that do not move the cylinder as a solid get 0: those past its frame, and a joint whose
/// axis is the cylinder's own (a joint housing turning about its axis; see
/// `self_pairs::turns_about_axis_of`). Distances depend only on the solid, so such a joint
/// changes none of them.
fn motion_radii(robot: &Robot, slot: &CylinderSlot) -> Vec<f64> {
    let reach = reach(slot.from, slot.from + slot.length, slot.radius);
    (0..robot.dof())
        .map(|joint| {
            if joint >= slot.frame || turns_about_axis_of(robot, joint, slot.frame, slot.axis) {
                return 0.0;
            }
            chain_length(robot, axis_frame(robot.convention, joint), slot.frame) + reach
        })
        .collect()
}

/// Convenience: balls as obstacles.
pub fn balls(balls: &[Ball]) -> Vec<Obstacle> {
    balls.iter().copied().map(Obstacle::Ball).collect()
}
