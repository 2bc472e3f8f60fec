//! Minimum-snap interpolation as a QP solved by clarabel, with optional joint limits that are
//! guaranteed everywhere, not only at samples.
//!
//! Formulation, per joint: each segment i is a degree-7 Bézier curve on normalised time
//! `s = (t - t_i) / h_i`, and the QP variables are its 8 control points `b_i0..b_i7`
//! (position units whatever the durations, which keeps the problem well scaled).
//!
//! - Cost: `∫ snap² dt = (840² / h_i⁷) ∫_0^1 (sum_j Δ⁴b_ij B_j³(s))² ds`, a quadratic form in
//!   the fourth differences with the Gram matrix of the cubic Bernstein basis. Every piece is
//!   weighted by `(h_max / h_i)⁷` instead of `840² / h_i⁷` (the same minimiser).
//! - Equalities: `b_i0 = w_i`, `b_i7 = w_{i+1}`; continuity of derivatives 1..3 at interior
//!   waypoints; velocity, acceleration and jerk at both ends. Continuity only up to the 3rd
//!   derivative is imposed on purpose: that makes the admissible set exactly the piecewise
//!   septics in H⁴ (the functions with finite ∫ snap²), and integrating by parts shows that the
//!   minimiser over that set also has continuous 4th, 5th and 6th derivatives at each interior
//!   waypoint (the natural conditions). Imposing C6 explicitly would leave no freedom at all
//!   (8n equations for 8n unknowns) and make any active limit infeasible.
//! - Limits (optional): the curve restricted to any interval is a Bézier curve of the same
//!   degree whose control points are linear in the `b_ij`; its velocity and acceleration are
//!   Bézier curves with control points `7 Δc / len` and `42 Δ²c / len²`. By the convex-hull
//!   property, bounding those control points bounds the curve and its derivatives on the whole
//!   interval. Each piece is split into `subdivisions` equal sub-intervals to make this
//!   sufficient condition less conservative (the gap shrinks as 1/subdivisions²). So a solved
//!   QP satisfies the limits everywhere; "infeasible" means that no trajectory with these
//!   durations passes the control-point test, which is slightly stricter than the limits.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use rayon::prelude::*;

use super::{EndConditions, PiecewisePoly, TrajError, bernstein, check_finite, check_positive};

const DEG: usize = 7;
const NC: usize = DEG + 1;
/// Upper bound on `subdivisions`, to bound the QP size.
const MAX_SUBDIVISIONS: usize = 64;

/// Per-joint limits; `None` leaves that quantity unbounded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointLimits {
    /// `[lo, hi]` per joint.
    pub position: Option<Vec<[f64; 2]>>,
    /// `|qd| <= v` per joint.
    pub velocity: Option<Vec<f64>>,
    /// `|qdd| <= a` per joint.
    pub acceleration: Option<Vec<f64>>,
}

/// Options of [`min_snap`].
#[derive(Clone, Debug, PartialEq)]
pub struct MinSnapOptions {
    /// Limits that must hold everywhere on the trajectory.
    pub limits: JointLimits,
    /// Sub-intervals per segment whose control points are bounded, 1..=64 (default 4).
    pub subdivisions: usize,
}

impl Default for MinSnapOptions {
    fn default() -> Self {
        Self {
            limits: JointLimits::default(),
            subdivisions: 4,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Position,
    Velocity,
    Acceleration,
}

impl Kind {
    const ALL: [Kind; 3] = [Kind::Position, Kind::Velocity, Kind::Acceleration];

    /// Joint j's limit of this kind as `[lo, hi]` (`[-v, v]` for velocity and acceleration),
    /// or `None` where `limits` leave it unbounded.
    fn bound(self, limits: &JointLimits, j: usize) -> Option<[f64; 2]> {
        match self {
            Kind::Position => limits.position.as_ref().map(|p| p[j]),
            Kind::Velocity => limits.velocity.as_ref().map(|v| [-v[j], v[j]]),
            Kind::Acceleration => limits.acceleration.as_ref().map(|a| [-a[j], a[j]]),
        }
    }
}

/// What the right-hand side of an equality row is, per joint.
#[derive(Clone, Copy)]
enum EqRhs {
    Waypoint(usize),
    Zero,
    /// `factor * end.start[order - 1][joint]`.
    Start(usize, f64),
    End(usize, f64),
}

/// An inequality row `coeffs · x <= rhs(joint)`.
struct IneqRow {
    kind: Kind,
    /// For position rows: bounds `-x <= -lo` instead of `x <= hi`.
    lower: bool,
    /// Multiplies the per-joint limit (velocity and acceleration rows).
    factor: f64,
    coeffs: Vec<(usize, f64)>,
}

/// The joint-independent parts of the QP.
struct Qp {
    nv: usize,
    hessian: CscMatrix<f64>,
    eq: Vec<(Vec<(usize, f64)>, EqRhs)>,
    ineq: Vec<IneqRow>,
}

/// The minimum-snap trajectory through `waypoints` with the given segment `durations`.
///
/// Degree-7 pieces; velocity, acceleration and jerk are zero at both ends unless `ends` gives
/// them. Without limits the result is C6 at the interior waypoints; with limits it is C3 and
/// the limits hold everywhere (see the module notes). An infeasible limit is reported as
/// [`TrajError::Infeasible`] naming the limit and the joint.
pub fn min_snap<W: AsRef<[f64]>>(
    waypoints: &[W],
    durations: &[f64],
    ends: &EndConditions,
    options: &MinSnapOptions,
) -> Result<PiecewisePoly, TrajError> {
    let dof = super::validate(waypoints, durations)?;
    let end = ends.resolve(dof, 3)?;
    let limits = &options.limits;
    check_limits(limits, dof, options.subdivisions)?;
    let w: Vec<&[f64]> = waypoints.iter().map(|x| x.as_ref()).collect();
    precheck(limits, &w, &end)?;
    // A limit is given for every joint or for none (check_limits), so joint 0 speaks for all.
    let kinds: Vec<Kind> = Kind::ALL
        .into_iter()
        .filter(|k| k.bound(limits, 0).is_some())
        .collect();
    let qp = build_qp(durations, options.subdivisions, !kinds.is_empty());
    let a_all = constraint_matrix(&qp, &kinds);
    // The joints' QPs share only the matrices, so they solve in parallel; the first failing
    // joint is still the one reported.
    let solutions: Vec<_> = (0..dof)
        .into_par_iter()
        .map(|j| solve_joint(&qp, &a_all, &kinds, j, &w, &end, limits))
        .collect();
    let n = durations.len();
    let mut coeffs = vec![0.0; n * dof * NC];
    for (j, solution) in solutions.into_iter().enumerate() {
        let x = match solution {
            Ok(x) => x,
            Err(status) if is_infeasible(status) => {
                return Err(diagnose(&qp, j, &kinds, &w, &end, limits));
            }
            Err(status) => {
                return Err(TrajError::Solver {
                    joint: j,
                    status: format!("{status:?}"),
                });
            }
        };
        for i in 0..n {
            let mono = bernstein::bernstein_to_monomial(&x[i * NC..(i + 1) * NC]);
            let at = (i * dof + j) * NC;
            coeffs[at..at + NC].copy_from_slice(&mono);
        }
    }
    PiecewisePoly::from_normalised(durations.to_vec(), dof, DEG, coeffs, "min-snap QP")
}

fn check_limits(limits: &JointLimits, dof: usize, subdivisions: usize) -> Result<(), TrajError> {
    if !(1..=MAX_SUBDIVISIONS).contains(&subdivisions) {
        return Err(TrajError::Invalid {
            what: "subdivisions".to_string(),
            value: subdivisions as f64,
            requirement: "in 1..=64",
        });
    }
    if let Some(p) = &limits.position {
        // One [lo, hi] per joint: counted in pairs, not in the numbers they hold.
        if p.len() != dof {
            return Err(TrajError::Length {
                what: "position limits".to_string(),
                got: p.len(),
                expected: dof,
            });
        }
        let flat: Vec<f64> = p.iter().flatten().copied().collect();
        check_finite("position limits", &flat, 2 * dof)?;
        if let Some(j) = p.iter().position(|[lo, hi]| lo >= hi) {
            return Err(TrajError::Invalid {
                what: format!("position limit upper bound of joint {j}"),
                value: p[j][1],
                requirement: "> its lower bound",
            });
        }
    }
    for (name, v) in [
        ("velocity limits", &limits.velocity),
        ("acceleration limits", &limits.acceleration),
    ] {
        if let Some(v) = v {
            check_finite(name, v, dof)?;
            check_positive(name, v)?;
        }
    }
    Ok(())
}

fn describe(kind: Kind, j: usize, limits: &JointLimits) -> String {
    let [lo, hi] = kind
        .bound(limits, j)
        .expect("only active limits are described");
    match kind {
        Kind::Position => format!("position limit [{lo}, {hi}] rad"),
        Kind::Velocity => format!("velocity limit {hi} rad/s"),
        Kind::Acceleration => format!("acceleration limit {hi} rad/s²"),
    }
}

/// Limits that the data itself violates, named before any QP is solved.
fn precheck(limits: &JointLimits, w: &[&[f64]], end: &super::EndValues) -> Result<(), TrajError> {
    let fail = |kind, j, reason: String| TrajError::Infeasible {
        limit: describe(kind, j, limits),
        joint: j,
        reason,
    };
    for (k, wk) in w.iter().enumerate() {
        for (j, &q) in wk.iter().enumerate() {
            if let Some([lo, hi]) = Kind::Position.bound(limits, j)
                && (q < lo || q > hi)
            {
                return Err(fail(
                    Kind::Position,
                    j,
                    format!("(waypoints[{k}] = {q} is outside it)"),
                ));
            }
        }
    }
    let ends = [
        (Kind::Velocity, 0, "velocity"),
        (Kind::Acceleration, 1, "acceleration"),
    ];
    for (kind, order, name) in ends {
        for (side, vals) in [("start", &end.start[order]), ("end", &end.end[order])] {
            let exceeds = |j: &usize| {
                kind.bound(limits, *j)
                    .is_some_and(|[_, hi]| vals[*j].abs() > hi)
            };
            if let Some(j) = (0..vals.len()).find(exceeds) {
                return Err(fail(
                    kind,
                    j,
                    format!("({side}_{name} = {} exceeds it)", vals[j]),
                ));
            }
        }
    }
    Ok(())
}

/// Forward differences of order m starting at control point `first` of piece `piece`,
/// times `scale`: the coefficients of `scale * Δ^m b_{piece, first}`.
fn diff_row(piece: usize, first: usize, m: usize, scale: f64) -> Vec<(usize, f64)> {
    (0..=m)
        .map(|l| {
            let sign = bernstein::alt_sign(m - l);
            (
                piece * NC + first + l,
                scale * sign * bernstein::binomial(m, l),
            )
        })
        .collect()
}

fn build_qp(h: &[f64], subdivisions: usize, with_limits: bool) -> Qp {
    Qp {
        nv: h.len() * NC,
        hessian: hessian(h),
        eq: equalities(h),
        ineq: if with_limits {
            limit_rows(h, subdivisions)
        } else {
            Vec::new()
        },
    }
}

/// `∫ snap²` of one piece in its control points, `D4ᵀ G3 D4` (unweighted).
fn snap_block() -> [[f64; NC]; NC] {
    let gram = |a: usize, b: usize| {
        bernstein::binomial(3, a) * bernstein::binomial(3, b)
            / (7.0 * bernstein::binomial(6, a + b))
    };
    let d4 = |row: usize, col: usize| -> f64 {
        if col < row || col > row + 4 {
            return 0.0;
        }
        let l = col - row;
        let sign = bernstein::alt_sign(4 - l);
        sign * bernstein::binomial(4, l)
    };
    let mut block = [[0.0; NC]; NC];
    for (r, row) in block.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            for a in 0..4 {
                for b in 0..4 {
                    *v += d4(a, r) * gram(a, b) * d4(b, c);
                }
            }
        }
    }
    block
}

/// The cost's Hessian over all pieces' control points, upper triangle.
fn hessian(h: &[f64]) -> CscMatrix<f64> {
    let nv = h.len() * NC;
    let block = snap_block();
    // Weights (h_max / h_i)^7 >= 1: the solver's static regularisation (1e-8) must stay small
    // against every piece's Hessian, or long pieces are solved inaccurately.
    let h_max = h.iter().copied().fold(0.0, f64::max);
    let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for (i, &hi) in h.iter().enumerate() {
        let weight = (h_max / hi).powi(7);
        for (r, row) in block.iter().enumerate() {
            for (c, &v) in row.iter().enumerate().skip(r) {
                ri.push(i * NC + r);
                ci.push(i * NC + c);
                vals.push(weight * v);
            }
        }
    }
    CscMatrix::new_from_triplets(nv, nv, ri, ci, vals)
}

/// Interpolation of the waypoints, continuity of derivatives 1..3 at interior waypoints, and
/// derivatives 1..3 at both ends.
fn equalities(h: &[f64]) -> Vec<(Vec<(usize, f64)>, EqRhs)> {
    let n = h.len();
    let mut eq = Vec::new();
    for i in 0..n {
        eq.push((vec![(i * NC, 1.0)], EqRhs::Waypoint(i)));
        eq.push((vec![(i * NC + DEG, 1.0)], EqRhs::Waypoint(i + 1)));
    }
    // d^m/dt^m at the end of piece i is (7!/(7-m)!) Δ^m b_{i,7-m} / h_i^m; rows are
    // scaled by tau^m (7-m)!/7! with tau = min(h_i, h_{i+1}) so coefficients are <= 1 · C(m, l).
    for i in 0..n.saturating_sub(1) {
        let tau = h[i].min(h[i + 1]);
        for m in 1..=3 {
            let mut row = diff_row(i, DEG - m, m, (tau / h[i]).powi(m as i32));
            row.extend(diff_row(i + 1, 0, m, -(tau / h[i + 1]).powi(m as i32)));
            eq.push((row, EqRhs::Zero));
        }
    }
    for m in 1..=3 {
        let falling: f64 = ((DEG - m + 1)..=DEG).map(|f| f as f64).product();
        eq.push((
            diff_row(0, 0, m, 1.0),
            EqRhs::Start(m, h[0].powi(m as i32) / falling),
        ));
        eq.push((
            diff_row(n - 1, DEG - m, m, 1.0),
            EqRhs::End(m, h[n - 1].powi(m as i32) / falling),
        ));
    }
    eq
}

/// The control-point bounds of every kind on each of `subdivisions` sub-intervals per piece.
fn limit_rows(h: &[f64], subdivisions: usize) -> Vec<IneqRow> {
    let len = 1.0 / subdivisions as f64;
    let mut rows = Vec::new();
    for (i, &hi) in h.iter().enumerate() {
        for k in 0..subdivisions {
            let sub = bernstein::subdivision_matrix(DEG, k as f64 * len, len);
            // Row r of `sub`: control point r of the sub-interval, over piece i's b.
            let cp: Vec<Vec<f64>> = (0..NC)
                .map(|r| (0..NC).map(|c| sub[(r, c)]).collect())
                .collect();
            let interval = SubInterval { piece: i, cp: &cp };
            interval.position_rows(&mut rows);
            // |7 Δc| (1/len) / h <= v  <=>  ±Δc <= v h len / 7.
            let first: Vec<Vec<f64>> = (0..DEG)
                .map(|r| cp[r + 1].iter().zip(&cp[r]).map(|(a, b)| a - b).collect())
                .collect();
            interval.symmetric_rows(Kind::Velocity, first, hi * len / DEG as f64, &mut rows);
            // |42 Δ²c| (1/len²) / h² <= a  <=>  ±Δ²c <= a h² len² / 42.
            let second: Vec<Vec<f64>> = (0..DEG - 1)
                .map(|r| {
                    let (c0, c1, c2) = (&cp[r], &cp[r + 1], &cp[r + 2]);
                    (0..NC).map(|c| c2[c] - 2.0 * c1[c] + c0[c]).collect()
                })
                .collect();
            let factor = (hi * len).powi(2) / (DEG * (DEG - 1)) as f64;
            interval.symmetric_rows(Kind::Acceleration, second, factor, &mut rows);
        }
    }
    rows
}

/// One sub-interval of a piece: its control points as rows over the piece's variables.
struct SubInterval<'a> {
    piece: usize,
    cp: &'a [Vec<f64>],
}

impl SubInterval<'_> {
    /// `sign * v` over the piece's variables.
    fn coeffs(&self, v: &[f64], sign: f64) -> Vec<(usize, f64)> {
        v.iter()
            .enumerate()
            .map(|(c, &x)| (self.piece * NC + c, sign * x))
            .collect()
    }

    /// `lo <= c_r <= hi` for every control point.
    fn position_rows(&self, rows: &mut Vec<IneqRow>) {
        for point in self.cp {
            for lower in [false, true] {
                let sign = if lower { -1.0 } else { 1.0 };
                rows.push(IneqRow {
                    kind: Kind::Position,
                    lower,
                    factor: 1.0,
                    coeffs: self.coeffs(point, sign),
                });
            }
        }
    }

    /// `±d <= factor * limit` for each difference `d` of the control points.
    fn symmetric_rows(
        &self,
        kind: Kind,
        differences: Vec<Vec<f64>>,
        factor: f64,
        rows: &mut Vec<IneqRow>,
    ) {
        for d in differences {
            for sign in [1.0, -1.0] {
                rows.push(IneqRow {
                    kind,
                    lower: false,
                    factor,
                    coeffs: self.coeffs(&d, sign),
                });
            }
        }
    }
}

/// Equality rows, then the inequality rows of the selected kinds, as one CSC matrix.
fn constraint_matrix(qp: &Qp, kinds: &[Kind]) -> CscMatrix<f64> {
    let rows = qp.eq.iter().map(|(c, _)| c).chain(
        qp.ineq
            .iter()
            .filter(|r| kinds.contains(&r.kind))
            .map(|r| &r.coeffs),
    );
    let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut m = 0;
    for row in rows {
        for &(c, v) in row {
            ri.push(m);
            ci.push(c);
            vals.push(v);
        }
        m += 1;
    }
    CscMatrix::new_from_triplets(m, qp.nv, ri, ci, vals)
}

fn is_infeasible(status: SolverStatus) -> bool {
    matches!(
        status,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
    )
}

/// Solves joint j's QP with the inequality rows of `kinds` (already assembled in `a`).
fn solve_joint(
    qp: &Qp,
    a: &CscMatrix<f64>,
    kinds: &[Kind],
    j: usize,
    w: &[&[f64]],
    end: &super::EndValues,
    limits: &JointLimits,
) -> Result<Vec<f64>, SolverStatus> {
    let mut b: Vec<f64> = qp
        .eq
        .iter()
        .map(|(_, rhs)| match *rhs {
            EqRhs::Waypoint(k) => w[k][j],
            EqRhs::Zero => 0.0,
            EqRhs::Start(m, f) => f * end.start[m - 1][j],
            EqRhs::End(m, f) => f * end.end[m - 1][j],
        })
        .collect();
    let n_eq = b.len();
    for row in qp.ineq.iter().filter(|r| kinds.contains(&r.kind)) {
        let [lo, hi] = row
            .kind
            .bound(limits, j)
            .expect("rows of inactive limits are filtered out");
        b.push(if row.lower { -lo } else { row.factor * hi });
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(n_eq)];
    if b.len() > n_eq {
        cones.push(SupportedConeT::NonnegativeConeT(b.len() - n_eq));
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .expect("valid settings");
    let q = vec![0.0; qp.nv];
    let mut solver = DefaultSolver::new(&qp.hessian, &q, a, &b, &cones, settings)
        .map_err(|_| SolverStatus::NumericalError)?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver.solution.x.clone()),
        status => Err(status),
    }
}

/// Names the limit that makes joint j infeasible: the first kind infeasible on its own, or
/// the combination.
fn diagnose(
    qp: &Qp,
    j: usize,
    kinds: &[Kind],
    w: &[&[f64]],
    end: &super::EndValues,
    limits: &JointLimits,
) -> TrajError {
    for &kind in kinds {
        let a = constraint_matrix(qp, &[kind]);
        if let Err(status) = solve_joint(qp, &a, &[kind], j, w, end, limits)
            && is_infeasible(status)
        {
            return TrajError::Infeasible {
                limit: describe(kind, j, limits),
                joint: j,
                reason: "with the given durations".to_string(),
            };
        }
    }
    let names: Vec<String> = kinds.iter().map(|&k| describe(k, j, limits)).collect();
    TrajError::Infeasible {
        limit: names.join(" and "),
        joint: j,
        reason: "together with the given durations".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traj::reference::{Reference, Rng, max_rel_diff, max_rel_jump};

    /// The curve without limits, at rest at both ends.
    fn at_rest(w: &[Vec<f64>], h: &[f64]) -> PiecewisePoly {
        min_snap(w, h, &EndConditions::default(), &MinSnapOptions::default()).expect("solvable")
    }

    #[test]
    fn unconstrained_matches_dense_kkt() {
        let mut rng = Rng::new(21);
        for n in 1..=6 {
            let dof = 2;
            let w = rng.vectors(n + 1, dof, -2.0, 2.0);
            let h: Vec<f64> = (0..n).map(|_| rng.uniform(0.3, 2.0)).collect();
            let start = rng.vectors(3, dof, -1.0, 1.0);
            let end = rng.vectors(3, dof, -1.0, 1.0);
            let ends = EndConditions {
                start_velocity: Some(start[0].clone()),
                start_acceleration: Some(start[1].clone()),
                start_jerk: Some(start[2].clone()),
                end_velocity: Some(end[0].clone()),
                end_acceleration: Some(end[1].clone()),
                end_jerk: Some(end[2].clone()),
            };
            let p = min_snap(&w, &h, &ends, &MinSnapOptions::default()).expect("solvable");
            let r = Reference::solve(&w, &h, 4, &start, &end);
            let diff = max_rel_diff(&p, &r, 4);
            assert!(diff < 1e-8, "n = {n}: {diff:e}");
            for m in 1..=3 {
                let (a, b) = (p.derivative(0.0, m), p.derivative(p.duration(), m));
                for j in 0..dof {
                    assert!((a[j] - start[m - 1][j]).abs() < 1e-8, "start order {m}");
                    assert!((b[j] - end[m - 1][j]).abs() < 1e-8, "end order {m}");
                }
            }
            // Zero end conditions too.
            let zero = vec![vec![0.0; dof]; 3];
            let p = at_rest(&w, &h);
            let diff = max_rel_diff(&p, &Reference::solve(&w, &h, 4, &zero, &zero), 4);
            assert!(diff < 1e-8, "n = {n} at rest: {diff:e}");
        }
    }

    #[test]
    fn c6_at_waypoints_and_at_rest_at_the_ends() {
        let mut rng = Rng::new(4);
        let w = rng.vectors(7, 3, -2.0, 2.0);
        let h: Vec<f64> = (0..6).map(|_| rng.uniform(0.5, 1.5)).collect();
        let p = at_rest(&w, &h);
        let jump6 = max_rel_jump(&p, 6);
        assert!(jump6 < 1e-7, "{jump6:e}");
        assert!(max_rel_jump(&p, 7) > 1e-3);
        for m in 1..=3 {
            for t in [0.0, p.duration()] {
                assert!(p.derivative(t, m).iter().all(|v| v.abs() < 1e-9), "{m}");
            }
        }
        for (k, wk) in w.iter().enumerate() {
            let q = p.derivative(p.breaks()[k], 0);
            assert!(q.iter().zip(wk).all(|(a, b)| (a - b).abs() < 1e-9));
        }
    }

    #[test]
    fn scale_invariant_from_1e_minus_3_to_1e3() {
        let mut rng = Rng::new(6);
        let w = rng.vectors(12, 2, -1.0, 1.0);
        let h: Vec<f64> = (0..11).map(|_| rng.uniform(0.5, 1.5)).collect();
        let (ends, opts) = (EndConditions::default(), MinSnapOptions::default());
        let base = min_snap(&w, &h, &ends, &opts).expect("ok");
        for k in [1e-3, 1e3] {
            let hk: Vec<f64> = h.iter().map(|x| x * k).collect();
            let p = min_snap(&w, &hk, &ends, &opts).expect("ok");
            for i in 0..=300 {
                let t = base.duration() * i as f64 / 300.0;
                for m in 0..=4 {
                    let (a, b) = (p.derivative(t * k, m), base.derivative(t, m));
                    for (x, y) in a.iter().zip(&b) {
                        let x = x * k.powi(m as i32);
                        assert!((x - y).abs() < 1e-8 * (1.0 + y.abs()), "k {k} m {m}");
                    }
                }
            }
        }
    }

    /// Largest |d^m q/dt^m| over 10 001 evenly spaced times.
    fn dense_max(p: &PiecewisePoly, m: usize, j: usize) -> f64 {
        (0..=10_000)
            .map(|i| p.derivative(p.duration() * i as f64 / 10_000.0, m)[j].abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn limits_hold_between_samples() {
        let w = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.3],
            vec![0.2, -0.4],
            vec![0.5, 0.1],
        ];
        let h = [1.0, 1.0, 1.0];
        let ends = EndConditions::default();
        let free = min_snap(&w, &h, &ends, &MinSnapOptions::default()).expect("ok");
        let (v_free, a_free) = (dense_max(&free, 1, 0), dense_max(&free, 2, 0));
        let q_free = (0..=10_000)
            .map(|i| free.derivative(free.duration() * i as f64 / 1e4, 0)[0])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            q_free > 1.001,
            "the unconstrained curve overshoots: {q_free}"
        );
        let hi = 0.5 * (1.0 + q_free);
        let (v_lim, a_lim) = (0.9 * v_free, 0.9 * a_free);
        let cases = [
            JointLimits {
                position: Some(vec![[-0.2, hi], [-1.0, 1.0]]),
                ..Default::default()
            },
            JointLimits {
                velocity: Some(vec![v_lim, 10.0]),
                ..Default::default()
            },
            JointLimits {
                acceleration: Some(vec![a_lim, 20.0]),
                ..Default::default()
            },
            JointLimits {
                position: Some(vec![[-0.2, 1.2], [-1.0, 1.0]]),
                velocity: Some(vec![v_lim, 10.0]),
                acceleration: Some(vec![1.5 * a_free, 20.0]),
            },
        ];
        let tol = 1e-7;
        for limits in cases {
            let opts = MinSnapOptions {
                limits: limits.clone(),
                subdivisions: 4,
            };
            let p = min_snap(&w, &h, &ends, &opts).expect("feasible");
            let (lo, hi) = limits
                .position
                .map_or((f64::MIN, f64::MAX), |p| (p[0][0], p[0][1]));
            let (vl, al) = (
                limits.velocity.map_or(f64::MAX, |v| v[0]),
                limits.acceleration.map_or(f64::MAX, |a| a[0]),
            );
            for i in 0..=10_000 {
                let s = p.eval(p.duration() * i as f64 / 1e4);
                assert!((lo - tol..=hi + tol).contains(&s.q[0]), "{}", s.q[0]);
                assert!(s.qd[0].abs() <= vl + tol && s.qdd[0].abs() <= al + tol);
            }
            // The limit is active: the result differs from the unconstrained curve.
            let change = (0..=1000)
                .map(|i| {
                    let t = p.duration() * i as f64 / 1e3;
                    (p.derivative(t, 0)[0] - free.derivative(t, 0)[0]).abs()
                })
                .fold(0.0, f64::max);
            assert!(change > 1e-4, "{change}");
            for (k, wk) in w.iter().enumerate() {
                assert!((p.derivative(p.breaks()[k], 0)[0] - wk[0]).abs() < 1e-7);
            }
            assert!(max_rel_jump(&p, 3) < 1e-6);
            // The certified bound agrees.
            assert!(p.derivative_bound(1)[0] <= vl * (1.0 + 1e-6));
        }
    }

    #[test]
    fn infeasible_limits_are_named() {
        let w = vec![vec![0.0, 0.0], vec![0.1, 1.0], vec![0.0, 0.0]];
        let h = [1.0, 1.0];
        let ends = EndConditions::default();
        let opts = |limits| MinSnapOptions {
            limits,
            subdivisions: 4,
        };
        let error = |limits| {
            min_snap(&w, &h, &ends, &opts(limits))
                .unwrap_err()
                .to_string()
        };
        let named = [
            // Joint 1 must cover 1 rad in 1 s: impossible below 1 rad/s.
            (
                JointLimits {
                    velocity: Some(vec![1.0, 0.5]),
                    acceleration: Some(vec![100.0, 100.0]),
                    ..Default::default()
                },
                "velocity limit 0.5 rad/s on joint 1 infeasible with the given durations",
            ),
            (
                JointLimits {
                    acceleration: Some(vec![100.0, 1.0]),
                    ..Default::default()
                },
                "acceleration limit 1 rad/s² on joint 1 infeasible with the given durations",
            ),
            (
                JointLimits {
                    position: Some(vec![[-1.0, 1.0], [-1.0, 0.5]]),
                    ..Default::default()
                },
                "position limit [-1, 0.5] rad on joint 1 infeasible (waypoints[1] = 1 is outside it)",
            ),
            (
                JointLimits {
                    velocity: Some(vec![1.0, -1.0]),
                    ..Default::default()
                },
                "velocity limits[1] = -1 must be > 0",
            ),
        ];
        for (limits, message) in named {
            assert_eq!(error(limits), message);
        }
        // Each limit alone is feasible here (see limits_hold_between_samples), not both.
        let w3 = [[0.0], [1.0], [0.2], [0.5]];
        let free = min_snap(&w3, &[1.0; 3], &ends, &Default::default()).expect("ok");
        let (v, a) = (0.9 * dense_max(&free, 1, 0), 0.9 * dense_max(&free, 2, 0));
        let both = opts(JointLimits {
            velocity: Some(vec![v]),
            acceleration: Some(vec![a]),
            ..Default::default()
        });
        let e = min_snap(&w3, &[1.0; 3], &ends, &both)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("velocity limit "), "{e}");
        assert!(e.ends_with("rad/s² on joint 0 infeasible together with the given durations"));
        let e = min_snap(
            &w,
            &h,
            &EndConditions {
                start_velocity: Some(vec![3.0, 0.0]),
                ..Default::default()
            },
            &opts(JointLimits {
                velocity: Some(vec![2.0, 2.0]),
                ..Default::default()
            }),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("start_velocity = 3 exceeds it"),
            "{e}"
        );
    }
}
