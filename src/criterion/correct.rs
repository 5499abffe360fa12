//! The correctly rounded binary64 value of the exact bound for binary64
//! inputs (round to nearest, ties to even), by Ziv's strategy.
//!
//! 1. Fast path ([`super::correct_fast`]): the bound in double-double with
//!    a proven relative error below 2⁻¹⁰¹, and a rounding test that
//!    returns the binary64 (normal or subnormal) when everything within
//!    [`FAST_PATH_ERROR`](super::FAST_PATH_ERROR) of the double-double
//!    rounds to it. This decides all but about one point in 2⁴² (and
//!    possible overflows).
//! 2. Otherwise: MPFR interval arithmetic with directed rounding at 128
//!    bits, then 256, 512, …, until both ends round to the same binary64.
//! 3. Once the two ends round to adjacent binary64 numbers, the midpoint m
//!    between them decides: Δt is the positive root of Δt² − bΔt − c, so
//!    Δt > m exactly when σν·m² − ABCηH·m − ABρH³ < 0, which is evaluated
//!    in exact rational arithmetic. This also settles exact ties, on which
//!    escalating precision alone would never terminate.

use super::bound::{Bound, Workspace};
use super::columns::ParamSlice;
use super::correct_fast::{fast_batch, fast_point};
use super::mpfr::{Interval, Precision};
use super::native::Scaled;
use super::params::Params;
use rug::Rational;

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
        if params.has_no_limit() {
            return None;
        }
        let dt = fast_point(params);
        if dt.is_nan() {
            return Some(self.slow_path(params));
        }
        self.stats.fast += 1;
        Some(dt)
    }

    /// Δt correctly rounded for every point of `params`, into `out` (`inf`
    /// where there is no limit): the fast path as a vectorised batch
    /// kernel, then Ziv's slow path for the few points it left undecided.
    /// The same numbers as [`CorrectWorkspace::dt`] point by point.
    ///
    /// # Panics
    /// If `out` is shorter than `params`.
    pub fn dt_batch(&mut self, params: ParamSlice<'_>, out: &mut [f64]) {
        let out = &mut out[..params.len()];
        fast_batch(params, out);
        let mut undecided = 0;
        for (i, o) in out.iter_mut().enumerate() {
            if o.is_nan() {
                let p = params.get(i);
                *o = if p.has_no_limit() {
                    f64::INFINITY
                } else {
                    self.slow_path(&p)
                };
                undecided += 1;
            }
        }
        self.stats.fast += (out.len() - undecided) as u64;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::{round_to_f64, Mpfr, ParamColumns, RawParams, Sampler};

    /// A capillary point (η = 0) with Δt = √(A·H³/σ).
    fn capillary(a: f64, h: f64, sigma: f64) -> Params {
        Params::new(RawParams {
            a,
            b: 1.0,
            c: 4.0,
            h,
            sigma,
            nu: 1.0,
            eta: 0.0,
            rho: 1.0,
        })
        .expect("valid")
    }

    fn exact(p: &Params) -> f64 {
        let mut ws = Workspace::<Mpfr>::new(Precision::new(4096).expect("in range"));
        round_to_f64(&ws.dt(p).expect("σν > 0"))
    }

    /// With H = 2⁻⁷⁰⁰ and σ = 2⁵⁰, Δt = √A·2⁻¹⁰⁷⁵: A = 1, 9, 25 put it on
    /// the subnormal ties 0.5, 1.5 and 2.5 × 2⁻¹⁰⁷⁴ (to even: 0, 2, 2), and
    /// the neighbours of 9 just either side of one. σ = 2⁻⁵⁶ puts it at the
    /// smallest normal number and just below it; a quarter of the
    /// subnormal spacing below it, the double-double is 2^-1022 minus a
    /// tie of the binade below, which the fast path conservatively leaves
    /// to MPFR.
    #[test]
    fn subnormal_results_at_and_next_to_rounding_boundaries() {
        let h = 2f64.powi(-700);
        let below = |x: f64| f64::from_bits(x.to_bits() - 1);
        let above = |x: f64| f64::from_bits(x.to_bits() + 1);
        let cases = [
            (capillary(1.0, h, 2f64.powi(50)), 0.0, false),
            (capillary(9.0, h, 2f64.powi(50)), f64::from_bits(2), false),
            (capillary(25.0, h, 2f64.powi(50)), f64::from_bits(2), false),
            (
                capillary(below(9.0), h, 2f64.powi(50)),
                f64::from_bits(1),
                true,
            ),
            (
                capillary(above(9.0), h, 2f64.powi(50)),
                f64::from_bits(2),
                true,
            ),
            (capillary(1.0, h, 2f64.powi(-56)), f64::MIN_POSITIVE, true),
            (
                capillary(below(1.0), h, 2f64.powi(-56)),
                f64::MIN_POSITIVE,
                false,
            ),
            // 2^-1022 − 0.75·2^-1074: the largest subnormal.
            (
                capillary(below(below(below(1.0))), h, 2f64.powi(-56)),
                below(f64::MIN_POSITIVE),
                true,
            ),
        ];
        for (p, want, fast) in cases {
            assert_eq!(exact(&p).to_bits(), want.to_bits(), "{p:?}");
            let mut ws = CorrectWorkspace::new();
            assert_eq!(ws.dt(&p).map(f64::to_bits), Some(want.to_bits()), "{p:?}");
            assert_eq!(ws.stats().fast == 1, fast, "{p:?}: {:?}", ws.stats());
            let mut out = [0.0];
            ws.dt_batch(ParamColumns::new(&[p]).all(), &mut out);
            assert_eq!(out[0].to_bits(), want.to_bits(), "{p:?}");
        }
    }

    /// The batch kernel gives the per-point numbers, and both are the
    /// correctly rounded bound, on the extremes of the sample.
    #[test]
    fn batch_and_point_agree_with_mpfr() {
        let points: Vec<Params> = Sampler::new(21).take(6000).collect();
        let columns = ParamColumns::new(&points);
        let mut batch = CorrectWorkspace::new();
        let mut out = vec![0.0; points.len()];
        batch.dt_batch(columns.all(), &mut out);
        let mut point = CorrectWorkspace::new();
        for (p, got) in points.iter().zip(&out) {
            let want = exact(p);
            assert_eq!(got.to_bits(), want.to_bits(), "{p:?}");
            assert_eq!(point.dt(p).map(f64::to_bits), Some(want.to_bits()), "{p:?}");
        }
        assert_eq!(batch.stats(), point.stats());
        // Only overflows leave the fast path.
        let overflows = out.iter().filter(|x| x.is_infinite()).count() as u64;
        assert_eq!(batch.stats().fast, points.len() as u64 - overflows);
    }
}
