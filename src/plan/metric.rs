//! The joint-space measure RRT-Connect finds nearest nodes and takes its steps by: each
//! joint's change weighted by the square root of its lever arm over the mean lever arm.
//!
//! A radian of the first joint swings the whole arm; a radian of the last turns only the
//! flange. The plain Euclidean metric treats them alike, so a step toward a sample swings the
//! arm into the obstacles as readily as it turns the wrist, and a node whose wrist is far from
//! a sample's counts as far from it. A joint's lever arm is the farthest any cylinder lies from
//! its axis (the world's motion radii), so the weights follow the robot file. Weights equal to
//! the lever arms would measure swept distance; the square root lies between that and joint
//! space, and was measured best of the powers 0, ¼, ½, ¾ and 1 (README, Speed). A joint that
//! moves no cylinder (the Puma's last, which turns its flange about its own axis) weighs 0: no
//! collision depends on it, and a step carries it along with the others.

use super::search::steer_by;
use crate::collision::CollisionWorld;

/// Per-joint weights of the weighted Euclidean metric.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct JointMetric {
    weights: Vec<f64>,
}

impl JointMetric {
    /// The weights of `world`'s robot (all 1 for a robot whose joints move no cylinder).
    pub fn of(world: &CollisionWorld) -> Self {
        let dof = world.robot().dof();
        let levers: Vec<f64> = (0..dof)
            .map(|j| {
                (0..world.cylinder_count())
                    .map(|k| world.motion_radius(k, j))
                    .fold(0.0, f64::max)
            })
            .collect();
        let mean = levers.iter().sum::<f64>() / dof.max(1) as f64;
        let weights = levers
            .iter()
            .map(|lever| {
                if mean > 0.0 {
                    (lever / mean).sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        Self { weights }
    }

    /// `q` in the coordinates where the metric is Euclidean (each joint times its weight), for
    /// the nearest-neighbour index.
    pub fn scaled_into(&self, q: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(q.iter().zip(&self.weights).map(|(x, w)| x * w));
    }

    /// `from` moved toward `to` by at most `range` in this metric, written to `out`; `true`
    /// when it reached `to`.
    pub fn steer_into(&self, from: &[f64], to: &[f64], range: f64, out: &mut Vec<f64>) -> bool {
        let d = from
            .iter()
            .zip(to)
            .zip(&self.weights)
            .map(|((a, b), w)| (w * (b - a)).powi(2))
            .sum::<f64>()
            .sqrt();
        steer_by(from, to, d, range, out)
    }

    /// The most a step of `range` can move each joint: `range` over its weight, and no more
    /// than the span of its `limits` (a joint of weight 0 moves at most that far).
    pub fn joint_reach(&self, range: f64, limits: &[[f64; 2]]) -> Vec<f64> {
        self.weights
            .iter()
            .zip(limits)
            .map(|(w, [lo, hi])| (range / w).min(hi - lo))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::scene::builtin_scene;

    fn puma_metric() -> (JointMetric, Vec<[f64; 2]>) {
        let world = builtin_scene("narrow").expect("built in").collision_world();
        (JointMetric::of(&world), world.robot().limits())
    }

    /// The shoulder's joints weigh most, the wrist's least, the flange's 0; the weights'
    /// squares average 1 over the joints (the mean lever arm is the unit).
    #[test]
    fn the_puma_weighs_its_joints_by_their_lever_arms() {
        let (metric, _) = puma_metric();
        let w = &metric.weights;
        assert!(w.windows(2).all(|p| p[0] >= p[1]), "{w:?}");
        assert!(w[0] > 1.3 && w[4] < 0.6 && w[5] == 0.0, "{w:?}");
        let mean_square = w.iter().map(|x| x * x).sum::<f64>() / w.len() as f64;
        assert!((mean_square - 1.0).abs() < 1e-12, "{mean_square}");
    }

    /// A step ends `range` from its start in the metric (or at the target), on the straight
    /// joint-space line, and moves no joint farther than its reach; the index's coordinates
    /// measure the same distance.
    #[test]
    fn steps_keep_to_the_range_and_the_reach() {
        let (metric, limits) = puma_metric();
        let range = 45f64.to_radians();
        let reach = metric.joint_reach(range, &limits);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let random = |rng: &mut ChaCha8Rng| -> Vec<f64> {
            limits
                .iter()
                .map(|[lo, hi]| rng.random_range(*lo..*hi))
                .collect()
        };
        let (mut out, mut sa, mut sb) = (Vec::new(), Vec::new(), Vec::new());
        let mut arrived = 0;
        for _ in 0..2000 {
            let (a, b) = (random(&mut rng), random(&mut rng));
            // Some targets near, so that some steps arrive.
            let b: Vec<f64> = if rng.random_bool(0.3) {
                a.iter().zip(&b).map(|(x, y)| x + 0.1 * (y - x)).collect()
            } else {
                b
            };
            let reached = metric.steer_into(&a, &b, range, &mut out);
            metric.scaled_into(&a, &mut sa);
            metric.scaled_into(&out, &mut sb);
            let step = crate::plan::distance(&sa, &sb);
            if reached {
                assert_eq!(out, b);
                assert!(step <= range * (1.0 + 1e-12));
                arrived += 1;
            } else {
                assert!((step - range).abs() < 1e-12, "{step}");
                let t = (out[0] - a[0]) / (b[0] - a[0]);
                for j in 0..a.len() {
                    assert!((a[j] + t * (b[j] - a[j]) - out[j]).abs() < 1e-12);
                }
            }
            for j in 0..a.len() {
                assert!(
                    (out[j] - a[j]).abs() <= reach[j] * (1.0 + 1e-12),
                    "joint {j}"
                );
            }
        }
        assert!(arrived > 100 && arrived < 1900, "{arrived}");
        // The flange's reach is its whole span; the shoulder's less than the range.
        assert_eq!(reach[5], limits[5][1] - limits[5][0]);
        assert!(reach[0] < range);
    }
}
