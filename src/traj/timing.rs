//! Time allocation (durations from velocity and acceleration limits), uniform time scaling,
//! and the jerk-limited timing built on retiming.

use super::{
    EndConditions, PiecewisePoly, RetimeLimits, RetimeOptions, TrajError, check_finite,
    check_positive, min_jerk, retime, validate,
};

/// A rest-to-rest trapezoidal (or, for short moves, triangular) velocity profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoid {
    distance: f64,
    v_peak: f64,
    accel: f64,
    t_accel: f64,
    duration: f64,
}

impl Trapezoid {
    /// The fastest profile covering `distance >= 0` with speed <= `v_max` and |accel| <=
    /// `a_max` (both > 0): triangular when `distance <= v_max² / a_max`.
    pub fn new(distance: f64, v_max: f64, a_max: f64) -> Self {
        let (v_peak, t_accel, duration) = if distance * a_max <= v_max * v_max {
            let t = (distance / a_max).sqrt();
            (a_max * t, t, 2.0 * t)
        } else {
            (v_max, v_max / a_max, distance / v_max + v_max / a_max)
        };
        Self {
            distance,
            v_peak,
            accel: a_max,
            t_accel,
            duration,
        }
    }

    /// Total time.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Distance, speed and acceleration at time t (clamped to [0, duration]).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.duration);
        let (ta, a) = (self.t_accel, self.accel);
        if t < ta {
            (0.5 * a * t * t, a * t, a)
        } else if t <= self.duration - ta {
            (0.5 * a * ta * ta + self.v_peak * (t - ta), self.v_peak, 0.0)
        } else {
            let r = self.duration - t;
            (self.distance - 0.5 * a * r * r, a * r, -a)
        }
    }
}

/// The shortest segment armviz allocates, s: nearly equal waypoints would otherwise get a
/// piece so short that its jerk (∝ 1/h³) explodes and a 10 ms control period skips it.
pub const MIN_SEGMENT_DURATION: f64 = 0.05;

/// Durations per segment: the slowest joint's trapezoidal time for that segment's move with
/// its `v_max` and `a_max`, and at least `min_duration` (> 0; [`MIN_SEGMENT_DURATION`] is
/// the floor armviz itself uses).
///
/// These are lower bounds for a rest-to-rest move of each segment alone; smooth interpolants
/// through them may still exceed the limits, which [`time_scale`] then corrects.
pub fn allocate_durations<W: AsRef<[f64]>>(
    waypoints: &[W],
    v_max: &[f64],
    a_max: &[f64],
    min_duration: f64,
) -> Result<Vec<f64>, TrajError> {
    let placeholder = vec![1.0; waypoints.len().saturating_sub(1)];
    let dof = validate(waypoints, &placeholder)?;
    check_limits(v_max, a_max, dof)?;
    check_positive("min_duration", &[min_duration])?;
    Ok(waypoints
        .windows(2)
        .map(|pair| {
            let (a, b) = (pair[0].as_ref(), pair[1].as_ref());
            (0..dof)
                .map(|j| Trapezoid::new((b[j] - a[j]).abs(), v_max[j], a_max[j]).duration())
                .fold(min_duration, f64::max)
        })
        .collect())
}

/// Stretches `traj` uniformly in time (every duration × k, k >= 1, as small as possible) so
/// that |qd| <= `v_max` and |qdd| <= `a_max` hold for every joint at every time.
///
/// The bounds come from Bernstein control points ([`PiecewisePoly::derivative_bound`]), so
/// they are guaranteed, not sampled. Returns the stretched trajectory and k (1 when the limits
/// already hold). Velocities scale by 1/k and accelerations by 1/k²: non-zero end velocities
/// or accelerations given to the original are scaled too.
pub fn time_scale(
    traj: &PiecewisePoly,
    v_max: &[f64],
    a_max: &[f64],
) -> Result<(PiecewisePoly, f64), TrajError> {
    time_scale_with_jerk(traj, v_max, a_max, None)
}

/// [`time_scale`] that also keeps |jerk| <= `j_max` (jerks scale by 1/k³) when given.
pub fn time_scale_with_jerk(
    traj: &PiecewisePoly,
    v_max: &[f64],
    a_max: &[f64],
    j_max: Option<&[f64]>,
) -> Result<(PiecewisePoly, f64), TrajError> {
    check_limits(v_max, a_max, traj.dof())?;
    if let Some(j_max) = j_max {
        check_finite("j_max", j_max, traj.dof())?;
        check_positive("j_max", j_max)?;
    }
    let (vb, ab) = (traj.derivative_bound(1), traj.derivative_bound(2));
    let jb = j_max.map(|_| traj.derivative_bound(3));
    let k = (0..traj.dof())
        .map(|j| {
            let jerk = match (&jb, j_max) {
                (Some(jb), Some(j_max)) => (jb[j] / j_max[j]).cbrt(),
                _ => 0.0,
            };
            (vb[j] / v_max[j]).max((ab[j] / a_max[j]).sqrt()).max(jerk)
        })
        .fold(1.0, f64::max);
    // The bound is met with equality at k; a hair more keeps rounding on the safe side.
    let k = if k > 1.0 { k * (1.0 + 1e-12) } else { k };
    Ok((traj.stretched(k), k))
}

/// A jerk-limited timing of the min-jerk curve through `waypoints`: `curve` (any curve
/// through them, one piece per segment) retimed under v and a ([`retime`]), its waypoint times
/// given to a new min-jerk curve, and that scaled uniformly until v, a and j hold at every
/// instant. Not the jerk-limited optimum (that problem is not convex), but C4 and within all
/// three limits everywhere; the curve is new, so a collision proof must be made for it.
/// Returns it and its waypoint durations.
pub fn jerk_limited_min_jerk<W: AsRef<[f64]>>(
    waypoints: &[W],
    curve: &PiecewisePoly,
    limits: &RetimeLimits,
    j_max: &[f64],
) -> Result<(PiecewisePoly, Vec<f64>), TrajError> {
    let retimed = retime(curve, limits, &RetimeOptions::default())?;
    let durations: Vec<f64> = retimed
        .break_durations()
        .iter()
        .map(|h| h.max(MIN_SEGMENT_DURATION))
        .collect();
    let shaped = min_jerk(waypoints, &durations, &EndConditions::default())?;
    let (scaled, k) = time_scale_with_jerk(&shaped, &limits.v_max, &limits.a_max, Some(j_max))?;
    Ok((scaled, durations.iter().map(|h| h * k).collect()))
}

fn check_limits(v_max: &[f64], a_max: &[f64], dof: usize) -> Result<(), TrajError> {
    check_finite("v_max", v_max, dof)?;
    check_positive("v_max", v_max)?;
    check_finite("a_max", a_max, dof)?;
    check_positive("a_max", a_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::reference::Rng;
    use crate::traj::{EndConditions, min_jerk, min_snap};

    #[test]
    fn trapezoid_and_triangle_times() {
        // 2 rad at 1 rad/s, 1 rad/s²: 1 s up, 1 s cruise, 1 s down.
        let p = Trapezoid::new(2.0, 1.0, 1.0);
        assert!((p.duration() - 3.0).abs() < 1e-15);
        assert_eq!(p.eval(0.5), (0.125, 0.5, 1.0));
        assert_eq!(p.eval(1.5), (1.0, 1.0, 0.0));
        let (s, v, a) = p.eval(2.5);
        assert!((s - 1.875).abs() < 1e-15 && (v - 0.5).abs() < 1e-15 && a == -1.0);
        assert_eq!(p.eval(9.0).0, 2.0);
        // 0.25 rad: triangular, peak 0.5 rad/s at 0.5 s.
        let p = Trapezoid::new(0.25, 1.0, 1.0);
        assert!((p.duration() - 1.0).abs() < 1e-15);
        assert!((p.eval(0.5).1 - 0.5).abs() < 1e-15);
        // Exactly at the boundary v²/a the two formulas agree.
        assert!((Trapezoid::new(1.0, 1.0, 1.0).duration() - 2.0).abs() < 1e-15);
        assert_eq!(Trapezoid::new(0.0, 1.0, 1.0).duration(), 0.0);
    }

    #[test]
    fn allocation_uses_the_slowest_joint_and_the_floor() {
        let w = [[0.0, 0.0], [2.0, 0.25], [2.0, 0.25], [1.0, 1.25]];
        let h = allocate_durations(&w, &[1.0, 1.0], &[1.0, 1.0], 0.1).expect("ok");
        assert_eq!(h.len(), 3);
        assert!((h[0] - 3.0).abs() < 1e-15, "joint 0 is slower");
        assert_eq!(h[1], 0.1, "no motion: the floor");
        assert!((h[2] - 2.0).abs() < 1e-15);
        let e = allocate_durations(&w, &[1.0, 0.0], &[1.0, 1.0], 0.1).unwrap_err();
        assert_eq!(e.to_string(), "v_max[1] = 0 must be > 0");
        assert!(allocate_durations(&w, &[1.0], &[1.0, 1.0], 0.1).is_err());
        assert!(allocate_durations(&w[..1], &[1.0; 2], &[1.0; 2], 0.1).is_err());
    }

    #[test]
    fn time_scaling_makes_the_bounds_hold() {
        let mut rng = Rng::new(17);
        let w = rng.vectors(9, 3, -2.0, 2.0);
        let (v_max, a_max) = ([1.0, 0.8, 1.5], [2.0, 1.0, 3.0]);
        let h = allocate_durations(&w, &v_max, &a_max, 0.05).expect("ok");
        let ends = EndConditions::default();
        for traj in [
            min_jerk(&w, &h, &ends).expect("ok"),
            min_snap(&w, &h, &ends, &Default::default()).expect("ok"),
        ] {
            let (scaled, k) = time_scale(&traj, &v_max, &a_max).expect("ok");
            assert!(k > 1.0, "these durations are too short for smooth curves");
            let mut tight = 0.0_f64;
            for i in 0..=20_000 {
                let s = scaled.eval(scaled.duration() * i as f64 / 20_000.0);
                for j in 0..3 {
                    assert!(s.qd[j].abs() <= v_max[j] && s.qdd[j].abs() <= a_max[j]);
                    tight = tight
                        .max(s.qd[j].abs() / v_max[j])
                        .max(s.qdd[j].abs() / a_max[j]);
                }
            }
            // Not needlessly slow: some limit is within 2% of being reached.
            assert!(tight > 0.98, "{tight}");
            assert!((scaled.duration() - k * traj.duration()).abs() < 1e-9);
            // Same path: positions at scaled times agree.
            let (a, b) = (traj.eval(1.0).q, scaled.eval(k).q);
            assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12));
            // Already within limits: unchanged.
            let (again, k2) = time_scale(&scaled, &v_max, &a_max).expect("ok");
            assert_eq!(k2, 1.0);
            assert_eq!(again, scaled);
        }
    }
}
