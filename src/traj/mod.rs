//! Trajectory generation: joint-space interpolation through waypoints, time allocation and
//! scaling, and Cartesian (pose) interpolation.
//!
//! Every joint-space method returns a [`PiecewisePoly`]: one polynomial per segment and joint,
//! stored on normalised time `s = (t - t_i) / h_i` in `[0, 1]`, so that its coefficients carry
//! position units whatever the durations (well conditioned for `h` from 1e-3 s to 1e3 s).
//! Nothing here knows the robot: where kinematics is needed ([`move_l`]), it is passed in.
//! Joint indices in messages are 0-based.

mod bernstein;
mod bspline;
mod cartesian;
mod min_jerk;
mod min_snap;
mod poly;
mod proof;
mod quaternion;
#[cfg(test)]
mod reference;
mod retime;
mod timing;

use serde::{Deserialize, Serialize};

use crate::names::{shown, spelled};
pub use bspline::{BSpline, BSplineDegree};
pub use cartesian::{
    CartesianPath, CartesianSample, IkClosures, IkTracker, MoveLOptions, TimeLaw, move_l,
    move_l_duration,
};
pub use min_jerk::min_jerk;
pub use min_snap::{JointLimits, MinSnapOptions, min_snap};
pub use poly::{
    MAX_SAMPLE_VALUES, MAX_SAMPLES, PiecewisePoly, Sample, check_sample_count, sample_times,
};
pub use proof::{
    Retiming, Smoothed, SmoothingOptions, TrajectoryProof, prove_trajectory, smooth_proven,
};
pub use quaternion::{Squad, slerp};
pub use retime::{PhasePoint, RetimeLimits, RetimeOptions, Retimed, retime};
pub use timing::{
    MIN_SEGMENT_DURATION, Trapezoid, allocate_durations, jerk_limited_min_jerk, time_scale,
    time_scale_with_jerk,
};

/// Why a trajectory could not be built or sampled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajError {
    /// Fewer than two waypoints (or quaternion keys, or poses).
    #[error("need at least 2 waypoints, got {0}")]
    TooFewWaypoints(usize),
    /// The first waypoint has no joints.
    #[error("waypoints[0] has no joints")]
    NoJoints,
    /// Two inputs that must have matching lengths do not.
    #[error("{what} has {got} values, expected {expected}")]
    Length {
        what: String,
        got: usize,
        expected: usize,
    },
    /// A number outside its domain, e.g. `durations[2] = -1 must be > 0`.
    #[error("{what} = {} must be {requirement}", shown(*.value))]
    Invalid {
        what: String,
        value: f64,
        requirement: &'static str,
    },
    /// The method cannot honour a requested condition.
    #[error("{0}")]
    Unsupported(&'static str),
    /// Sampling would produce more than [`MAX_SAMPLES`] samples.
    #[error("dt = {} over {} s gives more than {max} samples", shown(*.dt), shown(*.duration))]
    TooManySamples { dt: f64, duration: f64, max: usize },
    /// A joint limit cannot be met, e.g. "velocity limit 1 rad/s on joint 3 infeasible with
    /// the given durations".
    #[error("{limit} on joint {joint} infeasible {reason}")]
    Infeasible {
        limit: String,
        joint: usize,
        reason: String,
    },
    /// The QP solver stopped without a solution or a certificate of infeasibility.
    #[error("QP solver failed on joint {joint}: {status}")]
    Solver { joint: usize, status: String },
    /// A linear solve broke down or overflowed (durations too disparate).
    #[error("numerical breakdown in {0} (durations too disparate?)")]
    Numerical(&'static str),
    /// Inverse kinematics found no solution for a Cartesian sample.
    #[error("pose unreachable at sample {sample} (s = {s:.4})")]
    Unreachable { sample: usize, s: f64 },
    /// The caller's step check rejected the IK solution (singularity or branch switch).
    #[error("joint jump (singularity or branch switch) at sample {sample} (s = {s:.4})")]
    JointJump { sample: usize, s: f64 },
}

/// Velocities, accelerations and jerks prescribed at the two ends; `None` means zero.
///
/// The key names are those of the trajectory request in the CLI contract.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct EndConditions {
    /// Joint velocities at t = 0.
    pub start_velocity: Option<Vec<f64>>,
    /// Joint velocities at t = T.
    pub end_velocity: Option<Vec<f64>>,
    /// Joint accelerations at t = 0.
    pub start_acceleration: Option<Vec<f64>>,
    /// Joint accelerations at t = T.
    pub end_acceleration: Option<Vec<f64>>,
    /// Joint jerks at t = 0 (min-snap only).
    pub start_jerk: Option<Vec<f64>>,
    /// Joint jerks at t = T (min-snap only).
    pub end_jerk: Option<Vec<f64>>,
}

/// End derivatives resolved to vectors: `start[m - 1]` is the m-th derivative at t = 0.
struct EndValues {
    start: [Vec<f64>; 3],
    end: [Vec<f64>; 3],
}

impl EndConditions {
    /// Checks lengths and finiteness and fills the defaults; `max_order` is the highest
    /// derivative the method can prescribe (2 or 3).
    fn resolve(&self, dof: usize, max_order: usize) -> Result<EndValues, TrajError> {
        if max_order < 3 && (self.start_jerk.is_some() || self.end_jerk.is_some()) {
            return Err(TrajError::Unsupported(
                "this method cannot prescribe end jerk (use min-snap)",
            ));
        }
        let get = |name: &str, v: &Option<Vec<f64>>| -> Result<Vec<f64>, TrajError> {
            match v {
                None => Ok(vec![0.0; dof]),
                Some(v) => {
                    check_finite(name, v, dof)?;
                    Ok(v.clone())
                }
            }
        };
        Ok(EndValues {
            start: [
                get("start_velocity", &self.start_velocity)?,
                get("start_acceleration", &self.start_acceleration)?,
                get("start_jerk", &self.start_jerk)?,
            ],
            end: [
                get("end_velocity", &self.end_velocity)?,
                get("end_acceleration", &self.end_acceleration)?,
                get("end_jerk", &self.end_jerk)?,
            ],
        })
    }
}

/// The joint-space interpolation methods named in the scene and request files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// [`min_jerk`]: quintic pieces, C4, closed form.
    MinJerk,
    /// [`min_snap`] without limits: degree-7 pieces, C6, QP.
    MinSnap,
    /// [`BSpline`], cubic: C2, velocity and acceleration prescribed at the ends.
    BSpline,
    /// The min-jerk curve, retimed as fast as the joint limits allow ([`retime`]).
    TimeOptimal,
}

spelled!(
    Method,
    "method",
    [
        MinJerk = "min-jerk",
        MinSnap = "min-snap",
        BSpline = "b-spline",
        TimeOptimal = "time-optimal"
    ]
);

impl Method {
    /// The shape the method's trajectory follows: itself, or for time-optimal the min-jerk
    /// curve that it retimes.
    pub fn curve(self) -> Method {
        match self {
            Method::TimeOptimal => Method::MinJerk,
            shape => shape,
        }
    }

    /// Builds the curve ([`Method::curve`]) through `waypoints` with no joint limits; a
    /// time-optimal trajectory is this curve passed to [`retime`].
    pub fn build<W: AsRef<[f64]>>(
        self,
        waypoints: &[W],
        durations: &[f64],
        ends: &EndConditions,
    ) -> Result<PiecewisePoly, TrajError> {
        match self.curve() {
            Method::MinJerk | Method::TimeOptimal => min_jerk(waypoints, durations, ends),
            Method::MinSnap => min_snap(waypoints, durations, ends, &MinSnapOptions::default()),
            Method::BSpline => {
                BSpline::interpolate(waypoints, durations, ends, BSplineDegree::Cubic)?
                    .to_piecewise()
            }
        }
    }
}

/// Checks that `v` has `len` finite values.
fn check_finite(what: &str, v: &[f64], len: usize) -> Result<(), TrajError> {
    if v.len() != len {
        return Err(TrajError::Length {
            what: what.to_string(),
            got: v.len(),
            expected: len,
        });
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(TrajError::Invalid {
            what: format!("{what}[{i}]"),
            value: v[i],
            requirement: "finite",
        }),
        None => Ok(()),
    }
}

/// Checks that every value of `v` is finite and > 0.
fn check_positive(what: &str, v: &[f64]) -> Result<(), TrajError> {
    match v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
        Some(i) => Err(TrajError::Invalid {
            what: format!("{what}[{i}]"),
            value: v[i],
            requirement: if v[i].is_finite() {
                "> 0"
            } else {
                "finite and > 0"
            },
        }),
        None => Ok(()),
    }
}

/// The shortest segment duration a caller may give, s (armviz allocates no segment shorter
/// than `MIN_SEGMENT_DURATION`): within the joints' ranges a shorter segment's jerk and snap
/// (∝ 1/h³, 1/h⁴) could overflow f64 (a duration of 1e-300 gave a jerk of infinity, written
/// as `null`).
const MIN_GIVEN_DURATION: f64 = 1e-6;

/// [`check_positive`] for segment durations, which must also be at least [`MIN_GIVEN_DURATION`].
fn check_durations(durations: &[f64]) -> Result<(), TrajError> {
    check_positive("durations", durations)?;
    match durations.iter().position(|&h| h < MIN_GIVEN_DURATION) {
        Some(i) => Err(TrajError::Invalid {
            what: format!("durations[{i}]"),
            value: durations[i],
            requirement: ">= 0.000001 s",
        }),
        None => Ok(()),
    }
}

/// Validates waypoints (>= 2, same length, finite) and durations (one per segment, finite,
/// at least [`MIN_GIVEN_DURATION`]); returns the number of joints.
fn validate<W: AsRef<[f64]>>(waypoints: &[W], durations: &[f64]) -> Result<usize, TrajError> {
    if waypoints.len() < 2 {
        return Err(TrajError::TooFewWaypoints(waypoints.len()));
    }
    let dof = waypoints[0].as_ref().len();
    if dof == 0 {
        return Err(TrajError::NoJoints);
    }
    for (i, w) in waypoints.iter().enumerate() {
        check_finite(&format!("waypoints[{i}]"), w.as_ref(), dof)?;
    }
    if durations.len() != waypoints.len() - 1 {
        return Err(TrajError::Length {
            what: "durations".to_string(),
            got: durations.len(),
            expected: waypoints.len() - 1,
        });
    }
    check_durations(durations)?;
    Ok(dof)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_messages() {
        let w = vec![
            vec![0.0, 1.0],
            vec![1.0, 2.0],
            vec![2.0, 0.0],
            vec![0.0, 0.0],
        ];
        let e = min_jerk(&w, &[1.0, 1.0, -1.0], &EndConditions::default()).unwrap_err();
        assert_eq!(e.to_string(), "durations[2] = -1 must be > 0");
        let e = min_jerk(&w, &[1.0, f64::NAN, 1.0], &EndConditions::default()).unwrap_err();
        assert_eq!(e.to_string(), "durations[1] = NaN must be finite and > 0");
        // The floor's words say the constant.
        let e = check_durations(&[1.0, MIN_GIVEN_DURATION / 2.0]).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "durations[1] = {} must be >= {} s",
                shown(MIN_GIVEN_DURATION / 2.0),
                shown(MIN_GIVEN_DURATION)
            )
        );
        assert!(check_durations(&[MIN_GIVEN_DURATION]).is_ok());
        let e = min_jerk(&w, &[1.0, 1.0], &EndConditions::default()).unwrap_err();
        assert_eq!(e.to_string(), "durations has 2 values, expected 3");
        let e = min_jerk(&w[..1], &[], &EndConditions::default()).unwrap_err();
        assert_eq!(e.to_string(), "need at least 2 waypoints, got 1");
        let mut bad = w.clone();
        bad[2][1] = f64::NAN;
        let e = min_snap(
            &bad,
            &[1.0; 3],
            &EndConditions::default(),
            &Default::default(),
        );
        assert_eq!(
            e.unwrap_err().to_string(),
            "waypoints[2][1] = NaN must be finite"
        );
        bad[2] = vec![1.0];
        let e = Method::BSpline.build(&bad, &[1.0; 3], &EndConditions::default());
        assert_eq!(
            e.unwrap_err().to_string(),
            "waypoints[2] has 1 values, expected 2"
        );
        let ends = EndConditions {
            end_velocity: Some(vec![1.0]),
            ..Default::default()
        };
        let e = min_jerk(&w, &[1.0; 3], &ends).unwrap_err();
        assert_eq!(e.to_string(), "end_velocity has 1 values, expected 2");
        let ends = EndConditions {
            start_jerk: Some(vec![1.0, 0.0]),
            ..Default::default()
        };
        assert!(matches!(
            min_jerk(&w, &[1.0; 3], &ends),
            Err(TrajError::Unsupported(_))
        ));
        let empty: Vec<Vec<f64>> = vec![vec![], vec![]];
        assert_eq!(min_jerk(&empty, &[1.0], &ends), Err(TrajError::NoJoints));
    }

    #[test]
    fn end_condition_keys_follow_the_contract() {
        let e: EndConditions =
            serde_json::from_str(r#"{"start_velocity":[1.0],"end_acceleration":[2.0]}"#)
                .expect("end conditions");
        assert_eq!(e.start_velocity, Some(vec![1.0]));
        assert_eq!(e.end_acceleration, Some(vec![2.0]));
        assert_eq!(e.end_velocity, None);
    }
}
