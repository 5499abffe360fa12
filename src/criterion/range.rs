//! A computed bound that its arithmetic cannot represent ([`RangeError`]):
//! Δt is positive and finite whenever there is a limit, so an infinite
//! result is an overflow, a zero one an underflow, and NaN (from ∞/∞ in
//! the formula as written) neither; none of them is a number to print.
//!
//! "No limit" (σν = 0) is not an error but [`Bound::NoLimit`](super::Bound).

use super::arithmetic::{Arithmetic, Value};
use super::point::InputError;
use std::fmt;

/// How a computed Δt left its arithmetic's range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RangeKind {
    /// Δt rounded to infinity.
    Overflow,
    /// Δt rounded to zero.
    Underflow,
    /// Δt is NaN: an intermediate of the formula as written overflowed.
    NotANumber,
}

/// Δt out of the range of the arithmetic it was computed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub struct RangeError {
    /// The arithmetic.
    pub arithmetic: Arithmetic,
    /// What happened.
    pub kind: RangeKind,
}

impl fmt::Display for RangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.arithmetic;
        let (format, largest, smallest) = match a {
            Arithmetic::F32 => ("binary32", "3.4e38", "1.4e-45"),
            Arithmetic::Mpfr(_) | Arithmetic::Interval(_) => {
                ("MPFR", "2^1073741823", "2^-1073741824")
            }
            _ => ("binary64", "1.8e308", "4.9e-324"),
        };
        let naive = matches!(a, Arithmetic::F32 | Arithmetic::F64Naive);
        match self.kind {
            RangeKind::Overflow if naive => write!(
                f,
                "Δt overflows in {a}: the formula as written gives infinity (the bound, or one \
                 of its intermediates, is above the largest {format} value, about {largest}); \
                 use --arith f64, or mpfr:BITS"
            ),
            RangeKind::Overflow => write!(
                f,
                "Δt overflows in {a}: the bound is above the largest {format} value (about \
                 {largest} s); use --arith mpfr:BITS"
            ),
            RangeKind::Underflow if naive => write!(
                f,
                "Δt underflows in {a}: the formula as written gives 0 (the bound, or one of \
                 its intermediates, is below the smallest positive {format} value, about \
                 {smallest}); use --arith f64, or mpfr:BITS"
            ),
            RangeKind::Underflow => write!(
                f,
                "Δt underflows in {a}: the bound is below the smallest positive {format} value \
                 (about {smallest} s) and rounds to 0; use --arith mpfr:BITS"
            ),
            RangeKind::NotANumber => write!(
                f,
                "Δt is not a number in {a}: intermediates of the formula as written overflow \
                 ({largest} is the largest {format} value); use --arith f64, or mpfr:BITS"
            ),
        }
    }
}

impl RangeError {
    /// `Ok` when `dt`, a Δt computed in `arithmetic`, is a positive finite
    /// number (an interval: when its upper end is).
    pub fn check(arithmetic: Arithmetic, dt: &Value) -> Result<(), RangeError> {
        let kind = if dt.is_nan() {
            Some(RangeKind::NotANumber)
        } else if !dt.is_finite() {
            Some(RangeKind::Overflow)
        } else if dt.is_zero() {
            Some(RangeKind::Underflow)
        } else {
            None
        };
        match kind {
            Some(kind) => Err(RangeError { arithmetic, kind }),
            None => Ok(()),
        }
    }
}

/// Why a point could not be evaluated.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EvalError {
    /// An input the arithmetic cannot read.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A bound the arithmetic cannot represent.
    #[error(transparent)]
    Range(#[from] RangeError),
}

impl EvalError {
    /// The column at fault: the parameter, or `dt`.
    pub fn column(&self) -> &'static str {
        match self {
            EvalError::Input(e) => e.name().as_str(),
            EvalError::Range(_) => "dt",
        }
    }
}
