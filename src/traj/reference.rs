//! Test-only reference solutions: the minimum-∫(d^r q/dt^r)² interpolant by a dense KKT solve
//! over monomial coefficients in local time, independent of the production formulations.

use nalgebra::{DMatrix, DVector};

use super::PiecewisePoly;

/// A small deterministic generator (xorshift64*), so tests need no extra crates.
pub(super) struct Rng(u64);

impl Rng {
    pub(super) fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Uniform in [lo, hi).
    pub(super) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }

    /// `rows` vectors of `dof` values uniform in [lo, hi).
    pub(super) fn vectors(&mut self, rows: usize, dof: usize, lo: f64, hi: f64) -> Vec<Vec<f64>> {
        (0..rows)
            .map(|_| (0..dof).map(|_| self.uniform(lo, hi)).collect())
            .collect()
    }
}

/// Piecewise monomials `sum_k c_k tau^k` on local time tau in [0, h_i].
pub(super) struct Reference {
    durations: Vec<f64>,
    /// `coeffs[piece][joint][k]`.
    coeffs: Vec<Vec<Vec<f64>>>,
}

fn falling(k: usize, m: usize) -> f64 {
    ((k + 1 - m)..=k).map(|f| f as f64).product()
}

impl Reference {
    /// Minimises `sum_i ∫ (d^r q / dt^r)^2` over degree 2r-1 pieces subject to the waypoint
    /// positions, C1..C(r-1) continuity and end derivatives 1..r-1 (`start[m-1]`, `end[m-1]`).
    pub(super) fn solve(
        waypoints: &[Vec<f64>],
        durations: &[f64],
        r: usize,
        start: &[Vec<f64>],
        end: &[Vec<f64>],
    ) -> Self {
        let n = durations.len();
        let nc = 2 * r;
        let nv = n * nc;
        let mut hess = DMatrix::zeros(nv, nv);
        for (i, &h) in durations.iter().enumerate() {
            for k in r..nc {
                for l in r..nc {
                    let p = (k + l + 1 - 2 * r) as i32;
                    hess[(i * nc + k, i * nc + l)] =
                        2.0 * falling(k, r) * falling(l, r) * h.powi(p) / p as f64;
                }
            }
        }
        // Rows of the constraint matrix: (coefficients, index into the per-joint rhs list).
        let mut rows: Vec<Vec<(usize, f64)>> = Vec::new();
        let deriv_row = |i: usize, tau: f64, m: usize, sign: f64| -> Vec<(usize, f64)> {
            (m..nc)
                .map(|k| (i * nc + k, sign * falling(k, m) * tau.powi((k - m) as i32)))
                .collect()
        };
        for (i, &h) in durations.iter().enumerate() {
            rows.push(deriv_row(i, 0.0, 0, 1.0));
            rows.push(deriv_row(i, h, 0, 1.0));
        }
        for (i, &h) in durations.iter().enumerate().take(n - 1) {
            for m in 1..r {
                let mut row = deriv_row(i, h, m, 1.0);
                row.extend(deriv_row(i + 1, 0.0, m, -1.0));
                rows.push(row);
            }
        }
        for m in 1..r {
            rows.push(deriv_row(0, 0.0, m, 1.0));
            rows.push(deriv_row(n - 1, durations[n - 1], m, 1.0));
        }
        let nr = rows.len();
        let mut kkt = DMatrix::zeros(nv + nr, nv + nr);
        kkt.view_mut((0, 0), (nv, nv)).copy_from(&hess);
        for (ri, row) in rows.iter().enumerate() {
            for &(c, v) in row {
                kkt[(nv + ri, c)] += v;
                kkt[(c, nv + ri)] += v;
            }
        }
        let lu = kkt.lu();
        let dof = waypoints[0].len();
        let mut coeffs = vec![vec![vec![0.0; nc]; dof]; n];
        for j in 0..dof {
            let mut rhs = DVector::zeros(nv + nr);
            let mut ri = nv;
            for i in 0..n {
                rhs[ri] = waypoints[i][j];
                rhs[ri + 1] = waypoints[i + 1][j];
                ri += 2;
            }
            ri += (n - 1) * (r - 1);
            for m in 1..r {
                rhs[ri] = start[m - 1][j];
                rhs[ri + 1] = end[m - 1][j];
                ri += 2;
            }
            let x = lu.solve(&rhs).expect("KKT matrix is non-singular");
            for (i, piece) in coeffs.iter_mut().enumerate() {
                piece[j].copy_from_slice(x.rows(i * nc, nc).as_slice());
            }
        }
        Self {
            durations: durations.to_vec(),
            coeffs,
        }
    }

    /// The m-th derivative of every joint at t in [0, T].
    pub(super) fn eval(&self, t: f64, m: usize) -> Vec<f64> {
        let mut i = 0;
        let mut t0 = 0.0;
        while i + 1 < self.durations.len() && t >= t0 + self.durations[i] {
            t0 += self.durations[i];
            i += 1;
        }
        let tau = t - t0;
        self.coeffs[i]
            .iter()
            .map(|c| {
                (m..c.len())
                    .map(|k| c[k] * falling(k, m) * tau.powi((k - m) as i32))
                    .sum()
            })
            .collect()
    }
}

/// Largest relative difference between `p` and `r` in derivatives 0..=max_order at 2000 times;
/// each order is compared relative to the largest magnitude it reaches.
pub(super) fn max_rel_diff(p: &PiecewisePoly, r: &Reference, max_order: usize) -> f64 {
    let times: Vec<f64> = (0..=2000)
        .map(|i| p.duration() * i as f64 / 2000.0)
        .collect();
    (0..=max_order)
        .map(|m| {
            let a: Vec<Vec<f64>> = times.iter().map(|&t| p.derivative(t, m)).collect();
            let b: Vec<Vec<f64>> = times.iter().map(|&t| r.eval(t, m)).collect();
            let scale = b
                .iter()
                .flatten()
                .fold(0.0_f64, |s, v| s.max(v.abs()))
                .max(1e-300);
            a.iter()
                .flatten()
                .zip(b.iter().flatten())
                .fold(0.0_f64, |d, (x, y)| d.max((x - y).abs() / scale))
        })
        .fold(0.0, f64::max)
}

/// Largest jump of derivatives 0..=max_order across the interior breaks of `p`, each order
/// relative to the largest magnitude it reaches at the breaks.
pub(super) fn max_rel_jump(p: &PiecewisePoly, max_order: usize) -> f64 {
    let h = p.durations();
    (0..=max_order)
        .map(|m| {
            let limits: Vec<(Vec<f64>, Vec<f64>)> = (0..h.len() - 1)
                .map(|i| {
                    (
                        p.piece_derivative(i, h[i], m),
                        p.piece_derivative(i + 1, 0.0, m),
                    )
                })
                .collect();
            let scale = limits
                .iter()
                .flat_map(|(l, r)| l.iter().chain(r))
                .fold(0.0_f64, |s, v| s.max(v.abs()))
                .max(1e-300);
            limits
                .iter()
                .flat_map(|(l, r)| l.iter().zip(r))
                .fold(0.0_f64, |d, (a, b)| d.max((a - b).abs() / scale))
        })
        .fold(0.0, f64::max)
}
