//! Which build of a vectorised kernel the CPU runs.
//!
//! The kernels are plain loops that the compiler vectorises; each is
//! compiled once for what the target guarantees and, on x86-64, again with
//! AVX2 and FMA and with AVX-512, and [`vectors`] picks the widest one the
//! CPU has. The kernels give the same results in every build.

use super::columns::{ParamSlice, Split};

/// The builds of a kernel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) enum Vectors {
    /// x86-64 with AVX-512F (and AVX2, FMA): eight lanes.
    Avx512,
    /// x86-64 with AVX2 and FMA: four lanes.
    Avx2,
    /// Whatever the target guarantees (two lanes of SSE2 on x86-64).
    Baseline,
}

/// The widest build the CPU supports (the standard library caches the
/// detection, so this is cheap enough to ask once per batch).
pub(crate) fn vectors() -> Vectors {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx2") && has!("fma") {
            return if has!("avx512f") {
                Vectors::Avx512
            } else {
                Vectors::Avx2
            };
        }
    }
    Vectors::Baseline
}

/// A loop over a batch in columns, in the form without fused multiply-adds
/// (`FUSED = false`) and the form that may use them.
pub(crate) trait BatchKernel {
    /// Run over `p` into `out`.
    fn run<const FUSED: bool>(p: ParamSlice<'_>, out: &mut [f64]);
}

/// Run `K` in the widest build the CPU supports.
pub(crate) fn run_widest<K: BatchKernel>(p: ParamSlice<'_>, out: &mut [f64]) {
    match vectors() {
        // SAFETY: `vectors` has checked the CPU for the features.
        #[cfg(target_arch = "x86_64")]
        Vectors::Avx512 => unsafe { avx512::<K>(p, out) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Vectors::Avx2 => unsafe { avx2::<K>(p, out) },
        _ => K::run::<false>(p, out),
    }
}

/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn avx512<K: BatchKernel>(p: ParamSlice<'_>, out: &mut [f64]) {
    K::run::<true>(p, out);
}

/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2<K: BatchKernel>(p: ParamSlice<'_>, out: &mut [f64]) {
    K::run::<true>(p, out);
}

/// The arithmetic of one split point, in the form without fused
/// multiply-adds (`FUSED = false`) and the form that may use them.
pub(crate) trait PointKernel {
    /// The value at `s`.
    fn run<const FUSED: bool>(s: &Split) -> f64;
}

/// Run `K` at one point, with FMA when the CPU has it (vectors do not pay
/// for a single point).
pub(crate) fn run_point<K: PointKernel>(s: &Split) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has just been checked for FMA.
        return unsafe { fma::<K>(s) };
    }
    K::run::<false>(s)
}

/// # Safety
/// The CPU must support FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn fma<K: PointKernel>(s: &Split) -> f64 {
    K::run::<true>(s)
}
