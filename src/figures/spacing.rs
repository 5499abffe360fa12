//! Δt against the particle spacing H for several fluids: the two regimes
//! show as two slopes on log-log axes, 3/2 where surface tension
//! dominates (large H) and 1 where viscosity does (small H).

use super::eval::{crossover_spacing, fluid_limit, short};
use super::figure::{
    log_space, Annotation, Axis, Captioned, Corner, Figure, Shape, Style, GREY, PALETTE,
};
use super::universal::sci;
use crate::physics::{Fluid, Scheme};

/// Δt against H over `h_range` (in m) for each fluid under `scheme`, with
/// slope-3/2 and slope-1 reference triangles and each fluid's regime
/// change Z = 1 marked.
pub fn dt_against_spacing(fluids: &[&Fluid], scheme: &Scheme, h_range: (f64, f64)) -> Captioned {
    let mut fig = Figure::new(
        "Time-step bound against particle spacing",
        Axis::log("particle spacing H (m)").with_range(h_range.0, h_range.1),
        Axis::log("Δt bound (s)"),
    );
    let hs = log_space(h_range.0, h_range.1, 161);
    let mut crossings = Vec::new();
    for (i, f) in fluids.iter().enumerate() {
        let pts: Vec<(f64, f64)> = hs
            .iter()
            .filter_map(|&h| fluid_limit(scheme, f, h).map(|l| (h, l.dt)))
            .collect();
        fig.push(f.label, pts, Style::solid(PALETTE[i % PALETTE.len()]));
        if let Some(h) = crossover_spacing(scheme, f).filter(|h| *h >= h_range.0 && *h <= h_range.1)
        {
            if let Some(l) = fluid_limit(scheme, f, h) {
                crossings.push((h, l.dt));
            }
        }
    }
    if !crossings.is_empty() {
        fig.push(
            "regime change Z = 1",
            crossings,
            Style::markers(GREY, Shape::Circle, false),
        );
    }
    // Reference triangles placed where the curves are not: the 3/2 one
    // under the lowest curve near the large-H end, the slope-1 one above
    // the highest curve near the small-H end.
    let decades = (h_range.1 / h_range.0).log10();
    let run = 10f64.powf((decades / 8.0).clamp(0.3, 1.0));
    let at = |h: f64, pick: fn(f64, f64) -> f64, start: f64| {
        fluids
            .iter()
            .filter_map(|f| fluid_limit(scheme, f, h).map(|l| l.dt))
            .fold(start, pick)
    };
    // The 3/2 triangle's top corner stays under the lowest curve at its
    // right end; the slope-1 triangle's base stays over the highest curve
    // at its right end (both curves rise to the right).
    let h_cap = h_range.1 / run.powi(3);
    let low = at(h_cap * run, f64::min, f64::INFINITY);
    let h_visc = h_range.0 * run;
    let high = at(h_visc * run, f64::max, 0.0);
    if low.is_finite() && high > 0.0 {
        fig.annotations.push(Annotation::Slope {
            from: (h_cap, low / run.powf(1.5) / 6.0),
            to_x: h_cap * run,
            slope: 1.5,
            label: "slope 3/2 (capillary)".into(),
        });
        fig.annotations.push(Annotation::Slope {
            from: (h_visc, high * 20.0),
            to_x: h_visc * run,
            slope: 1.0,
            label: "slope 1 (viscous)".into(),
        });
    }
    fig.legend = Corner::UpperLeft;
    let crossover: Vec<String> = fluids
        .iter()
        .filter_map(|f| crossover_spacing(scheme, f).map(|h| format!("{} {} m", f.label, short(h))))
        .collect();
    let caption = format!(
        "The bound (1.9) against the particle spacing H for {} (A = {}, B = {}, C = {}, {} \
         dimensions, fluid data from the built-in table). Large H is the capillary regime, \
         Δt ≈ √(ABρH³/(σν)) ∝ H³ᐟ²; small H the viscous regime, Δt ≈ ABCηH/(σν) ∝ H; \
         the triangles show the two slopes. Open circles mark the regime change Z = 1 where it \
         falls inside {} … {} m; it lies at H = {}.",
        fluids
            .iter()
            .map(|f| f.label)
            .collect::<Vec<_>>()
            .join(", "),
        scheme.a,
        scheme.b,
        scheme.c,
        scheme.dimensions,
        sci(h_range.0),
        sci(h_range.1),
        crossover.join(", "),
    );
    Captioned {
        figure: fig,
        caption,
    }
}
