//! Which build of a vectorised kernel the CPU runs.
//!
//! The kernels are plain loops that the compiler vectorises; each is
//! compiled once for what the target guarantees and, on x86-64, again with
//! AVX2 and FMA and with AVX-512, and [`vectors`] picks the widest one the
//! CPU has. The kernels give the same results in every build.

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
