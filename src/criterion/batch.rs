//! Batch kernels in binary64 over parameters in columns: the stable `f64`
//! and, as its yardstick, the naive formula `f64-naive`.
//!
//! Both loops are written without per-element branches so that the
//! compiler vectorises them, and both come in the same builds of
//! [`super::dispatch`] (so the two measure like with like). The stable
//! kernel splits every input into mantissa and exponent by masking bits,
//! tracks all powers of two as integers, evaluates Δt·2⁻ˢ in
//! double-double exactly as the fast path of `correct` does
//! ([`super::correct_fast`], where the evaluation and its error bound are
//! proved), and rounds that once to binary64.
//!
//! # The error bound
//!
//! Let T = Δt·2⁻ˢ be exact and V = hi + lo the double-double, with
//! |V − T| ≤ 24u²·T (u = 2⁻⁵³) and hi the binary64 nearest to V (V is
//! normalised). The result is hi·2ˢ, computed by [`scale`].
//! - Normal result: the scaling is exact, and
//!   |hi − T| ≤ ½ ulp(T) + 24u²·T ≤ (½ + 24u) ulp(T), since ulp(T) > u·T
//!   (when V and T straddle a power of two, hi is that power and the error
//!   is |V − T| alone). So within ½ ulp + 3·10⁻¹⁵ ulp of the exact Δt.
//! - Subnormal result (below 2⁻¹⁰²²): the scaling rounds once more, to a
//!   multiple of 2⁻¹⁰⁷⁴. There hi·2ˢ has a 53-bit spacing of at most
//!   2⁻¹⁰⁷⁵, so it is within ¼ of a subnormal ulp (plus 24u²·Δt) of Δt,
//!   and the second rounding adds at most ½: within ¾ ulp (zero
//!   included, the ulp there being 2⁻¹⁰⁷⁴).
//! - Overflow: hi·2ˢ is infinite only when V·2ˢ reaches the midpoint
//!   2¹⁰²⁴ − 2⁹⁷⁰ above the largest binary64, so only for an exact Δt
//!   above (2¹⁰²⁴ − 2⁹⁷⁰)(1 − 24u²) > MAX, where the correctly rounded
//!   value is infinite too except within 2⁻¹⁰¹ relative of that midpoint.
//!   An exact Δt up to the largest binary64 always gives a finite result.
//!
//! So `f64` is always within 1 ulp of the exact bound, and within ½ ulp
//! plus 3·10⁻¹⁵ ulp whenever the result is normal: it is the correctly
//! rounded value except where Δt lies within 2⁻¹⁰¹ relative of a midpoint
//! between two binary64 numbers, and in the subnormal range.
//!
//! Every build evaluates the same double-double algorithms, those with
//! fused multiply-adds: `mul_add` is the correctly rounded IEEE operation
//! on every target (an instruction in the AVX2 and AVX-512 builds and
//! wherever the CPU has FMA, a call to libm's exact `fma` in the x86-64
//! baseline build, which is therefore much slower), and Rust never
//! contracts or reassociates floating-point operations. So `f64` is the
//! same number on every machine and for every batch length.

use super::arith::scale;
use super::columns::{split_lane, OnePoint, ParamSlice, Split};
use super::correct_fast::scaled_dt;
use super::dispatch::{run_point, run_widest, BatchKernel, PointKernel};
use super::params::Params;

/// Δt for a split point: the double-double V = Δt·2⁻ˢ of [`scaled_dt`]
/// with its fused multiply-adds, rounded to binary64 (its high word) and
/// scaled by 2ˢ (exact for a normal result, one more rounding into the
/// subnormals); within 1 ulp, as the module documentation shows.
#[inline(always)]
fn stable(s: &Split) -> f64 {
    let (v, e) = scaled_dt::<true>(s);
    scale(v.hi, e)
}

/// The stable kernel over a batch.
#[inline(always)]
fn stable_batch(p: ParamSlice<'_>, out: &mut [f64]) {
    let n = p.len();
    let (p, out) = (p.truncated(n), &mut out[..n]);
    for (i, o) in out.iter_mut().enumerate() {
        let (split, limited) = split_lane(&p, i);
        let dt = stable(&split);
        *o = if limited { dt } else { f64::INFINITY };
    }
}

/// The note's formula as written, left to right, exactly as the generic
/// `Naive<f64>` evaluates it (η = 0 gives b = 0 even when A·B·C overflows).
#[inline(always)]
fn naive_batch(p: ParamSlice<'_>, out: &mut [f64]) {
    let n = p.len();
    let (p, out) = (p.truncated(n), &mut out[..n]);
    for (i, o) in out.iter_mut().enumerate() {
        let divisor = p.sigma[i] * p.nu[i];
        let b = p.a[i] * p.b[i] * p.c[i] * p.eta[i] * p.h[i] / divisor;
        let half_b = if p.eta[i] == 0.0 { 0.0 } else { b * 0.5 };
        let c = p.a[i] * p.b[i] * p.rho[i] * p.h[i] * p.h[i] * p.h[i] / divisor;
        let dt = (half_b * half_b + c).sqrt() + half_b;
        *o = if divisor == 0.0 { f64::INFINITY } else { dt };
    }
}

struct Stable;

impl BatchKernel for Stable {
    /// The same arithmetic in every build (it always fuses, see the module
    /// documentation); the builds differ in speed only.
    #[inline(always)]
    fn run<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]) {
        stable_batch(p, out);
    }
}

impl PointKernel for Stable {
    #[inline(always)]
    fn run<const FUSED: bool>(s: &Split) -> f64 {
        stable(s)
    }
}

struct NaiveFormula;

impl BatchKernel for NaiveFormula {
    /// The naive formula never fuses (Rust does not contract `a * b + c`),
    /// so both forms are the same loop.
    #[inline(always)]
    fn run<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]) {
        naive_batch(p, out);
    }
}

/// Δt in the stable binary64 arithmetic (`f64`) for every point of
/// `params`, into `out` (`inf` where there is no limit). Within 1 ulp of
/// the exact bound everywhere, and within ½ ulp + 3·10⁻¹⁵ ulp for a
/// normal result (proved in the module documentation); identical to the
/// per-point `f64` of [`super::Evaluator`].
///
/// # Panics
/// If `out` is shorter than `params`.
pub fn dt_batch_f64(params: ParamSlice<'_>, out: &mut [f64]) {
    run_widest::<Stable>(params, out);
}

/// Δt by the note's formula evaluated directly in binary64 (`f64-naive`,
/// bit for bit the generic `Naive<f64>`), for every point of `params`
/// (`inf` where there is no limit). The yardstick for [`dt_batch_f64`].
///
/// # Panics
/// If `out` is shorter than `params`.
pub fn dt_batch_naive_f64(params: ParamSlice<'_>, out: &mut [f64]) {
    run_widest::<NaiveFormula>(params, out);
}

/// `f64` for one point: the batch kernel's arithmetic without its loop,
/// which for a single point costs more than it saves.
pub(crate) fn dt_point_f64(params: &Params) -> f64 {
    let point = OnePoint::new(params);
    let (split, limited) = split_lane(&point.slice(), 0);
    if !limited {
        return f64::INFINITY;
    }
    run_point::<Stable>(&split)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::columns::split_params;
    use crate::criterion::{
        round_to_f64, ulp_error_f64, Mpfr, Naive, ParamColumns, Precision, RawParams, Sampler,
        Workspace,
    };

    /// One point from the scalar split, in the baseline build.
    fn stable_point(params: &Params) -> f64 {
        if params.has_no_limit() {
            f64::INFINITY
        } else {
            stable(&split_params(params))
        }
    }

    fn sample() -> Vec<Params> {
        Sampler::new(11).take(5000).collect()
    }

    #[test]
    fn naive_batch_is_the_generic_naive_bit_for_bit() {
        let points = sample();
        let columns = ParamColumns::new(&points);
        let mut out = vec![0.0; points.len()];
        dt_batch_naive_f64(columns.all(), &mut out);
        let mut ws = Workspace::<Naive<f64>>::new(());
        for (p, got) in points.iter().zip(&out) {
            let want = ws.dt(p).map_or(f64::INFINITY, |x| x.0);
            assert_eq!(got.to_bits(), want.to_bits(), "{p:?}");
        }
    }

    #[test]
    fn every_path_of_the_stable_kernel_agrees() {
        let points = sample();
        let columns = ParamColumns::new(&points);
        let mut batch = vec![0.0; points.len()];
        dt_batch_f64(columns.all(), &mut batch);
        let mut portable = vec![0.0; points.len()];
        stable_batch(columns.all(), &mut portable);
        for (i, p) in points.iter().enumerate() {
            let scalar = stable_point(p);
            assert_eq!(batch[i].to_bits(), scalar.to_bits(), "{p:?}");
            assert_eq!(portable[i].to_bits(), scalar.to_bits(), "{p:?}");
            assert_eq!(dt_point_f64(p).to_bits(), scalar.to_bits(), "{p:?}");
        }
        // Odd lengths and offsets exercise the remainder loops.
        for (start, len) in [(1, 7), (13, 1), (100, 333)] {
            let mut part = vec![0.0; len];
            dt_batch_f64(columns.range(start..start + len), &mut part);
            assert_eq!(part[..], batch[start..start + len]);
        }
    }

    /// Two points where the earlier kernel (b/2 and c rounded twice each)
    /// was more than 2 ulp off: the worst of a million points of seed 1
    /// (2.17 ulp) and the worst of seed 3 (2.15 ulp).
    fn formerly_off_by_more_than_two_ulp() -> Vec<Params> {
        let point = |a, b, c, h, sigma, nu, eta, rho| {
            Params::new(RawParams {
                a,
                b,
                c,
                h,
                sigma,
                nu,
                eta,
                rho,
            })
            .expect("valid")
        };
        vec![
            point(
                0.8808510867212638,
                0.7770909516381084,
                2.3429368610542607,
                2.1263414342751753e-7,
                0.0634,
                2.0,
                1.41,
                1261.0,
            ),
            point(
                0.5840044853632327,
                0.9177680388984892,
                8.325940507664336,
                7.421575697551415e-7,
                0.02239,
                1.0,
                0.0012,
                789.0,
            ),
        ]
    }

    /// Within 1 ulp of MPFR at 2048 bits everywhere and within ½ ulp (plus
    /// the 3·10⁻¹⁵ of the proof) for normal results; infinite exactly where
    /// the exact bound overflows.
    #[test]
    fn within_one_ulp_of_mpfr() {
        let mut points = formerly_off_by_more_than_two_ulp();
        for seed in [1, 3] {
            points.extend(Sampler::new(seed).take(20_000));
        }
        let columns = ParamColumns::new(&points);
        let mut out = vec![0.0; points.len()];
        dt_batch_f64(columns.all(), &mut out);
        let mut exact = Workspace::<Mpfr>::new(Precision::new(2048).expect("in range"));
        let (mut subnormal, mut zero, mut overflow) = (0, 0, 0);
        let mut worst: f64 = 0.0;
        for (p, &got) in points.iter().zip(&out) {
            let want = exact.dt(p).expect("σν > 0");
            if round_to_f64(&want).is_infinite() {
                assert_eq!(got, f64::INFINITY, "{p:?}");
                overflow += 1;
                continue;
            }
            let err = ulp_error_f64(got, &want);
            worst = worst.max(err);
            assert!(err <= 1.0, "{err} ulp at {p:?}");
            if got >= f64::MIN_POSITIVE {
                assert!(err <= 0.5 + 3e-15, "{err} ulp at {p:?}");
            } else {
                subnormal += usize::from(got > 0.0);
                zero += usize::from(got == 0.0);
            }
        }
        for (p, &got) in points.iter().zip(&out).take(2) {
            let want = round_to_f64(&exact.dt(p).expect("σν > 0"));
            assert_eq!(got.to_bits(), want.to_bits(), "{p:?}");
        }
        // The subnormal, zero and overflow cases were all exercised.
        assert!(
            subnormal > 10 && zero > 10 && overflow > 10,
            "{subnormal} subnormal, {zero} zero, {overflow} overflowing"
        );
        assert!(worst > 0.4, "{worst}");
    }

    /// Near the largest binary64 and the subnormal boundary, and the
    /// no-limit and inviscid cases.
    #[test]
    fn at_the_edges_of_the_range() {
        let mut exact = Workspace::<Mpfr>::new(Precision::new(2048).expect("in range"));
        let raw = |h: f64, sigma: f64, nu: f64, eta: f64, rho: f64| RawParams {
            a: 1.0,
            b: 1.0,
            c: 4.0,
            h,
            sigma,
            nu,
            eta,
            rho,
        };
        let mut cases = Vec::new();
        // Stepping σ one binary64 at a time: the viscous Δt ≈ 4ηH/σ and
        // the capillary Δt = √(ρH³/σ) swept across the largest binary64
        // (H = 1), across 2⁻¹⁰²² and near the bottom of the subnormals
        // (H = 2⁻⁷⁰⁰, so that c is of the order of b² or far below it).
        let tiny = f64::from_bits(1);
        let pow2 = |k: i32| 2f64.powi(k);
        for (h, eta, rho, sigma) in [
            (1.0, f64::MAX / 4.0, tiny, 1.0),
            (1.0, 0.0, f64::MAX, 1.0 / f64::MAX),
            (pow2(-700), pow2(-324), 1.0, 1.0),
            (pow2(-700), pow2(-374), 1.0, 1.0),
            (pow2(-700), 0.0, 1.0, pow2(-56)),
            (pow2(-700), 0.0, 1.0, pow2(44)),
            (pow2(-700), 0.0, 1.0, pow2(48)),
        ] {
            for k in -40i64..=40 {
                let sigma = f64::from_bits((sigma.to_bits() as i64 + k) as u64);
                cases.push(raw(h, sigma, 1.0, eta, rho));
            }
        }
        let mut near_midpoint = 0;
        for raw in cases {
            let p = Params::new(raw).expect("valid");
            let want = exact.dt(&p).expect("σν > 0");
            let got = dt_point_f64(&p);
            if round_to_f64(&want).is_infinite() {
                assert_eq!(got, f64::INFINITY, "{p:?}");
            } else if *want.as_float() > f64::MAX {
                // Above the largest binary64 but below the midpoint to
                // 2¹⁰²⁴: ∞ is allowed within 2⁻¹⁰¹ of that midpoint (at
                // σ = 2⁻¹⁰²⁴ here, Δt = 2¹⁰²⁴·√(1 − 2⁻⁵³)), MAX otherwise.
                assert!(got == f64::MAX || got == f64::INFINITY, "{got} at {p:?}");
                near_midpoint += usize::from(got == f64::INFINITY);
            } else {
                let err = ulp_error_f64(got, &want);
                assert!(got.is_finite() && err <= 1.0, "{err} ulp at {p:?}");
            }
        }
        assert!(near_midpoint <= 1, "{near_midpoint}");
        let p = |raw| Params::new(raw).expect("valid");
        assert_eq!(
            dt_point_f64(&p(raw(1e-3, 0.0, 2.0, 1e-3, 998.2))),
            f64::INFINITY
        );
        assert_eq!(
            dt_point_f64(&p(raw(1e-3, 0.07, 0.0, 1e-3, 998.2))),
            f64::INFINITY
        );
        let inviscid = p(raw(1e-3, 0.0728, 2.0, 0.0, 998.2));
        let want = round_to_f64(&exact.dt(&inviscid).expect("σν > 0"));
        assert_eq!(dt_point_f64(&inviscid), want);
    }
}
