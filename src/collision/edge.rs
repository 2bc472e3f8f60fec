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

/// Intervals shorter than this fraction of the span are not split further: the edge is then
/// reported unproven, which callers treat as blocked.
const MIN_INTERVAL: f64 = 1e-9;
/// Upper bound on configuration checks per edge, so a grazing contact cannot stall a query.
const MAX_CHECKS: u32 = 1 << 16;

/// What proving an edge found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeVerdict {
    Free,
    /// A configuration at edge parameter `s` is closer than the clearance.
    Collides {
        s: f64,
        pair: PairDistance,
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

/// Reusable buffers for edge proofs, one per thread.
#[derive(Debug, Clone, Default)]
pub struct EdgeScratch {
    check: Scratch,
    margins: Vec<f64>,
    weights: Vec<f64>,
    q: Vec<f64>,
    queue: VecDeque<(f64, f64, f64, f64)>,
    checks: u32,
}

impl CollisionWorld {
    /// Proves the straight joint-space edge from `a` to `b` free, or finds where it is not.
    pub fn prove_edge(&self, a: &[f64], b: &[f64], scratch: &mut EdgeScratch) -> EdgeReport {
        scratch.weights.clear();
        for k in 0..self.cylinder_count() {
            let w = a
                .iter()
                .zip(b)
                .enumerate()
                .map(|(j, (x, y))| (y - x).abs() * self.motion_radius(k, j))
                .sum::<f64>();
            scratch.weights.push(w);
        }
        self.cover(
            [0.0, 1.0],
            |s, q| q.extend(a.iter().zip(b).map(|(x, y)| x + s * (y - x))),
            scratch,
        )
    }

    /// Proves a joint-space curve free over the parameter interval `span`.
    ///
    /// `config_at(s, q)` appends the configuration at parameter s to the empty `q`;
    /// `weights[k]` must bound how far any point of cylinder k moves per unit of s anywhere on
    /// the interval (metres per unit). The cover argument of the module comment then applies
    /// unchanged: an edge is the case `weights[k] = Σ_j |b_j − a_j| R_kj` on [0, 1].
    pub fn prove_curve(
        &self,
        span: [f64; 2],
        config_at: impl FnMut(f64, &mut Vec<f64>),
        weights: &[f64],
        scratch: &mut EdgeScratch,
    ) -> EdgeReport {
        scratch.weights.clear();
        scratch.weights.extend_from_slice(weights);
        self.cover(span, config_at, scratch)
    }

    /// The cover search over `span`, with `scratch.weights` already set.
    fn cover(
        &self,
        span: [f64; 2],
        mut config_at: impl FnMut(f64, &mut Vec<f64>),
        scratch: &mut EdgeScratch,
    ) -> EdgeReport {
        scratch.margins.resize(self.cylinder_count(), 0.0);
        let min_interval = MIN_INTERVAL * (span[1] - span[0]).abs().max(f64::MIN_POSITIVE);
        scratch.checks = 0;
        let mut radius_at = |s: f64, scratch: &mut EdgeScratch| {
            scratch.q.clear();
            config_at(s, &mut scratch.q);
            self.free_radius(scratch)
        };
        let verdict = 'search: {
            let r0 = match radius_at(span[0], scratch) {
                Ok(r) => r,
                Err(pair) => break 'search EdgeVerdict::Collides { s: span[0], pair },
            };
            let r1 = match radius_at(span[1], scratch) {
                Ok(r) => r,
                Err(pair) => break 'search EdgeVerdict::Collides { s: span[1], pair },
            };
            scratch.queue.clear();
            scratch.queue.push_back((span[0], r0, span[1], r1));
            while let Some((s0, r0, s1, r1)) = scratch.queue.pop_front() {
                if r0 + r1 >= s1 - s0 {
                    continue;
                }
                let mid = 0.5 * (s0 + s1);
                if s1 - s0 < min_interval || scratch.checks >= MAX_CHECKS {
                    break 'search EdgeVerdict::Unproven { s: mid };
                }
                match radius_at(mid, scratch) {
                    Ok(rm) => {
                        scratch.queue.push_back((s0, r0, mid, rm));
                        scratch.queue.push_back((mid, rm, s1, r1));
                    }
                    Err(pair) => break 'search EdgeVerdict::Collides { s: mid, pair },
                }
            }
            EdgeVerdict::Free
        };
        EdgeReport {
            verdict,
            checks: scratch.checks,
        }
    }

    /// Free radius, in curve parameter, around the configuration in `scratch.q`; the
    /// colliding pair (with its true distance) when it is closer than the clearance.
    fn free_radius(&self, scratch: &mut EdgeScratch) -> Result<f64, PairDistance> {
        scratch.checks += 1;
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
