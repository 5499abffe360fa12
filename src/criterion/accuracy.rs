//! Measuring results against a high-precision reference: errors in units
//! in the last place of binary64, correct rounding, enclosure.
//!
//! The ulp of a real x > 0 is 2^(max(e − 52, −1074)) with 2^e ≤ x < 2^(e+1),
//! the spacing of binary64 numbers around x (subnormals included), so
//! errors of every arithmetic are expressed on one scale.

use super::arithmetic::Value;
use super::mpfr::{Interval, Mpfr};
use rug::float::Round;
use rug::Float;

/// Precision used to form differences exactly enough: far above any
/// result's precision would waste time, so errors are computed at the
/// reference's precision plus a margin.
fn work_precision(exact: &Mpfr) -> u32 {
    exact.precision().max(128) + 64
}

fn ulp_exponent(x: &Float) -> i32 {
    // rug's exponent puts the significand in [0.5, 1): x = f·2^exp.
    let e = x.get_exp().unwrap_or(-1074) - 1;
    (e - 52).max(-1074)
}

fn error_in_ulp(x: &Float, exact: &Mpfr) -> f64 {
    let exact = exact.as_float();
    if x.is_infinite() || x.is_nan() {
        return f64::INFINITY;
    }
    let mut diff = Float::with_val(work_precision_of(exact), x - exact);
    diff.abs_mut();
    diff >>= ulp_exponent(exact);
    diff.to_f64()
}

fn work_precision_of(exact: &Float) -> u32 {
    exact.prec().max(128) + 64
}

/// |x − exact| in binary64 ulps of `exact`.
pub fn ulp_error_f64(x: f64, exact: &Mpfr) -> f64 {
    error_in_ulp(&Float::with_val(53, x), exact)
}

/// The error of any result in binary64 ulps of `exact`; for an interval,
/// the distance of its farther end.
pub fn ulp_error(value: &Value, exact: &Mpfr) -> f64 {
    let p = work_precision(exact);
    match value {
        Value::F32(x) => ulp_error_f64(f64::from(*x), exact),
        Value::F64(x) => ulp_error_f64(*x, exact),
        Value::DoubleDouble(x) => {
            if !x.hi.is_finite() {
                return f64::INFINITY;
            }
            let sum = Float::with_val(2200, x.hi) + x.lo;
            error_in_ulp(&sum, exact)
        }
        Value::Mpfr(x) => error_in_ulp(&Float::with_val(p, x.as_float()), exact),
        Value::Interval(x) => {
            let (lo, hi) = x.floats();
            error_in_ulp(lo, exact).max(error_in_ulp(hi, exact))
        }
    }
}

/// The binary64 nearest to `exact` (ties to even), decided by comparing
/// with the midpoint of the two neighbouring binary64 numbers rather than
/// trusting a single conversion.
pub fn round_to_f64(exact: &Mpfr) -> f64 {
    let x = exact.as_float();
    let below = x.to_f64_round(Round::Down);
    if Float::with_val(53, below) == *x {
        return below;
    }
    let above = f64::from_bits(below.to_bits() + 1);
    let upper = if above.is_infinite() {
        Float::with_val(64, 1) << 1024
    } else {
        Float::with_val(53, above)
    };
    let mid = (Float::with_val(64, below) + &upper) / 2u32;
    let mid = Float::with_val(work_precision(exact), mid);
    match x.partial_cmp(&mid) {
        Some(std::cmp::Ordering::Less) => below,
        Some(std::cmp::Ordering::Greater) => above,
        _ if below.to_bits().is_multiple_of(2) => below,
        _ => above,
    }
}

/// Whether the interval contains `exact`.
pub fn encloses(interval: &Interval, exact: &Mpfr) -> bool {
    let (lo, hi) = interval.floats();
    *lo <= *exact.as_float() && *exact.as_float() <= *hi
}

/// Relative error |x/exact − 1| as a binary64 (for "wrong by a factor").
pub fn relative_error(value: &Value, exact: &Mpfr) -> f64 {
    let x = match value {
        Value::Interval(iv) => {
            let (lo, hi) = iv.floats();
            let a = relative_error(&Value::Mpfr(Mpfr::from_float(lo.clone())), exact);
            let b = relative_error(&Value::Mpfr(Mpfr::from_float(hi.clone())), exact);
            return a.max(b);
        }
        Value::DoubleDouble(x) => Float::with_val(2200, x.hi) + x.lo,
        Value::Mpfr(x) => x.as_float().clone(),
        Value::F32(x) => Float::with_val(53, *x),
        Value::F64(x) => Float::with_val(53, *x),
    };
    let exact = exact.as_float();
    if !x.is_finite() {
        return f64::INFINITY;
    }
    // The difference first, at full precision: forming x/exact at a few
    // bits and subtracting 1 would flush every error below 2⁻⁶⁴ to zero.
    let precision = x.prec().max(exact.prec()) + 64;
    let mut q = Float::with_val(precision, &x - exact);
    q /= exact;
    q.to_f64().abs()
}
