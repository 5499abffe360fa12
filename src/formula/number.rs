//! The number types a [`Formula`](super::Formula) is evaluated in, behind
//! one small trait of whole-value operations (any sign, unlike the note's
//! hand kernels, which only ever see positive values).
//!
//! - `f32`, `f64`: hardware floats, the formula as written (`f32`,
//!   `f64-naive`).
//! - [`ScaledDd`]: a double-double significand in [1, 2) and an exponent
//!   kept as an `i64`, so that no intermediate overflows or underflows
//!   (`f64`, rounded to binary64 at the end).
//! - [`rug::Float`]: MPFR at a given precision, round to nearest (`mpfr`).
//! - [`Enclosure`]: a pair of MPFR bounds with outward rounding, so the
//!   exact value of the formula at the exact inputs lies between them
//!   (`interval`, and `correct`'s Ziv loop).
//!
//! Roots, sin, cos, exp and log are each type's own where it has them
//! (libm's, MPFR's); [`ScaledDd`] computes roots in double-double and the
//! other functions through MPFR at [`FUNCTION_BITS`].
//!
//! An operation that is undefined at its arguments (division by zero, the
//! root of a negative number, the logarithm of a number that is not
//! positive, or for an enclosure one that cannot be shown defined) returns
//! `None`.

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
    /// The non-negative `n`-th root of `a ≥ 0`, `n ≥ 2`.
    fn root(a: &Self, n: u32) -> Option<Self>;
    /// `sin a`, `a` in radians.
    fn sin(a: &Self) -> Self;
    /// `cos a`, `a` in radians.
    fn cos(a: &Self) -> Self;
    /// `eᵃ`.
    fn exp(a: &Self) -> Self;
    /// The natural logarithm of `a > 0`.
    fn ln(a: &Self) -> Option<Self>;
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
            fn root(a: &Self, n: u32) -> Option<Self> {
                // As written: libm's root where it has one, else a power.
                (*a >= 0.0).then(|| match n {
                    2 => a.sqrt(),
                    3 => a.cbrt(),
                    _ => a.powf(1.0 / n as $t),
                })
            }
            fn sin(a: &Self) -> Self {
                a.sin()
            }
            fn cos(a: &Self) -> Self {
                a.cos()
            }
            fn exp(a: &Self) -> Self {
                a.exp()
            }
            fn ln(a: &Self) -> Option<Self> {
                (*a > 0.0).then(|| a.ln())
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

/// The double-double nearest to `q` (its binary64 rounding, then the
/// remainder's), ±∞ or 0 where `q` leaves the binary64 range.
pub(super) fn nearest_dd(q: &Rational) -> DoubleDouble {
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

/// π = 0x1.921fb54442d18p1 + 0x1.1a62633145c07p-53, to 107 bits.
pub(super) const PI_DD: DoubleDouble = DoubleDouble {
    hi: std::f64::consts::PI,
    lo: 1.224_646_799_147_353_2e-16,
};

/// The double-double nearest to the `n`-th root of `a ≥ 1` (`n ≥ 2`):
/// libm's binary64 root, then one Newton step whose residual `a − y₀ⁿ`
/// is formed in double-double, which doubles the correct bits (about 2⁻¹⁰⁴
/// relative for small `n`; callers that need a proof bound it afterwards).
#[inline(always)]
pub(super) fn dd_root<const F: bool>(a: DoubleDouble, n: u32) -> DoubleDouble {
    let y0 = match n {
        2 => a.hi.sqrt(),
        3 => a.hi.cbrt(),
        _ => a.hi.powf(1.0 / f64::from(n)),
    };
    let mut p = DoubleDouble::from_f64(1.0);
    for _ in 0..n {
        p = p.times_f64::<F>(y0);
    }
    let residual = a.plus(DoubleDouble {
        hi: -p.hi,
        lo: -p.lo,
    });
    let slope = f64::from(n) * p.hi / y0;
    let step = residual.hi / slope;
    // |step| is far below half an ulp of y0: the sum is exact as hi + lo.
    let hi = y0 + step;
    DoubleDouble {
        hi,
        lo: step - (hi - y0),
    }
}

/// The working precision of the functions that [`ScaledDd`] and the
/// bounded double-double evaluate through MPFR.
pub(super) const FUNCTION_BITS: u32 = 128;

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

    /// The MPFR number `x` rounded to double-double, whatever its exponent
    /// (±∞ stays infinite).
    fn from_float(x: &Float) -> Self {
        let Some(e) = x.get_exp() else {
            return if x.is_infinite() {
                ScaledDd {
                    m: DoubleDouble::from_f64(x.to_f64()),
                    e: 0,
                }
            } else {
                Self::zero()
            };
        };
        // x = f·2^e with |f| ∈ [½, 1): scale into [1, 2) exactly.
        let k = i64::from(e) - 1;
        let scaled = Float::with_val(x.prec(), x >> (e - 1));
        let hi = scaled.to_f64();
        let lo = Float::with_val(x.prec(), &scaled - hi).to_f64();
        Self::normalised(DoubleDouble { hi, lo }, k)
    }

    /// `f(self)` through MPFR at [`FUNCTION_BITS`], rounded back.
    fn through_mpfr(self, f: impl Fn(&Float) -> Float) -> Self {
        Self::from_float(&f(&self.to_float(FUNCTION_BITS)))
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
        Self::normalised(nearest_dd(&scaled), bits)
    }
    fn pi(_: ()) -> Self {
        Self::normalised(PI_DD, 0)
    }
    fn neg(a: &Self) -> Self {
        ScaledDd {
            m: DoubleDouble {
                hi: -a.m.hi,
                lo: -a.m.lo,
            },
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
        if a.m.hi < 0.0 {
            Self::neg(a)
        } else {
            *a
        }
    }
    fn root(a: &Self, n: u32) -> Option<Self> {
        if a.m.hi < 0.0 {
            return None;
        }
        if a.m.hi == 0.0 {
            return Some(Self::zero());
        }
        // m·2^e = (m·2^r)·2^(qn) with 0 ≤ r < n: the root of a number in
        // [1, 2ⁿ), times the exact 2^q.
        let n64 = i64::from(n);
        let (q, r) = (a.e.div_euclid(n64), a.e.rem_euclid(n64));
        let scale = crate::criterion::scale_f64;
        let m = DoubleDouble {
            hi: scale(a.m.hi, r),
            lo: scale(a.m.lo, r),
        };
        Some(Self::normalised(dd_root::<false>(m, n), q))
    }
    fn sin(a: &Self) -> Self {
        a.through_mpfr(|x| Float::with_val(x.prec(), x.sin_ref()))
    }
    fn cos(a: &Self) -> Self {
        a.through_mpfr(|x| Float::with_val(x.prec(), x.cos_ref()))
    }
    fn exp(a: &Self) -> Self {
        a.through_mpfr(|x| Float::with_val(x.prec(), x.exp_ref()))
    }
    fn ln(a: &Self) -> Option<Self> {
        (a.m.hi > 0.0).then(|| a.through_mpfr(|x| Float::with_val(x.prec(), x.ln_ref())))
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
    fn root(a: &Self, n: u32) -> Option<Self> {
        (!a.is_sign_negative() || a.is_zero()).then(|| Float::with_val(a.prec(), a.root_ref(n)))
    }
    fn sin(a: &Self) -> Self {
        Float::with_val(a.prec(), a.sin_ref())
    }
    fn cos(a: &Self) -> Self {
        Float::with_val(a.prec(), a.cos_ref())
    }
    fn exp(a: &Self) -> Self {
        Float::with_val(a.prec(), a.exp_ref())
    }
    fn ln(a: &Self) -> Option<Self> {
        (a.is_sign_positive() && !a.is_zero()).then(|| Float::with_val(a.prec(), a.ln_ref()))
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
    fn root(a: &Self, n: u32) -> Option<Self> {
        // As for √: a lower bound below zero only by rounding is cut at
        // zero; wholly negative is undefined. The root is increasing.
        if a.hi.is_sign_negative() && !a.hi.is_zero() {
            return None;
        }
        let p = a.prec();
        let lo = if a.lo.is_sign_negative() {
            Float::new(p)
        } else {
            rounded!(p, a.lo.root_ref(n), Round::Down)
        };
        Some(Enclosure {
            lo,
            hi: rounded!(p, a.hi.root_ref(n), Round::Up),
        })
    }
    fn sin(a: &Self) -> Self {
        periodic(a, Periodic::Sin)
    }
    fn cos(a: &Self) -> Self {
        periodic(a, Periodic::Cos)
    }
    fn exp(a: &Self) -> Self {
        // Increasing: MPFR's correctly rounded exp at each end, outward.
        let p = a.prec();
        Enclosure {
            lo: rounded!(p, a.lo.exp_ref(), Round::Down),
            hi: rounded!(p, a.hi.exp_ref(), Round::Up),
        }
    }
    fn ln(a: &Self) -> Option<Self> {
        // Undefined when certainly not positive; a lower bound at or below
        // zero (by rounding: the argument is certified positive) gives −∞,
        // which a higher precision narrows.
        if a.hi.is_sign_negative() || a.hi.is_zero() {
            return None;
        }
        let p = a.prec();
        let lo = if a.lo.is_sign_negative() || a.lo.is_zero() {
            Float::with_val(p, rug::float::Special::NegInfinity)
        } else {
            rounded!(p, a.lo.ln_ref(), Round::Down)
        };
        Some(Enclosure {
            lo,
            hi: rounded!(p, a.hi.ln_ref(), Round::Up),
        })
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

/// The precision beyond which the range reduction of [`periodic`] gives up
/// and answers [−1, 1] (an argument beyond 2^65000 in magnitude).
const MAX_REDUCTION_BITS: u32 = 1 << 16;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Periodic {
    Sin,
    Cos,
}

/// sin or cos of an enclosure. Between two consecutive multiples of π/2
/// each function is monotonic, so its range over `[lo, hi]` lies between
/// its values at the ends (MPFR's, rounded outward) and the extrema ±1 at
/// the multiples of π/2 inside. Which multiples are inside is decided from
/// `t = x/(π/2)`, bounded outward with enough bits that its integer part
/// is right (the argument's exponent more than the working precision); a
/// multiple counted that is not inside only widens the enclosure.
fn periodic(a: &Enclosure, f: Periodic) -> Enclosure {
    let p = a.prec();
    let full = Enclosure {
        lo: Float::with_val(p, -1),
        hi: Float::with_val(p, 1),
    };
    let magnitude = |x: &Float| x.get_exp().map_or(0, |e| e.max(0).unsigned_abs());
    if !a.lo.is_finite() || !a.hi.is_finite() {
        return full;
    }
    let bits = p
        .saturating_add(magnitude(&a.lo).max(magnitude(&a.hi)))
        .saturating_add(16);
    if bits > MAX_REDUCTION_BITS {
        return full;
    }
    let half_pi_lo = rounded!(bits, Constant::Pi, Round::Down) / 2u32;
    let half_pi_hi = rounded!(bits, Constant::Pi, Round::Up) / 2u32;
    // t_lo ≤ lo/(π/2) and t_hi ≥ hi/(π/2).
    let t_lo = if a.lo.is_sign_negative() {
        rounded!(bits, &a.lo / &half_pi_lo, Round::Down)
    } else {
        rounded!(bits, &a.lo / &half_pi_hi, Round::Down)
    };
    let t_hi = if a.hi.is_sign_negative() {
        rounded!(bits, &a.hi / &half_pi_hi, Round::Up)
    } else {
        rounded!(bits, &a.hi / &half_pi_lo, Round::Up)
    };
    let (Some(q_lo), Some(q_hi)) = (t_lo.floor().to_integer(), t_hi.floor().to_integer()) else {
        return full;
    };
    let crossings = rug::Integer::from(&q_hi - &q_lo);
    if crossings >= 4 {
        return full;
    }
    let value = |x: &Float, round: Round| match f {
        Periodic::Sin => rounded!(p, x.sin_ref(), round),
        Periodic::Cos => rounded!(p, x.cos_ref(), round),
    };
    let (l1, l2) = (value(&a.lo, Round::Down), value(&a.hi, Round::Down));
    let (h1, h2) = (value(&a.lo, Round::Up), value(&a.hi, Round::Up));
    let mut lo = if l1 < l2 { l1 } else { l2 };
    let mut hi = if h1 > h2 { h1 } else { h2 };
    // The multiples j·π/2 with q_lo < j ≤ q_hi, by j mod 4: sin is 1 at
    // j ≡ 1 and −1 at j ≡ 3; cos is 1 at j ≡ 0 and −1 at j ≡ 2.
    let (top, bottom) = match f {
        Periodic::Sin => (1, 3),
        Periodic::Cos => (0, 2),
    };
    let mut j = q_lo;
    while j < q_hi {
        j += 1u32;
        let class = j.mod_u(4);
        if class == top {
            hi = Float::with_val(p, 1);
        } else if class == bottom {
            lo = Float::with_val(p, -1);
        }
    }
    Enclosure { lo, hi }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enclosure(lo: f64, hi: f64) -> Enclosure {
        Enclosure {
            lo: Float::with_val(64, lo),
            hi: Float::with_val(64, hi),
        }
    }

    fn holds(e: &Enclosure, x: &Float) -> bool {
        e.lo <= *x && *x <= e.hi
    }

    #[test]
    fn sin_and_cos_of_an_interval_hold_every_value_in_it() {
        let intervals = [
            (0.1, 0.2),
            (1.5, 1.6), // holds π/2: sin reaches 1
            (3.1, 3.2), // holds π: cos reaches −1
            (4.7, 4.8), // holds 3π/2: sin reaches −1
            (-0.1, 0.1),
            (1e300, 1e300),
            (1e22, 1e22 + 1e7),
            (-7.0, -6.0),
            (0.0, 10.0),
        ];
        for (lo, hi) in intervals {
            let e = enclosure(lo, hi);
            let (s, c) = (Enclosure::sin(&e), Enclosure::cos(&e));
            let (l, h) = (Float::with_val(400, lo), Float::with_val(400, hi));
            let width = Float::with_val(400, &h - &l);
            for k in 0..=16u32 {
                let x = Float::with_val(400, &l + Float::with_val(400, &width * k) / 16u32);
                assert!(holds(&s, &Float::with_val(400, x.sin_ref())), "sin {x}");
                assert!(holds(&c, &Float::with_val(400, x.cos_ref())), "cos {x}");
            }
        }
        // The extrema are reached only where the interval holds them.
        assert_eq!(Enclosure::sin(&enclosure(1.5, 1.6)).hi, 1);
        assert!(Enclosure::sin(&enclosure(0.1, 0.2)).hi < 1);
        assert_eq!(Enclosure::cos(&enclosure(3.1, 3.2)).lo, -1);
        assert_eq!(Enclosure::sin(&enclosure(4.7, 4.8)).lo, -1);
        // A point is enclosed tightly, even at 10³⁰⁰ radians.
        let far = Enclosure::sin(&enclosure(1e300, 1e300));
        let width = Float::with_val(64, &far.hi - &far.lo);
        assert!(width < Float::with_val(64, 1e-18), "{width}");
    }

    #[test]
    fn monotonic_functions_of_an_interval_are_rounded_outward() {
        let e = enclosure(2.0, 3.0);
        let exact = |x: f64, f: fn(&Float) -> Float| f(&Float::with_val(400, x));
        let exp = Enclosure::exp(&e);
        assert!(exp.lo <= exact(2.0, |x| x.clone().exp()));
        assert!(exp.hi >= exact(3.0, |x| x.clone().exp()));
        let ln = Enclosure::ln(&e).expect("positive");
        assert!(ln.lo <= exact(2.0, |x| x.clone().ln()));
        assert!(ln.hi >= exact(3.0, |x| x.clone().ln()));
        let root = Enclosure::root(&e, 3).expect("positive");
        assert!(root.lo <= exact(2.0, |x| x.clone().cbrt()));
        assert!(root.hi >= exact(3.0, |x| x.clone().cbrt()));
        // Below zero only by rounding: the logarithm's lower end is −∞ (a
        // higher precision narrows it), the root's zero.
        let straddles = enclosure(-1e-30, 2.0);
        assert!(Enclosure::ln(&straddles)
            .expect("maybe positive")
            .lo
            .is_infinite());
        assert_eq!(
            Enclosure::root(&straddles, 3).expect("maybe positive").lo,
            0
        );
        assert!(Enclosure::ln(&enclosure(-2.0, 0.0)).is_none());
        assert!(Enclosure::root(&enclosure(-2.0, -1.0), 3).is_none());
    }

    #[test]
    fn the_scaled_double_double_root_keeps_its_exponent_apart() {
        // 10⁹⁰⁰ is far beyond binary64; its cube root is 10³⁰⁰.
        use rug::ops::Pow;
        let big = ScaledDd::rational(&Rational::from(rug::Integer::from(10).pow(900u32)), ());
        let root = ScaledDd::root(&big, 3).expect("positive");
        assert_eq!(root.to_f64(), 1e300);
        let tiny = ScaledDd::binary64(5e-324, ());
        let exact = Float::with_val(300, Float::with_val(300, 5e-324).root_ref(7)).to_f64();
        assert_eq!(ScaledDd::root(&tiny, 7).expect("positive").to_f64(), exact);
    }
}
