//! Hardware floating point: the naive reference points (`f32`, `f64-naive`)
//! and the generic exponent-tracking binary64 behind the default `f64`.
//!
//! [`Naive`] is generic over `num_traits::Float` and evaluates the note's
//! formula directly. [`Scaled`] has the generic algorithm track exponents,
//! so nothing overflows or underflows before the final exact rescaling, and
//! forms the products behind b and c from 64-bit integer mantissas: each of
//! b and c then carries two roundings (the conversion of the product and
//! the division by σν) instead of one per factor. It gives the `f64`
//! arithmetic its b, c and Z; its own Δt, with those roundings and the
//! chain x² + y, √, + on top (up to about 4–5u before the final rounding),
//! is within about 2 ulp (`dtcheck bench` finds up to 2.2 ulp at rare
//! points). The Δt of `f64` itself comes from the batch kernel of
//! [`super::batch`], which rounds a double-double once and is proved
//! within 1 ulp.

use super::arith::{scale_f64, Arith};
use num_traits::{Float, NumCast};

/// The note's formula evaluated directly in `F` (intermediates may overflow,
/// underflow, or lose the factor 2 when b² underflows).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Naive<F>(pub F);

/// Binary64 with exponents tracked as integers: b, c and Z of the stable
/// default `f64` (whose Δt comes from the batch kernel).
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

/// `x·y` for significands with leading bit 63, keeping the top 64 bits
/// (truncation loses less than 2⁻⁶³ relative); returns the carry (0 or 1)
/// into the exponent.
#[inline(always)]
fn mul_significands(x: u64, y: u64) -> (u64, i64) {
    let p = (x as u128) * (y as u128);
    // p ∈ [2¹²⁶, 2¹²⁸). Both candidate shifts are constants and the choice
    // is a conditional move: the top bit is a coin flip the branch
    // predictor cannot learn.
    let top = (p >> 127) as u64;
    let high = (p >> 64) as u64;
    let low = (p >> 63) as u64;
    (if top == 1 { high } else { low }, top as i64)
}

/// The product of non-zero mantissas in [1, 2) rounded once to binary64. The 64-bit
/// running products lose less than 2⁻⁶⁰ relative for six factors, far below
/// the final rounding; the factors are paired so that the dependency chain
/// is three multiplications deep rather than five.
#[inline(always)]
fn mantissa_product(factors: &[f64]) -> f64 {
    debug_assert!(!factors.contains(&0.0), "the caller handles zero factors");
    let m = |i: usize| significand_u64(factors[i]);
    let (product, carry) = match factors.len() {
        // b: (AB)(Cη)·H; c: (AB)(ρH)(HH). Written out so that the tree
        // survives optimisation.
        5 => {
            let (ab, c1) = mul_significands(m(0), m(1));
            let (ce, c2) = mul_significands(m(2), m(3));
            let (abce, c3) = mul_significands(ab, ce);
            let (all, c4) = mul_significands(abce, m(4));
            (all, c1 + c2 + c3 + c4)
        }
        6 => {
            let (ab, c1) = mul_significands(m(0), m(1));
            let (rh, c2) = mul_significands(m(2), m(3));
            let (hh, c3) = mul_significands(m(4), m(5));
            let (abrh, c4) = mul_significands(ab, rh);
            let (all, c5) = mul_significands(abrh, hh);
            (all, c1 + c2 + c3 + c4 + c5)
        }
        _ => {
            let mut acc = m(0);
            let mut carry = 0;
            for i in 1..factors.len() {
                let (p, c) = mul_significands(acc, m(i));
                acc = p;
                carry += c;
            }
            (acc, carry)
        }
    };
    // product·2⁻⁶³ ∈ [1, 2). Dropping the last bit keeps it below 2⁶³, so
    // the conversion is the single signed instruction and one rounding.
    let scale = f64::from_bits(((carry + 1023 - 62) as u64) << 52);
    ((product >> 1) as i64) as f64 * scale
}

// The operations are shared with `Naive<F>`, whose `Float` bound has no `*=`.
#[allow(clippy::assign_op_pattern)]
impl Arith for Scaled<f64> {
    type Precision = ();
    const TRACKS_EXPONENTS: bool = true;
    hardware_ops!(Scaled, f64);

    #[inline(always)]
    fn set_ratio(&mut self, factors: &[f64], divisor: f64) {
        self.0 = mantissa_product(factors) / divisor;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rug::Float;

    #[test]
    fn mantissa_products_are_rounded_once() {
        let factors = [
            1.999_999_999_999_999_8,
            1.5,
            1.25,
            1.000_000_000_000_000_2,
            1.75,
            1.1,
        ];
        for n in 1..=factors.len() {
            let mut exact = Float::with_val(512, 1);
            for &f in &factors[..n] {
                exact *= f;
            }
            let got = mantissa_product(&factors[..n]);
            // Within half an ulp plus the 2⁻⁶⁰ truncation, i.e. the nearest
            // binary64 or, at worst, its neighbour near a tie.
            let err = (Float::with_val(512, got) - &exact).abs() / &exact;
            assert!(err.to_f64() <= 2f64.powi(-53) * 1.01, "n = {n}");
        }
    }
}
