//! The universal curve: with Z = b/(2√c) every parameter set of (1.9)
//! lies on Δt/√c = Z + √(Z² + 1), between the capillary asymptote 1
//! (Z ≪ 1) and the viscous asymptote 2Z (Z ≫ 1).

use super::eval::{fluid_limit, length, limit};
use super::figure::{
    log_space, Align, Annotation, Axis, Captioned, Figure, Style, PALETTE, SHAPES,
};
use crate::criterion::{Params, RawParams};
use crate::physics::{Fluid, Scheme};

/// Δt/√c = Z + √(Z² + 1) (the hypotenuse avoids overflow of Z²).
pub fn universal_ratio(z: f64) -> f64 {
    z + z.hypot(1.0)
}

/// Δt/√c against Z on log-log axes for Z from 10⁻³ to 10³, computed by the
/// crate's bound at c = 1 (A = B = σ = ρ = H = 1, two dimensions, C = 2,
/// η = Z, so b = 2Z), with both asymptotes; each fluid contributes markers
/// at nine spacings across `h_range` (in m) to show that real parameter
/// sets fall on the same curve.
pub fn universal_curve(fluids: &[&Fluid], scheme: &Scheme, h_range: (f64, f64)) -> Captioned {
    let (z_lo, z_hi) = (1e-3, 1e3);
    let mut fig = Figure::new(
        "The universal curve of the bound (1.9)",
        Axis::log("Z = b/(2√c) (dimensionless)").with_range(z_lo, z_hi),
        Axis::log("Δt/√c (dimensionless)").with_range(0.5, 4e3),
    );
    let curve: Vec<(f64, f64)> = log_space(z_lo, z_hi, 241)
        .into_iter()
        .filter_map(|z| {
            let p = Params::new(RawParams {
                a: 1.0,
                b: 1.0,
                c: 2.0,
                h: 1.0,
                sigma: 1.0,
                nu: 1.0,
                eta: z,
                rho: 1.0,
            })
            .ok()?;
            let l = limit(&p)?;
            Some((l.z, l.dt / l.c.sqrt()))
        })
        .collect();
    fig.push(
        "Δt/√c = Z + √(Z²+1), from (1.9)",
        curve,
        Style::solid(PALETTE[6]),
    );
    fig.push(
        "capillary asymptote Δt/√c → 1 (Z ≪ 1)",
        vec![(z_lo, 1.0), (z_hi, 1.0)],
        Style::dashed(PALETTE[0]),
    );
    fig.push(
        "viscous asymptote Δt/√c → 2Z (Z ≫ 1)",
        vec![(0.25, 0.5), (z_hi, 2.0 * z_hi)],
        Style::dashed(PALETTE[1]),
    );
    let shapes = SHAPES;
    for (i, f) in fluids.iter().enumerate() {
        let pts = log_space(h_range.0, h_range.1, 9)
            .into_iter()
            .filter_map(|h| fluid_limit(scheme, f, h))
            .map(|l| (l.z, l.dt / l.c.sqrt()))
            .collect();
        fig.push(
            format!(
                "{}, H = {} … {}",
                f.label,
                length(h_range.0),
                length(h_range.1)
            ),
            pts,
            Style::markers(PALETTE[(i + 2) % 6], shapes[i % shapes.len()], false),
        );
    }
    fig.annotations.push(Annotation::Text {
        at: (3e-3, 1.8),
        text: "capillary: Δt ≈ √c ∝ H³ᐟ²".into(),
        align: Align::Left,
    });
    fig.annotations.push(Annotation::Text {
        at: (40.0, 12.0),
        text: "viscous: Δt ≈ b ∝ H".into(),
        align: Align::Left,
    });
    let caption = format!(
        "Every parameter set of the bound (1.9) collapses onto one curve: with the regime \
         number Z = b/(2√c) = (C/2)·√(AB/ν)·Oh_H, where Oh_H = η/√(ρσH), the bound is \
         Δt/√c = Z + √(Z²+1). The black line is the crate's binary64 evaluation of (1.9) at \
         c = 1; dashed lines are the asymptotes 1 (capillary regime, Δt ∝ H³ᐟ²) and 2Z \
         (viscous regime, Δt ∝ H). Markers: {} at nine spacings H from {} to {} m with \
         A = {}, B = {}, C = {} in {} dimensions; small H lies to the right (Z ∝ H⁻¹ᐟ²).",
        fluids
            .iter()
            .map(|f| f.label)
            .collect::<Vec<_>>()
            .join(", "),
        sci(h_range.0),
        sci(h_range.1),
        scheme.a,
        scheme.b,
        scheme.c,
        scheme.dimensions,
    );
    Captioned {
        figure: fig,
        caption,
    }
}

/// `1e-9` for captions and legends.
pub(crate) fn sci(x: f64) -> String {
    format!("{x:e}")
}
