//! Sums of squares: an exact certificate that a polynomial is `≥ 0` for
//! every real value of its variables.
//!
//! The polynomial is written as `bᵀ G b` over a basis `b` of monomials (the
//! square roots of its terms with even exponents, highest degree first, the
//! constant `1` last), each term assigned to the entries of the Gram matrix
//! `G` whose basis products give it (shared evenly when several do). `G` is
//! then factored `L D Lᵀ` with exact rationals, completing one square at a
//! time; every pivot of `D` must be `≥ 0`, and a zero pivot must have a zero
//! row. The result is `p = Σ dₖ·ℓₖ²` with `dₖ ≥ 0`, expanded again and
//! compared with `p` before it is believed. When the last square is the
//! constant `1` with a positive weight, `p ≥ d > 0` everywhere: strictly
//! positive. This decides nonnegativity only for the Gram matrix chosen, so
//! a `None` proves nothing; it is a certificate search, not a decision
//! procedure.

use super::poly::{Monomial, Poly};
use rug::Rational;

/// Largest basis tried (the factorisation is cubic in it).
const MAX_BASIS: usize = 24;

/// `p = Σ weight · square²`, every weight `> 0`.
#[derive(Clone, Debug)]
pub struct SumOfSquares {
    /// The weighted squares.
    pub squares: Vec<(Rational, Poly)>,
    /// Whether a positive constant is among them (so `p > 0` everywhere).
    pub strict: bool,
}

/// `m` with every exponent halved, if every exponent is even.
fn half(m: &Monomial) -> Option<Monomial> {
    m.factors()
        .iter()
        .try_fold(Monomial::one(), |acc, &(v, e)| {
            (e % 2 == 0).then(|| acc.mul(&Monomial::var(v, e / 2)))
        })
}

/// A sum of squares equal to `p`, if the Gram matrix of its even terms is
/// positive semidefinite.
pub fn sum_of_squares(p: &Poly) -> Option<SumOfSquares> {
    if p.is_zero() {
        return None;
    }
    let mut basis: Vec<Monomial> = p.terms().filter_map(|(m, _)| half(m)).collect();
    basis.sort_by(|a, b| b.degree().cmp(&a.degree()).then_with(|| b.cmp(a)));
    basis.dedup();
    let n = basis.len();
    if n == 0 || n > MAX_BASIS {
        return None;
    }
    let mut gram = vec![vec![Rational::new(); n]; n];
    for (m, c) in p.terms() {
        let c = c.to_rational();
        let diagonal = basis.iter().position(|b| b.mul(b) == *m);
        if let Some(i) = diagonal {
            gram[i][i] += c;
            continue;
        }
        let pairs: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| basis[i].mul(&basis[j]) == *m)
            .collect();
        if pairs.is_empty() {
            return None;
        }
        // c·m = Σ over the pairs of 2·g_ij·b_i·b_j.
        let share = c / Rational::from(2 * pairs.len() as i64);
        for (i, j) in pairs {
            gram[i][j] += &share;
            gram[j][i] += &share;
        }
    }
    let mut squares = Vec::new();
    let mut strict = false;
    for k in 0..n {
        let pivot = gram[k][k].clone();
        if pivot < 0 {
            return None;
        }
        if pivot == 0 {
            if gram[k][k + 1..].iter().any(|g| *g != 0) {
                return None;
            }
            continue;
        }
        // ℓ = b_k + Σ_{j>k} (g_kj / g_kk) b_j
        let mut square = Poly::zero();
        for j in k..n {
            if gram[k][j] != 0 {
                square.add_term(basis[j].clone(), Rational::from(&gram[k][j] / &pivot));
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let update = Rational::from(&gram[i][k] * &gram[k][j]) / &pivot;
                gram[i][j] -= update;
            }
        }
        if basis[k].is_one() {
            strict = true;
        }
        squares.push((pivot, square));
    }
    // Expand and compare: the certificate is believed only if it is exact.
    let mut total = Poly::zero();
    for (w, s) in &squares {
        total.add_assign(&s.mul(s).scale(w.clone()));
    }
    (total.sub(p).is_zero()).then_some(SumOfSquares { squares, strict })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(v: u32) -> Poly {
        Poly::var(v)
    }

    #[test]
    fn a_perfect_square_and_a_positive_quadratic() {
        // x² − 2xy + y² = (x − y)²
        let (x, y) = (var(0), var(1));
        let p = x
            .mul(&x)
            .sub(&x.mul(&y).scale(Rational::from(2)))
            .add(&y.mul(&y));
        let s = sum_of_squares(&p).expect("a square");
        assert!(!s.strict);
        // x² + x + 1 = (x + 1/2)² + 3/4 > 0
        let q = x.mul(&x).add(&x).add(&Poly::one());
        let s = sum_of_squares(&q).expect("positive");
        assert!(s.strict);
    }

    #[test]
    fn indefinite_forms_have_no_certificate() {
        let (x, y) = (var(0), var(1));
        // x² − 3xy + y² takes negative values (x = y = 1).
        let p = x
            .mul(&x)
            .sub(&x.mul(&y).scale(Rational::from(3)))
            .add(&y.mul(&y));
        assert!(sum_of_squares(&p).is_none());
        // x³ has no even term to build a square from.
        assert!(sum_of_squares(&x.mul(&x).mul(&x)).is_none());
        // −x² is negative.
        assert!(sum_of_squares(&x.mul(&x).neg()).is_none());
    }
}
