//! TOPP-RA on the grid: controllable sets in a backward pass, then a greedy forward pass.
//!
//! State x = u̇², control w = ü, constant on each interval, so x_{i+1} = x_i + 2 Δ_i w_i.
//! Each stage is a linear program in (x_i, w_i); every constraint reads `w <= offset + slope x`
//! (upper) or `w >= ..` (lower), so feasibility in x is `F(x) = max lower - min upper <= 0`
//! with F convex and piecewise linear. Its largest (smallest) root is found exactly by Newton
//! steps on the active pieces, which move monotonically and end on a vertex after a few steps.
//!
//! The constraints hold on the whole interval. On it, the joint acceleration
//! f(u) = q' w + q'' x(u) has f'' = 5 q''' w + q'''' x, and the squared velocity
//! φ(u) = q'² x(u) has φ'' = 2 (q''² + q' q''') x + 8 q' q'' w; a function exceeds the larger
//! of its end values by at most Δ²/8 max|g''| (linear interpolation error). With the
//! interval's bounds B_k of |q^(k)| and x(u) <= x_i + 2 Δ |w|, each end value plus that
//! excess is linear in (x_i, w_i, |w_i|): four acceleration and two velocity constraints
//! per end and joint, exact at the grid points up to O(Δ²).

use super::super::TrajError;
use super::grid::{Grid, JointSpan};

/// Every limit is used times this, so that rounding can never carry a value across it.
pub(super) const LIMIT_MARGIN: f64 = 1.0 - 1e-6;

/// Newton steps on one stage before giving up (each lands on a new piece of F; there are at
/// most a few dozen).
const NEWTON_STEPS: usize = 200;

/// The joint limits as given (the margin is applied here).
pub(super) struct SolverLimits<'a> {
    pub v: &'a [f64],
    pub a: &'a [f64],
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Velocity,
    Acceleration,
}

/// Which limit of which joint a bound comes from, for error messages.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Why {
    kind: Kind,
    joint: usize,
}

/// An upper bound on x at a grid point.
#[derive(Clone, Copy, Debug)]
struct Cap {
    x: f64,
    why: Why,
}

impl Cap {
    fn lower(&mut self, x: f64, kind: Kind, joint: usize) {
        if x < self.x {
            *self = Cap {
                x,
                why: Why { kind, joint },
            };
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Source {
    Limit(Why),
    /// The controllable set of the next grid point.
    Next,
}

#[derive(Clone, Copy, Debug)]
struct Line {
    offset: f64,
    slope: f64,
    source: Source,
}

/// One stage's constraints on (x, w) with x in [0, x_hi].
#[derive(Default)]
struct Stage {
    lower: Vec<Line>,
    upper: Vec<Line>,
    x_hi: f64,
}

impl Stage {
    /// The constraints of interval i (module header) and x_{i+1} in `next`.
    fn fill(&mut self, grid: &Grid, i: usize, limits: &SolverLimits, next: [f64; 2]) {
        self.lower.clear();
        self.upper.clear();
        let len = grid.intervals[i].len;
        let excess = len * len / 8.0;
        for j in 0..grid.dof {
            let JointSpan { d1, d2, bound: b } = *grid.span(i, j);
            let a = limits.a[j] * LIMIT_MARGIN;
            let v = limits.v[j] * LIMIT_MARGIN;
            let accel = Source::Limit(Why {
                kind: Kind::Acceleration,
                joint: j,
            });
            let speed = Source::Limit(Why {
                kind: Kind::Velocity,
                joint: j,
            });
            // |f''| <= r1 |w| + r2 x, |φ''| <= p1 |w| + p2 x (times Δ²/8 below).
            let (r1, r2) = (excess * (5.0 * b[2] + 2.0 * len * b[3]), excess * b[3]);
            let curvature = 2.0 * (b[1] * b[1] + b[0] * b[2]);
            let (p1, p2) = (
                excess * (2.0 * len * curvature + 8.0 * b[0] * b[1]),
                excess * curvature,
            );
            for end in 0..2 {
                // x at this end is x + shift w.
                let shift = 2.0 * len * end as f64;
                for s2 in [1.0, -1.0] {
                    for s1 in [1.0, -1.0] {
                        // s1 (q' w + q'' x_e) + s2 r1 w + r2 x <= a.
                        let aw = s1 * (d1[end] + d2[end] * shift) + s2 * r1;
                        self.push(aw, s1 * d2[end] + r2, a, accel);
                    }
                    // q'² x_e + s2 p1 w + p2 x <= v².
                    let q2 = d1[end] * d1[end];
                    self.push(q2 * shift + s2 * p1, q2 + p2, v * v, speed);
                }
            }
        }
        self.push(2.0 * len, 1.0, next[1], Source::Next);
        self.push(-2.0 * len, -1.0, -next[0], Source::Next);
    }

    /// Adds `aw w + bx x <= c`.
    fn push(&mut self, aw: f64, bx: f64, c: f64, source: Source) {
        let line = Line {
            offset: c / aw,
            slope: -bx / aw,
            source,
        };
        if aw > 0.0 {
            self.upper.push(line);
        } else if aw < 0.0 {
            self.lower.push(line);
        } else if bx > 0.0 {
            self.x_hi = self.x_hi.min(c / bx);
        }
    }

    /// (max lower, its index, min upper, its index) at x.
    fn bounds(&self, x: f64) -> (f64, usize, f64, usize) {
        let pick = |lines: &[Line], better: fn(f64, f64) -> bool, start: f64| {
            let mut best = (start, 0);
            for (k, line) in lines.iter().enumerate() {
                let v = line.offset + line.slope * x;
                if better(v, best.0) {
                    best = (v, k);
                }
            }
            best
        };
        let (l, li) = pick(&self.lower, |v, b| v > b, f64::NEG_INFINITY);
        let (u, ui) = pick(&self.upper, |v, b| v < b, f64::INFINITY);
        (l, li, u, ui)
    }

    /// The joint limit among the two active constraints, if any.
    fn blame(&self, li: usize, ui: usize) -> Source {
        match self.lower[li].source {
            Source::Next => self.upper[ui].source,
            limit => limit,
        }
    }

    /// F(x) = max lower - min upper, the rounding allowance of that difference, the slope
    /// of the active pieces and the limit to blame.
    fn gap(&self, x: f64) -> (f64, f64, f64, Source) {
        let (l, li, u, ui) = self.bounds(x);
        let (lower, upper) = (&self.lower[li], &self.upper[ui]);
        let size = |line: &Line| line.offset.abs() + (line.slope * x).abs();
        (
            l - u,
            1e-12 * (size(lower) + size(upper)),
            lower.slope - upper.slope,
            self.blame(li, ui),
        )
    }

    /// Newton's method on F from `x` towards the feasible interval (`up`: from below).
    /// Ok(x, source of the bound, None where x is the start) or Err(source) when empty.
    ///
    /// In exact arithmetic Newton never steps past the root (F is convex); near-vertical
    /// constraints of very short intervals can make rounding do so, which `rescue` catches.
    fn extreme(&self, start: f64, up: bool) -> Result<(f64, Option<Source>), Source> {
        let edge = if up { self.x_hi } else { 0.0 };
        let (mut x, mut previous) = (start, start);
        for _ in 0..NEWTON_STEPS {
            let (gap, tol, slope, blame) = self.gap(x);
            if gap <= tol {
                // Just past x towards the last infeasible point F must be positive again;
                // if not, the step overshot and the boundary lies beyond.
                let past = (previous - x)
                    .abs()
                    .min(1e-9 * x.abs().max(f64::MIN_POSITIVE));
                let probe = x + past.copysign(previous - x);
                let (probe_gap, probe_tol, ..) = self.gap(probe);
                if x != start && probe_gap <= probe_tol {
                    x = self.boundary(probe, previous);
                }
                return Ok((x, (x != start).then_some(blame)));
            }
            let towards = if up { slope < 0.0 } else { slope > 0.0 };
            if !towards || x == edge {
                return if x == start {
                    Err(blame)
                } else {
                    self.rescue(x, previous)
                        .ok_or(blame)
                        .map(|x| (x, Some(blame)))
                };
            }
            previous = x;
            let next = x - gap / slope;
            x = if up { next.min(edge) } else { next.max(edge) };
        }
        Err(self.gap(x).3)
    }

    /// A feasible point between `a` and `b` (where F > 0) if there is one: F is convex, so
    /// golden-section search finds its minimum; then the boundary towards `b`.
    fn rescue(&self, a: f64, b: f64) -> Option<f64> {
        let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (a, b);
        for _ in 0..100 {
            let (c, d) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if self.gap(c).0 < self.gap(d).0 {
                hi = d;
            } else {
                lo = c;
            }
        }
        let (gap, tol, ..) = self.gap(lo);
        (gap <= tol).then(|| self.boundary(lo, b))
    }

    /// Bisection between a feasible `inside` and an infeasible `outside`: the last feasible.
    fn boundary(&self, mut inside: f64, mut outside: f64) -> f64 {
        // Enough halvings to come down from a cap of 1e24 to rounding level.
        for _ in 0..200 {
            let mid = 0.5 * (inside + outside);
            if mid == inside || mid == outside {
                break;
            }
            let (gap, tol, ..) = self.gap(mid);
            if gap <= tol {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    }
}

/// The time-optimal x = u̇² at every grid point for the given boundary values.
pub(super) fn solve(
    grid: &Grid,
    limits: &SolverLimits,
    x_start: f64,
    x_end: f64,
) -> Result<Vec<f64>, TrajError> {
    let n = grid.intervals.len();
    let caps = point_caps(grid, limits);
    for (k, x, end) in [(0, x_start, "start"), (n, x_end, "end")] {
        if x > caps[k].x {
            let reason = format!("at the {end} path velocity {}", x.sqrt());
            return Err(infeasible(caps[k].why, limits, reason));
        }
    }
    // Backward: the controllable set K_i = [lo, hi] of each grid point.
    let mut sets = vec![[0.0; 2]; n + 1];
    let mut why_hi = vec![caps[n].why; n + 1];
    let mut why_lo = why_hi.clone();
    sets[n] = [x_end, x_end];
    let mut stage = Stage::default();
    let reaching_end = || format!("reaching the end path velocity {}", x_end.sqrt());
    for i in (0..n).rev() {
        if grid.intervals[i].stationary {
            sets[i] = [0.0, caps[i].x];
            why_hi[i] = caps[i].why;
            continue;
        }
        stage.x_hi = caps[i].x;
        stage.fill(grid, i, limits, sets[i + 1]);
        let resolve = |s: Source, next: Why| match s {
            Source::Limit(why) => why,
            Source::Next => next,
        };
        let (hi, hi_source) = stage
            .extreme(stage.x_hi, false)
            .map_err(|s| infeasible(resolve(s, why_lo[i + 1]), limits, reaching_end()))?;
        let (lo, lo_source) = stage
            .extreme(0.0, true)
            .map_err(|s| infeasible(resolve(s, why_lo[i + 1]), limits, reaching_end()))?;
        sets[i] = [lo, hi];
        why_hi[i] = hi_source.map_or(caps[i].why, |s| resolve(s, why_hi[i + 1]));
        why_lo[i] = lo_source.map_or(why_lo[i + 1], |s| resolve(s, why_lo[i + 1]));
    }
    let slack = |x: f64| 1e-9 * x + 1e-300;
    if x_start > sets[0][1] + slack(sets[0][1]) {
        let reason = format!("braking from the start path velocity {}", x_start.sqrt());
        return Err(infeasible(why_hi[0], limits, reason));
    }
    if x_start < sets[0][0] - slack(sets[0][0]) {
        return Err(infeasible(why_lo[0], limits, reaching_end()));
    }
    // Forward: the largest control that stays controllable.
    let mut x = vec![0.0; n + 1];
    x[0] = x_start;
    for i in 0..n {
        let [lo, hi] = sets[i + 1];
        if grid.intervals[i].stationary {
            // No time passes: the path speed may jump (q' = 0 on both sides).
            x[i + 1] = if hi.is_finite() { hi } else { 0.0 };
            continue;
        }
        stage.x_hi = caps[i].x;
        stage.fill(grid, i, limits, sets[i + 1]);
        let (_, _, w, _) = stage.bounds(x[i]);
        x[i + 1] = (x[i] + 2.0 * grid.intervals[i].len * w)
            .min(hi)
            .max(lo)
            .max(0.0);
    }
    Ok(x)
}

/// Upper bounds of x at each grid point: the velocity limits there, from both neighbouring
/// intervals (q'² x + Δ²/8 (..) x <= v², the |w| term dropped); zero where the curve's
/// velocity jumps.
fn point_caps(grid: &Grid, limits: &SolverLimits) -> Vec<Cap> {
    let n = grid.intervals.len();
    let free = Cap {
        x: f64::INFINITY,
        why: Why {
            kind: Kind::Velocity,
            joint: 0,
        },
    };
    let mut caps = vec![free; n + 1];
    for (i, iv) in grid.intervals.iter().enumerate() {
        if iv.stationary {
            continue;
        }
        let excess = iv.len * iv.len / 8.0;
        for joint in 0..grid.dof {
            let JointSpan { d1, bound: b, .. } = *grid.span(i, joint);
            let v = limits.v[joint] * LIMIT_MARGIN;
            let curvature = excess * 2.0 * (b[1] * b[1] + b[0] * b[2]);
            for (end, k) in [(0, i), (1, i + 1)] {
                let denominator = d1[end] * d1[end] + curvature;
                if denominator > 0.0 {
                    caps[k].lower(v * v / denominator, Kind::Velocity, joint);
                }
            }
        }
    }
    for (cap, &rest) in caps.iter_mut().zip(&grid.forced_rest) {
        if rest {
            cap.x = 0.0;
        }
    }
    caps
}

fn infeasible(why: Why, limits: &SolverLimits, reason: String) -> TrajError {
    let j = why.joint;
    let limit = match why.kind {
        Kind::Velocity => format!("velocity limit {} rad/s", limits.v[j]),
        Kind::Acceleration => format!("acceleration limit {} rad/s²", limits.a[j]),
    };
    TrajError::Infeasible {
        limit,
        joint: j,
        reason,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::reference::Rng;

    #[test]
    fn stage_extremes_bound_the_feasible_interval_exactly() {
        let mut rng = Rng::new(21);
        let source = Source::Next;
        let (mut feasible, mut empty) = (0, 0);
        for _ in 0..300 {
            let mut stage = Stage {
                x_hi: 10.0,
                ..Default::default()
            };
            for _ in 0..12 {
                let (aw, bx) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
                stage.push(aw, bx, rng.uniform(0.0, 2.0), source);
            }
            // x_{i+1} = x + 2 w in [lo, hi]: one line on either side at least.
            let (lo, hi) = (rng.uniform(0.0, 3.0), rng.uniform(3.0, 8.0));
            stage.push(2.0, 1.0, hi, source);
            stage.push(-2.0, -1.0, -lo, source);
            let steps = 200_000;
            let ok: Vec<f64> = (0..=steps)
                .map(|k| 10.0 * k as f64 / steps as f64)
                .filter(|&x| {
                    let (l, _, u, _) = stage.bounds(x);
                    l <= u
                })
                .collect();
            let (top, bottom) = (stage.extreme(stage.x_hi, false), stage.extreme(0.0, true));
            match ok.first().zip(ok.last()) {
                None => {
                    assert!(top.is_err() && bottom.is_err());
                    empty += 1;
                }
                Some((&first, &last)) => {
                    let (top, bottom) = (top.expect("feasible").0, bottom.expect("feasible").0);
                    // Exact up to the sampling step.
                    assert!(top >= last - 1e-12 && top < last + 1e-4, "{top} vs {last}");
                    assert!(bottom <= first + 1e-12 && bottom > first - 1e-4);
                    let (l, _, u, _) = stage.bounds(top);
                    assert!(l - u <= 1e-12 * (l.abs() + u.abs()));
                    feasible += 1;
                }
            }
        }
        assert!(feasible > 50 && empty > 20, "{feasible} {empty}");
    }
}
