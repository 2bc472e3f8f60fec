//! Sines and cosines of joint angles, eight at a time.
//!
//! Six libm `sin_cos` calls per check were a sixth of a balls-only search's time. Joint angles are small, so
//! a three-part Cody–Waite reduction by π/2 and Moshier's Cephes polynomials on [-π/4, π/4]
//! give results within 2 ulp of 1 of libm's, branch-free, so the compiler computes the lanes
//! side by side (four at once with AVX2, chosen at run time). Every lane is plain f64 add,
//! multiply and select, without fused multiply-adds, so the results are the same bit for bit
//! on every x86-64 machine, with or without AVX2, and the scalar [`sin_cos`] gives each lane's
//! result. Arguments beyond `REDUCIBLE` go to libm.

/// Angles computed together by [`sin_cos_lanes`].
pub(super) const LANES: usize = 8;

/// Largest |θ| the reduction keeps exact to rounding: the quadrant q stays below 2^20, and
/// q times the 33-bit first part of π/2 is exact.
const REDUCIBLE: f64 = 1.0e6;

const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5 · 2^52: adding it rounds to an integer (half to even), which then sits in the low bits.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// π/2 as the first 33 bits, the next 33 bits and the rest (fdlibm's split).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21;

/// Cephes' sin and cos polynomials in r² on [-π/4, π/4], highest degree first.
const SIN: [f64; 6] = [
    1.589_623_015_765_465_6e-10,
    -2.505_074_776_285_780_7e-8,
    2.755_731_362_138_572_2e-6,
    -1.984_126_982_958_954e-4,
    8.333_333_333_322_118e-3,
    -1.666_666_666_666_663e-1,
];
const COS: [f64; 6] = [
    -1.135_853_652_138_768_2e-11,
    2.087_570_084_197_473e-9,
    -2.755_731_417_929_674e-7,
    2.480_158_728_885_170_4e-5,
    -1.388_888_888_887_305_6e-3,
    4.166_666_666_666_659_5e-2,
];

/// `(sin θ, cos θ)`.
pub(super) fn sin_cos(theta: f64) -> (f64, f64) {
    if reducible(theta) {
        reduced_sin_cos(theta)
    } else {
        theta.sin_cos()
    }
}

/// [`sin_cos`] of each angle: the sines, then the cosines.
pub(super) fn sin_cos_lanes(thetas: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, the one feature the function is compiled for.
        return unsafe { lanes_avx2(thetas) };
    }
    sin_cos_lanes_inline(thetas)
}

/// [`sin_cos_lanes`] inlined into its caller, which chooses the instruction set (see
/// `collision::batch`).
#[inline(always)]
pub(super) fn sin_cos_lanes_inline(thetas: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    if !thetas.iter().all(|&t| reducible(t)) {
        return beyond_reduction(thetas);
    }
    lanes(thetas)
}

fn beyond_reduction(thetas: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let pairs = thetas.map(sin_cos);
    (pairs.map(|p| p.0), pairs.map(|p| p.1))
}

fn reducible(theta: f64) -> bool {
    theta.abs() <= REDUCIBLE
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn lanes_avx2(thetas: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    sin_cos_lanes_inline(thetas)
}

#[inline(always)]
fn lanes(thetas: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let mut sines = [0.0; LANES];
    let mut cosines = [0.0; LANES];
    for ((theta, s), c) in thetas.iter().zip(&mut sines).zip(&mut cosines) {
        (*s, *c) = reduced_sin_cos(*theta);
    }
    (sines, cosines)
}

/// The reduction and the polynomials, for |θ| ≤ `REDUCIBLE`; selects rather than branches.
#[inline(always)]
fn reduced_sin_cos(theta: f64) -> (f64, f64) {
    let shifted = theta * FRAC_2_PI + ROUND;
    let quadrant = shifted - ROUND;
    let bits = shifted.to_bits();
    let r = ((theta - quadrant * PIO2_1) - quadrant * PIO2_2) - quadrant * PIO2_2T;
    let r2 = r * r;
    let horner = |c: &[f64; 6]| c.iter().fold(0.0, |acc, &k| acc * r2 + k);
    let s = r + r * r2 * horner(&SIN);
    let c = 1.0 - 0.5 * r2 + r2 * r2 * horner(&COS);
    // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for q mod 4 = 0, 1, 2, 3.
    let (s, c) = if bits & 1 == 0 { (s, c) } else { (c, s) };
    let sin_sign = if bits & 2 == 0 { 1.0 } else { -1.0 };
    let cos_sign = if bits.wrapping_add(1) & 2 == 0 {
        1.0
    } else {
        -1.0
    };
    (sin_sign * s, cos_sign * c)
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::{LANES, lanes, sin_cos, sin_cos_lanes};

    /// Within 2 ulp of 1 (4.5e-16) of libm over several turns, at the quadrant boundaries and
    /// beyond the reduction's range; the lanes, with AVX2 or without, give the scalar results
    /// bit for bit.
    #[test]
    fn matches_libm_and_the_lanes_match_the_scalar() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let quarter = std::f64::consts::FRAC_PI_4;
        let boundaries = (-40..=40).flat_map(|k| {
            let x = f64::from(k) * quarter;
            [x, x.next_up(), x.next_down()]
        });
        let random = (0..200_000).map(|_| rng.random_range(-30.0..30.0));
        let angles: Vec<f64> = boundaries.chain(random).chain([0.0, -0.0]).collect();
        for chunk in angles.chunks_exact(LANES) {
            let thetas: [f64; LANES] = chunk.try_into().unwrap();
            let (sines, cosines) = sin_cos_lanes(&thetas);
            assert_eq!((sines, cosines), lanes(&thetas));
            for ((theta, s), c) in thetas.iter().zip(sines).zip(cosines) {
                let (want_s, want_c) = theta.sin_cos();
                assert!(
                    (s - want_s).abs() <= 4.5e-16,
                    "sin {theta}: {s} vs {want_s}"
                );
                assert!(
                    (c - want_c).abs() <= 4.5e-16,
                    "cos {theta}: {c} vs {want_c}"
                );
                assert_eq!(sin_cos(*theta), (s, c));
            }
        }
        let far = [3.0e6, -7.5e8, f64::NAN, 1.0, 2.0, 3.0, 4.0, 5.0];
        let (sines, cosines) = sin_cos_lanes(&far);
        assert_eq!((sines[0], cosines[0]), 3.0e6f64.sin_cos());
        assert_eq!((sines[1], cosines[1]), (-7.5e8f64).sin_cos());
        assert!(sines[2].is_nan() && cosines[2].is_nan());
        assert_eq!(sines[3], sin_cos(1.0).0);
    }
}
