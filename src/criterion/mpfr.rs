//! Arbitrary precision through MPFR (via rug), wrapped so that rug does not
//! appear in the public API: [`Mpfr`] rounds to nearest at a chosen
//! [`Precision`], [`Interval`] rounds outward and encloses the exact value.
//!
//! Operations are in place on reused `Float`s: rug allocates limbs per value,
//! and MPFR's fast paths need all operands at one precision, so a workspace
//! created once evaluates any number of points without allocating.

use super::arith::Arith;
use super::typed::Mantissa;
use rug::float::Round;
use rug::ops::{AddAssignRound, AssignRound, DivAssignRound, MulAssignRound};
use rug::{Assign, Float};
use std::fmt;

/// The largest precision accepted, in bits. One value then takes about
/// 125 kB; refusing more keeps a mistyped precision from exhausting memory.
pub const MAX_PRECISION: u32 = 1_000_000;
/// The smallest precision accepted (MPFR's own minimum is 1; 2 keeps
/// round-to-nearest meaningful).
pub const MIN_PRECISION: u32 = 2;

/// A precision in bits, checked against [`MIN_PRECISION`]..=[`MAX_PRECISION`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Precision(u32);

/// A precision outside the supported range.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "precision of {bits} bits is outside the supported range {MIN_PRECISION}..={MAX_PRECISION}"
)]
pub struct PrecisionError {
    /// The refused number of bits.
    pub bits: u64,
}

impl Precision {
    /// Checks `bits` against the supported range.
    pub fn new(bits: u64) -> Result<Precision, PrecisionError> {
        if (u64::from(MIN_PRECISION)..=u64::from(MAX_PRECISION)).contains(&bits) {
            Ok(Precision(bits as u32))
        } else {
            Err(PrecisionError { bits })
        }
    }

    /// The number of bits.
    pub fn bits(self) -> u32 {
        self.0
    }

    /// Decimal digits that identify every value at this precision
    /// (⌈p·log₁₀2⌉ + 1).
    pub fn decimal_digits(self) -> usize {
        (f64::from(self.0) * std::f64::consts::LOG10_2).ceil() as usize + 1
    }
}

fn clamp_shift(e: i64) -> i32 {
    // Beyond ±2³⁰ every MPFR number over- or underflows anyway.
    e.clamp(-(1 << 30), 1 << 30) as i32
}

/// An MPFR number rounded to nearest at a fixed precision.
#[derive(Clone, Debug, PartialEq, PartialOrd)]
pub struct Mpfr(Float);

impl Mpfr {
    /// The binary64 number nearest to `self` (subnormals and overflow
    /// handled as IEEE 754 does).
    pub fn to_f64(&self) -> f64 {
        self.0.to_f64()
    }

    /// The precision of `self`.
    pub fn precision(&self) -> u32 {
        self.0.prec()
    }

    /// The value as a decimal string with enough digits for its precision.
    pub fn to_decimal(&self) -> String {
        let digits = Precision(self.0.prec().max(MIN_PRECISION)).decimal_digits();
        float_to_decimal(&self.0, digits, Round::Nearest)
    }

    /// `self − other`, rounded to nearest at the larger of the two precisions.
    pub fn minus(&self, other: &Mpfr) -> Mpfr {
        let p = self.0.prec().max(other.0.prec());
        Mpfr(Float::with_val(p, &self.0 - &other.0))
    }

    /// `self · other`, rounded to nearest at the larger of the two precisions.
    pub fn times(&self, other: &Mpfr) -> Mpfr {
        let p = self.0.prec().max(other.0.prec());
        Mpfr(Float::with_val(p, &self.0 * &other.0))
    }

    /// `√self`, rounded to nearest at the precision of `self`.
    pub fn square_root(&self) -> Mpfr {
        Mpfr(self.0.clone().sqrt())
    }

    /// `self / other`, rounded to nearest at the larger of the two precisions.
    pub fn divided_by(&self, other: &Mpfr) -> Mpfr {
        let p = self.0.prec().max(other.0.prec());
        Mpfr(Float::with_val(p, &self.0 / &other.0))
    }

    pub(crate) fn as_float(&self) -> &Float {
        &self.0
    }

    pub(crate) fn from_float(x: Float) -> Mpfr {
        Mpfr(x)
    }
}

impl fmt::Display for Mpfr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_decimal())
    }
}

/// A decimal rendering of `x` with `digits` significant digits, rounded in
/// the given direction, in the `1.234e-5` style of Rust's own floats.
pub(crate) fn float_to_decimal(x: &Float, digits: usize, round: Round) -> String {
    if x.is_zero() {
        return "0".to_string();
    }
    if x.is_infinite() {
        return if x.is_sign_positive() { "inf" } else { "-inf" }.to_string();
    }
    x.to_string_radix_round(10, Some(digits), round)
}

impl Arith for Mpfr {
    type Precision = Precision;
    const TRACKS_EXPONENTS: bool = true;

    fn zero(precision: Precision) -> Self {
        Mpfr(Float::new(precision.bits()))
    }
    fn set_f64(&mut self, x: f64) {
        self.0.assign(x);
    }
    fn set_mantissa(&mut self, m: &Mantissa) {
        self.0.assign(m.exact());
    }
    fn set(&mut self, other: &Self) {
        self.0.assign(&other.0);
    }
    fn mul_f64(&mut self, x: f64) {
        self.0 *= x;
    }
    fn mul(&mut self, other: &Self) {
        self.0 *= &other.0;
    }
    fn square(&mut self) {
        self.0.square_mut();
    }
    fn div(&mut self, other: &Self) {
        self.0 /= &other.0;
    }
    fn div_f64(&mut self, x: f64) {
        self.0 /= x;
    }
    fn add(&mut self, other: &Self) {
        self.0 += &other.0;
    }
    fn sqrt(&mut self) {
        self.0.sqrt_mut();
    }
    fn mul_pow2(&mut self, e: i64) {
        if e != 0 {
            self.0 <<= clamp_shift(e);
        }
    }
}

/// A closed interval `[lo, hi]` of MPFR numbers that contains the exact
/// result of every operation applied to it: lower ends are rounded down,
/// upper ends up. Only non-negative intervals occur, which fixes the
/// endpoints each operation combines.
#[derive(Clone, Debug, PartialEq)]
pub struct Interval {
    lo: Float,
    hi: Float,
}

impl Interval {
    /// The lower end, rounded to the binary64 number below it (so the
    /// binary64 interval still encloses).
    pub fn lo_f64(&self) -> f64 {
        self.lo.to_f64_round(Round::Down)
    }
    /// The upper end, rounded to the binary64 number above it.
    pub fn hi_f64(&self) -> f64 {
        self.hi.to_f64_round(Round::Up)
    }
    /// The lower end at full precision.
    pub fn lo(&self) -> Mpfr {
        Mpfr(self.lo.clone())
    }
    /// The upper end at full precision.
    pub fn hi(&self) -> Mpfr {
        Mpfr(self.hi.clone())
    }
    /// `[lo, hi]` in decimal, each end rounded outward, with enough digits
    /// for the precision.
    pub fn to_decimal(&self) -> String {
        let digits = Precision(self.lo.prec().max(MIN_PRECISION)).decimal_digits();
        format!(
            "[{}, {}]",
            float_to_decimal(&self.lo, digits, Round::Down),
            float_to_decimal(&self.hi, digits, Round::Up)
        )
    }

    /// Both ends rounded to nearest binary64, when they agree: then every
    /// number in the interval rounds to that binary64 as well.
    pub(crate) fn nearest_f64_if_decided(&self) -> Result<f64, (f64, f64)> {
        let (lo, hi) = (self.lo.to_f64(), self.hi.to_f64());
        if lo == hi {
            Ok(lo)
        } else {
            Err((lo, hi))
        }
    }

    pub(crate) fn floats(&self) -> (&Float, &Float) {
        (&self.lo, &self.hi)
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_decimal())
    }
}

impl Arith for Interval {
    type Precision = Precision;
    const TRACKS_EXPONENTS: bool = true;

    fn zero(precision: Precision) -> Self {
        Interval {
            lo: Float::new(precision.bits()),
            hi: Float::new(precision.bits()),
        }
    }
    fn set_f64(&mut self, x: f64) {
        self.lo.assign_round(x, Round::Down);
        self.hi.assign_round(x, Round::Up);
    }
    fn set_mantissa(&mut self, m: &Mantissa) {
        // Outward: the interval encloses the typed decimal.
        self.lo.assign_round(m.exact(), Round::Down);
        self.hi.assign_round(m.exact(), Round::Up);
    }
    fn set(&mut self, other: &Self) {
        self.lo.assign(&other.lo);
        self.hi.assign(&other.hi);
    }
    fn mul_f64(&mut self, x: f64) {
        self.lo.mul_assign_round(x, Round::Down);
        self.hi.mul_assign_round(x, Round::Up);
    }
    fn mul(&mut self, other: &Self) {
        self.lo.mul_assign_round(&other.lo, Round::Down);
        self.hi.mul_assign_round(&other.hi, Round::Up);
    }
    fn square(&mut self) {
        self.lo.square_round(Round::Down);
        self.hi.square_round(Round::Up);
    }
    fn div(&mut self, other: &Self) {
        self.lo.div_assign_round(&other.hi, Round::Down);
        self.hi.div_assign_round(&other.lo, Round::Up);
    }
    fn div_f64(&mut self, x: f64) {
        self.lo.div_assign_round(x, Round::Down);
        self.hi.div_assign_round(x, Round::Up);
    }
    fn add(&mut self, other: &Self) {
        self.lo.add_assign_round(&other.lo, Round::Down);
        self.hi.add_assign_round(&other.hi, Round::Up);
    }
    fn sqrt(&mut self) {
        self.lo.sqrt_round(Round::Down);
        self.hi.sqrt_round(Round::Up);
    }
    fn mul_pow2(&mut self, e: i64) {
        if e != 0 {
            // Exact: MPFR's exponent range dwarfs anything (1.9) produces.
            self.lo <<= clamp_shift(e);
            self.hi <<= clamp_shift(e);
        }
    }
}
