//! Exact rational coefficients that do not allocate while they are small.
//!
//! The polynomials of a derivation have coefficients such as 1, −2 and 1/2
//! almost everywhere; holding each as a GMP rational costs two heap
//! allocations and a canonicalising gcd per operation, which dominated the
//! exact engine. A [`Coeff`] holds a reduced fraction of machine integers
//! and moves to a [`Rational`] only when a result does not fit, so nothing
//! is ever rounded: every operation is exact, with 128-bit intermediates.
//!
//! The representation is canonical (a value that fits is always `Small`,
//! reduced, with a positive denominator), so the derived equality and hash
//! are those of the rational number.

use rug::{Integer, Rational};
use std::cmp::Ordering;
use std::fmt;

/// An exact rational number.
#[derive(Clone, PartialEq, Eq, Hash)]
pub enum Coeff {
    /// `num / den` in lowest terms with `den ≥ 1` and `|num| ≤ i64::MAX`
    /// (so that negation never overflows).
    Small(i64, i64),
    /// Anything else, never a value that fits `Small`.
    Big(Box<Rational>),
}

impl Coeff {
    /// Zero.
    pub const ZERO: Coeff = Coeff::Small(0, 1);
    /// One.
    pub const ONE: Coeff = Coeff::Small(1, 1);

    /// The exact value `num / den` (`den ≠ 0`), in canonical form.
    fn from_i128(num: i128, den: i128) -> Coeff {
        debug_assert!(den != 0);
        let g = gcd_u128(num.unsigned_abs(), den.unsigned_abs()) as i128;
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            (n, d) = (-n, -d);
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) if n != i64::MIN => Coeff::Small(n, d),
            _ => Coeff::Big(Box::new(Rational::from((
                Integer::from(n),
                Integer::from(d),
            )))),
        }
    }

    /// A rational in canonical form.
    fn from_big(q: Rational) -> Coeff {
        match small_parts(&q) {
            Some((n, d)) => Coeff::Small(n, d),
            None => Coeff::Big(Box::new(q)),
        }
    }

    /// The value as a GMP rational.
    pub fn to_rational(&self) -> Rational {
        match self {
            Coeff::Small(n, d) => Rational::from((*n, *d)),
            Coeff::Big(q) => (**q).clone(),
        }
    }

    /// Whether this is 0.
    pub fn is_zero(&self) -> bool {
        matches!(self, Coeff::Small(0, _))
    }

    /// Whether this is 1.
    pub fn is_one(&self) -> bool {
        matches!(self, Coeff::Small(1, 1))
    }

    /// Whether this is negative.
    pub fn is_negative(&self) -> bool {
        match self {
            Coeff::Small(n, _) => *n < 0,
            Coeff::Big(q) => q.cmp0() == Ordering::Less,
        }
    }

    /// The sign: less, equal or greater than zero.
    pub fn cmp0(&self) -> Ordering {
        match self {
            Coeff::Small(n, _) => n.cmp(&0),
            Coeff::Big(q) => q.cmp0(),
        }
    }

    /// `-self`.
    pub fn neg(&self) -> Coeff {
        match self {
            Coeff::Small(n, d) => Coeff::Small(-n, *d),
            Coeff::Big(q) => Coeff::from_big(Rational::from(-&**q)),
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Coeff) -> Coeff {
        match (self, other) {
            (Coeff::Small(a, 1), Coeff::Small(b, 1)) => {
                Coeff::from_i128(*a as i128 + *b as i128, 1)
            }
            (Coeff::Small(a, b), Coeff::Small(c, d)) => Coeff::from_i128(
                *a as i128 * *d as i128 + *c as i128 * *b as i128,
                *b as i128 * *d as i128,
            ),
            _ => Coeff::from_big(self.to_rational() + other.to_rational()),
        }
    }

    /// `self - other`.
    pub fn sub(&self, other: &Coeff) -> Coeff {
        self.add(&other.neg())
    }

    /// `self · other`.
    pub fn mul(&self, other: &Coeff) -> Coeff {
        match (self, other) {
            (Coeff::Small(a, 1), Coeff::Small(b, 1)) => {
                Coeff::from_i128(*a as i128 * *b as i128, 1)
            }
            (Coeff::Small(a, b), Coeff::Small(c, d)) => {
                Coeff::from_i128(*a as i128 * *c as i128, *b as i128 * *d as i128)
            }
            _ => Coeff::from_big(self.to_rational() * other.to_rational()),
        }
    }

    /// `1 / self`; `None` for zero.
    pub fn recip(&self) -> Option<Coeff> {
        match self {
            Coeff::Small(0, _) => None,
            Coeff::Small(n, d) => Some(Coeff::Small(d * n.signum(), n.abs())),
            Coeff::Big(q) => Some(Coeff::from_big(Rational::from(q.recip_ref()))),
        }
    }

    /// `self / other`; `None` when `other` is zero.
    pub fn div(&self, other: &Coeff) -> Option<Coeff> {
        Some(self.mul(&other.recip()?))
    }

    /// What an operation on it costs, for the work limit of the algebra: 1
    /// for a small value; for a big one of `w` 64-bit words, `16 + w + w²/4`:
    /// the allocations every GMP operation makes, and the gcd that keeps a
    /// rational in lowest terms, which grows with the square of its size at
    /// the sizes met here.
    pub fn words(&self) -> u64 {
        match self {
            Coeff::Small(..) => 1,
            Coeff::Big(q) => {
                let w = u64::from(q.numer().significant_bits() + q.denom().significant_bits()) / 64;
                16 + w + w * w / 4
            }
        }
    }

    /// The numerator and denominator as GMP integers.
    pub fn parts(&self) -> (Integer, Integer) {
        match self {
            Coeff::Small(n, d) => (Integer::from(*n), Integer::from(*d)),
            Coeff::Big(q) => (q.numer().clone(), q.denom().clone()),
        }
    }
}

impl Default for Coeff {
    fn default() -> Self {
        Coeff::ZERO
    }
}

impl Ord for Coeff {
    fn cmp(&self, other: &Self) -> Ordering {
        match (self, other) {
            (Coeff::Small(a, b), Coeff::Small(c, d)) => {
                (*a as i128 * *d as i128).cmp(&(*c as i128 * *b as i128))
            }
            _ => self.to_rational().cmp(&other.to_rational()),
        }
    }
}

impl PartialOrd for Coeff {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl From<Rational> for Coeff {
    fn from(q: Rational) -> Self {
        Coeff::from_big(q)
    }
}

impl From<&Rational> for Coeff {
    /// Copies the GMP value only when it does not fit `Small`.
    fn from(q: &Rational) -> Self {
        match small_parts(q) {
            Some((n, d)) => Coeff::Small(n, d),
            None => Coeff::Big(Box::new(q.clone())),
        }
    }
}

/// Numerator and denominator of a (reduced) GMP rational when they fit
/// `Small`.
fn small_parts(q: &Rational) -> Option<(i64, i64)> {
    match (q.numer().to_i64(), q.denom().to_i64()) {
        (Some(n), Some(d)) if n != i64::MIN => Some((n, d)),
        _ => None,
    }
}

impl From<i64> for Coeff {
    fn from(n: i64) -> Self {
        Coeff::from_i128(n.into(), 1)
    }
}

impl From<(i64, i64)> for Coeff {
    /// `n / d`; `d` must not be zero.
    fn from((n, d): (i64, i64)) -> Self {
        Coeff::from_i128(n.into(), d.into())
    }
}

impl fmt::Debug for Coeff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl fmt::Display for Coeff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Coeff::Small(n, 1) => write!(f, "{n}"),
            Coeff::Small(n, d) => write!(f, "{n}/{d}"),
            Coeff::Big(q) => write!(f, "{q}"),
        }
    }
}

fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    // Operands are almost always below 2⁶⁴, where the hardware division of
    // the 64-bit loop is much cheaper than a 128-bit one.
    while a > u64::MAX as u128 || b > u64::MAX as u128 {
        if b == 0 {
            return a;
        }
        (a, b) = (b, a % b);
    }
    let (mut a, mut b) = (a as u64, b as u64);
    while b != 0 {
        (a, b) = (b, a % b);
    }
    if a == 0 {
        1
    } else {
        a as u128
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn big(n: &str, d: &str) -> Rational {
        Rational::from((
            n.parse::<Integer>().expect("integer"),
            d.parse::<Integer>().expect("integer"),
        ))
    }

    #[test]
    fn results_that_do_not_fit_move_to_gmp_and_back() {
        let max = Coeff::from(i64::MAX);
        let sum = max.add(&Coeff::ONE);
        assert!(matches!(sum, Coeff::Big(_)));
        assert_eq!(sum.to_rational(), big("9223372036854775808", "1"));
        assert_eq!(sum.sub(&Coeff::ONE), max);
        assert!(matches!(sum.sub(&Coeff::ONE), Coeff::Small(..)));
        // i64::MIN is kept out of `Small` so that negation cannot overflow.
        let min = Coeff::from(i64::MIN);
        assert!(matches!(min, Coeff::Big(_)));
        assert_eq!(min.neg().neg(), min);
        let tiny = Coeff::from((1, i64::MAX)).mul(&Coeff::from((1, 3)));
        assert_eq!(tiny.to_rational(), big("1", "27670116110564327421"));
        assert_eq!(tiny.recip().and_then(|r| r.recip()), Some(tiny));
    }

    #[test]
    fn canonical_forms_compare_and_hash_as_numbers() {
        assert_eq!(Coeff::from((2, -4)), Coeff::from((-1, 2)));
        assert_eq!(Coeff::from(big("6", "4")), Coeff::from((3, 2)));
        assert_eq!(Coeff::from((0, -7)), Coeff::ZERO);
        assert!(Coeff::ZERO.recip().is_none());
        assert_eq!(Coeff::from((-3, 4)).to_string(), "-3/4");
    }

    fn coeff() -> impl Strategy<Value = (Coeff, Rational)> {
        prop_oneof![
            (any::<i64>(), 1i64..=i64::MAX).prop_map(|(n, d)| Rational::from((n, d))),
            (-5i64..=5, 1i64..=4).prop_map(|(n, d)| Rational::from((n, d))),
            (any::<i64>(), any::<i64>(), 1i64..=i64::MAX)
                .prop_map(|(a, b, d)| Rational::from((Integer::from(a) * b, d))),
        ]
        .prop_map(|q| (Coeff::from(&q), q))
    }

    proptest! {
        #[test]
        fn arithmetic_agrees_with_gmp((a, p) in coeff(), (b, q) in coeff()) {
            prop_assert_eq!(a.add(&b).to_rational(), Rational::from(&p + &q));
            prop_assert_eq!(a.sub(&b).to_rational(), Rational::from(&p - &q));
            prop_assert_eq!(a.mul(&b).to_rational(), Rational::from(&p * &q));
            prop_assert_eq!(a.neg().to_rational(), Rational::from(-&p));
            prop_assert_eq!(a.cmp(&b), p.cmp(&q));
            prop_assert_eq!(a.cmp0(), p.cmp0());
            prop_assert_eq!(a.add(&b), Coeff::from(Rational::from(&p + &q)));
            if q != 0 {
                prop_assert_eq!(a.div(&b).map(|c| c.to_rational()), Some(Rational::from(&p / &q)));
            }
        }
    }
}
