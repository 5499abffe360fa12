//! Which terms of (1.9) matter at a tolerance, from the regime number
//! Z = b/(2√c) alone.
//!
//! With r = Δt/√c = Z + √(Z² + 1), the two one-term bounds differ from Δt by
//! exactly
//!
//! - capillary only, √c: (Δt − √c)/Δt = 1 − 1/r, and 1/r = √(Z² + 1) − Z,
//!   so the difference is 1 + Z − √(Z² + 1) ≤ Z;
//! - viscous only, b = 2Z√c: (Δt − b)/Δt = 1 − 2Z/r = (√(Z² + 1) − Z)² = 1/r²
//!   ≤ 1/(4Z²) (as r ≥ 2Z).
//!
//! Both one-term bounds are below Δt, so using either is always safe (more
//! restrictive); it is accurate when its difference is below the tolerance.

use serde::Serialize;

/// r = Z + √(Z² + 1), without overflow for large Z.
fn ratio(z: f64) -> f64 {
    z + z.hypot(1.0)
}

/// (Δt − √c)/Δt = 1 − 1/(Z + √(Z² + 1)), evaluated without cancellation
/// for small Z: √(Z² + 1) − 1 = Z²/(1 + √(Z² + 1)).
pub fn capillary_only_difference(z: f64) -> f64 {
    let root = z.hypot(1.0);
    (z + z * (z / (1.0 + root))) / ratio(z)
}

/// (Δt − b)/Δt = 1/(Z + √(Z² + 1))².
pub fn viscous_only_difference(z: f64) -> f64 {
    let inv = 1.0 / ratio(z);
    inv * inv
}

/// The simple bound Z on [`capillary_only_difference`].
pub fn capillary_only_bound(z: f64) -> f64 {
    z
}

/// The simple bound 1/(4Z²) on [`viscous_only_difference`] (infinite at Z = 0).
pub fn viscous_only_bound(z: f64) -> f64 {
    0.25 / z / z
}

/// Whether one one-term formula suffices at a tolerance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TermCheck {
    /// The one-term formula.
    pub formula: &'static str,
    /// Its value, s.
    pub value: f64,
    /// The exact relative difference to Δt, as a function of Z.
    pub relative_difference: f64,
    /// The simple bound on it (Z, or 1/(4Z²)).
    pub difference_bound: f64,
    /// The formula the bound comes from.
    pub bound_formula: &'static str,
    /// Whether the relative difference is below the tolerance.
    pub suffices: bool,
}

/// The two checks for one point: the capillary-only and the viscous-only bound.
pub fn term_checks(z: f64, b: f64, sqrt_c: f64, tolerance: f64) -> (TermCheck, TermCheck) {
    let cap = capillary_only_difference(z);
    let visc = viscous_only_difference(z);
    (
        TermCheck {
            formula: "√c = √(ABρH³/(σν))",
            value: sqrt_c,
            relative_difference: cap,
            difference_bound: capillary_only_bound(z),
            bound_formula: "Z",
            suffices: cap < tolerance,
        },
        TermCheck {
            formula: "b = ABCηH/(σν)",
            value: b,
            relative_difference: visc,
            difference_bound: viscous_only_bound(z),
            bound_formula: "1/(4Z²)",
            suffices: visc < tolerance,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_at_simple_points() {
        assert_eq!(capillary_only_difference(0.0), 0.0);
        assert_eq!(viscous_only_difference(0.0), 1.0);
        // Z = 3/4: r = 3/4 + 5/4 = 2, so 1 − 1/r = 1/2 and 1/r² = 1/4.
        assert_eq!(capillary_only_difference(0.75), 0.5);
        assert_eq!(viscous_only_difference(0.75), 0.25);
    }

    #[test]
    fn small_and_large_z_follow_the_series() {
        for z in [1e-300, 1e-12, 1e-6] {
            let d = capillary_only_difference(z);
            assert!(((d - z) / z).abs() <= 2.0 * z + 1e-15, "{z}: {d}");
            assert!(d <= capillary_only_bound(z));
        }
        for z in [1e6, 1e12, 1e150] {
            let d = viscous_only_difference(z);
            let b = viscous_only_bound(z);
            assert!(d <= b && ((d - b) / b).abs() < 1e-11, "{z}: {d} vs {b}");
        }
        assert!(viscous_only_difference(1e300) >= 0.0);
    }

    #[test]
    fn the_bounds_hold_across_the_curve() {
        let mut z = 1e-8;
        while z < 1e8 {
            assert!(capillary_only_difference(z) <= z * (1.0 + 1e-15));
            assert!(viscous_only_difference(z) <= viscous_only_bound(z) * (1.0 + 1e-15));
            z *= 1.7;
        }
    }
}
