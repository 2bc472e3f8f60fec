//! Randomized plan validation: random scenes (4–12 balls within reach, random collision-free
//! start and joint goal), planned with every planner and smoothed with every method through
//! `Scene::plan()`; every returned path, its shortened form, the smoothing waypoints and the
//! trajectory (every 1 ms, and finer wherever a joint moves more than 0.1° between
//! evaluations) are checked with the independent models of `common`: balls, floor, base column
//! and the arm against itself (the seed scene's world, the physical one).
//!
//! `cargo test --test random_scenes` runs 12 scenes; `ARMVIZ_RANDOM_SCENES=N` runs N (use a
//! release build for large N), from scene `ARMVIZ_RANDOM_SCENES_FROM` (default 0). The counts
//! are printed (`--nocapture` shows them).

mod common;

use std::sync::Mutex;

use armviz::collision::WorldOptions;
use armviz::plan::Algorithm;
use armviz::scene::{Goal, PlanFailure, Scene, builtin_scene};
use armviz::traj::Method;
use common::world::IndependentWorld;
use common::{dense_path, dense_trajectory};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Trajectories are evaluated at least this often, seconds.
const DT: f64 = 1e-3;
/// Slack of the independent check against the proof (rounding only).
const SLACK: f64 = 1e-9;

/// A uniform configuration within the limits, or (with `near = (c, r)`) within r rad of c on
/// every joint, that is free by the library's check and by the independent one.
fn random_free_q(
    rng: &mut ChaCha8Rng,
    scene: &Scene,
    near: Option<(&[f64], f64)>,
) -> Option<Vec<f64>> {
    let world = scene.collision_world();
    let independent = independent_world(scene);
    for _ in 0..1000 {
        let q: Vec<f64> = scene
            .robot
            .limits()
            .iter()
            .enumerate()
            .map(|(j, [lo, hi])| match near {
                Some((c, r)) => (c[j] + rng.random_range(-r..r)).clamp(*lo, *hi),
                None => rng.random_range(*lo..*hi),
            })
            .collect();
        let margin = scene.clearance + 1e-6;
        if !world.check(&q).collides() && independent.distance(&q, margin) >= margin {
            return Some(q);
        }
    }
    None
}

/// The scene's world (it has no touched target) by the independent models.
fn independent_world(scene: &Scene) -> IndependentWorld<'_> {
    IndependentWorld::new(
        &scene.robot,
        &scene.obstacles,
        &[],
        scene.world,
        scene.clearance,
    )
}

/// Scene `index`: 4–12 balls in the arm's reach, a free start and a free joint goal: uniform
/// when `index % 3 == 0`, else within 1.2 rad (`index % 3 == 1`) or 0.6 rad of the start per
/// joint (the goal-steered RRT, steered along the start–goal line in 0.2° steps, rarely reaches a
/// uniform goal).
fn random_scene(index: u64) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(0xa53 ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let mut scene = builtin_scene("seed").expect("built in");
    scene.name = format!("random-{index}");
    scene.planner.seed = index + 1;
    loop {
        let count = rng.random_range(4..=12);
        scene.obstacles = (0..count)
            .map(|_| {
                // Uniform direction, distance 0.25–0.9 m from the shoulder.
                let z: f64 = rng.random_range(-1.0..1.0);
                let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let rho: f64 = rng.random_range(0.25..0.9);
                let s = (1.0 - z * z).sqrt();
                armviz::collision::Ball {
                    center: [rho * s * phi.cos(), rho * s * phi.sin(), 0.62 + rho * z],
                    radius: rng.random_range(0.03..0.12),
                }
            })
            .collect();
        scene.goal = None;
        let Some(start) = random_free_q(&mut rng, &scene, None) else {
            continue;
        };
        let near = match index % 3 {
            0 => None,
            1 => Some((start.as_slice(), 1.2)),
            _ => Some((start.as_slice(), 0.6)),
        };
        let Some(goal) = random_free_q(&mut rng, &scene, near) else {
            continue;
        };
        scene.start = start;
        scene.goal = Some(Goal::Joints(goal));
        return scene;
    }
}

#[derive(Debug, Default)]
struct Counts {
    scenes: usize,
    plans: usize,
    /// Per planner (Algorithm::ALL order): scenes where it found no path. The search does not
    /// depend on the smoothing method, so an unsolved scene is planned once, not per method.
    unsolved: [usize; 3],
    /// Plans whose trajectory fell back to stopping at each waypoint.
    stops_at_waypoints: usize,
    /// Min-snap plans whose QP stalled, smoothed with min-jerk instead.
    min_jerk_instead: usize,
    /// Configurations the independent check evaluated.
    checked: usize,
    invalid: Vec<String>,
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// Plans `scene` with every planner and method and checks each result.
fn check_scene(scene: &Scene, counts: &Mutex<Counts>) {
    let goal = match &scene.goal {
        Some(Goal::Joints(q)) => q.clone(),
        other => panic!("random scenes have joint goals, got {other:?}"),
    };
    let mut local = Counts {
        scenes: 1,
        ..Counts::default()
    };
    let robot = &scene.robot;
    let clearance = scene.clearance;
    let free = |d: f64| d >= clearance - SLACK;
    let independent = independent_world(scene);
    let distance = |q: &[f64]| independent.distance(q, clearance - SLACK);
    for (p, algorithm) in Algorithm::ALL.into_iter().enumerate() {
        'methods: for method in Method::ALL {
            let mut s = scene.clone();
            s.planner.algorithm = algorithm;
            s.trajectory.method = method;
            if algorithm == Algorithm::RrtStar {
                s.planner.max_iterations = 3000;
            }
            let what = format!("{} {algorithm} {}", scene.name, method.name());
            local.plans += 1;
            let planned = match s.plan() {
                Ok(planned) => planned,
                Err(e) => {
                    match e.failure {
                        PlanFailure::Search(_) => {
                            local.unsolved[p] += 1;
                            break 'methods;
                        }
                        other => local
                            .invalid
                            .push(format!("{what}: unexpected failure {}", other.describe(&s))),
                    }
                    continue;
                }
            };
            let mut errors: Vec<String> = Vec::new();
            let mut bad = |msg: String| errors.push(format!("{what}: {msg}"));
            if planned.goal != goal {
                bad(format!("goal {:?} is not the scene's", planned.goal));
            }
            for (name, line) in [
                ("path", &planned.path),
                ("shortened", &planned.shortened),
                ("waypoints", &planned.smoothed.waypoints),
            ] {
                if line.first() != Some(&scene.start) || line.last() != Some(&goal) {
                    bad(format!(
                        "{name} does not run from the start to the goal exactly"
                    ));
                }
                if let Some(q) = line.iter().find(|q| !robot.within_limits(q)) {
                    bad(format!("{name} leaves the joint limits at {q:?}"));
                }
                let d = dense_path(&distance, line);
                if !free(d) {
                    bad(format!("{name} comes {d} m close (clearance {clearance})"));
                }
            }
            let traj = &planned.smoothed.trajectory;
            let (first, last) = (traj.eval(0.0), traj.eval(traj.duration()));
            let rest = |v: &[f64]| v.iter().all(|x| x.abs() <= 1e-7);
            if !close(&first.q, &scene.start, 1e-9) || !close(&last.q, &goal, 1e-9) {
                bad("the trajectory does not start at the start and end at the goal".into());
            }
            if !(rest(&first.qd) && rest(&first.qdd) && rest(&last.qd) && rest(&last.qdd)) {
                bad("the trajectory does not start and end at rest".into());
            }
            let (d, t, checked) = dense_trajectory(&distance, traj, DT);
            if !free(d) {
                bad(format!("the trajectory comes {d} m close at t = {t} s"));
            }
            local.checked += checked;
            local.invalid.extend(errors);
            if planned.smoothed.stops_at_waypoints {
                local.stops_at_waypoints += 1;
            } else if planned.smoothed.method != method {
                local.min_jerk_instead += 1;
            }
        }
    }
    let mut total = counts.lock().expect("no test thread panicked");
    total.scenes += local.scenes;
    total.plans += local.plans;
    for (t, l) in total.unsolved.iter_mut().zip(local.unsolved) {
        *t += l;
    }
    total.stops_at_waypoints += local.stops_at_waypoints;
    total.min_jerk_instead += local.min_jerk_instead;
    total.checked += local.checked;
    total.invalid.extend(local.invalid);
}

#[test]
fn random_scenes_plan_valid_paths_and_trajectories() {
    let env = |name: &str, default: u64| -> u64 {
        std::env::var(name)
            .ok()
            .map(|v| v.parse().unwrap_or_else(|_| panic!("{name} is a count")))
            .unwrap_or(default)
    };
    let scenes = env("ARMVIZ_RANDOM_SCENES", 12);
    let first = env("ARMVIZ_RANDOM_SCENES_FROM", 0);
    let counts = Mutex::new(Counts::default());
    (first..first + scenes)
        .into_par_iter()
        .for_each(|i| check_scene(&random_scene(i), &counts));
    let counts = counts.into_inner().expect("no test thread panicked");
    println!(
        "random scenes: {} scenes, {} plans, {} invalid, unsolved scenes per planner: \
         rrt {}, rrt-connect {}, rrt-star {}; {} trajectories stop at waypoints, {} min-snap \
         ones are min-jerk instead; {} configurations checked independently",
        counts.scenes,
        counts.plans,
        counts.invalid.len(),
        counts.unsolved[0],
        counts.unsolved[1],
        counts.unsolved[2],
        counts.stops_at_waypoints,
        counts.min_jerk_instead,
        counts.checked,
    );
    assert_eq!(counts.scenes as u64, scenes);
    assert!(
        counts.invalid.is_empty(),
        "{} invalid results:\n{}",
        counts.invalid.len(),
        counts.invalid.join("\n")
    );
    // The checks ran: every planner solved some scenes (of a dozen or more) and those were
    // checked densely.
    let solved = counts.plans - counts.unsolved.iter().sum::<usize>();
    for (algorithm, unsolved) in Algorithm::ALL.iter().zip(counts.unsolved) {
        assert!(
            counts.scenes < 12 || unsolved < counts.scenes,
            "{algorithm} solved none of {} scenes",
            counts.scenes
        );
    }
    assert!(counts.checked >= solved * 100);
}

/// The scene generator itself: endpoints free by the independent check, 4–12 balls, the
/// physical world.
#[test]
fn random_scenes_are_well_formed() {
    for i in 0..20 {
        let scene = random_scene(i);
        assert_eq!(scene.world, WorldOptions::PHYSICAL);
        let independent = independent_world(&scene);
        assert!((4..=12).contains(&scene.obstacles.len()));
        let Some(Goal::Joints(goal)) = &scene.goal else {
            panic!("joint goal expected");
        };
        for q in [&scene.start, goal] {
            assert!(scene.robot.within_limits(q));
            assert!(independent.distance(q, scene.clearance) > scene.clearance);
        }
        assert_eq!(random_scene(i), scene, "the generator is deterministic");
    }
}
