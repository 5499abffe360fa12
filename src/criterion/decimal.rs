//! Numbers as they were typed: a [`Decimal`] keeps the text, its exact
//! value as a rational, and its correctly rounded binary64.
//!
//! The binary64 arithmetics take the binary64 of a decimal; the
//! arithmetics with more precision (double-double, MPFR, intervals) read
//! the exact value at their own precision, so `0.1` is one tenth, not
//! 0.1000000000000000055511151231257827…, and `1e-400` is not zero.
//!
//! The syntax is that of Rust's `f64` parser (`1`, `-0.5`, `.5`, `1.`,
//! `2.5e-3`, `1E+6`, `inf`, `nan`, in any case), so a text is a number for
//! every arithmetic or for none. Exact reading is bounded so that a typed
//! value cannot exhaust memory or time: at most [`MAX_DIGITS`] digits, and
//! a leading digit within 10^±[`MAX_DECIMAL_EXPONENT`]. Binary64 reading
//! ([`read_binary64`]) is bounded by nothing and allocates nothing.

use rug::{Complete, Integer, Rational};
use std::fmt;

/// The largest decimal exponent of the leading digit that exact reading
/// accepts (10^±10000 is far outside any physical quantity, and far inside
/// MPFR's exponent range).
pub const MAX_DECIMAL_EXPONENT: i64 = 10_000;

/// The most digits that exact reading accepts.
pub const MAX_DIGITS: usize = 10_000;

/// Why a text is not a number that can be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecimalProblem {
    /// Not a number in the accepted syntax.
    NotANumber,
    /// More digits than [`MAX_DIGITS`], or a leading digit beyond
    /// 10^±[`MAX_DECIMAL_EXPONENT`].
    TooLong,
}

impl fmt::Display for DecimalProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DecimalProblem::NotANumber => f.write_str("is not a number"),
            DecimalProblem::TooLong => write!(
                f,
                "has more than {MAX_DIGITS} digits or a decimal exponent beyond \
                 ±{MAX_DECIMAL_EXPONENT}, which exact arithmetic does not read"
            ),
        }
    }
}

/// A number as typed.
#[derive(Clone, Debug, PartialEq)]
pub struct Decimal {
    text: String,
    /// `None` for infinities and NaN.
    exact: Option<Rational>,
    binary64: f64,
}

/// What [`read_binary64`] finds out about a text without reading it exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Binary64Reading {
    /// The correctly rounded binary64 (round to nearest, ties to even).
    pub value: f64,
    /// Whether the decimal is exactly zero (all its digits are zeros).
    pub is_zero: bool,
    /// Whether the text starts with `-`.
    pub negative: bool,
    /// Whether the text is a finite number (not `inf` or `nan`), even if
    /// its binary64 is infinite.
    pub finite: bool,
}

/// The parts of a finite decimal in Rust's syntax.
struct Parts<'a> {
    negative: bool,
    integer: &'a str,
    fraction: &'a str,
    /// `None` when the exponent does not fit an `i64`.
    exponent: Option<i64>,
}

impl Parts<'_> {
    fn digits(&self) -> impl Iterator<Item = u8> + '_ {
        self.integer.bytes().chain(self.fraction.bytes())
    }

    fn is_zero(&self) -> bool {
        self.digits().all(|d| d == b'0')
    }
}

/// Splits a text that Rust's parser accepted; `None` for `inf` and `nan`.
fn parts(text: &str) -> Option<Parts<'_>> {
    let (negative, body) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    if body.starts_with(|c: char| c.is_ascii_alphabetic()) {
        return None;
    }
    let (mantissa, exponent) = match body.find(['e', 'E']) {
        Some(i) => (&body[..i], body[i + 1..].parse::<i64>().ok()),
        None => (body, Some(0)),
    };
    let (integer, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    Some(Parts {
        negative,
        integer,
        fraction,
        exponent,
    })
}

/// Reads `text` (trimmed) as binary64 only: its correctly rounded value,
/// whether the decimal is exactly zero and its sign, without allocating,
/// for the binary64 arithmetics.
pub fn read_binary64(text: &str) -> Result<Binary64Reading, DecimalProblem> {
    let text = text.trim();
    let value: f64 = text.parse().map_err(|_| DecimalProblem::NotANumber)?;
    let parts = parts(text);
    Ok(Binary64Reading {
        value,
        is_zero: parts.as_ref().is_some_and(Parts::is_zero),
        negative: text.starts_with('-'),
        finite: parts.is_some(),
    })
}

impl Decimal {
    /// Reads `text` (trimmed) exactly.
    pub fn parse(text: &str) -> Result<Decimal, DecimalProblem> {
        let text = text.trim();
        let binary64: f64 = text.parse().map_err(|_| DecimalProblem::NotANumber)?;
        let exact = match parts(text) {
            None => None,
            Some(p) => Some(exact(&p)?),
        };
        Ok(Decimal {
            text: text.to_string(),
            exact,
            binary64,
        })
    }

    /// The exact value of a binary64 number (a value computed in
    /// binary64), labelled with its shortest round-trip decimal.
    pub fn binary64(x: f64) -> Decimal {
        Decimal {
            text: super::arithmetic::shortest_f64(x),
            exact: Rational::from_f64(x),
            binary64: x,
        }
    }

    /// The shortest decimal that rounds to `x`, read exactly: what a value
    /// written in source code as a binary64 literal stands for.
    pub fn shortest(x: f64) -> Decimal {
        Decimal::parse(&super::arithmetic::shortest_f64(x)).unwrap_or_else(|_| Decimal::binary64(x))
    }

    /// The text as typed (trimmed).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The correctly rounded binary64 (round to nearest, ties to even): 0
    /// or ±∞ when the decimal lies beyond the binary64 range.
    pub fn to_f64(&self) -> f64 {
        self.binary64
    }

    /// Whether the value is a finite number (not an infinity or NaN).
    pub fn is_finite(&self) -> bool {
        self.exact.is_some()
    }

    /// Whether the value is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.exact.as_ref().is_some_and(|r| r.cmp0().is_eq())
    }

    /// Whether the value is below zero (−∞ included, −0 not).
    pub fn is_negative(&self) -> bool {
        match &self.exact {
            Some(r) => r.cmp0().is_lt(),
            None => self.binary64 < 0.0,
        }
    }

    /// Whether the value is a whole number.
    pub fn is_integer(&self) -> bool {
        self.exact.as_ref().is_some_and(|r| *r.denom() == 1)
    }

    /// Whether the binary64 is the decimal itself.
    pub fn is_binary64(&self) -> bool {
        match (&self.exact, Rational::from_f64(self.binary64)) {
            (Some(r), Some(b)) => *r == b,
            _ => false,
        }
    }

    /// The exact value, `None` for infinities and NaN.
    pub(crate) fn exact(&self) -> Option<&Rational> {
        self.exact.as_ref()
    }
}

impl fmt::Display for Decimal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// The exact value of a finite decimal within the bounds of exact reading.
fn exact(p: &Parts<'_>) -> Result<Rational, DecimalProblem> {
    if p.is_zero() {
        return Ok(Rational::new());
    }
    let digits: String = p
        .digits()
        .skip_while(|&d| d == b'0')
        .map(char::from)
        .collect();
    let exponent = p.exponent.ok_or(DecimalProblem::TooLong)?;
    // value = digits · 10^scale
    let scale = exponent
        .checked_sub(p.fraction.len() as i64)
        .ok_or(DecimalProblem::TooLong)?;
    let leading = scale.saturating_add(digits.len() as i64 - 1);
    if digits.len() > MAX_DIGITS || leading.abs() > MAX_DECIMAL_EXPONENT {
        return Err(DecimalProblem::TooLong);
    }
    let n = Integer::from_str_radix(&digits, 10).map_err(|_| DecimalProblem::NotANumber)?;
    let power = Integer::u_pow_u(10, scale.unsigned_abs() as u32).complete();
    let magnitude = if scale >= 0 {
        Rational::from(n * power)
    } else {
        Rational::from((n, power))
    };
    Ok(if p.negative { -magnitude } else { magnitude })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exact_of(text: &str) -> Rational {
        Decimal::parse(text).unwrap().exact.unwrap()
    }

    #[test]
    fn decimals_are_read_exactly() {
        assert_eq!(exact_of("0.1"), Rational::from((1, 10)));
        assert_eq!(exact_of("-2.50e1"), Rational::from(-25));
        assert_eq!(exact_of(".5"), Rational::from((1, 2)));
        assert_eq!(exact_of("1."), Rational::from(1));
        assert_eq!(exact_of("+3E-2"), Rational::from((3, 100)));
        assert_eq!(exact_of("0e99999999999999999999999"), Rational::new());
        let tiny = exact_of("1e-400");
        assert_eq!(
            tiny,
            Rational::from((1, Integer::u_pow_u(10, 400).complete()))
        );
        assert_eq!(Decimal::parse("1e-400").unwrap().to_f64(), 0.0);
    }

    #[test]
    fn the_syntax_is_that_of_binary64() {
        for bad in ["", "1e", "e5", "1_000", "0x10", "1.2.3", "--1", "1 2"] {
            assert_eq!(
                Decimal::parse(bad),
                Err(DecimalProblem::NotANumber),
                "{bad}"
            );
            assert_eq!(read_binary64(bad), Err(DecimalProblem::NotANumber), "{bad}");
        }
        for special in ["inf", "-Infinity", "NaN"] {
            let d = Decimal::parse(special).unwrap();
            assert!(!d.is_finite(), "{special}");
        }
    }

    #[test]
    fn exact_reading_is_bounded() {
        assert_eq!(Decimal::parse("1e-10001"), Err(DecimalProblem::TooLong));
        assert_eq!(
            Decimal::parse("1e99999999999999999999"),
            Err(DecimalProblem::TooLong)
        );
        assert!(Decimal::parse("1e-10000").is_ok());
        let long = "1".repeat(MAX_DIGITS + 1);
        assert_eq!(Decimal::parse(&long), Err(DecimalProblem::TooLong));
        // Binary64 reading has no such bound.
        assert_eq!(read_binary64("1e-10001").unwrap().value, 0.0);
        assert!(!read_binary64("1e-10001").unwrap().is_zero);
        assert!(read_binary64("-0.000").unwrap().is_zero);
    }

    #[test]
    fn binary64_values_keep_their_exact_value() {
        let d = Decimal::binary64(0.1);
        assert_eq!(d.exact.clone().unwrap(), Rational::from_f64(0.1).unwrap());
        assert_eq!(d.text(), "0.1");
        assert!(d.is_binary64());
        assert_eq!(Decimal::shortest(0.1).text(), "0.1");
        assert!(!Decimal::shortest(0.1).is_binary64());
    }
}
