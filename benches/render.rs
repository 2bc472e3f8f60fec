//! Renderer benchmarks: building a frame with a 100 000-edge tree, and rendering + reading
//! it back at 1280x720 on whatever adapter wgpu picks (software in CI).

use std::hint::black_box;

use armviz::render::{
    CylinderInstance, Frame, Headless, OrbitCamera, RenderError, SphereInstance, palette,
};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::Vec3;

const EDGES: usize = 100_000;

/// A random tree with `EDGES` edges (one root): positions, parents, iterations.
fn tree() -> (Vec<Vec3>, Vec<Option<usize>>, Vec<u32>) {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut positions = vec![Vec3::new(0.0, 0.0, 0.5)];
    let mut parents = vec![None];
    for i in 1..=EDGES {
        // Parent among recent nodes keeps edges short, like a growing RRT.
        let parent = i - 1 - ((next() * 64.0) as usize).min(i - 1);
        let step = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 0.1;
        let p = (positions[parent] + step).clamp(Vec3::new(-1.0, -1.0, 0.0), Vec3::ONE);
        positions.push(p);
        parents.push(Some(parent));
    }
    let iterations = (0..positions.len() as u32).collect();
    (positions, parents, iterations)
}

fn frame(tree: &(Vec<Vec3>, Vec<Option<usize>>, Vec<u32>)) -> Frame {
    let mut frame = Frame::new(OrbitCamera::default());
    frame.cylinders.push(CylinderInstance::new(
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, 0.5),
        0.05,
        palette::LINK,
    ));
    for i in 0..4 {
        let c = Vec3::new(0.5 * (i as f32 - 1.5), 0.4, 0.4);
        frame
            .spheres
            .push(SphereInstance::new(c, 0.15, palette::OBSTACLE));
    }
    frame.push_tree(&tree.0, &tree.1, &tree.2, None);
    frame
}

fn benches(c: &mut Criterion) {
    let tree = tree();
    c.bench_function("frame_with_100k_edge_tree", |b| {
        b.iter(|| black_box(frame(black_box(&tree))))
    });
    // What an app does each frame: refill a kept frame, reusing its allocations.
    let mut kept = frame(&tree);
    c.bench_function("frame_refill_100k_edge_tree", |b| {
        b.iter(|| {
            kept.lines.clear();
            kept.push_tree(black_box(&tree.0), &tree.1, &tree.2, None);
            black_box(kept.lines.len())
        })
    });

    let mut headless = match Headless::new() {
        Ok(h) => h,
        Err(RenderError::NoAdapter(why)) => {
            eprintln!("skipping render benchmark, no graphics adapter: {why}");
            return;
        }
        Err(e) => panic!("{e}"),
    };
    eprintln!("rendering on {}", headless.adapter_summary());
    let frame = frame(&tree);
    c.bench_function("render_readback_1280x720_100k_edges", |b| {
        b.iter(|| black_box(headless.render_png(&frame, 1280, 720).unwrap()))
    });
}

criterion_group!(render, benches);
criterion_main!(render);
