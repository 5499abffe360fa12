//! Sets of possible signs, and the arithmetic of signs.
//!
//! A [`SignSet`] is the set of signs (negative, zero, positive) a quantity
//! may have. Certification (in [`super::context`]) works like Lean's
//! `positivity`: one small rule per operation, combining the sign sets of the
//! operands. A set of one sign is a certificate; `ALL` means "unknown".

use crate::syntax::ast::SignClass;
use serde::Serialize;
use std::fmt;

/// A set of possible signs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct SignSet(u8);

// `add`, `mul` and `neg` combine *sets* of signs (the signs a sum or product
// may have); they are not arithmetic on values, so the operator traits would
// mislead.
#[allow(clippy::should_implement_trait)]
impl SignSet {
    /// Only negative values.
    pub const NEG: SignSet = SignSet(1);
    /// Only zero.
    pub const ZERO: SignSet = SignSet(2);
    /// Only positive values.
    pub const POS: SignSet = SignSet(4);
    /// `>= 0`
    pub const NONNEG: SignSet = SignSet(6);
    /// `<= 0`
    pub const NONPOS: SignSet = SignSet(3);
    /// `!= 0`
    pub const NONZERO: SignSet = SignSet(5);
    /// Any sign: nothing is known.
    pub const ALL: SignSet = SignSet(7);
    /// No value at all (an undefined expression).
    pub const EMPTY: SignSet = SignSet(0);

    /// The set of signs allowed by a declared sign class.
    pub fn of_class(class: SignClass) -> SignSet {
        match class {
            SignClass::Positive => SignSet::POS,
            SignClass::Nonnegative => SignSet::NONNEG,
            SignClass::Negative => SignSet::NEG,
            SignClass::Nonpositive => SignSet::NONPOS,
            SignClass::Nonzero => SignSet::NONZERO,
            SignClass::Real => SignSet::ALL,
        }
    }

    /// The sign of a rational constant.
    pub fn of_rational(q: &rug::Rational) -> SignSet {
        SignSet::of_ordering(q.cmp0())
    }

    /// The sign of a number given as its comparison with zero.
    pub fn of_ordering(o: std::cmp::Ordering) -> SignSet {
        match o {
            std::cmp::Ordering::Less => SignSet::NEG,
            std::cmp::Ordering::Equal => SignSet::ZERO,
            std::cmp::Ordering::Greater => SignSet::POS,
        }
    }

    /// Whether every sign of `self` is in `other`.
    pub fn within(self, other: SignSet) -> bool {
        self.0 & !other.0 == 0
    }

    /// Whether `self` allows zero.
    pub fn may_be_zero(self) -> bool {
        self.0 & 2 != 0
    }

    /// Union of two sets.
    pub fn union(self, other: SignSet) -> SignSet {
        SignSet(self.0 | other.0)
    }

    /// Intersection of two sets.
    pub fn intersect(self, other: SignSet) -> SignSet {
        SignSet(self.0 & other.0)
    }

    fn singletons(self) -> impl Iterator<Item = i8> {
        [(-1i8, 1u8), (0, 2), (1, 4)]
            .into_iter()
            .filter(move |(_, bit)| self.0 & bit != 0)
            .map(|(s, _)| s)
    }

    fn of_sign(s: i8) -> SignSet {
        match s {
            -1 => SignSet::NEG,
            0 => SignSet::ZERO,
            _ => SignSet::POS,
        }
    }

    /// The signs a sum may have.
    pub fn add(self, other: SignSet) -> SignSet {
        let mut out = SignSet::EMPTY;
        for a in self.singletons() {
            for b in other.singletons() {
                out = out.union(match (a, b) {
                    (0, s) | (s, 0) => SignSet::of_sign(s),
                    (x, y) if x == y => SignSet::of_sign(x),
                    _ => SignSet::ALL,
                });
            }
        }
        out
    }

    /// The signs a product may have.
    pub fn mul(self, other: SignSet) -> SignSet {
        let mut out = SignSet::EMPTY;
        for a in self.singletons() {
            for b in other.singletons() {
                out = out.union(SignSet::of_sign(a * b));
            }
        }
        out
    }

    /// The signs of `-x`.
    pub fn neg(self) -> SignSet {
        SignSet::EMPTY
            .union(if self.0 & 1 != 0 {
                SignSet::POS
            } else {
                SignSet::EMPTY
            })
            .union(if self.0 & 4 != 0 {
                SignSet::NEG
            } else {
                SignSet::EMPTY
            })
            .union(SignSet(self.0 & 2))
    }

    /// The signs of `x^n`, `n >= 0` (one value raised, not `n` independent
    /// ones: `x²` is positive for `x ≠ 0`).
    pub fn pow(self, n: u32) -> SignSet {
        self.singletons().fold(SignSet::EMPTY, |acc, s| {
            let p = if n == 0 {
                1
            } else if n.is_multiple_of(2) {
                s * s
            } else {
                s
            };
            acc.union(SignSet::of_sign(p))
        })
    }

    /// The signs of `|x|`.
    pub fn abs(self) -> SignSet {
        self.pow(2)
    }

    /// The signs of `√x` for the nonnegative part of `self`.
    pub fn sqrt(self) -> SignSet {
        self.intersect(SignSet::NONNEG)
    }

    /// The words for this set, e.g. `> 0`.
    pub fn relation(self) -> &'static str {
        match self.0 {
            1 => "< 0",
            2 => "= 0",
            3 => "≤ 0",
            4 => "> 0",
            5 => "≠ 0",
            6 => "≥ 0",
            7 => "of unknown sign",
            _ => "undefined",
        }
    }

    /// A machine-readable name: `positive`, `nonnegative`, … or `unknown`.
    pub fn name(self) -> &'static str {
        match self.0 {
            1 => "negative",
            2 => "zero",
            3 => "nonpositive",
            4 => "positive",
            5 => "nonzero",
            6 => "nonnegative",
            7 => "unknown",
            _ => "undefined",
        }
    }
}

impl fmt::Display for SignSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.relation())
    }
}

#[cfg(test)]
mod tests {
    use super::SignSet as S;

    #[test]
    fn sums() {
        assert_eq!(S::POS.add(S::NONNEG), S::POS);
        assert_eq!(S::NONNEG.add(S::NONNEG), S::NONNEG);
        assert_eq!(S::POS.add(S::NEG), S::ALL);
        assert_eq!(S::ZERO.add(S::NEG), S::NEG);
    }

    #[test]
    fn products_and_powers() {
        assert_eq!(S::NEG.mul(S::NEG), S::POS);
        assert_eq!(S::NONZERO.mul(S::POS), S::NONZERO);
        assert_eq!(S::NONZERO.pow(2), S::POS);
        assert_eq!(S::ALL.pow(2), S::NONNEG);
        assert_eq!(S::ALL.pow(3), S::ALL);
        assert_eq!(S::NONPOS.neg(), S::NONNEG);
    }

    #[test]
    fn abs_and_sqrt() {
        assert_eq!(S::NONZERO.abs(), S::POS);
        assert_eq!(S::ALL.abs(), S::NONNEG);
        assert_eq!(S::NEG.abs(), S::POS);
        assert_eq!(S::ALL.sqrt(), S::NONNEG);
        assert_eq!(S::NEG.sqrt(), S::EMPTY);
    }
}
