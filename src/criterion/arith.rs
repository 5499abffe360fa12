//! The arithmetic interface the single generic implementation of (1.9) is
//! written against.
//!
//! rug implements few num-traits traits (no `Float`, `Zero`, `One`), and an
//! MPFR evaluation loop must not allocate, so the interface is the project's
//! own and in-place: every operation overwrites `self`. Values are only ever
//! non-negative, which lets interval arithmetic implement each operation
//! with a fixed choice of endpoints.

use super::typed::Mantissa;

/// A number type the bound can be evaluated in.
pub trait Arith: Clone {
    /// What is needed to create a value (a precision for MPFR, nothing for
    /// hardware floats).
    type Precision: Copy;

    /// Whether the generic algorithm should split the inputs into mantissa
    /// and power of two and track exponents as integers (the stable path),
    /// or evaluate the note's formula directly (the naive reference points).
    const TRACKS_EXPONENTS: bool;

    /// Zero at the given precision.
    fn zero(precision: Self::Precision) -> Self;
    /// Sets `self` to the binary64 number `x` (rounded if the type is narrower).
    fn set_f64(&mut self, x: f64);
    /// Sets `self` to the mantissa m ∈ [1, 2) of a typed input, read at the
    /// type's own precision: rounded to nearest (an interval encloses it).
    /// The default rounds m to binary64 first, which is all a type of
    /// binary64 precision or less can do.
    #[inline(always)]
    fn set_mantissa(&mut self, m: &Mantissa) {
        self.set_f64(m.to_f64());
    }
    /// Copies `other` into `self` without allocating.
    fn set(&mut self, other: &Self);
    /// `self ← self · x`.
    fn mul_f64(&mut self, x: f64);
    /// `self ← self · other`.
    fn mul(&mut self, other: &Self);
    /// `self ← self²`.
    fn square(&mut self);
    /// `self ← self / other`, with `other > 0`.
    fn div(&mut self, other: &Self);
    /// `self ← self / x`, with `x > 0`.
    fn div_f64(&mut self, x: f64);
    /// `self ← (f₀·f₁·…) / divisor` for non-zero binary64 factors, left to
    /// right.
    /// Types that can form the product more accurately than one rounding per
    /// factor (the stable binary64 uses 64-bit integer mantissas) override it.
    #[inline(always)]
    fn set_ratio(&mut self, factors: &[f64], divisor: f64) {
        self.set_f64(factors[0]);
        for &f in &factors[1..] {
            self.mul_f64(f);
        }
        self.div_f64(divisor);
    }
    /// `self ← self + other`.
    fn add(&mut self, other: &Self);
    /// `self ← √self`.
    fn sqrt(&mut self);
    /// `self ← self · 2^e`: exact except for underflow or overflow of the
    /// type's own exponent range.
    fn mul_pow2(&mut self, e: i64);
}

/// Splits a finite binary64 number into `(m, e)` with `x = m · 2^e` exactly
/// and `m ∈ [1, 2)`, subnormals included; zero gives `(0, 0)`.
#[inline(always)]
pub fn split_f64(x: f64) -> (f64, i64) {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    if biased == 0 {
        return split_zero_or_subnormal(x);
    }
    let mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    (mantissa, biased - 1023)
}

#[cold]
#[inline(never)]
fn split_zero_or_subnormal(x: f64) -> (f64, i64) {
    if x == 0.0 {
        return (0.0, 0);
    }
    // Lift into the normal range first; 2^64 is exact.
    let (m, e) = split_f64(x * f64::from_bits(0x43f0_0000_0000_0000));
    (m, e - 64)
}

/// `x · 2^e` for any `e`, like C's `scalbn`, with a single rounding whenever
/// |x| ≥ 2⁻⁵³ (always the case where the bound uses it).
///
/// Outside the normal exponent range, e is cut into two steps, the first never below 2⁻⁹⁶⁹ so
/// that for |x| ≥ 2⁻⁵³ the intermediate stays normal and only the second
/// multiplication rounds (into the subnormal range if need be).
#[inline(always)]
pub fn scale_f64(x: f64, e: i64) -> f64 {
    if (-1022..=1023).contains(&e) {
        // The common case: one exact power of two, one rounding.
        return x * pow2(e);
    }
    scale(x, e)
}

/// 2^k for −1022 ≤ k ≤ 1023, as bits.
#[inline(always)]
pub(crate) fn pow2(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// [`scale_f64`] without its branch, for vectorised loops: always the two
/// steps, the first never below 2⁻⁹⁶⁹, so for x ≥ 2⁻⁵³ only the second
/// rounds (into the subnormals or to infinity if need be).
#[inline(always)]
pub(crate) fn scale(x: f64, s: i64) -> f64 {
    let first = s.clamp(-969, 1023);
    let second = (s - first).clamp(-1022, 1023);
    x * pow2(first) * pow2(second)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_is_exact_and_normalised() {
        for x in [
            1.0,
            1.5,
            3.0,
            1e-300,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e-310,
        ] {
            let (m, e) = split_f64(x);
            assert!((1.0..2.0).contains(&m), "{x:e} → {m}");
            assert_eq!(scale_f64(m, e), x, "{x:e}");
        }
        assert_eq!(split_f64(0.0), (0.0, 0));
    }

    #[test]
    fn scaling_rounds_once_into_the_subnormals() {
        // 1.5·2⁻¹⁰⁷⁴ is a tie between 2⁻¹⁰⁷⁴ (odd) and 2⁻¹⁰⁷³ (even).
        assert_eq!(scale_f64(1.5, -1074), f64::from_bits(2));
        assert_eq!(scale_f64(1.25, -1074), f64::from_bits(1));
        assert_eq!(scale_f64(1.0, -1075), 0.0);
        assert_eq!(scale_f64(1.0, 1024), f64::INFINITY);
        assert_eq!(scale_f64(1.0, 1023), 2f64.powi(1023));
        assert_eq!(scale_f64(3.0, -2000), 0.0);
    }

    #[test]
    fn branch_free_scaling_rounds_once() {
        assert_eq!(scale(1.5, -1074), f64::from_bits(2));
        assert_eq!(scale(1.25, -1074), f64::from_bits(1));
        assert_eq!(scale(1.0, -1075), 0.0);
        assert_eq!(scale(1.0, 1024), f64::INFINITY);
        assert_eq!(scale(1.0, 1023), 2f64.powi(1023));
        assert_eq!(scale(3.0, -3000), 0.0);
        assert_eq!(scale(3.0, 3000), f64::INFINITY);
        assert_eq!(scale(1.75, -1000), 1.75 * 2f64.powi(-1000));
    }
}
