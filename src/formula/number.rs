//! The number types a [`Formula`](super::Formula) is evaluated in, behind
//! one small trait of whole-value operations (any sign, unlike the note's
//! hand kernels, which only ever see positive values).
//!
//! - `f32`, `f64`: hardware floats, the formula as written (`f32`,
//!   `f64-naive`).
//! - [`DoubleDouble`]: about 106 bits in the binary64 exponent range (`dd`).
//! - [`ScaledDd`]: a double-double significand in [1, 2) and an exponent
//!   kept as an `i64`, so that no intermediate overflows or underflows
//!   (`f64`, rounded to binary64 at the end).
//! - [`rug::Float`]: MPFR at a given precision, round to nearest (`mpfr`).
//! - [`Enclosure`]: a pair of MPFR bounds with outward rounding, so the
//!   exact value of the formula at the exact inputs lies between them
//!   (`interval`, and `correct`'s Ziv loop).
//!
//! An operation that is undefined at its arguments (division by zero, the
//! root of a negative number, or for an enclosure one that cannot be shown
//! defined) returns `None`.

use crate::criterion::DoubleDouble;
use rug::float::{Constant, Round};
use rug::{Float, Rational};

/// A number type a formula can be evaluated in.
pub(super) trait Number: Sized {
    /// What creating a value needs (a precision for MPFR).
    type Context: Copy;
    /// The exact rational `q`, rounded as the type rounds.
    fn rational(q: &Rational, cx: Self::Context) -> Self;
    /// The binary64 number `x`, exactly where the type can hold it.
    fn binary64(x: f64, cx: Self::Context) -> Self {
        Self::rational(&Rational::from_f64(x).unwrap_or_default(), cx)
    }
    /// A constant of the formula, from its exact value and its nearest
    /// double-double (precomputed once, so the fast types need no GMP).
    fn constant(q: &Rational, dd: DoubleDouble, cx: Self::Context) -> Self {
        let _ = dd;
        Self::rational(q, cx)
    }
    /// π.
    fn pi(cx: Self::Context) -> Self;
    /// `−a`.
    fn neg(a: &Self) -> Self;
    /// `a + b`.
    fn add(a: &Self, b: &Self) -> Self;
    /// `a − b`.
    fn sub(a: &Self, b: &Self) -> Self;
    /// `a · b`.
    fn mul(a: &Self, b: &Self) -> Self;
    /// `a / b`.
    fn div(a: &Self, b: &Self) -> Option<Self>;
    /// `√a`.
    fn sqrt(a: &Self) -> Option<Self>;
    /// `|a|`.
    fn abs(a: &Self) -> Self;
    /// `aⁿ` for a small integer n (a zero base with n < 0 is undefined).
    fn powi(a: &Self, n: i32) -> Option<Self> {
        let base = if n < 0 {
            Self::div(&Self::one_like(a), a)?
        } else {
            Self::clone_value(a)
        };
        let mut result = Self::one_like(a);
        for _ in 0..n.unsigned_abs() {
            result = Self::mul(&result, &base);
        }
        Some(result)
    }
    /// One, made like `a` (at its precision).
    fn one_like(a: &Self) -> Self;
    /// A copy of `a`.
    fn clone_value(a: &Self) -> Self;
}

macro_rules! hardware {
    ($t:ty) => {
        impl Number for $t {
            type Context = ();
            fn rational(q: &Rational, _: ()) -> Self {
                q.to_f64() as $t
            }
            fn binary64(x: f64, _: ()) -> Self {
                x as $t
            }
            fn constant(_: &Rational, dd: DoubleDouble, _: ()) -> Self {
                dd.hi as $t
            }
            fn pi(_: ()) -> Self {
                std::f64::consts::PI as $t
            }
            fn neg(a: &Self) -> Self {
                -a
            }
            fn add(a: &Self, b: &Self) -> Self {
                a + b
            }
            fn sub(a: &Self, b: &Self) -> Self {
                a - b
            }
            fn mul(a: &Self, b: &Self) -> Self {
                a * b
            }
            fn div(a: &Self, b: &Self) -> Option<Self> {
                (*b != 0.0).then(|| a / b)
            }
            fn sqrt(a: &Self) -> Option<Self> {
                (*a >= 0.0).then(|| a.sqrt())
            }
            fn abs(a: &Self) -> Self {
                a.abs()
            }
            fn powi(a: &Self, n: i32) -> Option<Self> {
                (n >= 0 || *a != 0.0).then(|| a.powi(n))
            }
            fn one_like(_: &Self) -> Self {
                1.0
            }
            fn clone_value(a: &Self) -> Self {
                *a
            }
        }
    };
}
hardware!(f32);
hardware!(f64);

impl Number for DoubleDouble {
    type Context = ();
    fn binary64(x: f64, _: ()) -> Self {
        DoubleDouble::from_f64(x)
    }
    fn constant(_: &Rational, dd: DoubleDouble, _: ()) -> Self {
        dd
    }
    fn rational(q: &Rational, _: ()) -> Self {
        // The nearest binary64, then the remainder, exactly enough for 106 bits.
        let hi = q.to_f64();
        if !hi.is_finite() || hi == 0.0 {
            return DoubleDouble::from_f64(hi);
        }
        let rest = q - Rational::from_f64(hi).unwrap_or_default();
        DoubleDouble {
            hi,
            lo: rest.to_f64(),
        }
    }
    fn pi(_: ()) -> Self {
        // π = 0x1.921fb54442d18p1 + 0x1.1a62633145c07p-53, to 107 bits.
        DoubleDouble {
            hi: std::f64::consts::PI,
            lo: 1.224_646_799_147_353_2e-16,
        }
    }
    fn neg(a: &Self) -> Self {
        DoubleDouble {
            hi: -a.hi,
            lo: -a.lo,
        }
    }
    fn add(a: &Self, b: &Self) -> Self {
        a.plus(*b)
    }
    fn sub(a: &Self, b: &Self) -> Self {
        a.plus(Self::neg(b))
    }
    fn mul(a: &Self, b: &Self) -> Self {
        a.times::<false>(*b)
    }
    fn div(a: &Self, b: &Self) -> Option<Self> {
        (b.hi != 0.0).then(|| a.divided_by::<false>(*b))
    }
    fn sqrt(a: &Self) -> Option<Self> {
        (a.hi >= 0.0).then(|| a.square_root::<false>())
    }
    fn abs(a: &Self) -> Self {
        if a.hi < 0.0 {
            Self::neg(a)
        } else {
            *a
        }
    }
    fn one_like(_: &Self) -> Self {
        DoubleDouble::from_f64(1.0)
    }
    fn clone_value(a: &Self) -> Self {
        *a
    }
}

/// `m · 2^e` with a double-double significand `|m| ∈ [1, 2)` (or `m = 0`)
/// and an unbounded exponent: double-double accuracy with no overflow or
/// underflow anywhere in the formula.
#[derive(Clone, Copy, Debug)]
pub struct ScaledDd {
    m: DoubleDouble,
    e: i64,
}

/// Exponent differences beyond which the smaller term of a sum cannot
/// change the double-double result.
const NEGLIGIBLE: i64 = 120;

impl ScaledDd {
    fn zero() -> Self {
        ScaledDd {
            m: DoubleDouble::default(),
            e: 0,
        }
    }

    /// Brings `m` back to [1, 2) by an exact power of two.
    fn normalised(m: DoubleDouble, e: i64) -> Self {
        if m.hi == 0.0 || !m.hi.is_finite() {
            return ScaledDd { m, e: 0 };
        }
        let (_, k) = crate::criterion::split_f64(m.hi.abs());
        let scale = crate::criterion::scale_f64;
        ScaledDd {
            m: DoubleDouble {
                hi: scale(m.hi, -k),
                lo: scale(m.lo, -k),
            },
            e: e + k,
        }
    }

    /// The value rounded to binary64: ±∞ beyond the range, 0 below it.
    pub fn to_f64(self) -> f64 {
        if self.m.hi == 0.0 {
            return 0.0;
        }
        crate::criterion::scale_f64(self.m.hi, self.e.clamp(-1100, 1100))
    }

    /// The value as decimal text with the digits a double-double carries
    /// (28 significant digits), whatever its exponent.
    pub fn dd_text(self) -> String {
        if self.m.hi == 0.0 {
            return "0".to_string();
        }
        let mut x = Float::with_val(128, self.m.hi) + self.m.lo;
        x <<= self.e.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32;
        x.to_string_radix(10, Some(28))
    }

    /// The value as an MPFR number of `bits` bits (exact from 107 bits on).
    pub fn to_float(self, bits: u32) -> Float {
        let mut x = Float::with_val(bits.max(107), self.m.hi) + self.m.lo;
        x <<= self
            .e
            .clamp(i64::from(i32::MIN / 2), i64::from(i32::MAX / 2)) as i32;
        Float::with_val(bits, x)
    }

    /// The binary exponent (the value is in [2^e, 2^(e+1)) in magnitude).
    pub fn exponent(self) -> Option<i64> {
        (self.m.hi != 0.0).then_some(self.e)
    }
}

impl Number for ScaledDd {
    type Context = ();
    fn binary64(x: f64, _: ()) -> Self {
        if x == 0.0 {
            return Self::zero();
        }
        let (m, e) = crate::criterion::split_f64(x.abs());
        let m = if x < 0.0 { -m } else { m };
        ScaledDd {
            m: DoubleDouble::from_f64(m),
            e,
        }
    }
    fn constant(q: &Rational, dd: DoubleDouble, cx: ()) -> Self {
        if dd.hi.is_normal() {
            Self::normalised(dd, 0)
        } else {
            Self::rational(q, cx)
        }
    }
    fn rational(q: &Rational, _: ()) -> Self {
        // Scale q into [1, 2) by a power of two first: its own exponent may
        // lie far outside the binary64 range.
        if q.cmp0().is_eq() {
            return Self::zero();
        }
        let bits = q.numer().significant_bits() as i64 - q.denom().significant_bits() as i64;
        let scaled = if bits >= 0 {
            Rational::from(q >> (bits as u32))
        } else {
            Rational::from(q << ((-bits) as u32))
        };
        Self::normalised(DoubleDouble::rational(&scaled, ()), bits)
    }
    fn pi(_: ()) -> Self {
        Self::normalised(DoubleDouble::pi(()), 0)
    }
    fn neg(a: &Self) -> Self {
        ScaledDd {
            m: DoubleDouble::neg(&a.m),
            e: a.e,
        }
    }
    fn add(a: &Self, b: &Self) -> Self {
        if a.m.hi == 0.0 {
            return *b;
        }
        if b.m.hi == 0.0 {
            return *a;
        }
        let (big, small) = if a.e >= b.e { (a, b) } else { (b, a) };
        let d = big.e - small.e;
        if d > NEGLIGIBLE {
            return *big;
        }
        let scale = crate::criterion::scale_f64;
        let shifted = DoubleDouble {
            hi: scale(small.m.hi, -d),
            lo: scale(small.m.lo, -d),
        };
        Self::normalised(big.m.plus(shifted), big.e)
    }
    fn sub(a: &Self, b: &Self) -> Self {
        Self::add(a, &Self::neg(b))
    }
    fn mul(a: &Self, b: &Self) -> Self {
        if a.m.hi == 0.0 || b.m.hi == 0.0 {
            return Self::zero();
        }
        Self::normalised(a.m.times::<false>(b.m), a.e + b.e)
    }
    fn div(a: &Self, b: &Self) -> Option<Self> {
        if b.m.hi == 0.0 {
            return None;
        }
        if a.m.hi == 0.0 {
            return Some(Self::zero());
        }
        Some(Self::normalised(a.m.divided_by::<false>(b.m), a.e - b.e))
    }
    fn sqrt(a: &Self) -> Option<Self> {
        if a.m.hi < 0.0 {
            return None;
        }
        if a.m.hi == 0.0 {
            return Some(Self::zero());
        }
        // An even exponent halves exactly: m·2^e = (2m)·2^(e−1) when e is odd.
        let (m, e) = if a.e.rem_euclid(2) == 1 {
            (a.m.times_f64::<false>(2.0), a.e - 1)
        } else {
            (a.m, a.e)
        };
        Some(Self::normalised(m.square_root::<false>(), e / 2))
    }
    fn abs(a: &Self) -> Self {
        ScaledDd {
            m: DoubleDouble::abs(&a.m),
            e: a.e,
        }
    }
    fn one_like(_: &Self) -> Self {
        ScaledDd {
            m: DoubleDouble::from_f64(1.0),
            e: 0,
        }
    }
    fn clone_value(a: &Self) -> Self {
        *a
    }
}

impl Number for Float {
    type Context = u32;
    fn rational(q: &Rational, prec: u32) -> Self {
        Float::with_val(prec, q)
    }
    fn pi(prec: u32) -> Self {
        Float::with_val(prec, Constant::Pi)
    }
    fn neg(a: &Self) -> Self {
        Float::with_val(a.prec(), -a)
    }
    fn add(a: &Self, b: &Self) -> Self {
        Float::with_val(a.prec(), a + b)
    }
    fn sub(a: &Self, b: &Self) -> Self {
        Float::with_val(a.prec(), a - b)
    }
    fn mul(a: &Self, b: &Self) -> Self {
        Float::with_val(a.prec(), a * b)
    }
    fn div(a: &Self, b: &Self) -> Option<Self> {
        (!b.is_zero()).then(|| Float::with_val(a.prec(), a / b))
    }
    fn sqrt(a: &Self) -> Option<Self> {
        (!a.is_sign_negative() || a.is_zero()).then(|| Float::with_val(a.prec(), a.sqrt_ref()))
    }
    fn abs(a: &Self) -> Self {
        Float::with_val(a.prec(), a.abs_ref())
    }
    fn powi(a: &Self, n: i32) -> Option<Self> {
        use rug::ops::Pow;
        (n >= 0 || !a.is_zero()).then(|| Float::with_val(a.prec(), a.pow(n)))
    }
    fn one_like(a: &Self) -> Self {
        Float::with_val(a.prec(), 1)
    }
    fn clone_value(a: &Self) -> Self {
        a.clone()
    }
}

/// `[lo, hi]`: MPFR bounds rounded outward, so the exact value lies
/// between them.
#[derive(Clone, Debug)]
pub struct Enclosure {
    /// The lower bound.
    pub lo: Float,
    /// The upper bound.
    pub hi: Float,
}

impl Enclosure {
    fn prec(&self) -> u32 {
        self.lo.prec()
    }

    fn contains_zero(&self) -> bool {
        !self.lo.is_sign_positive() || self.lo.is_zero()
    }
}

macro_rules! rounded {
    ($prec:expr, $value:expr, $round:expr) => {
        Float::with_val_round($prec, $value, $round).0
    };
}

impl Number for Enclosure {
    type Context = u32;
    fn rational(q: &Rational, prec: u32) -> Self {
        Enclosure {
            lo: rounded!(prec, q, Round::Down),
            hi: rounded!(prec, q, Round::Up),
        }
    }
    fn pi(prec: u32) -> Self {
        Enclosure {
            lo: rounded!(prec, Constant::Pi, Round::Down),
            hi: rounded!(prec, Constant::Pi, Round::Up),
        }
    }
    fn neg(a: &Self) -> Self {
        Enclosure {
            lo: Float::with_val(a.prec(), -&a.hi),
            hi: Float::with_val(a.prec(), -&a.lo),
        }
    }
    fn add(a: &Self, b: &Self) -> Self {
        let p = a.prec();
        Enclosure {
            lo: rounded!(p, &a.lo + &b.lo, Round::Down),
            hi: rounded!(p, &a.hi + &b.hi, Round::Up),
        }
    }
    fn sub(a: &Self, b: &Self) -> Self {
        let p = a.prec();
        Enclosure {
            lo: rounded!(p, &a.lo - &b.hi, Round::Down),
            hi: rounded!(p, &a.hi - &b.lo, Round::Up),
        }
    }
    fn mul(a: &Self, b: &Self) -> Self {
        let p = a.prec();
        let pairs = [
            (&a.lo, &b.lo),
            (&a.lo, &b.hi),
            (&a.hi, &b.lo),
            (&a.hi, &b.hi),
        ];
        let mut lo: Option<Float> = None;
        let mut hi: Option<Float> = None;
        for (x, y) in pairs {
            let l = rounded!(p, x * y, Round::Down);
            let h = rounded!(p, x * y, Round::Up);
            if lo.as_ref().is_none_or(|v| l < *v) {
                lo = Some(l);
            }
            if hi.as_ref().is_none_or(|v| h > *v) {
                hi = Some(h);
            }
        }
        Enclosure {
            lo: lo.unwrap_or_else(|| Float::new(p)),
            hi: hi.unwrap_or_else(|| Float::new(p)),
        }
    }
    fn div(a: &Self, b: &Self) -> Option<Self> {
        // Defined only where the divisor is certainly not zero.
        let b_straddles = b.contains_zero() && (!b.hi.is_sign_negative() || b.hi.is_zero());
        if b_straddles {
            return None;
        }
        let p = a.prec();
        let inverse = Enclosure {
            lo: rounded!(p, 1 / &b.hi, Round::Down),
            hi: rounded!(p, 1 / &b.lo, Round::Up),
        };
        Some(Self::mul(a, &inverse))
    }
    fn sqrt(a: &Self) -> Option<Self> {
        // The argument of a certified result's root is certified
        // non-negative; an enclosure that dips below zero only does so by
        // rounding, and is cut at zero. Wholly negative is undefined.
        if a.hi.is_sign_negative() && !a.hi.is_zero() {
            return None;
        }
        let p = a.prec();
        let lo = if a.lo.is_sign_negative() {
            Float::new(p)
        } else {
            rounded!(p, a.lo.sqrt_ref(), Round::Down)
        };
        Some(Enclosure {
            lo,
            hi: rounded!(p, a.hi.sqrt_ref(), Round::Up),
        })
    }
    fn abs(a: &Self) -> Self {
        let p = a.prec();
        if !a.lo.is_sign_negative() {
            a.clone()
        } else if a.hi.is_sign_negative() {
            Self::neg(a)
        } else {
            let top = if Float::with_val(p, -&a.lo) > a.hi {
                Float::with_val(p, -&a.lo)
            } else {
                a.hi.clone()
            };
            Enclosure {
                lo: Float::new(p),
                hi: top,
            }
        }
    }
    fn powi(a: &Self, n: i32) -> Option<Self> {
        // An even power of an enclosure that holds zero is at least zero.
        let base = if n % 2 == 0 { Self::abs(a) } else { a.clone() };
        let power = {
            let mut result = Self::one_like(a);
            for _ in 0..n.unsigned_abs() {
                result = Self::mul(&result, &base);
            }
            result
        };
        if n < 0 {
            Self::div(&Self::one_like(a), &power)
        } else {
            Some(power)
        }
    }
    fn one_like(a: &Self) -> Self {
        Enclosure {
            lo: Float::with_val(a.prec(), 1),
            hi: Float::with_val(a.prec(), 1),
        }
    }
    fn clone_value(a: &Self) -> Self {
        a.clone()
    }
}
