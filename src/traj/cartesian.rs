//! Cartesian motions: straight-line moves (MoveL) and smooth paths through several poses,
//! mapped to joint space through a caller-given inverse kinematics ([`IkTracker`]).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use super::quaternion::{Squad, check_values, slerp};
use super::{
    EndConditions, PiecewisePoly, TrajError, Trapezoid, check_positive, min_jerk, sample_times,
};

/// The time law s(t) of a [`move_l`], from 0 to 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeLaw {
    /// `s = 10 τ³ - 15 τ⁴ + 6 τ⁵`, τ = t / T: peak rate 15 / (8 T), zero rate and acceleration
    /// at both ends.
    MinJerk,
    /// Trapezoidal rate with these linear (m/s²) and angular (rad/s²) acceleration limits.
    Trapezoid {
        linear_acceleration: f64,
        angular_acceleration: f64,
    },
}

/// Speed limits, time law and sampling period of a [`move_l`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveLOptions {
    /// Linear speed limit of the tool point, m/s.
    pub linear_speed: f64,
    /// Angular speed limit, rad/s.
    pub angular_speed: f64,
    /// Shape of s(t).
    pub time_law: TimeLaw,
    /// Sampling period, s.
    pub dt: f64,
}

/// One sample of a Cartesian motion: time, path parameter, pose and joint configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianSample {
    /// Time, s.
    pub t: f64,
    /// Path parameter in [0, 1].
    pub s: f64,
    /// Commanded tool pose.
    pub pose: Isometry3<f64>,
    /// Joint configuration from the IK.
    pub q: Vec<f64>,
}

/// The inverse kinematics a Cartesian motion is mapped to joint space with: each sample's
/// joints come from `solve_near(pose, previous q)`, and each step must pass `accept_step`.
pub trait IkTracker {
    /// A joint solution for `pose`, the one nearest `near` so the motion stays on one branch;
    /// `None` where the pose is unreachable.
    fn solve_near(&mut self, pose: &Isometry3<f64>, near: &[f64]) -> Option<Vec<f64>>;

    /// Whether the step from `from` to `to` between two samples is acceptable: `false` for a
    /// jump (e.g. any joint moving more than a set step), which is reported as a singularity
    /// or branch switch.
    fn accept_step(&mut self, from: &[f64], to: &[f64]) -> bool;
}

/// An [`IkTracker`] made of two closures.
pub struct IkClosures<I, J> {
    pub solve_near: I,
    pub accept_step: J,
}

impl<I, J> IkTracker for IkClosures<I, J>
where
    I: FnMut(&Isometry3<f64>, &[f64]) -> Option<Vec<f64>>,
    J: FnMut(&[f64], &[f64]) -> bool,
{
    fn solve_near(&mut self, pose: &Isometry3<f64>, near: &[f64]) -> Option<Vec<f64>> {
        (self.solve_near)(pose, near)
    }

    fn accept_step(&mut self, from: &[f64], to: &[f64]) -> bool {
        (self.accept_step)(from, to)
    }
}

/// Straight-line move from pose `from` to pose `to`: position linear in s, orientation by
/// shortest-arc Slerp in s, s(t) from the time law with the slowest of the linear and angular
/// speed limits, sampled every `dt` (end included), each sample mapped to joints by `ik`
/// starting from `q_start`.
pub fn move_l(
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    q_start: &[f64],
    options: &MoveLOptions,
    ik: impl IkTracker,
) -> Result<Vec<CartesianSample>, TrajError> {
    let law = move_l_profile(from, to, options)?;
    let (p0, p1) = (from.translation.vector, to.translation.vector);
    let times = sample_times(law.duration(), options.dt)?;
    let poses = times.into_iter().map(|t| {
        let s = law.s(t);
        let position = p0 + (p1 - p0) * s;
        let rotation = slerp(&from.rotation, &to.rotation, s);
        (
            t,
            s,
            Isometry3::from_parts(Translation3::from(position), rotation),
        )
    });
    track(poses, q_start, ik)
}

/// How long [`move_l`] takes from `from` to `to`, s.
pub fn move_l_duration(
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    options: &MoveLOptions,
) -> Result<f64, TrajError> {
    Ok(move_l_profile(from, to, options)?.duration())
}

fn move_l_profile(
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    options: &MoveLOptions,
) -> Result<TimeLawProfile, TrajError> {
    check_positive(
        "MoveL speed limits (linear, angular)",
        &[options.linear_speed, options.angular_speed],
    )?;
    for (name, pose) in [("MoveL start pose", from), ("MoveL goal pose", to)] {
        check_pose(name, pose)?;
    }
    let length = (to.translation.vector - from.translation.vector).norm();
    let angle = from.rotation.angle_to(&to.rotation);
    TimeLawProfile::new(length, angle, options)
}

/// Rejects a pose with a non-finite translation or rotation.
fn check_pose(what: &str, pose: &Isometry3<f64>) -> Result<(), TrajError> {
    let values = pose.translation.vector.iter();
    check_values(what, values.chain(pose.rotation.coords.iter()))
}

/// s(t) for a move of `length` metres and `angle` radians.
enum TimeLawProfile {
    MinJerk { duration: f64 },
    Trapezoid(Trapezoid),
}

impl TimeLawProfile {
    fn new(length: f64, angle: f64, options: &MoveLOptions) -> Result<Self, TrajError> {
        // Rate limits on s from each limit; a zero-length component imposes none.
        let rate = |limit: f64, amount: f64| {
            if amount > 0.0 {
                limit / amount
            } else {
                f64::INFINITY
            }
        };
        let s_rate = rate(options.linear_speed, length).min(rate(options.angular_speed, angle));
        if !s_rate.is_finite() {
            // Nothing moves.
            return Ok(Self::MinJerk { duration: 0.0 });
        }
        Ok(match options.time_law {
            TimeLaw::MinJerk => Self::MinJerk {
                duration: 15.0 / 8.0 / s_rate,
            },
            TimeLaw::Trapezoid {
                linear_acceleration,
                angular_acceleration,
            } => {
                check_positive(
                    "MoveL accelerations (linear, angular)",
                    &[linear_acceleration, angular_acceleration],
                )?;
                let s_acc =
                    rate(linear_acceleration, length).min(rate(angular_acceleration, angle));
                Self::Trapezoid(Trapezoid::new(1.0, s_rate, s_acc))
            }
        })
    }

    fn duration(&self) -> f64 {
        match self {
            Self::MinJerk { duration } => *duration,
            Self::Trapezoid(p) => p.duration(),
        }
    }

    fn s(&self, t: f64) -> f64 {
        match self {
            Self::MinJerk { duration } if *duration > 0.0 => {
                let u = (t / duration).clamp(0.0, 1.0);
                u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
            }
            Self::MinJerk { .. } => 1.0,
            Self::Trapezoid(p) => p.eval(t).0.min(1.0),
        }
    }
}

/// Solves IK along `poses` from `q_start`, checking each step.
fn track(
    poses: impl Iterator<Item = (f64, f64, Isometry3<f64>)>,
    q_start: &[f64],
    mut ik: impl IkTracker,
) -> Result<Vec<CartesianSample>, TrajError> {
    let mut out: Vec<CartesianSample> = Vec::new();
    for (k, (t, s, pose)) in poses.enumerate() {
        let prev = out.last().map_or(q_start, |x| x.q.as_slice());
        let q = ik
            .solve_near(&pose, prev)
            .ok_or(TrajError::Unreachable { sample: k, s })?;
        if q.len() != prev.len() || !ik.accept_step(prev, &q) {
            return Err(TrajError::JointJump { sample: k, s });
        }
        out.push(CartesianSample { t, s, pose, q });
    }
    Ok(out)
}

/// A smooth path through several poses: positions by a minimum-jerk spline on x, y, z (at
/// rest at both ends), orientations by [`Squad`], both on the same segment durations.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianPath {
    position: PiecewisePoly,
    orientation: Squad,
}

impl CartesianPath {
    /// The path through `poses` (>= 2) with `durations[i]` from pose i to pose i + 1.
    pub fn new(poses: &[Isometry3<f64>], durations: &[f64]) -> Result<Self, TrajError> {
        for (i, pose) in poses.iter().enumerate() {
            check_pose(&format!("poses[{i}]"), pose)?;
        }
        let xyz: Vec<[f64; 3]> = poses.iter().map(|p| p.translation.vector.into()).collect();
        let rotations: Vec<UnitQuaternion<f64>> = poses.iter().map(|p| p.rotation).collect();
        Ok(Self {
            position: min_jerk(&xyz, durations, &EndConditions::default())?,
            orientation: Squad::new(&rotations, durations)?,
        })
    }

    /// Total duration.
    pub fn duration(&self) -> f64 {
        self.position.duration()
    }

    /// The pose at t (clamped to [0, duration]).
    pub fn pose(&self, t: f64) -> Isometry3<f64> {
        let p = self.position.derivative(t, 0);
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            self.orientation.eval(t),
        )
    }

    /// Samples the path every `dt` (end included) and maps it to joints as [`move_l`] does;
    /// `s` in the samples is t / duration.
    pub fn track(
        &self,
        dt: f64,
        q_start: &[f64],
        ik: impl IkTracker,
    ) -> Result<Vec<CartesianSample>, TrajError> {
        let total = self.duration();
        let poses = sample_times(total, dt)?
            .into_iter()
            .map(|t| (t, t / total, self.pose(t)));
        track(poses, q_start, ik)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::quaternion::tests::keys;

    /// IK of a 3-joint Cartesian "robot": q is the position, orientation ignored.
    fn xyz_ik(pose: &Isometry3<f64>, _near: &[f64]) -> Option<Vec<f64>> {
        let p = pose.translation.vector;
        (p.norm() < 2.0).then(|| vec![p.x, p.y, p.z])
    }

    /// [`xyz_ik`], accepting every step.
    fn any_step() -> impl IkTracker {
        IkClosures {
            solve_near: xyz_ik,
            accept_step: |_: &[f64], _: &[f64]| true,
        }
    }

    /// [`xyz_ik`], accepting steps of under 5 cm on every axis.
    fn small_steps() -> impl IkTracker {
        IkClosures {
            solve_near: xyz_ik,
            accept_step: |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.05),
        }
    }

    /// A min-jerk MoveL from `from` to `to`, from q = 0.
    fn min_jerk_move(
        from: &Isometry3<f64>,
        to: &Isometry3<f64>,
        ik: impl IkTracker,
    ) -> Result<Vec<CartesianSample>, TrajError> {
        move_l(from, to, &[0.0; 3], &options(TimeLaw::MinJerk), ik)
    }

    fn options(time_law: TimeLaw) -> MoveLOptions {
        MoveLOptions {
            linear_speed: 0.5,
            angular_speed: 1.0,
            time_law,
            dt: 0.01,
        }
    }

    #[test]
    fn move_l_is_straight_and_speed_limited() {
        let from = Isometry3::translation(0.0, 0.0, 0.0);
        let to = Isometry3::from_parts(
            Translation3::new(1.0, 0.5, 0.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
        );
        let length = 1.25_f64.sqrt();
        for law in [
            TimeLaw::MinJerk,
            TimeLaw::Trapezoid {
                linear_acceleration: 1.0,
                angular_acceleration: 2.0,
            },
        ] {
            let out =
                move_l(&from, &to, &[0.0; 3], &options(law), small_steps()).expect("reachable");
            let last = out.last().expect("samples");
            assert_eq!(last.s, 1.0);
            assert!((last.pose.translation.vector - to.translation.vector).norm() < 1e-12);
            assert!(last.pose.rotation.angle_to(&to.rotation) < 1e-9);
            let mut peak = 0.0_f64;
            for pair in out.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                let v =
                    (b.pose.translation.vector - a.pose.translation.vector).norm() / (b.t - a.t);
                peak = peak.max(v);
                // On the segment: the position is s of the way along.
                let expected = to.translation.vector * b.s;
                assert!((b.pose.translation.vector - expected).norm() < 1e-12);
                assert!((b.pose.rotation.angle() - 0.3 * b.s).abs() < 1e-9);
            }
            assert!(peak <= 0.5 + 1e-3 && peak > 0.45, "{law:?}: {peak}");
            if law == TimeLaw::MinJerk {
                assert!((last.t - 15.0 / 8.0 * length / 0.5).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn move_l_reports_unreachable_and_jumps() {
        let from = Isometry3::translation(0.0, 0.0, 0.0);
        let to = Isometry3::translation(3.0, 0.0, 0.0);
        let e = min_jerk_move(&from, &to, any_step()).unwrap_err();
        let TrajError::Unreachable { sample, s } = e else {
            panic!("{e}")
        };
        // |x| < 2 is reachable: the first unreachable sample is where s crosses 2/3.
        assert!(s >= 2.0 / 3.0 && sample > 0);
        assert!(e.to_string().starts_with("pose unreachable at sample"));
        // A branch switch half-way: the IK flips the sign of joint 0 beyond x = 1.
        let flip_ik = IkClosures {
            solve_near: |p: &Isometry3<f64>, _: &[f64]| {
                let x = p.translation.vector.x;
                Some(vec![if x > 1.0 { -x } else { x }, 0.0, 0.0])
            },
            accept_step: |a: &[f64], b: &[f64]| (a[0] - b[0]).abs() < 0.1,
        };
        let to = Isometry3::translation(1.5, 0.0, 0.0);
        let e = min_jerk_move(&from, &to, flip_ik).unwrap_err();
        let TrajError::JointJump { s, .. } = e else {
            panic!("{e}")
        };
        assert!((s * 1.5 - 1.0).abs() < 0.02, "{s}");
        let bad = Isometry3::translation(f64::NAN, 0.0, 0.0);
        assert_eq!(
            min_jerk_move(&from, &bad, any_step())
                .unwrap_err()
                .to_string(),
            "MoveL goal pose = NaN must be finite"
        );
        // No motion at all: one sample.
        let out = min_jerk_move(&from, &from, any_step()).expect("ok");
        assert_eq!(out.len(), 1);
    }

    #[test]
    fn cartesian_path_through_poses() {
        let k = keys(5, 4);
        let poses: Vec<Isometry3<f64>> = k
            .iter()
            .enumerate()
            .map(|(i, r)| Isometry3::from_parts(Translation3::new(0.2 * i as f64, 0.1, 0.0), *r))
            .collect();
        let path = CartesianPath::new(&poses, &[1.0, 1.0, 1.0]).expect("ok");
        for (i, p) in poses.iter().enumerate() {
            let got = path.pose(i as f64);
            assert!((got.translation.vector - p.translation.vector).norm() < 1e-12);
            assert!(got.rotation.angle_to(&p.rotation) < 1e-9);
        }
        let out = path
            .track(0.05, &[0.0, 0.1, 0.0], small_steps())
            .expect("ok");
        assert_eq!(out.len(), 61);
        assert_eq!(out.last().map(|x| x.s), Some(1.0));
    }
}
