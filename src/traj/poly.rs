//! The piecewise polynomial trajectory type shared by every method, and its sampling.

use rayon::prelude::*;
use serde::Serialize;

use super::{TrajError, bernstein};

/// The most samples [`PiecewisePoly::sample`] and [`sample_times`] produce (about 300 MB of
/// samples for 6 joints); a smaller `dt` is an error rather than an out-of-memory abort.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The most joint values [`PiecewisePoly::sample`] produces (samples × joints): 10^6 samples
/// of 6 joints. Requests are not bounded in joints, so without it a 4 KB request of 1000
/// joints could ask for 32 GB of samples.
pub const MAX_SAMPLE_VALUES: usize = 6 * MAX_SAMPLES;

/// Samples evaluated by one task of [`PiecewisePoly::sample`].
const SAMPLE_CHUNK: usize = 512;

/// Sub-intervals per piece used by [`PiecewisePoly::derivative_bound`].
const BOUND_PIECES: usize = 16;

/// The state of all joints at one time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Joint jerks.
    pub jerk: Vec<f64>,
}

/// A trajectory of `dof` joints made of polynomial pieces of one degree.
///
/// Piece i covers `[t_i, t_i + h_i]`; its coefficients are those of `s -> q(t_i + s h_i)`
/// on `s` in `[0, 1]`, so the d-th time derivative is the d-th s-derivative over `h_i^d`.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewisePoly {
    dof: usize,
    degree: usize,
    durations: Vec<f64>,
    breaks: Vec<f64>,
    /// `coeffs[(piece * dof + joint) * (degree + 1) + k]` multiplies `s^k`.
    coeffs: Vec<f64>,
}

impl PiecewisePoly {
    /// Wraps normalised coefficients; rejects non-finite ones (a solve that overflowed).
    pub(super) fn from_normalised(
        durations: Vec<f64>,
        dof: usize,
        degree: usize,
        coeffs: Vec<f64>,
        what: &'static str,
    ) -> Result<Self, TrajError> {
        debug_assert_eq!(coeffs.len(), durations.len() * dof * (degree + 1));
        if coeffs.iter().any(|c| !c.is_finite()) {
            return Err(TrajError::Numerical(what));
        }
        Ok(Self {
            dof,
            degree,
            breaks: breaks_of(&durations),
            durations,
            coeffs,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Polynomial degree of every piece.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Duration of each piece.
    pub fn durations(&self) -> &[f64] {
        &self.durations
    }

    /// Start time of each piece, then the end time (`pieces + 1` values from 0).
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// Total duration T.
    pub fn duration(&self) -> f64 {
        self.breaks[self.breaks.len() - 1]
    }

    /// The same path traversed `k` times slower (durations × k); k must be finite and > 0.
    pub(super) fn stretched(&self, k: f64) -> Self {
        let durations: Vec<f64> = self.durations.iter().map(|h| h * k).collect();
        Self {
            breaks: breaks_of(&durations),
            durations,
            coeffs: self.coeffs.clone(),
            ..*self
        }
    }

    /// The trajectories one after another (same joint count and degree).
    pub fn concatenate(parts: &[PiecewisePoly]) -> Result<Self, TrajError> {
        let first = parts.first().ok_or(TrajError::TooFewWaypoints(0))?;
        let mut durations = Vec::new();
        let mut coeffs = Vec::new();
        for part in parts {
            if part.dof != first.dof || part.degree != first.degree {
                return Err(TrajError::Unsupported(
                    "concatenated pieces differ in joints or degree",
                ));
            }
            durations.extend_from_slice(&part.durations);
            coeffs.extend_from_slice(&part.coeffs);
        }
        Self::from_normalised(durations, first.dof, first.degree, coeffs, "concatenation")
    }

    /// Normalised coefficients of one piece and joint (`s^k` multiplies entry k).
    pub(super) fn piece_coeffs(&self, piece: usize, joint: usize) -> &[f64] {
        let n = self.degree + 1;
        let start = (piece * self.dof + joint) * n;
        &self.coeffs[start..start + n]
    }

    /// The piece holding t (clamped to [0, T]) and its normalised time s.
    fn locate(&self, t: f64) -> (usize, f64) {
        let pieces = self.durations.len();
        let t = t.clamp(0.0, self.duration());
        let piece = self.breaks[1..pieces].partition_point(|&b| b <= t);
        (piece, self.normalised_time(piece, t))
    }

    /// Where t (within [0, T]) lies in `piece`, in [0, 1].
    fn normalised_time(&self, piece: usize, t: f64) -> f64 {
        ((t - self.breaks[piece]) / self.durations[piece]).clamp(0.0, 1.0)
    }

    /// d^order q / dt^order of one piece at normalised time s.
    fn piece_value(&self, piece: usize, joint: usize, s: f64, order: usize) -> f64 {
        let c = self.piece_coeffs(piece, joint);
        if order > self.degree {
            return 0.0;
        }
        // Horner on the order-th derivative: sum_k c_k k!/(k-order)! s^(k-order).
        let mut acc = 0.0;
        for k in (order..=self.degree).rev() {
            let falling: f64 = ((k - order + 1)..=k).map(|f| f as f64).product();
            acc = acc * s + c[k] * falling;
        }
        acc / self.durations[piece].powi(order as i32)
    }

    /// Value and first three time derivatives of one piece and joint at normalised time s,
    /// in one pass (Horner's rule carried to the derivatives): sampling evaluates all four
    /// at every output instant, and four separate passes cost four times as much.
    fn piece_state(&self, piece: usize, joint: usize, s: f64, inv_h: f64) -> [f64; 4] {
        let c = self.piece_coeffs(piece, joint);
        // d[m] accumulates p^(m)(s) / m!.
        let mut d = [0.0; 4];
        for &ck in c.iter().rev() {
            d[3] = d[3] * s + d[2];
            d[2] = d[2] * s + d[1];
            d[1] = d[1] * s + d[0];
            d[0] = d[0] * s + ck;
        }
        [
            d[0],
            d[1] * inv_h,
            2.0 * d[2] * inv_h * inv_h,
            6.0 * d[3] * inv_h * inv_h * inv_h,
        ]
    }

    /// The `order`-th time derivative of every joint at t (clamped to [0, T]); at a break the
    /// piece to the right is used (the left one at T).
    pub fn derivative(&self, t: f64, order: usize) -> Vec<f64> {
        let (piece, s) = self.locate(t);
        (0..self.dof)
            .map(|j| self.piece_value(piece, j, s, order))
            .collect()
    }

    /// The `order`-th time derivative of piece `piece` at local time `tau` in `[0, h]`: gives
    /// one-sided limits at the breaks. Panics if `piece >= durations().len()`.
    pub fn piece_derivative(&self, piece: usize, tau: f64, order: usize) -> Vec<f64> {
        let s = (tau / self.durations[piece]).clamp(0.0, 1.0);
        (0..self.dof)
            .map(|j| self.piece_value(piece, j, s, order))
            .collect()
    }

    /// Position, velocity, acceleration and jerk at t (clamped to [0, T]).
    pub fn eval(&self, t: f64) -> Sample {
        let (piece, s) = self.locate(t);
        self.piece_sample(piece, s, t.clamp(0.0, self.duration()))
    }

    /// The [`Sample`] at normalised time `s` of `piece`, stamped `t`.
    fn piece_sample(&self, piece: usize, s: f64, t: f64) -> Sample {
        let inv_h = 1.0 / self.durations[piece];
        let mut sample = Sample {
            t,
            q: Vec::with_capacity(self.dof),
            qd: Vec::with_capacity(self.dof),
            qdd: Vec::with_capacity(self.dof),
            jerk: Vec::with_capacity(self.dof),
        };
        for joint in 0..self.dof {
            let [q, qd, qdd, jerk] = self.piece_state(piece, joint, s, inv_h);
            sample.q.push(q);
            sample.qd.push(qd);
            sample.qdd.push(qdd);
            sample.jerk.push(jerk);
        }
        sample
    }

    /// [`sample`](Self::sample), with the first and last positions set to the exact end
    /// waypoints: evaluating a piece at its end sums its coefficients, which can round the
    /// final position by an ulp, and a controller should receive the goal bit for bit.
    pub fn sample_pinned(
        &self,
        dt: f64,
        start: &[f64],
        end: &[f64],
    ) -> Result<Vec<Sample>, TrajError> {
        let mut samples = self.sample(dt)?;
        if let Some(first) = samples.first_mut()
            && first.q.len() == start.len()
        {
            first.q.copy_from_slice(start);
        }
        if let Some(last) = samples.last_mut()
            && last.q.len() == end.len()
        {
            last.q.copy_from_slice(end);
        }
        Ok(samples)
    }

    /// Samples every `dt` from 0 to T, the last one at T exactly (see [`sample_times`]); at
    /// most [`MAX_SAMPLES`] samples and [`MAX_SAMPLE_VALUES`] joint values.
    pub fn sample(&self, dt: f64) -> Result<Vec<Sample>, TrajError> {
        let times = sample_times(self.duration(), dt)?;
        let max = MAX_SAMPLES.min(MAX_SAMPLE_VALUES / self.dof.max(1));
        if times.len() > max {
            return Err(TrajError::TooManySamples {
                dt,
                duration: self.duration(),
                max,
            });
        }
        // Chunks in parallel, each written in its place (gathering them moved the whole
        // result); within one the times increase, so the piece is found by walking on from
        // the chunk's first, not by a search each time.
        let last = self.durations.len() - 1;
        let mut samples = Vec::new();
        samples.resize_with(times.len(), || Sample {
            t: 0.0,
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            jerk: Vec::new(),
        });
        samples
            .par_chunks_mut(SAMPLE_CHUNK)
            .zip(times.par_chunks(SAMPLE_CHUNK))
            .for_each(|(out, chunk)| {
                let mut piece = self.locate(chunk[0]).0;
                for (sample, &t) in out.iter_mut().zip(chunk) {
                    while piece < last && self.breaks[piece + 1] <= t {
                        piece += 1;
                    }
                    *sample = self.piece_sample(piece, self.normalised_time(piece, t), t);
                }
            });
        Ok(samples)
    }

    /// A guaranteed upper bound, per joint, of `max |d^order q / dt^order|` over [0, T].
    ///
    /// It comes from the Bernstein control points of each piece split into 16 sub-intervals
    /// (convex-hull property), so it is never below the true maximum and only slightly above.
    pub fn derivative_bound(&self, order: usize) -> Vec<f64> {
        let mut bound = vec![0.0_f64; self.dof];
        for piece in 0..self.durations.len() {
            for (b, p) in bound
                .iter_mut()
                .zip(self.piece_derivative_bound(piece, order))
            {
                *b = b.max(p);
            }
        }
        bound
    }

    /// The same guaranteed bound over one piece only.
    pub fn piece_derivative_bound(&self, piece: usize, order: usize) -> Vec<f64> {
        let h = self.durations[piece];
        (0..self.dof)
            .map(|j| {
                let d = bernstein::derivative(self.piece_coeffs(piece, j), order);
                bernstein::abs_bound(&d, BOUND_PIECES) / h.powi(order as i32)
            })
            .collect()
    }
}

/// Cumulative sums of `durations`, from 0.
fn breaks_of(durations: &[f64]) -> Vec<f64> {
    let mut breaks = Vec::with_capacity(durations.len() + 1);
    breaks.push(0.0);
    let mut t = 0.0;
    for h in durations {
        t += h;
        breaks.push(t);
    }
    breaks
}

/// Refuses sampling `duration` every `dt` when that could give more than `max` samples.
pub fn check_sample_count(duration: f64, dt: f64, max: usize) -> Result<(), TrajError> {
    if duration / dt + 2.0 > max as f64 {
        return Err(TrajError::TooManySamples { dt, duration, max });
    }
    Ok(())
}

/// The times `0, dt, 2 dt, ..` up to `duration`, ending at `duration` exactly.
///
/// When `duration` is a multiple of `dt` up to float drift (relative 1e-9) there are
/// `round(duration / dt) + 1` samples; otherwise the last regular one is followed by
/// `duration`. A positive duration always has at least its two ends (dt beyond the duration
/// gives `[0, duration]`). Times are `i * dt`, not a running sum, so they do not drift.
pub fn sample_times(duration: f64, dt: f64) -> Result<Vec<f64>, TrajError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TrajError::Invalid {
            what: "dt".to_string(),
            value: dt,
            requirement: "finite and > 0",
        });
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(TrajError::Invalid {
            what: "duration".to_string(),
            value: duration,
            requirement: "finite and >= 0",
        });
    }
    check_sample_count(duration, dt, MAX_SAMPLES)?;
    let ratio = duration / dt;
    let nearest = ratio.round();
    let steps = if (ratio - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest as usize
    } else {
        ratio.floor() as usize + 1
    };
    // Time 0 is always a sample: a dt far beyond the duration still gives both ends.
    let steps = if duration > 0.0 { steps.max(1) } else { 0 };
    let mut times: Vec<f64> = (0..steps).map(|i| i as f64 * dt).collect();
    times.push(duration);
    Ok(times)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// q(t) = t^2 on [0, 0.3] then 0.09 + 0.6 (t - 0.3) for 0.2 s (two joints, second = -q).
    fn two_pieces() -> PiecewisePoly {
        let coeffs = vec![
            0.0, 0.0, 0.09, // piece 0, joint 0: (0.3 s)^2
            0.0, 0.0, -0.09, // joint 1
            0.09, 0.12, 0.0, // piece 1, joint 0: 0.09 + 0.6 * 0.2 s
            -0.09, -0.12, 0.0,
        ];
        PiecewisePoly::from_normalised(vec![0.3, 0.2], 2, 2, coeffs, "test").expect("finite")
    }

    #[test]
    fn eval_clamps_and_scales_derivatives() {
        let p = two_pieces();
        assert!((p.duration() - 0.5).abs() < 1e-15);
        let s = p.eval(0.15);
        assert!((s.q[0] - 0.0225).abs() < 1e-15 && (s.q[1] + 0.0225).abs() < 1e-15);
        assert!((s.qd[0] - 0.3).abs() < 1e-14 && (s.qdd[0] - 2.0).abs() < 1e-12);
        assert_eq!(s.jerk, vec![0.0, 0.0]);
        let s = p.eval(0.4);
        assert!((s.q[0] - 0.15).abs() < 1e-14 && (s.qd[0] - 0.6).abs() < 1e-14);
        assert_eq!(p.eval(-1.0).q, vec![0.0, 0.0]);
        let end = p.eval(9.0);
        assert_eq!(end.t, 0.5);
        assert!((end.q[0] - 0.21).abs() < 1e-14);
        // One-sided limits at the break: acceleration jumps from 2 to 0.
        assert!((p.piece_derivative(0, 0.3, 2)[0] - 2.0).abs() < 1e-12);
        assert_eq!(p.piece_derivative(1, 0.0, 2)[0], 0.0);
        assert_eq!(p.derivative(0.3, 2)[0], 0.0);
        let vb = p.derivative_bound(1);
        assert!(vb[0] >= 0.6 && vb[0] < 0.6 + 1e-12 && vb[1] >= 0.6);
    }

    #[test]
    fn one_pass_evaluation_matches_each_derivative_alone() {
        // Degree 10, two joints, uneven pieces: the shape of a retimed trajectory.
        let coeffs: Vec<f64> = (0..2 * 2 * 11)
            .map(|i| ((i * 37 % 23) as f64 - 11.0) / 7.0)
            .collect();
        let p =
            PiecewisePoly::from_normalised(vec![0.3, 1.7], 2, 10, coeffs, "test").expect("finite");
        for i in 0..=40 {
            let t = 2.0 * i as f64 / 40.0;
            let sample = p.eval(t);
            let rows = [&sample.q, &sample.qd, &sample.qdd, &sample.jerk];
            for (order, row) in rows.into_iter().enumerate() {
                for (joint, &one_pass) in row.iter().enumerate() {
                    let alone = p.derivative(t, order)[joint];
                    assert!(
                        (one_pass - alone).abs() <= 1e-12 * alone.abs().max(1.0),
                        "t {t} order {order} joint {joint}: {one_pass} vs {alone}"
                    );
                }
            }
        }
    }

    #[test]
    fn sampling_includes_the_end_exactly() {
        let p = two_pieces();
        let s = p.sample(0.1).expect("dt ok");
        assert_eq!(s.len(), 6);
        assert_eq!(s.last().map(|x| x.t), Some(0.5));
        let s = p.sample(0.3).expect("dt ok");
        let t: Vec<f64> = s.iter().map(|x| x.t).collect();
        assert_eq!(t, vec![0.0, 0.3, 0.5]);
        // 0.1 + 0.1 + 0.1 = 0.30000000000000004: still 31 samples at dt = 0.01.
        let drift = 0.1 + 0.1 + 0.1;
        assert_eq!(sample_times(drift, 0.01).expect("ok").len(), 31);
        assert_eq!(sample_times(0.0, 0.01).expect("ok"), vec![0.0]);
        assert!(matches!(p.sample(0.0), Err(TrajError::Invalid { .. })));
        assert!(matches!(p.sample(f64::NAN), Err(TrajError::Invalid { .. })));
        assert!(matches!(
            p.sample(1e-12),
            Err(TrajError::TooManySamples { .. })
        ));
        assert!(sample_times(f64::INFINITY, 1.0).is_err());
    }

    proptest! {
        #[test]
        fn sample_times_are_increasing_and_end_at_duration(
            duration in 0.0..50.0f64, dt in 1e-3..1.0f64
        ) {
            let t = sample_times(duration, dt).expect("within limits");
            prop_assert_eq!(t[0], 0.0);
            prop_assert_eq!(*t.last().expect("non-empty"), duration);
            prop_assert!(t.windows(2).all(|w| w[1] > w[0] || duration == 0.0));
            prop_assert!(t.windows(2).all(|w| w[1] - w[0] <= dt * (1.0 + 1e-6)));
            let expected = (duration / dt).round();
            if ((duration / dt) - expected).abs() < 1e-10 * expected.max(1.0) {
                prop_assert_eq!(t.len(), expected as usize + 1);
            }
        }
    }
}
