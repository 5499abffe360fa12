//! SI dimensions and the dimensional check of expressions.
//!
//! A [`Dimension`] is a vector of exponents of the seven SI base units.
//! Exponents are stored doubled so that a square root of any dimension is
//! exact (`√(m)` is `m^(1/2)`). Checking an expression returns its dimension
//! or the first place where two terms that are added, subtracted or compared
//! disagree.

use crate::syntax::ast::{Expr, ExprKind, Func, UnitFactor};
use crate::syntax::span::Span;
use std::collections::HashMap;
use std::fmt;

/// The SI base units, in the order of [`Dimension`]'s exponents.
pub const BASE_UNITS: [&str; 7] = ["kg", "m", "s", "A", "K", "mol", "cd"];

/// Exponents of the SI base units, doubled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Dimension([i32; 7]);

impl Dimension {
    /// Dimensionless.
    pub fn one() -> Self {
        Dimension::default()
    }

    /// The dimension written as unit factors (`kg m^-1 s^-2`); `None` for an
    /// unknown unit name.
    pub fn from_units(factors: &[UnitFactor]) -> Option<Self> {
        let mut d = Dimension::one();
        for f in factors {
            let i = BASE_UNITS.iter().position(|u| *u == f.unit)?;
            d.0[i] = d.0[i].checked_add(f.exponent.checked_mul(2)?)?;
        }
        Some(d)
    }

    fn combine(self, other: Dimension, sign: i32) -> Dimension {
        let mut d = self;
        for (a, b) in d.0.iter_mut().zip(other.0) {
            *a = a.saturating_add(sign.saturating_mul(b));
        }
        d
    }

    fn scale(self, n: i64) -> Dimension {
        let n = n.clamp(i32::MIN as i64, i32::MAX as i64) as i32;
        let mut d = self;
        for a in d.0.iter_mut() {
            *a = a.saturating_mul(n);
        }
        d
    }

    fn half(self) -> Dimension {
        let mut d = self;
        for a in d.0.iter_mut() {
            *a /= 2;
        }
        d
    }

    /// `self^(p/q)`, if every exponent stays a multiple of ½.
    fn rational_power(self, p: i64, q: u32) -> Option<Dimension> {
        let mut d = self;
        for a in d.0.iter_mut() {
            let scaled = i64::from(*a).checked_mul(p)?;
            if scaled % i64::from(q) != 0 {
                return None;
            }
            *a = i32::try_from(scaled / i64::from(q)).ok()?;
        }
        Some(d)
    }

    fn halvable(self) -> bool {
        self.0.iter().all(|a| a % 2 == 0)
    }

    /// Whether this is dimensionless.
    pub fn is_one(self) -> bool {
        self.0.iter().all(|a| *a == 0)
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_one() {
            return f.write_str("1");
        }
        let mut first = true;
        for (unit, e2) in BASE_UNITS.iter().zip(self.0) {
            if e2 == 0 {
                continue;
            }
            if !first {
                f.write_str(" ")?;
            }
            first = false;
            match (e2 % 2 == 0, e2 / 2) {
                (true, 1) => write!(f, "{unit}")?,
                (true, e) => write!(f, "{unit}^{e}")?,
                (false, _) => write!(f, "{unit}^({e2}/2)")?,
            }
        }
        Ok(())
    }
}

/// Two things that must have the same dimension do not.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mismatch {
    /// What disagrees (e.g. "terms of a sum").
    pub what: &'static str,
    /// The left operand and its dimension.
    pub left: (Span, Dimension),
    /// The right operand and its dimension.
    pub right: (Span, Dimension),
}

/// The dimension of `e` given the symbols' dimensions.
pub fn dimension_of(e: &Expr, symbols: &HashMap<String, Dimension>) -> Result<Dimension, Mismatch> {
    Ok(match &e.kind {
        ExprKind::Number(_) => Dimension::one(),
        ExprKind::Symbol(s) => symbols.get(s).copied().unwrap_or_default(),
        ExprKind::Neg(a) => dimension_of(a, symbols)?,
        ExprKind::Add(a, b) | ExprKind::Sub(a, b) => {
            let (da, db) = (dimension_of(a, symbols)?, dimension_of(b, symbols)?);
            if is_zero_literal(a) {
                return Ok(db);
            }
            if !is_zero_literal(b) {
                same("terms of a sum", a.span, da, b.span, db)?;
            }
            da
        }
        ExprKind::Mul(a, b) => dimension_of(a, symbols)?.combine(dimension_of(b, symbols)?, 1),
        ExprKind::Div(a, b) => dimension_of(a, symbols)?.combine(dimension_of(b, symbols)?, -1),
        ExprKind::Pow(a, n) => match &a.kind {
            // x^(p/q) as a whole: (m^(1/3))^3 is m although m^(1/3) has no
            // SI dimension of its own.
            ExprKind::Call(f, x) if matches!(f.value, Func::Root(_)) => {
                let Func::Root(q) = f.value else {
                    unreachable!()
                };
                root_dimension(x, symbols, n.value, q)?
            }
            _ => dimension_of(a, symbols)?.scale(n.value),
        },
        ExprKind::Call(func, a) => {
            let d = dimension_of(a, symbols)?;
            match func.value {
                Func::Abs => d,
                Func::Root(q) => root_dimension(a, symbols, 1, q)?,
                f if f.is_transcendental() => {
                    if !d.is_one() {
                        return Err(Mismatch {
                            what: "function argument (must be dimensionless)",
                            left: (a.span, d),
                            right: (a.span, Dimension::one()),
                        });
                    }
                    Dimension::one()
                }
                Func::Sqrt if d.halvable() => d.half(),
                // A root of m^(1/2) would need quarter exponents: report it as
                // a mismatch with the nearest representable dimension.
                _ => {
                    return Err(Mismatch {
                        what: "radicand with a half-integer exponent",
                        left: (a.span, d),
                        right: (a.span, d.half()),
                    })
                }
            }
        }
    })
}

/// The dimension of `x^(p/q)`, or a mismatch when it has none in SI units.
fn root_dimension(
    x: &Expr,
    symbols: &HashMap<String, Dimension>,
    p: i64,
    q: u32,
) -> Result<Dimension, Mismatch> {
    let d = dimension_of(x, symbols)?;
    d.rational_power(p, q).ok_or(Mismatch {
        what: "a fractional power of a dimension that has no SI form (exponents must stay multiples of 1/2)",
        left: (x.span, d),
        right: (x.span, d.scale(p)),
    })
}

/// Whether `e` is the literal `0`, which has every dimension (`x < 0`).
pub fn is_zero_literal(e: &Expr) -> bool {
    matches!(&e.kind, ExprKind::Number(q) if *q == 0)
}

/// `Ok` when the two dimensions agree.
pub fn same(
    what: &'static str,
    ls: Span,
    l: Dimension,
    rs: Span,
    r: Dimension,
) -> Result<(), Mismatch> {
    if l == r {
        Ok(())
    } else {
        Err(Mismatch {
            what,
            left: (ls, l),
            right: (rs, r),
        })
    }
}
