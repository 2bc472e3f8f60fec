//! The hot path: is a configuration free, and how much margin does each constraint have.
//!
//! Cylinder–obstacle pairs are pruned by bounding spheres, self pairs by their capsules (a
//! lower bound); the exact distances finish only the pairs that can still matter, so the
//! results are the same as checking every pair exactly.

use super::contact::{Contact, FloorDistance, PairDistance, SelfDistance};
use super::distance::{
    capsule_lower_bound, cylinder_cylinder_distance, cylinder_floor_height,
    cylinder_obstacle_distance, cylinders_at_least, inscribed_capsule_distance,
};
use super::shapes::PosedCylinder;
use super::world::{CollisionWorld, CylinderSlot, Scratch};

/// How far [`CollisionWorld::static_margins`] measures.
#[derive(Debug, Clone, Copy)]
pub(super) enum Reach<'w> {
    /// Every obstacle, exactly.
    All,
    /// As far as a free radius up to `need` can use, with the edge's cylinder `weights`: no
    /// farther than `need` times a cylinder's weight, nor than the radius the cylinders
    /// measured before it leave.
    Radius { need: f64, weights: &'w [f64] },
}

impl CollisionWorld {
    /// Per-cylinder smallest distance to the static world (active obstacles and, for moving
    /// cylinders, the floor) minus the clearance, written to `margins` (one per cylinder).
    /// Returns the contact with the smallest margin over those and the checked self pairs.
    pub fn cylinder_margins(
        &self,
        q: &[f64],
        scratch: &mut Scratch,
        margins: &mut [f64],
    ) -> Option<Contact> {
        let cylinders = self.pose_cylinders(q, scratch);
        let worst = self.static_margins(cylinders, margins, Reach::All);
        let Some(closest_pair) = self.closest_pair(cylinders) else {
            return worst;
        };
        match worst {
            Some(w) if self.margin(&w) <= closest_pair.distance - self.clearance() => Some(w),
            _ => Some(Contact::SelfPair(closest_pair)),
        }
    }

    /// True when every cylinder keeps the clearance from every active obstacle, the floor and
    /// every checked cylinder of its own.
    pub fn is_free(&self, q: &[f64], scratch: &mut Scratch) -> bool {
        let clearance = self.clearance();
        let floor = self.options().floor;
        self.pose_cylinders(q, scratch);
        let Scratch {
            cylinders, spheres, ..
        } = scratch;
        self.pose_spheres(cylinders, spheres);
        let keeps_clearance = |k: usize, cylinder: &PosedCylinder, slot: &CylinderSlot| {
            if let Some(z) = floor
                && !slot.is_static()
                && cylinder_floor_height(cylinder, z) < clearance
            {
                return false;
            }
            if let Some(fixed) = self.fixed_nearest(k) {
                return fixed.is_none_or(|p| p.distance >= clearance);
            }
            let (centre, reach) = spheres[k];
            self.active_obstacles().all(|(_, obstacle)| {
                let (c, r) = obstacle.bounding_sphere();
                let bound = reach + r + clearance;
                (c - centre).norm_squared() >= bound * bound
                    || cylinder_obstacle_distance(cylinder, obstacle) >= clearance
            })
        };
        let static_free = cylinders
            .iter()
            .zip(self.slots())
            .enumerate()
            .all(|(k, (cylinder, slot))| keeps_clearance(k, cylinder, slot));
        static_free
            && self.pairs().iter().all(|pair| {
                let [(centre_a, reach_a), (centre_b, reach_b)] = pair.cylinders.map(|k| spheres[k]);
                let apart = clearance + reach_a + reach_b;
                if (centre_a - centre_b).norm_squared() >= apart * apart {
                    return true;
                }
                let [a, b] = pair.cylinders.map(|k| &cylinders[k]);
                // Between the capsules around the cylinders and those inside them only the
                // GJK bracket decides: on random configurations with the world the inner ones
                // settle half of the pairs that collide, 5 % of the check's time.
                capsule_lower_bound(a, b) >= clearance
                    || (inscribed_capsule_distance(a, b).max(0.0) >= clearance
                        && cylinders_at_least(a, b, clearance))
            })
    }

    /// The margin of a contact: its distance minus the clearance.
    pub(super) fn margin(&self, contact: &Contact) -> f64 {
        contact.distance() - self.clearance()
    }

    /// Margins against the static world (see [`Self::cylinder_margins`]); the worst contact.
    ///
    /// With [`Reach::Radius`] obstacles beyond what the free radius can still use are not
    /// measured: a cylinder's margin is then that limit minus the clearance unless the floor
    /// is nearer, a lower bound that says what its user needs. It also stops at the first
    /// cylinder closer than the clearance (distal cylinders first) and reports that one's
    /// contact, exact, leaving the margins of the cylinders after it unwritten: its user needs
    /// only that the configuration collides (most ends of blocked extensions do, and measuring
    /// the rest was 4 % of a search with the world, 7 % balls-only).
    // Inlined: the check's hot loop. Once a second caller (`batch`) stopped the compiler
    // inlining it, a short edge's proof was a fifth slower (criterion `prove_edge_seed_free`)
    // and a search 4 % slower balls-only.
    #[inline(always)]
    pub(super) fn static_margins(
        &self,
        cylinders: &[PosedCylinder],
        margins: &mut [f64],
        reach: Reach,
    ) -> Option<Contact> {
        let clearance = self.clearance();
        let count = cylinders.len();
        let mut worst: Option<(Contact, f64, usize)> = None;
        // The free radius so far: the smallest margin over weight of the cylinders measured.
        let mut radius = f64::INFINITY;
        // The distal cylinders first when the radius limits: they move fastest, so it falls
        // soonest.
        let order = (0..count).map(|i| match reach {
            Reach::All => i,
            Reach::Radius { .. } => count - 1 - i,
        });
        for k in order {
            let cylinder = &cylinders[k];
            let limit = match reach {
                Reach::All => f64::INFINITY,
                Reach::Radius { need, weights } => {
                    clearance + need.min(radius.max(0.0)) * weights[k]
                }
            };
            let (least, contact) = self.static_margin(k, cylinder, limit);
            margins[k] = least;
            if let Reach::Radius { weights, .. } = reach
                && weights[k] > 0.0
            {
                radius = radius.min(least / weights[k]);
            }
            if let Some(c) = contact
                && worst.is_none_or(|(_, m, at)| least < m || (least == m && k < at))
            {
                worst = Some((c, least, k));
            }
            if least < 0.0 && matches!(reach, Reach::Radius { .. }) {
                break;
            }
        }
        worst.map(|(c, ..)| c)
    }

    /// Cylinder `k`'s margin against the static world, measured as far as `limit` (at least
    /// the clearance; see [`Self::static_margins`]), and its nearest contact there: the
    /// nearest obstacle, or the floor where it is nearer.
    #[inline(always)]
    pub(super) fn static_margin(
        &self,
        k: usize,
        cylinder: &PosedCylinder,
        limit: f64,
    ) -> (f64, Option<Contact>) {
        let clearance = self.clearance();
        // A cylinder no joint moves is where it was when the world found its nearest
        // obstacle.
        let nearest = match self.fixed_nearest(k) {
            Some(fixed) => fixed.filter(|pair| pair.distance < limit),
            None => self.nearest_obstacle(k, cylinder, limit),
        };
        let mut contact = nearest.map(Contact::Obstacle);
        let mut least = contact.map_or(limit - clearance, |c| c.distance() - clearance);
        if let Some(z) = self.options().floor
            && !self.slots()[k].is_static()
        {
            let height = cylinder_floor_height(cylinder, z);
            if height - clearance < least {
                least = height - clearance;
                contact = Some(Contact::Floor(FloorDistance {
                    cylinder: k,
                    height,
                }));
            }
        }
        (least, contact)
    }

    /// The exact nearest active obstacle of cylinder `k` nearer than `limit`. Obstacles whose
    /// bounding spheres are already farther than the best so far (or the limit) are skipped
    /// without the exact distance.
    #[inline(always)]
    pub(super) fn nearest_obstacle(
        &self,
        k: usize,
        cylinder: &PosedCylinder,
        limit: f64,
    ) -> Option<PairDistance> {
        let (centre, reach) = (cylinder.centre(), self.slots()[k].bounding_radius);
        let mut best: Option<PairDistance> = None;
        for (j, obstacle) in self.active_obstacles() {
            let best_distance = best.map_or(limit, |b| b.distance);
            let (c, r) = obstacle.bounding_sphere();
            let bound = best_distance + reach + r;
            // An infinite bound squares to infinity, which no distance reaches.
            if (c - centre).norm_squared() >= bound * bound {
                continue;
            }
            let distance = cylinder_obstacle_distance(cylinder, obstacle);
            if distance < best_distance {
                best = Some(PairDistance {
                    cylinder: k,
                    obstacle: j,
                    distance,
                });
            }
        }
        best
    }

    /// The exact closest checked self pair; pairs whose capsules are already farther than the
    /// best so far are skipped.
    pub(super) fn closest_pair(&self, cylinders: &[PosedCylinder]) -> Option<SelfDistance> {
        let mut best = self
            .still_pairs()
            .iter()
            .copied()
            .min_by(|x, y| x.distance.total_cmp(&y.distance));
        for pair in self.pairs() {
            let [a, b] = pair.cylinders;
            let best_distance = best.map_or(f64::INFINITY, |s| s.distance);
            if capsule_lower_bound(&cylinders[a], &cylinders[b]) >= best_distance {
                continue;
            }
            let distance = cylinder_cylinder_distance(&cylinders[a], &cylinders[b]);
            if distance < best_distance {
                best = Some(SelfDistance {
                    cylinders: [a, b],
                    distance,
                });
            }
        }
        best
    }
}
