//! The note's bound as the figures evaluate it: the stable binary64
//! (`Scaled<f64>`), which is within a few ulp everywhere, far below what a
//! figure can show.

use crate::criterion::{bound, Limit, Params, Scaled};
use crate::physics::{Fluid, Scheme};

/// Δt, b, c and Z for validated parameters, or `None` without a limit.
pub(crate) fn limit(params: &Params) -> Option<Limit<f64>> {
    bound::<Scaled<f64>>(params, ())
        .map(|x| x.0)
        .limit()
        .cloned()
}

/// The bound for `fluid` at spacing `h` under `scheme`, if there is one.
pub(crate) fn fluid_limit(scheme: &Scheme, fluid: &Fluid, h: f64) -> Option<Limit<f64>> {
    limit(&scheme.params(fluid, h).ok()?)
}

/// The spacing at which Z = 1 (the regime change) for `fluid`: Z ∝ H^(−1/2),
/// so H* = H₀·Z(H₀)² from any one evaluation.
pub(crate) fn crossover_spacing(scheme: &Scheme, fluid: &Fluid) -> Option<f64> {
    let z = fluid_limit(scheme, fluid, 1.0)?.z;
    (z > 0.0).then_some(z * z)
}

/// A number for captions: 3 significant digits, scientific when far from 1.
pub(crate) fn short(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-3..1e4).contains(&x.abs()) {
        let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.2e}")
    }
}

/// A length in m with an SI prefix for titles and legends: `100 µm`, `1 nm`.
pub(crate) fn length(metres: f64) -> String {
    let (factor, unit) = [
        (1e-9, "nm"),
        (1e-6, "µm"),
        (1e-3, "mm"),
        (1e-2, "cm"),
        (1.0, "m"),
    ]
    .into_iter()
    .rev()
    .find(|(f, _)| metres >= *f * 0.999_999)
    .unwrap_or((1e-9, "nm"));
    let v = metres / factor;
    let digits = if (v - v.round()).abs() < 1e-9 * v {
        0
    } else {
        2
    };
    format!("{v:.digits$} {unit}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_get_prefixes() {
        assert_eq!(length(1e-4), "100 µm");
        assert_eq!(length(1e-9), "1 nm");
        assert_eq!(length(0.1), "10 cm");
        assert_eq!(length(2.5e-3), "2.50 mm");
        assert_eq!(short(0.0124), "0.0124");
        assert_eq!(short(6.9e-9), "6.90e-9");
    }
}
