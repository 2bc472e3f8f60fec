// Trajectory generation cost against the number of waypoints: min-jerk should grow linearly.

use std::hint::black_box;

use armviz::traj::{
    EndConditions, JointLimits, MinSnapOptions, RetimeLimits, RetimeOptions, min_jerk, min_snap,
    retime,
};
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
    // Speed and acceleration limited to the free curve's peaks (sampled 20 times a segment):
    // its Bézier control points, which the QP bounds, overshoot them, so limit rows are active.
    let mut group = c.benchmark_group("min_snap_qp_6dof_limits");
    group.sample_size(10);
    let n = 200;
    let (mut w, h) = problem(n);
    w.iter_mut().flatten().for_each(|q| *q *= 0.3);
    let free = min_snap(&w, &h, &ends, &options).expect("solvable");
    let peaks = |order: usize| {
        let mut peak = vec![0.0f64; 6];
        for i in 0..=20 * (n - 1) {
            let d = free.derivative(free.duration() * i as f64 / (20 * (n - 1)) as f64, order);
            for (p, x) in peak.iter_mut().zip(d) {
                *p = p.max(x.abs());
            }
        }
        Some(peak)
    };
    let limited = MinSnapOptions {
        limits: JointLimits {
            velocity: peaks(1),
            acceleration: peaks(2),
            ..Default::default()
        },
        ..options.clone()
    };
    group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
        b.iter(|| min_snap(black_box(&w), black_box(&h), &ends, &limited).expect("feasible"))
    });
    group.finish();
}

criterion_group!(benches, bench, bench_retime);

/// Time-optimal retiming of a 5 s, 6-joint min-jerk curve through 8 waypoints under
/// v_max = 1 rad/s, a_max = 2 rad/s² (the result lasts 5.8 s), then sampling it at 1 kHz.
fn bench_retime(c: &mut Criterion) {
    let (mut w, _) = problem(8);
    w.iter_mut().flatten().for_each(|q| *q *= 0.3);
    let curve = min_jerk(&w, &[5.0 / 7.0; 7], &EndConditions::default()).expect("solvable");
    let limits = RetimeLimits {
        v_max: vec![1.0; 6],
        a_max: vec![2.0; 6],
    };
    let options = RetimeOptions::default();
    c.bench_function("retime_6dof_5s_then_sample_1khz", |b| {
        b.iter(|| {
            let r = retime(black_box(&curve), &limits, &options).expect("feasible");
            r.trajectory.sample(1e-3).expect("within limits")
        })
    });
}

criterion_main!(benches);
