//! Double-double with an unbounded exponent and a running error bound: the
//! fast path of a formula's `f64` and `correct`, before any MPFR.
//!
//! A [`Bounded`] is `V = (hi + lo)·2^e` with `|hi| ∈ [1, 2)` (or `V = 0`)
//! and a bound `err` such that the exact value `X` of the sub-formula at
//! the exact inputs satisfies `|X − V| ≤ err·2^e`. Each operation derives
//! the new bound from the operands' bounds and the proven relative error
//! of the double-double operation (Joldes, Muller and Popescu, TOMS 2017,
//! the bounds of [`crate::criterion::DD_OP_BOUNDS`], in units of
//! u² = 2⁻¹⁰⁶):
//!
//! - `X + Y`: `err_x + err_y + 4u²·|V|`; a term more than 2¹²⁰ below the
//!   other is not added but its whole magnitude joins the bound;
//! - `X · Y`: `|V_x|·err_y + |V_y|·err_x + err_x·err_y + 7u²·|V|`;
//! - `X / Y`: `(err_x + |V|·err_y)/(|V_y| − err_y) + 16u²·|V|`, only when
//!   `|V_y| > err_y` (else the divisor may be zero and the bound is ∞);
//! - `√X`: `err_x/√V_x + 4u²·|V|` (as `√X − √V = (X − V)/(√X + √V)`),
//!   `√err_x` at `V_x = 0`.
//!
//! - `X^(1/n)`: an a-posteriori bound. The root `y` of the mantissa
//!   (scaled by 2^r, r = e mod n, into [1, 2ⁿ)) is computed in double-double
//!   without a proof; then the residual `yⁿ − V` is bounded with the rules
//!   above, `|yⁿ − X| ≤ δ`, and the mean value theorem gives
//!   `|y − X^(1/n)| ≤ δ/(n·ξⁿ⁻¹)` with ξ between them, bounded below from
//!   `yⁿ` once δ is small (else the result is undecided);
//! - `sin`, `cos`, `exp`, `log`: the interval `V ± err` is taken to MPFR at
//!   128 bits, the function applied with outward rounding (as `interval`
//!   does), and the enclosure brought back as its midpoint and half-width.
//!
//! The bound is itself computed in binary64, rounded to nearest: each
//! expression of at most six operations on non-negative numbers errs by
//! less than 6u relative, so it is multiplied by `1 + 2⁻⁵⁰` (two factors
//! for the longer ones), and a term of 2⁻¹⁰⁰⁰ (in units of 2^e, where the
//! value is at least 1) covers any underflow. A bound that is not finite
//! (a divisor or radicand whose sign the enclosure cannot tell) makes the
//! result undecided, never wrong: every decision reads `err ≤ limit`, which
//! is false for ∞ and NaN.
//!
//! [`Bounded::decide`] then says whether every real number within the
//! bound rounds to one binary64 (the correctly rounded value), or only that
//! the rounded double-double is within 1 ulp; results that are subnormal or
//! beyond the binary64 range are left to the Ziv loop.

use super::number::{dd_root, Enclosure, Number, FUNCTION_BITS};
use crate::criterion::DoubleDouble;
use rug::float::Round;
use rug::{Float, Rational};
use std::cmp::Ordering::{Equal, Greater, Less};

/// u² = 2⁻¹⁰⁶.
const U2: f64 = f64::from_bits((1023 - 106) << 52);
/// 1 + 2⁻⁵⁰: covers the rounding of a short bound expression.
const UP: f64 = 1.0 + f64::from_bits((1023 - 50) << 52);
/// 1 − 2⁻⁵⁰: the same, for a quantity that must be bounded from below.
const DOWN: f64 = 1.0 - f64::from_bits((1023 - 50) << 52);
/// 2⁻²³: half the relative shortfall of ξⁿ⁻¹ below yⁿ⁻¹ in [`Bounded::root`].
const TO_XI: f64 = f64::from_bits((1023 - 23) << 52);
/// 2⁻¹⁰⁰⁰: covers underflow in the bound's own arithmetic.
const TINY: f64 = f64::from_bits((1023 - 1000) << 52);
/// Exponent differences beyond which the smaller term is not added.
const NEGLIGIBLE: i64 = 120;
/// The bound below which the rounded double-double is within 1 ulp
/// (in units of 2^e, where one ulp of `hi` is 2⁻⁵²).
const ONE_ULP_SLACK: f64 = f64::from_bits((1023 - 60) << 52);

/// `(hi + lo)·2^e` within `err·2^e` of the exact value (see the module
/// documentation).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Bounded {
    m: DoubleDouble,
    e: i64,
    err: f64,
}

/// What the bound decides about rounding the value to binary64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Decision {
    /// Every value within the bound rounds to this binary64 (±∞ for an
    /// overflow): the correctly rounded result.
    Correct(f64),
    /// The rounded double-double, within 1 ulp of the exact value; not
    /// shown to be the correctly rounded one.
    WithinOneUlp(f64),
    /// Nothing decided: a subnormal result, one near the overflow
    /// threshold, a bound too wide (cancellation), or an exact zero's
    /// neighbourhood. The Ziv loop decides.
    Undecided,
}

/// 2^k for −1022 ≤ k ≤ 1023.
#[inline(always)]
fn pow2(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `x · 2^-d` for `d ≥ 0`, never rounded below the true value by more
/// than [`TINY`] covers.
#[inline(always)]
fn down_by(x: f64, d: i64) -> f64 {
    if d > 1000 {
        TINY
    } else {
        x * pow2(-d)
    }
}

/// `x · 2^k` for any `k`, rounded so that it never falls below the true
/// value by more than [`TINY`] covers, and ∞ when it overflows.
fn scaled_bound(x: f64, k: i64) -> f64 {
    if x == 0.0 {
        0.0
    } else if k > 1000 {
        f64::INFINITY
    } else if k < -1000 {
        TINY
    } else {
        x * pow2(k.min(0)) * pow2(k.max(0))
    }
}

/// An upper bound of `|hi + lo|` (before the final [`UP`]).
#[inline(always)]
fn magnitude(m: DoubleDouble) -> f64 {
    m.hi.abs() + m.lo.abs()
}

/// The binary exponent of a normal binary64 `x ≠ 0`.
#[inline(always)]
fn exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023
}

impl Bounded {
    /// Brings the mantissa to [1, 2) by an exact power of two, scaling the
    /// bound with it. Mantissas here are normal binary64 numbers (between
    /// 2⁻¹³⁰ and 8), so the scaling is exact.
    #[inline(always)]
    fn normalised(m: DoubleDouble, e: i64, err: f64) -> Bounded {
        if m.hi == 0.0 || !m.hi.is_normal() {
            // A zero keeps the scale of its operands, so its bound stays
            // meaningful; a non-finite mantissa cannot happen for finite
            // operands and is made undecided.
            let err = if m.hi == 0.0 { err } else { f64::INFINITY };
            return Bounded {
                m: DoubleDouble::default(),
                e,
                err,
            };
        }
        let k = exponent(m.hi);
        let f = pow2(-k);
        Bounded {
            m: DoubleDouble {
                hi: m.hi * f,
                lo: m.lo * f,
            },
            e: e + k,
            err: err * f,
        }
    }

    /// The binary64 number `x`, exactly.
    #[inline(always)]
    pub(crate) fn binary64(x: f64) -> Bounded {
        if x == 0.0 {
            return Bounded::default();
        }
        let (m, e) = crate::criterion::split_f64(x.abs());
        Bounded {
            m: DoubleDouble::from_f64(if x < 0.0 { -m } else { m }),
            e,
            err: 0.0,
        }
    }

    /// The exact rational `q`, to double-double accuracy, with the exact
    /// error of that rounding (rounded up) as its bound.
    pub(crate) fn rational(q: &Rational) -> Bounded {
        if q.cmp0().is_eq() {
            return Bounded::default();
        }
        let bits = q.numer().significant_bits() as i64 - q.denom().significant_bits() as i64;
        let scaled = if bits >= 0 {
            Rational::from(q >> (bits as u32))
        } else {
            Rational::from(q << ((-bits) as u32))
        };
        let m = DoubleDouble {
            hi: scaled.to_f64(),
            lo: (scaled.clone() - Rational::from_f64(scaled.to_f64()).unwrap_or_default()).to_f64(),
        };
        let dd = Rational::from_f64(m.hi).unwrap_or_default()
            + Rational::from_f64(m.lo).unwrap_or_default();
        let err = (scaled.clone() - dd).abs().to_f64() * UP + TINY;
        Bounded::normalised(m, bits, err)
    }

    /// π, within 2⁻¹⁰⁴ relative.
    pub(crate) fn pi() -> Bounded {
        Bounded::normalised(
            DoubleDouble {
                hi: std::f64::consts::PI,
                lo: 1.224_646_799_147_353_2e-16,
            },
            0,
            4.0 * 4.0 * U2,
        )
    }

    /// One, exactly.
    pub(crate) fn one() -> Bounded {
        Bounded::binary64(1.0)
    }

    #[inline(always)]
    pub(crate) fn neg(self) -> Bounded {
        Bounded {
            m: DoubleDouble {
                hi: -self.m.hi,
                lo: -self.m.lo,
            },
            ..self
        }
    }

    #[inline(always)]
    pub(crate) fn abs(self) -> Bounded {
        if self.m.hi < 0.0 {
            self.neg()
        } else {
            self
        }
    }

    #[inline(always)]
    pub(crate) fn add<const F: bool>(self, other: Bounded) -> Bounded {
        // A zero (exact, or a cancellation's) adds only its bound, at the
        // other term's scale.
        if self.m.hi == 0.0 || other.m.hi == 0.0 {
            let (zero, x) = if self.m.hi == 0.0 {
                (self, other)
            } else {
                (other, self)
            };
            if zero.err == 0.0 {
                return x;
            }
            return Bounded {
                err: UP * (x.err + scaled_bound(zero.err, zero.e - x.e)) + TINY,
                ..x
            };
        }
        let (big, small) = if self.e >= other.e {
            (self, other)
        } else {
            (other, self)
        };
        let d = big.e - small.e;
        if d > NEGLIGIBLE {
            let dropped = down_by(magnitude(small.m) + small.err, d);
            return Bounded {
                err: UP * (big.err + dropped) + TINY,
                ..big
            };
        }
        let f = pow2(-d);
        let shifted = DoubleDouble {
            hi: small.m.hi * f,
            lo: small.m.lo * f,
        };
        let s = big.m.plus(shifted);
        let err = UP * (big.err + small.err * f + 4.0 * U2 * magnitude(s)) + TINY;
        Bounded::normalised(s, big.e, err)
    }

    #[inline(always)]
    pub(crate) fn sub<const F: bool>(self, other: Bounded) -> Bounded {
        self.add::<F>(other.neg())
    }

    #[inline(always)]
    pub(crate) fn mul<const F: bool>(self, other: Bounded) -> Bounded {
        if (self.m.hi == 0.0 && self.err == 0.0) || (other.m.hi == 0.0 && other.err == 0.0) {
            return Bounded::default();
        }
        let (ma, mb) = (magnitude(self.m), magnitude(other.m));
        let p = self.m.times::<F>(other.m);
        let err = UP
            * UP
            * (ma * other.err + mb * self.err + self.err * other.err + 7.0 * U2 * (ma * mb))
            + TINY;
        Bounded::normalised(p, self.e + other.e, err)
    }

    /// `None` when the divisor is exactly zero; an undecided value when
    /// the bound does not keep it away from zero.
    #[inline(always)]
    pub(crate) fn div<const F: bool>(self, other: Bounded) -> Option<Bounded> {
        if other.m.hi == 0.0 && other.err == 0.0 {
            return None;
        }
        let low = (other.m.hi.abs() - other.m.lo.abs()) * DOWN;
        let den = (low - other.err) * DOWN;
        // Also for a NaN bound.
        if den.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Some(Bounded {
                m: DoubleDouble::default(),
                e: self.e - other.e,
                err: f64::INFINITY,
            });
        }
        let q = self.m.divided_by::<F>(other.m);
        let qa = UP * magnitude(self.m) / low;
        let err = UP * UP * ((self.err + qa * other.err) / den + 16.0 * U2 * qa) + TINY;
        Some(Bounded::normalised(q, self.e - other.e, err))
    }

    /// `None` when the value is certainly negative; an undecided value
    /// when the bound cannot tell its sign.
    #[inline(always)]
    pub(crate) fn sqrt<const F: bool>(self) -> Option<Bounded> {
        let (m, e, err) = if self.e.rem_euclid(2) == 1 {
            (
                DoubleDouble {
                    hi: 2.0 * self.m.hi,
                    lo: 2.0 * self.m.lo,
                },
                self.e - 1,
                2.0 * self.err,
            )
        } else {
            (self.m, self.e, self.err)
        };
        if m.hi < 0.0 {
            // Certainly negative when the bound does not reach zero.
            return if self.err <= self.m.hi.abs() * 0.5 {
                None
            } else {
                Some(Bounded {
                    m: DoubleDouble::default(),
                    e: e / 2,
                    err: f64::INFINITY,
                })
            };
        }
        if m.hi == 0.0 {
            if err == 0.0 {
                return Some(Bounded::default());
            }
            return Some(Bounded {
                m: DoubleDouble::default(),
                e: e / 2,
                err: UP * err.sqrt() + TINY,
            });
        }
        let r = m.square_root::<F>();
        let root_low = (m.hi * DOWN).sqrt() * DOWN;
        let err = UP * (err / root_low + 4.0 * U2 * magnitude(r)) + TINY;
        Some(Bounded::normalised(r, e / 2, err))
    }

    /// `self^n` for a small integer `n` (`None` for a negative power of
    /// an exact zero). Always inlined, as every operation here, so that the
    /// FMA build of a loop gets the hardware FMA, not libm's software one.
    #[inline(always)]
    pub(crate) fn powi<const F: bool>(self, n: i32) -> Option<Bounded> {
        // Binary powering: |n| ≤ 64 takes at most 12 products.
        let mut k = n.unsigned_abs();
        let mut base = self;
        let mut power: Option<Bounded> = None;
        while k > 0 {
            if k & 1 == 1 {
                power = Some(power.map_or(base, |p| p.mul::<F>(base)));
            }
            k >>= 1;
            if k > 0 {
                base = base.mul::<F>(base);
            }
        }
        let power = power.unwrap_or_else(Bounded::one);
        if n < 0 {
            Bounded::one().div::<F>(power)
        } else {
            Some(power)
        }
    }

    /// A value the bound says nothing about (a divisor or radicand whose
    /// sign it cannot tell): every decision on it is undecided.
    fn unknown(e: i64) -> Bounded {
        Bounded {
            m: DoubleDouble::default(),
            e,
            err: f64::INFINITY,
        }
    }

    /// The non-negative `n`-th root, `n ≥ 2` (`None` when the value is
    /// certainly negative; undecided when the bound cannot tell its sign
    /// or is too wide for the a-posteriori bound).
    #[inline(always)]
    pub(crate) fn root<const F: bool>(self, n: u32) -> Option<Bounded> {
        let n64 = i64::from(n);
        let (q, r) = (self.e.div_euclid(n64), self.e.rem_euclid(n64));
        // The parser's roots (at most the 64th); the bound below uses it.
        if !(2..=64).contains(&n) {
            return Some(Bounded::unknown(q));
        }
        if self.m.hi < 0.0 {
            return if self.err <= self.m.hi.abs() * 0.5 {
                None
            } else {
                Some(Bounded::unknown(q))
            };
        }
        // Scaling by 2^r, r < n ≤ 64, is exact (or makes an ∞ bound).
        let scale = pow2(r);
        if self.m.hi == 0.0 {
            if self.err == 0.0 {
                return Some(Bounded::default());
            }
            // |X| ≤ err·2^r·2^(qn): the root is at most (err·2^r)^(1/n)·2^q.
            // libm's power errs by far less than the factor 1 + 2⁻²⁰ here,
            // where |log₂(err·2^r)| < 1200.
            let a = self.err * scale;
            let widened = 1.0 + f64::from_bits((1023 - 20) << 52);
            return Some(Bounded {
                m: DoubleDouble::default(),
                e: q,
                err: a.powf(1.0 / f64::from(n)) * widened + TINY,
            });
        }
        let a = DoubleDouble {
            hi: self.m.hi * scale,
            lo: self.m.lo * scale,
        };
        let err_a = self.err * scale;
        let y = dd_root::<F>(a, n);
        // The residual yⁿ − X, bounded by the rules of + and × (y exact).
        let Some(power) = Bounded::normalised(y, 0, 0.0).powi::<F>(n as i32) else {
            return Some(Bounded::unknown(q));
        };
        let residual = power.sub::<F>(Bounded::normalised(a, 0, err_a));
        let delta = UP * scaled_bound(UP * magnitude(residual.m) + residual.err, residual.e) + TINY;
        // With a ≥ 1 − 2⁻⁵³ and δ, err_a ≤ 2⁻³⁰: yⁿ ≥ X − δ ≥ 1 − 2⁻²⁸, so
        // y ≥ 1 − 2⁻²⁸ and yⁿ ≥ 1 − 2⁻²²; X^(1/n) ≥ y·(1 − δ/yⁿ)^(1/n) ≥
        // y·(1 − 2⁻²⁹); so ξ ≥ y·(1 − 2⁻²⁹) and, for n ≤ 64,
        // ξⁿ⁻¹ ≥ yⁿ⁻¹·(1 − 2⁻²²). (`small` is false for NaN.)
        let limit = f64::from_bits((1023 - 30) << 52);
        let small = |x: f64| matches!(x.partial_cmp(&limit), Some(Less | Equal));
        if !(small(delta) && small(err_a)) {
            return Some(Bounded::unknown(q));
        }
        // yⁿ⁻¹ ≥ (|power| − its bound)/y, rounded down.
        let power_low =
            ((power.m.hi.abs() - power.m.lo.abs()) * DOWN - power.err) * DOWN * pow2(power.e);
        let y_high = (y.hi.abs() + y.lo.abs()) * UP;
        let slope_low = f64::from(n) * (power_low / y_high) * DOWN * DOWN * (1.0 - 2.0 * TO_XI);
        if slope_low.partial_cmp(&0.0) != Some(Greater) {
            return Some(Bounded::unknown(q));
        }
        let err = UP * (delta / slope_low) + TINY;
        Some(Bounded::normalised(y, q, err))
    }

    /// `f` of the value, through an MPFR enclosure of `V ± err` at 128
    /// bits (`None` where `f` is certainly undefined there).
    pub(crate) fn through_mpfr(
        self,
        f: impl Fn(&Enclosure) -> Option<Enclosure>,
    ) -> Option<Bounded> {
        // A bound that says nothing, or an exponent beyond MPFR's shifts:
        // nothing to say of f either.
        let exponent = match i32::try_from(self.e) {
            Ok(e) if self.err.is_finite() => e,
            _ => return Some(Bounded::unknown(0)),
        };
        let bits = FUNCTION_BITS;
        // hi and err are exact; adding lo (which may lie far below hi) and
        // then ∓ err rounds, each time outward; the shifts by 2^e are exact.
        let hi = Float::with_val(bits, self.m.hi);
        let bound = |round: Round, sign: f64| {
            let v = Float::with_val_round(bits, &hi + self.m.lo, round).0;
            let mut b = Float::with_val_round(bits, &v + sign * self.err, round).0;
            b <<= exponent;
            b
        };
        let x = Enclosure {
            lo: bound(Round::Down, -1.0),
            hi: bound(Round::Up, 1.0),
        };
        Some(Bounded::from_enclosure(&f(&x)?))
    }

    /// The midpoint of an enclosure, as a bounded double-double whose bound
    /// covers the half-width and the rounding of the midpoint.
    fn from_enclosure(x: &Enclosure) -> Bounded {
        if x.lo.is_zero() && x.hi.is_zero() {
            return Bounded::default();
        }
        if !x.lo.is_finite() || !x.hi.is_finite() {
            return Bounded::unknown(0);
        }
        let bits = x.lo.prec() + 2;
        let mid = Float::with_val(bits, &x.lo + &x.hi) / 2u32;
        let Some(e) = mid.get_exp() else {
            // A zero midpoint: |X| ≤ the half-width, at its own scale.
            let half = Float::with_val_round(bits, &x.hi - &x.lo, Round::Up).0 / 2u32;
            let Some(k) = half.get_exp() else {
                return Bounded::default();
            };
            let err = Float::with_val_round(53, &half >> k, Round::Up).0.to_f64();
            return Bounded {
                m: DoubleDouble::default(),
                e: i64::from(k),
                err: UP * err + TINY,
            };
        };
        // mid = f·2^e, |f| ∈ [½, 1): scaled into [1, 2).
        let k = e - 1;
        let scaled = Float::with_val(bits, &mid >> k);
        let hi = scaled.to_f64();
        let lo = Float::with_val(bits, &scaled - hi).to_f64();
        let rest = Float::with_val(bits, &scaled - hi) - lo;
        let half = {
            let up = Float::with_val_round(bits, &x.hi - &mid, Round::Up).0;
            let down = Float::with_val_round(bits, &mid - &x.lo, Round::Up).0;
            if up > down {
                up
            } else {
                down
            }
        };
        let half = Float::with_val(bits, half >> k);
        let rest = rest.abs();
        let spread = Float::with_val_round(53, &half + &rest, Round::Up).0;
        let err = UP * spread.to_f64() + TINY;
        Bounded::normalised(DoubleDouble { hi, lo }, i64::from(k), err)
    }

    /// sin, cos, exp or the logarithm, by [`Bounded::through_mpfr`].
    pub(crate) fn sin(self) -> Bounded {
        self.through_mpfr(|x| Some(Enclosure::sin(x)))
            .unwrap_or(Bounded::unknown(0))
    }

    /// See [`Bounded::sin`].
    pub(crate) fn cos(self) -> Bounded {
        self.through_mpfr(|x| Some(Enclosure::cos(x)))
            .unwrap_or(Bounded::unknown(0))
    }

    /// See [`Bounded::sin`].
    pub(crate) fn exp(self) -> Bounded {
        self.through_mpfr(|x| Some(Enclosure::exp(x)))
            .unwrap_or(Bounded::unknown(0))
    }

    /// See [`Bounded::sin`]; `None` where the argument is certainly not
    /// positive.
    pub(crate) fn ln(self) -> Option<Bounded> {
        self.through_mpfr(Enclosure::ln)
    }

    /// Whether the exact value is certainly not zero.
    pub(crate) fn is_nonzero(self) -> bool {
        self.m.hi != 0.0 && self.err < 0.5
    }

    /// What the bound decides about the value's binary64 rounding.
    pub(crate) fn decide(self) -> Decision {
        let DoubleDouble { hi, lo } = self.m;
        if hi == 0.0 {
            return Decision::Undecided;
        }
        // Only normal results: subnormals and the overflow threshold are
        // rounded on another grid, which the Ziv loop handles.
        if !(-1022..=1022).contains(&self.e) {
            return Decision::Undecided;
        }
        // Also for a NaN bound.
        if !matches!(
            self.err.partial_cmp(&1e-3),
            Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
        ) {
            return Decision::Undecided;
        }
        // RN(lo ∓ δ) lies beyond lo ∓ err: δ − err ≥ u·|lo ∓ δ|.
        let delta = UP * (2.0 * self.err + f64::EPSILON * lo.abs());
        let (low, high) = (hi + (lo - delta), hi + (lo + delta));
        let scale = pow2(self.e);
        if low == high && !(self.e == -1022 && low.abs() < 1.0) {
            return Decision::Correct(low * scale);
        }
        if self.err <= ONE_ULP_SLACK && hi.abs() > 1.0 {
            // |hi − X| ≤ |lo| + err ≤ 2⁻⁵³ + 2⁻⁶⁰ (units of 2^e), while
            // |X| > 1 so one ulp of X is 2⁻⁵²: within ½ + 2⁻⁸ ulp.
            return Decision::WithinOneUlp(hi * scale);
        }
        Decision::Undecided
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rug::Float;

    /// The exact value of a bounded number and its bound, as MPFR.
    fn exact(b: Bounded) -> (Float, Float) {
        let mut v = Float::with_val(300, b.m.hi) + b.m.lo;
        v <<= b.e as i32;
        let mut err = Float::with_val(300, b.err);
        err <<= b.e as i32;
        (v, err)
    }

    fn within(b: Bounded, x: &Float) {
        let (v, err) = exact(b);
        let gap = Float::with_val(300, &v - x).abs();
        assert!(gap <= err, "|{v} − {x}| = {gap} > {err}");
    }

    #[test]
    fn every_operation_keeps_the_exact_value_within_its_bound() {
        let xs = [0.1, 3.0, 1e-300, 7e250, 2.5, 1.0 / 3.0, 1e10, 1e-10];
        for &a in &xs {
            for &b in &xs {
                let (fa, fb) = (Float::with_val(300, a), Float::with_val(300, b));
                let (ba, bb) = (Bounded::binary64(a), Bounded::binary64(b));
                within(ba.add::<false>(bb), &Float::with_val(300, &fa + &fb));
                within(ba.sub::<false>(bb), &Float::with_val(300, &fa - &fb));
                within(ba.mul::<false>(bb), &Float::with_val(300, &fa * &fb));
                within(
                    ba.div::<false>(bb).expect("nonzero"),
                    &Float::with_val(300, &fa / &fb),
                );
                within(
                    ba.sqrt::<false>().expect("positive"),
                    &Float::with_val(300, fa.sqrt_ref()),
                );
                // Through a second level, with bounds on both operands.
                let third = ba
                    .div::<false>(bb)
                    .expect("nonzero")
                    .add::<false>(ba.mul::<false>(bb));
                let want = Float::with_val(300, &fa / &fb) + Float::with_val(300, &fa * &fb);
                within(third, &want);
            }
        }
    }

    #[test]
    fn roots_keep_the_exact_value_within_their_bound_and_decide_it() {
        let xs = [
            0.1,
            3.0,
            1e-300,
            7e250,
            2.5,
            1.0 / 3.0,
            1e10,
            5e-324,
            1.0,
            8.0,
        ];
        for &a in &xs {
            for n in [2, 3, 5, 7, 64] {
                let root = Bounded::binary64(a).root::<false>(n).expect("positive");
                let exact = Float::with_val(300, Float::with_val(300, a).root_ref(n));
                within(root, &exact);
                // The a-posteriori bound is tight enough to decide: the
                // rounding of the double-double root, to within 1 ulp.
                assert_ne!(root.decide(), Decision::Undecided, "{a}^(1/{n})");
                let fused = Bounded::binary64(a).root::<true>(n).expect("positive");
                within(fused, &exact);
            }
        }
        // An operand that carries a bound of its own.
        let third = Bounded::one()
            .div::<false>(Bounded::binary64(3.0))
            .expect("nonzero");
        let exact = Float::with_val(300, Float::with_val(300, 1) / 3u32);
        within(
            third.root::<false>(3).expect("positive"),
            &Float::with_val(300, exact.cbrt_ref()),
        );
        assert!(Bounded::binary64(-2.0).root::<false>(3).is_none());
        assert_eq!(
            Bounded::default().root::<false>(3).map(|b| b.decide()),
            Some(Decision::Undecided),
            "an exact zero is left to the Ziv loop, as for √"
        );
    }

    #[test]
    fn functions_through_mpfr_keep_the_exact_value_within_their_bound() {
        let third = Bounded::one()
            .div::<false>(Bounded::binary64(3.0))
            .expect("nonzero");
        let exact_third = Float::with_val(300, Float::with_val(300, 1) / 3u32);
        let mut cases: Vec<(Bounded, Float)> = [0.1, 3.0, 1e-300, 2.5, 700.0, -40.0, 1e300]
            .iter()
            .map(|&x| (Bounded::binary64(x), Float::with_val(300, x)))
            .collect();
        cases.push((third, exact_third));
        for (b, x) in &cases {
            within(b.sin(), &Float::with_val(300, x.sin_ref()));
            within(b.cos(), &Float::with_val(300, x.cos_ref()));
            within(b.exp(), &Float::with_val(300, x.exp_ref()));
            if x.is_sign_positive() {
                within(b.ln().expect("positive"), &Float::with_val(300, x.ln_ref()));
            } else {
                assert!(b.ln().is_none());
            }
        }
        assert_eq!(Bounded::binary64(2.0).ln().map(|b| b.decide()), {
            let ln2 = Float::with_val(300, 2).ln().to_f64();
            Some(Decision::Correct(ln2))
        });
    }

    #[test]
    fn a_cancellation_widens_the_bound_until_nothing_is_decided() {
        let third = Bounded::one()
            .div::<false>(Bounded::binary64(3.0))
            .expect("nonzero");
        let zero = third.sub::<false>(third);
        assert_eq!(zero.decide(), Decision::Undecided);
        let tiny = third
            .mul::<false>(Bounded::binary64(3.0))
            .sub::<false>(Bounded::one());
        assert_eq!(tiny.decide(), Decision::Undecided);
    }

    #[test]
    fn an_exactly_representable_result_is_decided() {
        let x = Bounded::binary64(1.5).mul::<false>(Bounded::binary64(2.0));
        assert_eq!(x.decide(), Decision::Correct(3.0));
        let r = Bounded::rational(&Rational::from((1, 10)));
        assert_eq!(r.decide(), Decision::Correct(0.1));
    }
}
