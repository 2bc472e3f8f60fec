//! Nearest neighbours (kd-tree against a linear scan by tree size), proven edges, the
//! planners on the seed scene (the physical world, and a proven edge also balls-only), and
//! the whole live replan of the seed scene: search, shortening, smoothing and its proof;
//! RRT-Connect on every shipped scene.

use std::hint::black_box;

use armviz::collision::{EdgeScratch, WorldOptions};
use armviz::plan::{Algorithm, NearestIndex, PlannerConfig, search};
use armviz::scene::{BUILTIN_SCENES, builtin_scene};
use criterion::{Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for size in [16, 64, 256, 1024, 10_000, 100_000] {
        let mut index = NearestIndex::new(6);
        for i in 0..size {
            let q: Vec<f64> = (0..6).map(|_| rng.random_range(-3.1..3.1)).collect();
            index.insert(&q, i);
        }
        let probes: Vec<Vec<f64>> = (0..64)
            .map(|_| (0..6).map(|_| rng.random_range(-3.1..3.1)).collect())
            .collect();
        let mut at = 0;
        c.bench_function(&format!("nearest_kdtree_{size}"), |b| {
            b.iter(|| {
                at = (at + 1) % probes.len();
                index.nearest(black_box(&probes[at]))
            })
        });
        c.bench_function(&format!("nearest_linear_{size}"), |b| {
            b.iter(|| {
                at = (at + 1) % probes.len();
                index.nearest_linear(black_box(&probes[at]))
            })
        });
    }

    let mut scene = builtin_scene("seed").unwrap();
    let world = scene.collision_world();
    scene.world = WorldOptions::BALLS_ONLY;
    let balls_only = scene.collision_world();
    let goal = scene.goal_configuration().unwrap();
    let mut scratch = EdgeScratch::default();
    let a = scene.start.clone();
    let b: Vec<f64> = a
        .iter()
        .zip(&goal)
        .map(|(x, y)| x + 0.3 * (y - x))
        .collect();
    c.bench_function("prove_edge_seed_free", |bench| {
        bench.iter(|| world.prove_edge(black_box(&a), black_box(&b), &mut scratch))
    });
    c.bench_function("prove_edge_seed_free_balls_only", |bench| {
        bench.iter(|| balls_only.prove_edge(black_box(&a), black_box(&b), &mut scratch))
    });

    let mut group = c.benchmark_group("plan_seed");
    group.sample_size(20);
    for algorithm in Algorithm::ALL {
        let mut config = scene.planner.clone();
        config.algorithm = algorithm;
        if algorithm == Algorithm::RrtStar {
            config.max_iterations = 2000;
        }
        group.bench_function(algorithm.name(), |bench| {
            bench.iter(|| search(&world, &scene.start, &goal, black_box(&config)))
        });
    }
    group.finish();

    // RRT-Connect over seeds 1-10 on every shipped scene, whole model and balls only: what
    // `armviz bench` times, with criterion's repetitions.
    let mut group = c.benchmark_group("rrt_connect_seeds_1_10");
    group.sample_size(10);
    for &(name, _) in BUILTIN_SCENES {
        let mut scene = builtin_scene(name).unwrap();
        let goal = scene.goal_configuration().unwrap();
        for (model, options) in [("world", scene.world), ("balls", WorldOptions::BALLS_ONLY)] {
            scene.world = options;
            let world = scene.collision_world();
            let configs: Vec<PlannerConfig> = (1..=10)
                .map(|seed| PlannerConfig {
                    algorithm: Algorithm::RrtConnect,
                    seed,
                    ..scene.planner.clone()
                })
                .collect();
            group.bench_function(format!("{name}/{model}"), |bench| {
                bench.iter(|| {
                    for config in &configs {
                        black_box(search(&world, &scene.start, &goal, config));
                    }
                })
            });
        }
    }
    group.finish();

    // What the window runs when an obstacle is dragged: the scene as it ships (its own
    // planner, min-jerk, the whole model).
    let seed = builtin_scene("seed").unwrap();
    let mut group = c.benchmark_group("live_replan");
    group.sample_size(20);
    group.bench_function("seed", |bench| {
        bench.iter(|| black_box(&seed).plan().expect("the seed scene is solvable"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
