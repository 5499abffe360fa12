//! Batch kernels in binary64 over parameters in columns: the stable `f64`
//! and, as its yardstick, the naive formula `f64-naive`.
//!
//! Both loops are written without per-element branches so that the
//! compiler vectorises them, and both come in the same builds of
//! [`super::dispatch`] (so the two measure like with like). The stable kernel splits
//! every input into mantissa and exponent by masking bits, forms the
//! products behind b and c as compensated products, tracks all powers of
//! two as integers and rescales once, as the generic algorithm of
//! [`super::bound`] does.
//!
//! The arithmetic is the same with and without FMA (a fused multiply-add
//! only ever computes an exact product error, which Dekker's product gives
//! as well), so `f64` is the same number on every machine and for every
//! batch length.

use super::arith::{pow2, scale};
use super::columns::{split_lane, OnePoint, ParamSlice, Split};
use super::dd::two_prod;
use super::dispatch::{run_point, run_widest, BatchKernel, PointKernel};
use super::params::Params;

/// The lowest power of two the smaller of b'/2 and c' is scaled by (see
/// [`stable`]).
const FLOOR: i64 = -256;

/// The product `start · f₀ · f₁ · …` of non-zero mantissas (or a zero η)
/// with its error carried along (Graillat's CompProd): `start` is exact as
/// a double-double, each step adds the exact error of its product, and the
/// sum `p + e` is the product with a relative error of u + O(n²u²), one
/// rounding as if the product were formed exactly.
#[inline(always)]
fn compensated_product<const FUSED: bool>(start: (f64, f64), factors: &[f64]) -> (f64, f64) {
    let (mut p, mut e) = start;
    for &f in factors {
        let (q, err) = two_prod::<FUSED>(p, f);
        e = e * f + err;
        p = q;
    }
    (p, e)
}

/// Δt for a split point: b/2 and c with two roundings each (the product
/// and the division by σ), the common scale 2ˢ applied as an exact power of
/// two, Δt·2⁻ˢ = b'/2 + √((b'/2)² + c') with all terms non-negative, and
/// one final rescaling.
///
/// The larger of b'/2 ∈ (2⁻¹, 2⁵) and c' ∈ (2⁻¹, 2⁷) is at least 1/2; the
/// smaller is scaled by 2^max(k, −256) rather than 2^k. Either way it and
/// its square stay positive and below half an ulp of every sum they enter,
/// which therefore rounds to the same binary64 as at the true size; but
/// neither is ever subnormal, which would cost a microcode assist of
/// about a hundred cycles on many x86 CPUs.
#[inline(always)]
fn stable<const FUSED: bool>(s: &Split) -> f64 {
    let ab = two_prod::<FUSED>(s.a, s.b);
    let (pb, eb) = compensated_product::<FUSED>(ab, &[s.c, s.eta, s.h]);
    let (pc, ec) = compensated_product::<FUSED>(ab, &[s.rho, s.h, s.h, s.h]);
    let half_b = (pb + eb) / s.sigma;
    let c = (pc + ec) / s.sigma;
    let common = s.e_half_b.max(s.e_c >> 1);
    let x = half_b * pow2((s.e_half_b - common).max(FLOOR));
    let y = c * pow2((s.e_c - 2 * common).max(FLOOR));
    scale(x + (x * x + y).sqrt(), common)
}

/// The stable kernel over a batch.
#[inline(always)]
fn stable_batch<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]) {
    let n = p.len();
    let (p, out) = (p.truncated(n), &mut out[..n]);
    for (i, o) in out.iter_mut().enumerate() {
        let (split, limited) = split_lane(&p, i);
        let dt = stable::<FUSED>(&split);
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
    #[inline(always)]
    fn run<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]) {
        stable_batch::<FUSED>(p, out);
    }
}

impl PointKernel for Stable {
    #[inline(always)]
    fn run<const FUSED: bool>(s: &Split) -> f64 {
        stable::<FUSED>(s)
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
/// `params`, into `out` (`inf` where there is no limit). Within 2 ulp of
/// the exact bound on the benchmark sample; identical to the per-point
/// `f64` of [`super::Evaluator`].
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
    use crate::criterion::{Naive, ParamColumns, Sampler, Workspace};

    /// One point from the scalar split, without FMA.
    fn stable_point(params: &Params) -> f64 {
        if params.has_no_limit() {
            f64::INFINITY
        } else {
            stable::<false>(&split_params(params))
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
        stable_batch::<false>(columns.all(), &mut portable);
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
}
