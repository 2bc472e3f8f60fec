//! The path-parameter grid: every break of the curve is a grid point, so each interval lies
//! inside one polynomial piece. Each interval carries, per joint, the path derivatives at its
//! ends and guaranteed bounds of the derivatives over it (Bernstein control points: the
//! convex-hull property).

use super::super::{PiecewisePoly, Trapezoid, bernstein};
use rayon::prelude::*;

use super::compose::compose_into;

/// Grid intervals per curve piece at least: two let the path speed rise and fall inside a
/// piece that starts and ends at rest.
const MIN_INTERVALS_PER_PIECE: usize = 2;

/// Grading of the grid towards a rest (see `piece_grid`): 2 measured best, 1 is uniform.
const REST_GRADING: f64 = 2.0;

/// Path derivatives bounded per interval: first to fourth.
pub(super) const ORDERS: usize = 4;

/// One joint over one interval: q' and q'' at both ends (one-sided at curve breaks) and
/// guaranteed bounds of |d^k q / du^k| over the interval, `bound[k - 1]` for k = 1..=ORDERS.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct JointSpan {
    pub d1: [f64; 2],
    pub d2: [f64; 2],
    pub bound: [f64; ORDERS],
}

/// One grid interval: `[s0, s1]` of normalised time inside curve piece `piece`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Interval {
    pub piece: usize,
    pub s0: f64,
    pub s1: f64,
    /// Its length in the path parameter, `h_piece (s1 - s0)`.
    pub len: f64,
    /// No joint moves on it (q' ≡ 0): it takes no time and constrains nothing.
    pub stationary: bool,
}

pub(super) struct Grid {
    /// Grid points u_0 = 0 < .. < u_N = T_curve.
    pub u: Vec<f64>,
    pub intervals: Vec<Interval>,
    pub dof: usize,
    /// `[interval * dof + joint]`.
    spans: Vec<JointSpan>,
    /// Grid index of each curve break (the curve's `breaks()`, in order).
    pub break_points: Vec<usize>,
    /// Grid points where q' jumps (a curve that is not C1 there): the path must stop.
    pub forced_rest: Vec<bool>,
    /// Whether q' and q'' are continuous at every break (continuous accelerations possible).
    pub c2: bool,
}

impl Grid {
    /// About `intervals` intervals, spread over the pieces in proportion to an estimate of
    /// the time each takes under the limits.
    pub fn new(curve: &PiecewisePoly, intervals: usize, v_max: &[f64], a_max: &[f64]) -> Self {
        let dof = curve.dof();
        let weights = piece_times(curve, v_max, a_max);
        let total: f64 = weights.iter().sum();
        let mut grid = Grid {
            u: vec![0.0],
            intervals: Vec::new(),
            dof,
            spans: Vec::new(),
            break_points: vec![0],
            forced_rest: vec![false],
            c2: true,
        };
        // Where the intervals lie first; their bounds, the bulk of the work, in parallel.
        let mut places = Vec::new();
        for (piece, (&h, &start)) in curve.durations().iter().zip(curve.breaks()).enumerate() {
            let share = if total > 0.0 {
                weights[piece] / total
            } else {
                0.0
            };
            let n = ((intervals as f64 * share).ceil() as usize).max(MIN_INTERVALS_PER_PIECE);
            let s = piece_grid(curve, piece, n);
            for pair in s.windows(2) {
                places.push((piece, pair[0], pair[1]));
                grid.u.push(if pair[1] == 1.0 {
                    curve.breaks()[piece + 1]
                } else {
                    start + h * pair[1]
                });
                grid.forced_rest.push(false);
            }
            grid.break_points.push(grid.u.len() - 1);
        }
        let measured: Vec<(Interval, Vec<JointSpan>)> = places
            .into_par_iter()
            .map_init(Polynomials::default, |buffers, (piece, s0, s1)| {
                measure_interval(curve, piece, s0, s1, buffers)
            })
            .collect();
        grid.spans.reserve(measured.len() * dof);
        for (interval, spans) in measured {
            grid.intervals.push(interval);
            grid.spans.extend(spans);
        }
        grid.mark_breaks(curve);
        grid
    }

    /// Marks interior breaks where q' jumps (forced rest) and records whether q'' is continuous.
    fn mark_breaks(&mut self, curve: &PiecewisePoly) {
        let scale = |order: usize| {
            self.spans
                .iter()
                .map(|s| s.bound[order - 1])
                .fold(0.0, f64::max)
        };
        let (v_scale, a_scale) = (scale(1), scale(2));
        for piece in 1..curve.durations().len() {
            let jump = |order: usize, floor: f64| {
                let left = curve.piece_derivative(piece - 1, curve.durations()[piece - 1], order);
                let right = curve.piece_derivative(piece, 0.0, order);
                let size = left
                    .iter()
                    .chain(&right)
                    .fold(0.0_f64, |m, v| m.max(v.abs()));
                let gap = left
                    .iter()
                    .zip(&right)
                    .fold(0.0_f64, |m, (l, r)| m.max((l - r).abs()));
                gap > 1e-6 * size + floor
            };
            if jump(1, 1e-12 * v_scale) {
                self.forced_rest[self.break_points[piece]] = true;
                self.c2 = false;
            }
            if jump(2, 1e-9 * a_scale) {
                self.c2 = false;
            }
        }
    }

    pub fn span(&self, interval: usize, joint: usize) -> &JointSpan {
        &self.spans[interval * self.dof + joint]
    }
}

/// Coefficient buffers one thread reuses from interval to interval, instead of two
/// allocations per joint and one per interval.
#[derive(Default)]
struct Polynomials {
    local: Vec<f64>,
    velocity: Vec<f64>,
    control: Vec<f64>,
}

/// Interval `[s0, s1]` of curve piece `piece` and its spans, one per joint.
fn measure_interval(
    curve: &PiecewisePoly,
    piece: usize,
    s0: f64,
    s1: f64,
    buffers: &mut Polynomials,
) -> (Interval, Vec<JointSpan>) {
    let len = curve.durations()[piece] * (s1 - s0);
    let mut moving = false;
    let Polynomials {
        local,
        velocity,
        control,
    } = buffers;
    let spans = (0..curve.dof())
        .map(|joint| {
            compose_into(curve.piece_coeffs(piece, joint), &[s0, s1 - s0], local);
            // The first derivative in monomial form, then control points: the position's
            // magnitude never enters the rounding of a derivative.
            bernstein::derivative_into(local, 1, velocity);
            bernstein::monomial_to_bernstein_into(velocity, control);
            let mut span = JointSpan::default();
            for order in 1..=ORDERS {
                let scale = len.powi(order as i32);
                span.bound[order - 1] =
                    control.iter().fold(0.0, |m: f64, c| m.max(c.abs())) / scale;
                // A Bernstein polynomial takes its end control points at its ends.
                let ends = [control[0] / scale, control[control.len() - 1] / scale];
                match order {
                    1 => span.d1 = ends,
                    2 => span.d2 = ends,
                    _ => {}
                }
                differentiate_bernstein(control);
            }
            moving |= span.bound[0] > 0.0;
            span
        })
        .collect();
    let interval = Interval {
        piece,
        s0,
        s1,
        len,
        stationary: !moving,
    };
    (interval, spans)
}

/// Control points of the derivative, in place: n (b_{k+1} - b_k) for degree n.
fn differentiate_bernstein(control: &mut Vec<f64>) {
    let degree = control.len() - 1;
    if degree == 0 {
        control[0] = 0.0;
        return;
    }
    for k in 0..degree {
        control[k] = degree as f64 * (control[k + 1] - control[k]);
    }
    control.pop();
}

/// Per piece, the slowest joint's rest-to-rest trapezoid time over the distance it travels
/// (summed over a few steps, so overshoots count): roughly the time the piece will take.
fn piece_times(curve: &PiecewisePoly, v_max: &[f64], a_max: &[f64]) -> Vec<f64> {
    const STEPS: usize = 8;
    (0..curve.durations().len())
        .map(|piece| {
            let h = curve.durations()[piece];
            let q: Vec<Vec<f64>> = (0..=STEPS)
                .map(|k| curve.piece_derivative(piece, h * k as f64 / STEPS as f64, 0))
                .collect();
            (0..curve.dof())
                .map(|j| {
                    let travel = q.windows(2).map(|w| (w[1][j] - w[0][j]).abs()).sum();
                    Trapezoid::new(travel, v_max[j], a_max[j]).duration()
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

/// Normalised grid times of one piece: `n` intervals, uniform in ξ with s = ξ^REST_GRADING
/// near an end where the curve is at rest (each half graded towards its rest end when both
/// are). At a rest q' = 0 and the time-optimal u̇ is unbounded: there the constant-ü
/// intervals lose the most, and a grid whose intervals shrink towards the rest halves the
/// loss of a uniform one.
fn piece_grid(curve: &PiecewisePoly, piece: usize, n: usize) -> Vec<f64> {
    let h = curve.durations()[piece];
    let speed = |tau: f64| {
        curve
            .piece_derivative(piece, tau, 1)
            .iter()
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    };
    let typical = curve
        .piece_derivative_bound(piece, 1)
        .iter()
        .fold(0.0, |m: f64, v| m.max(*v));
    // A piece where nothing moves takes no time: no need to grade it.
    let at_rest = |tau: f64| typical > 0.0 && speed(tau) <= 1e-9 * typical;
    let graded = |xi: f64| xi.powf(REST_GRADING);
    let map: Box<dyn Fn(f64) -> f64> = match (at_rest(0.0), at_rest(h)) {
        (true, true) => Box::new(move |xi| {
            if xi <= 0.5 {
                0.5 * graded(2.0 * xi)
            } else {
                1.0 - 0.5 * graded(2.0 * (1.0 - xi))
            }
        }),
        (true, false) => Box::new(graded),
        (false, true) => Box::new(move |xi| 1.0 - graded(1.0 - xi)),
        (false, false) => Box::new(|xi| xi),
    };
    let mut s: Vec<f64> = (0..=n).map(|k| map(k as f64 / n as f64)).collect();
    s[n] = 1.0;
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::{EndConditions, min_jerk};

    #[test]
    fn breaks_are_grid_points_and_bounds_hold() {
        let w = [[0.0, 1.0], [1.0, -0.5], [0.5, 0.5]];
        let curve = min_jerk(&w, &[1.0, 3.0], &EndConditions::default()).expect("ok");
        let grid = Grid::new(&curve, 40, &[1.0, 1.0], &[1.0, 1.0]);
        // The second piece travels farther: more intervals. Each is graded towards its
        // rest end: intervals grow from the rest.
        let per_piece: Vec<usize> = grid.break_points.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(per_piece[1] > per_piece[0], "{per_piece:?}");
        let len: Vec<f64> = grid.intervals.iter().map(|iv| iv.len).collect();
        let (first, last) = (per_piece[0], len.len() - 1);
        assert!(len[0] < len[1] && len[first - 1] > len[first - 2]);
        assert!(len[last] < len[last - 1] && len[first] > len[first + 1]);
        for (k, &b) in grid.break_points.iter().enumerate() {
            assert_eq!(grid.u[b], curve.breaks()[k]);
        }
        assert!(grid.c2 && grid.forced_rest.iter().all(|f| !f));
        // Dense samples of every derivative lie within the bounds; the ends are exact.
        for (i, iv) in grid.intervals.iter().enumerate() {
            for m in 0..=50 {
                let u = grid.u[i] + (grid.u[i + 1] - grid.u[i]) * m as f64 / 50.0;
                let s = iv.s0 + (iv.s1 - iv.s0) * m as f64 / 50.0;
                let tau = curve.durations()[iv.piece] * s;
                assert!((curve.breaks()[iv.piece] + tau - u).abs() < 1e-12);
                for order in 1..=ORDERS {
                    let d = curve.piece_derivative(iv.piece, tau, order);
                    for (j, dj) in d.iter().enumerate() {
                        let span = grid.span(i, j);
                        assert!(dj.abs() <= span.bound[order - 1] * (1.0 + 1e-9) + 1e-12);
                        let ends = match order {
                            1 => span.d1,
                            2 => span.d2,
                            _ => continue,
                        };
                        if m % 50 == 0 {
                            assert!((dj - ends[m / 50]).abs() < 1e-9 * (1.0 + dj.abs()));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_velocity_jump_forces_a_rest_and_repeated_waypoints_are_stationary() {
        let ends = EndConditions::default();
        let a = min_jerk(&[[0.0], [1.0]], &[1.0], &ends).expect("ok");
        let fast = EndConditions {
            start_velocity: Some(vec![1.0]),
            ..Default::default()
        };
        let b = min_jerk(&[[1.0], [2.0]], &[1.0], &fast).expect("ok");
        let still = min_jerk(&[[2.0], [2.0]], &[1.0], &ends).expect("ok");
        let curve = PiecewisePoly::concatenate(&[a, b, still]).expect("same shape");
        let grid = Grid::new(&curve, 6, &[1.0], &[1.0]);
        let [_, b1, b2, b3] = grid.break_points[..] else {
            panic!("{:?}", grid.break_points)
        };
        assert!(grid.forced_rest[b1], "q' jumps from 0 to 1");
        assert!(!grid.forced_rest[b2] && !grid.c2);
        let stationary: Vec<bool> = grid.intervals.iter().map(|iv| iv.stationary).collect();
        assert!(stationary[..b2].iter().all(|s| !s) && stationary[b2..b3].iter().all(|s| *s));
        assert_eq!(
            b3 - b2,
            MIN_INTERVALS_PER_PIECE,
            "no refinement where nothing moves"
        );
    }
}
