//! Cartesian interpolation: quaternion Slerp and Squad, straight-line moves (MoveL) and
//! multi-pose paths, mapped to joint space through a caller-given inverse kinematics.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::{
    EndConditions, PiecewisePoly, TrajError, Trapezoid, check_positive, min_jerk, sample_times,
};

/// Below this angle between quaternions (rad, in 4-D) Slerp falls back to normalised lerp.
const SLERP_EPS: f64 = 1e-9;

/// Great-arc interpolation on the unit 3-sphere from `a` (u = 0) to `b` (u = 1), without
/// choosing the shorter of the two rotations (Squad needs exactly this one). Callers keep
/// `a · b` well away from -1, where the arc is undefined.
fn slerp_raw(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, u: f64) -> UnitQuaternion<f64> {
    let dot = a.coords.dot(&b.coords).clamp(-1.0, 1.0);
    let theta = dot.acos();
    let sin = theta.sin();
    let coords = if sin < SLERP_EPS {
        a.coords * (1.0 - u) + b.coords * u
    } else {
        a.coords * (((1.0 - u) * theta).sin() / sin) + b.coords * ((u * theta).sin() / sin)
    };
    UnitQuaternion::new_normalize(Quaternion::from(coords))
}

/// Spherical linear interpolation from `a` (u = 0) to `b` (u = 1) along the shortest arc:
/// `b` and `-b` (the same rotation) give the same result.
pub fn slerp(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, u: f64) -> UnitQuaternion<f64> {
    if a.coords.dot(&b.coords) < 0.0 {
        slerp_raw(a, &UnitQuaternion::new_unchecked(-b.into_inner()), u)
    } else {
        slerp_raw(a, b, u)
    }
}

/// log of a unit quaternion with w >= 0, as the vector part (half the rotation vector).
fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    q.scaled_axis() * 0.5
}

/// exp of a pure quaternion given by its vector part.
fn exp(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(v * 2.0)
}

/// Shoemake's spherical quadrangle interpolation through key orientations at given times.
///
/// Keys are flipped into one hemisphere (each within 90° in 4-D of the previous one, so every
/// segment takes the short way), and the intermediate quaternions are
/// `s_i = q_i exp(-(log(q_i⁻¹ q_{i+1}) + log(q_i⁻¹ q_{i-1})) / 4)`, with `s = q` at the ends.
/// The curve passes through every key and is C1 at the keys when neighbouring durations are
/// equal (with unequal durations the angular velocity jumps in magnitude, not in direction).
#[derive(Clone, Debug, PartialEq)]
pub struct Squad {
    keys: Vec<UnitQuaternion<f64>>,
    inner: Vec<UnitQuaternion<f64>>,
    breaks: Vec<f64>,
}

impl Squad {
    /// Squad through `keys` (>= 2) with `durations[i]` from key i to key i + 1.
    pub fn new(keys: &[UnitQuaternion<f64>], durations: &[f64]) -> Result<Self, TrajError> {
        if keys.len() < 2 {
            return Err(TrajError::TooFewWaypoints(keys.len()));
        }
        if durations.len() != keys.len() - 1 {
            return Err(TrajError::Length {
                what: "durations".to_string(),
                got: durations.len(),
                expected: keys.len() - 1,
            });
        }
        check_positive("durations", durations)?;
        for (i, q) in keys.iter().enumerate() {
            check_values(&format!("orientation keys[{i}]"), q.coords.iter())?;
        }
        let mut aligned: Vec<UnitQuaternion<f64>> = Vec::with_capacity(keys.len());
        for q in keys {
            let q = match aligned.last() {
                Some(prev) if prev.coords.dot(&q.coords) < 0.0 => {
                    UnitQuaternion::new_unchecked(-q.into_inner())
                }
                _ => *q,
            };
            aligned.push(q);
        }
        let m = aligned.len();
        let inner = (0..m)
            .map(|i| {
                if i == 0 || i == m - 1 {
                    return aligned[i];
                }
                let inv = aligned[i].inverse();
                let sum = log(&(inv * aligned[i + 1])) + log(&(inv * aligned[i - 1]));
                aligned[i] * exp(&(-sum / 4.0))
            })
            .collect();
        let mut breaks = vec![0.0];
        for h in durations {
            breaks.push(breaks[breaks.len() - 1] + h);
        }
        Ok(Self {
            keys: aligned,
            inner,
            breaks,
        })
    }

    /// Total duration.
    pub fn duration(&self) -> f64 {
        self.breaks[self.breaks.len() - 1]
    }

    /// The orientation at t (clamped to [0, duration]).
    pub fn eval(&self, t: f64) -> UnitQuaternion<f64> {
        let n = self.keys.len() - 1;
        let t = t.clamp(0.0, self.duration());
        let i = self.breaks[1..n].partition_point(|&b| b <= t);
        let u = ((t - self.breaks[i]) / (self.breaks[i + 1] - self.breaks[i])).clamp(0.0, 1.0);
        let outer = slerp_raw(&self.keys[i], &self.keys[i + 1], u);
        let inner = slerp_raw(&self.inner[i], &self.inner[i + 1], u);
        slerp_raw(&outer, &inner, 2.0 * u * (1.0 - u))
    }
}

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

/// Straight-line move from pose `from` to pose `to`: position linear in s, orientation by
/// shortest-arc Slerp in s, s(t) from the time law with the slowest of the linear and angular
/// speed limits, sampled every `dt` (end included).
///
/// Each sample's joints come from `ik(pose, previous q)` (starting from `q_start`), which
/// should return the solution nearest the reference so the motion stays on one branch;
/// `accept_step(previous q, q)` must return false for a jump (e.g. any joint moving more than
/// a set step), which is reported as a singularity or branch switch.
pub fn move_l<I, J>(
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    q_start: &[f64],
    options: &MoveLOptions,
    ik: I,
    accept_step: J,
) -> Result<Vec<CartesianSample>, TrajError>
where
    I: FnMut(&Isometry3<f64>, &[f64]) -> Option<Vec<f64>>,
    J: FnMut(&[f64], &[f64]) -> bool,
{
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
    track(poses, q_start, ik, accept_step)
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

/// Rejects the first non-finite value, naming `what`.
fn check_values<'a>(
    what: &str,
    mut values: impl Iterator<Item = &'a f64>,
) -> Result<(), TrajError> {
    match values.find(|v| !v.is_finite()) {
        Some(&value) => Err(TrajError::Invalid {
            what: what.to_string(),
            value,
            requirement: "finite",
        }),
        None => Ok(()),
    }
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
fn track<P, I, J>(
    poses: P,
    q_start: &[f64],
    mut ik: I,
    mut accept_step: J,
) -> Result<Vec<CartesianSample>, TrajError>
where
    P: Iterator<Item = (f64, f64, Isometry3<f64>)>,
    I: FnMut(&Isometry3<f64>, &[f64]) -> Option<Vec<f64>>,
    J: FnMut(&[f64], &[f64]) -> bool,
{
    let mut out: Vec<CartesianSample> = Vec::new();
    for (k, (t, s, pose)) in poses.enumerate() {
        let prev = out.last().map_or(q_start, |x| x.q.as_slice());
        let q = ik(&pose, prev).ok_or(TrajError::Unreachable { sample: k, s })?;
        if q.len() != prev.len() || !accept_step(prev, &q) {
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
    pub fn track<I, J>(
        &self,
        dt: f64,
        q_start: &[f64],
        ik: I,
        accept_step: J,
    ) -> Result<Vec<CartesianSample>, TrajError>
    where
        I: FnMut(&Isometry3<f64>, &[f64]) -> Option<Vec<f64>>,
        J: FnMut(&[f64], &[f64]) -> bool,
    {
        let total = self.duration();
        let poses = sample_times(total, dt)?
            .into_iter()
            .map(|t| (t, t / total, self.pose(t)));
        track(poses, q_start, ik, accept_step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::reference::Rng;
    use proptest::prelude::*;

    fn random_rotation(rng: &mut Rng) -> UnitQuaternion<f64> {
        UnitQuaternion::new_normalize(Quaternion::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ))
    }

    fn flip(q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        UnitQuaternion::new_unchecked(-q.into_inner())
    }

    /// Angle between two rotations (q and -q are the same rotation).
    fn dist(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
        a.angle_to(b)
    }

    proptest! {
        #[test]
        fn slerp_identities(seed in 0u64..10_000, u in 0.0..=1.0f64) {
            let mut rng = Rng::new(seed);
            let (a, b) = (random_rotation(&mut rng), random_rotation(&mut rng));
            let q = slerp(&a, &b, u);
            prop_assert!((q.coords.norm() - 1.0).abs() < 1e-12);
            prop_assert!(dist(&slerp(&a, &b, 0.0), &a) < 1e-7);
            prop_assert!(dist(&slerp(&a, &b, 1.0), &b) < 1e-7);
            // Shortest arc: -b gives the same rotations, and the angle is split linearly.
            prop_assert!(dist(&slerp(&a, &flip(&b), u), &q) < 1e-7);
            let total = a.angle_to(&b);
            prop_assert!((a.angle_to(&q) - u * total).abs() < 1e-7);
            prop_assert!(total <= std::f64::consts::PI + 1e-12);
        }
    }

    #[test]
    fn slerp_of_near_identical_rotations_is_finite() {
        let a = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let b = a * UnitQuaternion::from_euler_angles(1e-13, 0.0, 0.0);
        let q = slerp(&a, &b, 0.5);
        assert!(q.coords.iter().all(|c| c.is_finite()) && dist(&q, &a) < 1e-12);
    }

    fn keys(seed: u64, n: usize) -> Vec<UnitQuaternion<f64>> {
        // Random steps of under ~1 rad, with random sign flips of the stored quaternions.
        let mut rng = Rng::new(seed);
        let mut q = random_rotation(&mut rng);
        (0..n)
            .map(|i| {
                let axis = Vector3::new(
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                );
                q *= UnitQuaternion::from_scaled_axis(axis * 0.6);
                if i % 2 == 1 { flip(&q) } else { q }
            })
            .collect()
    }

    #[test]
    fn squad_passes_through_keys_and_is_smooth() {
        let k = keys(3, 6);
        let h = vec![0.5; 5];
        let sq = Squad::new(&k, &h).expect("ok");
        for (i, key) in k.iter().enumerate() {
            let q = sq.eval(0.5 * i as f64);
            assert!(dist(&q, key) < 1e-9, "key {i}");
            assert!((q.coords.norm() - 1.0).abs() < 1e-12);
        }
        // C0 everywhere and C1 at the keys: one-sided angular velocities agree.
        let e = 1e-6;
        for i in 1..5 {
            let t = 0.5 * i as f64;
            let c = sq.eval(t);
            let w_left = (sq.eval(t - e).inverse() * c).scaled_axis() / e;
            let w_right = (c.inverse() * sq.eval(t + e)).scaled_axis() / e;
            assert!(
                (w_left - w_right).norm() < 1e-4 * w_left.norm().max(1.0),
                "key {i}"
            );
        }
        // No jumps between keys: consecutive samples stay close.
        let n = 2000;
        for i in 0..n {
            let (t0, t1) = (2.5 * i as f64 / n as f64, 2.5 * (i + 1) as f64 / n as f64);
            assert!(dist(&sq.eval(t0), &sq.eval(t1)) < 0.02);
        }
        assert!(Squad::new(&k[..1], &[]).is_err());
        assert!(Squad::new(&k, &[0.5; 4]).is_err());
    }

    #[test]
    fn squad_of_two_keys_is_slerp() {
        let k = keys(8, 2);
        let sq = Squad::new(&k, &[2.0]).expect("ok");
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            assert!(dist(&sq.eval(2.0 * u), &slerp(&k[0], &k[1], u)) < 1e-9);
        }
    }

    /// IK of a 3-joint Cartesian "robot": q is the position, orientation ignored.
    fn xyz_ik(pose: &Isometry3<f64>, _near: &[f64]) -> Option<Vec<f64>> {
        let p = pose.translation.vector;
        (p.norm() < 2.0).then(|| vec![p.x, p.y, p.z])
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
            let out = move_l(&from, &to, &[0.0; 3], &options(law), xyz_ik, |a, b| {
                a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.05)
            })
            .expect("reachable");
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
        let e = move_l(
            &from,
            &to,
            &[0.0; 3],
            &options(TimeLaw::MinJerk),
            xyz_ik,
            |_, _| true,
        )
        .unwrap_err();
        let TrajError::Unreachable { sample, s } = e else {
            panic!("{e}")
        };
        // |x| < 2 is reachable: the first unreachable sample is where s crosses 2/3.
        assert!(s >= 2.0 / 3.0 && sample > 0);
        assert!(e.to_string().starts_with("pose unreachable at sample"));
        // A branch switch half-way: the IK flips the sign of joint 0 beyond x = 1.
        let flip_ik = |p: &Isometry3<f64>, _: &[f64]| {
            let x = p.translation.vector.x;
            Some(vec![if x > 1.0 { -x } else { x }, 0.0, 0.0])
        };
        let to = Isometry3::translation(1.5, 0.0, 0.0);
        let e = move_l(
            &from,
            &to,
            &[0.0; 3],
            &options(TimeLaw::MinJerk),
            flip_ik,
            |a, b| (a[0] - b[0]).abs() < 0.1,
        )
        .unwrap_err();
        let TrajError::JointJump { s, .. } = e else {
            panic!("{e}")
        };
        assert!((s * 1.5 - 1.0).abs() < 0.02, "{s}");
        let bad = Isometry3::translation(f64::NAN, 0.0, 0.0);
        let e = move_l(
            &from,
            &bad,
            &[0.0; 3],
            &options(TimeLaw::MinJerk),
            xyz_ik,
            |_, _| true,
        );
        assert_eq!(
            e.unwrap_err().to_string(),
            "MoveL goal pose = NaN must be finite"
        );
        // No motion at all: one sample.
        let out = move_l(
            &from,
            &from,
            &[0.0; 3],
            &options(TimeLaw::MinJerk),
            xyz_ik,
            |_, _| true,
        )
        .expect("ok");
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
            .track(0.05, &[0.0, 0.1, 0.0], xyz_ik, |a, b| {
                a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.05)
            })
            .expect("ok");
        assert_eq!(out.len(), 61);
        assert_eq!(out.last().map(|x| x.s), Some(1.0));
    }
}
