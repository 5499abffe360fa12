//! The eight parameters as typed ([`TypedParams`]), validated on their
//! exact values, each positive one split once into a power of two and a
//! [`Mantissa`] in [1, 2) that every arithmetic reads at its own precision.
//!
//! The checks are those of [`Params`](super::Params), applied to the exact
//! decimals: A, B, C, H, ρ > 0; σ, η ≥ 0; ν exactly 0, 1 or 2. Nothing here
//! depends on binary64, so `sigma = 1e-400` is a valid positive surface
//! tension; whether an arithmetic can read it is [`super::point`]'s
//! business.

use super::dd::DoubleDouble;
use super::decimal::Decimal;
use super::params::ParamName;
use super::point::{InputError, InputProblem};
use rug::{Float, Rational};

/// The mantissa m ∈ [1, 2) of a positive typed input, exactly and as the
/// double-double nearest to it (within 2⁻¹⁰⁶ relative).
#[derive(Clone, Debug, PartialEq)]
pub struct Mantissa {
    exact: Rational,
    dd: DoubleDouble,
}

impl Mantissa {
    /// The exact mantissa.
    pub(crate) fn exact(&self) -> &Rational {
        &self.exact
    }

    /// The double-double nearest to the mantissa.
    pub(crate) fn dd(&self) -> DoubleDouble {
        self.dd
    }

    /// The binary64 nearest to the mantissa.
    pub fn to_f64(&self) -> f64 {
        self.dd.hi
    }
}

/// A positive value split as m·2^e, m ∈ [1, 2).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Split {
    pub(crate) mantissa: Mantissa,
    pub(crate) exponent: i64,
}

/// 53-bit nearest rounding of a rational of moderate exponent (no
/// subnormals: the mantissas lie in [1, 2) and their remainders far above
/// 2⁻¹⁰²²).
fn nearest_f64(r: &Rational) -> f64 {
    Float::with_val(53, r).to_f64()
}

fn shifted(r: &Rational, e: i64) -> Rational {
    // |e| stays far below 2³¹: exact reading bounds decimal exponents.
    if e >= 0 {
        Rational::from(r >> e as u32)
    } else {
        Rational::from(r << e.unsigned_abs() as u32)
    }
}

impl Split {
    fn new(r: &Rational) -> Split {
        debug_assert!(r.cmp0().is_gt());
        // r ∈ (2^(e−1), 2^(e+1)) for e = bits(num) − bits(den).
        let mut exponent =
            i64::from(r.numer().significant_bits()) - i64::from(r.denom().significant_bits());
        let mut exact = shifted(r, exponent);
        if exact < 1 {
            exponent -= 1;
            exact <<= 1u32;
        }
        let hi = nearest_f64(&exact);
        let lo = nearest_f64(&(&exact - Rational::from_f64(hi).expect("finite")));
        Split {
            mantissa: Mantissa {
                exact,
                dd: DoubleDouble { hi, lo },
            },
            exponent,
        }
    }
}

/// One validated input: the decimal, and its split when positive.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Input {
    pub(crate) decimal: Decimal,
    pub(crate) split: Option<Split>,
}

/// The eight parameters of the bound as typed, validated on their exact
/// values.
#[derive(Clone, Debug, PartialEq)]
pub struct TypedParams {
    /// In the order of [`ParamName::ALL`].
    inputs: Vec<Input>,
    nu: u8,
}

fn index(name: ParamName) -> usize {
    ParamName::ALL
        .iter()
        .position(|&p| p == name)
        .expect("every name is listed")
}

/// The sign and finiteness checks of one parameter on its exact value.
pub(crate) fn check_exact(name: ParamName, d: &Decimal) -> Result<(), InputError> {
    let problem = if !d.is_finite() {
        Some(InputProblem::NotFinite)
    } else if name == ParamName::Nu {
        let is = |k: u32| d.exact().is_some_and(|r| *r == k);
        (!(is(0) || is(1) || is(2))).then_some(InputProblem::BadDimension)
    } else if matches!(name, ParamName::Sigma | ParamName::Eta) {
        d.is_negative().then_some(InputProblem::Negative)
    } else {
        (d.is_negative() || d.is_zero()).then_some(InputProblem::NotPositive)
    };
    match problem {
        Some(problem) => Err(InputError::new(name, d.text(), problem)),
        None => Ok(()),
    }
}

impl TypedParams {
    /// Validates the eight decimals, given in the order of
    /// [`ParamName::ALL`], checking them in that order and reporting the
    /// first one out of its domain.
    pub fn new(values: [Decimal; 8]) -> Result<TypedParams, InputError> {
        let mut inputs = Vec::with_capacity(8);
        let mut nu = 0;
        for (name, decimal) in ParamName::ALL.into_iter().zip(values) {
            check_exact(name, &decimal)?;
            let split = match (name, decimal.exact()) {
                (ParamName::Nu, Some(r)) => {
                    nu = r.to_f64() as u8;
                    None
                }
                (_, Some(r)) if r.cmp0().is_gt() => Some(Split::new(r)),
                _ => None,
            };
            inputs.push(Input { decimal, split });
        }
        Ok(TypedParams { inputs, nu })
    }

    /// The decimal of one parameter.
    pub fn get(&self, name: ParamName) -> &Decimal {
        &self.inputs[index(name)].decimal
    }

    pub(crate) fn input(&self, name: ParamName) -> &Input {
        &self.inputs[index(name)]
    }

    /// ν as an integer 0, 1 or 2.
    pub fn nu(&self) -> u8 {
        self.nu
    }

    /// True when σν = 0 (exactly): there is no limit at all.
    pub fn has_no_limit(&self) -> bool {
        self.nu == 0 || self.get(ParamName::Sigma).is_zero()
    }

    /// Whether every value is a binary64 number itself, so that the
    /// binary64 arithmetics read the exact inputs.
    pub fn all_binary64(&self) -> bool {
        self.inputs.iter().all(|i| i.decimal.is_binary64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn split(text: &str) -> Split {
        let d = Decimal::parse(text).unwrap();
        Split::new(d.exact().unwrap())
    }

    #[test]
    fn splits_are_exact_and_normalised() {
        for (text, e) in [
            ("1", 0),
            ("1.5", 0),
            ("2", 1),
            ("0.1", -4),
            ("1e-400", -1329),
            ("3e300", 998),
        ] {
            let s = split(text);
            assert_eq!(s.exponent, e, "{text}");
            let m = s.mantissa.exact();
            assert!(*m >= 1 && *m < 2, "{text}");
            let back = shifted(m, -s.exponent);
            assert_eq!(
                &back,
                Decimal::parse(text).unwrap().exact().unwrap(),
                "{text}"
            );
            // The double-double is within 2⁻¹⁰⁶ of the mantissa.
            let dd = s.mantissa.dd();
            let err: Rational =
                m - Rational::from_f64(dd.hi).unwrap() - Rational::from_f64(dd.lo).unwrap();
            assert!(
                err.abs() * Rational::from(rug::Integer::from(1) << 106u32) <= 2,
                "{text}"
            );
        }
    }

    fn typed(texts: [&str; 8]) -> Result<TypedParams, InputError> {
        TypedParams::new(texts.map(|t| Decimal::parse(t).unwrap()))
    }

    #[test]
    fn validation_is_on_the_exact_values() {
        let ok = typed(["0.5", "0.5", "4", "1e-3", "1e-400", "2", "0", "998.2"]).unwrap();
        assert!(!ok.has_no_limit());
        assert_eq!(ok.nu(), 2);
        let err = typed(["0.5", "0.5", "4", "-1e-400", "1", "2", "0", "1"]).unwrap_err();
        assert_eq!(err.to_string(), "H = -1e-400 must be greater than zero");
        let err = typed(["0.5", "0.5", "4", "1", "1", "2.0000000000000001", "0", "1"]).unwrap_err();
        assert_eq!(err.name(), ParamName::Nu);
        let err = typed(["0.5", "0.5", "4", "1", "-0.0", "2", "-1e-999", "1"]).unwrap_err();
        assert_eq!(err.to_string(), "eta = -1e-999 must not be negative");
        assert!(typed(["0.5", "0.5", "4", "1", "0", "2", "0", "1"])
            .unwrap()
            .has_no_limit());
    }
}
