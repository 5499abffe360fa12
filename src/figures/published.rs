//! The note's bound beside the published surface-tension criteria, Δt
//! against spacing for a few fluids, so a reader sees at once how much
//! larger or smaller a step each criterion allows.

use super::eval::fluid_limit;
use super::figure::{log_space, Axis, Captioned, Corner, Figure, Line, Style, GREY, PALETTE};
use crate::physics::{note_as_galusinski_vigneaux, Criterion, Fluid, Scheme, GV_PRACTICE};

/// Δt against H over `h_range` (in m) of the note's (1.9) under `scheme`
/// and of every [`Criterion`] (free surface), for each fluid: colour names
/// the criterion, line style the fluid (solid, dashed, dotted in order).
pub fn published_comparison(fluids: &[&Fluid], scheme: &Scheme, h_range: (f64, f64)) -> Captioned {
    let mut fig = Figure::new(
        format!(
            "The note's bound beside published criteria ({})",
            fluids
                .iter()
                .map(|f| f.label)
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Axis::log("grid or particle spacing H = Δx = h (m)").with_range(h_range.0, h_range.1),
        Axis::log("Δt bound (s)"),
    );
    let lines = [Line::Solid, Line::Dashed, Line::Dotted];
    let hs = log_space(h_range.0, h_range.1, 121);
    for (i, f) in fluids.iter().enumerate() {
        let line = lines[i % lines.len()];
        let style = |color| Style {
            color,
            line,
            marker: None,
        };
        let legend = |label: &str| {
            if i == 0 {
                label.to_string()
            } else {
                String::new()
            }
        };
        for (j, c) in Criterion::ALL.into_iter().enumerate() {
            let pts = hs.iter().map(|&h| (h, c.dt(h, f, None))).collect();
            // Basilisk's mean density over π is Denner & van Wachem's sum
            // over 2π: the two curves coincide, so one legend row names both.
            let label = match c {
                Criterion::Basilisk => String::new(),
                Criterion::DennerVanWachem2015 => {
                    legend(&format!("{} ≡ {}", c.label(), Criterion::Basilisk.label()))
                }
                _ => legend(c.label()),
            };
            fig.push(label, pts, style(PALETTE[j % 6]));
        }
        // The note's curve last, on top of the criteria it is compared with.
        let note: Vec<(f64, f64)> = hs
            .iter()
            .filter_map(|&h| fluid_limit(scheme, f, h).map(|l| (h, l.dt)))
            .collect();
        fig.push(legend("this note, (1.9)"), note, style(PALETTE[6]));
    }
    // Legend rows that explain the line styles.
    for (i, f) in fluids.iter().enumerate() {
        let name = match lines[i % lines.len()] {
            Line::Solid => "solid",
            Line::Dashed => "dashed",
            _ => "dotted",
        };
        fig.push(
            format!("{name}: {}", f.label),
            Vec::new(),
            Style {
                color: GREY,
                line: lines[i % lines.len()],
                marker: None,
            },
        );
    }
    fig.legend = Corner::LowerRight;
    let k = note_as_galusinski_vigneaux(scheme);
    let caption = format!(
        "The bound (1.9) of the note (black) and published surface-tension time-step criteria \
         against the spacing, for {} (free surface: where a criterion combines two phases, the \
         outer phase has zero density and viscosity; Morris's smoothing length is taken equal \
         to the spacing; Basilisk/Gerris and Denner & van Wachem 2015 are the same formula, \
         so their curves coincide). The note's bound is the Galusinski–Vigneaux form with c₁ = AB/ν and \
         c₂ = ABC/ν: here A = {}, B = {}, C = {}, ν = {} give c₁ = {}, c₂ = {}, against c₁ = {}, \
         c₂ = {} used in practice. Sources: {}.",
        fluids
            .iter()
            .map(|f| f.label)
            .collect::<Vec<_>>()
            .join(" and "),
        scheme.a,
        scheme.b,
        scheme.c,
        scheme.nu(),
        k.c1,
        k.c2,
        GV_PRACTICE.c1,
        GV_PRACTICE.c2,
        Criterion::ALL
            .iter()
            .map(|c| format!("{}: {} — {}", c.label(), c.formula(), c.source()))
            .collect::<Vec<_>>()
            .join("; "),
    );
    Captioned {
        figure: fig,
        caption,
    }
}
