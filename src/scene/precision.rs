//! Which arithmetic a scene needs: the cheapest whose error bound on Δt
//! meets the scene's tolerance.
//!
//! The bounds are relative errors of the computed Δt against the exact
//! (1.9) at the values as written, each with its justification:
//!
//! - `f64`: 2 ulp, and 1 ulp ≤ 2⁻⁵²·|Δt| for a normal result, so
//!   2⁻⁵¹ ≈ 4.4e-16. The kernel is proved within 1 ulp (½ ulp + 3·10⁻¹⁵
//!   ulp for a normal result, see `criterion::batch`); the selection keeps
//!   the earlier, looser 2 ulp, which still holds.
//! - `correct`: the correctly rounded binary64, at most ½ ulp: 2⁻⁵³ ≈ 1.1e-16.
//! - Both read the binary64 of each value, which differs from the decimal
//!   by up to u = 2⁻⁵³ relative, unless every value is a binary64 number.
//!   With b ∝ ABCηH/σ and c ∝ ABρH³/σ, ln b moves by at most 6u(1 + u)
//!   and ln c by 7u(1 + u); Δt(λb, λ²c) = λΔt, so ∂lnΔt/∂ln b = w and
//!   ∂lnΔt/∂ln c = (1 − w)/2 with w ∈ [0, 1], and ln Δt moves by at most
//!   max(6w + 3.5(1 − w))·u(1 + u) = 6u(1 + u): Δt by less than 7u. So
//!   both bounds grow by 7·2⁻⁵³ ≈ 7.8e-16.
//! - `dd`: double-double, 2⁻⁹⁶ ≈ 1.3e-29, the bound the correctly rounded
//!   path itself relies on (from the per-operation bounds of
//!   [`crate::criterion::DD_OP_BOUNDS`]). It reads each decimal as the
//!   double-double nearest to its mantissa (within 2⁻¹⁰⁶), and forms the
//!   products of mantissas in dd × dd (7·2⁻¹⁰⁶ each instead of 2·2⁻¹⁰⁶):
//!   counting as in `criterion::correct_fast`, b/2 carries at most
//!   50·2⁻¹⁰⁶, c 58·2⁻¹⁰⁶ and Δt 64·2⁻¹⁰⁶ = 2⁻¹⁰⁰, within 2⁻⁹⁶.
//! - `mpfr:p`: each decimal is read rounded to nearest at p bits; counting
//!   those roundings (6 behind b/2, 7 behind c, H three times) with the
//!   4 + 1 and 5 + 1 of the products and divisions, b/2 is within 11·2⁻ᵖ
//!   and c within 13·2⁻ᵖ; then the square (23), the sum (24), the root
//!   (13) and the last sum leave Δt within 14·2⁻ᵖ (to first order; 2⁻ᵖ ≤
//!   2⁻⁵³ makes the rest negligible) < 2⁴⁻ᵖ. So p = ⌈log₂(16/tolerance)⌉.
//!
//! The binary64-based ones hold only while Δt lies well inside the
//! binary64 range (a subnormal result has fewer significant bits, and a
//! double-double's low word underflows first), so a scene with a Δt below
//! 2⁻⁹⁶⁰ or above 2¹⁰⁰⁰ goes to MPFR whatever its tolerance.
//!
//! The order of cost is fixed — f64 (about 10 ns in a batch, 50–60 ns
//! per point), correct (about 15 ns in a batch, 50–80 ns per point: the
//! same double-double plus the rounding test, and it almost never falls
//! back), dd (about 100 ns, the unfused generic path), MPFR (from about
//! 450 ns), as measured in a release build on a 2-core machine —
//! rather than taken from the run-time timings, so that the choice does
//! not depend on the machine's load; the timings are reported beside it.

use crate::criterion::{Arithmetic, Precision, MAX_PRECISION};
use serde::Serialize;

/// One arithmetic considered for a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// Its name, as `--arith` spells it.
    #[serde(serialize_with = "serialize_display")]
    pub arithmetic: Arithmetic,
    /// The bound on the relative error of Δt.
    pub error_bound: f64,
    /// Where the bound comes from.
    pub justification: String,
    /// Whether the bound meets the tolerance for this scene.
    pub sufficient: bool,
}

fn serialize_display<S: serde::Serializer>(a: &Arithmetic, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(a)
}

/// The MPFR precision whose bound 2⁴⁻ᵖ meets `tolerance` (at least 53 bits,
/// at most [`MAX_PRECISION`]).
pub fn mpfr_bits_for(tolerance: f64) -> u32 {
    // 4 − log₂ tolerance rather than log₂(16/tolerance): the quotient
    // overflows for subnormal tolerances, the logarithm does not.
    let mut p = (4.0 - tolerance.log2())
        .ceil()
        .clamp(53.0, f64::from(MAX_PRECISION)) as u32;
    // log₂ in floating point may be one off either way; settle it exactly.
    while p > 53 && mpfr_bound(p - 1) <= tolerance {
        p -= 1;
    }
    while mpfr_bound(p) > tolerance && p < MAX_PRECISION {
        p += 1;
    }
    p.min(MAX_PRECISION)
}

/// 2⁴⁻ᵖ, the relative error bound of MPFR at p bits (0 once it underflows).
pub fn mpfr_bound(bits: u32) -> f64 {
    pow2(4 - bits as i32)
}

/// 2ᵉ exactly, subnormals included (`powi` flushes them to zero).
fn pow2(e: i32) -> f64 {
    if e >= -1022 {
        f64::from_bits(((e + 1023) as u64) << 52)
    } else if e >= -1074 {
        f64::from_bits(1 << (e + 1074))
    } else {
        0.0
    }
}

/// Whether Δt is far enough inside the binary64 range for the
/// binary64-based bounds to hold.
pub fn binary64_safe(dt: f64) -> bool {
    (2f64.powi(-960)..=2f64.powi(1000)).contains(&dt)
}

/// The error that reading the values as binary64 adds to the bound of a
/// binary64 arithmetic, when some value is not a binary64 number.
pub const BINARY64_INPUTS: f64 = 7.0 * f64::EPSILON / 2.0; // 7·2⁻⁵³

/// The candidates in order of cost, each marked sufficient or not.
/// `inputs_binary64`: whether every value of the scene is a binary64
/// number, so that the binary64 arithmetics read the values exactly.
pub fn candidates(tolerance: f64, binary64_ok: bool, inputs_binary64: bool) -> Vec<Candidate> {
    let bits = mpfr_bits_for(tolerance);
    let precision = Precision::new(u64::from(bits)).expect("within range");
    let (reading, read) = if inputs_binary64 {
        (0.0, "")
    } else {
        (
            BINARY64_INPUTS,
            ", + 7·2⁻⁵³ for reading the values as binary64",
        )
    };
    let list = [
        (
            Arithmetic::F64,
            2f64.powi(-51) + reading,
            format!("≤ 2 ulp ≤ 2⁻⁵¹ relative (stable binary64 kernel){read}"),
        ),
        (
            Arithmetic::Correct,
            2f64.powi(-53) + reading,
            format!("≤ ½ ulp ≤ 2⁻⁵³ relative (correctly rounded binary64){read}"),
        ),
        (
            Arithmetic::DoubleDouble,
            2f64.powi(-96),
            "≤ 2⁻⁹⁶ relative (double-double, per-operation bounds)".to_string(),
        ),
        (
            Arithmetic::Mpfr(precision),
            mpfr_bound(bits),
            format!("≤ 14·2⁻ᵖ < 2⁴⁻ᵖ relative (values read and 8 operations rounded at p bits); p = ⌈log₂(16/tolerance)⌉ = {bits} (at least 53)"),
        ),
    ];
    list.into_iter()
        .map(|(arithmetic, error_bound, justification)| {
            let in_range = binary64_ok || matches!(arithmetic, Arithmetic::Mpfr(_));
            Candidate {
                arithmetic,
                error_bound,
                justification,
                sufficient: in_range && error_bound <= tolerance,
            }
        })
        .collect()
}

/// The index in `candidates` of the cheapest sufficient one (MPFR, last, always is).
pub fn choose(candidates: &[Candidate]) -> usize {
    candidates
        .iter()
        .position(|c| c.sufficient)
        .unwrap_or(candidates.len() - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chosen(tolerance: f64) -> String {
        let c = candidates(tolerance, true, true);
        c[choose(&c)].arithmetic.to_string()
    }

    #[test]
    fn the_cheapest_sufficient_arithmetic() {
        assert_eq!(chosen(1e-6), "f64");
        assert_eq!(chosen(1e-12), "f64");
        assert_eq!(chosen(4.5e-16), "f64");
        assert_eq!(chosen(4e-16), "correct");
        assert_eq!(chosen(1.2e-16), "correct");
        assert_eq!(chosen(1e-16), "dd");
        assert_eq!(chosen(1e-20), "dd");
        assert_eq!(chosen(1e-30), "mpfr:104");
        assert_eq!(chosen(1e-100), "mpfr:337");
    }

    #[test]
    fn decimal_inputs_widen_the_binary64_bounds() {
        let c = candidates(1e-15, true, false);
        assert!((c[0].error_bound - 11.0 * 2f64.powi(-53)).abs() < 1e-30);
        assert!((c[1].error_bound - 8.0 * 2f64.powi(-53)).abs() < 1e-30);
        assert_eq!(c[choose(&c)].arithmetic, Arithmetic::Correct);
        let c = candidates(4.5e-16, true, false);
        assert_eq!(c[choose(&c)].arithmetic, Arithmetic::DoubleDouble);
    }

    #[test]
    fn mpfr_precision_meets_the_tolerance_with_no_bit_to_spare() {
        for t in [1e-30, 1e-50, 3e-77, 1e-200, 2f64.powi(-200)] {
            let p = mpfr_bits_for(t);
            assert!(mpfr_bound(p) <= t && mpfr_bound(p - 1) > t, "{t}: {p}");
        }
        assert_eq!(mpfr_bits_for(2f64.powi(-200)), 204);
        // Subnormal tolerances: 2⁻¹⁰⁷⁴ needs 1078 bits.
        assert_eq!(mpfr_bits_for(f64::from_bits(1)), 1078);
        assert!(mpfr_bound(mpfr_bits_for(1e-310)) <= 1e-310);
    }

    #[test]
    fn extreme_results_need_mpfr() {
        let c = candidates(1e-6, binary64_safe(1e-300), true);
        assert!(matches!(c[choose(&c)].arithmetic, Arithmetic::Mpfr(_)));
    }
}
