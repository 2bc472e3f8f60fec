//! Collision proofs of smoothed trajectories, and the smoothing loop that keeps inserting
//! path points until the curve is proven free (Richter, Bry & Roy's waypoint insertion).
//!
//! The proof is the planner's cover argument with time as the parameter: on a piece, joint j
//! moves no faster than its Bernstein bound V_j, so cylinder k moves at most
//! `Σ_j R_kj V_j` metres per second and the free radius of a checked instant is its margin
//! divided by that. Every instant of [0, T] is covered, so `Free` is a proof, not a sample.

use super::{
    EndConditions, MIN_SEGMENT_DURATION, Method, PiecewisePoly, RetimeLimits, RetimeOptions,
    TrajError, allocate_durations, jerk_limited_min_jerk, retime, time_scale, time_scale_with_jerk,
};
use crate::collision::{CollisionWorld, Contact, EdgeScratch, EdgeVerdict};

/// What proving a trajectory found.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryProof {
    /// The first piece that is not proven free, with the instant and the contact.
    pub blocked: Option<(usize, f64, Option<Contact>)>,
    pub checks: u64,
}

impl TrajectoryProof {
    pub fn is_free(&self) -> bool {
        self.blocked.is_none()
    }
}

/// Proves every instant of `traj` collision-free, piece by piece, stopping at the first piece
/// that is not.
pub fn prove_trajectory(world: &CollisionWorld, traj: &PiecewisePoly) -> TrajectoryProof {
    let mut scratch = EdgeScratch::default();
    let mut checks = 0u64;
    let cylinders = world.cylinder_count();
    let dof = traj.dof();
    for piece in 0..traj.durations().len() {
        let speed = traj.piece_derivative_bound(piece, 1);
        let weights: Vec<f64> = (0..cylinders)
            .map(|k| (0..dof).map(|j| speed[j] * world.motion_radius(k, j)).sum())
            .collect();
        let span = [traj.breaks()[piece], traj.breaks()[piece + 1]];
        let report = world.prove_curve(
            span,
            |t, q| q.extend_from_slice(&traj.eval(t.clamp(span[0], span[1])).q),
            &weights,
            &mut scratch,
        );
        checks += u64::from(report.checks);
        match report.verdict {
            EdgeVerdict::Free => {}
            EdgeVerdict::Collides { s, contact } => {
                return TrajectoryProof {
                    blocked: Some((piece, s, Some(contact))),
                    checks,
                };
            }
            EdgeVerdict::Unproven { s } => {
                return TrajectoryProof {
                    blocked: Some((piece, s, None)),
                    checks,
                };
            }
        }
    }
    TrajectoryProof {
        blocked: None,
        checks,
    }
}

/// Limits and method of the smoothing.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothingOptions {
    pub method: Method,
    /// Per-joint speed and acceleration limits (rad/s, rad/s²).
    pub v_max: Vec<f64>,
    pub a_max: Vec<f64>,
    /// Time-optimal only: per-joint jerk limits (rad/s³).
    pub j_max: Option<Vec<f64>>,
    /// Rounds of waypoint insertion before falling back to stopping at each waypoint.
    pub max_rounds: usize,
}

/// What the time-optimal method did to the smooth curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Retiming {
    /// The duration the curve's method alone gives (trapezoidal segment times, one uniform
    /// scaling to the limits).
    pub duration_before: f64,
    /// Without a jerk limit, the proven curve that the trajectory retimes exactly (same
    /// configurations, new time law). With one, `None`: the trajectory is itself a proven
    /// min-jerk curve, on the waypoint times of the retimed curve, scaled to v, a and j.
    pub curve: Option<PiecewisePoly>,
}

/// A proven trajectory and what it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed {
    pub trajectory: PiecewisePoly,
    /// Time from each waypoint to the next along `trajectory`.
    pub durations: Vec<f64>,
    /// The method that built it: the one asked for, or min-jerk where a min-snap QP stalled.
    pub method: Method,
    /// Time-optimal: the duration before retiming, and the curve retimed.
    pub retiming: Option<Retiming>,
    /// The waypoints it passes through (the input plus inserted path points).
    pub waypoints: Vec<Vec<f64>>,
    pub inserted: usize,
    pub rounds: usize,
    /// True when smoothing kept colliding and the result stops at every waypoint, following
    /// the straight proven segments exactly.
    pub stops_at_waypoints: bool,
    pub checks: u64,
}

/// Smooths a proven polyline into a trajectory that is itself proven free: build, time-scale
/// to the limits, prove; where a piece collides, insert the midpoint of its straight segment
/// (a point of the proven path) and solve again. Time-optimal retimes the proven curve (or,
/// with a jerk limit, builds and proves the curve on retimed segment times, see [`Retiming`]).
pub fn smooth_proven(
    world: &CollisionWorld,
    polyline: &[Vec<f64>],
    options: &SmoothingOptions,
) -> Result<Smoothed, TrajError> {
    let mut checks = 0;
    let mut waypoints = merge_close_waypoints(world, polyline, &mut checks);
    let mut inserted = 0;
    let mut rounds = options.max_rounds;
    let mut method = options.method;
    let j_max = match (method, &options.j_max) {
        (Method::TimeOptimal, j_max) => j_max.as_deref(),
        (_, None) => None,
        (_, Some(_)) => return Err(TrajError::Unsupported("only time-optimal limits jerk")),
    };
    let retime_limits = RetimeLimits {
        v_max: options.v_max.clone(),
        a_max: options.a_max.clone(),
    };
    for round in 0..=options.max_rounds {
        let mut durations = allocate_durations(
            &waypoints,
            &options.v_max,
            &options.a_max,
            MIN_SEGMENT_DURATION,
        )?;
        let ends = EndConditions::default();
        let stalled =
            |e: &TrajError| matches!(e, TrajError::Solver { .. } | TrajError::Numerical(_));
        let mut built = method.build(&waypoints, &durations, &ends);
        // The min-snap QP can stall when durations differ widely (its piece weights go as
        // (h_max / h)^7). Min-jerk is solved directly and is the nearest smooth alternative;
        // should it fail too, the proven path is followed stopping at each waypoint rather
        // than failing the plan.
        if method == Method::MinSnap && built.as_ref().is_err_and(stalled) {
            method = Method::MinJerk;
            built = method.build(&waypoints, &durations, &ends);
        }
        let built = match built {
            Ok(built) => built,
            Err(e) if stalled(&e) => {
                rounds = round;
                break;
            }
            Err(e) => return Err(e),
        };
        let (mut trajectory, k) = time_scale(&built, &options.v_max, &options.a_max)?;
        let duration_before = trajectory.duration();
        durations.iter_mut().for_each(|h| *h *= k);
        if let Some(j_max) = j_max {
            (trajectory, durations) =
                jerk_limited_min_jerk(&waypoints, &trajectory, &retime_limits, j_max)?;
        }
        let proof = prove_trajectory(world, &trajectory);
        checks += proof.checks;
        let Some((piece, _, _)) = proof.blocked else {
            let (trajectory, durations, retiming) =
                finish(trajectory, durations, options, j_max, duration_before)?;
            return Ok(Smoothed {
                trajectory,
                durations,
                method,
                retiming,
                waypoints,
                inserted,
                rounds: round,
                stops_at_waypoints: false,
                checks,
            });
        };
        // Cubic B-splines split their end segments into two pieces each.
        let segment = segment_of_piece(&trajectory, &durations, piece);
        let mid: Vec<f64> = waypoints[segment]
            .iter()
            .zip(&waypoints[segment + 1])
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
        waypoints.insert(segment + 1, mid);
        inserted += 1;
    }
    let (trajectory, durations) = stop_at_each(&waypoints, options, j_max)?;
    // Each piece is a rest-to-rest min-jerk move along one straight segment (monotone in the
    // segment's parameter), so its configurations are exactly the segment's and the edge
    // proof covers it. The cover in time would bound the speed by its peak (15/8 of the
    // mean) and can run out of checks near a grazing contact that the edge proof resolves.
    let mut scratch = EdgeScratch::default();
    for pair in waypoints.windows(2) {
        let report = world.prove_edge(&pair[0], &pair[1], &mut scratch);
        checks += u64::from(report.checks);
        if !report.is_free() {
            // Sub-segments of proven edges: this cannot happen unless the polyline itself
            // was not proven.
            return Err(TrajError::Unsupported(
                "the polyline given to smoothing is not collision-free",
            ));
        }
    }
    let stopping = trajectory.duration();
    let (trajectory, durations, retiming) =
        finish(trajectory, durations, options, j_max, stopping)?;
    Ok(Smoothed {
        trajectory,
        durations,
        method: if options.method == Method::TimeOptimal {
            Method::TimeOptimal
        } else {
            Method::MinJerk
        },
        retiming,
        waypoints,
        inserted,
        rounds,
        stops_at_waypoints: true,
        checks,
    })
}

/// Waypoints closer than this to the previous kept one (rad, largest joint difference) are
/// merged into it: a smooth curve through two nearly equal waypoints needs a very short piece,
/// whose jerk grows as 1/h³ and which a control period cannot resolve.
pub const MERGE_DISTANCE: f64 = 1e-3;

/// `polyline` without interior waypoints within [`MERGE_DISTANCE`] of the previous kept one
/// (or of the goal), where the straight edge that bypasses them is proven free; a waypoint
/// whose bypass cannot be proven stays, so the result is still a proven polyline.
fn merge_close_waypoints(
    world: &CollisionWorld,
    polyline: &[Vec<f64>],
    checks: &mut u64,
) -> Vec<Vec<f64>> {
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < MERGE_DISTANCE);
    let Some((goal, interior)) = polyline.split_last() else {
        return Vec::new();
    };
    let mut scratch = EdgeScratch::default();
    let mut kept: Vec<Vec<f64>> = Vec::with_capacity(polyline.len());
    for (i, point) in interior.iter().enumerate() {
        let next = &polyline[i + 1];
        if let Some(last) = kept.last() {
            let next_is_goal = i + 2 == polyline.len();
            if close(last, point) || next_is_goal && close(point, goal) {
                let report = world.prove_edge(last, next, &mut scratch);
                *checks += u64::from(report.checks);
                if report.is_free() {
                    continue;
                }
            }
        }
        kept.push(point.clone());
    }
    kept.push(goal.clone());
    kept
}

/// The waypoint segment a trajectory piece belongs to.
fn segment_of_piece(traj: &PiecewisePoly, durations: &[f64], piece: usize) -> usize {
    if traj.durations().len() == durations.len() {
        return piece;
    }
    let t = 0.5 * (traj.breaks()[piece] + traj.breaks()[piece + 1]);
    let scale = traj.duration() / durations.iter().sum::<f64>();
    let mut end = 0.0;
    for (i, h) in durations.iter().enumerate() {
        end += h * scale;
        if t < end {
            return i;
        }
    }
    durations.len() - 1
}

/// A proven trajectory made time-optimal where asked: without a jerk limit, retimed (the
/// same configurations, so the proof holds); with one, it already is the jerk-limited curve.
/// Returns the trajectory, its waypoint durations and what retiming did.
fn finish(
    trajectory: PiecewisePoly,
    durations: Vec<f64>,
    options: &SmoothingOptions,
    j_max: Option<&[f64]>,
    duration_before: f64,
) -> Result<(PiecewisePoly, Vec<f64>, Option<Retiming>), TrajError> {
    if options.method != Method::TimeOptimal {
        return Ok((trajectory, durations, None));
    }
    if j_max.is_some() {
        let retiming = Retiming {
            duration_before,
            curve: None,
        };
        return Ok((trajectory, durations, Some(retiming)));
    }
    let limits = RetimeLimits {
        v_max: options.v_max.clone(),
        a_max: options.a_max.clone(),
    };
    let retimed = retime(&trajectory, &limits, &RetimeOptions::default())?;
    // The curve has one break per waypoint, except a stopping one, which has one per segment
    // too: its waypoint times are the retimed breaks.
    let durations = retimed.break_durations();
    let retiming = Retiming {
        duration_before,
        curve: Some(trajectory),
    };
    Ok((retimed.trajectory, durations, Some(retiming)))
}

/// Rest-to-rest min-jerk on each straight segment, each scaled to the limits (jerk too when
/// given): the curve never leaves the polyline. Returns it and its segment durations.
fn stop_at_each(
    waypoints: &[Vec<f64>],
    options: &SmoothingOptions,
    j_max: Option<&[f64]>,
) -> Result<(PiecewisePoly, Vec<f64>), TrajError> {
    let durations = allocate_durations(
        waypoints,
        &options.v_max,
        &options.a_max,
        MIN_SEGMENT_DURATION,
    )?;
    let mut pieces = Vec::new();
    for (pair, h) in waypoints.windows(2).zip(&durations) {
        let single = Method::MinJerk.build(pair, &[*h], &EndConditions::default())?;
        pieces.push(time_scale_with_jerk(&single, &options.v_max, &options.a_max, j_max)?.0);
    }
    let durations = pieces.iter().map(PiecewisePoly::duration).collect();
    Ok((PiecewisePoly::concatenate(&pieces)?, durations))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{Ball, balls};
    use crate::scene::builtin_robot;

    fn world(obstacles: &[Ball]) -> CollisionWorld {
        CollisionWorld::new(builtin_robot(), balls(obstacles), &[], 0.01)
    }

    #[test]
    fn waypoints_a_hair_apart_merge_where_the_bypass_is_proven() {
        let start = vec![0.0; 6];
        let hair = vec![1e-4, 0.0, 0.0, 0.0, 0.0, 0.0];
        let goal = vec![0.5, -0.3, 0.2, 0.0, 0.0, 0.0];
        let near_goal: Vec<f64> = goal.iter().map(|g| g + 5e-4).collect();
        let mut checks = 0;
        let open = world(&[]);
        let polyline = [start.clone(), hair.clone(), near_goal, goal.clone()];
        let merged = merge_close_waypoints(&open, &polyline, &mut checks);
        assert_eq!(merged, vec![start.clone(), goal.clone()]);
        assert!(checks > 0, "the bypasses were proven");
        // A bypass that cannot be proven (a ball at the tool point at its end) keeps the hair.
        let far = vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let polyline = [start.clone(), hair.clone(), far.clone()];
        assert_eq!(
            merge_close_waypoints(&open, &polyline, &mut checks).len(),
            2
        );
        let frames = builtin_robot().fk(&far);
        let p = frames[5].translation.vector;
        let blocked = world(&[Ball {
            center: [p.x, p.y, p.z],
            radius: 0.02,
        }]);
        let merged = merge_close_waypoints(&blocked, &polyline, &mut checks);
        assert_eq!(merged.len(), 3, "an unprovable bypass keeps its waypoint");
    }
}
