//! The arithmetics by name (`--arith f64`, `mpfr:256`, …), a uniform value
//! type for printing their results, and an [`Evaluator`] that dispatches to
//! the right workspace.

use super::batch::dt_point_f64;
use super::bound::{Bound, Workspace};
use super::correct::CorrectWorkspace;
use super::dd::DoubleDouble;
use super::mpfr::{Interval, Mpfr, Precision, PrecisionError};
use super::native::{Naive, Scaled};
use super::params::Params;
use rug::Float;
use std::fmt;
use std::str::FromStr;

/// One point on the speed/accuracy trade.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Arithmetic {
    /// Binary32, the note's formula as written.
    F32,
    /// Binary64, the note's formula as written.
    F64Naive,
    /// Binary64 with exponent tracking: the default.
    F64,
    /// Double-double with exponent tracking.
    DoubleDouble,
    /// The correctly rounded binary64 of the exact bound.
    Correct,
    /// MPFR, round to nearest, at the given precision.
    Mpfr(Precision),
    /// MPFR interval arithmetic at the given precision.
    Interval(Precision),
}

/// An arithmetic name that could not be understood.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ArithmeticError {
    /// Not one of the known names.
    #[error("unknown arithmetic `{0}`; expected one of f32, f64-naive, f64, dd, correct, mpfr:BITS, interval:BITS")]
    Unknown(String),
    /// `mpfr:` or `interval:` followed by something that is not a number.
    #[error("`{0}` is not a number of bits (write e.g. mpfr:256)")]
    BadBits(String),
    /// A number of bits outside the supported range.
    #[error(transparent)]
    Precision(#[from] PrecisionError),
}

impl FromStr for Arithmetic {
    type Err = ArithmeticError;

    fn from_str(s: &str) -> Result<Arithmetic, ArithmeticError> {
        let bits = |text: &str| -> Result<Precision, ArithmeticError> {
            let bits: u64 = text
                .trim()
                .parse()
                .map_err(|_| ArithmeticError::BadBits(text.to_string()))?;
            Ok(Precision::new(bits)?)
        };
        match s.trim() {
            "f32" => Ok(Arithmetic::F32),
            "f64-naive" | "naive" => Ok(Arithmetic::F64Naive),
            "f64" => Ok(Arithmetic::F64),
            "dd" | "double-double" => Ok(Arithmetic::DoubleDouble),
            "correct" => Ok(Arithmetic::Correct),
            other => {
                if let Some(rest) = other.strip_prefix("mpfr:") {
                    Ok(Arithmetic::Mpfr(bits(rest)?))
                } else if let Some(rest) = other.strip_prefix("interval:") {
                    Ok(Arithmetic::Interval(bits(rest)?))
                } else {
                    Err(ArithmeticError::Unknown(other.to_string()))
                }
            }
        }
    }
}

impl fmt::Display for Arithmetic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Arithmetic::F32 => f.write_str("f32"),
            Arithmetic::F64Naive => f.write_str("f64-naive"),
            Arithmetic::F64 => f.write_str("f64"),
            Arithmetic::DoubleDouble => f.write_str("dd"),
            Arithmetic::Correct => f.write_str("correct"),
            Arithmetic::Mpfr(p) => write!(f, "mpfr:{}", p.bits()),
            Arithmetic::Interval(p) => write!(f, "interval:{}", p.bits()),
        }
    }
}

/// A number computed in one of the arithmetics.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A binary32 result.
    F32(f32),
    /// A binary64 result.
    F64(f64),
    /// A double-double result.
    DoubleDouble(DoubleDouble),
    /// An MPFR result.
    Mpfr(Mpfr),
    /// An enclosure.
    Interval(Interval),
}

/// The shortest decimal that reads back as the same binary64, in plain
/// notation for moderate magnitudes and scientific notation otherwise.
pub fn shortest_f64(x: f64) -> String {
    let magnitude = x.abs();
    if x.is_infinite() || x.is_nan() || x == 0.0 || (1e-4..1e16).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn shortest_f32(x: f32) -> String {
    let magnitude = x.abs();
    if x.is_infinite() || x.is_nan() || x == 0.0 || (1e-4..1e7).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl Value {
    /// The value rounded to the nearest binary64 (the midpoint of an interval).
    pub fn to_f64(&self) -> f64 {
        match self {
            Value::F32(x) => f64::from(*x),
            Value::F64(x) => *x,
            Value::DoubleDouble(x) => x.hi + x.lo,
            Value::Mpfr(x) => x.to_f64(),
            Value::Interval(x) => {
                let (lo, hi) = x.floats();
                (Float::with_val(lo.prec() + 1, lo + hi) / 2u32).to_f64()
            }
        }
    }
}

impl Value {
    /// The value as an MPFR number of the given precision (the midpoint of
    /// an interval), exact whenever the precision suffices.
    pub fn to_mpfr(&self, precision: Precision) -> Mpfr {
        let p = precision.bits();
        let x = match self {
            Value::F32(x) => Float::with_val(p, *x),
            Value::F64(x) => Float::with_val(p, *x),
            Value::DoubleDouble(x) => Float::with_val(p, x.hi) + x.lo,
            Value::Mpfr(x) => Float::with_val(p, x.as_float()),
            Value::Interval(x) => {
                let (lo, hi) = x.floats();
                Float::with_val(p, lo + hi) / 2u32
            }
        };
        Mpfr::from_float(x)
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::F32(x) => f.write_str(&shortest_f32(*x)),
            Value::F64(x) => f.write_str(&shortest_f64(*x)),
            Value::DoubleDouble(x) => {
                if x.lo == 0.0 || !x.hi.is_finite() {
                    f.write_str(&shortest_f64(x.hi))
                } else {
                    // 34 digits identify a 107-bit significand.
                    let sum = Float::with_val(2200, x.hi) + x.lo;
                    let s = sum.to_string_radix(10, Some(34));
                    f.write_str(&s)
                }
            }
            Value::Mpfr(x) => fmt::Display::fmt(x, f),
            Value::Interval(x) => fmt::Display::fmt(x, f),
        }
    }
}

/// Evaluates the bound repeatedly in one arithmetic, reusing its storage.
#[derive(Debug)]
pub struct Evaluator {
    arithmetic: Arithmetic,
    kind: Kind,
}

#[derive(Debug)]
enum Kind {
    F32(Workspace<Naive<f32>>),
    F64Naive(Workspace<Naive<f64>>),
    F64(Workspace<Scaled<f64>>),
    DoubleDouble(Workspace<DoubleDouble>),
    Correct(Box<CorrectWorkspace>),
    Mpfr(Workspace<Mpfr>),
    Interval(Workspace<Interval>),
}

impl Evaluator {
    /// Storage for `arithmetic`, allocated once.
    pub fn new(arithmetic: Arithmetic) -> Evaluator {
        let kind = match arithmetic {
            Arithmetic::F32 => Kind::F32(Workspace::new(())),
            Arithmetic::F64Naive => Kind::F64Naive(Workspace::new(())),
            Arithmetic::F64 => Kind::F64(Workspace::new(())),
            Arithmetic::DoubleDouble => Kind::DoubleDouble(Workspace::new(())),
            Arithmetic::Correct => Kind::Correct(Box::default()),
            Arithmetic::Mpfr(p) => Kind::Mpfr(Workspace::new(p)),
            Arithmetic::Interval(p) => Kind::Interval(Workspace::new(p)),
        };
        Evaluator { arithmetic, kind }
    }

    /// The arithmetic this evaluator uses.
    pub fn arithmetic(&self) -> Arithmetic {
        self.arithmetic
    }

    /// Δt with b, c and Z.
    pub fn bound(&mut self, params: &Params) -> Bound<Value> {
        match &mut self.kind {
            Kind::F32(ws) => ws.bound(params).map(|x| Value::F32(x.0)),
            Kind::F64Naive(ws) => ws.bound(params).map(|x| Value::F64(x.0)),
            Kind::F64(ws) => match ws.bound(params) {
                // Δt as the batch kernel computes it, so that every path
                // of `f64` gives the same number on one machine.
                Bound::Limited(mut limit) => {
                    limit.dt = Scaled(dt_point_f64(params));
                    Bound::Limited(limit).map(|x| Value::F64(x.0))
                }
                Bound::NoLimit => Bound::NoLimit,
            },
            Kind::DoubleDouble(ws) => ws.bound(params).map(Value::DoubleDouble),
            Kind::Correct(ws) => ws.bound(params).map(Value::F64),
            Kind::Mpfr(ws) => ws.bound(params).map(Value::Mpfr),
            Kind::Interval(ws) => ws.bound(params).map(Value::Interval),
        }
    }

    /// Δt only, or `None` when there is no limit.
    pub fn dt(&mut self, params: &Params) -> Option<Value> {
        match &mut self.kind {
            Kind::F32(ws) => ws.dt(params).map(|x| Value::F32(x.0)),
            Kind::F64Naive(ws) => ws.dt(params).map(|x| Value::F64(x.0)),
            Kind::F64(_) => (!params.has_no_limit()).then(|| Value::F64(dt_point_f64(params))),
            Kind::DoubleDouble(ws) => ws.dt(params).map(Value::DoubleDouble),
            Kind::Correct(ws) => ws.dt(params).map(Value::F64),
            Kind::Mpfr(ws) => ws.dt(params).map(Value::Mpfr),
            Kind::Interval(ws) => ws.dt(params).map(Value::Interval),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for name in [
            "f32",
            "f64-naive",
            "f64",
            "dd",
            "correct",
            "mpfr:2",
            "mpfr:1000000",
            "interval:77",
        ] {
            let a: Arithmetic = name.parse().unwrap();
            assert_eq!(a.to_string(), name);
        }
    }

    #[test]
    fn bad_names_are_explained() {
        assert!(matches!(
            "mpfr:1".parse::<Arithmetic>(),
            Err(ArithmeticError::Precision(_))
        ));
        assert!(matches!(
            "mpfr:1000001".parse::<Arithmetic>(),
            Err(ArithmeticError::Precision(_))
        ));
        assert!(matches!(
            "mpfr:many".parse::<Arithmetic>(),
            Err(ArithmeticError::BadBits(_))
        ));
        assert!(matches!(
            "f128".parse::<Arithmetic>(),
            Err(ArithmeticError::Unknown(_))
        ));
    }

    #[test]
    fn binary64_prints_the_shortest_round_trip() {
        for x in [
            1.3126147641194415e-3,
            0.1,
            1e-320,
            1.7976931348623157e308,
            6.0,
        ] {
            let text = shortest_f64(x);
            assert_eq!(text.parse::<f64>().unwrap(), x);
        }
        assert_eq!(shortest_f64(0.1), "0.1");
        assert_eq!(shortest_f64(1e-320), "1e-320");
    }
}
