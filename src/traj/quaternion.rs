//! Quaternion interpolation: shortest-arc Slerp, and Shoemake's Squad through key orientations.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::{TrajError, check_durations};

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
        check_durations(durations)?;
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

/// Rejects the first non-finite value, naming `what`.
pub(super) fn check_values<'a>(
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

#[cfg(test)]
pub(super) mod tests {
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

    pub(in crate::traj) fn keys(seed: u64, n: usize) -> Vec<UnitQuaternion<f64>> {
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
}
