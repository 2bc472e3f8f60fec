//! Interpolating clamped B-splines with knots at the waypoint times.
//!
//! The curve passes through waypoint i at `t_i` (the cumulative durations) and meets a given
//! velocity and acceleration (zero by default) at both ends:
//!
//! - [`BSplineDegree::Cubic`]: C2. A cubic with knots only at the `t_i` has just enough freedom
//!   for positions plus end velocities, so one extra knot is placed in the middle of the first
//!   and of the last segment; that buys the two end accelerations. Those two segments then
//!   consist of two polynomial pieces each.
//! - [`BSplineDegree::Quintic`]: C4, no extra knots. This is the same curve as
//!   [`min_jerk`](super::min_jerk) (the quintic spline interpolant minimises ∫ jerk²), built
//!   independently; the tests use it as a cross-check.
//!
//! The interpolation system (collocation matrix) is banded, bandwidth <= degree, and solved by
//! banded elimination without pivoting, as in de Boor's SPLINT: collocation matrices of
//! B-splines at sites satisfying the Schoenberg-Whitney conditions are totally positive.

use super::{EndConditions, PiecewisePoly, TrajError, validate};

/// Degree of an interpolating [`BSpline`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BSplineDegree {
    /// C2, with one extra knot in the first and last segment.
    Cubic,
    /// C4; identical to the minimum-jerk trajectory.
    Quintic,
}

/// A clamped B-spline trajectory of `dof` joints.
#[derive(Clone, Debug, PartialEq)]
pub struct BSpline {
    degree: usize,
    dof: usize,
    knots: Vec<f64>,
    /// `control[point * dof + joint]`.
    control: Vec<f64>,
}

impl BSpline {
    /// The B-spline through `waypoints` at the cumulative `durations`, with end velocity and
    /// acceleration from `ends` (zero by default; end jerk is not supported).
    pub fn interpolate<W: AsRef<[f64]>>(
        waypoints: &[W],
        durations: &[f64],
        ends: &EndConditions,
        degree: BSplineDegree,
    ) -> Result<Self, TrajError> {
        let dof = validate(waypoints, durations)?;
        let end = ends.resolve(dof, 2)?;
        let p = match degree {
            BSplineDegree::Cubic => 3,
            BSplineDegree::Quintic => 5,
        };
        let n = durations.len();
        let mut times = Vec::with_capacity(n + 1);
        times.push(0.0);
        for (i, h) in durations.iter().enumerate() {
            times.push(times[i] + h);
        }
        let (t0, tn) = (0.0, times[n]);
        let mut knots = vec![t0; p + 1];
        let mut interior: Vec<f64> = times[1..n].to_vec();
        if p == 3 {
            // One extra knot at each end for the end accelerations (thirds if n = 1, so that
            // the two do not coincide).
            let (first, last) = if n == 1 {
                (durations[0] / 3.0, 2.0 * durations[0] / 3.0)
            } else {
                (0.5 * durations[0], tn - 0.5 * durations[n - 1])
            };
            interior.insert(0, first);
            interior.push(last);
        }
        knots.extend(interior);
        knots.extend(std::iter::repeat_n(tn, p + 1));
        let nc = knots.len() - p - 1;
        // Conditions sorted by site: at t0 orders 0, 1, 2; positions; at tn orders 2, 1, 0.
        let mut rows: Vec<(f64, usize, Vec<f64>)> = Vec::with_capacity(nc);
        rows.push((t0, 0, waypoints[0].as_ref().to_vec()));
        rows.push((t0, 1, end.start[0].clone()));
        rows.push((t0, 2, end.start[1].clone()));
        for (k, &t) in times.iter().enumerate().take(n).skip(1) {
            rows.push((t, 0, waypoints[k].as_ref().to_vec()));
        }
        rows.push((tn, 2, end.end[1].clone()));
        rows.push((tn, 1, end.end[0].clone()));
        rows.push((tn, 0, waypoints[n].as_ref().to_vec()));
        debug_assert_eq!(rows.len(), nc);
        let mut spline = BSpline {
            degree: p,
            dof,
            knots,
            control: Vec::new(),
        };
        let mut band = Band::new(nc, p);
        let mut rhs = Vec::with_capacity(nc * dof);
        for (r, (site, order, values)) in rows.into_iter().enumerate() {
            let span = spline.span(site);
            let ders = basis_derivatives(&spline.knots, p, span, site, order);
            for (l, v) in ders[order].iter().enumerate() {
                band.set(r, span - p + l, *v);
            }
            rhs.extend(values);
        }
        band.solve(&mut rhs, dof)?;
        spline.control = rhs;
        Ok(spline)
    }

    /// The knot vector (clamped: the end times repeated degree + 1 times).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The control points, each with one value per joint.
    pub fn control_points(&self) -> impl Iterator<Item = &[f64]> {
        self.control.chunks(self.dof)
    }

    /// Index i of the knot span `[u_i, u_{i+1})` holding t (the last non-empty one at the end).
    fn span(&self, t: f64) -> usize {
        let p = self.degree;
        let nc = self.knots.len() - p - 1;
        p + self.knots[p + 1..nc].partition_point(|&u| u <= t)
    }

    /// The `order`-th time derivative of every joint at t (clamped to the knot range).
    pub fn derivative(&self, t: f64, order: usize) -> Vec<f64> {
        let p = self.degree;
        let t = t.clamp(self.knots[0], self.knots[self.knots.len() - 1]);
        let mut out = vec![0.0; self.dof];
        if order > p {
            return out;
        }
        let span = self.span(t);
        let ders = basis_derivatives(&self.knots, p, span, t, order);
        for (l, b) in ders[order].iter().enumerate() {
            let cp = &self.control[(span - p + l) * self.dof..][..self.dof];
            for (o, c) in out.iter_mut().zip(cp) {
                *o += b * c;
            }
        }
        out
    }

    /// The same curve as a [`PiecewisePoly`], one piece per non-empty knot span.
    pub fn to_piecewise(&self) -> Result<PiecewisePoly, TrajError> {
        let p = self.degree;
        let mut durations = Vec::new();
        let mut coeffs = Vec::new();
        for i in p..self.knots.len() - p - 1 {
            let (u0, u1) = (self.knots[i], self.knots[i + 1]);
            if u1 <= u0 {
                continue;
            }
            let h = u1 - u0;
            durations.push(h);
            // Taylor coefficients at the span start on normalised time: q^(m) h^m / m!.
            let ders = basis_derivatives(&self.knots, p, i, u0, p);
            for j in 0..self.dof {
                let mut scale = 1.0;
                for (m, row) in ders.iter().enumerate() {
                    if m > 0 {
                        scale *= h / m as f64;
                    }
                    let d: f64 = row
                        .iter()
                        .enumerate()
                        .map(|(l, b)| b * self.control[(i - p + l) * self.dof + j])
                        .sum();
                    coeffs.push(d * scale);
                }
            }
        }
        PiecewisePoly::from_normalised(durations, self.dof, p, coeffs, "B-spline conversion")
    }
}

/// Derivatives 0..=order of the p + 1 basis functions non-zero on span i, at t
/// (`ders[k][l]` is the k-th derivative of `N_{i-p+l}`; The NURBS Book, algorithm A2.3).
fn basis_derivatives(u: &[f64], p: usize, i: usize, t: f64, order: usize) -> Vec<Vec<f64>> {
    let mut ndu = vec![vec![0.0; p + 1]; p + 1];
    let mut left = vec![0.0; p + 1];
    let mut right = vec![0.0; p + 1];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = t - u[i + 1 - j];
        right[j] = u[i + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    let mut ders = vec![vec![0.0; p + 1]; order + 1];
    for (j, d) in ders[0].iter_mut().enumerate() {
        *d = ndu[j][p];
    }
    let (p_i, order_i) = (p as isize, order as isize);
    let mut a = vec![vec![0.0; p + 1]; 2];
    for r in 0..=p_i {
        let (mut s1, mut s2) = (0, 1);
        a[0][0] = 1.0;
        for k in 1..=order_i {
            let mut d = 0.0;
            let (rk, pk) = (r - k, p_i - k);
            if r >= k {
                a[s2][0] = a[s1][0] / ndu[(pk + 1) as usize][rk as usize];
                d = a[s2][0] * ndu[rk as usize][pk as usize];
            }
            let j1 = if rk >= -1 { 1 } else { -rk };
            let j2 = if r - 1 <= pk { k - 1 } else { p_i - r };
            for j in j1..=j2 {
                let (ju, rkj) = (j as usize, (rk + j) as usize);
                a[s2][ju] = (a[s1][ju] - a[s1][ju - 1]) / ndu[(pk + 1) as usize][rkj];
                d += a[s2][ju] * ndu[rkj][pk as usize];
            }
            if r <= pk {
                let ku = k as usize;
                a[s2][ku] = -a[s1][ku - 1] / ndu[(pk + 1) as usize][r as usize];
                d += a[s2][ku] * ndu[r as usize][pk as usize];
            }
            ders[k as usize][r as usize] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = p as f64;
    for (k, row) in ders.iter_mut().enumerate().skip(1) {
        for d in row.iter_mut() {
            *d *= factor;
        }
        factor *= (p - k) as f64;
    }
    ders
}

/// A square band matrix with `w` diagonals on each side of the main one.
struct Band {
    n: usize,
    w: usize,
    /// `a[r * (2w + 1) + (c + w - r)]` holds entry (r, c).
    a: Vec<f64>,
}

impl Band {
    fn new(n: usize, w: usize) -> Self {
        Self {
            n,
            w,
            a: vec![0.0; n * (2 * w + 1)],
        }
    }

    fn idx(&self, r: usize, c: usize) -> usize {
        debug_assert!(
            c + self.w >= r && c <= r + self.w,
            "({r}, {c}) outside the band"
        );
        r * (2 * self.w + 1) + (c + self.w - r)
    }

    fn set(&mut self, r: usize, c: usize, v: f64) {
        let i = self.idx(r, c);
        self.a[i] = v;
    }

    /// Solves in place for `k` right-hand sides stored row-major (`rhs[row * k + col]`),
    /// by Gaussian elimination without pivoting (no fill outside the band).
    fn solve(&mut self, rhs: &mut [f64], k: usize) -> Result<(), TrajError> {
        let (n, w) = (self.n, self.w);
        for col in 0..n {
            let pivot = self.a[self.idx(col, col)];
            if !(pivot.is_finite() && pivot.abs() > 1e-300) {
                return Err(TrajError::Numerical("B-spline interpolation"));
            }
            for r in col + 1..(col + w + 1).min(n) {
                let f = self.a[self.idx(r, col)] / pivot;
                if f == 0.0 {
                    continue;
                }
                for c in col..(col + w + 1).min(n) {
                    let v = self.a[self.idx(col, c)];
                    let i = self.idx(r, c);
                    self.a[i] -= f * v;
                }
                for j in 0..k {
                    rhs[r * k + j] -= f * rhs[col * k + j];
                }
            }
        }
        for r in (0..n).rev() {
            for j in 0..k {
                let mut x = rhs[r * k + j];
                for c in r + 1..(r + w + 1).min(n) {
                    x -= self.a[self.idx(r, c)] * rhs[c * k + j];
                }
                rhs[r * k + j] = x / self.a[self.idx(r, r)];
            }
        }
        if rhs.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(TrajError::Numerical("B-spline interpolation"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::min_jerk;
    use crate::traj::reference::{Rng, max_rel_jump};

    fn problem(seed: u64, n: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
        let mut rng = Rng::new(seed);
        let w = rng.vectors(n + 1, 3, -2.0, 2.0);
        let h = (0..n).map(|_| rng.uniform(0.2, 2.0)).collect();
        (w, h)
    }

    #[test]
    fn passes_through_waypoints_at_knot_times_and_ends_at_rest() {
        for n in [1, 2, 3, 7] {
            let (w, h) = problem(n as u64, n);
            for degree in [BSplineDegree::Cubic, BSplineDegree::Quintic] {
                let s =
                    BSpline::interpolate(&w, &h, &EndConditions::default(), degree).expect("ok");
                let pp = s.to_piecewise().expect("ok");
                let mut t = 0.0;
                for (k, wk) in w.iter().enumerate() {
                    for q in [s.derivative(t, 0), pp.derivative(t, 0)] {
                        assert!(q.iter().zip(wk).all(|(a, b)| (a - b).abs() < 1e-10));
                    }
                    t += h.get(k).copied().unwrap_or(0.0);
                }
                for t in [0.0, pp.duration()] {
                    for m in [1, 2] {
                        assert!(s.derivative(t, m).iter().all(|v| v.abs() < 1e-9));
                        assert!(pp.derivative(t, m).iter().all(|v| v.abs() < 1e-9));
                    }
                }
                let order = if degree == BSplineDegree::Cubic { 2 } else { 4 };
                assert!(max_rel_jump(&pp, order) < 1e-10, "{degree:?} n = {n}");
            }
        }
    }

    #[test]
    fn piecewise_form_matches_de_boor() {
        let (w, h) = problem(5, 6);
        let ends = EndConditions {
            start_velocity: Some(vec![1.0, -0.5, 0.2]),
            end_acceleration: Some(vec![0.3, 0.0, -1.0]),
            ..Default::default()
        };
        let s = BSpline::interpolate(&w, &h, &ends, BSplineDegree::Cubic).expect("ok");
        let pp = s.to_piecewise().expect("ok");
        assert_eq!(pp.durations().len(), 8, "two extra knots");
        assert_eq!(s.control_points().count(), 11);
        for i in 0..=997 {
            let t = pp.duration() * i as f64 / 997.0;
            for m in 0..=3 {
                let (a, b) = (s.derivative(t, m), pp.derivative(t, m));
                for (x, y) in a.iter().zip(&b) {
                    assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "t {t} m {m}");
                }
            }
        }
        assert!((pp.derivative(0.0, 1)[0] - 1.0).abs() < 1e-10);
        assert!((pp.derivative(pp.duration(), 2)[2] + 1.0).abs() < 1e-9);
    }

    #[test]
    fn quintic_equals_min_jerk() {
        let (w, h) = problem(12, 5);
        let ends = EndConditions {
            end_velocity: Some(vec![0.4, 0.0, -0.7]),
            ..Default::default()
        };
        let s = BSpline::interpolate(&w, &h, &ends, BSplineDegree::Quintic).expect("ok");
        let pp = s.to_piecewise().expect("ok");
        let mj = min_jerk(&w, &h, &ends).expect("ok");
        assert_eq!(pp.durations().len(), mj.durations().len());
        for i in 0..=1000 {
            let t = mj.duration() * i as f64 / 1000.0;
            for m in 0..=3 {
                let (a, b) = (pp.derivative(t, m), mj.derivative(t, m));
                for (x, y) in a.iter().zip(&b) {
                    assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "t {t} m {m}");
                }
            }
        }
    }
}
