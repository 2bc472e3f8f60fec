//! Proven-free edges by conservative advancement (Schwarzer, Saha & Latombe's adaptive
//! dynamic collision checking).
//!
//! Guarantee: along the straight joint-space edge q(s) = a + s (b - a), s in [0, 1], solid
//! cylinder k moves by at most `w_k |s1 - s0|` (every point of it stays that close to a point
//! of it before, and back), where `w_k = Σ_j |b_j - a_j| R_kj` and `R_kj` bounds the distance
//! of cylinder k from joint j's axis, 0 where joint j does not move the solid (see
//! `CollisionWorld::motion_radius`). The distance between a moving solid and a fixed one
//! changes no faster than the solid moves, so if cylinder k's margin (distance − clearance)
//! at s0 is m_k ≥ 0, every s with `w_k |s - s0| ≤ m_k` keeps cylinder k at least the
//! clearance away. An interval [s0, s1]
//! is therefore free when the free radii of its ends, `min_k m_k / w_k`, add up to its
//! length.
//!
//! The floor is static, so the same w_k bounds how fast cylinder k's height above it changes
//! (cylinders on the base do not move and have w_k = 0). A checked pair (a, b) of the robot's
//! own cylinders has its margin m_ab divided by w_ab, the bound on its relative motion derived
//! in `self_pairs` from the joints between the two cylinders' frames; a curve given only
//! per-cylinder bounds uses w_a + w_b, which holds for any two moving solids. The free radius
//! is the smallest m / w over cylinders and pairs.
//!
//! Intervals that are not covered are split breadth first, [`LANES`] configurations at a time
//! (see `cover`), so a collision in the middle of an edge is found after few checks. `Free`
//! is only returned
//! when every s in [0, 1] is covered; floating-point rounding of the margins is the only
//! slack (≈1e-15 m).

use std::collections::VecDeque;

use nalgebra::Point3;

use super::batch::{BatchInput, BatchScratch};
use super::contact::{Contact, SelfDistance};
use super::distance::{capsule_lower_bound, cylinder_cylinder_bounds};
use super::margins::Reach;
use super::world::{CollisionWorld, Scratch};
use crate::robot::lanes::{F4, LANES};

/// Intervals shorter than this fraction of the span are not split further: the edge is then
/// reported unproven, which callers treat as blocked.
const MIN_INTERVAL: f64 = 1e-9;
/// Upper bound on configuration checks per edge, so a grazing contact cannot stall a query.
const MAX_CHECKS: u32 = 1 << 16;

/// What proving an edge found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeVerdict {
    Free,
    /// A configuration at edge parameter `s` is closer than the clearance: the contact of the
    /// first cylinder found so against an obstacle or the floor (distal cylinders first; its
    /// nearest), else the first self pair found.
    Collides {
        s: f64,
        contact: Contact,
    },
    /// Neither proven free nor a collision found within the budget (a grazing contact).
    Unproven {
        s: f64,
    },
}

/// The verdict and how many configuration checks it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeReport {
    pub verdict: EdgeVerdict,
    pub checks: u32,
}

impl EdgeReport {
    pub fn is_free(&self) -> bool {
        self.verdict == EdgeVerdict::Free
    }
}

/// Lower bounds on the margins (distance − clearance) of one free configuration, `q`: per
/// cylinder against the static world, per self pair the hot path measures (the checked pairs
/// but the still ones, which keep the clearance everywhere). Any edge from `q` gets its free
/// radius there from these and its own weights, without checking `q` again: a search's edges
/// start at tree nodes, which the edges that made them already checked.
///
/// A margin is measured only as far as its own edge needed (see `free_radius`: no farther than
/// the radius that edge could use, which the other cylinders may already have lowered), so it
/// can be below the true one: an edge that moves a cylinder faster than the measuring edge did
/// gets a smaller start radius than a fresh check would give, and may need more splits (one the
/// measuring edge did not move at all has margin 0 here). [`CollisionWorld::margins_at`]
/// measures them in full instead, for a configuration no edge reached (a search's roots).
/// They belong to the world that measured them; only those two make them.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigMargins {
    q: Vec<f64>,
    cylinders: Vec<f64>,
    pairs: Vec<f64>,
}

impl ConfigMargins {
    /// The free radius these margins give an edge with `scratch`'s weights, up to `need`.
    fn radius(&self, scratch: &EdgeScratch, need: f64) -> f64 {
        debug_assert_eq!(self.cylinders.len(), scratch.weights.len());
        debug_assert_eq!(self.pairs.len(), scratch.pair_weights.len());
        let radius = radius_within(&self.cylinders, &scratch.weights, need);
        radius_within(&self.pairs, &scratch.pair_weights, radius)
    }
}

/// The smallest margin over weight (a weight of 0 does not bound it), at most `limit`: the
/// free radius the module comment derives.
fn radius_within(margins: &[f64], weights: &[f64], limit: f64) -> f64 {
    margins
        .iter()
        .zip(weights)
        .map(|(m, w)| if *w > 0.0 { m / w } else { f64::INFINITY })
        .fold(limit, f64::min)
}

/// Reusable buffers for edge proofs, one per thread.
#[derive(Debug, Clone, Default)]
pub struct EdgeScratch {
    check: Scratch,
    margins: Vec<f64>,
    /// The measured self pairs' margin bounds of the last check, in the world's pair order
    /// (`CollisionWorld::pairs`).
    pair_margins: Vec<f64>,
    /// The margins at the end of the last edge's span, valid while `end_valid` (the end
    /// checked free).
    end_cylinders: Vec<f64>,
    end_pairs: Vec<f64>,
    end_valid: bool,
    /// The configuration those margins were measured at.
    end_q: Vec<f64>,
    /// Each posed cylinder's bounding sphere, once per configuration for all its pairs.
    spheres: Vec<(Point3<f64>, f64)>,
    weights: Vec<f64>,
    pair_weights: Vec<f64>,
    /// `pair_weights` are not yet those of `joint_rates` (see `pair_weights`).
    pair_weights_pending: bool,
    /// Per-joint bound on |dq_j| per unit of the parameter.
    joint_rates: Vec<f64>,
    q: Vec<f64>,
    queue: VecDeque<(f64, f64, f64, f64)>,
    /// The cover's open intervals and a round's points, kept for their capacity so that an
    /// edge allocates nothing.
    open: Vec<(f64, f64, f64, f64)>,
    round: Vec<(f64, f64)>,
    /// A round's configurations, joint by joint in lanes.
    lane_q: Vec<F4>,
    batch: BatchScratch,
    checks: u32,
}

impl EdgeScratch {
    /// The margins at `q` if it is exactly where the last edge these buffers checked ended and
    /// that end checked free (the edge itself may still have collided between); `None`
    /// otherwise.
    pub fn end_margins(&self, q: &[f64]) -> Option<ConfigMargins> {
        (self.end_valid && self.end_q == q).then(|| ConfigMargins {
            q: self.end_q.clone(),
            cylinders: self.end_cylinders.clone(),
            pairs: self.end_pairs.clone(),
        })
    }
}

impl CollisionWorld {
    /// The margins of `q` for every edge from it that moves each joint j by at most
    /// `joint_reach[j]`, measured as far as such an edge can use (every obstacle and the floor,
    /// each measured pair by its bounding spheres, capsules or, where the capsules come closer
    /// than the clearance, its cylinders); `None` when `q` is not free, or when a reach is not
    /// a finite number ≥ 0 (its weights would be NaN, which no radius test catches: the edges
    /// from `q` then check it themselves). Each such edge gets from them at least the start
    /// radius a check of `q` would give it, without that check; a longer edge gets a smaller
    /// one.
    pub fn margins_at(
        &self,
        q: &[f64],
        joint_reach: &[f64],
        scratch: &mut EdgeScratch,
    ) -> Option<ConfigMargins> {
        if !joint_reach.iter().all(|r| r.is_finite() && *r >= 0.0) {
            return None;
        }
        // These weights bound such an edge's own: a margin beyond a weight gives it a radius
        // beyond the whole edge.
        scratch.joint_rates.clear();
        scratch.joint_rates.extend_from_slice(joint_reach);
        self.weights_from_joint_rates(scratch);
        self.pair_weights(scratch);
        let clearance = self.clearance();
        let cylinders = self.pose_cylinders(q, &mut scratch.check);
        let mut margins = Vec::with_capacity(cylinders.len());
        for (k, cylinder) in cylinders.iter().enumerate() {
            let (least, _) = self.static_margin(k, cylinder, clearance + scratch.weights[k]);
            if least < 0.0 {
                return None;
            }
            margins.push(least);
        }
        self.pose_spheres(cylinders, &mut scratch.spheres);
        let mut pairs = Vec::with_capacity(self.pairs().len());
        for (pair, &w) in self.pairs().iter().zip(&scratch.pair_weights) {
            let [a, b] = pair.cylinders.map(|k| &cylinders[k]);
            let enough = clearance + w;
            let [(centre_a, reach_a), (centre_b, reach_b)] =
                pair.cylinders.map(|k| scratch.spheres[k]);
            // Two lower bounds, neither always the larger: the bounding spheres hold the
            // cylinders but not the capsules, which reach past the caps.
            let spheres = (centre_a - centre_b).norm() - reach_a - reach_b;
            let lower = if spheres >= enough {
                enough
            } else {
                let capsule = capsule_lower_bound(a, b);
                if capsule >= clearance {
                    capsule.max(spheres)
                } else {
                    cylinder_cylinder_bounds(a, b, enough, f64::NEG_INFINITY).0
                }
            };
            if lower < clearance {
                return None;
            }
            pairs.push(lower - clearance);
        }
        Some(ConfigMargins {
            q: q.to_vec(),
            cylinders: margins,
            pairs,
        })
    }

    /// Proves the straight joint-space edge from `a` to `b` free, or finds where it is not.
    pub fn prove_edge(&self, a: &[f64], b: &[f64], scratch: &mut EdgeScratch) -> EdgeReport {
        self.prove_edge_from(a, None, b, scratch)
    }

    /// [`Self::prove_edge`], with `a`'s margins where they are known (from
    /// [`EdgeScratch::end_margins`] of the edge that reached `a`), which saves checking `a`.
    /// Margins of another configuration are not used.
    pub fn prove_edge_from(
        &self,
        a: &[f64],
        a_margins: Option<&ConfigMargins>,
        b: &[f64],
        scratch: &mut EdgeScratch,
    ) -> EdgeReport {
        scratch.joint_rates.clear();
        scratch
            .joint_rates
            .extend(a.iter().zip(b).map(|(x, y)| (y - x).abs()));
        self.weights_from_joint_rates(scratch);
        let start = a_margins.filter(|m| m.q == a);
        // The end is b itself, not a + 1 (b - a), which can differ by an ulp.
        self.cover(
            [0.0, 1.0],
            |s, q| {
                if s == 1.0 {
                    q.extend_from_slice(b);
                } else {
                    q.extend(a.iter().zip(b).map(|(x, y)| x + s * (y - x)));
                }
            },
            start,
            scratch,
        )
    }

    /// Proves a joint-space curve free over the parameter interval `span` (`span[0] ≤
    /// span[1]`).
    ///
    /// `config_at(s, q)` appends the configuration at parameter s to the empty `q`;
    /// `weights[k]` must bound how far solid cylinder k moves per unit of s anywhere on the
    /// interval (metres per unit; as in the module comment, a bound on the solid's motion).
    /// The cover argument of the module comment then applies unchanged: an edge is the case
    /// `weights[k] = Σ_j |b_j − a_j| R_kj` on [0, 1]. Self pairs use `weights[a] +
    /// weights[b]`; [`Self::prove_curve_by_joint_rates`] is tighter.
    pub fn prove_curve(
        &self,
        span: [f64; 2],
        config_at: impl FnMut(f64, &mut Vec<f64>),
        weights: &[f64],
        scratch: &mut EdgeScratch,
    ) -> EdgeReport {
        scratch.weights.clear();
        scratch.weights.extend_from_slice(weights);
        scratch.pair_weights.clear();
        scratch.pair_weights.extend(self.pairs().iter().map(|p| {
            let [a, b] = p.cylinders;
            weights[a] + weights[b]
        }));
        scratch.pair_weights_pending = false;
        self.cover(span, config_at, None, scratch)
    }

    /// Proves a joint-space curve free over `span` when joint j changes by at most
    /// `joint_rates[j]` per unit of s anywhere on it; the weights of cylinders and self pairs
    /// follow as for an edge. A rate that is not a finite number ≥ 0 bounds nothing, so such a
    /// curve is reported unproven at `span[0]` without a check.
    pub fn prove_curve_by_joint_rates(
        &self,
        span: [f64; 2],
        config_at: impl FnMut(f64, &mut Vec<f64>),
        joint_rates: &[f64],
        scratch: &mut EdgeScratch,
    ) -> EdgeReport {
        // The weight tables multiply every rate by the radii of joints that do not move a
        // solid (0): an infinite rate would make that NaN, which no weight test catches.
        if !joint_rates.iter().all(|r| r.is_finite() && *r >= 0.0) {
            scratch.end_valid = false;
            return EdgeReport {
                verdict: EdgeVerdict::Unproven { s: span[0] },
                checks: 0,
            };
        }
        scratch.joint_rates.clear();
        scratch.joint_rates.extend_from_slice(joint_rates);
        self.weights_from_joint_rates(scratch);
        self.cover(span, config_at, None, scratch)
    }

    /// `scratch.weights` from `scratch.joint_rates`, and `scratch.pair_weights` once
    /// [`Self::pair_weights`] asks for them: an end that collides with the static world (most
    /// ends of blocked extensions) never needs them.
    fn weights_from_joint_rates(&self, scratch: &mut EdgeScratch) {
        self.cylinder_weights(&scratch.joint_rates, &mut scratch.weights);
        scratch.pair_weights_pending = true;
    }

    /// Makes `scratch.pair_weights` those of `scratch.joint_rates` if they are pending.
    fn pair_weights(&self, scratch: &mut EdgeScratch) {
        self.pending_pair_weights(
            &mut scratch.pair_weights_pending,
            &scratch.joint_rates,
            &mut scratch.pair_weights,
        );
    }

    /// [`Self::pair_weights`] on the scratch's fields, for a caller that holds its poses.
    fn pending_pair_weights(&self, pending: &mut bool, rates: &[f64], out: &mut Vec<f64>) {
        if *pending {
            self.pair_radii().weights(rates, out);
            *pending = false;
        }
    }

    /// The cover search over `span`, with `scratch.weights` already set; `start`, the margins
    /// at `span[0]` where they are known, saves checking there (the start radius they give is
    /// worked out once the end has checked free). The margins at
    /// `span[1]` are kept in `scratch` when it checks free.
    ///
    /// The ends are checked one at a time (most blocked extensions collide at the end, and
    /// the end's margins serve the next edges); the rest in rounds of [`LANES`]
    /// configurations (`batch`), breadth first: each round takes up to [`LANES`] uncovered
    /// intervals and spreads the lanes over them, evenly across the part of each that its
    /// ends' radii leave uncovered; a last small gap gets one configuration alone.
    fn cover(
        &self,
        span: [f64; 2],
        mut config_at: impl FnMut(f64, &mut Vec<f64>),
        start: Option<&ConfigMargins>,
        scratch: &mut EdgeScratch,
    ) -> EdgeReport {
        scratch.margins.resize(self.cylinder_count(), 0.0);
        scratch.end_valid = false;
        scratch.checks = 0;
        let [s0, s1] = span;
        debug_assert!(s0 <= s1, "spans run forwards");
        let whole = s1 - s0;
        let min_interval = MIN_INTERVAL * whole.max(f64::MIN_POSITIVE);
        let verdict = 'search: {
            // A radius counts only up to the length of the intervals it ends (see
            // `free_radius`).
            let checked_r0 = match start {
                Some(_) => None,
                None => match self.radius_at(s0, whole, &mut config_at, scratch) {
                    Ok(r) => Some(r),
                    Err(contact) => break 'search EdgeVerdict::Collides { s: s0, contact },
                },
            };
            let r1 = match self.radius_at(s1, whole, &mut config_at, scratch) {
                Ok(r) => r,
                Err(contact) => break 'search EdgeVerdict::Collides { s: s1, contact },
            };
            // `scratch.q` is still the configuration the end check measured.
            scratch.end_q.clone_from(&scratch.q);
            scratch.end_cylinders.clone_from(&scratch.margins);
            scratch.end_pairs.clone_from(&scratch.pair_margins);
            scratch.end_valid = true;
            // Known margins need the pair weights, which a free end's check has already made.
            self.pair_weights(scratch);
            let r0 = match start {
                Some(margins) => margins.radius(scratch, whole),
                None => checked_r0.expect("an unknown start is checked first"),
            };
            scratch.queue.clear();
            scratch.queue.push_back((s0, r0, s1, r1));
            // Taken out of the scratch for the loop, so that it can lend the rest.
            let mut open = std::mem::take(&mut scratch.open);
            let mut round = std::mem::take(&mut scratch.round);
            let verdict = 'rounds: loop {
                open.clear();
                while open.len() < LANES {
                    let Some((a, ra, b, rb)) = scratch.queue.pop_front() else {
                        break;
                    };
                    if ra + rb >= b - a {
                        continue;
                    }
                    if b - a < min_interval || scratch.checks >= MAX_CHECKS {
                        break 'rounds EdgeVerdict::Unproven { s: 0.5 * (a + b) };
                    }
                    open.push((a, ra, b, rb));
                }
                if open.is_empty() {
                    break 'rounds EdgeVerdict::Free;
                }
                // One interval left whose uncovered part is shorter than its ends' radii: one
                // configuration in the middle of that part most likely covers it, and a round
                // of four would pay for three it does not need (measured: 3–11 % fewer checks).
                if let [(a, ra, b, rb)] = open[..]
                    && (b - rb) - (a + ra) < ra + rb
                {
                    let mid = 0.5 * ((a + ra) + (b - rb));
                    let need = (mid - a).max(b - mid);
                    let rm = match self.radius_at(mid, need, &mut config_at, scratch) {
                        Ok(r) => r,
                        Err(contact) => break 'rounds EdgeVerdict::Collides { s: mid, contact },
                    };
                    scratch.queue.push_back((a, ra, mid, rm));
                    scratch.queue.push_back((mid, rm, b, rb));
                    continue;
                }
                // The first intervals take the lanes left over.
                let points_in = |i: usize| LANES / open.len() + usize::from(i < LANES % open.len());
                round.clear();
                for (i, &interval) in open.iter().enumerate() {
                    spread(interval, points_in(i), &mut round);
                }
                let radii = match self.check_round(&round, &mut config_at, scratch) {
                    Ok(radii) => radii,
                    Err((s, contact)) => break 'rounds EdgeVerdict::Collides { s, contact },
                };
                let mut lane = 0;
                for (i, &(a, ra, b, rb)) in open.iter().enumerate() {
                    let mut last = (a, ra);
                    for _ in 0..points_in(i) {
                        let here = (round[lane].0, radii[lane]);
                        scratch.queue.push_back((last.0, last.1, here.0, here.1));
                        last = here;
                        lane += 1;
                    }
                    scratch.queue.push_back((last.0, last.1, b, rb));
                }
            };
            scratch.open = open;
            scratch.round = round;
            verdict
        };
        EdgeReport {
            verdict,
            checks: scratch.checks,
        }
    }

    /// `free_radius` at parameter `s`, one configuration alone.
    fn radius_at(
        &self,
        s: f64,
        need: f64,
        config_at: &mut impl FnMut(f64, &mut Vec<f64>),
        scratch: &mut EdgeScratch,
    ) -> Result<f64, Contact> {
        scratch.q.clear();
        config_at(s, &mut scratch.q);
        scratch.checks += 1;
        self.free_radius(scratch, need)
    }

    /// Free radii of the [`LANES`] points `(s, need)` of one round, checked together. A
    /// collision ends the round with the contact of the smallest s among the lanes the batch
    /// found colliding before it stopped (at its first hit): not necessarily the first
    /// colliding point of the round.
    fn check_round(
        &self,
        round: &[(f64, f64)],
        config_at: &mut impl FnMut(f64, &mut Vec<f64>),
        scratch: &mut EdgeScratch,
    ) -> Result<[f64; LANES], (f64, Contact)> {
        // `cover` spreads every lane over the open intervals.
        debug_assert_eq!(round.len(), LANES);
        scratch.lane_q.resize(self.robot().dof(), F4::default());
        for (lane, &(s, _)) in round.iter().enumerate() {
            scratch.q.clear();
            config_at(s, &mut scratch.q);
            for (joint, value) in scratch.lane_q.iter_mut().zip(&scratch.q) {
                joint.0[lane] = *value;
            }
        }
        scratch.checks += LANES as u32;
        self.pair_weights(scratch);
        let need = F4([round[0].1, round[1].1, round[2].1, round[3].1]);
        let input = BatchInput {
            q: &scratch.lane_q,
            need,
            weights: &scratch.weights,
            pair_weights: &scratch.pair_weights,
            first_hit_ends: true,
        };
        let found = self.batch_radii(input, &mut scratch.batch);
        // The colliding lanes by s, without a list: a round's points are in order within an
        // interval, not across them.
        let mut by_s: [usize; LANES] = std::array::from_fn(|lane| lane);
        by_s.sort_by(|&x, &y| round[x].0.total_cmp(&round[y].0));
        for lane in by_s {
            // `lane_contact` has none only in a world with neither obstacles nor floor, where
            // no static margin is below 0; the lane would keep radius 0 and cover nothing.
            if let Err(hit) = found[lane]
                && let Some(contact) = self.lane_contact(hit, lane, &scratch.batch)
            {
                return Err((round[lane].0, contact));
            }
        }
        Ok(found.map(|r| r.unwrap_or(0.0)))
    }

    /// Free radius, in curve parameter, around the configuration in `scratch.q`, up to
    /// `need`; the contact (with its true distance) when it is closer than the clearance.
    ///
    /// The cover only asks whether the radii at an interval's ends add up to its length, and
    /// every interval a radius ends is at most `need` long, so a radius of `need` covers as
    /// much as any larger one: obstacles and pairs farther than that radius asks are not
    /// measured. A self pair's capsule distance, a lower bound of its cylinders' (each capsule
    /// holds its cylinder), serves as its margin while it keeps the clearance: it is a tenth
    /// of the cost of the cylinders' GJK bracket and loses radius only near the caps (measured:
    /// up to 12 % more checks, 10–35 % less search time for rrt-connect on the shipped scenes).
    /// The bracket runs where the capsules come closer than the clearance, and stops as soon
    /// as it proves the pair keeps it.
    fn free_radius(&self, scratch: &mut EdgeScratch, need: f64) -> Result<f64, Contact> {
        let clearance = self.clearance();
        let cylinders = self.pose_cylinders(&scratch.q, &mut scratch.check);
        let reach = Reach::Radius {
            need,
            weights: &scratch.weights,
        };
        let worst = self.static_margins(cylinders, &mut scratch.margins, reach);
        if let Some(contact) = worst.filter(|w| self.margin(w) < 0.0) {
            return Err(contact);
        }
        let mut radius = radius_within(&scratch.margins, &scratch.weights, need);
        self.pending_pair_weights(
            &mut scratch.pair_weights_pending,
            &scratch.joint_rates,
            &mut scratch.pair_weights,
        );
        self.pose_spheres(cylinders, &mut scratch.spheres);
        // Each pair's margin bound, kept for edges that start here (`ConfigMargins`).
        scratch.pair_margins.clear();
        for (pair, &w) in self.pairs().iter().zip(&scratch.pair_weights) {
            let [a, b] = pair.cylinders;
            let (ca, cb) = (&cylinders[a], &cylinders[b]);
            // Past this distance the pair neither collides nor shortens the radius.
            let enough = clearance + if w > 0.0 { radius * w } else { 0.0 };
            // Bounding spheres first: a subtraction and a product against the capsules'
            // two divisions and a root, and most pairs of an arm are far apart.
            let ((centre_a, reach_a), (centre_b, reach_b)) =
                (scratch.spheres[a], scratch.spheres[b]);
            let apart = enough + reach_a + reach_b;
            if (centre_a - centre_b).norm_squared() >= apart * apart {
                scratch.pair_margins.push(enough - clearance);
                continue;
            }
            let capsule = capsule_lower_bound(ca, cb);
            if capsule >= clearance {
                scratch.pair_margins.push(capsule - clearance);
                if w > 0.0 && capsule < enough {
                    radius = radius.min((capsule - clearance) / w);
                }
                continue;
            }
            // Not stopped once it proves the pair collides: the contact needs the distance,
            // and a bracket left to converge is `cylinder_cylinder_distance`'s own run (the
            // same iterations, the same bits) rather than a second one from the start.
            let (lower, _) = cylinder_cylinder_bounds(ca, cb, enough, f64::NEG_INFINITY);
            if lower < clearance {
                return Err(Contact::SelfPair(SelfDistance {
                    cylinders: [a, b],
                    distance: lower,
                }));
            }
            scratch.pair_margins.push(lower - clearance);
            if w > 0.0 {
                radius = radius.min((lower - clearance) / w);
            }
        }
        Ok(radius)
    }
}

/// Appends `n` points `(s, need)` for the uncovered interval `(a, ra, b, rb)`: spread evenly
/// across the part its ends' radii leave uncovered, each measuring as far as its longer
/// neighbouring interval (so the first point alone can reach back to `a`).
fn spread((a, ra, b, rb): (f64, f64, f64, f64), n: usize, round: &mut Vec<(f64, f64)>) {
    let (from, to) = (a + ra, b - rb);
    let at = |m: usize| match m {
        0 => a,
        m if m == n + 1 => b,
        m => from + (to - from) * (m as f64 / (n + 1) as f64),
    };
    round.extend((1..=n).map(|m| (at(m), (at(m) - at(m - 1)).max(at(m + 1) - at(m)))));
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::collision::WorldOptions;
    use crate::collision::distance::{CYLINDER_DISTANCE_TOLERANCE, cylinder_cylinder_distance};
    use crate::robot::Convention;
    use crate::scene::{BUILTIN_SCENES, builtin_scene};

    /// Random rounds on every built-in scene, with the physical world and balls only: each
    /// lane of the batch gives the reference `free_radius`'s verdict, its radius to 1e-12,
    /// and where it collides the same contact; without AVX2 the batch gives the same bits.
    #[test]
    fn the_batch_gives_the_reference_radii_and_contacts() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let (mut free, mut colliding, mut kinds) = (0, 0, [0; 3]);
        let mut ended_early = 0;
        for (name, _) in BUILTIN_SCENES {
            let scene = builtin_scene(name).expect("built in");
            // The seed's table read as standard DH too: the batch builds either convention.
            let mut standard = scene.robot.clone();
            standard.convention = Convention::Standard;
            let robots = [scene.robot.clone()]
                .into_iter()
                .chain((*name == "seed").then_some(standard));
            for (robot, options) in robots.flat_map(|robot| {
                [WorldOptions::PHYSICAL, WorldOptions::BALLS_ONLY].map(|o| (robot.clone(), o))
            }) {
                let world = CollisionWorld::new(
                    robot,
                    crate::collision::balls(&scene.obstacles),
                    &scene.ignored_obstacles(),
                    scene.clearance,
                )
                .with_world(options);
                let limits = world.robot().limits();
                let mut scratch = EdgeScratch::default();
                for _ in 0..400 {
                    scratch.joint_rates.clear();
                    scratch
                        .joint_rates
                        .extend(limits.iter().map(|_| rng.random_range(0.0..0.8)));
                    world.weights_from_joint_rates(&mut scratch);
                    world.pair_weights(&mut scratch);
                    let configs: Vec<Vec<f64>> = (0..LANES)
                        .map(|_| {
                            limits
                                .iter()
                                .map(|[lo, hi]| rng.random_range(*lo..*hi))
                                .collect()
                        })
                        .collect();
                    let need = F4([0, 1, 2, 3].map(|_| rng.random_range(0.01..1.0)));
                    scratch.lane_q = (0..limits.len())
                        .map(|j| F4([0, 1, 2, 3].map(|lane| configs[lane][j])))
                        .collect();
                    let input = BatchInput {
                        q: &scratch.lane_q,
                        need,
                        weights: &scratch.weights,
                        pair_weights: &scratch.pair_weights,
                        first_hit_ends: false,
                    };
                    let found = world.batch_radii(input, &mut scratch.batch);
                    let mut portable_scratch = BatchScratch::default();
                    // SAFETY: without AVX2 the lanes need nothing of the CPU.
                    let portable =
                        unsafe { world.batch_radii_lanes::<false>(input, &mut portable_scratch) };
                    assert_eq!(found, portable, "{name}: the same bits without AVX2");
                    // Ended at the first hit, as an edge proof asks: the lanes it finds
                    // colliding are the whole batch's, with the same hit, and the others get
                    // radius 0; with no hit it is the whole batch.
                    let ended = world.batch_radii(
                        BatchInput {
                            first_hit_ends: true,
                            ..input
                        },
                        &mut BatchScratch::default(),
                    );
                    if found.iter().all(Result::is_ok) {
                        assert_eq!(ended, found, "{name}: no hit, nothing ended");
                    } else {
                        assert!(ended.iter().any(Result::is_err), "{name}: {ended:?}");
                        for (got, whole) in ended.iter().zip(&found) {
                            match got {
                                Err(_) => assert_eq!(got, whole, "{name}"),
                                Ok(r) => assert_eq!(*r, 0.0, "{name}: {ended:?}"),
                            }
                        }
                        ended_early += usize::from(
                            ended.iter().filter(|r| r.is_err()).count()
                                < found.iter().filter(|r| r.is_err()).count(),
                        );
                    }
                    for (lane, config) in configs.iter().enumerate() {
                        scratch.q.clone_from(config);
                        scratch.margins.resize(world.cylinder_count(), 0.0);
                        match (found[lane], world.free_radius(&mut scratch, need.0[lane])) {
                            (Ok(r), Ok(want)) => {
                                assert!((r - want).abs() <= 1e-12, "{name}: {r} vs {want}");
                                free += 1;
                            }
                            (Err(hit), Err(want)) => {
                                let got = world
                                    .lane_contact(hit, lane, &scratch.batch)
                                    .expect("a contact");
                                let kind = |c: &Contact| match c {
                                    Contact::Obstacle(p) => (0, [p.cylinder, p.obstacle]),
                                    Contact::Floor(f) => (1, [f.cylinder, 0]),
                                    Contact::SelfPair(p) => (2, p.cylinders),
                                };
                                assert_eq!(kind(&got), kind(&want), "{name}: {got:?} vs {want:?}");
                                // A self pair's distance is GJK's, good to its tolerance; the
                                // others are closed forms.
                                let tolerance = match got {
                                    Contact::SelfPair(_) => CYLINDER_DISTANCE_TOLERANCE,
                                    _ => 1e-12,
                                };
                                assert!(
                                    (got.distance() - want.distance()).abs() <= tolerance,
                                    "{name}: {got:?} vs {want:?}"
                                );
                                kinds[kind(&got).0] += 1;
                                colliding += 1;
                            }
                            (got, want) => panic!("{name} {config:?}: {got:?} vs {want:?}"),
                        }
                    }
                }
            }
        }
        // Both verdicts and every kind of contact are exercised.
        assert!(
            free > 1000 && colliding > 1000,
            "{free} free, {colliding} colliding"
        );
        assert!(kinds.iter().all(|&n| n > 50), "contacts by kind: {kinds:?}");
        assert!(
            ended_early > 100,
            "{ended_early} batches ended before their last hit"
        );
    }

    /// A round's points for an uncovered interval lie in order inside the part its ends'
    /// radii leave uncovered, and each measures at least as far as both its neighbouring
    /// intervals are long, so a point whose radius reaches its need covers them alone.
    #[test]
    fn spread_points_lie_in_the_gap_and_measure_their_neighbours() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let a = rng.random_range(0.0..0.5);
            let b = a + rng.random_range(1e-6..0.5);
            let ra = rng.random_range(0.0..0.45) * (b - a);
            let rb = rng.random_range(0.0..0.45) * (b - a);
            let n = rng.random_range(1..=LANES);
            let mut round = Vec::new();
            spread((a, ra, b, rb), n, &mut round);
            assert_eq!(round.len(), n);
            let knots: Vec<f64> = [a]
                .into_iter()
                .chain(round.iter().map(|p| p.0))
                .chain([b])
                .collect();
            for (m, &(s, need)) in round.iter().enumerate() {
                assert!(
                    s > a + ra - 1e-15 && s < b - rb + 1e-15,
                    "{s} outside the gap"
                );
                let (before, after) = (knots[m + 1] - knots[m], knots[m + 2] - knots[m + 1]);
                assert!(before > 0.0 && after > 0.0, "points in order");
                assert!(
                    need >= before && need >= after,
                    "{need} < {before} or {after}"
                );
            }
        }
    }

    /// Margins measured at a free configuration give every edge from it no longer than they
    /// were measured for at least the start radius that checking it would, so
    /// the same verdicts with a check fewer: exactly one fewer, the same place and contact,
    /// where the edge collides at its end. They never exceed the exact margins; a
    /// configuration that is not free has none.
    #[test]
    fn full_margins_save_the_start_check() {
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        let (mut edges, mut at_end, mut not_free) = (0, 0, 0);
        let (mut fresh_checks, mut known_checks) = (0, 0);
        for (name, _) in BUILTIN_SCENES {
            let scene = builtin_scene(name).expect("built in");
            for options in [WorldOptions::PHYSICAL, WorldOptions::BALLS_ONLY] {
                let world = scene.collision_world().with_world(options);
                let limits = world.robot().limits();
                let mut scratch = EdgeScratch::default();
                // Each joint its own reach, as RRT-Connect's weighted steps give them.
                let reach: Vec<f64> = limits.iter().map(|_| rng.random_range(0.3..1.2)).collect();
                let random = |rng: &mut ChaCha8Rng| -> Vec<f64> {
                    limits
                        .iter()
                        .map(|[lo, hi]| rng.random_range(*lo..*hi))
                        .collect()
                };
                for _ in 0..500 {
                    let a = random(&mut rng);
                    let free = world.is_free(&a, &mut Scratch::default());
                    let Some(margins) = world.margins_at(&a, &reach, &mut scratch) else {
                        assert!(!free, "{name}: {a:?} is free");
                        not_free += 1;
                        continue;
                    };
                    assert!(free, "{name}: {a:?} collides");
                    // Lower bounds: never above the exact margins.
                    let mut exact = vec![0.0; world.cylinder_count()];
                    world.cylinder_margins(&a, &mut Scratch::default(), &mut exact);
                    for (k, (m, e)) in margins.cylinders.iter().zip(&exact).enumerate() {
                        assert!(m <= &(e + 1e-12), "{name}: cylinder {k}: {m} > {e}");
                    }
                    let mut poses = Scratch::default();
                    let cylinders = world.pose_cylinders(&a, &mut poses);
                    for (pair, m) in world.pairs().iter().zip(&margins.pairs) {
                        let [i, j] = pair.cylinders;
                        let e = cylinder_cylinder_distance(&cylinders[i], &cylinders[j])
                            - world.clearance();
                        assert!(
                            *m <= e + CYLINDER_DISTANCE_TOLERANCE,
                            "{name}: pair {i}-{j}: {m} > {e}"
                        );
                    }
                    // Short edges, and as long as the margins serve.
                    let towards = random(&mut rng);
                    let within = a
                        .iter()
                        .zip(&towards)
                        .zip(&reach)
                        .map(|((x, y), r)| r / (y - x).abs())
                        .fold(f64::INFINITY, f64::min);
                    let step = rng.random_range(0.2..1.0) * within;
                    let b: Vec<f64> = a
                        .iter()
                        .zip(&towards)
                        .map(|(x, y)| x + step.min(1.0) * (y - x))
                        .collect();
                    let fresh = world.prove_edge(&a, &b, &mut scratch);
                    let checked_radius = {
                        scratch.q.clone_from(&a);
                        world.free_radius(&mut scratch, 1.0).expect("a is free")
                    };
                    let known = world.prove_edge_from(&a, Some(&margins), &b, &mut scratch);
                    let known_radius = margins.radius(&scratch, 1.0);
                    assert!(
                        known_radius >= checked_radius - 1e-12,
                        "{name}: {known_radius} < {checked_radius}"
                    );
                    assert_eq!(known.is_free(), fresh.is_free(), "{name} {a:?} -> {b:?}");
                    if let EdgeVerdict::Collides { s: 1.0, .. } = fresh.verdict {
                        assert_eq!(known.verdict, fresh.verdict, "{name}");
                        assert_eq!(known.checks + 1, fresh.checks, "{name}");
                        at_end += 1;
                    }
                    edges += 1;
                    fresh_checks += fresh.checks;
                    known_checks += known.checks;
                }
            }
        }
        assert!(
            at_end > 200 && edges - at_end > 2000 && not_free > 1000,
            "{edges} edges, {at_end} blocked at the end, {not_free} starts not free"
        );
        assert!(
            known_checks + edges <= fresh_checks,
            "{known_checks} checks from known margins, {fresh_checks} fresh, {edges} edges"
        );
    }

    /// Rates that bound nothing prove nothing, and leave no end margins behind.
    #[test]
    fn a_curve_whose_rates_bound_nothing_is_unproven() {
        let scene = builtin_scene("seed").expect("built in");
        let world = scene.collision_world();
        let mut scratch = EdgeScratch::default();
        let start = scene.start.clone();
        let end: Vec<f64> = start.iter().map(|q| q + 0.01).collect();
        assert!(world.prove_edge(&start, &end, &mut scratch).is_free());
        assert!(scratch.end_margins(&end).is_some());
        for bad in [f64::INFINITY, f64::NAN, -1.0] {
            let mut rates = vec![0.01; start.len()];
            rates[3] = bad;
            let at = |s: f64, q: &mut Vec<f64>| {
                q.extend(start.iter().zip(&end).map(|(a, b)| a + s * (b - a)));
            };
            let report = world.prove_curve_by_joint_rates([0.0, 1.0], at, &rates, &mut scratch);
            assert_eq!(
                report.verdict,
                EdgeVerdict::Unproven { s: 0.0 },
                "rate {bad}"
            );
            assert_eq!(report.checks, 0);
            assert!(scratch.end_margins(&end).is_none());
        }
    }
}
