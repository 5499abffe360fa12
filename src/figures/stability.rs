//! The stability figures of a derivation's schemes: the spectral radius of
//! the amplification matrix against the step relative to the derivation's
//! result, with both bounds marked, and the ratio of the bounds against
//! `Z = b/(2√c)` for each scheme.
//!
//! The numbers come from `crate::model::Sampler` (MPFR on the exact `G`
//! and bounds); these builders only arrange them.

use super::figure::{
    Align, Annotation, Axis, Captioned, Corner, Figure, Shape, Style, GREY, PALETTE, SHAPES,
};

/// One curve of the spectral radius: `(Δt/Δt_result, ρ(G))` for one set
/// of parameter values, and where the scheme's certified bound lies on
/// that axis.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiusCurve {
    /// What the parameters are (a fluid's name).
    pub label: String,
    /// `(Δt/Δt_result, ρ(G))`.
    pub points: Vec<(f64, f64)>,
    /// The certified stability bound over the result.
    pub bound_ratio: f64,
}

/// One curve of the bound ratio: `(Z, Δt_stability/Δt_result)` for one
/// scheme.
#[derive(Clone, Debug, PartialEq)]
pub struct RatioCurve {
    /// The scheme's name.
    pub scheme: String,
    /// `(Z, ratio)`.
    pub points: Vec<(f64, f64)>,
}

/// The largest spectral radius drawn: above it the curves leave the plot.
pub const RADIUS_CEILING: f64 = 2.0;

/// ρ(G) against Δt/Δt_result for each curve, with the result (Δt/Δt_result
/// = 1) and each curve's certified stability bound marked, and ρ = 1.
pub fn spectral_radius_against_step(
    scheme: &str,
    result: &str,
    curves: &[RadiusCurve],
) -> Captioned {
    let low = 0.1;
    let high = curves
        .iter()
        .map(|c| c.bound_ratio * 2.0)
        .fold(4.0_f64, f64::max)
        .min(1e3);
    let mut fig = Figure::new(
        format!("Spectral radius of G against the step ({scheme})"),
        Axis::log(format!("Δt / Δt from {result}")).with_range(low, high),
        Axis::linear("spectral radius ρ(G)").with_range(0.0, RADIUS_CEILING),
    );
    fig.push("ρ = 1", vec![(low, 1.0), (high, 1.0)], Style::dotted(GREY));
    fig.push(
        format!("Δt from {result}"),
        vec![(1.0, 0.0), (1.0, RADIUS_CEILING)],
        Style::dashed(PALETTE[6]),
    );
    for (k, c) in curves.iter().enumerate() {
        let color = PALETTE[k % 6];
        let points: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|(x, r)| x.is_finite() && r.is_finite() && *x >= low && *x <= high)
            .filter(|(_, r)| *r <= RADIUS_CEILING)
            .collect();
        fig.push(c.label.clone(), points, Style::solid(color));
        if c.bound_ratio.is_finite() && c.bound_ratio > low && c.bound_ratio < high {
            fig.push(
                "",
                vec![(c.bound_ratio, 1.0)],
                Style::markers(color, SHAPES[k % SHAPES.len()], true),
            );
        }
    }
    fig.legend = Corner::UpperLeft;
    let marks: Vec<String> = curves
        .iter()
        .map(|c| format!("{} at {:.3}", c.label, c.bound_ratio))
        .collect();
    let caption = format!(
        "The spectral radius of the amplification matrix G of the scheme “{scheme}” against \
         the step Δt relative to {result}, for each parameter set (MPFR on the exact G). The \
         dashed vertical line is {result} itself (Δt/Δt = 1); each marker, on ρ = 1, is the \
         scheme’s certified stability bound for that parameter set ({}). Below its bound a \
         curve stays at or under ρ = 1 (the step decays or oscillates without growth); beyond \
         it ρ exceeds 1 and the step grows. The gap between the dashed line and a marker is \
         the safety margin of {result} against this scheme.",
        marks.join(", ")
    );
    Captioned {
        figure: fig,
        caption,
    }
}

/// The ratio Δt_stability/Δt_result against Z for each scheme, with the
/// ratio 1 marked.
pub fn bound_ratio_against_z(result: &str, curves: &[RatioCurve]) -> Captioned {
    let mut fig = Figure::new(
        format!("Stability bound over {result} against Z"),
        Axis::log("Z = b/(2√c)"),
        Axis::log(format!("Δt stability / Δt from {result}")),
    );
    let xs: Vec<f64> = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .filter(|x| x.is_finite() && *x > 0.0)
        .collect();
    if let (Some(lo), Some(hi)) = (
        xs.iter().copied().reduce(f64::min),
        xs.iter().copied().reduce(f64::max),
    ) {
        fig.push("ratio 1", vec![(lo, 1.0), (hi, 1.0)], Style::dotted(GREY));
    }
    for (k, c) in curves.iter().enumerate() {
        let points: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|(z, r)| z.is_finite() && r.is_finite() && *z > 0.0 && *r > 0.0)
            .collect();
        fig.push(c.scheme.clone(), points, Style::solid(PALETTE[k % 6]));
    }
    // The crossing Z = 1/2 separates the capillary and viscous regimes.
    fig.push(
        "",
        vec![(0.5, 1.0)],
        Style::markers(GREY, Shape::Diamond, false),
    );
    fig.annotations.push(Annotation::Text {
        at: (0.5 * 1.3, 0.6),
        text: "Z = 1/2".into(),
        align: Align::Left,
    });
    fig.legend = Corner::LowerRight;
    let caption = format!(
        "The certified stability bound of each scheme divided by {result}, against \
         Z = b/(2√c), the one number that places a parameter set between the capillary regime \
         (Z ≪ 1) and the viscous one (Z ≫ 1); the viscosity is swept at the scheme’s point. \
         Above the dotted line {result} is stricter than the scheme’s own limit (a safety \
         margin); below it {result} admits steps the scheme does not survive. The open diamond \
         marks Z = 1/2, where the capillary and viscous asymptotes of {result} cross."
    );
    Captioned {
        figure: fig,
        caption,
    }
}
