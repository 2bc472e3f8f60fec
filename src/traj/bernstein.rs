//! Bernstein (Bézier) form of polynomials on [0, 1].
//!
//! A polynomial of degree n written as `sum_j b_j B_j^n(s)` lies in the convex hull of its
//! control points `b_j` for s in [0, 1] (the basis is non-negative and sums to one), so
//! `min b <= p(s) <= max b` everywhere on the interval. Splitting [0, 1] into sub-intervals
//! and taking control points of each piece tightens that bound (the gap shrinks as the square
//! of the sub-interval length) while keeping it a guarantee.

use nalgebra::DMatrix;

/// Degrees below this take their binomial coefficients from [`PASCAL`].
const PASCAL_ROWS: usize = 34;

/// Pascal's triangle: every entry an integer below 2^53, so exact, and equal to what the
/// product formula gives (each of its steps is an exact integer too). Bounds and conversions
/// of every retimed interval look coefficients up instead of recomputing them (a static: a
/// const table is copied onto the stack at each lookup).
static PASCAL: [[f64; PASCAL_ROWS]; PASCAL_ROWS] = {
    let mut table = [[0.0; PASCAL_ROWS]; PASCAL_ROWS];
    let mut n = 0;
    while n < PASCAL_ROWS {
        table[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            table[n][k] = table[n - 1][k - 1] + table[n - 1][k];
            k += 1;
        }
        n += 1;
    }
    table
};

/// Binomial coefficient C(n, k) as f64 (n is a polynomial degree, so at most a few dozen).
pub(super) fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    if n < PASCAL_ROWS {
        return PASCAL[n][k];
    }
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// (-1)^k.
pub(super) fn alt_sign(k: usize) -> f64 {
    if k.is_multiple_of(2) { 1.0 } else { -1.0 }
}

/// Monomial coefficients `c_k` (of `sum c_k s^k`) to Bernstein control points.
pub(super) fn monomial_to_bernstein(c: &[f64]) -> Vec<f64> {
    let mut control = Vec::with_capacity(c.len());
    monomial_to_bernstein_into(c, &mut control);
    control
}

/// [`monomial_to_bernstein`] into `control` (cleared first), for loops that reuse it.
pub(super) fn monomial_to_bernstein_into(c: &[f64], control: &mut Vec<f64>) {
    let n = c.len() - 1;
    control.clear();
    control.extend((0..=n).map(|j| {
        (0..=j)
            .map(|k| binomial(j, k) / binomial(n, k) * c[k])
            .sum::<f64>()
    }));
}

/// Bernstein control points to monomial coefficients.
pub(super) fn bernstein_to_monomial(b: &[f64]) -> Vec<f64> {
    let n = b.len() - 1;
    (0..=n)
        .map(|k| {
            let alt: f64 = (0..=k)
                .map(|j| {
                    let sign = alt_sign(k - j);
                    sign * binomial(k, j) * b[j]
                })
                .sum();
            binomial(n, k) * alt
        })
        .collect()
}

/// Monomial coefficients of `u -> p(a + len * u)` given those of `p`.
fn shift(c: &[f64], a: f64, len: f64) -> Vec<f64> {
    let n = c.len() - 1;
    (0..=n)
        .map(|i| {
            let s: f64 = (i..=n)
                .map(|k| c[k] * binomial(k, i) * a.powi((k - i) as i32))
                .sum();
            s * len.powi(i as i32)
        })
        .collect()
}

/// Monomial coefficients of the `order`-th derivative (with respect to s).
pub(super) fn derivative(c: &[f64], order: usize) -> Vec<f64> {
    let mut d = Vec::with_capacity(c.len());
    derivative_into(c, order, &mut d);
    d
}

/// [`derivative`] into `d` (cleared first), for loops that reuse it.
pub(super) fn derivative_into(c: &[f64], order: usize, d: &mut Vec<f64>) {
    d.clear();
    if order >= c.len() {
        d.push(0.0);
        return;
    }
    d.extend(
        (order..c.len()).map(|k| c[k] * ((k - order + 1)..=k).map(|f| f as f64).product::<f64>()),
    );
}

/// The linear map from the Bernstein control points of a degree-n polynomial on [0, 1] to the
/// control points of its restriction to [a, a + len], reparametrised on [0, 1].
pub(super) fn subdivision_matrix(n: usize, a: f64, len: f64) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n + 1, n + 1);
    for col in 0..=n {
        let mut e = vec![0.0; n + 1];
        e[col] = 1.0;
        let sub = monomial_to_bernstein(&shift(&bernstein_to_monomial(&e), a, len));
        for (row, v) in sub.into_iter().enumerate() {
            m[(row, col)] = v;
        }
    }
    m
}

/// A guaranteed upper bound of `max |p(s)|` on [0, 1] for monomial coefficients `c`, from
/// the control points of `pieces` equal sub-intervals.
pub(super) fn abs_bound(c: &[f64], pieces: usize) -> f64 {
    let len = 1.0 / pieces as f64;
    (0..pieces)
        .flat_map(|k| monomial_to_bernstein(&shift(c, k as f64 * len, len)))
        .fold(0.0, |m: f64, b| m.max(b.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn horner(c: &[f64], s: f64) -> f64 {
        c.iter().rev().fold(0.0, |acc, &ck| acc * s + ck)
    }

    #[test]
    fn pascal_table_is_the_product_formula() {
        for n in 0..PASCAL_ROWS + 3 {
            for k in 0..=n + 1 {
                let product = if k > n {
                    0.0
                } else {
                    (0..k.min(n - k)).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
                };
                assert_eq!(binomial(n, k), product, "C({n}, {k})");
            }
        }
        assert_eq!(binomial(33, 16), 1_166_803_110.0);
    }

    #[test]
    fn conversions_round_trip_and_subdivide() {
        let c = [0.3, -1.2, 2.5, 0.7, -3.1, 1.9, 0.4, -0.8];
        let b = monomial_to_bernstein(&c);
        for (x, y) in bernstein_to_monomial(&b).iter().zip(&c) {
            assert!((x - y).abs() < 1e-12);
        }
        // Endpoint interpolation of the Bernstein form.
        assert!((b[0] - horner(&c, 0.0)).abs() < 1e-12);
        assert!((b[7] - horner(&c, 1.0)).abs() < 1e-12);
        // The sub-interval map gives control points of p restricted to [0.25, 0.75].
        let s = subdivision_matrix(7, 0.25, 0.5);
        let sub = s * nalgebra::DVector::from_column_slice(&b);
        let sub_c = bernstein_to_monomial(sub.as_slice());
        for u in [0.0, 0.3, 1.0] {
            assert!((horner(&sub_c, u) - horner(&c, 0.25 + 0.5 * u)).abs() < 1e-12);
        }
        assert_eq!(derivative(&c, 2)[0], 2.0 * 2.5);
        assert_eq!(derivative(&c, 7), vec![-0.8 * 5040.0]);
        assert_eq!(derivative(&c, 8), vec![0.0]);
    }

    #[test]
    fn bound_is_guaranteed_and_tightens() {
        // 30 s^2 (1 - s)^2 peaks at 30/16; one Bézier piece bounds it by 5.
        let c = [0.0, 0.0, 30.0, -60.0, 30.0];
        let exact = 30.0 / 16.0;
        assert!((abs_bound(&c, 1) - 5.0).abs() < 1e-12);
        let b16 = abs_bound(&c, 16);
        assert!(b16 >= exact && b16 < exact * 1.01, "{b16}");
    }
}
