// Trajectory generation cost against the number of waypoints: min-jerk should grow linearly.

use std::hint::black_box;

use armviz::traj::{EndConditions, MinSnapOptions, min_jerk, min_snap};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// `n` waypoints of 6 joints on a smooth, non-repeating curve, 0.1 s apart.
fn problem(n: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
    let waypoints = (0..n)
        .map(|i| {
            (0..6)
                .map(|j| ((i * (j + 1)) as f64 * 0.37).sin())
                .collect()
        })
        .collect();
    (waypoints, vec![0.1; n - 1])
}

fn bench(c: &mut Criterion) {
    let ends = EndConditions::default();
    let mut group = c.benchmark_group("min_jerk_6dof");
    for n in [10, 100, 1000] {
        let (w, h) = problem(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| min_jerk(black_box(&w), black_box(&h), &ends).expect("solvable"))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("min_snap_qp_6dof");
    let options = MinSnapOptions::default();
    for n in [10, 40] {
        let (w, h) = problem(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| min_snap(black_box(&w), black_box(&h), &ends, &options).expect("solvable"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
