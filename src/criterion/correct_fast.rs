//! The fast path of `correct`: the bound in double-double over a batch in
//! columns, with a rigorous error bound, and the test that decides from it
//! the correctly rounded binary64 (subnormal results included) or reports
//! that it cannot.
//!
//! # The evaluation
//!
//! With the split of [`super::columns`], b/2 = (P_b/σ)·2^e_b and
//! c = (P_c/σ)·2^e_c, where P_b = A·B·C·η·H and P_c = A·B·ρ·H³ are products
//! of mantissas in [1, 2) and σ is σ's mantissa (ν's is 1). With the common
//! scale s = max(e_b, ⌊e_c/2⌋) of the generic algorithm,
//!
//!   Δt·2⁻ˢ = N/σ,  N = X + √(X² + Y),  X = P_b·2^(e_b−s),  Y = P_c·σ·2^(e_c−2s),
//!
//! so one division, by a binary64, instead of three. Either X ∈ [1, 32) or
//! Y ∈ [1, 256), so N ≥ 1.
//!
//! # The error bound
//!
//! Relative errors in units of u² = 2⁻¹⁰⁶, per operation those of
//! [`super::dd::DD_OP_BOUNDS`] (the worse of the fused and unfused
//! variants), products of errors (order u⁴) covered by the rounding up:
//! - A·B by an exact product: 0;
//! - P_b, three dd × f64 products: 6.01; P_c·σ, five: 10.01;
//! - X² (dd × dd): 2·6.01 + 7 = 19.03;
//! - X² + Y, both non-negative, so no worse than the worse term: 19.03 + 4 = 23.04;
//! - the square root halves that: 11.52 + 4 = 15.53;
//! - N = X + √…: 15.53 + 4 = 19.54;
//! - N/σ: q = RN(N_hi/σ), the remainder r = N_hi − q·σ exactly (it is
//!   representable for a correctly rounded quotient; an FMA computes it, or
//!   Dekker's product and two subtractions that are exact by Sterbenz's
//!   lemma), then q_lo = RN(RN(r + N_lo)/σ). With |r| ≤ u·q·σ and
//!   |N_lo| ≤ u·N_hi, the correction (r + N_lo)/σ is below 2u·q(1 + u) and
//!   carries two roundings, so its error is below 4.01u²·q: 19.54 + 4.01 ≤ 24.
//!
//! The smaller of X and Y is scaled by at least 2⁻²⁵⁶ (as in the `f64`
//! kernel), so nothing is ever subnormal; that changes N by less than 2⁻²⁴⁸
//! relative. So the double-double V = N/σ is within 24u² < 2⁻¹⁰¹ of Δt·2⁻ˢ,
//! and the test assumes [`FAST_PATH_ERROR`] = 2⁻⁹⁶, a margin of 2⁵.
//!
//! # The rounding test
//!
//! Let E = [`FAST_PATH_ERROR`] and V = hi + lo normalised, ε = 2E·hi.
//! - Normal result (2^-1022 ≤ hi·2ˢ ≤ MAX by hi's exponent): decided when
//!   hi + (lo − ε) and hi + (lo + ε) both round to hi. Rounding is monotone
//!   and RN(lo ± ε) errs by at most u(|lo| + ε), far less than the E·hi
//!   that ε has to spare, so every value within E of V rounds to hi, and
//!   scaling by 2ˢ commutes with rounding in the normal range (also at
//!   2^-1022 from below: the subnormal spacing is that of the lowest
//!   binade).
//! - Subnormal result (hi·2ˢ < 2^-1022): the binary64 numbers there are the
//!   multiples of 2^-1074, in units of V the multiples of G = 2^(−1074−s).
//!   With C = 2⁵²·G > hi, the binary64 numbers in [C, 2C] are C plus the
//!   multiples of G. TwoSum gives t = RN(C + hi) with r = C + hi − t, then
//!   r + lo = w + w_err, all exactly. t' = RN(t + w) is t or t ± G (as
//!   |w| ≤ G/2 + ulp(hi)/2 ≤ 3G/4; and t' ≥ C, since w > 0 when t = C),
//!   and q = t' − C is the candidate. d = RN((t − t') + w) is exact: it is
//!   w when t' = t, and otherwise |w| ≥ G/2 and Sterbenz's lemma applies. So V − q = d + w_err
//!   exactly, |d| ≤ G/2, and q is the answer when |d| + |w_err| + E·V <
//!   G/2. The test is slack = RN(G/2 − |d|) ≥ RN(RN(|w_err| + ε)(1 + 2⁻⁵⁰)):
//!   the factor covers the two roundings on the right; the slack is exact
//!   when |d| ≥ G/4 (Sterbenz again), and otherwise so large that the
//!   conclusion holds anyway (|w_err| ≤ u·G and ε < 2⁻⁴³·G). Then q·2ˢ is
//!   exact.
//! - Tiny result (hi·2ˢ < 2^-1076, so Δt < 2^-1075): zero.
//! - Anything else (a possible overflow, or a value within about E of a
//!   rounding boundary) is left undecided.

use super::arith::{pow2, scale};
#[cfg(test)]
use super::columns::split_params;
use super::columns::{split_lane, OnePoint, ParamSlice, Split};
use super::dd::{fast_two_sum, two_prod, two_sum, DoubleDouble};
use super::dispatch::{run_point, run_widest, BatchKernel, PointKernel};
use super::params::Params;

/// The relative error the fast path assumes for its double-double result
/// (the proven bound is below 2⁻¹⁰¹).
pub const FAST_PATH_ERROR: f64 = f64::from_bits((1023 - 96) << 52); // 2^-96

/// The lowest power of two the smaller of X and Y is scaled by.
const FLOOR: i64 = -256;

/// Δt·2⁻ˢ as a normalised double-double within 24u² < 2⁻¹⁰¹ of the exact
/// value (see the module documentation), and s. Also the arithmetic of the
/// `f64` kernel, which rounds it once.
#[inline(always)]
pub(crate) fn scaled_dt<const FUSED: bool>(p: &Split) -> (DoubleDouble, i64) {
    let (hi, lo) = two_prod::<FUSED>(p.a, p.b);
    let ab = DoubleDouble { hi, lo };
    let pb = ab
        .times_f64::<FUSED>(p.c)
        .times_f64::<FUSED>(p.eta)
        .times_f64::<FUSED>(p.h);
    let pc = ab
        .times_f64::<FUSED>(p.rho)
        .times_f64::<FUSED>(p.h)
        .times_f64::<FUSED>(p.h)
        .times_f64::<FUSED>(p.h)
        .times_f64::<FUSED>(p.sigma);
    let s = p.e_half_b.max(p.e_c >> 1);
    let x = times_pow2(pb, (p.e_half_b - s).max(FLOOR));
    let y = times_pow2(pc, (p.e_c - 2 * s).max(FLOOR));
    let n = x.plus(x.times::<FUSED>(x).plus(y).square_root::<FUSED>());
    (divided_by_f64::<FUSED>(n, p.sigma), s)
}

/// `x · 2^k`, exact for the normal double-doubles it is used on.
#[inline(always)]
fn times_pow2(x: DoubleDouble, k: i64) -> DoubleDouble {
    let f = pow2(k);
    DoubleDouble {
        hi: x.hi * f,
        lo: x.lo * f,
    }
}

/// `n / d` for a binary64 d > 0, with the relative error 4.01u² shown in
/// the module documentation, normalised.
#[inline(always)]
fn divided_by_f64<const FUSED: bool>(n: DoubleDouble, d: f64) -> DoubleDouble {
    let q = n.hi / d;
    // The exact remainder n.hi − q·d, computed either way.
    let r = if FUSED || cfg!(target_feature = "fma") {
        (-q).mul_add(d, n.hi)
    } else {
        let (ph, pl) = two_prod::<FUSED>(q, d);
        (n.hi - ph) - pl
    };
    let q_lo = (r + n.lo) / d;
    let (hi, lo) = fast_two_sum(q, q_lo);
    DoubleDouble { hi, lo }
}

/// The correctly rounded Δt = V·2ˢ, or NaN when the test of the module
/// documentation cannot decide it.
#[inline(always)]
fn round(v: DoubleDouble, s: i64) -> f64 {
    let DoubleDouble { hi, lo } = v;
    let eps = 2.0 * FAST_PATH_ERROR * hi;
    // hi ∈ [1/2, 512): its exponent from the bits.
    let e = (hi.to_bits() >> 52) as i64 - 1023;

    let normal = hi + (lo - eps) == hi && hi + (lo + eps) == hi;
    let normal_range = (-1022..=1023).contains(&(e + s));

    // The subnormal grid, clamped into range where the lane is not used.
    let c = pow2((-1022 - s).clamp(-1022, 1023));
    let half_grid = pow2((-1075 - s).clamp(-1022, 1023));
    let (t, r) = two_sum(c, hi);
    let (w, w_err) = two_sum(r, lo);
    let nearest = t + w;
    let d = (t - nearest) + w;
    let slack = half_grid - d.abs();
    // 1 + 2⁻⁵⁰.
    let subnormal = slack >= (w_err.abs() + eps) * (1.0 + 4.0 * f64::EPSILON);
    let subnormal_range = e + s <= -1023;
    // Below 2⁻¹⁰⁷⁶ everything rounds to zero.
    let zero_range = e + s <= -1077;

    let decided = if normal_range {
        normal
    } else {
        zero_range || (subnormal_range && subnormal)
    };
    let result = if normal_range {
        scale(hi, s)
    } else if zero_range {
        0.0
    } else {
        scale(nearest - c, s)
    };
    if decided {
        result
    } else {
        f64::NAN
    }
}

/// The fast path for one split point.
#[inline(always)]
fn decide<const FUSED: bool>(p: &Split) -> f64 {
    let (v, s) = scaled_dt::<FUSED>(p);
    round(v, s)
}

/// The fast path over a batch: the correctly rounded Δt where it decides,
/// NaN where it does not or where σν = 0.
#[inline(always)]
fn batch<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]) {
    let n = p.len();
    let (p, out) = (p.truncated(n), &mut out[..n]);
    for (i, o) in out.iter_mut().enumerate() {
        let (split, limited) = split_lane(&p, i);
        let dt = decide::<FUSED>(&split);
        *o = if limited { dt } else { f64::NAN };
    }
}

struct FastPath;

impl BatchKernel for FastPath {
    #[inline(always)]
    fn run<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]) {
        batch::<FUSED>(p, out);
    }
}

impl PointKernel for FastPath {
    #[inline(always)]
    fn run<const FUSED: bool>(s: &Split) -> f64 {
        decide::<FUSED>(s)
    }
}

/// The fast path over `params` into `out`: the correctly rounded Δt where
/// it decides, NaN elsewhere (undecided, or σν = 0).
///
/// # Panics
/// If `out` is shorter than `params`.
pub(crate) fn fast_batch(params: ParamSlice<'_>, out: &mut [f64]) {
    run_widest::<FastPath>(params, out);
}

/// The fast path for one point with σν > 0: the batch kernel's arithmetic
/// without its loop, which for a single point costs more than it saves.
pub(crate) fn fast_point(params: &Params) -> f64 {
    let point = OnePoint::new(params);
    let (split, _) = split_lane(&point.slice(), 0);
    run_point::<FastPath>(&split)
}

/// The fast path from the scalar split, without FMA: what the batch
/// kernels must agree with.
#[cfg(test)]
pub(crate) fn fast_point_portable(params: &Params) -> f64 {
    decide::<false>(&split_params(params))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::{round_to_f64, Mpfr, ParamColumns, Precision, Sampler, Workspace};
    use rug::Float;

    /// The double-double before rounding is within the proven 24u² of the
    /// exact Δt·2⁻ˢ.
    #[test]
    fn the_error_bound_holds() {
        let mut exact = Workspace::<Mpfr>::new(Precision::new(1024).expect("in range"));
        let mut worst: f64 = 0.0;
        for p in Sampler::new(5).take(20_000) {
            let (v, s) = scaled_dt::<false>(&split_params(&p));
            let (fused, _) = scaled_dt::<true>(&split_params(&p));
            let want = exact.dt(&p).expect("σν > 0");
            let want = Float::with_val(1100, want.as_float()) >> s as i32;
            for got in [v, fused] {
                let got = Float::with_val(1100, got.hi) + got.lo;
                let err = (Float::with_val(1100, &got - &want) / &want).to_f64().abs();
                worst = worst.max(err / 2f64.powi(-106));
            }
        }
        assert!(worst <= 24.0, "{worst} u²");
    }

    #[test]
    fn decided_values_are_correctly_rounded() {
        let points: Vec<Params> = Sampler::new(9).take(20_000).collect();
        let columns = ParamColumns::new(&points);
        let mut out = vec![0.0; points.len()];
        fast_batch(columns.all(), &mut out);
        let mut exact = Workspace::<Mpfr>::new(Precision::new(2048).expect("in range"));
        let (mut representable, mut undecided, mut subnormal, mut zero) = (0, 0, 0, 0);
        for (p, got) in points.iter().zip(&out) {
            let portable = fast_point_portable(p);
            assert_eq!(got.to_bits(), portable.to_bits(), "{p:?}");
            let want = round_to_f64(&exact.dt(p).expect("σν > 0"));
            // Overflows are left to the slow path.
            if want.is_finite() {
                representable += 1;
            }
            if got.is_nan() {
                undecided += usize::from(want.is_finite());
                continue;
            }
            assert_eq!(got.to_bits(), want.to_bits(), "{p:?}");
            subnormal += usize::from(*got < f64::MIN_POSITIVE && *got > 0.0);
            zero += usize::from(*got == 0.0);
        }
        assert!(undecided <= 2, "{undecided} of {representable}");
        // Both branches of the rounding test were exercised.
        assert!(
            subnormal > 10 && zero > 10,
            "{subnormal} subnormal, {zero} zero"
        );
    }
}
