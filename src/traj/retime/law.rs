//! Time laws u(t) and the exact retimed trajectory q(u(t)) they give.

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
/// degree) and the time law itself as a one-joint trajectory u(t).
pub(super) fn assemble(
    curve: &PiecewisePoly,
    pieces: &[LawPiece],
) -> Result<(PiecewisePoly, PiecewisePoly), TrajError> {
    let dof = curve.dof();
    let law_degree = pieces[0].s.len() - 1;
    let degree = curve.degree() * law_degree;
    let mut coeffs = Vec::with_capacity(pieces.len() * dof * (degree + 1));
    let mut law = Vec::with_capacity(pieces.len() * (law_degree + 1));
    let (mut acc, mut next) = (Vec::new(), Vec::new());
    for p in pieces {
        for joint in 0..dof {
            compose_into(
                curve.piece_coeffs(p.piece, joint),
                &p.s,
                &mut acc,
                &mut next,
            );
            coeffs.extend_from_slice(&acc);
        }
        law.extend_from_slice(&p.u);
    }
    let durations: Vec<f64> = pieces.iter().map(|p| p.duration).collect();
    let trajectory =
        PiecewisePoly::from_normalised(durations.clone(), dof, degree, coeffs, "retiming")?;
    let time_law = PiecewisePoly::from_normalised(durations, 1, law_degree, law, "retiming")?;
    Ok((trajectory, time_law))
}
