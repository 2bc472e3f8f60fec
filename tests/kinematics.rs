//! Forward kinematics, Jacobian and inverse kinematics of the built-in Puma560 and of edited
//! chains.

mod common;

use armviz::robot::ik::{NumericIkOptions, pose_error, puma_closed_form_applies, solve_numeric};
use armviz::robot::{Convention, Pose, Robot, solve_ik};
use armviz::scene::builtin_robot;
use common::reference_fk;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_q(rng: &mut ChaCha8Rng, robot: &Robot) -> Vec<f64> {
    robot
        .links
        .iter()
        .map(|l| rng.random_range(l.limits[0]..l.limits[1]))
        .collect()
}

#[test]
fn frame_origins_at_zero_match_the_seed_table() {
    let robot = builtin_robot();
    let frames = robot.fk(&[0.0; 6]);
    let expected = [
        [0.0, 0.0, 0.62],
        [0.0, 0.14909, 0.62],
        [0.4318, 0.14909, 0.62],
        [0.45212, 0.14909, 0.18693],
        [0.45212, 0.14909, 0.18693],
        [0.45212, 0.14909, 0.18693],
    ];
    for (i, (frame, want)) in frames.iter().zip(expected).enumerate() {
        let got = frame.translation.vector;
        assert!(
            (got - Vector3::from(want)).norm() < 1e-12,
            "frame {} origin {got:?} != {want:?}",
            i + 1
        );
    }
}

#[test]
fn fk_matches_an_independent_formulation_in_both_conventions() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for convention in [Convention::Modified, Convention::Standard] {
        let mut robot = builtin_robot();
        robot.convention = convention;
        for l in &mut robot.links {
            l.offset = rng.random_range(-0.5..0.5);
        }
        robot.base = armviz::robot::pose_from_rpy([0.1, -0.2, 0.3], [0.2, -0.1, 0.7]);
        let twists = robot.twist_sin_cos();
        let mut with_twists = vec![Pose::identity(); robot.dof()];
        for _ in 0..300 {
            let q = random_q(&mut rng, &robot);
            let frames = robot.fk(&q);
            for (got, want) in frames.iter().zip(reference_fk(&robot, &q)) {
                assert!((got.to_homogeneous() - want).norm() < 1e-12);
            }
            // The collision checks' FK, with the twists' sines computed once, is the same.
            robot.fk_into_with_twists(&twists, &q, &mut with_twists);
            assert_eq!(with_twists, frames);
            // One link at a time (the joint sines one by one, not in lanes) is the same too.
            assert_eq!(robot.tool_pose(&q), frames[robot.dof() - 1]);
        }
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for convention in [Convention::Modified, Convention::Standard] {
        let mut robot = builtin_robot();
        robot.convention = convention;
        for _ in 0..100 {
            let q = random_q(&mut rng, &robot);
            let jac = robot.jacobian(&q);
            let tool = robot.tool_pose(&q);
            let h = 1e-6;
            for j in 0..6 {
                let mut qp = q.clone();
                qp[j] += h;
                let moved = robot.tool_pose(&qp);
                let dp = (moved.translation.vector - tool.translation.vector) / h;
                let dw = UnitQuaternion::from_rotation_matrix(
                    &(moved.rotation * tool.rotation.inverse()),
                )
                .scaled_axis()
                    / h;
                for r in 0..3 {
                    assert!(
                        (jac[(r, j)] - dp[r]).abs() < 1e-5,
                        "linear row {r} joint {j}"
                    );
                    assert!(
                        (jac[(r + 3, j)] - dw[r]).abs() < 1e-5,
                        "angular row {r} joint {j}"
                    );
                }
            }
        }
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

#[test]
fn closed_form_ik_finds_every_branch_and_the_true_configuration() {
    let robot = builtin_robot();
    assert!(puma_closed_form_applies(&robot));
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut total = 0;
    for _ in 0..1000 {
        let q = random_q(&mut rng, &robot);
        let target: Pose = robot.tool_pose(&q);
        let solutions = solve_ik(&robot, &target, &[0.0; 6]);
        assert!(
            !solutions.is_empty() && solutions.len() <= 8,
            "{} solutions",
            solutions.len()
        );
        for s in &solutions {
            let (p, r) = pose_error(&robot, s, &target);
            assert!(
                p.norm() <= 1e-9 && r.norm() <= 1e-9,
                "residual {} {}",
                p.norm(),
                r.norm()
            );
            assert!(robot.within_limits(s));
        }
        let found = solutions
            .iter()
            .any(|s| s.iter().zip(&q).all(|(a, b)| angle_diff(*a, *b) < 1e-6));
        assert!(found, "true configuration {q:?} missing from {solutions:?}");
        total += solutions.len();
    }
    // Generic poses of the Puma have 8 branches; a few lose some to the limits.
    assert!(total > 7000, "only {total} solutions over 1000 poses");
}

#[test]
fn solutions_come_nearest_the_reference_first() {
    let robot = builtin_robot();
    let q = [0.3, -0.4, 0.5, 0.2, 0.6, -0.3];
    let target = robot.tool_pose(&q);
    let solutions = solve_ik(&robot, &target, &q);
    let d = |s: &[f64]| s.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
    assert!(d(&solutions[0]) < 1e-12);
    assert!(solutions.windows(2).all(|w| d(&w[0]) <= d(&w[1])));
}

#[test]
fn editing_the_arm_switches_the_closed_form_off_and_the_numeric_solver_works() {
    let mut robot = builtin_robot();
    robot.links[2].alpha = 0.3; // joints 2 and 3 no longer parallel
    robot.links[4].a = 0.05; // the wrist axes no longer meet
    assert!(!puma_closed_form_applies(&robot));
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let q = random_q(&mut rng, &robot);
        let target = robot.tool_pose(&q);
        let solutions = solve_numeric(&robot, &target, &[0.0; 6], &NumericIkOptions::default());
        assert!(!solutions.is_empty(), "no numeric solution for {q:?}");
        for s in &solutions {
            let (p, r) = pose_error(&robot, s, &target);
            assert!(p.norm() <= 1e-9 && r.norm() <= 1e-9);
        }
    }
}

#[test]
fn a_pose_out_of_reach_has_no_solution() {
    let robot = builtin_robot();
    let far = Pose::from_parts(
        nalgebra::Translation3::new(3.0, 0.0, 0.5),
        Rotation3::identity(),
    );
    assert!(solve_ik(&robot, &far, &[0.0; 6]).is_empty());
}
