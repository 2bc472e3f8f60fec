//! FK, the configuration check against 4, 12 and 50 balls (the 12-ball one also with the
//! physical world: floor, column, self pairs; and 64 random configurations one at a time
//! against four at a time), a 128×128 C-space slice of the seed scene (the
//! whole model, in parallel), and IK (closed form and numeric).

use std::hint::black_box;

use armviz::collision::{BATCH, Ball, BatchScratch, CollisionWorld, Scratch, WorldOptions, balls};
use armviz::plan::Sampler;
use armviz::robot::ik::{NumericIkOptions, solve_numeric};
use armviz::robot::{Pose, solve_ik};
use armviz::scene::{builtin_robot, builtin_scene};
use armviz::view::CSpaceSlice;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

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

/// The same 64 random configurations checked one at a time and four at a time; criterion
/// reports configurations per second.
fn bench_batch(c: &mut Criterion, world: &CollisionWorld, suffix: &str) {
    // The planners' own uniform samples, from a stream apart from the balls'.
    let mut sampler = Sampler::new(64, world.robot().limits());
    let configs: Vec<Vec<f64>> = (0..64)
        .map(|_| {
            let mut q = Vec::new();
            sampler.uniform(&mut q);
            q
        })
        .collect();
    let mut group = c.benchmark_group(format!("is_free_64_configs_12_balls{suffix}"));
    group.throughput(Throughput::Elements(configs.len() as u64));
    let mut scratch = Scratch::default();
    group.bench_function("alone", |b| {
        b.iter(|| {
            configs
                .iter()
                .filter(|q| world.is_free(black_box(q), &mut scratch))
                .count()
        })
    });
    let mut batch = BatchScratch::default();
    group.bench_function("batched", |b| {
        b.iter(|| {
            configs
                .chunks_exact(BATCH)
                .map(|four| {
                    let lanes = std::array::from_fn(|lane| four[lane].as_slice());
                    world
                        .are_free(black_box(lanes), &mut batch)
                        .iter()
                        .filter(|free| **free)
                        .count()
                })
                .sum::<usize>()
        })
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    let robot = builtin_robot();
    let q = [0.3, -0.6, 0.4, 0.2, 0.7, -0.1];
    let mut frames = vec![Pose::identity(); 6];
    c.bench_function("fk_all_frames", |b| {
        b.iter(|| robot.fk_into(black_box(&q), &mut frames))
    });

    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for n in [4, 12, 50] {
        let obstacles = balls(&random_balls(n, &mut rng));
        let mut worlds = vec![(
            "",
            CollisionWorld::new(robot.clone(), obstacles.clone(), &[], 0.01),
        )];
        if n == 12 {
            let physical = CollisionWorld::new(robot.clone(), obstacles, &[], 0.01)
                .with_world(WorldOptions::PHYSICAL);
            worlds.push(("_world", physical));
        }
        for (suffix, world) in &worlds {
            let mut scratch = Scratch::default();
            let mut margins = vec![0.0; world.cylinder_count()];
            c.bench_function(&format!("check_config_{n}_balls{suffix}"), |b| {
                b.iter(|| world.cylinder_margins(black_box(&q), &mut scratch, &mut margins))
            });
            c.bench_function(&format!("is_free_{n}_balls{suffix}"), |b| {
                b.iter(|| world.is_free(black_box(&q), &mut scratch))
            });
            if n == 12 {
                bench_batch(c, world, suffix);
            }
        }
    }

    let seed = builtin_scene("seed").expect("built in");
    let world = seed.collision_world();
    c.bench_function("cspace_slice_128", |b| {
        b.iter(|| CSpaceSlice::compute(&world, black_box(&seed.start), 1, 2, 128))
    });

    let target = robot.tool_pose(&q);
    c.bench_function("ik_closed_form_all_branches", |b| {
        b.iter(|| solve_ik(&robot, black_box(&target), &[0.0; 6]))
    });
    let mut edited = robot.clone();
    edited.links[4].a = 0.03;
    let target = edited.tool_pose(&q);
    let options = NumericIkOptions {
        restarts: 0,
        ..NumericIkOptions::default()
    };
    c.bench_function("ik_numeric_one_start", |b| {
        b.iter(|| {
            solve_numeric(
                &edited,
                black_box(&target),
                &[0.2, -0.5, 0.3, 0.1, 0.6, 0.0],
                &options,
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
