//! Time-optimal retiming of a curve under per-joint velocity and acceleration limits:
//! TOPP-RA (Pham & Pham, 2018) on a grid of the path parameter.
//!
//! The path is the given curve with its own time as parameter, q(u) for u in [0, T_curve];
//! the result runs through exactly the same configurations with a new time law u(t), u̇ >= 0,
//! so a collision proof of the curve's configurations holds for it unchanged.
//!
//! **Discretised:** the grid u_0 < .. < u_N (about [`RetimeOptions::grid_intervals`], at least
//! two per curve piece, every piece break a grid point, so each interval lies inside one
//! polynomial) and the control: ü = w is constant on each interval. Within the class of such
//! time laws the result is the time-optimal one (TOPP-RA: backward pass of controllable sets
//! of x = u̇², greedy forward pass; see `topp`).
//!
//! **Exact:** with w constant, x(u) = x_i + 2 w (u - u_i) is linear on the interval, and the
//! joint acceleration q' w + q'' x(u) and squared velocity q'² x(u) are explicit functions of
//! u. A function exceeds the larger of its end values by at most Δ²/8 times the largest
//! |second derivative| on the interval; with guaranteed (Bernstein) bounds of |q^(k)| on each
//! interval that excess is linear in (x_i, |w_i|), so each stage's constraints, end values
//! plus excess, are linear and bound the limits over the whole interval, not at its ends only.
//! Each stage is a two-variable LP, solved exactly (Newton steps on the convex piecewise-linear
//! feasibility function in x end on a vertex; given x, the LP is an interval of w). Hence
//! |q̇| <= v_max and |q̈| <= a_max hold at every instant, between grid points too, with a
//! relative margin of 1e-6 against rounding. The output is exact as well: on each interval
//! u(t) is quadratic, so q(u(t)) is a polynomial of degree 2d in normalised time, built by
//! polynomial composition.
//!
//! **Cost of the discretisation:** the excess terms (∝ Δ²) and the constant control lose
//! O(Δ): at the default 1000 intervals the duration is within 0.5% of a brute-force
//! phase-plane optimum and of the closed-form trapezoid on straight segments (see
//! tests/retime.rs). At the curve's rests (q' = 0, e.g. the ends of a min-jerk curve) the
//! optimal u̇ is unbounded while the grid's is finite; the loss there is a few times the
//! time of the first and last interval, a fraction of a millisecond.
//!
//! **Boundaries:** u̇ at the ends is given (default 0, from rest: where the curve starts at
//! rest any value gives q̇ = 0). Where the curve's velocity jumps (not C1) the path stops
//! (x = 0); pieces where no joint moves take no time.
//!
//! **Jerk** is not limited here: the accelerations jump at grid points. A jerk-limited
//! trajectory is built by the smoothing instead (`proof.rs`): these waypoint times, given to a
//! new min-jerk curve that is scaled to the jerk limit and proven again.

mod compose;
mod grid;
mod law;
mod topp;

use super::{PiecewisePoly, TrajError, check_finite, check_positive};
use grid::Grid;
use topp::SolverLimits;

/// Per-joint limits (a single limit for every joint is expanded by the caller).
#[derive(Clone, Debug, PartialEq)]
pub struct RetimeLimits {
    /// rad/s.
    pub v_max: Vec<f64>,
    /// rad/s².
    pub a_max: Vec<f64>,
}

/// How finely to discretise, and the path speed at the ends.
#[derive(Clone, Debug, PartialEq)]
pub struct RetimeOptions {
    /// About this many grid intervals over the whole curve (at least 2 per piece).
    pub grid_intervals: usize,
    /// du/dt at the start, >= 0: 1 keeps the curve's own speed, 0 starts from rest.
    pub start_path_velocity: f64,
    /// du/dt at the end, >= 0.
    pub end_path_velocity: f64,
}

impl Default for RetimeOptions {
    fn default() -> Self {
        Self {
            grid_intervals: 1000,
            start_path_velocity: 0.0,
            end_path_velocity: 0.0,
        }
    }
}

/// The time law at one knot: at time `t` the path parameter is `u`, moving at `u_dot`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhasePoint {
    pub t: f64,
    pub u: f64,
    pub u_dot: f64,
}

/// A retimed curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Retimed {
    /// q(u(t)), exact: one piece per time-law piece, degree = curve degree × law degree.
    pub trajectory: PiecewisePoly,
    /// u(t) as a one-joint trajectory of degree 2.
    pub time_law: PiecewisePoly,
    /// The time law at the grid points (both ends of a stationary piece at the same time).
    pub knots: Vec<PhasePoint>,
    /// The curve's duration T_curve.
    pub duration_before: f64,
    /// The new time of each of the curve's breaks (`curve.breaks()`), from 0 to the duration.
    pub break_times: Vec<f64>,
}

impl Retimed {
    /// The new duration.
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }

    /// Time between consecutive curve breaks: waypoint to waypoint for curves with one piece
    /// per segment (min-jerk, min-snap).
    pub fn break_durations(&self) -> Vec<f64> {
        self.break_times.windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// The first time at which the path parameter reaches `u` (clamped to the path).
    pub fn time_at(&self, u: f64) -> f64 {
        let law = &self.time_law;
        let start = |p: usize| law.piece_derivative(p, 0.0, 0)[0];
        let pieces = law.durations().len();
        // The last piece starting below u (the law is non-decreasing).
        let (mut p, mut last) = (0, pieces - 1);
        while p < last {
            let mid = (p + last).div_ceil(2);
            if start(mid) < u {
                p = mid;
            } else {
                last = mid - 1;
            }
        }
        let (mut lo, mut hi) = (law.breaks()[p], law.breaks()[p + 1]);
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if law.derivative(mid, 0)[0] < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }
}

/// Retimes `curve` as fast as `limits` allow; see the module header for what is guaranteed.
pub fn retime(
    curve: &PiecewisePoly,
    limits: &RetimeLimits,
    options: &RetimeOptions,
) -> Result<Retimed, TrajError> {
    let dof = curve.dof();
    for (what, v) in [("v_max", &limits.v_max), ("a_max", &limits.a_max)] {
        check_finite(what, v, dof)?;
        check_positive(what, v)?;
    }
    if options.grid_intervals == 0 {
        return Err(TrajError::Invalid {
            what: "grid_intervals".to_string(),
            value: 0.0,
            requirement: ">= 1",
        });
    }
    for (what, v) in [
        ("start_path_velocity", options.start_path_velocity),
        ("end_path_velocity", options.end_path_velocity),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(TrajError::Invalid {
                what: what.to_string(),
                value: v,
                requirement: "finite and >= 0",
            });
        }
    }
    let grid = Grid::new(curve, options.grid_intervals, &limits.v_max, &limits.a_max);
    if grid.intervals.iter().all(|iv| iv.stationary) {
        return Err(TrajError::Invalid {
            what: "path length".to_string(),
            value: 0.0,
            requirement: "> 0 (the curve never moves)",
        });
    }
    let solver_limits = SolverLimits {
        v: &limits.v_max,
        a: &limits.a_max,
    };
    let (x_start, x_end) = (
        options.start_path_velocity.powi(2),
        options.end_path_velocity.powi(2),
    );
    let x = topp::solve(&grid, &solver_limits, x_start, x_end)?;
    let (pieces, times) = law::quadratic_law(&grid, &x)?;
    let largest = |v: Vec<f64>| v.into_iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let end_speed = largest(curve.derivative(curve.duration(), 1));
    let ends_at_rest =
        options.end_path_velocity == 0.0 && end_speed <= 1e-9 * largest(curve.derivative_bound(1));
    let (trajectory, time_law) = law::assemble(curve, &pieces, ends_at_rest)?;
    let knots = (0..x.len())
        .map(|k| PhasePoint {
            t: times[k],
            u: grid.u[k],
            u_dot: x[k].sqrt(),
        })
        .collect();
    Ok(Retimed {
        trajectory,
        time_law,
        knots,
        duration_before: curve.duration(),
        break_times: grid.break_points.iter().map(|&k| times[k]).collect(),
    })
}
