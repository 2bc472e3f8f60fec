//! A 2-joint slice of configuration space: joints I and J across their limits, the other
//! joints held, each cell free or colliding under the whole collision model (obstacles, floor,
//! self-collision, clearance). The window's C-space panel and `armviz cspace` share it.

use rayon::prelude::*;

use crate::collision::{BATCH, BatchScratch, CollisionWorld};
use crate::robot::Robot;

/// The largest side of a slice, cells: a million checks, about 0.2 s on two cores (128 × 128
/// in 3.1 ms, `cspace_slice_128`, 2026-12-20).
pub const MAX_SLICE_SIZE: usize = 1024;

/// The plane of joints I and J (0-based) over their limits, in unit coordinates: (0, 0) is
/// (lo_I, lo_J), (1, 1) is (hi_I, hi_J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlicePlane {
    pub joints: [usize; 2],
    pub lo: [f64; 2],
    pub hi: [f64; 2],
}

impl SlicePlane {
    /// Panics unless `i` and `j` are joints of `robot`.
    pub fn new(robot: &Robot, i: usize, j: usize) -> Self {
        let [lo_i, hi_i] = robot.links[i].limits;
        let [lo_j, hi_j] = robot.links[j].limits;
        Self {
            joints: [i, j],
            lo: [lo_i, lo_j],
            hi: [hi_i, hi_j],
        }
    }

    /// Where `q` lies in the plane, in unit coordinates.
    pub fn unit(&self, q: &[f64]) -> [f64; 2] {
        std::array::from_fn(|k| (q[self.joints[k]] - self.lo[k]) / (self.hi[k] - self.lo[k]))
    }

    /// The joint values (q_I, q_J) at unit coordinates `u`.
    pub fn values(&self, u: [f64; 2]) -> [f64; 2] {
        std::array::from_fn(|k| self.lo[k] + u[k] * (self.hi[k] - self.lo[k]))
    }

    /// The centre of cell `index` of `size` along axis `k` (0: joint I, 1: joint J).
    pub fn cell_centre(&self, k: usize, index: usize, size: usize) -> f64 {
        self.lo[k] + (index as f64 + 0.5) * (self.hi[k] - self.lo[k]) / size as f64
    }
}

/// Free and colliding cells of a [`SlicePlane`].
#[derive(Debug, Clone, PartialEq)]
pub struct CSpaceSlice {
    pub plane: SlicePlane,
    /// Cells per side.
    pub size: usize,
    /// Row-major: row r is joint J at its r-th cell centre, column c joint I at its c-th.
    pub free: Vec<bool>,
}

impl CSpaceSlice {
    /// Checks every cell centre of joints `i`, `j` (0-based), the other joints at `base_q`,
    /// in parallel. Panics unless `i != j` are joints of the world's robot and `size` is
    /// 1..=[`MAX_SLICE_SIZE`]: callers check what the user typed.
    pub fn compute(
        world: &CollisionWorld,
        base_q: &[f64],
        i: usize,
        j: usize,
        size: usize,
    ) -> Self {
        assert!(i != j && (1..=MAX_SLICE_SIZE).contains(&size));
        let plane = SlicePlane::new(world.robot(), i, j);
        let cells = size * size;
        // Four cells a time through the batched check; past the last cell the lanes repeat it.
        let batches: Vec<[bool; BATCH]> = (0..cells.div_ceil(BATCH))
            .into_par_iter()
            .map_init(
                || {
                    (
                        BatchScratch::default(),
                        [(); BATCH].map(|_| base_q.to_vec()),
                    )
                },
                |(scratch, configs), batch| {
                    for (lane, q) in configs.iter_mut().enumerate() {
                        let cell = (batch * BATCH + lane).min(cells - 1);
                        q[i] = plane.cell_centre(0, cell % size, size);
                        q[j] = plane.cell_centre(1, cell / size, size);
                    }
                    world.are_free(configs.each_ref().map(Vec::as_slice), scratch)
                },
            )
            .collect();
        let free = batches.into_iter().flatten().take(cells).collect();
        Self { plane, size, free }
    }

    pub fn is_free(&self, row: usize, column: usize) -> bool {
        self.free[row * self.size + column]
    }

    /// The share of free cells.
    pub fn free_fraction(&self) -> f64 {
        self.free.iter().filter(|f| **f).count() as f64 / self.free.len() as f64
    }
}

/// The two joints (0-based, ascending) that `path` moves most in total, for the slice that
/// shows the most of a plan; joints 1 and 2 when it moves fewer than two.
pub fn most_moved_joints(path: &[Vec<f64>], dof: usize) -> [usize; 2] {
    let mut travel = vec![0.0; dof];
    for edge in path.windows(2) {
        for (t, (a, b)) in travel.iter_mut().zip(edge[0].iter().zip(&edge[1])) {
            *t += (b - a).abs();
        }
    }
    let mut order: Vec<usize> = (0..dof).collect();
    order.sort_by(|&a, &b| travel[b].total_cmp(&travel[a]).then(a.cmp(&b)));
    match order[..] {
        [a, b, ..] if travel[b] > 0.0 => [a.min(b), a.max(b)],
        _ => [0, 1],
    }
}
