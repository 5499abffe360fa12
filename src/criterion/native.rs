//! Hardware floating point: the naive reference points (`f32`, `f64-naive`)
//! and the stable binary64 default (`f64`).
//!
//! Both wrappers are generic over `num_traits::Float`; they differ only in
//! whether the generic algorithm tracks exponents. With tracking, every
//! product is formed from mantissas in [1, 2) and the powers of two are
//! added as integers, so nothing overflows or underflows before the final
//! exact rescaling; without it, the note's formula is evaluated as written.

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

macro_rules! hardware_arith {
    ($wrapper:ident, $tracks:expr) => {
        impl<F: Float> Arith for $wrapper<F> {
            type Precision = ();
            const TRACKS_EXPONENTS: bool = $tracks;

            #[inline(always)]
            fn zero(_: ()) -> Self {
                $wrapper(F::zero())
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
                self.0 = self.0 * cast::<F>(x);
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
                    let wide = self.0.to_f64().unwrap_or(f64::NAN);
                    self.0 = cast(scale_f64(wide, e));
                }
            }
        }
    };
}

hardware_arith!(Naive, false);
hardware_arith!(Scaled, true);
