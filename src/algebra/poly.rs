//! Sparse multivariate polynomials with exact rational coefficients.
//!
//! A [`Poly`] knows nothing about what its variables mean: symbols, square
//! roots and absolute values are all just [`Var`] indices here. The meaning
//! (and the reduction rules such as `s² → radicand`) lives in
//! [`super::context`]. Monomials are ordered lexicographically with variable 0
//! most significant, so the last entry of the map is the leading term, which
//! is what exact division needs.

use super::coeff::Coeff;
use rug::{Integer, Rational};
use std::cmp::Ordering;
use std::collections::BTreeMap;

/// A variable index.
pub type Var = u32;

/// A power product `x₀^e₀ · x₁^e₁ · …`, stored as `(var, exponent)` pairs
/// sorted by variable, exponents nonzero.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Monomial(Vec<(Var, u32)>);

impl Monomial {
    /// The monomial `1`.
    pub fn one() -> Self {
        Monomial(Vec::new())
    }

    /// The monomial `x^e` (`1` when `e == 0`).
    pub fn var(x: Var, e: u32) -> Self {
        if e == 0 {
            Monomial::one()
        } else {
            Monomial(vec![(x, e)])
        }
    }

    /// The `(var, exponent)` pairs, sorted by variable.
    pub fn factors(&self) -> &[(Var, u32)] {
        &self.0
    }

    /// Whether this is the monomial `1`.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// The exponent of `x`.
    pub fn exponent(&self, x: Var) -> u32 {
        self.0.iter().find(|(v, _)| *v == x).map_or(0, |(_, e)| *e)
    }

    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.0.iter().map(|(_, e)| e).sum()
    }

    /// The product of two monomials.
    pub fn mul(&self, other: &Monomial) -> Monomial {
        let mut out = Vec::with_capacity(self.0.len() + other.0.len());
        let (mut i, mut j) = (0, 0);
        while i < self.0.len() && j < other.0.len() {
            let (a, b) = (self.0[i], other.0[j]);
            match a.0.cmp(&b.0) {
                Ordering::Less => {
                    out.push(a);
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b);
                    j += 1;
                }
                Ordering::Equal => {
                    out.push((a.0, a.1 + b.1));
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&self.0[i..]);
        out.extend_from_slice(&other.0[j..]);
        Monomial(out)
    }

    /// `self / other` if `other` divides `self`.
    pub fn div(&self, other: &Monomial) -> Option<Monomial> {
        let mut out = Vec::with_capacity(self.0.len());
        let mut j = 0;
        for &(v, e) in &self.0 {
            if j < other.0.len() && other.0[j].0 < v {
                return None;
            }
            if j < other.0.len() && other.0[j].0 == v {
                let f = other.0[j].1;
                j += 1;
                match e.cmp(&f) {
                    Ordering::Less => return None,
                    Ordering::Equal => {}
                    Ordering::Greater => out.push((v, e - f)),
                }
            } else {
                out.push((v, e));
            }
        }
        (j == other.0.len()).then_some(Monomial(out))
    }

    /// The greatest common divisor of two monomials.
    pub fn gcd(&self, other: &Monomial) -> Monomial {
        Monomial(
            self.0
                .iter()
                .filter_map(|&(v, e)| {
                    let f = other.exponent(v);
                    (f > 0).then_some((v, e.min(f)))
                })
                .collect(),
        )
    }

    /// This monomial with the exponent of `x` set to `e`.
    pub fn with_exponent(&self, x: Var, e: u32) -> Monomial {
        let mut out: Vec<(Var, u32)> = self.0.iter().copied().filter(|(v, _)| *v != x).collect();
        if e > 0 {
            let at = out.partition_point(|(v, _)| *v < x);
            out.insert(at, (x, e));
        }
        Monomial(out)
    }
}

fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Ord for Monomial {
    /// Lexicographic order, variable 0 most significant.
    fn cmp(&self, other: &Self) -> Ordering {
        let (a, b) = (&self.0, &other.0);
        for i in 0..a.len().min(b.len()) {
            match a[i].0.cmp(&b[i].0) {
                // `a` has a more significant variable that `b` lacks.
                Ordering::Less => return Ordering::Greater,
                Ordering::Greater => return Ordering::Less,
                Ordering::Equal => match a[i].1.cmp(&b[i].1) {
                    Ordering::Equal => {}
                    unequal => return unequal,
                },
            }
        }
        a.len().cmp(&b.len())
    }
}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A bounded computation ran out of the work it was given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutOfWork;

/// A polynomial: monomials with nonzero rational coefficients.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Poly {
    terms: BTreeMap<Monomial, Coeff>,
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Self {
        Poly::default()
    }

    /// A constant.
    pub fn constant(c: impl Into<Coeff>) -> Self {
        let mut p = Poly::zero();
        p.add_term(Monomial::one(), c);
        p
    }

    /// The constant 1.
    pub fn one() -> Self {
        Poly::constant(Coeff::ONE)
    }

    /// The polynomial `x`.
    pub fn var(x: Var) -> Self {
        Poly::monomial(Monomial::var(x, 1), Coeff::ONE)
    }

    /// `c · m`.
    pub fn monomial(m: Monomial, c: impl Into<Coeff>) -> Self {
        let mut p = Poly::zero();
        p.add_term(m, c);
        p
    }

    /// Iterate over `(monomial, coefficient)` in increasing order.
    pub fn terms(&self) -> impl DoubleEndedIterator<Item = (&Monomial, &Coeff)> + '_ {
        self.terms.iter()
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// What it costs to touch every term once: per term 4 (the map entry
    /// and the monomial's allocation), one per variable of the monomial and
    /// the coefficient's [`Coeff::words`]. A product of `a` and `b` costs
    /// about `a.len()·b.weight() + b.len()·a.weight()`, which is what the
    /// work limit of the algebra charges.
    pub fn weight(&self) -> u64 {
        self.terms
            .iter()
            .map(|(m, c)| 4 + c.words() + m.0.len() as u64)
            .sum()
    }

    /// Whether there are no terms (the zero polynomial).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value if this polynomial is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.len() {
            0 => Some(Rational::new()),
            1 => {
                let (m, c) = self.terms.iter().next()?;
                m.is_one().then(|| c.to_rational())
            }
            _ => None,
        }
    }

    /// The only term, if there is exactly one.
    fn single_term(&self) -> Option<(&Monomial, &Coeff)> {
        (self.terms.len() == 1).then(|| self.terms.iter().next())?
    }

    /// The leading term in lexicographic order.
    pub fn leading(&self) -> Option<(&Monomial, &Coeff)> {
        self.terms.iter().next_back()
    }

    /// Add `c · m` in place.
    pub fn add_term(&mut self, m: Monomial, c: impl Into<Coeff>) {
        let c = c.into();
        if c.is_zero() {
            return;
        }
        match self.terms.entry(m) {
            std::collections::btree_map::Entry::Vacant(slot) => {
                slot.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut slot) => {
                let sum = slot.get().add(&c);
                if sum.is_zero() {
                    slot.remove();
                } else {
                    *slot.get_mut() = sum;
                }
            }
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Poly) -> Poly {
        let mut out = self.clone();
        out.add_assign(other);
        out
    }

    /// `self += other`, without copying `self`.
    pub fn add_assign(&mut self, other: &Poly) {
        for (m, c) in &other.terms {
            self.add_term(m.clone(), c.clone());
        }
    }

    /// `self - other`.
    pub fn sub(&self, other: &Poly) -> Poly {
        let mut out = self.clone();
        for (m, c) in &other.terms {
            out.add_term(m.clone(), c.neg());
        }
        out
    }

    /// `-self`.
    pub fn neg(&self) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, a)| (m.clone(), a.neg()))
                .collect(),
        }
    }

    /// `c · self`.
    pub fn scale(&self, c: impl Into<Coeff>) -> Poly {
        let c = c.into();
        if c.is_zero() {
            return Poly::zero();
        }
        if c.is_one() {
            return self.clone();
        }
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, a)| (m.clone(), a.mul(&c)))
                .collect(),
        }
    }

    /// `self · m`.
    pub fn mul_monomial(&self, m: &Monomial) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(n, a)| (n.mul(m), a.clone()))
                .collect(),
        }
    }

    /// `self · other` (no reduction of any kind).
    pub fn mul(&self, other: &Poly) -> Poly {
        // A single term multiplies every monomial of the other factor alike;
        // the lexicographic order is a monomial order, so no two products
        // collide and no coefficient can cancel.
        let single = self
            .single_term()
            .or_else(|| other.single_term().filter(|_| self.len() > 1));
        if let Some((m, a)) = single {
            let rest = if self.len() == 1 { other } else { self };
            return match (m.is_one(), a.is_one()) {
                (true, true) => rest.clone(),
                (true, false) => rest.scale(a.clone()),
                _ => Poly {
                    terms: rest
                        .terms
                        .iter()
                        .map(|(n, b)| (n.mul(m), a.mul(b)))
                        .collect(),
                },
            };
        }
        let mut out = Poly::zero();
        for (m, a) in &self.terms {
            for (n, b) in &other.terms {
                out.add_term(m.mul(n), a.mul(b));
            }
        }
        out
    }

    /// Exact quotient `self / d`, or `None` if `d` does not divide `self`.
    pub fn div_exact(&self, d: &Poly) -> Option<Poly> {
        let mut unlimited = u64::MAX;
        self.div_exact_within(d, &mut unlimited).ok().flatten()
    }

    /// [`Poly::div_exact`] that spends at most `work` (in the units of
    /// [`Poly::weight`]), taking off what it used; [`OutOfWork`] when that
    /// was not enough to decide.
    pub fn div_exact_within(&self, d: &Poly, work: &mut u64) -> Result<Option<Poly>, OutOfWork> {
        let Some((dm, dc)) = d.leading() else {
            return Ok(None);
        };
        let (d_len, d_weight) = (d.len() as u64, d.weight());
        let mut rest = self.clone();
        let mut quotient = Poly::zero();
        while let Some((rm, rc)) = rest.leading() {
            let (Some(qm), Some(qc)) = (rm.div(dm), rc.div(dc)) else {
                return Ok(None);
            };
            // Each round subtracts `qc·qm·d` from what is left: a product of
            // `qc` and `qm` with every term of `d`.
            let round = d_weight + d_len * (qc.words() + qm.0.len() as u64);
            *work = work.checked_sub(round).ok_or(OutOfWork)?;
            // rest -= qc · qm · d, in place.
            for (n, b) in &d.terms {
                rest.add_term(n.mul(&qm), qc.mul(b).neg());
            }
            quotient.add_term(qm, qc);
        }
        Ok(Some(quotient))
    }

    /// The highest power of `x` that occurs.
    pub fn degree_in(&self, x: Var) -> u32 {
        self.terms.keys().map(|m| m.exponent(x)).max().unwrap_or(0)
    }

    /// Whether `x` occurs at all.
    pub fn contains(&self, x: Var) -> bool {
        self.terms.keys().any(|m| m.exponent(x) > 0)
    }

    /// The coefficients `c_k` (free of `x`) such that `self = Σ c_k x^k`.
    pub fn coefficients_in(&self, x: Var) -> Vec<Poly> {
        let mut out = vec![Poly::zero(); self.degree_in(x) as usize + 1];
        for (m, c) in &self.terms {
            let k = m.exponent(x);
            out[k as usize].add_term(m.with_exponent(x, 0), c.clone());
        }
        out
    }

    /// The variables that occur, in increasing order.
    pub fn vars(&self) -> Vec<Var> {
        let mut vs: Vec<Var> = self
            .terms
            .keys()
            .flat_map(|m| m.factors().iter().map(|(v, _)| *v))
            .collect();
        vs.sort_unstable();
        vs.dedup();
        vs
    }

    /// The greatest common divisor of all monomials (`1` for zero).
    pub fn monomial_content(&self) -> Monomial {
        let mut it = self.terms.keys();
        let Some(first) = it.next() else {
            return Monomial::one();
        };
        it.fold(first.clone(), |g, m| g.gcd(m))
    }

    /// `self / m` for a monomial dividing every term.
    pub fn div_monomial(&self, m: &Monomial) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(n, a)| (n.div(m).unwrap_or_else(|| n.clone()), a.clone()))
                .collect(),
        }
    }

    /// The positive rational `q` such that `self / q` has coprime integer
    /// coefficients (`1` for zero).
    pub fn content(&self) -> Coeff {
        // Machine integers while they suffice; GMP when the lcm outgrows them.
        let mut num: u64 = 0;
        let mut den: u64 = 1;
        for c in self.terms.values() {
            let Coeff::Small(n, d) = c else {
                return self.content_big();
            };
            num = gcd_u64(num, n.unsigned_abs());
            let lcm = u128::from(den / gcd_u64(den, *d as u64)) * (*d as u128);
            match i64::try_from(lcm) {
                Ok(l) => den = l as u64,
                Err(_) => return self.content_big(),
            }
        }
        if num == 0 {
            return Coeff::ONE;
        }
        Coeff::from((num as i64, den as i64))
    }

    fn content_big(&self) -> Coeff {
        let mut num = Integer::new();
        let mut den = Integer::from(1);
        for c in self.terms.values() {
            let (n, d) = c.parts();
            num.gcd_mut(&n);
            den.lcm_mut(&d);
        }
        if num == 0 {
            return Coeff::ONE;
        }
        Coeff::from(Rational::from((num, den)))
    }

    /// Replace `x` by `value` everywhere.
    pub fn substitute(&self, x: Var, value: &Poly) -> Poly {
        let coefficients = self.coefficients_in(x);
        let mut out = Poly::zero();
        for c in coefficients.iter().rev() {
            out = out.mul(value).add(c);
        }
        out
    }

    /// Total degree (0 for zero).
    pub fn degree(&self) -> u32 {
        self.terms.keys().map(Monomial::degree).max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x() -> Poly {
        Poly::var(0)
    }
    fn y() -> Poly {
        Poly::var(1)
    }
    fn c(n: i64) -> Poly {
        Poly::constant(Rational::from(n))
    }

    #[test]
    fn expansion_of_a_square() {
        let s = x().add(&y());
        let sq = s.mul(&s);
        let expected = x()
            .mul(&x())
            .add(&x().mul(&y()).scale(Rational::from(2)))
            .add(&y().mul(&y()));
        assert_eq!(sq, expected);
        assert_eq!(sq.sub(&expected), Poly::zero());
    }

    #[test]
    fn a_single_term_factor_multiplies_like_any_other() {
        // 3x²y · (x + y + 1/2), term by term.
        let single = Poly::monomial(
            Monomial::var(0, 2).mul(&Monomial::var(1, 1)),
            Rational::from(3),
        );
        let sum = x().add(&y()).add(&Poly::constant(Rational::from((1, 2))));
        let mut expected = Poly::zero();
        for (m, c) in sum.terms() {
            let (sm, sc) = single.leading().expect("one term");
            expected.add_term(m.mul(sm), c.mul(sc));
        }
        assert_eq!(single.mul(&sum), expected);
        assert_eq!(sum.mul(&single), expected);
        assert_eq!(c(1).mul(&sum), sum);
        assert_eq!(sum.mul(&c(-2)), sum.scale(Rational::from(-2)));
        assert_eq!(single.mul(&Poly::zero()), Poly::zero());
        assert_eq!(Poly::zero().mul(&single), Poly::zero());
    }

    #[test]
    fn exact_division_succeeds_and_fails_correctly() {
        let a = x().add(&c(1));
        let b = x().sub(&y());
        assert_eq!(a.mul(&b).div_exact(&b), Some(a.clone()));
        assert_eq!(a.mul(&b).add(&c(1)).div_exact(&b), None);
    }

    #[test]
    fn lex_order_puts_variable_zero_first() {
        let m_x = Monomial::var(0, 1);
        let m_y3 = Monomial::var(1, 3);
        assert!(m_x > m_y3);
        assert!(Monomial::var(0, 2) > Monomial::var(0, 1).mul(&Monomial::var(1, 5)));
        assert!(Monomial::one() < m_y3);
    }

    #[test]
    fn coefficients_and_substitution() {
        // p = x^2 y + 3x + y
        let p = x()
            .mul(&x())
            .mul(&y())
            .add(&x().scale(Rational::from(3)))
            .add(&y());
        let cs = p.coefficients_in(0);
        assert_eq!(cs, vec![y(), c(3), y()]);
        // substitute x = y + 1
        let q = p.substitute(0, &y().add(&c(1)));
        let y1 = y().add(&c(1));
        assert_eq!(
            q,
            y1.mul(&y1)
                .mul(&y())
                .add(&y1.scale(Rational::from(3)))
                .add(&y())
        );
    }

    #[test]
    fn content_and_monomial_content() {
        let p = x()
            .mul(&y())
            .scale(Rational::from((4, 3)))
            .add(&x().mul(&x()).scale(Rational::from(2)));
        assert_eq!(p.content(), Coeff::from((2, 3)));
        assert_eq!(p.monomial_content(), Monomial::var(0, 1));
    }
}
