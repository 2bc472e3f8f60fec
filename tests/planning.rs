//! Planners on the shipped scenes, checked by an independent dense sweep; proven edges; the
//! event log; the goal-steered RRT's parameters; failures.

use armviz::collision::{
    Ball, CollisionWorld, ConfigMargins, EdgeScratch, EdgeVerdict, WorldOptions, balls,
};
use armviz::plan::{
    Algorithm, Failure, NearestIndex, Outcome, PlannerConfig, Prover, Sampler, distance,
    path_length, search, shorten,
};
use armviz::robot::Robot;
use armviz::scene::{BUILTIN_SCENES, PlanError, PlanFailure, builtin_robot, builtin_scene};
use parry3d::math::{Pose as PPose, Rot3, Vec3};
use parry3d::shape::{Ball as PBall, Cylinder as PCylinder};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Smallest cylinder–ball distance at `q`, by parry3d (GJK, f32): independent of the planner.
fn parry_min_distance(robot: &Robot, obstacles: &[Ball], ignored: &[usize], q: &[f64]) -> f64 {
    let frames = robot.fk(q);
    let mut best = f64::INFINITY;
    for c in &robot.cylinders {
        let frame = robot.frame_pose(&frames, c.frame).to_homogeneous();
        let axis = nalgebra::Vector3::from_fn(|r, _| frame[(r, c.axis.index())]);
        let origin = nalgebra::Vector3::new(frame[(0, 3)], frame[(1, 3)], frame[(2, 3)]);
        let centre = origin + axis * (0.5 * (c.from + c.to));
        // parry's cylinder runs along y: rotate y onto the cylinder's axis.
        let y = Vec3::Y;
        let a = Vec3::new(axis.x as f32, axis.y as f32, axis.z as f32);
        let rotation = Rot3::from_rotation_arc(y, a);
        let pose = PPose::from_parts(
            Vec3::new(centre.x as f32, centre.y as f32, centre.z as f32),
            rotation,
        );
        let shape = PCylinder::new((0.5 * (c.to - c.from)) as f32, c.radius as f32);
        for (j, b) in obstacles.iter().enumerate() {
            if ignored.contains(&j) {
                continue;
            }
            let at = PPose::from_translation(Vec3::new(
                b.center[0] as f32,
                b.center[1] as f32,
                b.center[2] as f32,
            ));
            let d = parry3d::query::distance(&pose, &shape, &at, &PBall::new(b.radius as f32))
                .expect("supported")
                .distance as f64;
            best = best.min(d);
        }
    }
    best
}

/// Sweeps every edge at ≤ 0.1° per joint and returns the smallest distance seen.
fn dense_min_distance(
    robot: &Robot,
    obstacles: &[Ball],
    ignored: &[usize],
    path: &[Vec<f64>],
) -> f64 {
    let step = 0.1_f64.to_radians();
    let mut best = f64::INFINITY;
    for w in path.windows(2) {
        let span = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (b - a).abs())
            .fold(0.0, f64::max);
        let n = (span / step).ceil().max(1.0) as usize;
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + s * (b - a))
                .collect();
            best = best.min(parry_min_distance(robot, obstacles, ignored, &q));
        }
    }
    best
}

#[test]
fn every_planner_solves_every_shipped_scene_with_a_path_the_dense_check_finds_free() {
    for (name, _) in BUILTIN_SCENES {
        let mut scene = builtin_scene(name).expect("built in");
        for algorithm in Algorithm::ALL {
            scene.planner.algorithm = algorithm;
            let planned = scene.plan().unwrap_or_else(|e| {
                panic!("{name} with {algorithm}: {}", e.failure.describe(&scene))
            });
            assert_eq!(
                planned.path.first(),
                Some(&scene.start),
                "{name}/{algorithm}: starts at the start"
            );
            assert_eq!(
                planned.path.last(),
                Some(&planned.goal),
                "{name}/{algorithm}: ends at the goal"
            );
            assert_eq!(planned.shortened.first(), planned.path.first());
            assert_eq!(planned.shortened.last(), planned.path.last());
            assert!(path_length(&planned.shortened) <= path_length(&planned.path) + 1e-9);
            let ignored = scene.ignored_obstacles();
            for (label, path) in [("path", &planned.path), ("waypoints", &planned.shortened)] {
                let d = dense_min_distance(&scene.robot, &scene.obstacles, &ignored, path);
                // parry works in f32: allow its rounding below the clearance.
                assert!(
                    d >= scene.clearance - 5e-5,
                    "{name}/{algorithm} {label}: dense check found {d}"
                );
            }
        }
    }
}

#[test]
fn a_thin_obstacle_between_ten_samples_is_caught_by_the_proof() {
    let robot = builtin_robot();
    let a = vec![-2.5, 0.0, 0.0, 0.0, 0.0, 0.0];
    let b = vec![2.5, 0.0, 0.0, 0.0, 0.0, 0.0];
    let lerp = |s: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + s * (y - x)).collect() };
    // A 5 mm ball where the wrist passes halfway between the blog's first two samples.
    let wrist = robot.tool_pose(&lerp(0.05)).translation.vector;
    let world = CollisionWorld::new(
        robot.clone(),
        balls(&[Ball {
            center: [wrist.x, wrist.y, wrist.z],
            radius: 0.005,
        }]),
        &[],
        0.01,
    );
    let blog_check_accepts = (0..=10).all(|i| !world.check(&lerp(i as f64 / 10.0)).collides());
    assert!(
        blog_check_accepts,
        "the 10-sample check must miss this ball for the test to mean anything"
    );
    let report = world.prove_edge(&a, &b, &mut EdgeScratch::default());
    match report.verdict {
        EdgeVerdict::Collides { s, .. } => assert!((s - 0.05).abs() < 0.05, "found at s = {s}"),
        other => panic!("expected a collision, got {other:?}"),
    }
}

#[test]
fn proven_free_edges_hold_under_a_dense_check() {
    let scene = builtin_scene("seed").unwrap();
    let world = scene.collision_world();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut scratch = EdgeScratch::default();
    let mut free = 0;
    for _ in 0..300 {
        let a: Vec<f64> = (0..6).map(|_| rng.random_range(-1.5..1.5)).collect();
        let b: Vec<f64> = a.iter().map(|x| x + rng.random_range(-0.4..0.4)).collect();
        if world.prove_edge(&a, &b, &mut scratch).is_free() {
            free += 1;
            let d = dense_min_distance(
                &scene.robot,
                &scene.obstacles,
                &scene.ignored_obstacles(),
                &[a, b],
            );
            assert!(d >= scene.clearance - 5e-5, "proven edge has distance {d}");
        }
    }
    assert!(free > 30, "only {free} free edges: the test needs more");
}

#[test]
fn an_edge_from_a_known_end_skips_its_check_and_keeps_the_verdict() {
    // The whole model, so that self pairs' margins are carried too.
    let scene = builtin_scene("seed").unwrap();
    let world = scene.collision_world();
    assert!(world.checked_pairs().count() > 0);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut scratch, mut alone) = (EdgeScratch::default(), EdgeScratch::default());
    let (mut reused, mut blocked) = (0, 0);
    let (mut checks_from, mut checks_fresh) = (0, 0);
    for _ in 0..60 {
        let mut a = scene.start.clone();
        let mut known: Option<ConfigMargins> = None;
        for _ in 0..20 {
            let b: Vec<f64> = a
                .iter()
                .map(|x| x + rng.random_range(-0.15..0.15))
                .collect();
            let from = world.prove_edge_from(&a, known.as_ref(), &b, &mut scratch);
            let fresh = world.prove_edge(&a, &b, &mut alone);
            assert_eq!(from.is_free(), fresh.is_free(), "{a:?} -> {b:?}");
            if known.is_some() {
                reused += 1;
                checks_from += from.checks;
                checks_fresh += fresh.checks;
            }
            if !from.is_free() {
                blocked += 1;
                break;
            }
            // Free: every configuration of it keeps the clearance (dense check).
            for k in 0..=50 {
                let q: Vec<f64> = a
                    .iter()
                    .zip(&b)
                    .map(|(x, y)| x + k as f64 / 50.0 * (y - x))
                    .collect();
                assert!(
                    !world.check(&q).collides(),
                    "proven free, collides at {k}/50"
                );
            }
            known = scratch.end_margins(&b);
            assert!(known.is_some(), "a free edge keeps its end's margins");
            assert_eq!(scratch.end_margins(&a), None, "only for the end itself");
            a = b;
        }
    }
    assert!(
        reused > 100 && blocked > 10,
        "{reused} reused, {blocked} blocked"
    );
    // The start is not checked again; a known margin may be a cap below the true one, so
    // an edge can need a split more, but not as many as it saves.
    assert!(
        checks_from < checks_fresh,
        "{checks_from} checks from known starts, {checks_fresh} fresh"
    );
}

#[test]
fn same_seed_same_result_bit_for_bit() {
    let scene = builtin_scene("seed").unwrap();
    for algorithm in Algorithm::ALL {
        let mut s = scene.clone();
        s.planner.algorithm = algorithm;
        let a = s.plan().expect("solves");
        // Provers reuse their thread's buffers: a plan in another world between the two
        // (balls only: no self pairs, other balls) and one on a fresh thread change nothing.
        let mut other = builtin_scene("narrow").unwrap();
        other.world = WorldOptions::BALLS_ONLY;
        other.plan().expect("solves");
        let b = s.plan().expect("solves");
        let fresh = std::thread::scope(|scope| scope.spawn(|| s.plan()).join())
            .expect("plans")
            .expect("solves");
        for other in [&b, &fresh] {
            assert_eq!(a.path, other.path);
            assert_eq!(a.shortened, other.shortened);
            assert_eq!(a.search.log, other.search.log);
            assert_eq!(a.search.stats, other.search.stats);
        }
        s.planner.seed += 1;
        let c = s.plan().expect("solves");
        assert_ne!(
            a.search.log.samples, c.search.log.samples,
            "{algorithm}: another seed samples differently"
        );
    }
}

#[test]
fn the_goal_steered_rrt_parameters_have_their_documented_effect() {
    let scene = builtin_scene("seed").unwrap();
    let planned = scene
        .plan()
        .expect("the goal-steered RRT solves the seed scene");
    let config = &scene.planner;
    assert!(
        planned.search.stats.iterations < config.max_iterations / 2,
        "took {} iterations",
        planned.search.stats.iterations
    );
    let log = &planned.search.log;
    let goal = &planned.goal;
    let u_goal: Vec<f64> = {
        let d: Vec<f64> = scene.start.iter().zip(goal).map(|(s, g)| g - s).collect();
        let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        d.iter().map(|x| x / n).collect()
    };
    // Each extension is step · (u_rand + Kp · u_goal): its length lies in step·[Kp−1, Kp+1]
    // and its component along u_goal in step·[Kp−1, Kp+1] too.
    for node in 1..log.node_count() - 1 {
        let parent = log.first_parent[node] as usize;
        let delta: Vec<f64> = log
            .node(node)
            .iter()
            .zip(log.node(parent))
            .map(|(a, b)| a - b)
            .collect();
        let len = delta.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(
            len >= config.step * (config.kp - 1.0) - 1e-12
                && len <= config.step * (config.kp + 1.0) + 1e-12
        );
        let along: f64 = delta.iter().zip(&u_goal).map(|(a, b)| a * b).sum();
        assert!(along >= config.step * (config.kp - 1.0) - 1e-12);
    }
    // Success: the goal's parent's parent was within the blog's per-joint tolerance.
    let goal_node = log.node_count() - 1;
    let new = log.first_parent[goal_node] as usize;
    let near = log.first_parent[new] as usize;
    for ((q, g), t) in log
        .node(near)
        .iter()
        .zip(goal)
        .zip(config.goal_tolerance(6))
    {
        assert!((g - q).abs() < t);
    }
    // A tiny budget fails with the blog's report of the nearest node.
    let mut short = scene.clone();
    short.planner.max_iterations = 20;
    match short.plan() {
        Err(PlanError {
            failure: PlanFailure::Search(Failure::Exhausted { iterations, .. }),
            ..
        }) => {
            assert_eq!(iterations, 20)
        }
        other => panic!(
            "expected exhaustion, got {:?}",
            other.map(|p| p.search.stats)
        ),
    }
    // Kp = 0 removes the goal steering: the same budget gets nowhere near.
    let mut unsteered = scene.clone();
    unsteered.planner.kp = 0.0;
    unsteered.planner.max_iterations = planned.search.stats.iterations;
    assert!(unsteered.plan().is_err());
}

#[test]
fn the_event_log_replays_every_iteration() {
    for algorithm in Algorithm::ALL {
        let mut scene = builtin_scene("seed").unwrap();
        scene.planner.algorithm = algorithm;
        scene.planner.max_iterations = 3000;
        let planned = scene.plan().expect("solves");
        let log = &planned.search.log;
        assert_eq!(log.iterations() as u64, planned.search.stats.iterations);
        assert!(
            log.bytes_per_iteration() <= 64.0,
            "{algorithm}: {} bytes",
            log.bytes_per_iteration()
        );
        let mut previous = 0;
        for k in 0..log.iterations() {
            let snapshot = log.snapshot(k);
            let event = log.events[k];
            assert_eq!(snapshot.node_count, event.nodes_after as usize);
            assert!(snapshot.node_count >= previous);
            previous = snapshot.node_count;
            for (i, p) in snapshot.parents.iter().enumerate() {
                assert!(
                    *p == armviz::plan::NO_NODE || (*p as usize) < snapshot.node_count,
                    "parent of {i}"
                );
            }
            match event.outcome {
                Outcome::Blocked => {
                    assert!((event.cylinder as usize) < scene.robot.cylinders.len());
                    // A ball, or `u32::MAX` for the floor and the arm's own cylinders.
                    assert!(
                        event.obstacle == u32::MAX
                            || (event.obstacle as usize) < scene.obstacles.len()
                    );
                    let blocked = log
                        .blocked(k)
                        .expect("a blocked iteration keeps its target");
                    assert!((0.0..=1.0).contains(&blocked.hit), "hit at {}", blocked.hit);
                }
                Outcome::Added | Outcome::Reached => {
                    assert!((event.near as usize) < snapshot.node_count)
                }
                _ => {}
            }
        }
        // Replaying every rewiring reproduces the final tree the path came from.
        let last = log.snapshot(log.iterations() - 1);
        let goal_node = (0..last.node_count)
            .find(|&i| log.node(i) == planned.goal.as_slice())
            .expect("the goal is a node");
        let mut at = goal_node as u32;
        let mut walked = vec![log.node(at as usize).to_vec()];
        if algorithm != Algorithm::RrtConnect {
            while last.parents[at as usize] != armviz::plan::NO_NODE {
                at = last.parents[at as usize];
                walked.push(log.node(at as usize).to_vec());
            }
            walked.reverse();
            assert_eq!(walked, planned.path, "{algorithm}");
        }
    }
}

#[test]
fn a_start_in_collision_is_reported_with_the_pair() {
    let mut scene = builtin_scene("seed").unwrap();
    let wrist = scene.robot.tool_pose(&scene.start).translation.vector;
    scene.obstacles.push(Ball {
        center: [wrist.x, wrist.y, wrist.z],
        radius: 0.02,
    });
    let added = scene.obstacles.len() - 1;
    let failure = scene.plan().expect_err("cannot plan").failure;
    let text = failure.describe(&scene);
    assert!(text.starts_with("start collides: cylinder "), "{text}");
    assert!(
        text.contains("(link ")
            && text.contains(&format!(
                "with obstacle {added}: 0.000 m < clearance 0.010 m"
            )),
        "{text}"
    );
}

#[test]
fn an_unreachable_target_names_the_reason() {
    let mut scene = builtin_scene("seed").unwrap();
    let armviz::scene::Goal::Target(k) = scene.goal.clone().unwrap() else {
        panic!("the seed scene touches a ball")
    };
    scene.obstacles[k].center = [3.0, 0.0, 0.5];
    let failure = scene.plan().expect_err("cannot plan").failure;
    let text = failure.describe(&scene);
    assert!(
        text.contains(&format!("target obstacle {k}")) && text.contains("unreachable"),
        "{text}"
    );
}

#[test]
fn shortcutting_never_lengthens_and_keeps_the_ends() {
    let scene = builtin_scene("seed").unwrap();
    let world = scene.collision_world();
    let planned = scene.plan().unwrap();
    let mut prover = Prover::new(&world);
    for seed in 0..5 {
        let mut sampler = Sampler::new(seed, scene.robot.limits());
        let short = shorten(&mut prover, &planned.path, &mut sampler, 100);
        assert!(path_length(&short) <= path_length(&planned.path) + 1e-12);
        assert_eq!(short.first(), planned.path.first());
        assert_eq!(short.last(), planned.path.last());
        for w in short.windows(2) {
            assert!(prover.edge(&w[0], &w[1]).is_free());
        }
    }
}

#[test]
fn the_kd_tree_agrees_with_a_linear_scan() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut index = NearestIndex::new(6);
    let mut points: Vec<Vec<f64>> = Vec::new();
    for i in 0..3000u32 {
        let q: Vec<f64> = (0..6).map(|_| rng.random_range(-3.0..3.0)).collect();
        index.insert(&q, i);
        points.push(q);
        if i % 97 == 0 {
            let probe: Vec<f64> = (0..6).map(|_| rng.random_range(-3.0..3.0)).collect();
            assert_eq!(index.nearest(&probe), index.nearest_linear(&probe));
            let r = 2.5;
            let brute: Vec<u32> = (0..=i)
                .filter(|&id| distance(&points[id as usize], &probe) <= r)
                .collect();
            let mut by_distance: Vec<(f64, u32)> = brute
                .iter()
                .map(|&id| (distance(&points[id as usize], &probe).powi(2), id))
                .collect();
            by_distance.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let everything_within: Vec<u32> = index
                .nearest_k(&probe, index.len(), r)
                .into_iter()
                .map(|(id, _)| id)
                .collect();
            let expected: Vec<u32> = by_distance.iter().map(|(_, id)| *id).collect();
            assert_eq!(everything_within, expected);
            let k_nearest: Vec<u32> = index
                .nearest_k(&probe, 7, r)
                .into_iter()
                .map(|(id, _)| id)
                .collect();
            assert_eq!(k_nearest, expected[..expected.len().min(7)]);
        }
    }
}

#[test]
fn planners_refuse_endpoints_in_collision_or_outside_limits() {
    let robot = builtin_robot();
    let world = CollisionWorld::new(
        robot,
        balls(&[Ball {
            center: [0.0, 0.0, 0.62],
            radius: 0.05,
        }]),
        &[],
        0.01,
    );
    let config = PlannerConfig::default();
    let result = search(&world, &[0.0; 6], &[0.1; 6], &config);
    assert!(matches!(result.path, Err(Failure::StartCollides(..))));
    let free = CollisionWorld::new(builtin_robot(), Vec::new(), &[], 0.01);
    let result = search(&free, &[0.0; 6], &[4.0, 0.0, 0.0, 0.0, 0.0, 0.0], &config);
    assert!(matches!(result.path, Err(Failure::GoalOutsideLimits(0))));
}

#[test]
fn every_edge_a_search_puts_in_its_trees_proves_free() {
    for name in ["narrow", "wrist", "cluttered"] {
        let scene = builtin_scene(name).unwrap();
        let world = scene.collision_world();
        let goal = scene.goal_configuration().unwrap();
        for algorithm in [Algorithm::RrtConnect, Algorithm::RrtStar] {
            let config = PlannerConfig {
                algorithm,
                max_iterations: 2000,
                ..scene.planner.clone()
            };
            let result = search(&world, &scene.start, &goal, &config);
            assert!(result.path.is_ok(), "{name}/{algorithm}");
            let log = &result.log;
            let mut scratch = EdgeScratch::default();
            let edges = (0..log.node_count())
                .filter(|&i| log.first_parent[i] != armviz::plan::NO_NODE)
                .map(|i| (log.first_parent[i], i as u32))
                .chain(log.rewires.iter().map(|r| (r.new_parent, r.node)));
            for (parent, node) in edges {
                assert!(
                    world
                        .prove_edge(
                            log.node(parent as usize),
                            log.node(node as usize),
                            &mut scratch
                        )
                        .is_free(),
                    "{name}/{algorithm}: edge {parent} -> {node}"
                );
            }
        }
    }
}

#[test]
fn rrt_star_solves_the_narrow_scene_whenever_rrt_connect_does_and_only_improves() {
    let scene = builtin_scene("narrow").unwrap();
    let world = scene.collision_world();
    let goal = scene.goal_configuration().unwrap();
    let mut solved = 0;
    for seed in 1..=5 {
        let config = |algorithm| PlannerConfig {
            algorithm,
            seed,
            max_iterations: 1000,
            ..scene.planner.clone()
        };
        let connect = search(&world, &scene.start, &goal, &config(Algorithm::RrtConnect));
        let star = search(&world, &scene.start, &goal, &config(Algorithm::RrtStar));
        assert_eq!(connect.path.is_ok(), star.path.is_ok(), "seed {seed}");
        let (Ok(first), Ok(best)) = (&connect.path, &star.path) else {
            continue;
        };
        solved += 1;
        // RRT* starts from RRT-Connect's path, then each entry of its history is cheaper.
        let history = &star.cost_history;
        assert!(
            (history[0].1 - path_length(first)).abs() < 1e-9,
            "seed {seed}"
        );
        assert!(
            history
                .windows(2)
                .all(|w| w[1].1 < w[0].1 && w[1].0 > w[0].0)
        );
        let last = history.last().unwrap().1;
        assert!((last - path_length(best)).abs() < 1e-9, "seed {seed}");
        assert!(last <= history[0].1);
        assert_eq!(best.first(), Some(&scene.start));
        assert_eq!(best.last(), Some(&goal));
        let mut scratch = EdgeScratch::default();
        assert!(
            best.windows(2)
                .all(|w| world.prove_edge(&w[0], &w[1], &mut scratch).is_free()),
            "seed {seed}"
        );
    }
    assert_eq!(solved, 5, "RRT-Connect solves every seed within the budget");
}

/// RRT-Connect extends the tree with fewer nodes (the two taking turns while they are as
/// large, and the other taking one after every 16 refusals in a row), read back from the log:
/// on narrow the start tree, which begins threaded through the slot, stays the smaller and
/// gets most of the extensions.
#[test]
fn rrt_connect_extends_the_smaller_tree() {
    let scene = builtin_scene("narrow").unwrap();
    let world = scene.collision_world();
    let goal = scene.goal_configuration().unwrap();
    let mut start_tree_share = Vec::new();
    for seed in 1..=8 {
        let config = PlannerConfig {
            algorithm: Algorithm::RrtConnect,
            seed,
            ..scene.planner.clone()
        };
        let result = search(&world, &scene.start, &goal, &config);
        assert!(result.path.is_ok(), "seed {seed}");
        let log = &result.log;
        let mut sizes = [1usize, 1];
        let mut previous: Option<u8> = None;
        let (mut from_start, mut refused_in_a_row, mut forced) = (0, 0u32, 0);
        for (k, event) in log.events.iter().enumerate() {
            let expected = match (previous, sizes[0].cmp(&sizes[1])) {
                (Some(p), _) if refused_in_a_row > 0 && refused_in_a_row.is_multiple_of(16) => {
                    forced += 1;
                    1 - p
                }
                (_, std::cmp::Ordering::Less) => 0,
                (_, std::cmp::Ordering::Greater) => 1,
                (p, std::cmp::Ordering::Equal) => p.map_or(0, |p| 1 - p),
            };
            assert_eq!(
                event.tree, expected,
                "seed {seed}, iteration {k}, sizes {sizes:?}"
            );
            from_start += usize::from(event.tree == 0);
            refused_in_a_row = match event.outcome {
                Outcome::Added | Outcome::Reached => 0,
                _ => refused_in_a_row + 1,
            };
            // The nodes this iteration added, its own and the connect's, by their trees.
            let before = if k == 0 {
                2
            } else {
                log.events[k - 1].nodes_after as usize
            };
            for node in before..event.nodes_after as usize {
                sizes[log.node_tree[node] as usize] += 1;
            }
            previous = Some(event.tree);
        }
        start_tree_share.push(from_start as f64 / log.events.len() as f64);
        assert!(
            forced > 0,
            "seed {seed}: the other tree never took a forced turn"
        );
    }
    let mean = start_tree_share.iter().sum::<f64>() / start_tree_share.len() as f64;
    assert!(
        mean > 0.6,
        "start tree's share of extensions {start_tree_share:?}"
    );
}
