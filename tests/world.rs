//! The physical world (floor, base column, self-collision) against the independent models of
//! `common` and parry3d: configuration checks, the Puma's checked pairs, the motion bound of
//! self pairs and proven edges under a dense check.

mod common;

use std::f64::consts::PI;

use armviz::collision::{
    Ball, CollisionWorld, Contact, EdgeScratch, EdgeVerdict, FloorDistance, PairDistance, Scratch,
    SelfDistance, WorldOptions, balls, fit_cylinders_to_links, uncovered_links,
};
use armviz::robot::{Axis, Convention, LinkCylinder, Robot};
use armviz::scene::builtin_robot;
use common::world::{
    IndependentWorld, independently_checked_pairs, rim_floor_height, sampled_floor_height,
    solid_distance,
};
use common::{DENSE_STEP, Solid, min_distance, solids};
use parry3d::math::{Pose, Rotation, Vec3};
use parry3d::shape::Cylinder as PCylinder;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const CLEARANCE: f64 = 0.01;
/// The built-in base column: world z from 0 to 0.40 m.
const COLUMN: LinkCylinder = LinkCylinder {
    frame: 0,
    axis: Axis::Z,
    from: -0.62,
    to: -0.22,
    radius: 0.10,
};
const COLUMN_INDEX: usize = 8;

/// The built-in Puma560, whose base column is cylinder 8.
fn puma() -> Robot {
    let robot = builtin_robot();
    assert_eq!(robot.cylinders.len(), COLUMN_INDEX + 1);
    assert_eq!(robot.cylinders[COLUMN_INDEX], COLUMN);
    robot
}

fn physical(robot: Robot, obstacles: &[Ball]) -> CollisionWorld {
    CollisionWorld::new(robot, balls(obstacles), &[], CLEARANCE).with_world(WorldOptions::PHYSICAL)
}

fn random_q(rng: &mut ChaCha8Rng) -> Vec<f64> {
    (0..6).map(|_| rng.random_range(-PI..PI)).collect()
}

fn random_balls(n: usize, rng: &mut ChaCha8Rng) -> Vec<Ball> {
    (0..n)
        .map(|_| Ball {
            center: [
                rng.random_range(-0.9..0.9),
                rng.random_range(-0.9..0.9),
                rng.random_range(0.1..1.4),
            ],
            radius: rng.random_range(0.03..0.1),
        })
        .collect()
}

#[test]
fn the_puma_checks_16_arm_pairs_and_the_column_against_every_arm_cylinder() {
    let robot = puma();
    let world = physical(robot.clone(), &[]);
    let checked: Vec<[usize; 2]> = world.checked_pairs().collect();
    let (column, arm): (Vec<[usize; 2]>, Vec<[usize; 2]>) =
        checked.iter().partition(|p| p[1] == COLUMN_INDEX);
    assert_eq!(
        arm.len(),
        16,
        "arm pairs {arm:?}, allowed {:?}",
        world.allowed_pairs()
    );
    assert_eq!(column.len(), 8, "{column:?}");
    assert_eq!(checked.len(), 24);
    assert_eq!(checked, independently_checked_pairs(&robot, CLEARANCE));
    // The allowed ones are the touching joint housings: 36 pairs, 2 on one frame, 24 checked.
    assert_eq!(world.allowed_pairs().len(), 10);
    // The column stands on the floor: world z from 0 to 0.40 m.
    let column = solids(&robot, &[0.0; 6])[COLUMN_INDEX];
    assert!(column.a.z.abs() < 1e-15 && (column.b.z - 0.40).abs() < 1e-15);
}

#[test]
fn an_explicit_allowed_list_replaces_the_derived_one() {
    let mut robot = puma();
    robot.allowed_pairs = Some(vec![[8, 0], [1, 3]]);
    let world = physical(robot, &[]);
    assert_eq!(world.allowed_pairs(), &[[0, 8], [1, 3]]);
    // 36 pairs, 2 on one frame, 2 allowed.
    assert_eq!(world.checked_pairs().count(), 32);
}

struct Independent {
    balls: f64,
    floor: f64,
    self_distance: f64,
    violations: usize,
}

fn independent_check(
    robot: &Robot,
    obstacles: &[Ball],
    pairs: &[[usize; 2]],
    q: &[f64],
) -> Independent {
    let solids = solids(robot, q);
    let mut violations = 0;
    for s in &solids {
        for ball in obstacles {
            violations += usize::from(common::solid_ball_distance(s, ball) < CLEARANCE);
        }
    }
    let mut floor = f64::INFINITY;
    for (s, c) in solids.iter().zip(&robot.cylinders) {
        if c.frame != 0 {
            let h = sampled_floor_height(s, 0.0);
            violations += usize::from(h < CLEARANCE);
            floor = floor.min(h);
        }
    }
    let mut self_distance = f64::INFINITY;
    for &[a, b] in pairs {
        let d = solid_distance(&solids[a], &solids[b], 1e-7);
        violations += usize::from(d < CLEARANCE);
        self_distance = self_distance.min(d);
    }
    Independent {
        balls: min_distance(robot, obstacles, &[], q),
        floor,
        self_distance,
        violations,
    }
}

#[test]
fn random_configurations_agree_with_the_independent_model() {
    let robot = puma();
    let pairs = independently_checked_pairs(&robot, CLEARANCE);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut scratch = Scratch::default();
    let (mut colliding, mut by_floor, mut by_self) = (0, 0, 0);
    for round in 0..300 {
        let obstacles = random_balls(round % 5, &mut rng);
        let world = physical(robot.clone(), &obstacles);
        let q = random_q(&mut rng);
        let report = world.check(&q);
        let theirs = independent_check(&robot, &obstacles, &pairs, &q);
        let floor = report.floor_distance().expect("the floor is on");
        let self_distance = report.self_distance().expect("self-collision is on");
        assert!(
            (floor - theirs.floor).abs() < 1e-6,
            "q {q:?}: floor {floor} vs {}",
            theirs.floor
        );
        assert!(
            (self_distance - theirs.self_distance).abs() < 1e-6,
            "q {q:?}: self {self_distance} vs {}",
            theirs.self_distance
        );
        if let Some(d) = report.min_distance() {
            assert!((d - theirs.balls).abs() < 1e-12);
        }
        let collides = theirs.balls < CLEARANCE
            || theirs.floor < CLEARANCE
            || theirs.self_distance < CLEARANCE;
        assert_eq!(report.collides(), collides, "q {q:?}");
        assert_eq!(world.is_free(&q, &mut scratch), !collides, "q {q:?}");
        assert_eq!(report.violations.len(), theirs.violations, "q {q:?}");
        colliding += usize::from(collides);
        by_floor += usize::from(theirs.floor < CLEARANCE);
        by_self += usize::from(theirs.self_distance < CLEARANCE);
    }
    // Both outcomes, and both new kinds of contact, are exercised.
    assert!((50..250).contains(&colliding), "{colliding} of 300 collide");
    assert!(
        by_floor > 20 && by_self > 20,
        "floor {by_floor}, self {by_self}"
    );
}

/// parry3d's distance of two of our cylinders (its cylinder is centred on its local y axis).
fn parry_distance(a: &Solid, b: &Solid) -> f64 {
    let shape = |s: &Solid| {
        let axis = s.b - s.a;
        let centre = (s.a + s.b) * 0.5;
        let to = Vec3::new(axis.x as f32, axis.y as f32, axis.z as f32).normalize();
        let pose = Pose::from_parts(
            Vec3::new(centre.x as f32, centre.y as f32, centre.z as f32),
            Rotation::from_rotation_arc(Vec3::Y, to),
        );
        (
            pose,
            PCylinder::new(0.5 * axis.norm() as f32, s.radius as f32),
        )
    };
    let (pa, ca) = shape(a);
    let (pb, cb) = shape(b);
    parry3d::query::distance(&pa, &ca, &pb, &cb)
        .expect("supported pair")
        .distance as f64
}

/// parry3d's GJK runs in f32 and stops at a relative gap of about 1e-3, or earlier when f32
/// rounding stalls it (up to 0.7 % seen, confirmed against the alternating projections).
fn parry_tolerance(d: f64) -> f64 {
    1e-2 * d + 1e-4
}

#[test]
fn random_configurations_agree_with_parry_within_its_f32_tolerance() {
    let robot = puma();
    let world = physical(robot.clone(), &[]);
    let pairs: Vec<[usize; 2]> = world.checked_pairs().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut decided = 0;
    for _ in 0..300 {
        let q = random_q(&mut rng);
        let report = world.check(&q);
        let solids = solids(&robot, &q);
        let parry = pairs
            .iter()
            .map(|&[a, b]| parry_distance(&solids[a], &solids[b]))
            .fold(f64::INFINITY, f64::min);
        let ours = report.self_distance().expect("on");
        assert!(
            (ours - parry).abs() <= parry_tolerance(ours),
            "q {q:?}: ours {ours}, parry {parry}"
        );
        if (parry - CLEARANCE).abs() > parry_tolerance(parry) {
            decided += 1;
            let theirs = parry < CLEARANCE;
            let self_hit = report
                .violations
                .iter()
                .any(|v| matches!(v, Contact::SelfPair(_)));
            assert_eq!(self_hit, theirs, "q {q:?}");
        }
    }
    assert!(decided > 250);
}

#[test]
fn the_balls_only_model_ignores_floor_and_self() {
    let robot = puma();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let pairs = independently_checked_pairs(&robot, CLEARANCE);
    let balls_only = CollisionWorld::new(robot.clone(), Vec::new(), &[], CLEARANCE);
    assert_eq!(balls_only.options(), WorldOptions::BALLS_ONLY);
    let world = physical(robot.clone(), &[]);
    let mut scratch = Scratch::default();
    let mut physical_hits = 0;
    for _ in 0..100 {
        let q = random_q(&mut rng);
        let report = balls_only.check(&q);
        assert_eq!(report.floor_distance(), None);
        assert_eq!(report.self_distance(), None);
        assert!(!report.collides());
        assert!(balls_only.is_free(&q, &mut scratch));
        let theirs = independent_check(&robot, &[], &pairs, &q);
        let hit = theirs.floor < CLEARANCE || theirs.self_distance < CLEARANCE;
        assert_eq!(world.check(&q).collides(), hit);
        physical_hits += usize::from(hit);
    }
    assert!(physical_hits > 10);
    // Each switch on its own.
    let floor_only =
        CollisionWorld::new(robot.clone(), Vec::new(), &[], CLEARANCE).with_world(WorldOptions {
            floor: Some(0.0),
            self_collision: false,
        });
    assert_eq!(floor_only.checked_pairs().count(), 0);
    let q_down = (0..)
        .map(|_| random_q(&mut rng))
        .find(|q| floor_only.check(q).floor_distance().unwrap() < -0.05)
        .expect("a random configuration reaches under the floor");
    let report = floor_only.check(&q_down);
    let lowest = report.floor_lowest.unwrap();
    let theirs = rim_floor_height(&solids(&robot, &q_down)[lowest.cylinder], 0.0);
    assert!((lowest.height - theirs).abs() < 1e-12);
    assert_eq!(report.self_distance(), None);
    let raised = CollisionWorld::new(robot, Vec::new(), &[], CLEARANCE).with_world(WorldOptions {
        floor: Some(-2.0),
        self_collision: false,
    });
    assert!(!raised.check(&q_down).collides());
}

#[test]
fn the_column_stands_on_the_floor_but_balls_still_hit_it() {
    let robot = puma();
    let ball = Ball {
        center: [0.15, 0.0, 0.2],
        radius: 0.06,
    };
    let world = physical(robot, &[ball]);
    let report = world.check(&[0.0; 6]);
    // The column's bottom is at the floor exactly, and it is not reported.
    assert!(
        report
            .floor_lowest
            .is_some_and(|f| f.cylinder != COLUMN_INDEX)
    );
    assert_eq!(
        report.violations,
        vec![Contact::Obstacle(PairDistance {
            cylinder: COLUMN_INDEX,
            obstacle: 0,
            distance: 0.0,
        })]
    );
    assert_eq!(world.motion_radius(COLUMN_INDEX, 0), 0.0);
}

#[test]
fn messages_name_the_contact_in_one_line() {
    let robot = puma();
    let self_pair = Contact::SelfPair(SelfDistance {
        cylinders: [1, 4],
        distance: 0.0,
    });
    assert_eq!(
        self_pair.refusal("start", Some(&robot), CLEARANCE),
        "start collides with itself: cylinder 1 (link 2) and cylinder 4 (link 3): 0.000 m < \
         clearance 0.010 m"
    );
    let below = Contact::Floor(FloorDistance {
        cylinder: 7,
        height: -0.052,
    });
    assert_eq!(
        below.refusal("goal", Some(&robot), CLEARANCE),
        "goal: cylinder 7 (link 6) is 0.052 m below the floor"
    );
    let near = Contact::Floor(FloorDistance {
        cylinder: 7,
        height: 0.004,
    });
    assert_eq!(
        near.describe(Some(&robot), CLEARANCE),
        "cylinder 7 (link 6) is 0.004 m above the floor, < clearance 0.010 m"
    );
    let column = Contact::SelfPair(SelfDistance {
        cylinders: [6, 8],
        distance: 0.003,
    });
    assert_eq!(
        column.describe(Some(&robot), CLEARANCE),
        "cylinder 6 (link 5) and cylinder 8 (base): 0.003 m < clearance 0.010 m"
    );
    let ball = Contact::Obstacle(PairDistance {
        cylinder: 2,
        obstacle: 0,
        distance: 0.004,
    });
    assert_eq!(
        ball.refusal("start", Some(&robot), CLEARANCE),
        "start collides: cylinder 2 (link 2) with obstacle 0: 0.004 m < clearance 0.010 m"
    );
}

#[test]
fn cylinder_margins_report_the_worst_contact_of_every_kind() {
    let robot = puma();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut scratch = Scratch::default();
    let mut margins = vec![0.0; 9];
    let mut kinds = [0; 3];
    for _ in 0..200 {
        let world = physical(robot.clone(), &random_balls(6, &mut rng));
        let q = random_q(&mut rng);
        let report = world.check(&q);
        let worst = world
            .cylinder_margins(&q, &mut scratch, &mut margins)
            .expect("contacts");
        let expected = [
            report.min_distance().unwrap(),
            report.floor_distance().unwrap(),
            report.self_distance().unwrap(),
        ]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
        assert!(
            (worst.distance() - expected).abs() < 1e-12,
            "{worst:?} vs {expected}"
        );
        kinds[match worst {
            Contact::Obstacle(_) => 0,
            Contact::Floor(_) => 1,
            Contact::SelfPair(_) => 2,
        }] += 1;
        // Per-cylinder margins are the obstacle and floor distances less the clearance.
        let solids = solids(&robot, &q);
        for (k, m) in margins.iter().enumerate() {
            let mut least = f64::INFINITY;
            for ball in world.obstacles() {
                let armviz::collision::Obstacle::Ball(ball) = ball;
                least = least.min(common::solid_ball_distance(&solids[k], ball));
            }
            if k != COLUMN_INDEX {
                least = least.min(rim_floor_height(&solids[k], 0.0));
            }
            assert!(
                (m - (least - CLEARANCE)).abs() < 1e-9,
                "cylinder {k}: {m} vs {least}"
            );
        }
    }
    assert!(kinds.iter().all(|&n| n > 10), "{kinds:?}");
}

fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

fn random_edge(rng: &mut ChaCha8Rng, span: f64) -> (Vec<f64>, Vec<f64>) {
    let a = random_q(rng);
    let b = a
        .iter()
        .map(|x| x + rng.random_range(-span..span))
        .collect();
    (a, b)
}

#[test]
fn pair_distances_and_floor_heights_change_no_faster_than_their_bounds() {
    let robot = puma();
    let world = physical(robot.clone(), &[]);
    let pairs: Vec<[usize; 2]> = world.checked_pairs().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let steps = 400;
    let mut tightest = 0.0f64;
    for _ in 0..30 {
        let (a, b) = random_edge(&mut rng, 1.0);
        let rates: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (y - x).abs()).collect();
        let cylinder_rate = |k: usize| -> f64 {
            rates
                .iter()
                .enumerate()
                .map(|(j, r)| r * world.motion_radius(k, j))
                .sum()
        };
        let samples: Vec<Vec<Solid>> = (0..=steps)
            .map(|i| solids(&robot, &lerp(&a, &b, i as f64 / steps as f64)))
            .collect();
        let ds = 1.0 / steps as f64;
        for (index, &[p, r]) in pairs.iter().enumerate() {
            let bound = world.self_pair_rate(index, &rates);
            assert!(bound <= cylinder_rate(p) + cylinder_rate(r) + 1e-12);
            // Each distance is within 5e-8 m (the bracket's half width).
            let d: Vec<f64> = samples
                .iter()
                .map(|s| solid_distance(&s[p], &s[r], 1e-7))
                .collect();
            for w in d.windows(2) {
                let change = (w[1] - w[0]).abs();
                assert!(
                    change <= bound * ds + 1e-7,
                    "pair {p},{r}: {change} > {}",
                    bound * ds
                );
                if bound > 0.0 {
                    tightest = tightest.max(change / (bound * ds));
                }
            }
        }
        for k in 0..COLUMN_INDEX {
            let bound = cylinder_rate(k);
            for w in samples.windows(2) {
                let change =
                    (rim_floor_height(&w[1][k], 0.0) - rim_floor_height(&w[0][k], 0.0)).abs();
                assert!(
                    change <= bound * ds + 1e-12,
                    "cylinder {k}: {change} > {}",
                    bound * ds
                );
            }
        }
    }
    // The bound is not vacuous: some step uses a good part of it.
    assert!(tightest > 0.5, "largest change / bound {tightest}");
}

/// Joint 1 turns the arm about the column's axis and joint 2 the shoulder housing about its
/// own: the housing keeps one distance from the column (their capsules touch, their cylinders
/// are 10 cm apart), no pair with the column depends on joint 1, and the exact report still
/// names the housing and the column where they are the closest pair.
#[test]
fn no_pair_with_the_column_depends_on_the_first_joint_and_the_shoulder_housing_is_still() {
    const SHOULDER_HOUSING: usize = 1;
    let robot = puma();
    let world = physical(robot.clone(), &[]);
    let pairs: Vec<[usize; 2]> = world.checked_pairs().collect();
    let still_pair = [SHOULDER_HOUSING, COLUMN_INDEX];
    let still = pairs
        .iter()
        .position(|&p| p == still_pair)
        .expect("checked");
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let at_zero = solids(&robot, &[0.0; 6]);
    let distance = solid_distance(&at_zero[SHOULDER_HOUSING], &at_zero[COLUMN_INDEX], 1e-9);
    assert!((distance - 0.10).abs() < 1e-6, "{distance}");
    let mut named = 0;
    for _ in 0..400 {
        let q = random_q(&mut rng);
        let posed = solids(&robot, &q);
        let independent: Vec<f64> = pairs
            .iter()
            .map(|&[a, b]| solid_distance(&posed[a], &posed[b], 1e-9))
            .collect();
        assert!((independent[still] - distance).abs() < 1e-7, "at {q:?}");
        let others_farther = independent
            .iter()
            .enumerate()
            .all(|(index, d)| index == still || *d > distance + 1e-6);
        if others_farther {
            let report = world.check(&q);
            assert_eq!(report.self_closest.map(|s| s.cylinders), Some(still_pair));
            assert!((report.self_distance().expect("self on") - distance).abs() < 1e-7);
            named += 1;
        }
        let mut rates: Vec<f64> = (0..6).map(|_| rng.random_range(0.0..2.0)).collect();
        assert_eq!(world.self_pair_rate(still, &rates), 0.0);
        let with_first: Vec<f64> = (0..pairs.len())
            .map(|index| world.self_pair_rate(index, &rates))
            .collect();
        rates[0] = 0.0;
        for (index, &[a, b]) in pairs.iter().enumerate() {
            if b == COLUMN_INDEX {
                let without = world.self_pair_rate(index, &rates);
                assert_eq!(without, with_first[index], "pair {a},{b}");
            }
        }
    }
    assert!(named > 0, "no configuration had the still pair closest");
}

#[test]
fn proven_edges_hold_under_a_dense_check_of_floor_column_and_arm() {
    let robot = puma();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut scratch = EdgeScratch::default();
    let (mut proven, mut found) = (0, 0);
    for round in 0..400 {
        let obstacles = random_balls(round % 3, &mut rng);
        let world = physical(robot.clone(), &obstacles);
        let independent =
            IndependentWorld::new(&robot, &obstacles, &[], WorldOptions::PHYSICAL, CLEARANCE);
        let (a, b) = random_edge(&mut rng, 0.5);
        let report = world.prove_edge(&a, &b, &mut scratch);
        match report.verdict {
            EdgeVerdict::Free => {
                proven += 1;
                let n = a
                    .iter()
                    .zip(&b)
                    .map(|(x, y)| ((y - x).abs() / DENSE_STEP).ceil())
                    .fold(1.0, f64::max) as usize;
                for i in 0..=n {
                    let q = lerp(&a, &b, i as f64 / n as f64);
                    assert!(
                        independent.distance(&q, CLEARANCE) >= CLEARANCE,
                        "edge {a:?} -> {b:?} at {q:?}"
                    );
                }
            }
            EdgeVerdict::Collides { s, contact } => {
                found += 1;
                let at = world.check(&lerp(&a, &b, s));
                assert!(
                    at.violations.contains(&contact),
                    "{contact:?} not in {at:?}"
                );
            }
            EdgeVerdict::Unproven { .. } => {}
        }
    }
    assert!(
        proven > 40 && found > 40,
        "proven {proven}, collisions {found}"
    );
}

#[test]
fn curve_proofs_by_joint_rates_match_edge_proofs_and_per_cylinder_weights_are_looser() {
    let robot = puma();
    let world = physical(robot, &[]);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut scratch = EdgeScratch::default();
    let mut looser = 0;
    let mut compared = 0;
    while compared < 20 {
        let (a, b) = random_edge(&mut rng, 0.3);
        let edge = world.prove_edge(&a, &b, &mut scratch);
        if !edge.is_free() {
            continue;
        }
        compared += 1;
        let rates: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (y - x).abs()).collect();
        let at = |s: f64, q: &mut Vec<f64>| q.extend(lerp(&a, &b, s));
        let by_rates = world.prove_curve_by_joint_rates([0.0, 1.0], at, &rates, &mut scratch);
        assert_eq!(by_rates, edge);
        let weights: Vec<f64> = (0..world.cylinder_count())
            .map(|k| {
                rates
                    .iter()
                    .enumerate()
                    .map(|(j, r)| r * world.motion_radius(k, j))
                    .sum()
            })
            .collect();
        let by_cylinders = world.prove_curve([0.0, 1.0], at, &weights, &mut scratch);
        assert!(by_cylinders.checks >= edge.checks);
        looser += usize::from(by_cylinders.checks > edge.checks);
    }
    assert!(
        looser > 5,
        "the pair bound saved checks on {looser} of 20 edges"
    );
}

#[test]
fn the_builtin_puma_covers_its_links() {
    assert_eq!(uncovered_links(&puma()), vec![]);
}

#[test]
fn a_longer_upper_arm_leaves_a_hole_before_the_elbow_until_fitted() {
    let mut robot = puma();
    robot.links[2].a = 0.6;
    let holes = uncovered_links(&robot);
    assert_eq!(holes.len(), 1, "{holes:?}");
    let hole = holes[0];
    // The upper-arm cylinder (frame 2, x from 0 to 0.435) ends 0.165 m short of the elbow.
    assert_eq!(hole.link, 3);
    assert!((hole.from - 0.435).abs() < 1e-12, "{hole:?}");
    assert!((hole.to - 0.6).abs() < 1e-12 && (hole.length - 0.165).abs() < 1e-12);
    assert_eq!(
        hole.describe(),
        "link 3: 0.165 m of the bone is outside every cylinder (from 0.435 m to 0.600 m)"
    );
    let before = robot.cylinders.clone();
    assert_eq!(fit_cylinders_to_links(&mut robot), vec![]);
    // Only the upper-arm cylinder changed, and only its far end.
    for (i, (was, now)) in before.iter().zip(&robot.cylinders).enumerate() {
        if i == 2 {
            assert_eq!((now.from, now.radius), (was.from, was.radius));
            assert!((now.to - 0.6).abs() < 1e-12, "{now:?}");
        } else {
            assert_eq!(was, now, "cylinder {i}");
        }
    }
    // The independent model agrees: the elbow end of the bone is now inside cylinder 2.
    let elbow = solids(&robot, &[0.0; 6])[2].b;
    let frames = common::reference_fk(&robot, &[0.0; 6]);
    let origin3 = nalgebra::Vector3::new(frames[2][(0, 3)], frames[2][(1, 3)], frames[2][(2, 3)]);
    assert!((elbow - origin3).norm() < 1e-12);
}

#[test]
fn a_bone_off_every_cylinder_axis_stays_flagged() {
    let mut robot = puma();
    // The forearm offset a3 grows from 0.02 m to 0.3 m, sideways out of the elbow housing,
    // and no cylinder of frame 3 runs along its x axis.
    robot.links[3].a = 0.3;
    let holes = fit_cylinders_to_links(&mut robot);
    assert_eq!(holes.iter().map(|h| h.link).collect::<Vec<_>>(), vec![4]);
    // The elbow housing (radius 0.09) covers the offset's first 0.09 m.
    assert!((holes[0].from - 0.09).abs() < 1e-12, "{:?}", holes[0]);
    assert!((holes[0].to - 0.3).abs() < 1e-12, "{:?}", holes[0]);
}

/// Every shipped scene × planner × smoothing method: the path, the shortened path, the
/// smoothing's waypoints and the trajectory (every 1 ms, and finer where a joint moves more
/// than 0.1°) keep the clearance from the balls, the floor, the column and the arm itself
/// under the independent models.
#[test]
fn every_shipped_plan_and_trajectory_is_clear_of_floor_column_and_arm() {
    use armviz::plan::Algorithm;
    use armviz::scene::{BUILTIN_SCENES, builtin_scene};
    use armviz::traj::Method;
    use common::{dense_path, dense_trajectory};
    let mut checked = 0;
    for (name, _) in BUILTIN_SCENES {
        let mut scene = builtin_scene(name).expect("built in");
        assert_eq!(scene.world, WorldOptions::PHYSICAL, "{name}");
        let ignored = scene.ignored_obstacles();
        let clearance = scene.clearance;
        for algorithm in Algorithm::ALL {
            for method in Method::ALL {
                scene.planner.algorithm = algorithm;
                scene.trajectory.method = method;
                let what = format!("{name} {algorithm} {}", method.name());
                let planned = scene
                    .plan()
                    .unwrap_or_else(|e| panic!("{what}: {}", e.failure.describe(&scene)));
                let independent = IndependentWorld::new(
                    &scene.robot,
                    &scene.obstacles,
                    &ignored,
                    scene.world,
                    clearance,
                );
                let slack = 1e-9;
                let distance = |q: &[f64]| independent.distance(q, clearance - slack);
                for line in [
                    &planned.path,
                    &planned.shortened,
                    &planned.smoothed.waypoints,
                ] {
                    let d = dense_path(&distance, line);
                    assert!(d >= clearance - slack, "{what}: a path comes {d} m close");
                }
                let (d, t, n) = dense_trajectory(&distance, &planned.smoothed.trajectory, 1e-3);
                assert!(
                    d >= clearance - slack,
                    "{what}: the trajectory comes {d} m close at {t} s"
                );
                checked += n;
            }
        }
    }
    assert!(checked > 100_000, "{checked} configurations checked");
}

/// The base column's nearest ball is found once per obstacle set: a ball within the clearance
/// of it blocks every configuration and edge, and the same world with the ball moved away
/// frees them.
#[test]
fn a_ball_at_the_column_blocks_everything_until_it_moves() {
    let q0 = [0.0; 6];
    let q1 = [0.3, -0.2, 0.1, 0.2, 0.3, 0.1];
    // 5 mm from the column's mantle at mid-height, inside the 10 mm clearance.
    let touching = Ball {
        center: [0.0, 0.11, 0.2],
        radius: 0.005,
    };
    let world = physical(puma(), &[touching]);
    let mut scratch = Scratch::default();
    let mut edge = EdgeScratch::default();
    for q in [q0, q1] {
        assert!(!world.is_free(&q, &mut scratch));
        let mut margins = vec![0.0; 9];
        let worst = world.cylinder_margins(&q, &mut scratch, &mut margins);
        assert!((margins[COLUMN_INDEX] - (0.005 - CLEARANCE)).abs() < 1e-12);
        assert!(matches!(worst, Some(Contact::Obstacle(p)) if p.cylinder == COLUMN_INDEX));
    }
    match world.prove_edge(&q0, &q1, &mut edge).verdict {
        EdgeVerdict::Collides { s, contact } => {
            assert_eq!(s, 0.0);
            assert_eq!(contact.cylinder(), COLUMN_INDEX);
        }
        verdict => panic!("{verdict:?}"),
    }
    let moved = Ball {
        center: [0.0, 0.13, 0.2],
        ..touching
    };
    let freed = world.with_obstacles(balls(&[moved]), &[]);
    assert!(freed.is_free(&q0, &mut scratch) && freed.is_free(&q1, &mut scratch));
    assert!(freed.prove_edge(&q0, &q1, &mut edge).is_free());
    // And the touching ball left out of the checks (a touched target) frees them too.
    let ignored = world.with_obstacles(balls(&[touching]), &[0]);
    assert!(ignored.prove_edge(&q0, &q1, &mut edge).is_free());
}

/// A joint housing on its frame's z (modified DH) turns about its own axis with that frame's
/// joint: the solid does not move, so that joint gets no motion radius, and indeed no distance
/// of it changes when only that joint moves. The upper arm (on frame 2's x) does move.
#[test]
fn housings_do_not_move_with_the_joint_that_turns_them_about_their_axis() {
    let robot = puma();
    let world = physical(robot.clone(), &[]);
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let obstacles = random_balls(8, &mut rng);
    let housings: Vec<usize> = (0..COLUMN_INDEX)
        .filter(|&k| robot.cylinders[k].axis == Axis::Z)
        .collect();
    assert_eq!(housings, [0, 1, 3, 5, 6, 7]);
    for &k in &housings {
        let turning = robot.cylinders[k].frame - 1;
        assert_eq!(world.motion_radius(k, turning), 0.0, "cylinder {k}");
        assert!(turning == 0 || world.motion_radius(k, turning - 1) > 0.0);
        for _ in 0..50 {
            let q = random_q(&mut rng);
            let mut turned = q.clone();
            turned[turning] += rng.random_range(-PI..PI);
            let (before, after) = (solids(&robot, &q)[k], solids(&robot, &turned)[k]);
            for ball in &obstacles {
                let change = common::solid_ball_distance(&before, ball)
                    - common::solid_ball_distance(&after, ball);
                assert!(change.abs() < 1e-9, "cylinder {k}: {change}");
            }
        }
    }
    assert!(world.motion_radius(2, 1) > 0.0);

    // The housing on the first joint's axis moves with no joint at all: its nearest ball is
    // found once per obstacle set, and its margin is the true one at every configuration.
    assert!((0..6).all(|j| world.motion_radius(0, j) == 0.0));
    let near_shoulder = Ball {
        center: [0.0, 0.16, 0.62],
        radius: 0.005,
    };
    let mut scratch = Scratch::default();
    let mut margins = vec![0.0; 9];
    for ball in [
        near_shoulder,
        Ball {
            center: [0.1, 0.2, 0.6],
            ..near_shoulder
        },
    ] {
        let world = world.with_obstacles(balls(&[ball]), &[]);
        for _ in 0..50 {
            let q = random_q(&mut rng);
            world.cylinder_margins(&q, &mut scratch, &mut margins);
            let want = common::solid_ball_distance(&solids(&robot, &q)[0], &ball) - CLEARANCE;
            assert!(
                (margins[0] - want).abs() < 1e-12,
                "{} vs {want}",
                margins[0]
            );
        }
    }
}

/// The first violation, measured only where the pruned check finds one, is the exact
/// report's, contact and distance alike.
#[test]
fn the_first_violation_is_the_exact_reports() {
    let robot = puma();
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (mut free, mut colliding) = (0, 0);
    for round in 0..40 {
        let world = physical(robot.clone(), &random_balls(round % 6, &mut rng));
        for _ in 0..50 {
            let q = random_q(&mut rng);
            let exact = world.check(&q).violations.first().copied();
            assert_eq!(world.first_violation(&q), exact, "{q:?}");
            match exact {
                None => free += 1,
                Some(_) => colliding += 1,
            }
        }
    }
    assert!(
        free > 300 && colliding > 300,
        "{free} free, {colliding} colliding"
    );
}

/// Every joint the motion bounds leave out really leaves the solids where they are, in both
/// DH conventions (the Puma's table read as standard DH too): a cylinder whose motion radius
/// for a joint that moves its frame is 0 keeps its axis segment when that joint alone turns,
/// and a pair whose rate ignores a joint keeps its distance, by the independent models.
#[test]
fn joints_the_bounds_leave_out_move_nothing_they_bound() {
    let mut rng = ChaCha8Rng::seed_from_u64(44);
    let mut left_out = [0usize; 2];
    for convention in [Convention::Modified, Convention::Standard] {
        let mut robot = puma();
        robot.convention = convention;
        let world = physical(robot.clone(), &[]);
        let pairs: Vec<[usize; 2]> = world.checked_pairs().collect();
        for _ in 0..100 {
            let q = random_q(&mut rng);
            let before = solids(&robot, &q);
            for joint in 0..6 {
                let mut turned = q.clone();
                turned[joint] += rng.random_range(-PI..PI);
                let after = solids(&robot, &turned);
                for (k, cylinder) in robot.cylinders.iter().enumerate() {
                    if joint < cylinder.frame && world.motion_radius(k, joint) == 0.0 {
                        let (s, t) = (&before[k], &after[k]);
                        let moved = (s.a - t.a).norm().max((s.b - t.b).norm());
                        assert!(moved < 1e-12, "{convention:?}: joint {joint}, cylinder {k}");
                        left_out[0] += 1;
                    }
                }
                let mut unit = vec![0.0; 6];
                unit[joint] = 1.0;
                for (index, &[a, b]) in pairs.iter().enumerate() {
                    if world.self_pair_rate(index, &unit) == 0.0 {
                        let d0 = solid_distance(&before[a], &before[b], 1e-9);
                        let d1 = solid_distance(&after[a], &after[b], 1e-9);
                        assert!(
                            (d0 - d1).abs() < 1e-7,
                            "{convention:?}: joint {joint}, pair {a},{b}: {d0} vs {d1}"
                        );
                        left_out[1] += 1;
                    }
                }
            }
        }
    }
    assert!(left_out[0] > 300 && left_out[1] > 3000, "{left_out:?}");
}
