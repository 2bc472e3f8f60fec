//! Four configurations side by side: f64 lanes, and the chain's frames in them.
//!
//! Plain arrays and element-wise loops: inlined into a caller compiled for AVX2 (chosen at run
//! time, see `collision::batch`) they become four-wide instructions, elsewhere two-wide; only
//! the sphere screen ([`shorter_mask`]) is written in AVX2 instructions, as the compiler paired
//! its coordinates instead. There are no fused multiply-adds, so every lane has the same bits
//! either way.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::chain::{Convention, Link, Pose, Robot};
use super::trig;

/// Configurations computed together.
pub const LANES: usize = 4;

/// One f64 per configuration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct F4(pub [f64; LANES]);

/// A point or vector per configuration: x, y and z lanes.
pub type V4 = [F4; 3];

/// A mask per configuration.
pub type M4 = [bool; LANES];

impl F4 {
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        F4([x; LANES])
    }

    // Written out lane by lane: `array::from_fn` and `map` stayed calls inside the AVX2
    // caller (measured), which kept the lanes apart.
    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let ([a0, a1, a2, a3], [b0, b1, b2, b3]) = (self.0, other.0);
        F4([f(a0, b0), f(a1, b1), f(a2, b2), f(a3, b3)])
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let [a0, a1, a2, a3] = self.0;
        F4([f(a0), f(a1), f(a2), f(a3)])
    }

    #[inline(always)]
    fn test(self, other: Self, f: impl Fn(f64, f64) -> bool) -> M4 {
        let ([a0, a1, a2, a3], [b0, b1, b2, b3]) = (self.0, other.0);
        [f(a0, b0), f(a1, b1), f(a2, b2), f(a3, b3)]
    }

    /// The smaller per lane (the compare-and-select a min instruction does: no NaN care, as
    /// the lanes hold lengths).
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        self.zip(other, |a, b| if a < b { a } else { b })
    }

    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        self.zip(other, |a, b| if a > b { a } else { b })
    }

    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    #[inline(always)]
    pub fn lt(self, other: Self) -> M4 {
        self.test(other, |a, b| a < b)
    }

    #[inline(always)]
    pub fn gt(self, other: Self) -> M4 {
        self.test(other, |a, b| a > b)
    }

    /// `yes` where the mask is set, else `no`.
    #[inline(always)]
    pub fn select(mask: M4, yes: Self, no: Self) -> Self {
        let pick = |i: usize| if mask[i] { yes.0[i] } else { no.0[i] };
        F4([pick(0), pick(1), pick(2), pick(3)])
    }

    /// The smallest lane.
    #[inline(always)]
    pub fn least(self) -> f64 {
        let [a, b, c, d] = self.0;
        let pick = |x: f64, y: f64| if x < y { x } else { y };
        pick(pick(a, b), pick(c, d))
    }

    #[inline(always)]
    pub fn clamp01(self) -> Self {
        self.max(F4::splat(0.0)).min(F4::splat(1.0))
    }
}

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, other: F4) -> F4 {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}

lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        self.map(|a| -a)
    }
}

/// A bit per lane (lane i at bit i) where `offset` is shorter than `bound`.
///
/// With `AVX2` the comparison runs in AVX2 instructions: written lane-wise it became two-wide
/// code with the coordinates paired instead of the lanes (measured); inline it into code
/// compiled for AVX2 (see `collision::batch`). The same operations in the same order either
/// way, so the same bits.
///
/// # Safety
/// With `AVX2` the CPU must have AVX2; without it there is no requirement.
#[inline(always)]
pub unsafe fn shorter_mask<const AVX2: bool>(offset: V4, bound: F4) -> u32 {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: this function's own contract.
        return unsafe { avx2::shorter_mask(offset, bound) };
    }
    let slack = dot(offset, offset) - bound * bound;
    slack
        .0
        .iter()
        .enumerate()
        .fold(0, |mask, (lane, s)| mask | (u32::from(*s < 0.0) << lane))
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::{
        _CMP_LT_OQ, _mm256_add_pd, _mm256_cmp_pd, _mm256_loadu_pd, _mm256_movemask_pd,
        _mm256_mul_pd, _mm256_setzero_pd, _mm256_sub_pd,
    };

    use super::{F4, V4};

    /// [`super::shorter_mask`] in AVX2 instructions.
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[inline(always)]
    pub unsafe fn shorter_mask(offset: V4, bound: F4) -> u32 {
        // SAFETY: the loads read four f64 from arrays of four; the rest needs only AVX,
        // which the caller guarantees.
        unsafe {
            let load = |x: &F4| _mm256_loadu_pd(x.0.as_ptr());
            let [x, y, z] = offset.each_ref().map(load);
            let squared = _mm256_add_pd(
                _mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)),
                _mm256_mul_pd(z, z),
            );
            let b = load(&bound);
            let slack = _mm256_sub_pd(squared, _mm256_mul_pd(b, b));
            let shorter = _mm256_cmp_pd::<_CMP_LT_OQ>(slack, _mm256_setzero_pd());
            // Four sign bits: the cast keeps them.
            _mm256_movemask_pd(shorter) as u32
        }
    }
}

#[inline(always)]
pub fn add(a: V4, b: V4) -> V4 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub(a: V4, b: V4) -> V4 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub fn scale(a: V4, k: F4) -> V4 {
    [a[0] * k, a[1] * k, a[2] * k]
}

#[inline(always)]
pub fn dot(a: V4, b: V4) -> F4 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The same point in every lane.
#[inline(always)]
pub fn splat_point(p: [f64; 3]) -> V4 {
    p.map(F4::splat)
}

/// Rows of up to `width` values laid out [`LANES`] rows side by side: entry `[group * width +
/// column]` holds column `column` of rows `group * LANES ..`, zeros past a row's end and past
/// the last row. For tables a loop reads a group at a time (motion radii per cylinder or pair).
pub fn rows_side_by_side(rows: &[Vec<f64>], width: usize) -> Vec<F4> {
    let mut lanes = vec![F4::default(); rows.len().div_ceil(LANES) * width];
    for (index, row) in rows.iter().enumerate() {
        debug_assert!(row.len() <= width);
        for (column, value) in row.iter().enumerate() {
            lanes[(index / LANES) * width + column].0[index % LANES] = *value;
        }
    }
    lanes
}

/// A rigid transform per configuration: `rotation[row][column]` and the translation.
#[derive(Debug, Clone, Copy, Default)]
pub struct LanePose {
    pub rotation: [V4; 3],
    pub translation: V4,
}

impl LanePose {
    /// `pose` in every lane.
    pub fn splat(pose: &Pose) -> Self {
        let m = pose.rotation.matrix();
        LanePose {
            rotation: [0, 1, 2].map(|r| [0, 1, 2].map(|c| F4::splat(m[(r, c)]))),
            translation: splat_point(pose.translation.vector.into()),
        }
    }

    /// Column `c` of the rotation: the frame's axis `c` in the world.
    #[inline(always)]
    pub fn column(&self, c: usize) -> V4 {
        [
            self.rotation[0][c],
            self.rotation[1][c],
            self.rotation[2][c],
        ]
    }

    /// `self * (rotation, translation)`, written into `out` entry by entry (a returned pose
    /// was copied whole, 384 bytes per link: measured).
    #[inline(always)]
    fn then_into(&self, rotation: &[V4; 3], translation: V4, out: &mut LanePose) {
        for ((row, out_row), (t, out_t)) in self
            .rotation
            .iter()
            .zip(&mut out.rotation)
            .zip(self.translation.iter().zip(&mut out.translation))
        {
            for (c, entry) in out_row.iter_mut().enumerate() {
                *entry =
                    row[0] * rotation[0][c] + row[1] * rotation[1][c] + row[2] * rotation[2][c];
            }
            *out_t = *t + dot(*row, translation);
        }
    }
}

impl Robot {
    /// [`Robot::fk_into_with_twists`] of four configurations at once: `q[j]` holds joint j's
    /// angle in each lane, `frames` gets T_w_1 .. T_w_n. Equal to the one-at-a-time frames
    /// to rounding (the products are summed in another order). `base` is the robot's base
    /// pose in every lane ([`LanePose::splat`]), which the caller also needs for the cylinders
    /// on the base.
    #[inline(always)]
    pub(crate) fn fk_lanes(
        &self,
        base: &LanePose,
        twists: &[(f64, f64)],
        q: &[F4],
        frames: &mut [LanePose],
    ) {
        debug_assert_eq!(q.len(), self.links.len());
        // Two joints' lanes fill one call of the eight-lane sines.
        const JOINTS_PER_CALL: usize = trig::LANES / LANES;
        for first in (0..self.links.len()).step_by(JOINTS_PER_CALL) {
            let joints = first..(first + JOINTS_PER_CALL).min(self.links.len());
            let mut thetas = [0.0; trig::LANES];
            for (slot, joint) in thetas.chunks_exact_mut(LANES).zip(joints.clone()) {
                let angle = q[joint] + F4::splat(self.links[joint].offset);
                slot.copy_from_slice(&angle.0);
            }
            let (sines, cosines) = trig::sin_cos_lanes_inline(&thetas);
            for (i, joint) in joints.enumerate() {
                let lanes = i * LANES..(i + 1) * LANES;
                let st = F4(sines[lanes.clone()].try_into().expect("four lanes"));
                let ct = F4(cosines[lanes].try_into().expect("four lanes"));
                let (rotation, translation) =
                    self.link_lanes(&self.links[joint], twists[joint], st, ct);
                let (before, after) = frames.split_at_mut(joint);
                let parent = before.last().unwrap_or(base);
                parent.then_into(&rotation, translation, &mut after[0]);
            }
        }
    }

    /// The link transform `T(i-1,i)` (as `link_transform`) in lanes, from the joint angle's
    /// sines and cosines.
    #[inline(always)]
    fn link_lanes(&self, link: &Link, (sa, ca): (f64, f64), st: F4, ct: F4) -> ([V4; 3], V4) {
        let zero = F4::splat(0.0);
        let (sa4, ca4) = (F4::splat(sa), F4::splat(ca));
        match self.convention {
            Convention::Modified => (
                [
                    [ct, -st, zero],
                    [st * ca4, ct * ca4, -sa4],
                    [st * sa4, ct * sa4, ca4],
                ],
                splat_point([link.a, -sa * link.d, ca * link.d]),
            ),
            Convention::Standard => (
                [
                    [ct, -(st * ca4), st * sa4],
                    [st, ct * ca4, -(ct * sa4)],
                    [zero, sa4, ca4],
                ],
                [
                    F4::splat(link.a) * ct,
                    F4::splat(link.a) * st,
                    F4::splat(link.d),
                ],
            ),
        }
    }
}
