//! The correctly rounded binary64 of a formula, by Ziv's strategy.
//!
//! The formula is evaluated in [`Enclosure`]s at the exact binary64 inputs,
//! at 64 bits first and then at twice the precision each time. Rounding to
//! nearest is monotonic, so once both bounds of an enclosure round to the
//! same binary64 (subnormals and the overflow threshold included: MPFR's
//! conversion rounds correctly there), every real number between them does,
//! the exact value among them: that binary64 is the answer, proved.
//!
//! Roots and functions enter the enclosures through MPFR's correctly
//! rounded `root`, `sin`, `cos`, `exp` and `log` with directed rounding
//! (sin and cos also take in the extrema their argument's interval may
//! hold), so the enclosure stays a proof at every operation.
//!
//! The loop ends for every value that is not itself a rounding boundary
//! (a midpoint between two binary64 numbers, or zero reached by
//! cancellation): the enclosure's width shrinks with the precision and
//! eventually falls inside one rounding interval. exp, sin, cos and log of
//! a nonzero algebraic number (other than log 1) are transcendental
//! (Lindemann–Weierstrass), never a boundary; a composition may still make
//! one (`sin(x)^2 + cos(x)^2 - 1` is zero), and so may an argument of sin
//! or cos too large to reduce (beyond 2^65000), whose enclosure is [−1, 1]. A boundary is never
//! decided by enclosures, so the loop is capped at [`MAX_ZIV_BITS`] and
//! then says so with the last enclosure, rather than guess.

use super::number::{Enclosure, Number};
use super::{EvaluationError, Formula};
use rug::Rational;

/// The highest precision the Ziv loop tries, in bits.
pub const MAX_ZIV_BITS: u32 = 1 << 14;

/// The binary64 nearest to the formula's exact value at the binary64
/// `inputs`, from `start` bits (64 without a fast path before it; 128 after
/// the double-double one, which decides what 64 bits would).
pub(super) fn correctly_rounded(
    formula: &Formula,
    inputs: &[f64],
    start: u32,
) -> Result<f64, EvaluationError> {
    let inputs: Vec<Rational> = inputs
        .iter()
        .map(|&x| Rational::from_f64(x).unwrap_or_default())
        .collect();
    let mut bits = start;
    loop {
        let xs: Vec<Enclosure> = inputs
            .iter()
            .map(|q| Enclosure::rational(q, bits))
            .collect();
        let y = formula.run(&xs, bits)?;
        let (lo, hi) = (y.lo.to_f64(), y.hi.to_f64());
        // Both bounds exactly zero: the value is zero.
        if y.lo.is_zero() && y.hi.is_zero() {
            return Ok(0.0);
        }
        if lo == hi {
            // Every value between the bounds rounds to `lo`; a zero there
            // with bounds that are not both zero is a magnitude below the
            // smallest subnormal: an underflow, not a value.
            if lo == 0.0 {
                return Err(EvaluationError::Range {
                    what: "underflows",
                    arith: "correct".into(),
                });
            }
            return Ok(lo);
        }
        if bits >= MAX_ZIV_BITS {
            return Err(EvaluationError::Undecided {
                bits,
                lo: y.lo.to_string_radix(10, Some(20)),
                hi: y.hi.to_string_radix(10, Some(20)),
            });
        }
        bits *= 2;
    }
}
