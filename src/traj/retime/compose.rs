//! Polynomial composition: how a retimed piece gets its exact coefficients.

/// Monomial coefficients of `outer(inner(σ))`, `(deg outer)(deg inner) + 1` of them, left in
/// `acc`. Horner's rule on polynomials: no cancellation beyond that of evaluating `outer`
/// itself. Retiming composes every interval of every joint with a linear or a quadratic
/// `inner`; those get loops of a fixed length.
pub(super) fn compose_into(outer: &[f64], inner: &[f64], acc: &mut Vec<f64>) {
    match *inner {
        [a, b] => compose_with(outer, &[a, b], acc),
        [a, b, c] => compose_with(outer, &[a, b, c], acc),
        _ => compose_with(outer, inner, acc),
    }
}

/// Each Horner step multiplies in place, highest coefficient first, so that the lower ones it
/// reads are still the previous step's. `acc` holds the coefficients behind `inner_degree`
/// zeros, so every product reads a full window and needs no bounds of its own.
#[inline(always)]
fn compose_with(outer: &[f64], inner: &[f64], acc: &mut Vec<f64>) {
    let inner_degree = inner.len() - 1;
    acc.clear();
    acc.resize((outer.len() - 1) * inner_degree + 1 + inner_degree, 0.0);
    acc[inner_degree] = outer[outer.len() - 1];
    // Entries past the current length are still zero, so a window may reach them.
    let mut len = 1;
    for &c in outer.iter().rev().skip(1) {
        len += inner_degree;
        for i in (0..len).rev() {
            acc[i + inner_degree] = acc[i..=i + inner_degree]
                .iter()
                .zip(inner.iter().rev())
                .fold(0.0, |sum, (a, r)| sum + a * r);
        }
        acc[inner_degree] += c;
    }
    acc.drain(..inner_degree);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`compose_into`] returning a new vector.
    fn compose(outer: &[f64], inner: &[f64]) -> Vec<f64> {
        let mut acc = Vec::new();
        compose_into(outer, inner, &mut acc);
        acc
    }

    /// `p(σ)` by Horner's rule.
    fn horner(p: &[f64], s: f64) -> f64 {
        p.iter().rev().fold(0.0, |acc, &c| acc * s + c)
    }

    #[test]
    fn composition_matches_evaluation() {
        let outer = [0.3, -1.2, 2.5, 0.7, -3.1, 1.9];
        let inner = [0.1, 0.6, 0.3];
        let c = compose(&outer, &inner);
        assert_eq!(c.len(), 11);
        for i in 0..=20 {
            let s = i as f64 / 20.0;
            let direct = horner(&outer, horner(&inner, s));
            assert!((horner(&c, s) - direct).abs() < 1e-14, "{s}");
        }
        // A linear inner polynomial is a shift and scale: p(2 + 3σ) for p = σ² is 4 + 12σ + 9σ².
        assert_eq!(compose(&[0.0, 0.0, 1.0], &[2.0, 3.0]), vec![4.0, 12.0, 9.0]);
        assert_eq!(compose(&[5.0], &[1.0, 2.0]), vec![5.0]);
    }
}
