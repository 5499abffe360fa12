//! One point of the bound as an arithmetic reads it ([`Point`]), and why a
//! typed value cannot be read ([`InputError`]).
//!
//! The arithmetics with more precision than binary64 (`dd`, `mpfr:BITS`,
//! `interval:BITS`) read the exact decimals ([`TypedParams`]). The binary64
//! ones (`f64-naive`, `f64`, `correct`) read the correctly rounded binary64
//! of each decimal, and refuse a value that rounding would turn into
//! something else in kind: a nonzero decimal that rounds to 0, a finite one
//! that rounds to infinity. `f32` reads the binary64 and rounds it to
//! binary32 (two roundings, as a program that reads a double and stores a
//! float does), and refuses, in the same way, a value that becomes 0 or
//! infinity in binary32. Values that become subnormal are accepted: they
//! keep fewer significant bits, but are still the nearest numbers.

use super::arithmetic::Arithmetic;
use super::decimal::{read_binary64, Decimal, DecimalProblem};
use super::params::{ParamName, Params, RawParams};
use super::typed::{check_exact, TypedParams};
use std::fmt;

/// A binary floating-point format an arithmetic reads its inputs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// IEEE 754 binary64 (`f64-naive`, `f64`, `correct`).
    Binary64,
    /// IEEE 754 binary32 (`f32`).
    Binary32,
}

impl Format {
    fn name(self) -> &'static str {
        match self {
            Format::Binary64 => "binary64",
            Format::Binary32 => "binary32",
        }
    }

    fn smallest(self) -> &'static str {
        match self {
            Format::Binary64 => "about 4.9e-324",
            Format::Binary32 => "about 1.4e-45",
        }
    }

    fn largest(self) -> &'static str {
        match self {
            Format::Binary64 => "about 1.8e308",
            Format::Binary32 => "about 3.4e38",
        }
    }

    fn wider(self) -> &'static str {
        match self {
            Format::Binary64 => {
                "use --arith mpfr:BITS (or dd, interval:BITS), which reads the decimal exactly"
            }
            Format::Binary32 => "use --arith f64, or mpfr:BITS, which reads the decimal exactly",
        }
    }
}

/// What is wrong with a typed value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputProblem {
    /// Not a number, or too long to read exactly.
    Syntax(DecimalProblem),
    /// NaN or an infinity.
    NotFinite,
    /// Zero or negative where the derivation needs a positive value.
    NotPositive,
    /// Negative where zero is allowed (σ, η).
    Negative,
    /// ν is not exactly 0, 1 or 2.
    BadDimension,
    /// A nonzero value that rounds to 0 in the format.
    BelowRange(Format),
    /// A finite value that rounds to infinity in the format.
    AboveRange(Format),
}

/// A typed parameter value that cannot be read, with the text as typed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct InputError {
    name: ParamName,
    text: String,
    problem: InputProblem,
}

impl InputError {
    pub(crate) fn new(name: ParamName, text: &str, problem: InputProblem) -> InputError {
        InputError {
            name,
            text: text.to_string(),
            problem,
        }
    }

    /// The parameter.
    pub fn name(&self) -> ParamName {
        self.name
    }

    /// The value as typed.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// What is wrong with it.
    pub fn problem(&self) -> InputProblem {
        self.problem
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, text) = (self.name, &self.text);
        match self.problem {
            InputProblem::Syntax(DecimalProblem::NotANumber) => {
                write!(f, "`{text}` is not a number (parameter `{name}`)")
            }
            InputProblem::Syntax(p) => write!(f, "{name} = {text} {p}"),
            InputProblem::NotFinite => write!(f, "{name} = {text} is not a finite number"),
            InputProblem::NotPositive => write!(f, "{name} = {text} must be greater than zero"),
            InputProblem::Negative => write!(f, "{name} = {text} must not be negative"),
            InputProblem::BadDimension => write!(
                f,
                "{name} = {text} must be 0, 1 or 2 (the number of space dimensions minus one)"
            ),
            InputProblem::BelowRange(format) => write!(
                f,
                "{name} = {text} is below the smallest positive {} value ({}) and would be \
                 read as 0; {}",
                format.name(),
                format.smallest(),
                format.wider()
            ),
            InputProblem::AboveRange(format) => write!(
                f,
                "{name} = {text} is above the largest {} value ({}) and would be read as \
                 infinity; {}",
                format.name(),
                format.largest(),
                format.wider()
            ),
        }
    }
}

/// The eight inputs of one evaluation, in the form its arithmetic reads:
/// binary64 values, or the exact decimals.
#[derive(Clone, Debug, PartialEq)]
pub enum Point {
    /// Binary64 values (for every arithmetic, exactly these numbers).
    Binary64(Params),
    /// Decimals as typed, read exactly by the arithmetics with more
    /// precision than binary64.
    Typed(Box<TypedParams>),
}

impl Arithmetic {
    /// Whether the arithmetic reads typed decimals exactly (at its own
    /// precision) rather than their binary64 roundings.
    pub fn reads_decimals(self) -> bool {
        matches!(
            self,
            Arithmetic::DoubleDouble | Arithmetic::Mpfr(_) | Arithmetic::Interval(_)
        )
    }

    /// The format a binary arithmetic reads its inputs in.
    fn input_format(self) -> Option<Format> {
        match self {
            Arithmetic::F32 => Some(Format::Binary32),
            Arithmetic::F64Naive | Arithmetic::F64 | Arithmetic::Correct => Some(Format::Binary64),
            _ => None,
        }
    }
}

/// Whether `value`, the binary64 of a decimal that is zero (`is_zero`) or
/// not and finite or not, keeps its kind in `format`.
fn range_problem(value: f64, is_zero: bool, format: Format) -> Option<InputProblem> {
    let (rounded, infinite) = match format {
        Format::Binary64 => (value, value.is_infinite()),
        Format::Binary32 => {
            let x = value as f32;
            (f64::from(x), x.is_infinite())
        }
    };
    if infinite {
        Some(InputProblem::AboveRange(format))
    } else if rounded == 0.0 && !is_zero {
        Some(InputProblem::BelowRange(format))
    } else {
        None
    }
}

impl Point {
    /// Reads the eight texts, in the order of [`ParamName::ALL`], as
    /// `arithmetic` reads them, checking them in that order and reporting
    /// the first problem. For the binary arithmetics nothing is allocated
    /// unless ν is written as something other than a plain binary64 0, 1
    /// or 2.
    pub fn read(arithmetic: Arithmetic, texts: [&str; 8]) -> Result<Point, InputError> {
        let Some(format) = arithmetic.input_format() else {
            let mut decimals = Vec::with_capacity(8);
            for (name, text) in ParamName::ALL.into_iter().zip(texts) {
                let decimal = Decimal::parse(text)
                    .map_err(|p| InputError::new(name, text.trim(), InputProblem::Syntax(p)))?;
                // Checked here, in order, before a later value's syntax.
                check_exact(name, &decimal)?;
                decimals.push(decimal);
            }
            let decimals: [Decimal; 8] = decimals.try_into().expect("eight values");
            return TypedParams::new(decimals).map(|t| Point::Typed(Box::new(t)));
        };
        let mut raw = RawParams::default();
        for (name, text) in ParamName::ALL.into_iter().zip(texts) {
            let text = text.trim();
            let error = |problem| InputError::new(name, text, problem);
            let reading = read_binary64(text).map_err(|p| error(InputProblem::Syntax(p)))?;
            let problem = if !reading.finite {
                Some(InputProblem::NotFinite)
            } else if name == ParamName::Nu {
                let plain = ["0", "1", "2"].contains(&text);
                if plain {
                    None
                } else {
                    // Rare: read exactly, so 2.0000000000000001 is not 2.
                    let decimal =
                        Decimal::parse(text).map_err(|p| error(InputProblem::Syntax(p)))?;
                    check_exact(name, &decimal).err().map(|e| e.problem())
                }
            } else if reading.negative && !reading.is_zero {
                Some(if matches!(name, ParamName::Sigma | ParamName::Eta) {
                    InputProblem::Negative
                } else {
                    InputProblem::NotPositive
                })
            } else if reading.is_zero && !matches!(name, ParamName::Sigma | ParamName::Eta) {
                Some(InputProblem::NotPositive)
            } else {
                range_problem(reading.value, reading.is_zero, format)
            };
            if let Some(problem) = problem {
                return Err(error(problem));
            }
            // −0 becomes +0 in `Params::new`.
            raw.set(name, reading.value);
        }
        Ok(Point::Binary64(
            Params::new(raw).expect("every value was checked above"),
        ))
    }

    /// The point of `typed` as `arithmetic` reads it: the decimals
    /// themselves, or their binary64 values when those keep their kind.
    pub fn from_typed(arithmetic: Arithmetic, typed: TypedParams) -> Result<Point, InputError> {
        let Some(format) = arithmetic.input_format() else {
            return Ok(Point::Typed(Box::new(typed)));
        };
        let mut raw = RawParams::default();
        for name in ParamName::ALL {
            let d = typed.get(name);
            if let Some(problem) = range_problem(d.to_f64(), d.is_zero(), format) {
                return Err(InputError::new(name, d.text(), problem));
            }
            raw.set(name, d.to_f64());
        }
        Ok(Point::Binary64(
            Params::new(raw).expect("typed parameters were validated"),
        ))
    }

    /// True when η = 0: b and Z are then exactly zero.
    pub fn is_inviscid(&self) -> bool {
        match self {
            Point::Binary64(p) => p.eta() == 0.0,
            Point::Typed(t) => t.get(ParamName::Eta).is_zero(),
        }
    }

    /// True when σν = 0: there is no limit at all.
    pub fn has_no_limit(&self) -> bool {
        match self {
            Point::Binary64(p) => p.has_no_limit(),
            Point::Typed(t) => t.has_no_limit(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WATER: [&str; 8] = ["0.5", "0.5", "4", "1e-3", "0.0728", "2", "1e-3", "998.2"];

    fn with(name: ParamName, text: &'static str) -> [&'static str; 8] {
        let mut texts = WATER;
        texts[ParamName::ALL.iter().position(|&p| p == name).unwrap()] = text;
        texts
    }

    fn arith(name: &str) -> Arithmetic {
        name.parse().unwrap()
    }

    /// The allocation-free binary64 reading and the exact reading followed
    /// by rounding agree, errors included.
    #[test]
    fn both_ways_of_reading_binary64_agree() {
        let cases = [
            (ParamName::Sigma, "1e-400"),
            (ParamName::Sigma, "-1e-400"),
            (ParamName::Sigma, "1e400"),
            (ParamName::Sigma, "0"),
            (ParamName::Sigma, "-0"),
            (ParamName::H, "0.000"),
            (ParamName::H, "-1"),
            (ParamName::H, "inf"),
            (ParamName::H, "nan"),
            (ParamName::H, "1e-320"),
            (ParamName::H, "1e-50"),
            (ParamName::Rho, "1e39"),
            (ParamName::Nu, "2.0"),
            (ParamName::Nu, "2.0000000000000001"),
            (ParamName::Nu, "3"),
            (ParamName::Eta, "x"),
        ];
        for (name, text) in cases {
            for a in ["f32", "f64", "f64-naive", "correct"] {
                let texts = with(name, text);
                let fast = Point::read(arith(a), texts);
                let slow =
                    TypedParams::new(texts.map(|t| {
                        Decimal::parse(t).unwrap_or_else(|_| Decimal::binary64(f64::NAN))
                    }))
                    .and_then(|t| Point::from_typed(arith(a), t));
                if text == "x" {
                    assert!(
                        matches!(fast, Err(ref e) if e.problem() == InputProblem::Syntax(DecimalProblem::NotANumber))
                    );
                    continue;
                }
                assert_eq!(fast, slow, "{a}: {name} = {text}");
            }
        }
    }

    #[test]
    fn binary_arithmetics_refuse_what_they_would_misread() {
        let e = Point::read(arith("f64"), with(ParamName::Sigma, "1e-400")).unwrap_err();
        assert_eq!(e.problem(), InputProblem::BelowRange(Format::Binary64));
        assert!(
            e.to_string()
                .contains("1e-400 is below the smallest positive binary64 value"),
            "{e}"
        );
        assert!(e.to_string().contains("mpfr:BITS"), "{e}");
        let e = Point::read(arith("correct"), with(ParamName::Rho, "1e309")).unwrap_err();
        assert_eq!(e.problem(), InputProblem::AboveRange(Format::Binary64));
        let e = Point::read(arith("f32"), with(ParamName::H, "1e-50")).unwrap_err();
        assert_eq!(e.problem(), InputProblem::BelowRange(Format::Binary32));
        // Subnormal values are still read.
        assert!(Point::read(arith("f64"), with(ParamName::H, "1e-320")).is_ok());
        assert!(Point::read(arith("f32"), with(ParamName::H, "1e-40")).is_ok());
        // The exact arithmetics read them all.
        for a in ["dd", "mpfr:64", "interval:64"] {
            let p = Point::read(arith(a), with(ParamName::Sigma, "1e-400")).unwrap();
            assert!(matches!(p, Point::Typed(_)) && !p.has_no_limit(), "{a}");
        }
    }
}
