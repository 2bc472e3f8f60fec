//! The robot's cylinder model against a set of obstacles: configuration checks.

use nalgebra::Point3;

use super::distance::{cylinder_ball_closest, cylinder_obstacle_distance};
use super::shapes::{Ball, Obstacle, PosedCylinder};
use crate::robot::{Convention, Pose, Robot};

/// A cylinder of the robot file, resolved against the chain.
#[derive(Debug, Clone, Copy)]
struct CylinderSlot {
    frame: usize,
    axis: usize,
    from: f64,
    length: f64,
    radius: f64,
}

/// One (cylinder, obstacle) pair and its distance; indices are 0-based into the robot's
/// cylinders and the world's full obstacle list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    pub cylinder: usize,
    pub obstacle: usize,
    pub distance: f64,
}

/// The exact outcome of checking one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// The smallest distance over all pairs; `None` when nothing is checked against.
    pub closest: Option<PairDistance>,
    /// Closest points of that pair (on the cylinder, on the obstacle).
    pub closest_points: Option<(Point3<f64>, Point3<f64>)>,
    /// Every pair closer than the clearance.
    pub colliding: Vec<PairDistance>,
    pub clearance: f64,
}

impl CheckReport {
    pub fn collides(&self) -> bool {
        !self.colliding.is_empty()
    }

    pub fn min_distance(&self) -> Option<f64> {
        self.closest.map(|c| c.distance)
    }
}

/// Reusable buffers for the hot path, one per thread.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    frames: Vec<Pose>,
    cylinders: Vec<PosedCylinder>,
}

/// A robot, its cylinders, the obstacles it must avoid and the clearance.
#[derive(Debug, Clone)]
pub struct CollisionWorld {
    robot: Robot,
    slots: Vec<CylinderSlot>,
    obstacles: Vec<Obstacle>,
    /// Indices into `obstacles` that are checked (the touched target is left out).
    active: Vec<usize>,
    clearance: f64,
    /// `motion_radius[k][j]`: bound on how far any point of cylinder k can be from joint j's
    /// axis, for every configuration. A joint change dq moves it at most |dq| times that.
    motion_radius: Vec<Vec<f64>>,
}

impl CollisionWorld {
    /// `ignored` lists obstacle indices left out of every check.
    pub fn new(robot: Robot, obstacles: Vec<Obstacle>, ignored: &[usize], clearance: f64) -> Self {
        let slots: Vec<CylinderSlot> = robot
            .cylinders
            .iter()
            .map(|c| CylinderSlot {
                frame: c.frame - 1,
                axis: c.axis.index(),
                from: c.from,
                length: c.to - c.from,
                radius: c.radius,
            })
            .collect();
        let active = (0..obstacles.len())
            .filter(|i| !ignored.contains(i))
            .collect();
        let motion_radius = slots.iter().map(|s| motion_radii(&robot, s)).collect();
        Self {
            robot,
            slots,
            obstacles,
            active,
            clearance,
            motion_radius,
        }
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

    pub fn cylinder_count(&self) -> usize {
        self.slots.len()
    }

    /// Bound on the distance of cylinder k from joint j's axis (see the field's comment).
    pub fn motion_radius(&self, cylinder: usize, joint: usize) -> f64 {
        self.motion_radius[cylinder][joint]
    }

    /// The same world with another obstacle set (the indices of `ignored` refer to it).
    pub fn with_obstacles(&self, obstacles: Vec<Obstacle>, ignored: &[usize]) -> Self {
        Self::new(self.robot.clone(), obstacles, ignored, self.clearance)
    }

    /// Poses every cylinder at `q` into `scratch`.
    pub fn pose_cylinders<'s>(&self, q: &[f64], scratch: &'s mut Scratch) -> &'s [PosedCylinder] {
        scratch.frames.resize(self.robot.dof(), Pose::identity());
        self.robot.fk_into(q, &mut scratch.frames);
        scratch.cylinders.clear();
        for slot in &self.slots {
            let frame = &scratch.frames[slot.frame];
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

    /// Per-cylinder smallest distance to any active obstacle minus the clearance, written to
    /// `margins` (one per cylinder). Returns the smallest margin and its pair.
    ///
    /// Pairs whose bounding spheres are already farther apart than the cylinder's best so
    /// far are skipped without the exact distance; the result is the same exact minimum.
    pub fn cylinder_margins(
        &self,
        q: &[f64],
        scratch: &mut Scratch,
        margins: &mut [f64],
    ) -> Option<PairDistance> {
        let cylinders = self.pose_cylinders(q, scratch);
        let mut worst: Option<PairDistance> = None;
        for (k, (cylinder, margin)) in cylinders.iter().zip(margins.iter_mut()).enumerate() {
            let (centre, reach) = cylinder.bounding_sphere();
            let mut best = f64::INFINITY;
            let mut best_obstacle = usize::MAX;
            for &j in &self.active {
                let obstacle = &self.obstacles[j];
                let (c, r) = obstacle.bounding_sphere();
                let bound = best + reach + r;
                if bound < f64::INFINITY && (c - centre).norm_squared() >= bound * bound {
                    continue;
                }
                let d = cylinder_obstacle_distance(cylinder, obstacle);
                if d < best {
                    best = d;
                    best_obstacle = j;
                }
            }
            *margin = best - self.clearance;
            if best_obstacle != usize::MAX && worst.is_none_or(|w| *margin < w.distance) {
                worst = Some(PairDistance {
                    cylinder: k,
                    obstacle: best_obstacle,
                    distance: *margin,
                });
            }
        }
        worst
    }

    /// True when no cylinder comes closer than the clearance to an active obstacle.
    pub fn is_free(&self, q: &[f64], scratch: &mut Scratch) -> bool {
        let cylinders = self.pose_cylinders(q, scratch);
        cylinders.iter().all(|cylinder| {
            let (centre, reach) = cylinder.bounding_sphere();
            self.active.iter().all(|&j| {
                let obstacle = &self.obstacles[j];
                let (c, r) = obstacle.bounding_sphere();
                let bound = reach + r + self.clearance;
                (c - centre).norm_squared() >= bound * bound
                    || cylinder_obstacle_distance(cylinder, obstacle) >= self.clearance
            })
        })
    }

    /// The exact report for one configuration.
    pub fn check(&self, q: &[f64]) -> CheckReport {
        let mut scratch = Scratch::default();
        let cylinders = self.pose_cylinders(q, &mut scratch);
        let mut closest: Option<PairDistance> = None;
        let mut colliding = Vec::new();
        for (k, cylinder) in cylinders.iter().enumerate() {
            for &j in &self.active {
                let distance = cylinder_obstacle_distance(cylinder, &self.obstacles[j]);
                let pair = PairDistance {
                    cylinder: k,
                    obstacle: j,
                    distance,
                };
                if distance < self.clearance {
                    colliding.push(pair);
                }
                if closest.is_none_or(|c| distance < c.distance) {
                    closest = Some(pair);
                }
            }
        }
        let closest_points = closest.map(|pair| match &self.obstacles[pair.obstacle] {
            Obstacle::Ball(ball) => {
                let (_, a, b) = cylinder_ball_closest(&cylinders[pair.cylinder], ball);
                (a, b)
            }
        });
        CheckReport {
            closest,
            closest_points,
            colliding,
            clearance: self.clearance,
        }
    }
}

/// Where joint j's axis passes (a point on it) for a chain in `convention`: the origin of the
/// frame it turns about. Returns the chain index of the first link transform beyond it.
fn first_link_after_axis(convention: Convention, joint: usize) -> usize {
    match convention {
        // Joint j turns frame j+1 (1-based) whose origin lies on its axis; links j+1.. follow.
        Convention::Modified => joint + 1,
        // Joint j turns about frame j's z (base for j = 0); links j.. follow.
        Convention::Standard => joint,
    }
}

/// Upper bounds, per joint, on the distance from the joint's axis to any point of the
/// cylinder, valid for every configuration: the chain's translation lengths from the axis
/// point to the cylinder's frame plus the cylinder's reach from that frame's origin.
fn motion_radii(robot: &Robot, slot: &CylinderSlot) -> Vec<f64> {
    let far_end = slot.from.abs().max((slot.from + slot.length).abs());
    let reach = far_end.hypot(slot.radius);
    (0..robot.dof())
        .map(|joint| {
            if joint > slot.frame {
                return 0.0;
            }
            let first = first_link_after_axis(robot.convention, joint);
            let chain: f64 = robot.links[first.min(slot.frame + 1)..=slot.frame]
                .iter()
                .map(|l| l.a.hypot(l.d))
                .sum();
            chain + reach
        })
        .collect()
}

/// Convenience: balls as obstacles.
pub fn balls(balls: &[Ball]) -> Vec<Obstacle> {
    balls.iter().copied().map(Obstacle::Ball).collect()
}
