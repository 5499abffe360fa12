//! Δt against the particle spacing for the scenes of a run: each scene's
//! points on the note's bound, so a reader sees where every set-up sits.

use super::figure::{Axis, Captioned, Corner, Figure, Line, Marker, Style, PALETTE, SHAPES};

/// One scene: its name and its `(H, Δt)` points (scenes without a limit
/// have none).
#[derive(Clone, Debug, PartialEq)]
pub struct ScenePoints {
    /// The scene's name.
    pub name: String,
    /// `(H in m, Δt in s)`.
    pub points: Vec<(f64, f64)>,
}

/// Δt (log) against H (log), one series per scene with points.
pub fn scenes_against_spacing(scenes: &[ScenePoints]) -> Captioned {
    let mut fig = Figure::new(
        "Time-step bound of the scenes against particle spacing",
        Axis::log("particle spacing H (m)"),
        Axis::log("Δt bound (s)"),
    );
    let shapes = SHAPES;
    let mut drawn = 0;
    let mut skipped = Vec::new();
    for s in scenes {
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(h, dt)| h.is_finite() && dt.is_finite() && *h > 0.0 && *dt > 0.0)
            .collect();
        if points.is_empty() {
            skipped.push(s.name.clone());
            continue;
        }
        let style = Style {
            color: PALETTE[drawn % PALETTE.len()],
            line: if points.len() > 1 {
                Line::Solid
            } else {
                Line::None
            },
            marker: Some(Marker {
                shape: shapes[drawn % shapes.len()],
                filled: true,
            }),
        };
        fig.push(s.name.clone(), points, style);
        drawn += 1;
    }
    fig.legend = Corner::UpperLeft;
    let mut caption = "The note's bound (1.9) for every scene of the run, at the scene's spacings \
                       (a line where a scene gives a range of H)."
        .to_string();
    if !skipped.is_empty() {
        caption.push_str(&format!(
            " Not drawn, having no surface-tension limit (one space dimension or σ = 0): {}.",
            skipped.join(", ")
        ));
    }
    Captioned {
        figure: fig,
        caption,
    }
}
