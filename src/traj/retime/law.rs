//! Time laws u(t) and the exact retimed trajectory q(u(t)) they give.

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

use super::super::{PiecewisePoly, TrajError};
use super::compose::compose_into;
use super::grid::Grid;

/// One piece of a time law: over `duration` seconds, normalised time σ in [0, 1], the curve's
/// piece `piece` is at normalised time `s(σ)` and the path parameter is `u(σ)` (polynomials
/// of one degree, monomial coefficients).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct LawPiece {
    pub duration: f64,
    pub piece: usize,
    pub s: Vec<f64>,
    pub u: Vec<f64>,
}

/// The law with constant ü on each grid interval through x = u̇² at the grid points, and the
/// time of every grid point. Stationary intervals take no time and give no piece.
pub(super) fn quadratic_law(
    grid: &Grid,
    x: &[f64],
) -> Result<(Vec<LawPiece>, Vec<f64>), TrajError> {
    let mut pieces = Vec::with_capacity(grid.intervals.len());
    let mut times = Vec::with_capacity(x.len());
    let mut t = 0.0;
    times.push(t);
    for (i, iv) in grid.intervals.iter().enumerate() {
        if !iv.stationary {
            let (r0, r1) = (x[i].sqrt(), x[i + 1].sqrt());
            if r0 + r1 <= 0.0 || (r0 + r1).is_nan() {
                return Err(TrajError::Numerical("retiming (the path speed stays zero)"));
            }
            // u(σ) = u_i + Δ (α σ + β σ²): starts at speed √x_i, ends at √x_{i+1}.
            let duration = 2.0 * iv.len / (r0 + r1);
            let alpha = 2.0 * r0 / (r0 + r1);
            let beta = 1.0 - alpha;
            let ds = iv.s1 - iv.s0;
            pieces.push(LawPiece {
                duration,
                piece: iv.piece,
                s: vec![iv.s0, ds * alpha, ds * beta],
                u: vec![grid.u[i], iv.len * alpha, iv.len * beta],
            });
            t += duration;
        }
        times.push(t);
    }
    Ok((pieces, times))
}

/// The retimed trajectory (each curve piece composed with s(σ): degree = curve degree × law
/// degree) and the time law itself as a one-joint trajectory u(t). With `ends_at_rest` (the
/// curve is at rest at its end and the path stops there) the last piece's first three
/// derivatives at its end are pinned to 0, see [`pin_rest`].
pub(super) fn assemble(
    curve: &PiecewisePoly,
    pieces: &[LawPiece],
    ends_at_rest: bool,
) -> Result<(PiecewisePoly, PiecewisePoly), TrajError> {
    let dof = curve.dof();
    let law_degree = pieces[0].s.len() - 1;
    let degree = curve.degree() * law_degree;
    // Pieces are independent: composed in parallel, each into its own place.
    let width = degree + 1;
    let mut coeffs = vec![0.0; pieces.len() * dof * width];
    let last = pieces.len() - 1;
    coeffs
        .par_chunks_mut(dof * width)
        .zip(pieces)
        .enumerate()
        .for_each_init(Vec::new, |acc, (k, (piece_coeffs, p))| {
            for (joint, joint_coeffs) in piece_coeffs.chunks_exact_mut(width).enumerate() {
                compose_into(curve.piece_coeffs(p.piece, joint), &p.s, acc);
                if ends_at_rest && k == last {
                    pin_rest(acc);
                }
                joint_coeffs.copy_from_slice(acc);
            }
        });
    let law: Vec<f64> = pieces.iter().flat_map(|p| p.u.iter().copied()).collect();
    let durations: Vec<f64> = pieces.iter().map(|p| p.duration).collect();
    let trajectory =
        PiecewisePoly::from_normalised(durations.clone(), dof, degree, coeffs, "retiming")?;
    let time_law = PiecewisePoly::from_normalised(durations, 1, law_degree, law, "retiming")?;
    Ok((trajectory, time_law))
}

/// Makes the first three derivatives of `p` (monomial, normalised time) exactly 0 at σ = 1
/// by correcting its three highest coefficients.
///
/// Where the curve ends at rest, q'(u_end) is 0 only up to the rounding of the curve's own
/// evaluation (~1e-15), and the last grid interval, graded towards the rest, is so short
/// (~1e-7 s) that ü = w there is huge: q̈ = q' w at the end came out ~1e-5 rad/s² instead of
/// 0. The true derivatives are 0 (the curve's velocity and acceleration vanish and the path
/// stops), and the correction changes the piece by rounding amounts only.
fn pin_rest(p: &mut [f64]) {
    let d = p.len() - 1;
    if d < 3 {
        return;
    }
    // Row m: the m-th derivative at 1 is Σ k (k-1)..(k-m+1) c_k.
    let falling = |k: usize, m: usize| (0..m).map(|i| (k - i) as f64).product::<f64>();
    let residual = |p: &[f64], m: usize| (m..=d).map(|k| falling(k, m) * p[k]).sum::<f64>();
    let columns = [d - 2, d - 1, d];
    let matrix = Matrix3::from_fn(|m, c| falling(columns[c], m + 1));
    let rhs = Vector3::from_fn(|m, _| -residual(p, m + 1));
    if let Some(delta) = matrix.lu().solve(&rhs) {
        for (c, k) in columns.into_iter().enumerate() {
            p[k] += delta[c];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pinning_a_rest_zeroes_the_end_derivatives_and_keeps_the_values() {
        // 2 + (1 - σ)⁴, at rest at σ = 1 up to the third derivative, with a rounding-sized
        // error in the linear term.
        let mut p = vec![3.0, -4.0 + 1e-15, 6.0, -4.0, 1.0];
        let before = p.clone();
        pin_rest(&mut p);
        let derivative = |m: usize| -> f64 {
            (m..p.len())
                .map(|k| (0..m).map(|i| (k - i) as f64).product::<f64>() * p[k])
                .sum()
        };
        for m in 1..=3 {
            assert!(
                derivative(m).abs() < 1e-15,
                "derivative {m}: {}",
                derivative(m)
            );
        }
        let value = |p: &[f64], s: f64| p.iter().rev().fold(0.0, |a, c| a * s + c);
        for i in 0..=10 {
            let s = i as f64 / 10.0;
            assert!((value(&p, s) - value(&before, s)).abs() < 1e-14);
        }
    }
}
