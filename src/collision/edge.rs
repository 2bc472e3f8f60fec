//! Proven-free edges by conservative advancement (Schwarzer, Saha & Latombe's adaptive
//! dynamic collision checking).
//!
//! Guarantee: along the straight joint-space edge q(s) = a + s (b - a), s in [0, 1], a point
//! of cylinder k moves by at most `w_k |s1 - s0|`, where `w_k = Σ_j |b_j - a_j| R_kj` and
//! `R_kj` bounds the distance of cylinder k from joint j's axis (see `CollisionWorld`). The
//! distance between a moving solid and a fixed one changes no faster than the solid's points
//! move, so if cylinder k's margin (distance − clearance) at s0 is m_k ≥ 0, every s with
//! `w_k |s - s0| ≤ m_k` keeps cylinder k at least the clearance away. An interval [s0, s1]
//! is therefore free when the free radii of its ends, `min_k m_k / w_k`, add up to its
//! length. Intervals that are not covered are split at their midpoint, breadth first, so a
//! collision in the middle of an edge is found after few checks. `Free` is only returned
//! when every s in [0, 1] is covered; floating-point rounding of the margins is the only
//! slack (≈1e-15 m).

use std::collections::VecDeque;

use super::world::{CollisionWorld, PairDistance, Scratch};

/// Intervals shorter than this (in edge parameter) are not split further: the edge is then
/// reported unproven, which callers treat as blocked.
const MIN_INTERVAL: f64 = 1e-9;
/// Upper bound on configuration checks per edge, so a grazing contact cannot stall a query.
const MAX_CHECKS: u32 = 1 << 16;

/// What proving an edge found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeVerdict {
    Free,
    /// A configuration at edge parameter `s` is closer than the clearance.
    Collides { s: f64, pair: PairDistance },
    /// Neither proven free nor a collision found within the budget (a grazing contact).
    Unproven { s: f64 },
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

/// Reusable buffers for edge proofs, one per thread.
#[derive(Debug, Clone, Default)]
pub struct EdgeScratch {
    check: Scratch,
    margins: Vec<f64>,
    weights: Vec<f64>,
    q: Vec<f64>,
    queue: VecDeque<(f64, f64, f64, f64)>,
}

impl CollisionWorld {
    /// Proves the straight joint-space edge from `a` to `b` free, or finds where it is not.
    pub fn prove_edge(&self, a: &[f64], b: &[f64], scratch: &mut EdgeScratch) -> EdgeReport {
        let cylinders = self.cylinder_count();
        scratch.margins.resize(cylinders, 0.0);
        scratch.weights.clear();
        for k in 0..cylinders {
            let w = a
                .iter()
                .zip(b)
                .enumerate()
                .map(|(j, (x, y))| (y - x).abs() * self.motion_radius(k, j))
                .sum::<f64>();
            scratch.weights.push(w);
        }
        let mut checks = 0u32;
        let verdict = 'search: {
            let r0 = match self.free_radius(a, b, 0.0, scratch, &mut checks) {
                Ok(r) => r,
                Err(pair) => break 'search EdgeVerdict::Collides { s: 0.0, pair },
            };
            let r1 = match self.free_radius(a, b, 1.0, scratch, &mut checks) {
                Ok(r) => r,
                Err(pair) => break 'search EdgeVerdict::Collides { s: 1.0, pair },
            };
            scratch.queue.clear();
            scratch.queue.push_back((0.0, r0, 1.0, r1));
            while let Some((s0, r0, s1, r1)) = scratch.queue.pop_front() {
                if r0 + r1 >= s1 - s0 {
                    continue;
                }
                let mid = 0.5 * (s0 + s1);
                if s1 - s0 < MIN_INTERVAL || checks >= MAX_CHECKS {
                    break 'search EdgeVerdict::Unproven { s: mid };
                }
                match self.free_radius(a, b, mid, scratch, &mut checks) {
                    Ok(rm) => {
                        scratch.queue.push_back((s0, r0, mid, rm));
                        scratch.queue.push_back((mid, rm, s1, r1));
                    }
                    Err(pair) => break 'search EdgeVerdict::Collides { s: mid, pair },
                }
            }
            EdgeVerdict::Free
        };
        EdgeReport { verdict, checks }
    }

    /// Free radius, in edge parameter, around the configuration at `s`; the colliding pair
    /// (with its true distance) when that configuration is closer than the clearance.
    fn free_radius(
        &self,
        a: &[f64],
        b: &[f64],
        s: f64,
        scratch: &mut EdgeScratch,
        checks: &mut u32,
    ) -> Result<f64, PairDistance> {
        *checks += 1;
        scratch.q.clear();
        scratch.q.extend(a.iter().zip(b).map(|(x, y)| x + s * (y - x)));
        let worst = self.cylinder_margins(&scratch.q, &mut scratch.check, &mut scratch.margins);
        if let Some(pair) = worst.filter(|w| w.distance < 0.0) {
            return Err(PairDistance {
                distance: pair.distance + self.clearance(),
                ..pair
            });
        }
        Ok(scratch
            .margins
            .iter()
            .zip(&scratch.weights)
            .map(|(m, w)| if *w > 0.0 { m / w } else { f64::INFINITY })
            .fold(f64::INFINITY, f64::min))
    }
}
