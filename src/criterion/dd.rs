//! Double-double ("double-word") arithmetic: an unevaluated sum `hi + lo` of
//! two binary64 numbers, about 106 bits of significand.
//!
//! The algorithms and their relative error bounds are those of Joldes,
//! Muller and Popescu, "Tight and rigorous error bounds for basic building
//! blocks of double-word arithmetic", ACM TOMS 44 (2017), with u = 2⁻⁵³.
//! The bounds matter: the `correct` arithmetic relies on them to decide,
//! without MPFR, that a double-double result rounds to a known binary64.
//! Each operation's bound is stated next to it; [`DD_OP_BOUNDS`] collects
//! them for the error analysis in `correct`.

use super::arith::{scale_f64, Arith};
use super::typed::Mantissa;

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DoubleDouble {
    /// The leading binary64 part, the value rounded to nearest.
    pub hi: f64,
    /// The remainder.
    pub lo: f64,
}

/// Relative error bounds, in units of u² = 2⁻¹⁰⁶, of the operations as
/// implemented here (rounded up): (dd × f64, dd × dd, dd ÷ dd, dd + dd, √dd).
pub const DD_OP_BOUNDS: (f64, f64, f64, f64, f64) = (2.0, 7.0, 16.0, 4.0, 4.0);

#[inline(always)]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[inline(always)]
pub(crate) fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Exact product `a·b = p + e`. With `FUSED` (or a target with FMA) one
/// fused multiply-add gives the error term; otherwise Dekker's splitting,
/// which is far faster than libm's software `fma` and exact as long as no
/// intermediate overflows, which holds for the moderate mantissas the
/// generic algorithm feeds it. `FUSED` belongs in code compiled with the
/// `fma` target feature (see `correct`); elsewhere it is just as exact but
/// calls libm's software `fma`, which only the baseline build of the `f64`
/// kernel does, deliberately, so that every build gives the same result.
#[inline(always)]
pub(crate) fn two_prod<const FUSED: bool>(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    if FUSED || cfg!(target_feature = "fma") {
        (p, a.mul_add(b, -p))
    } else {
        const SPLITTER: f64 = 134_217_729.0; // 2^27 + 1
        let split = |x: f64| {
            let t = SPLITTER * x;
            let hi = t - (t - x);
            (hi, x - hi)
        };
        let (ah, al) = split(a);
        let (bh, bl) = split(b);
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }
}

impl DoubleDouble {
    /// The double-double nearest to the sum, from a binary64 number.
    pub fn from_f64(x: f64) -> DoubleDouble {
        DoubleDouble { hi: x, lo: 0.0 }
    }

    /// The value rounded to binary64 (`hi` itself, by normalisation).
    pub fn to_f64(self) -> f64 {
        self.hi
    }

    /// JMP Algorithm 7 (DWTimesFP1): relative error ≤ 1.5u² + 4u³; with
    /// FMA, Algorithm 9.
    #[inline(always)]
    pub(crate) fn times_f64<const FUSED: bool>(self, y: f64) -> DoubleDouble {
        if FUSED {
            // JMP Algorithm 9 (DWTimesFP3): relative error ≤ 2u².
            let (ch, cl1) = two_prod::<FUSED>(self.hi, y);
            let cl3 = self.lo.mul_add(y, cl1);
            let (hi, lo) = fast_two_sum(ch, cl3);
            return DoubleDouble { hi, lo };
        }
        let (ch, cl1) = two_prod::<FUSED>(self.hi, y);
        let cl2 = self.lo * y;
        let (th, tl1) = fast_two_sum(ch, cl2);
        let tl2 = tl1 + cl1;
        let (hi, lo) = fast_two_sum(th, tl2);
        DoubleDouble { hi, lo }
    }

    /// JMP Algorithm 10 (DWTimesDW1, no FMA): relative error ≤ 7u²; with
    /// FMA, Algorithm 12.
    #[inline(always)]
    pub(crate) fn times<const FUSED: bool>(self, y: DoubleDouble) -> DoubleDouble {
        if FUSED {
            // JMP Algorithm 12 (DWTimesDW3): relative error ≤ 5u².
            let (ch, cl1) = two_prod::<FUSED>(self.hi, y.hi);
            let tl0 = self.lo * y.lo;
            let tl1 = self.hi.mul_add(y.lo, tl0);
            let cl2 = self.lo.mul_add(y.hi, tl1);
            let cl3 = cl1 + cl2;
            let (hi, lo) = fast_two_sum(ch, cl3);
            return DoubleDouble { hi, lo };
        }
        let (ch, cl1) = two_prod::<FUSED>(self.hi, y.hi);
        let tl = self.hi * y.lo;
        let tl2 = self.lo * y.hi;
        let cl2 = tl + tl2;
        let cl3 = cl1 + cl2;
        let (hi, lo) = fast_two_sum(ch, cl3);
        DoubleDouble { hi, lo }
    }

    /// JMP Algorithm 17 (DWDivDW2): relative error ≤ 15u² + 56u³.
    #[inline(always)]
    pub(crate) fn divided_by<const FUSED: bool>(self, y: DoubleDouble) -> DoubleDouble {
        let th = self.hi / y.hi;
        let r = y.times_f64::<FUSED>(th);
        let pi_h = self.hi - r.hi;
        let delta_l = self.lo - r.lo;
        let delta = pi_h + delta_l;
        let tl = delta / y.hi;
        let (hi, lo) = fast_two_sum(th, tl);
        DoubleDouble { hi, lo }
    }

    /// JMP Algorithm 6 (AccurateDWPlusDW): relative error ≤ 3u² + 13u³.
    #[inline(always)]
    pub(crate) fn plus(self, y: DoubleDouble) -> DoubleDouble {
        let (sh, sl) = two_sum(self.hi, y.hi);
        let (th, tl) = two_sum(self.lo, y.lo);
        let c = sl + th;
        let (vh, vl) = fast_two_sum(sh, c);
        let w = tl + vl;
        let (hi, lo) = fast_two_sum(vh, w);
        DoubleDouble { hi, lo }
    }

    /// Square root by one Newton correction with an exact residual
    /// (Lefèvre, Louvet, Muller et al. 2022): relative error ≤ 25/8 u².
    #[inline(always)]
    pub(crate) fn square_root<const FUSED: bool>(self) -> DoubleDouble {
        if self.hi <= 0.0 {
            return DoubleDouble::default();
        }
        let sh = self.hi.sqrt();
        // sh² is within an ulp of hi, so hi − p is exact (Sterbenz) and the
        // residual hi − sh² is obtained exactly, as with an FMA.
        let (p, e) = two_prod::<FUSED>(sh, sh);
        let rho1 = (self.hi - p) - e;
        let rho2 = self.lo + rho1;
        let sl = rho2 / (2.0 * sh);
        let (hi, lo) = fast_two_sum(sh, sl);
        DoubleDouble { hi, lo }
    }
}

impl Arith for DoubleDouble {
    type Precision = ();
    const TRACKS_EXPONENTS: bool = true;

    #[inline(always)]
    fn zero(_: ()) -> Self {
        DoubleDouble::default()
    }
    #[inline(always)]
    fn set_f64(&mut self, x: f64) {
        *self = DoubleDouble::from_f64(x);
    }
    #[inline(always)]
    fn set_mantissa(&mut self, m: &Mantissa) {
        // Within 2⁻¹⁰⁶ relative of the exact mantissa.
        *self = m.dd();
    }
    #[inline(always)]
    fn set(&mut self, other: &Self) {
        *self = *other;
    }
    #[inline(always)]
    fn mul_f64(&mut self, x: f64) {
        *self = (*self).times_f64::<false>(x);
    }
    #[inline(always)]
    fn mul(&mut self, other: &Self) {
        *self = (*self).times::<false>(*other);
    }
    #[inline(always)]
    fn square(&mut self) {
        *self = (*self).times::<false>(*self);
    }
    #[inline(always)]
    fn div(&mut self, other: &Self) {
        *self = (*self).divided_by::<false>(*other);
    }
    #[inline(always)]
    fn div_f64(&mut self, x: f64) {
        *self = (*self).divided_by::<false>(DoubleDouble::from_f64(x));
    }
    #[inline(always)]
    fn add(&mut self, other: &Self) {
        *self = (*self).plus(*other);
    }
    #[inline(always)]
    fn sqrt(&mut self) {
        *self = (*self).square_root::<false>();
    }
    #[inline(always)]
    fn mul_pow2(&mut self, e: i64) {
        if e != 0 {
            // Exact while both parts stay normal; in the subnormal
            // range the low part is what is lost, as for any
            // double-double.
            let x = *self;
            *self = DoubleDouble {
                hi: scale_f64(x.hi, e),
                lo: scale_f64(x.lo, e),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rug::Float;

    fn exact(x: DoubleDouble) -> Float {
        Float::with_val(300, x.hi) + x.lo
    }

    fn relative(got: DoubleDouble, want: &Float) -> f64 {
        let d = Float::with_val(300, &exact(got) - want) / want;
        d.to_f64().abs() / 2f64.powi(-106)
    }

    /// Each operation stays within its stated bound on a spread of operands.
    #[test]
    fn operations_respect_their_error_bounds() {
        let (fp, dw, div, add, sqrt) = DD_OP_BOUNDS;
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            1.0 + (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let x = DoubleDouble::from_f64(next()).times_f64::<false>(next() * 8.0);
            let y = DoubleDouble::from_f64(next()).times_f64::<false>(next());
            let z = next();
            let ex = exact(x);
            let ey = exact(y);
            assert!(relative(x.times_f64::<false>(z), &Float::with_val(300, &ex * z)) <= fp);
            assert!(relative(x.times::<false>(y), &Float::with_val(300, &ex * &ey)) <= dw);
            assert!(relative(x.divided_by::<false>(y), &Float::with_val(300, &ex / &ey)) <= div);
            assert!(relative(x.plus(y), &Float::with_val(300, &ex + &ey)) <= add);
            assert!(
                relative(
                    x.square_root::<false>(),
                    &Float::with_val(300, ex.sqrt_ref())
                ) <= sqrt
            );
            // The fused variants (libm's exact fma stands in for the
            // instruction here).
            assert!(relative(x.times_f64::<true>(z), &Float::with_val(300, &ex * z)) <= fp);
            assert!(relative(x.times::<true>(y), &Float::with_val(300, &ex * &ey)) <= dw);
            assert!(relative(x.divided_by::<true>(y), &Float::with_val(300, &ex / &ey)) <= div);
            let root = Float::with_val(300, ex.sqrt_ref());
            assert!(relative(x.square_root::<true>(), &root) <= sqrt);
        }
    }
}
