//! Minimum-jerk interpolation in closed form, O(n) time and memory.
//!
//! Each segment is a quintic in Hermite form: position, velocity and acceleration at both of
//! its knots. Positions are the waypoints, the end velocities and accelerations are given, and
//! the unknowns are (v_k, a_k) at the interior knots. Minimising ∫ jerk² over C2 functions
//! gives, by integration by parts, exactly two conditions per interior knot: jerk and snap are
//! continuous (C4). With the quintic's end jerk and snap written in terms of its Hermite data,
//! those conditions couple each knot only to its neighbours: a block-tridiagonal system with
//! 2x2 blocks, symmetric positive definite up to per-block row scaling (it is the Hessian of
//! ∫ jerk² in (v, a)), so block Thomas elimination without pivoting is stable.
//!
//! Scaling: the unknowns are made dimensionless per knot, `V = tau v`, `A = tau² a` with
//! `tau = min` of the adjacent durations, and the rows are multiplied by tau⁴ (snap) and tau³
//! (jerk). Every coefficient is then a ratio of durations, so uniform durations of 1e-3 s or
//! 1e3 s give the same matrix.

use nalgebra::{Matrix2, Vector2};

use super::{EndConditions, PiecewisePoly, TrajError, validate};

/// The minimum-jerk trajectory through `waypoints` with the given segment `durations`.
///
/// One quintic per segment, C4 at the interior waypoints; velocity and acceleration at both
/// ends are zero unless `ends` gives them (end jerk cannot be prescribed). Each joint is
/// independent; the system matrix depends only on the durations and is factored once.
pub fn min_jerk<W: AsRef<[f64]>>(
    waypoints: &[W],
    durations: &[f64],
    ends: &EndConditions,
) -> Result<PiecewisePoly, TrajError> {
    let dof = validate(waypoints, durations)?;
    let end = ends.resolve(dof, 2)?;
    let n = durations.len();
    let w = |k: usize, j: usize| waypoints[k].as_ref()[j];
    // Knot velocities and accelerations, [knot * dof + joint].
    let mut vel = vec![0.0; (n + 1) * dof];
    let mut acc = vec![0.0; (n + 1) * dof];
    vel[..dof].copy_from_slice(&end.start[0]);
    acc[..dof].copy_from_slice(&end.start[1]);
    vel[n * dof..].copy_from_slice(&end.end[0]);
    acc[n * dof..].copy_from_slice(&end.end[1]);
    if n >= 2 {
        solve_interior(durations, dof, &w, &mut vel, &mut acc)?;
    }
    let mut coeffs = Vec::with_capacity(n * dof * 6);
    for (i, &h) in durations.iter().enumerate() {
        for j in 0..dof {
            let (p0, d) = (w(i, j), w(i + 1, j) - w(i, j));
            let (v0, v1) = (h * vel[i * dof + j], h * vel[(i + 1) * dof + j]);
            let (a0, a1) = (h * h * acc[i * dof + j], h * h * acc[(i + 1) * dof + j]);
            coeffs.extend_from_slice(&[
                p0,
                v0,
                0.5 * a0,
                10.0 * d - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1,
                -15.0 * d + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1,
                6.0 * d - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1,
            ]);
        }
    }
    PiecewisePoly::from_normalised(durations.to_vec(), dof, 5, coeffs, "min-jerk solve")
}

/// Fills (vel, acc) at knots 1..n-1 from jerk and snap continuity there.
fn solve_interior(
    h: &[f64],
    dof: usize,
    w: &dyn Fn(usize, usize) -> f64,
    vel: &mut [f64],
    acc: &mut [f64],
) -> Result<(), TrajError> {
    let n = h.len();
    let tau: Vec<f64> = (0..=n)
        .map(|k| match k {
            0 => h[0],
            k if k == n => h[n - 1],
            k => h[k - 1].min(h[k]),
        })
        .collect();
    // Scaled (V, A) of a knot whose values are known.
    let known = |k: usize, j: usize| {
        Vector2::new(
            tau[k] * vel[k * dof + j],
            tau[k] * tau[k] * acc[k * dof + j],
        )
    };
    // Rows (snap, jerk) of interior knot k against (V, A) of knots k-1, k, k+1.
    let blocks = |k: usize| {
        let t = tau[k];
        let (rl, rr) = (t / h[k - 1], t / h[k]);
        let (gl, gr) = (t / tau[k - 1], t / tau[k + 1]);
        let lower = Matrix2::new(
            168.0 * rl.powi(3) * gl,
            24.0 * rl * rl * gl * gl,
            -24.0 * rl * rl * gl,
            -3.0 * rl * gl * gl,
        );
        let cross = 36.0 * (rr * rr - rl * rl);
        let diag = Matrix2::new(
            192.0 * (rl.powi(3) + rr.powi(3)),
            cross,
            cross,
            9.0 * (rl + rr),
        );
        let upper = Matrix2::new(
            168.0 * rr.powi(3) * gr,
            -24.0 * rr * rr * gr * gr,
            24.0 * rr * rr * gr,
            -3.0 * rr * gr * gr,
        );
        (lower, diag, upper, rl, rr)
    };
    let rhs = |k: usize, j: usize, rl: f64, rr: f64| {
        let (dl, dr) = (w(k, j) - w(k - 1, j), w(k + 1, j) - w(k, j));
        Vector2::new(
            360.0 * (dr * rr.powi(4) + dl * rl.powi(4)),
            60.0 * (dr * rr.powi(3) - dl * rl.powi(3)),
        )
    };
    // Forward elimination: knot k's block row becomes x_k + upper'_k x_{k+1} = d'_k.
    let m = n - 1;
    let mut upper_mod: Vec<Matrix2<f64>> = Vec::with_capacity(m);
    let mut d_mod: Vec<Vector2<f64>> = Vec::with_capacity(m * dof);
    for b in 0..m {
        let k = b + 1;
        let (lower, diag, upper, rl, rr) = blocks(k);
        let pivot = if b == 0 {
            diag
        } else {
            diag - lower * upper_mod[b - 1]
        };
        let inv = pivot
            .try_inverse()
            .filter(|m| m.iter().all(|x| x.is_finite()))
            .ok_or(TrajError::Numerical("min-jerk solve"))?;
        upper_mod.push(inv * upper);
        for j in 0..dof {
            let mut d = rhs(k, j, rl, rr);
            if b == 0 {
                d -= lower * known(0, j);
            } else {
                d -= lower * d_mod[(b - 1) * dof + j];
            }
            if k == n - 1 {
                d -= upper * known(n, j);
            }
            d_mod.push(inv * d);
        }
    }
    // Back substitution, unscaling into vel and acc.
    for b in (0..m).rev() {
        let k = b + 1;
        for j in 0..dof {
            let mut x = d_mod[b * dof + j];
            if b + 1 < m {
                x -= upper_mod[b] * d_mod[(b + 1) * dof + j];
                d_mod[b * dof + j] = x;
            }
            vel[k * dof + j] = x[0] / tau[k];
            acc[k * dof + j] = x[1] / (tau[k] * tau[k]);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::reference::{Reference, Rng, max_rel_diff, max_rel_jump};

    fn ends_from(start: &[Vec<f64>], end: &[Vec<f64>]) -> EndConditions {
        EndConditions {
            start_velocity: Some(start[0].clone()),
            start_acceleration: Some(start[1].clone()),
            end_velocity: Some(end[0].clone()),
            end_acceleration: Some(end[1].clone()),
            ..Default::default()
        }
    }

    #[test]
    fn matches_dense_kkt() {
        let mut rng = Rng::new(7);
        for n in 1..=6 {
            for with_ends in [false, true] {
                let dof = 3;
                let w = rng.vectors(n + 1, dof, -2.0, 2.0);
                let h: Vec<f64> = (0..n).map(|_| rng.uniform(0.3, 2.0)).collect();
                let (start, end) = if with_ends {
                    (
                        rng.vectors(2, dof, -1.0, 1.0),
                        rng.vectors(2, dof, -1.0, 1.0),
                    )
                } else {
                    (vec![vec![0.0; dof]; 2], vec![vec![0.0; dof]; 2])
                };
                let p = min_jerk(&w, &h, &ends_from(&start, &end)).expect("solvable");
                let r = Reference::solve(&w, &h, 3, &start, &end);
                let diff = max_rel_diff(&p, &r, 3);
                assert!(diff < 1e-9, "n = {n}, ends = {with_ends}: {diff:e}");
            }
        }
    }

    #[test]
    fn c4_at_waypoints_and_end_conditions_hold() {
        let mut rng = Rng::new(11);
        let w = rng.vectors(8, 4, -3.0, 3.0);
        let h: Vec<f64> = (0..7).map(|_| rng.uniform(0.1, 3.0)).collect();
        let ends = EndConditions {
            start_velocity: Some(vec![0.5, -1.0, 0.0, 2.0]),
            end_acceleration: Some(vec![1.0, 0.0, -3.0, 0.5]),
            ..Default::default()
        };
        let p = min_jerk(&w, &h, &ends).expect("solvable");
        assert!(max_rel_jump(&p, 4) < 1e-10);
        // Jerk's derivative (snap) is continuous but the 5th derivative is not, in general.
        assert!(max_rel_jump(&p, 5) > 1e-3);
        for (k, wk) in w.iter().enumerate() {
            let q = p.derivative(p.breaks()[k], 0);
            assert!(q.iter().zip(wk).all(|(a, b)| (a - b).abs() < 1e-12));
        }
        let (t0, t1) = (0.0, p.duration());
        assert_eq!(p.derivative(t0, 1), vec![0.5, -1.0, 0.0, 2.0]);
        assert!(p.derivative(t0, 2).iter().all(|a| a.abs() < 1e-12));
        assert!(p.derivative(t1, 1).iter().all(|v| v.abs() < 1e-12));
        let a1 = p.derivative(t1, 2);
        assert!(
            a1.iter()
                .zip([1.0, 0.0, -3.0, 0.5])
                .all(|(a, b)| (a - b).abs() < 1e-9)
        );
    }

    #[test]
    fn single_segment_is_the_classic_quintic() {
        let p = min_jerk(&[[0.0], [1.0]], &[2.0], &EndConditions::default()).expect("ok");
        for i in 0..=10 {
            let s: f64 = i as f64 / 10.0;
            let q = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
            assert!((p.derivative(2.0 * s, 0)[0] - q).abs() < 1e-14);
        }
        // Peak velocity 15/8 * distance / T.
        assert!((p.derivative(1.0, 1)[0] - 15.0 / 16.0).abs() < 1e-14);
    }

    #[test]
    fn scale_invariant_from_1e_minus_3_to_1e3() {
        let mut rng = Rng::new(3);
        let w = rng.vectors(30, 2, -1.0, 1.0);
        let h: Vec<f64> = (0..29).map(|_| rng.uniform(0.5, 1.5)).collect();
        let ends = EndConditions::default();
        let base = min_jerk(&w, &h, &ends).expect("ok");
        for k in [1e-3, 1e3] {
            let hk: Vec<f64> = h.iter().map(|x| x * k).collect();
            let p = min_jerk(&w, &hk, &ends).expect("ok");
            for i in 0..=500 {
                let t = base.duration() * i as f64 / 500.0;
                for m in 0..=3 {
                    let scale = k.powi(-(m as i32));
                    let a = p.derivative(t * k, m);
                    let b = base.derivative(t, m);
                    for (x, y) in a.iter().zip(&b) {
                        assert!(
                            (x / scale - y).abs() < 1e-9 * (1.0 + y.abs()),
                            "k {k} m {m}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn disparate_durations_stay_c4() {
        // Neighbouring durations 1e6 apart force huge excursions on the long pieces; the
        // continuity residuals must still be at rounding level relative to those magnitudes.
        let mut rng = Rng::new(5);
        let h = [1e-3, 1.0, 1e3, 1e-2, 5.0, 1e-3, 1e2];
        let w = rng.vectors(h.len() + 1, 2, -1.0, 1.0);
        let p = min_jerk(&w, &h, &EndConditions::default()).expect("ok");
        for m in 0..=4 {
            let scale = p.derivative_bound(m);
            for k in 1..h.len() {
                let l = p.piece_derivative(k - 1, h[k - 1], m);
                let r = p.piece_derivative(k, 0.0, m);
                for j in 0..2 {
                    let rel = (l[j] - r[j]).abs() / scale[j];
                    assert!(rel < 1e-9, "knot {k} order {m}: {rel:e}");
                }
            }
        }
    }

    #[test]
    fn long_chains_solve() {
        let mut rng = Rng::new(9);
        let w = rng.vectors(20_001, 6, -3.0, 3.0);
        let h = vec![0.05; 20_000];
        let p = min_jerk(&w, &h, &EndConditions::default()).expect("ok");
        assert_eq!(p.durations().len(), 20_000);
        assert!(max_rel_jump(&p, 4) < 1e-9);
    }
}
