//! The exact report of one configuration: obstacles, floor and self pairs.

use nalgebra::Point3;

use super::contact::{Contact, FloorDistance, PairDistance, SelfDistance};
use super::distance::{
    cylinder_ball_closest, cylinder_cylinder_closest, cylinder_floor_height,
    cylinder_obstacle_distance,
};
use super::shapes::Obstacle;
use super::world::{CollisionWorld, Scratch};

/// The exact outcome of checking one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// The smallest cylinder–obstacle distance; `None` when there are no obstacles.
    pub closest: Option<PairDistance>,
    /// Closest points of that pair (on the cylinder, on the obstacle).
    pub closest_points: Option<(Point3<f64>, Point3<f64>)>,
    /// Every cylinder–obstacle pair closer than the clearance.
    pub colliding: Vec<PairDistance>,
    /// The lowest moving cylinder (base cylinders stand on the floor and are exempt); `None`
    /// when the floor is off.
    pub floor_lowest: Option<FloorDistance>,
    /// The closest checked pair of the robot's own cylinders; `None` when self-collision is
    /// off (or the robot has no pair to check).
    pub self_closest: Option<SelfDistance>,
    /// Closest points of that pair (on its first cylinder, on its second).
    pub self_closest_points: Option<(Point3<f64>, Point3<f64>)>,
    /// Everything closer than the clearance: the obstacle pairs (as in `colliding`), then the
    /// cylinders near or under the floor, then the self pairs.
    pub violations: Vec<Contact>,
    pub clearance: f64,
}

impl CheckReport {
    /// Whether anything (obstacle, floor or own cylinder) is closer than the clearance.
    pub fn collides(&self) -> bool {
        !self.violations.is_empty()
    }

    pub fn min_distance(&self) -> Option<f64> {
        self.closest.map(|c| c.distance)
    }

    /// Height of the lowest moving cylinder point above the floor (negative: below it).
    pub fn floor_distance(&self) -> Option<f64> {
        self.floor_lowest.map(|f| f.height)
    }

    pub fn self_distance(&self) -> Option<f64> {
        self.self_closest.map(|s| s.distance)
    }
}

impl CollisionWorld {
    /// The first contact of [`Self::check`]'s violations, measured only where the pruned
    /// [`Self::is_free`] finds one: the exact report measures every pair to the end, which
    /// with the self pairs was up to two thirds of a short search's time for its two
    /// endpoints.
    pub fn first_violation(&self, q: &[f64]) -> Option<Contact> {
        if self.is_free(q, &mut Scratch::default()) {
            return None;
        }
        self.check(q).violations.first().copied()
    }

    /// The exact report for one configuration.
    pub fn check(&self, q: &[f64]) -> CheckReport {
        let mut scratch = Scratch::default();
        let cylinders = self.pose_cylinders(q, &mut scratch);
        let clearance = self.clearance();
        let mut closest: Option<PairDistance> = None;
        let mut colliding = Vec::new();
        for (k, cylinder) in cylinders.iter().enumerate() {
            for (j, obstacle) in self.active_obstacles() {
                let distance = cylinder_obstacle_distance(cylinder, obstacle);
                let pair = PairDistance {
                    cylinder: k,
                    obstacle: j,
                    distance,
                };
                if distance < clearance {
                    colliding.push(pair);
                }
                if closest.is_none_or(|c| distance < c.distance) {
                    closest = Some(pair);
                }
            }
        }
        let closest_points = closest.map(|pair| match &self.obstacles()[pair.obstacle] {
            Obstacle::Ball(ball) => {
                let (_, a, b) = cylinder_ball_closest(&cylinders[pair.cylinder], ball);
                (a, b)
            }
        });
        let mut violations: Vec<Contact> =
            colliding.iter().copied().map(Contact::Obstacle).collect();

        let mut floor_lowest: Option<FloorDistance> = None;
        if let Some(z) = self.options().floor {
            for (k, (cylinder, _)) in cylinders
                .iter()
                .zip(self.slots())
                .enumerate()
                .filter(|(_, (_, slot))| !slot.is_static())
            {
                let floor = FloorDistance {
                    cylinder: k,
                    height: cylinder_floor_height(cylinder, z),
                };
                if floor.height < clearance {
                    violations.push(Contact::Floor(floor));
                }
                if floor_lowest.is_none_or(|f| floor.height < f.height) {
                    floor_lowest = Some(floor);
                }
            }
        }

        let mut self_closest: Option<SelfDistance> = None;
        let mut self_closest_points = None;
        for [a, b] in self.checked_pairs() {
            let (distance, on_a, on_b) = cylinder_cylinder_closest(&cylinders[a], &cylinders[b]);
            let pair = SelfDistance {
                cylinders: [a, b],
                distance,
            };
            if distance < clearance {
                violations.push(Contact::SelfPair(pair));
            }
            if self_closest.is_none_or(|s| distance < s.distance) {
                self_closest = Some(pair);
                self_closest_points = Some((on_a, on_b));
            }
        }
        CheckReport {
            closest,
            closest_points,
            colliding,
            floor_lowest,
            self_closest,
            self_closest_points,
            violations,
            clearance,
        }
    }
}
