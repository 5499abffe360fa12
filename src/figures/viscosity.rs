//! Δt against the viscosity η at fixed spacing, between its capillary
//! asymptote √c (independent of η) and its viscous asymptote b ∝ η.

use super::eval::{fluid_limit, length, short};
use super::figure::{
    log_space, Align, Annotation, Axis, Captioned, Corner, Figure, Shape, Style, GREY, PALETTE,
};
use super::universal::sci;
use crate::physics::{Fluid, Scheme};

/// Δt against η over `eta_range` (in Pa·s) with the σ and ρ of `fluid` at
/// spacing `h` (in m), with the asymptotes √c and b, and the fluid's own
/// viscosity marked.
pub fn dt_against_viscosity(
    fluid: &Fluid,
    scheme: &Scheme,
    h: f64,
    eta_range: (f64, f64),
) -> Captioned {
    let mut fig = Figure::new(
        format!(
            "Time-step bound against viscosity ({}, H = {})",
            fluid.label,
            length(h)
        ),
        Axis::log("dynamic viscosity η (Pa·s)").with_range(eta_range.0, eta_range.1),
        Axis::log("Δt bound (s)"),
    );
    let with_eta = |eta: f64| Fluid { eta, ..*fluid };
    let mut dt = Vec::new();
    let mut capillary = Vec::new();
    let mut viscous = Vec::new();
    for eta in log_space(eta_range.0, eta_range.1, 161) {
        if let Some(l) = fluid_limit(scheme, &with_eta(eta), h) {
            dt.push((eta, l.dt));
            capillary.push((eta, l.c.sqrt()));
            viscous.push((eta, l.b));
        }
    }
    // Keep the viscous asymptote where it is within the plot's reach.
    let sqrt_c = capillary.first().map_or(f64::NAN, |p| p.1);
    viscous.retain(|p| p.1 >= sqrt_c / 30.0);
    fig.push("Δt from (1.9)", dt, Style::solid(PALETTE[6]));
    fig.push(
        "capillary asymptote √c = √(ABρH³/(σν))",
        capillary,
        Style::dashed(PALETTE[0]),
    );
    fig.push(
        "viscous asymptote b = ABCηH/(σν)",
        viscous,
        Style::dashed(PALETTE[1]),
    );
    let own = fluid_limit(scheme, fluid, h);
    if let Some(l) = &own {
        fig.push(
            format!("{}, η = {} Pa·s", fluid.label, fluid.eta),
            vec![(fluid.eta, l.dt)],
            Style::markers(PALETTE[2], Shape::Circle, true),
        );
    }
    // The asymptotes cross where b = √c, i.e. Z = 1/2; Z ∝ η.
    let eta_star = own.as_ref().map(|l| fluid.eta / (2.0 * l.z));
    if let Some(e) = eta_star.filter(|e| *e > eta_range.0 && *e < eta_range.1) {
        fig.push(
            "",
            vec![(e, sqrt_c)],
            Style::markers(GREY, Shape::Diamond, false),
        );
        fig.annotations.push(Annotation::Text {
            at: (e * 1.5, sqrt_c / 2.5),
            text: format!("asymptotes cross at η = {} Pa·s (Z = 1/2)", short(e)),
            align: Align::Left,
        });
    }
    fig.legend = Corner::UpperLeft;
    let caption = format!(
        "The bound (1.9) against the dynamic viscosity η at H = {} m, with σ = {} N/m and \
         ρ = {} kg/m³ of {} (A = {}, B = {}, C = {}, {} dimensions). For small η the bound \
         is the capillary limit √c, independent of η; for large η it approaches the viscous \
         time b ∝ η. The asymptotes cross where b = √c, i.e. Z = 1/2{}; there the bound is \
         the golden ratio (1 + √5)/2 times either. The filled circle is the fluid's own viscosity, the open diamond the crossing.",
        sci(h),
        fluid.sigma,
        fluid.rho,
        fluid.label,
        scheme.a,
        scheme.b,
        scheme.c,
        scheme.dimensions,
        eta_star.map_or(String::new(), |e| format!(" (η = {} Pa·s)", short(e))),
    );
    Captioned {
        figure: fig,
        caption,
    }
}
