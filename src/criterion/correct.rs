//! The correctly rounded binary64 value of the exact bound for binary64
//! inputs (round to nearest, ties to even), by Ziv's strategy.
//!
//! 1. Fast path: the generic algorithm in double-double (with fused
//!    multiply-add for the exact products when the CPU has it). Its relative error
//!    is below 40u² ≈ 2⁻¹⁰⁰·⁷, u = 2⁻⁵³: with the per-operation bounds of
//!    [`super::dd::DD_OP_BOUNDS`], b/2 carries 4 products and a division
//!    (24u²), c 5 products and a division (26u²), (b/2)² 2·24 + 7 = 55u²,
//!    the sum 59u², its square root 59/2 + 4 ≤ 34u² and the final sum
//!    38u²; products of errors are far smaller, and [`FAST_PATH_ERROR`] allows 2⁻⁹⁶. If the whole
//!    interval `hi + lo ± ε·hi` rounds to one binary64, that is the answer,
//!    provided rescaling by 2ˢ keeps it normal (then rescaling commutes with
//!    rounding). This decides all but about one point in 2⁴³.
//! 2. Otherwise (subnormal or overflowing results, or a value within 2⁻⁹⁶
//!    of a rounding boundary): MPFR interval arithmetic with directed
//!    rounding at 128 bits, then 256, 512, …, until both ends round to the
//!    same binary64.
//! 3. Once the two ends round to adjacent binary64 numbers, the midpoint m
//!    between them decides: Δt is the positive root of Δt² − bΔt − c, so
//!    Δt > m exactly when σν·m² − ABCηH·m − ABρH³ < 0, which is evaluated
//!    in exact rational arithmetic. This also settles exact ties, on which
//!    escalating precision alone would never terminate.

use super::arith::split_f64;
use super::bound::{Bound, Workspace};
use super::dd::{DoubleDouble, Fused};
use super::mpfr::{Interval, Precision};
use super::native::Scaled;
use super::params::Params;
use rug::Rational;

/// The relative error the fast path assumes for its double-double result.
pub const FAST_PATH_ERROR: f64 = f64::from_bits((1023 - 96) << 52); // 2^-96

/// How often each stage of Ziv's strategy answered.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ZivStats {
    /// Decided by the double-double fast path.
    pub fast: u64,
    /// Decided by an MPFR interval.
    pub interval: u64,
    /// Decided by the exact midpoint test.
    pub exact: u64,
}

/// Reusable state for correctly rounded evaluation.
#[derive(Debug)]
pub struct CorrectWorkspace {
    dd: Workspace<DoubleDouble>,
    fused: Workspace<Fused>,
    /// The CPU has fused multiply-add: the fast path may use it.
    has_fma: bool,
    stable: Workspace<Scaled<f64>>,
    intervals: Vec<(Precision, Workspace<Interval>)>,
    stats: ZivStats,
}

impl Default for CorrectWorkspace {
    fn default() -> Self {
        CorrectWorkspace::new()
    }
}

impl CorrectWorkspace {
    /// An empty workspace; MPFR storage is created on first need.
    pub fn new() -> CorrectWorkspace {
        CorrectWorkspace {
            dd: Workspace::new(()),
            fused: Workspace::new(()),
            has_fma: cpu_has_fma(),
            stable: Workspace::new(()),
            intervals: Vec::new(),
            stats: ZivStats::default(),
        }
    }

    /// How the evaluations so far were decided.
    pub fn stats(&self) -> ZivStats {
        self.stats
    }

    /// Δt correctly rounded, with b, c and Z from the stable binary64 path
    /// (those are not correctly rounded).
    pub fn bound(&mut self, params: &Params) -> Bound<f64> {
        let Some(dt) = self.dt(params) else {
            return Bound::NoLimit;
        };
        match self.stable.bound(params) {
            Bound::Limited(mut limit) => {
                limit.dt = Scaled(dt);
                Bound::Limited(limit).map(|x| x.0)
            }
            Bound::NoLimit => Bound::NoLimit,
        }
    }

    /// Δt correctly rounded to binary64, or `None` when σν = 0.
    pub fn dt(&mut self, params: &Params) -> Option<f64> {
        let (scaled, s) = if self.has_fma {
            // SAFETY: `has_fma` is only true when the CPU reports FMA.
            unsafe { fused_fast_path(&mut self.fused, params)? }
        } else {
            let s = self.dd.evaluate_scaled(params)?;
            (*self.dd.scaled_dt(), s)
        };
        if let Some(dt) = Self::fast_path(scaled, s) {
            self.stats.fast += 1;
            return Some(dt);
        }
        Some(self.slow_path(params))
    }

    #[inline]
    fn fast_path(scaled: DoubleDouble, s: i64) -> Option<f64> {
        let DoubleDouble { hi, lo } = scaled;
        // Twice the bound covers the rounding of lo ± ε (at most 2⁻¹⁰⁶·hi).
        let eps = 2.0 * FAST_PATH_ERROR * hi;
        let down = hi + (lo - eps);
        let up = hi + (lo + eps);
        if down != hi || up != hi {
            return None;
        }
        let (_, e) = split_f64(hi);
        let exponent = e + s;
        if (-1022..=1023).contains(&exponent) {
            Some(super::arith::scale_f64(hi, s))
        } else {
            None
        }
    }

    #[cold]
    fn slow_path(&mut self, params: &Params) -> f64 {
        let mut bits = 128;
        loop {
            let precision = Precision::new(bits).expect("Ziv precisions stay in range");
            let ws = match self.intervals.iter().position(|(p, _)| *p == precision) {
                Some(i) => &mut self.intervals[i].1,
                None => {
                    self.intervals.push((precision, Workspace::new(precision)));
                    &mut self.intervals.last_mut().expect("just pushed").1
                }
            };
            let enclosure = ws.dt(params).expect("σν > 0 was checked by the fast path");
            match enclosure.nearest_f64_if_decided() {
                Ok(dt) => {
                    self.stats.interval += 1;
                    return dt;
                }
                Err((lo, hi)) if next_up(lo) == hi => {
                    self.stats.exact += 1;
                    return decide_by_midpoint(params, lo, hi);
                }
                Err(_) => bits *= 2,
            }
        }
    }
}

/// Whether fused multiply-add may be used, decided once per workspace.
fn cpu_has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The double-double evaluation compiled with FMA, so that every exact
/// product is one instruction instead of Dekker's seventeen.
///
/// # Safety
/// The CPU must support the `fma` target feature.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn fused_fast_path(
    ws: &mut Workspace<Fused>,
    params: &Params,
) -> Option<(DoubleDouble, i64)> {
    let s = ws.evaluate_scaled(params)?;
    Some((ws.scaled_dt().0, s))
}

/// Never called: `cpu_has_fma` is false off x86-64.
#[cfg(not(target_arch = "x86_64"))]
unsafe fn fused_fast_path(_: &mut Workspace<Fused>, _: &Params) -> Option<(DoubleDouble, i64)> {
    None
}

/// The next binary64 above a non-negative finite `x` (infinity above MAX).
fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// Chooses between adjacent binary64 candidates `lo < hi` by the sign of the
/// quadratic of (1.8) at their midpoint, exactly.
fn decide_by_midpoint(p: &Params, lo: f64, hi: f64) -> f64 {
    let exact = |x: f64| Rational::from_f64(x).expect("finite");
    let upper = if hi.is_infinite() {
        // Round to nearest overflows from MAX + ulp(MAX)/2 = 2¹⁰²⁴ − 2⁹⁷⁰ on.
        exact(f64::MAX) + exact(2f64.powi(971))
    } else {
        exact(hi)
    };
    let m: Rational = (exact(lo) + upper) / 2u32;
    let sigma_nu = exact(p.sigma()) * u32::from(p.nu());
    let ab = exact(p.a()) * exact(p.b());
    let h = exact(p.h());
    let linear = ab.clone() * exact(p.c()) * exact(p.eta()) * &h;
    let constant = ab * exact(p.rho()) * h.clone() * h.clone() * h;
    let g: Rational = sigma_nu * m.clone() * &m - linear * &m - constant;
    match g.cmp0() {
        std::cmp::Ordering::Less => hi,
        std::cmp::Ordering::Greater => lo,
        std::cmp::Ordering::Equal => {
            if lo.to_bits().is_multiple_of(2) {
                lo
            } else {
                hi
            }
        }
    }
}

/// Δt correctly rounded to binary64 (allocating a fresh workspace; use
/// [`CorrectWorkspace`] in loops).
pub fn correct_dt(params: &Params) -> Option<f64> {
    CorrectWorkspace::new().dt(params)
}
