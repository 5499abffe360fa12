//! Hardware floating point: the naive reference points (`f32`, `f64-naive`)
//! and the stable binary64 default (`f64`).
//!
//! [`Naive`] is generic over `num_traits::Float` and evaluates the note's
//! formula directly. [`Scaled`] has the generic algorithm track exponents,
//! so nothing overflows or underflows before the final exact rescaling, and
//! forms the products behind b and c from 64-bit integer mantissas: each of
//! b and c then carries two roundings (the conversion of the product and
//! the division by σν) instead of one per factor, which is what keeps the
//! result within 2 ulp.

use super::arith::{scale_f64, Arith};
use num_traits::{Float, NumCast};

/// The note's formula evaluated directly in `F` (intermediates may overflow,
/// underflow, or lose the factor 2 when b² underflows).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Naive<F>(pub F);

/// Binary64 with exponents tracked as integers: the stable default.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Scaled<F>(pub F);

fn cast<F: Float>(x: f64) -> F {
    // f64 → f32 rounds (to infinity or zero out of range), never fails.
    <F as NumCast>::from(x).unwrap_or_else(F::nan)
}

macro_rules! hardware_ops {
    ($wrapper:ident, $f:ty) => {
        #[inline(always)]
        fn zero(_: ()) -> Self {
            $wrapper(<$f as num_traits::Zero>::zero())
        }
        #[inline(always)]
        fn set_f64(&mut self, x: f64) {
            self.0 = cast(x);
        }
        #[inline(always)]
        fn set(&mut self, other: &Self) {
            self.0 = other.0;
        }
        #[inline(always)]
        fn mul_f64(&mut self, x: f64) {
            self.0 = self.0 * cast::<$f>(x);
        }
        #[inline(always)]
        fn mul(&mut self, other: &Self) {
            self.0 = self.0 * other.0;
        }
        #[inline(always)]
        fn square(&mut self) {
            self.0 = self.0 * self.0;
        }
        #[inline(always)]
        fn div(&mut self, other: &Self) {
            self.0 = self.0 / other.0;
        }
        #[inline(always)]
        fn div_f64(&mut self, x: f64) {
            self.0 = self.0 / cast::<$f>(x);
        }
        #[inline(always)]
        fn add(&mut self, other: &Self) {
            self.0 = self.0 + other.0;
        }
        #[inline(always)]
        fn sqrt(&mut self) {
            self.0 = self.0.sqrt();
        }
        #[inline(always)]
        fn mul_pow2(&mut self, e: i64) {
            if e != 0 {
                // Through f64: exact for f64, and for f32 the value is
                // rounded once on the way back.
                let wide = num_traits::ToPrimitive::to_f64(&self.0).unwrap_or(f64::NAN);
                self.0 = cast(scale_f64(wide, e));
            }
        }
    };
}

impl<F: Float> Arith for Naive<F> {
    type Precision = ();
    const TRACKS_EXPONENTS: bool = false;
    hardware_ops!(Naive, F);
}

/// The significand of a binary64 in [1, 2), as an integer with its leading
/// bit at position 63.
#[inline(always)]
fn significand_u64(m: f64) -> u64 {
    ((m.to_bits() & ((1 << 52) - 1)) | (1 << 52)) << 11
}

/// The product of mantissas in [1, 2) rounded once to binary64: the running
/// product keeps 64 bits (truncation loses less than 2⁻⁶³ relative per
/// factor, 2⁻⁶⁰ for six factors, far below the final rounding).
#[inline(always)]
fn mantissa_product(factors: &[f64]) -> f64 {
    if factors.contains(&0.0) {
        return 0.0;
    }
    let mut acc = significand_u64(factors[0]);
    let mut carry = 0i64;
    for &f in &factors[1..] {
        let p = (acc as u128) * (significand_u64(f) as u128);
        // p ∈ [2¹²⁶, 2¹²⁸): keep the top 64 bits, leading bit at 63.
        // Branch-free: the top bit is a coin flip the predictor cannot learn.
        let top = (p >> 127) as u32;
        acc = (p >> (63 + top)) as u64;
        carry += top as i64;
    }
    // acc·2⁻⁶³ ∈ [1, 2): one rounding to 53 bits, then an exact scaling.
    let scale = f64::from_bits(((carry + 1023 - 63) as u64) << 52);
    acc as f64 * scale
}

impl Arith for Scaled<f64> {
    type Precision = ();
    const TRACKS_EXPONENTS: bool = true;
    hardware_ops!(Scaled, f64);

    #[inline(always)]
    fn set_ratio(&mut self, factors: &[f64], divisor: f64) {
        self.0 = mantissa_product(factors) / divisor;
    }
}
