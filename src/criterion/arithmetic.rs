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
use super::point::Point;
use super::range::{EvalError, RangeError};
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
    /// Whether the value is NaN (an interval: either end).
    pub fn is_nan(&self) -> bool {
        match self {
            Value::F32(x) => x.is_nan(),
            Value::F64(x) => x.is_nan(),
            Value::DoubleDouble(x) => x.hi.is_nan(),
            Value::Mpfr(x) => x.as_float().is_nan(),
            Value::Interval(x) => x.floats().0.is_nan() || x.floats().1.is_nan(),
        }
    }

    /// Whether the value is finite (an interval: its upper end).
    pub fn is_finite(&self) -> bool {
        match self {
            Value::F32(x) => x.is_finite(),
            Value::F64(x) => x.is_finite(),
            Value::DoubleDouble(x) => x.hi.is_finite(),
            Value::Mpfr(x) => x.as_float().is_finite(),
            Value::Interval(x) => x.floats().1.is_finite(),
        }
    }

    /// Whether the value is zero (an interval: its upper end, so that
    /// the whole enclosure is zero).
    pub fn is_zero(&self) -> bool {
        match self {
            Value::F32(x) => *x == 0.0,
            Value::F64(x) => *x == 0.0,
            Value::DoubleDouble(x) => x.hi == 0.0,
            Value::Mpfr(x) => x.as_float().is_zero(),
            Value::Interval(x) => x.floats().1.is_zero(),
        }
    }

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

impl Value {
    /// The value as [`Display`](fmt::Display) prints it, but with at most
    /// `digits` significant digits: rounded to nearest, an interval's ends
    /// outward (so it still encloses the result). A value that prints with
    /// no more digits than that is printed as usual.
    pub fn to_string_digits(&self, digits: usize) -> String {
        let digits = digits.max(1);
        // MPFR prints as many digits as its precision holds: known without
        // printing them (a million bits would be 301,030 digits).
        let native = match self {
            Value::Mpfr(x) => Some(x.as_float().prec()),
            Value::Interval(x) => Some(x.floats().0.prec()),
            _ => None,
        }
        .map(|bits| Precision::new(u64::from(bits)).map_or(usize::MAX, Precision::decimal_digits));
        match native {
            Some(n) if n <= digits => return self.to_string(),
            Some(_) => {}
            None => {
                let full = self.to_string();
                if significant_digits(&full) <= digits {
                    return full;
                }
            }
        }
        let nearest =
            |x: &Float| super::mpfr::float_to_decimal(x, digits, rug::float::Round::Nearest);
        match self {
            Value::F32(x) => nearest(&Float::with_val(24, *x)),
            Value::F64(x) => nearest(&Float::with_val(53, *x)),
            Value::DoubleDouble(x) => nearest(&(Float::with_val(2200, x.hi) + x.lo)),
            Value::Mpfr(x) => nearest(x.as_float()),
            Value::Interval(x) => {
                let (lo, hi) = x.floats();
                format!(
                    "[{}, {}]",
                    super::mpfr::float_to_decimal(lo, digits, rug::float::Round::Down),
                    super::mpfr::float_to_decimal(hi, digits, rug::float::Round::Up)
                )
            }
        }
    }
}

/// The most significant digits of any number in `text` (the digits of a
/// mantissa, leading zeros not counted), for [`Value::to_string_digits`].
fn significant_digits(text: &str) -> usize {
    text.split(|c: char| {
        !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+')
    })
    .map(|number| {
        let mantissa = number.split(['e', 'E']).next().unwrap_or("");
        mantissa
            .chars()
            .filter(char::is_ascii_digit)
            .skip_while(|&c| c == '0')
            .count()
    })
    .max()
    .unwrap_or(0)
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::F32(x) => f.write_str(&shortest_f32(*x)),
            Value::F64(x) => f.write_str(&shortest_f64(*x)),
            Value::DoubleDouble(x) => {
                let digits = dd_right_digits(x.hi);
                // The shortest round trip of hi is right to its last digit
                // unless hi is subnormal (or nearly), with fewer bits.
                if !x.hi.is_finite() || (x.lo == 0.0 && digits >= 17) {
                    f.write_str(&shortest_f64(x.hi))
                } else {
                    let sum = Float::with_val(2200, x.hi) + x.lo;
                    f.write_str(&sum.to_string_radix(10, Some(digits)))
                }
            }
            Value::Mpfr(x) => fmt::Display::fmt(x, f),
            Value::Interval(x) => fmt::Display::fmt(x, f),
        }
    }
}

/// The significant decimal digits of a double-double Δt with high word
/// `hi` that are right: rounded to that many digits, it is within one unit
/// of the last digit of the exact bound.
///
/// Two things limit them. The evaluation is within 2⁻⁹⁶ relative of the
/// exact bound (the bound `correct` and the scene's choice rely on). And
/// the value is a sum of two binary64 numbers, both multiples of 2⁻¹⁰⁷⁴:
/// with hi ∈ [2ᵉ, 2ᵉ⁺¹), rounding the low word into the subnormals (from
/// e < −969 on) costs up to 2⁻¹⁰⁷⁵ absolute, 2^−(e+1075) relative. With ε
/// the sum of the two, rounding to d digits errs by at most half a unit of
/// the last digit plus ε, which stays within a unit as long as
/// ε ≤ ½·10⁻ᵈ: d = ⌊log₁₀(½/ε)⌋, 28 for a normal result, 22 at 2⁻¹⁰⁰⁰.
pub fn dd_right_digits(hi: f64) -> usize {
    let e = super::arith::split_f64(hi.abs()).1;
    let epsilon = 2f64.powi(-96) + 2f64.powi(-((e + 1075).clamp(0, 1000) as i32));
    ((0.5 / epsilon).log10().floor() as usize).max(1)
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

    /// Δt with b, c and Z at `point`, refusing a Δt this arithmetic
    /// cannot represent ([`RangeError`]). A typed point is read as the
    /// arithmetic reads inputs ([`Point::from_typed`]).
    pub fn bound_at(&mut self, point: &Point) -> Result<Bound<Value>, EvalError> {
        let bound = match point {
            Point::Binary64(p) => self.bound(p),
            Point::Typed(t) => match &mut self.kind {
                Kind::DoubleDouble(ws) => ws.bound_typed(t).map(Value::DoubleDouble),
                Kind::Mpfr(ws) => ws.bound_typed(t).map(Value::Mpfr),
                Kind::Interval(ws) => ws.bound_typed(t).map(Value::Interval),
                _ => {
                    let point = Point::from_typed(self.arithmetic, (**t).clone())?;
                    return self.bound_at(&point);
                }
            },
        };
        if let Bound::Limited(limit) = &bound {
            RangeError::check(self.arithmetic, &limit.dt)?;
        }
        Ok(bound)
    }

    /// Δt only at `point` (`None` when there is no limit), refusing a Δt
    /// this arithmetic cannot represent.
    pub fn dt_at(&mut self, point: &Point) -> Result<Option<Value>, EvalError> {
        let dt = match point {
            Point::Binary64(p) => self.dt(p),
            Point::Typed(t) => match &mut self.kind {
                Kind::DoubleDouble(ws) => ws.dt_typed(t).map(Value::DoubleDouble),
                Kind::Mpfr(ws) => ws.dt_typed(t).map(Value::Mpfr),
                Kind::Interval(ws) => ws.dt_typed(t).map(Value::Interval),
                _ => {
                    let point = Point::from_typed(self.arithmetic, (**t).clone())?;
                    return self.dt_at(&point);
                }
            },
        };
        if let Some(dt) = &dt {
            RangeError::check(self.arithmetic, dt)?;
        }
        Ok(dt)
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
