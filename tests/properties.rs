//! Property tests: IK ∘ FK round trips, the cylinder–ball distance against an independent
//! closest-point routine and point-in-solid test, proven-free edges against a dense
//! independent check, shortcutting, and trajectories at rest at their end waypoints.

mod common;

use std::f64::consts::PI;

use armviz::collision::distance::cylinder_ball_distance;
use armviz::collision::{
    Ball, CollisionWorld, Contact, EdgeScratch, EdgeVerdict, PosedCylinder, balls,
};
use armviz::plan::{Prover, Sampler, path_length, shorten};
use armviz::robot::ik::pose_error;
use armviz::robot::solve_ik;
use armviz::scene::builtin_robot;
use armviz::traj::{EndConditions, Method, time_scale};
use common::{
    DENSE_STEP, Solid, closest_point, dense_edge, inside, min_distance, solid_ball_distance, solids,
};
use nalgebra::{Point3, Vector3};
use proptest::collection::vec;
use proptest::prelude::*;

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        max_global_rejects: 100_000,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A cylinder with a random pose: base, a direction (normalised here), length and radius.
fn cylinder() -> impl Strategy<Value = PosedCylinder> {
    (
        vec(-1.0..1.0f64, 3),
        vec(-1.0..1.0f64, 3),
        1e-3..1.0f64,
        1e-3..0.5f64,
    )
        .prop_filter_map("a usable axis direction", |(base, dir, length, radius)| {
            let d = Vector3::new(dir[0], dir[1], dir[2]);
            (d.norm() > 0.1).then(|| PosedCylinder {
                base: Point3::new(base[0], base[1], base[2]),
                axis: d.normalize(),
                length,
                radius,
            })
        })
}

fn solid_of(c: &PosedCylinder) -> Solid {
    Solid {
        a: c.base.coords,
        b: c.base.coords + c.axis * c.length,
        radius: c.radius,
    }
}

fn ball_at(center: Vector3<f64>, radius: f64) -> Ball {
    Ball {
        center: [center.x, center.y, center.z],
        radius,
    }
}

/// A unit vector orthogonal to `axis`, at angle `phi` around it.
fn normal_at(axis: &Vector3<f64>, phi: f64) -> Vector3<f64> {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = axis.cross(&helper).normalize();
    let e2 = axis.cross(&e1);
    e1 * phi.cos() + e2 * phi.sin()
}

proptest! {
    #![proptest_config(config(2000))]

    /// Random q → pose → every IK solution reproduces the pose to 1e-9, and one of them is q
    /// (mod 2π). Wrist-singular poses (sin q5 ≈ 0) are left out: there only q4 + q6 (or
    /// q4 − q6) is determined, so q itself need not come back.
    #[test]
    fn ik_of_fk_reproduces_the_pose_and_finds_q(q in vec(-PI..PI, 6)) {
        prop_assume!(q[4].sin().abs() > 1e-3);
        let robot = builtin_robot();
        let target = robot.tool_pose(&q);
        let solutions = solve_ik(&robot, &target, &q);
        prop_assert!(!solutions.is_empty() && solutions.len() <= 8, "{} solutions", solutions.len());
        for s in &solutions {
            let (p, r) = pose_error(&robot, s, &target);
            prop_assert!(p.norm() <= 1e-9 && r.norm() <= 1e-9, "residual {} m {} rad for {:?}", p.norm(), r.norm(), s);
            prop_assert!(robot.within_limits(s));
        }
        let found = solutions
            .iter()
            .any(|s| s.iter().zip(&q).all(|(a, b)| angle_diff(*a, *b) < 1e-6));
        prop_assert!(found, "q = {:?} not among {:?}", q, solutions);
    }

    /// Non-negative, equal to the independent closest-point distance, zero exactly when the
    /// solids overlap: a zero has a witness point inside both; a positive distance has no
    /// sampled point of the ball inside the cylinder.
    #[test]
    fn distance_is_exact_and_zero_exactly_on_overlap(
        c in cylinder(),
        center in vec(-2.0..2.0f64, 3),
        r in 1e-3..0.8f64,
        probes in vec((vec(-1.0..1.0f64, 3), 0.0..1.0f64), 64),
    ) {
        let centre = Vector3::new(center[0], center[1], center[2]);
        let ball = ball_at(centre, r);
        let d = cylinder_ball_distance(&c, &ball);
        let solid = solid_of(&c);
        let x = closest_point(&solid, &centre);
        let gap = (centre - x).norm();
        prop_assert!(d >= 0.0 && d.is_finite(), "d = {}", d);
        prop_assert!((d - (gap - r).max(0.0)).abs() <= 1e-12 * (1.0 + gap), "d = {} vs {}", d, gap - r);
        if d == 0.0 {
            // A witness: the nearest cylinder point lies in the cylinder and in the ball.
            prop_assert!(inside(&solid, &x, 1e-12) && gap <= r + 1e-12, "gap {} r {}", gap, r);
        } else {
            prop_assert!(gap > r);
            for (dir, scale) in &probes {
                let u = Vector3::new(dir[0], dir[1], dir[2]);
                if u.norm() < 1e-9 || u.norm() > 1.0 {
                    continue;
                }
                let y = centre + u * (r * scale);
                prop_assert!(!inside(&solid, &y, 0.0), "ball point {:?} inside, yet d = {}", y, d);
            }
        }
    }

    /// A ball whose centre is within its radius of a point of the cylinder is at distance 0.
    #[test]
    fn overlapping_solids_are_at_distance_zero(
        c in cylinder(),
        along in 0.0..=1.0f64,
        out in 0.0..=1.0f64,
        phi in 0.0..(2.0 * PI),
        dir in vec(-1.0..1.0f64, 3),
        reach in 0.0..0.999f64,
        r in 1e-3..0.8f64,
    ) {
        let inner = c.base.coords + c.axis * (along * c.length) + normal_at(&c.axis, phi) * (out * c.radius);
        let u = Vector3::new(dir[0], dir[1], dir[2]);
        prop_assume!(u.norm() > 1e-6);
        let centre = inner + u.normalize() * (reach * r);
        prop_assert!(inside(&solid_of(&c), &inner, 1e-12));
        let d = cylinder_ball_distance(&c, &ball_at(centre, r));
        prop_assert_eq!(d, 0.0);
    }

    /// Moving the ball's centre by δ changes the distance by at most |δ|.
    #[test]
    fn distance_is_one_lipschitz_in_the_centre(
        c in cylinder(),
        center in vec(-2.0..2.0f64, 3),
        delta in vec(-1.0..1.0f64, 3),
        scale in prop_oneof![Just(1e-6), Just(1e-3), Just(1.0)],
        r in 1e-3..0.8f64,
    ) {
        let c1 = Vector3::new(center[0], center[1], center[2]);
        let step = Vector3::new(delta[0], delta[1], delta[2]) * scale;
        let d1 = cylinder_ball_distance(&c, &ball_at(c1, r));
        let d2 = cylinder_ball_distance(&c, &ball_at(c1 + step, r));
        prop_assert!((d1 - d2).abs() <= step.norm() + 1e-12, "|{} - {}| > {}", d1, d2, step.norm());
    }
}

/// Random balls around the Puma's working volume.
fn obstacles() -> impl Strategy<Value = Vec<Ball>> {
    vec((vec(-0.8..0.8f64, 2), 0.1..1.3f64, 0.02..0.15f64), 3..9).prop_map(|v| {
        v.into_iter()
            .map(|(xy, z, radius)| Ball {
                center: [xy[0], xy[1], z],
                radius,
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(config(150))]

    /// An edge proven free has no configuration, checked every 0.1° per joint by the
    /// independent routine, closer than the clearance; a reported collision is one.
    #[test]
    fn proven_free_edges_hold_under_a_dense_independent_check(
        obstacles in obstacles(),
        a in vec(-PI..PI, 6),
        delta in vec(-0.6..0.6f64, 6),
        clearance in prop_oneof![Just(0.0), Just(0.01), Just(0.05)],
    ) {
        let robot = builtin_robot();
        let b: Vec<f64> = a.iter().zip(&delta).map(|(x, d)| x + d).collect();
        let world = CollisionWorld::new(robot.clone(), balls(&obstacles), &[], clearance);
        let report = world.prove_edge(&a, &b, &mut EdgeScratch::default());
        if let EdgeVerdict::Collides { s, contact } = report.verdict {
            let q: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + s * (y - x)).collect();
            let d = min_distance(&robot, &obstacles, &[], &q);
            prop_assert!(d < clearance + 1e-9, "reported collision at s = {} is {} m away", s, d);
            // The contact reported is a pair closer than the clearance (not necessarily the
            // closest), with its true distance.
            let Contact::Obstacle(pair) = contact else {
                return Err(TestCaseError::fail(format!("{contact:?} in a world of balls only")));
            };
            let own = solid_ball_distance(&solids(&robot, &q)[pair.cylinder], &obstacles[pair.obstacle]);
            prop_assert!((pair.distance - own).abs() < 1e-9, "pair distance {} vs {}", pair.distance, own);
            prop_assert!(own < clearance + 1e-9 && own >= d - 1e-9, "{} with the clearance {} and the least {}", own, clearance, d);
        }
        prop_assume!(report.is_free());
        let (d, at) = dense_edge(&|q| min_distance(&robot, &obstacles, &[], q), &a, &b);
        prop_assert!(d >= clearance - 1e-9, "proven edge reaches {} m < {} at {:?}", d, clearance, at);
        // The dense check really is at most 0.1° apart.
        let span = a.iter().zip(&b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        prop_assert!(span / (span / DENSE_STEP).ceil().max(1.0) <= DENSE_STEP + 1e-15);
    }

    /// Shortcutting keeps both ends and never lengthens the path, free or not.
    #[test]
    fn shortcutting_never_lengthens_and_keeps_the_ends(
        obstacles in obstacles(),
        path in vec(vec(-PI..PI, 6), 2..8),
        seed in 0u64..1000,
    ) {
        let robot = builtin_robot();
        let world = CollisionWorld::new(robot.clone(), balls(&obstacles), &[], 0.01);
        let mut prover = Prover::new(&world);
        let mut sampler = Sampler::new(seed, robot.limits());
        let short = shorten(&mut prover, &path, &mut sampler, 30);
        prop_assert!(path_length(&short) <= path_length(&path) + 1e-12,
            "{} > {}", path_length(&short), path_length(&path));
        prop_assert_eq!(short.first(), path.first());
        prop_assert_eq!(short.last(), path.last());
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

proptest! {
    #![proptest_config(config(200))]

    /// Every method, as built and once time-scaled to limits, starts at the first waypoint
    /// and ends at the last at rest (velocity and acceleration zero), passes through every
    /// waypoint at its time, and lasts the sum of its durations.
    #[test]
    fn trajectories_start_and_end_at_rest_at_their_waypoints(
        (waypoints, durations) in (1usize..7, 2usize..7).prop_flat_map(|(dof, n)| (
            vec(vec(-3.0..3.0f64, dof), n),
            vec(0.2..3.0f64, n - 1),
        )),
        v_max in 0.2..3.0f64,
        a_max in 0.2..5.0f64,
    ) {
        let dof = waypoints[0].len();
        let total: f64 = durations.iter().sum();
        for method in Method::ALL {
            let built = method.build(&waypoints, &durations, &EndConditions::default());
            let built = match built {
                Ok(t) => t,
                Err(e) => return Err(TestCaseError::fail(format!("{}: {e}", method.name()))),
            };
            prop_assert!((built.duration() - total).abs() <= 1e-12 * total);
            // Interior waypoints at the cumulative durations.
            let mut t = 0.0;
            for (k, w) in waypoints.iter().enumerate() {
                let q = built.eval(t).q;
                let err = max_abs(&q.iter().zip(w).map(|(a, b)| a - b).collect::<Vec<_>>());
                prop_assert!(err <= 1e-7, "{}: waypoint {} off by {}", method.name(), k, err);
                if k < durations.len() {
                    t += durations[k];
                }
            }
            let (scaled, k) = time_scale(&built, &vec![v_max; dof], &vec![a_max; dof])
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert!(k >= 1.0);
            for traj in [&built, &scaled] {
                let end = traj.duration();
                let first = traj.eval(0.0);
                let last = traj.eval(end);
                let scale = 1.0 + max_abs(&waypoints.concat());
                for (sample, w) in [(&first, &waypoints[0]), (&last, &waypoints[waypoints.len() - 1])] {
                    let err = max_abs(&sample.q.iter().zip(w).map(|(a, b)| a - b).collect::<Vec<_>>());
                    prop_assert!(err <= 1e-9 * scale, "{}: end position off by {}", method.name(), err);
                    prop_assert!(max_abs(&sample.qd) <= 1e-7 * scale, "{}: end velocity {:?}", method.name(), sample.qd);
                    prop_assert!(max_abs(&sample.qdd) <= 1e-6 * scale, "{}: end acceleration {:?}", method.name(), sample.qdd);
                }
                // A steep time scaling (k in the thousands) can last hours: bound the count.
                let dt = (end / 10_000.0).max(0.01);
                let samples = traj.sample(dt).map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert_eq!(samples[0].t, 0.0);
                prop_assert_eq!(samples[samples.len() - 1].t, end);
            }
        }
    }
}
