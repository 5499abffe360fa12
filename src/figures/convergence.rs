//! The approach to a limit at several precisions: how well each arithmetic
//! resolves the correction Δt − √c (η → 0) or Δt − b (η → ∞), the term the
//! limit drops, as η moves away from the crossover.

use super::figure::{
    Align, Annotation, Axis, Captioned, Corner, Figure, Line, Marker, Style, GREY, PALETTE, SHAPES,
};

/// Errors below this are drawn at it (0 cannot be shown on a log axis).
const FLOOR: f64 = 1e-80;
/// Errors above this are drawn at it (a correction lost entirely reads as
/// an error of ulp(Δt)/correction, which grows without bound).
const CEILING: f64 = 1e20;

/// One value of η and, per arithmetic, the relative error of the correction
/// its Δt implies.
#[derive(Clone, Debug, PartialEq)]
pub struct CorrectionPoint {
    /// The viscosity.
    pub eta: f64,
    /// `(arithmetic, relative error of the correction)`.
    pub errors: Vec<(String, f64)>,
    /// The exact |Δt − limit| (MPFR at 1024 bits).
    pub exact: f64,
    /// `(arithmetic, |Δt − limit|)` as that arithmetic's Δt gives it.
    pub computed: Vec<(String, f64)>,
}

/// One series per arithmetic: `value` picks the arithmetic's number at a
/// point (or `None` to leave the point out); the k-th arithmetic gets the
/// k-th colour and marker shape, joined by a line when `joined`.
fn push_per_arithmetic(
    fig: &mut Figure,
    points: &[CorrectionPoint],
    names: &[String],
    joined: bool,
    value: impl Fn(&CorrectionPoint, usize) -> Option<f64>,
) {
    let shapes = SHAPES;
    for (i, name) in names.iter().enumerate() {
        let series: Vec<(f64, f64)> = points
            .iter()
            .filter_map(|p| Some((p.eta, value(p, i)?)))
            .collect();
        let style = Style {
            color: PALETTE[i % PALETTE.len()],
            line: if joined { Line::Solid } else { Line::None },
            marker: Some(Marker {
                shape: shapes[i % shapes.len()],
                filled: joined || i % 2 == 0,
            }),
        };
        fig.push(name.clone(), series, style);
    }
}

/// The approach itself: |Δt − limit| (log) against η (log), exact and as
/// each arithmetic computes it. The exact curve has slope ±1 (the first
/// correction b/2 or c/b); each arithmetic follows it until the correction
/// drops below its resolution of Δt, then stays at its rounding noise.
pub fn approach_at_precisions(
    points: &[CorrectionPoint],
    limit: &str,
    correction: &str,
) -> Captioned {
    let mut fig = Figure::new(
        format!("Approach to the limit as {limit}: |{correction}| at several precisions"),
        Axis::log("viscosity η (Pa·s)"),
        Axis::log(format!("|{correction}| (s)")),
    );
    let exact: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.exact > 0.0 && p.exact.is_finite())
        .map(|p| (p.eta, p.exact))
        .collect();
    fig.push("exact (MPFR, 1024 bits)", exact, Style::dashed(GREY));
    let names: Vec<String> = points
        .first()
        .map(|p| p.computed.iter().map(|(a, _)| a.clone()).collect())
        .unwrap_or_default();
    push_per_arithmetic(&mut fig, points, &names, false, |p, i| {
        let v = p.computed.get(i)?.1;
        (v.is_finite() && v > 0.0).then_some(v)
    });
    // Below the exact curve nothing is drawn (the noise plateaus lie above
    // it), so the legend goes to the lower corner on the side it falls to.
    let shrinks_rightwards = points
        .first()
        .zip(points.last())
        .is_some_and(|(a, b)| (a.eta < b.eta) == (a.exact > b.exact));
    fig.legend = if shrinks_rightwards {
        Corner::LowerLeft
    } else {
        Corner::LowerRight
    };
    let caption = format!(
        "Water-like scene (A = B = 0.5, C = 4, H = 1 mm, σ = 0.0728 N/m, ν = 2, ρ = 998.2 kg/m³) \
         with η varied. The dashed line is the exact distance of Δt from its limit as {limit} \
         (MPFR at 1024 bits); it shrinks like the first correction term. The markers are the same \
         distance computed from each arithmetic's Δt (minus the exact limit): each follows the exact \
         curve until the correction falls below its resolution of Δt, then stays at its rounding \
         noise (a computed distance of exactly 0 is not drawn)."
    );
    Captioned {
        figure: fig,
        caption,
    }
}

/// Relative error of the correction (log) against η (log), one series per
/// arithmetic. `limit` names the approach (`η → 0`), `correction` the term
/// (`Δt − √c`).
pub fn correction_precision(
    points: &[CorrectionPoint],
    limit: &str,
    correction: &str,
) -> Captioned {
    let mut fig = Figure::new(
        format!("The correction {correction} as {limit}, at several precisions"),
        Axis::log("viscosity η (Pa·s)"),
        Axis::log(format!("relative error of {correction}")).with_range(FLOOR, CEILING * 1e5),
    );
    let names: Vec<String> = points
        .first()
        .map(|p| p.errors.iter().map(|(a, _)| a.clone()).collect())
        .unwrap_or_default();
    push_per_arithmetic(&mut fig, points, &names, true, |p, i| {
        let e = p.errors.get(i)?.1;
        e.is_finite().then_some(e.clamp(FLOOR, CEILING))
    });
    let (first, last) = (
        points.iter().map(|p| p.eta).fold(f64::INFINITY, f64::min),
        points.iter().map(|p| p.eta).fold(0.0, f64::max),
    );
    if first < last {
        fig.push(
            String::new(),
            vec![(first, 1.0), (last, 1.0)],
            Style::dotted(GREY),
        );
        // Clear of the line it names: some 4 % of the axis's decades above
        // it, more than half a text's height at any figure size.
        let decades = (CEILING * 1e5 / FLOOR).log10();
        fig.annotations.push(Annotation::Text {
            at: (first, 10f64.powf(0.04 * decades)),
            text: "correction lost".into(),
            align: Align::Left,
        });
    }
    // The legend goes to the right-hand corner the curves leave free.
    let right_is_high = points
        .iter()
        .max_by(|a, b| a.eta.total_cmp(&b.eta))
        .is_some_and(|p| p.errors.iter().filter(|(_, e)| *e > 1.0).count() * 2 > p.errors.len());
    fig.legend = if right_is_high {
        Corner::LowerRight
    } else {
        Corner::UpperRight
    };
    let caption = format!(
        "Water-like scene (A = B = 0.5, C = 4, H = 1 mm, σ = 0.0728 N/m, ν = 2, ρ = 998.2 kg/m³) \
         with η varied. As {limit} the bound tends to its limit and the correction {correction} \
         shrinks; each curve is the relative error of the correction implied by that arithmetic's Δt, \
         against MPFR at 1024 bits. Above the dotted line (error 1) the correction is lost: binary64 \
         loses it once it falls below half an ulp of Δt, while higher precisions keep resolving it. \
         Errors are drawn between {FLOOR:e} and {CEILING:e}."
    );
    Captioned {
        figure: fig,
        caption,
    }
}
