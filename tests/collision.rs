//! Exact cylinder–ball and cylinder–cylinder distances against parry3d and the independent
//! models of `common`, the seed's failure case, and configuration reports.

mod common;

use armviz::collision::distance::{
    CYLINDER_DISTANCE_TOLERANCE, capsule_lower_bound, cylinder_ball_closest,
    cylinder_ball_distance, cylinder_cylinder_bounds, cylinder_cylinder_closest,
    cylinder_cylinder_distance, cylinder_floor_height, cylinders_at_least,
    inscribed_capsule_distance,
};
use armviz::collision::{Ball, CollisionWorld, PosedCylinder, balls};
use armviz::scene::builtin_robot;
use common::Solid;
use common::world::{sampled_floor_height, solid_distance};
use nalgebra::{Point3, Vector3};
use parry3d::math::{Pose, Rotation, Vec3};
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

/// A cylinder from its end centres.
fn between(a: [f64; 3], b: [f64; 3], radius: f64) -> PosedCylinder {
    let base = Point3::from(a);
    let span = Point3::from(b) - base;
    PosedCylinder {
        base,
        axis: span.normalize(),
        length: span.norm(),
        radius,
    }
}

fn solid(c: &PosedCylinder) -> Solid {
    Solid {
        a: c.base.coords,
        b: c.base.coords + c.axis * c.length,
        radius: c.radius,
    }
}

fn inside(c: &PosedCylinder, p: &Point3<f64>) -> bool {
    let h = (p - c.base).dot(&c.axis);
    let radial = ((p - c.base) - c.axis * h).norm();
    h >= -1e-12 && h <= c.length + 1e-12 && radial <= c.radius + 1e-12
}

/// The distance, its closest points (on both solids, as far apart as the distance) and the
/// decision helpers all agree with `expected`.
fn check_pair(a: &PosedCylinder, b: &PosedCylinder, expected: f64, tolerance: f64) {
    let d = cylinder_cylinder_distance(a, b);
    assert!(
        (d - expected).abs() <= tolerance,
        "{a:?} {b:?}: {d} vs {expected}"
    );
    let (d2, on_a, on_b) = cylinder_cylinder_closest(a, b);
    assert_eq!(d, d2);
    assert!(inside(a, &on_a) && inside(b, &on_b), "{on_a} {on_b}");
    if d > 0.0 {
        let (lo, hi) = cylinder_cylinder_bounds(a, b, f64::INFINITY, f64::NEG_INFINITY);
        assert!(
            ((on_a - on_b).norm() - d).abs() <= 2.0 * CYLINDER_DISTANCE_TOLERANCE,
            "DBG {a:?} {b:?} d {d} w {} lo {lo} hi {hi} exp {expected}",
            (on_a - on_b).norm()
        );
    }
    // Mantle to mantle the capsules' distance is the cylinders': equal up to the bracket.
    assert!(capsule_lower_bound(a, b) <= d + CYLINDER_DISTANCE_TOLERANCE + 1e-15);
    // The capsules inside the cylinders are never nearer than the cylinders.
    let inscribed = inscribed_capsule_distance(a, b);
    assert!(
        d <= inscribed.max(0.0) + 1e-15,
        "{a:?} {b:?}: {d} above the inscribed capsules' {inscribed}"
    );
    let (lower, upper) = cylinder_cylinder_bounds(a, b, f64::INFINITY, f64::NEG_INFINITY);
    assert!(
        lower <= upper + 1e-15 && upper - lower <= CYLINDER_DISTANCE_TOLERANCE,
        "{a:?} {b:?}: [{lower}, {upper}]"
    );
    assert!(cylinders_at_least(a, b, d) && !cylinders_at_least(a, b, d + 1e-9));
}

#[test]
fn cylinder_pairs_with_known_distances() {
    let unit = between([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.1);
    // Parallel, side by side: mantle to mantle.
    check_pair(
        &unit,
        &between([0.35, 0.0, 0.2], [0.35, 0.0, 0.8], 0.05),
        0.2,
        1e-12,
    );
    // On one axis, end to end: face to face.
    check_pair(
        &unit,
        &between([0.0, 0.0, 1.3], [0.0, 0.0, 2.0], 0.2),
        0.3,
        1e-12,
    );
    // Crossed, one above the other's face: face to mantle.
    check_pair(
        &unit,
        &between([-0.5, 0.0, 1.3], [0.5, 0.0, 1.3], 0.1),
        0.2,
        1e-12,
    );
    // Crossed beside each other: mantle to mantle at right angles.
    check_pair(
        &unit,
        &between([0.3, -0.5, 0.5], [0.3, 0.5, 0.5], 0.05),
        0.15,
        1e-12,
    );
    // Offset end to end: rim to rim.
    let rim = (0.3f64 * 0.3 + 0.2 * 0.2).sqrt();
    check_pair(
        &unit,
        &between([0.5, 0.0, 1.2], [0.5, 0.0, 2.0], 0.1),
        rim,
        1e-9,
    );
    // Tilted above the face: its rim to the face.
    let tilt = std::f64::consts::FRAC_PI_4;
    let (s, c) = tilt.sin_cos();
    let low = [0.0, 0.0, 1.2];
    let tilted = between(low, [low[0] + s * 0.5, 0.0, low[2] + c * 0.5], 0.1);
    // Its lowest rim point is 0.1 * sin(45°) below its base centre.
    check_pair(&unit, &tilted, 0.2 - 0.1 * s, 1e-9);
    // Overlapping and nested.
    check_pair(
        &unit,
        &between([0.05, 0.0, 0.5], [0.5, 0.0, 0.5], 0.05),
        0.0,
        0.0,
    );
    check_pair(
        &unit,
        &between([0.0, 0.0, 0.4], [0.0, 0.0, 0.6], 0.02),
        0.0,
        0.0,
    );
}

/// The capsules inside two cylinders: side by side they are as near as the cylinders;
/// rim to rim, and for a cylinder shorter than its diameter, farther; overlapping where the
/// cylinders overlap deeply.
#[test]
fn inscribed_capsules_bound_the_distance_from_above() {
    let unit = between([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.1);
    let side = between([0.35, 0.0, 0.2], [0.35, 0.0, 0.8], 0.05);
    assert!((inscribed_capsule_distance(&unit, &side) - 0.2).abs() < 1e-15);
    // Rim to rim the inner caps end 0.1 and 0.05 short of the rims, on the axes.
    let rim = between([0.5, 0.0, 1.2], [0.5, 0.0, 2.0], 0.1);
    let caps = (0.5f64 * 0.5 + 0.4 * 0.4).sqrt() - 0.2;
    assert!((inscribed_capsule_distance(&unit, &rim) - caps).abs() < 1e-15);
    assert!(caps > cylinder_cylinder_distance(&unit, &rim) + 0.05);
    // A disc 0.1 thick keeps a capsule of radius 0.045 about its centre, 0.3 above the unit
    // cylinder's face and 0.55 to its side.
    let disc = between([0.55, 0.0, 1.3], [0.55, 0.0, 1.4], 0.5);
    let expected = (0.55f64 * 0.55 + 0.445 * 0.445).sqrt() - 0.145;
    assert!((inscribed_capsule_distance(&unit, &disc) - expected).abs() < 1e-12);
    assert!((cylinder_cylinder_distance(&unit, &disc) - 0.3).abs() < 1e-9);
    let nested = between([0.0, 0.0, 0.4], [0.0, 0.0, 0.6], 0.02);
    assert!(inscribed_capsule_distance(&unit, &nested) < 0.0);
}

fn parry_cylinder_distance(a: &PosedCylinder, b: &PosedCylinder) -> f64 {
    let shape = |c: &PosedCylinder| {
        let centre = c.base + c.axis * (0.5 * c.length);
        let axis = Vec3::new(c.axis.x as f32, c.axis.y as f32, c.axis.z as f32);
        let pose = Pose::from_parts(
            Vec3::new(centre.x as f32, centre.y as f32, centre.z as f32),
            Rotation::from_rotation_arc(Vec3::Y, axis.normalize()),
        );
        (pose, PCylinder::new(0.5 * c.length as f32, c.radius as f32))
    };
    let (pa, ca) = shape(a);
    let (pb, cb) = shape(b);
    parry3d::query::distance(&pa, &ca, &pb, &cb)
        .expect("supported pair")
        .distance as f64
}

#[test]
fn random_cylinder_pairs_agree_with_alternating_projections_and_parry() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let point = |rng: &mut ChaCha8Rng| {
        [
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
        ]
    };
    let (mut overlapping, mut parry_off) = (0, 0);
    for _ in 0..2000 {
        let a = between(
            point(&mut rng),
            point(&mut rng),
            rng.random_range(0.01..0.2),
        );
        let b = between(
            point(&mut rng),
            point(&mut rng),
            rng.random_range(0.01..0.2),
        );
        let theirs = solid_distance(&solid(&a), &solid(&b), 1e-9);
        check_pair(&a, &b, theirs, 1e-8);
        // parry3d's f32 GJK reports the distance of two points it found: never much less than
        // the true one, and mostly within its relative tolerance of about 1e-3; it stalls
        // early on 1.7 % of these pairs (once 20 % long).
        let parry = parry_cylinder_distance(&a, &b);
        assert!(parry >= theirs - 1e-5, "{theirs} vs parry {parry}");
        parry_off += usize::from(parry - theirs > 1e-2 * theirs + 1e-4);
        overlapping += usize::from(cylinder_cylinder_distance(&a, &b) == 0.0);
    }
    assert!(parry_off <= 60, "parry3d off on {parry_off} of 2000");
    assert!(
        (100..1900).contains(&overlapping),
        "{overlapping} of 2000 overlap"
    );
}

/// Pairs moved to a known distance: B slides along the closest direction, which shortens the
/// distance by exactly the slide.
#[test]
fn near_contact_pairs_keep_a_narrow_bracket() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let point = |rng: &mut ChaCha8Rng| {
        [
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
        ]
    };
    let mut widest = 0.0f64;
    for _ in 0..3000 {
        let a = between(
            point(&mut rng),
            point(&mut rng),
            rng.random_range(0.01..0.2),
        );
        let b = between(
            point(&mut rng),
            point(&mut rng),
            rng.random_range(0.01..0.2),
        );
        let (d, on_a, on_b) = cylinder_cylinder_closest(&a, &b);
        if d < 1e-2 {
            continue;
        }
        let normal = (on_b - on_a) / d;
        for target in [1e-3, 1e-4, 1e-5, 1e-6, 1e-8] {
            let mut moved = b;
            moved.base -= normal * (d - target);
            let (lower, upper) = cylinder_cylinder_bounds(&a, &moved, f64::INFINITY, -1.0);
            // The slide direction is the witnesses' to about 1e-8 rad.
            assert!(
                lower <= target + 1e-8 && upper >= target - 1e-8,
                "{lower} {upper} {target}"
            );
            widest = widest.max(upper - lower);
        }
    }
    assert!(widest < 1e-7, "widest bracket {widest}");
}

#[test]
fn floor_height_is_the_lowest_rim_point() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for _ in 0..500 {
        let mut end = || {
            [
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
            ]
        };
        let (a, b) = (end(), end());
        let c = between(a, b, rng.random_range(0.01..0.2));
        let floor_z = rng.random_range(-0.3..0.3);
        let ours = cylinder_floor_height(&c, floor_z);
        // Sampling 4096 points per rim overestimates the minimum by at most 8e-8 m.
        let sampled = sampled_floor_height(&solid(&c), floor_z);
        assert!(
            sampled >= ours - 1e-12 && sampled - ours < 1e-7,
            "{ours} vs {sampled}"
        );
    }
    // Upright: the base face; lying: the mantle's lowest line.
    assert_eq!(
        cylinder_floor_height(&between([0.0, 0.0, 0.0], [0.0, 0.0, 0.4], 0.1), 0.0),
        0.0
    );
    let lying = between([0.0, 0.0, 0.5], [1.0, 0.0, 0.5], 0.1);
    assert!((cylinder_floor_height(&lying, 0.0) - 0.4).abs() < 1e-15);
    assert!((cylinder_floor_height(&lying, 0.45) + 0.05).abs() < 1e-15);
}
