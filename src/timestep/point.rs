//! Δt for one set of parameters.

use super::error::Error;
use crate::criterion::{
    Arithmetic, CorrectWorkspace, EvalError, Evaluator, Params, Point, RangeError, RangeKind,
};
use std::fmt;

/// The eight parameters of the bound (1.9), as binary64 numbers, named
/// like the note: A, B, C > 0 (the model's constants), H > 0 (particle
/// spacing, m), σ ≥ 0 (surface tension, N/m), ν ∈ {0, 1, 2} (space
/// dimensions minus one), η ≥ 0 (dynamic viscosity, Pa·s), ρ > 0
/// (density, kg/m³).
pub use crate::criterion::RawParams as Inputs;

/// A Δt computed in some arithmetic: its nearest binary64 and every digit
/// the arithmetic gives (an enclosure `[lo, hi]` for an interval).
#[derive(Clone, Debug, PartialEq)]
pub struct Dt {
    nearest: f64,
    text: String,
    limited: bool,
}

impl Dt {
    fn no_limit() -> Dt {
        Dt {
            nearest: f64::INFINITY,
            text: "inf".to_string(),
            limited: false,
        }
    }

    /// The nearest binary64 (the midpoint's, for an interval), `inf`
    /// without a limit (and for an MPFR Δt beyond the binary64 range).
    pub fn to_f64(&self) -> f64 {
        self.nearest
    }

    /// Whether there is a limit (σν > 0).
    pub fn is_limited(&self) -> bool {
        self.limited
    }
}

/// Every digit: the shortest round trip for a binary64 arithmetic, as
/// many digits as the precision gives for MPFR, `[lo, hi]` for an
/// interval, `inf` without a limit.
impl fmt::Display for Dt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// Δt in `arithmetic` for `inputs` (read as the binary64 numbers they are,
/// exactly, by every arithmetic).
///
/// # Errors
/// [`Error::Parameter`] for a parameter outside its domain;
/// [`Error::Range`] when Δt overflows or underflows in `arithmetic`.
///
/// ```
/// use dtcheck::timestep::{dt, Inputs};
/// let glycerol = Inputs { a: 0.5, b: 0.5, c: 4.0, h: 1e-4, sigma: 0.0634, nu: 2.0, eta: 1.41, rho: 1261.0 };
/// let enclosure = dt(&glycerol, "interval:128".parse()?)?;
/// assert!(enclosure.to_string().starts_with('['));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn dt(inputs: &Inputs, arithmetic: Arithmetic) -> Result<Dt, Error> {
    let params = Params::new(*inputs)?;
    let mut evaluator = Evaluator::new(arithmetic);
    match evaluator.dt_at(&Point::Binary64(params)) {
        Ok(None) => Ok(Dt::no_limit()),
        Ok(Some(value)) => Ok(Dt {
            nearest: value.to_f64(),
            text: value.to_string(),
            limited: true,
        }),
        Err(EvalError::Range(e)) => Err(Error::Range(e)),
        Err(EvalError::Input(e)) => unreachable!("binary64 inputs are always read: {e}"),
    }
}

/// Δt in the default binary64 arithmetic `f64`: within 1 ulp of the exact
/// bound, within ½ ulp + 3·10⁻¹⁵ ulp for a normal result. `inf` when
/// there is no limit (σν = 0).
///
/// # Errors
/// [`Error::Parameter`] for a parameter outside its domain;
/// [`Error::Range`] when Δt is beyond the binary64 range.
pub fn dt_f64(inputs: &Inputs) -> Result<f64, Error> {
    binary64(inputs, Arithmetic::F64)
}

/// Δt correctly rounded to binary64 (to nearest, ties to even) from the
/// exact bound at these binary64 inputs. `inf` when there is no limit.
///
/// # Errors
/// As [`dt_f64`].
///
/// ```
/// use dtcheck::timestep::{dt_correct, dt_f64, Inputs};
/// let inviscid = Inputs { a: 1.0, b: 1.0, c: 4.0, h: 1.0, sigma: 1.0, nu: 1.0, eta: 0.0, rho: 4.0 };
/// assert_eq!(dt_correct(&inviscid)?, 2.0);
/// assert_eq!(dt_f64(&Inputs { sigma: 0.0, ..inviscid })?, f64::INFINITY);
/// # Ok::<(), dtcheck::timestep::Error>(())
/// ```
pub fn dt_correct(inputs: &Inputs) -> Result<f64, Error> {
    let params = Params::new(*inputs)?;
    match CorrectWorkspace::new().dt(&params) {
        None => Ok(f64::INFINITY),
        Some(x) => checked(Arithmetic::Correct, x),
    }
}

fn binary64(inputs: &Inputs, arithmetic: Arithmetic) -> Result<f64, Error> {
    let params = Params::new(*inputs)?;
    match Evaluator::new(arithmetic).dt(&params) {
        None => Ok(f64::INFINITY),
        Some(value) => checked(arithmetic, value.to_f64()),
    }
}

fn checked(arithmetic: Arithmetic, x: f64) -> Result<f64, Error> {
    let kind = if x.is_nan() {
        RangeKind::NotANumber
    } else if x.is_infinite() {
        RangeKind::Overflow
    } else if x == 0.0 {
        RangeKind::Underflow
    } else {
        return Ok(x);
    };
    Err(Error::Range(RangeError { arithmetic, kind }))
}
