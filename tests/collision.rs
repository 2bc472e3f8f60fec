//! Exact cylinder–ball distances against parry3d, the seed's failure case, and configuration
//! reports.

use armviz::collision::distance::{cylinder_ball_closest, cylinder_ball_distance};
use armviz::collision::{Ball, CollisionWorld, PosedCylinder, balls};
use armviz::scene::builtin_robot;
use nalgebra::{Point3, Vector3};
use parry3d::math::{Pose, Vec3};
use parry3d::shape::{Ball as PBall, Cylinder as PCylinder};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A cylinder on the y axis, centred at the origin, as parry models it.
fn centred(half_height: f64, radius: f64) -> PosedCylinder {
    PosedCylinder {
        base: Point3::new(0.0, -half_height, 0.0),
        axis: Vector3::y(),
        length: 2.0 * half_height,
        radius,
    }
}

fn parry_distance(h: f64, r: f64, center: [f64; 3], ball_r: f64) -> f64 {
    let cyl = PCylinder::new(h as f32, r as f32);
    let ball = PBall::new(ball_r as f32);
    let at = Pose::from_translation(Vec3::new(
        center[0] as f32,
        center[1] as f32,
        center[2] as f32,
    ));
    parry3d::query::distance(&Pose::identity(), &cyl, &at, &ball)
        .expect("supported pair")
        .distance as f64
}

fn check_against_parry(h: f64, r: f64, center: [f64; 3], ball_r: f64) {
    let ours = cylinder_ball_distance(
        &centred(h, r),
        &Ball {
            center,
            radius: ball_r,
        },
    );
    let theirs = parry_distance(h, r, center, ball_r);
    // parry3d computes in f32 (GJK); agreement to ~1e-5 m is what f32 allows at this scale.
    assert!(
        (ours - theirs).abs() < 2e-5,
        "h {h} r {r} centre {center:?} ball {ball_r}: ours {ours}, parry {theirs}"
    );
}

#[test]
fn random_cases_agree_with_parry() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..3000 {
        let h = rng.random_range(0.02..0.4);
        let r = rng.random_range(0.02..0.2);
        let c = [
            rng.random_range(-0.8..0.8),
            rng.random_range(-0.8..0.8),
            rng.random_range(-0.8..0.8),
        ];
        check_against_parry(h, r, c, rng.random_range(0.01..0.2));
    }
}

#[test]
fn special_cases_agree_with_parry() {
    let (h, r) = (0.2, 0.1);
    // On the axis just past a cap: the seed's formula reports this far away.
    check_against_parry(h, r, [0.0, 0.25, 0.0], 0.03);
    check_against_parry(h, r, [0.0, -0.3, 0.0], 0.05);
    // Past the cap but within the radius, off the axis.
    check_against_parry(h, r, [0.06, 0.26, 0.02], 0.03);
    // Touching the rim diagonally.
    let d = 0.05 / 2f64.sqrt();
    check_against_parry(h, r, [r + d, h + d, 0.0], 0.05);
    // Beside the mantle, and inside.
    check_against_parry(h, r, [0.3, 0.0, 0.0], 0.1);
    check_against_parry(h, r, [0.01, 0.05, 0.0], 0.02);
}

#[test]
fn a_ball_on_the_axis_past_the_cap_is_measured_to_the_cap_face() {
    let cylinder = centred(0.2, 0.1);
    let ball = Ball {
        center: [0.0, 0.25, 0.0],
        radius: 0.03,
    };
    // Cap face at y = 0.2, ball surface at y = 0.22: 0.02 m, not the ~0.09 m to the rim.
    assert!((cylinder_ball_distance(&cylinder, &ball) - 0.02).abs() < 1e-15);
    let (d, on_cylinder, on_ball) = cylinder_ball_closest(&cylinder, &ball);
    assert!((d - 0.02).abs() < 1e-15);
    assert!((on_cylinder - Point3::new(0.0, 0.2, 0.0)).norm() < 1e-15);
    assert!((on_ball - Point3::new(0.0, 0.22, 0.0)).norm() < 1e-15);
}

#[test]
fn overlap_is_zero_distance() {
    let cylinder = centred(0.2, 0.1);
    for center in [[0.0, 0.0, 0.0], [0.12, 0.1, 0.0], [0.0, 0.21, 0.0]] {
        let ball = Ball {
            center,
            radius: 0.05,
        };
        assert_eq!(cylinder_ball_distance(&cylinder, &ball), 0.0);
    }
}

#[test]
fn configuration_report_names_the_closest_pair_and_every_colliding_one() {
    let robot = builtin_robot();
    // At q = 0 the upper arm (cylinder 2, along x of frame 2) runs at y = 0.14909, z = 0.62.
    let obstacles = balls(&[
        Ball {
            center: [0.2, 0.14909, 0.62 + 0.1 + 0.05 + 0.004],
            radius: 0.05,
        },
        Ball {
            center: [2.0, 2.0, 2.0],
            radius: 0.1,
        },
    ]);
    let world = CollisionWorld::new(robot.clone(), obstacles.clone(), &[], 0.01);
    let report = world.check(&[0.0; 6]);
    let closest = report.closest.expect("there are obstacles");
    assert_eq!((closest.cylinder, closest.obstacle), (2, 0));
    assert!((closest.distance - 0.004).abs() < 1e-12);
    assert!(report.collides());
    assert_eq!(report.colliding.len(), 1);
    // Leaving obstacle 0 out removes the contact.
    let without = CollisionWorld::new(robot, obstacles, &[0], 0.01);
    let report = without.check(&[0.0; 6]);
    assert!(!report.collides());
    assert_eq!(report.closest.map(|c| c.obstacle), Some(1));
}
