//! The scheme a scene runs: its position update (`position_update`), the
//! exact stability limit of that scheme at each spacing beside the note's
//! Δt, and the recommended step (`safety` times the smaller of the two).
//!
//! The limit is the one `dtcheck verify` certifies for the note's own
//! `scheme` statements (the three position updates of the built-in
//! derivation), evaluated at the scene's parameters; the analysis runs once
//! per process. Nothing here decides a verdict.

use super::file::Scene;
use crate::check::Options;
use crate::model::{analyse, StabilityReport};
use serde::Serialize;
use std::sync::Mutex;

/// The note's derivation, whose schemes give the stability limits.
const NOTE: &str = include_str!("../../derivation/surface-tension.deriv");

/// How the particle's position is advanced after its velocity: the three
/// readings of the note, whose velocity update (1.3) leaves it open.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PositionUpdate {
    /// D⁺ = D + Δt·V⁺, with the new velocity: the note's reading, what
    /// particle codes usually do.
    #[default]
    Symplectic,
    /// D⁺ = D + Δt·V, with the old velocity.
    Explicit,
    /// D⁺ = D + Δt·(V + V⁺)/2.
    Trapezoidal,
}

impl PositionUpdate {
    /// Every choice, in the documented order.
    pub const ALL: [PositionUpdate; 3] = [
        PositionUpdate::Symplectic,
        PositionUpdate::Explicit,
        PositionUpdate::Trapezoidal,
    ];

    /// The scene file's spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            PositionUpdate::Symplectic => "symplectic",
            PositionUpdate::Explicit => "explicit",
            PositionUpdate::Trapezoidal => "trapezoidal",
        }
    }

    /// Reads the scene file's spelling.
    pub fn from_name(name: &str) -> Option<PositionUpdate> {
        PositionUpdate::ALL.into_iter().find(|p| p.as_str() == name)
    }

    /// How the note's derivation names this scheme (the start of its name).
    fn scheme_prefix(self) -> &'static str {
        match self {
            PositionUpdate::Symplectic => "symplectic Euler",
            PositionUpdate::Explicit => "explicit Euler",
            PositionUpdate::Trapezoidal => "trapezoidal",
        }
    }
}

/// The stability limit at one spacing, beside the note's Δt.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StabilityAt {
    /// The scheme, as the note's derivation names it.
    pub scheme: String,
    /// The largest stable step of that scheme, s; `None` when no step is
    /// stable (explicit Euler without viscosity).
    pub dt_stable: Option<f64>,
    /// The note's Δt over it: above 1 when (1.9) lets the scheme blow up.
    pub note_over_stable: Option<f64>,
    /// The recommended step: `safety` × min(note's Δt, stable Δt), s;
    /// `None` when no step is stable.
    pub recommended: Option<f64>,
    /// Which limit sets the recommendation: `(1.9)`, `stability`, or
    /// `unstable` when no step is stable.
    pub limited_by: &'static str,
}

/// The note's stability analysis, made once per process (its exact
/// context is not shareable between threads, so it sits behind a lock).
static ANALYSIS: Mutex<Option<Option<StabilityReport>>> = Mutex::new(None);

/// Runs `f` on the note's stability analysis (`None` if the built-in
/// derivation had no schemes, which a test rules out).
fn with_analysis<T>(f: impl FnOnce(Option<&StabilityReport>) -> T) -> T {
    let mut guard = ANALYSIS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let analysis = guard.get_or_insert_with(|| {
        let derivation = crate::syntax::parse(NOTE).ok()?;
        analyse(&derivation, &Options::default())
    });
    f(analysis.as_ref())
}

/// The stability limit of the scene's scheme at spacing `h` (m), beside
/// the note's `dt` there; `None` when the scheme has no bounded limit or
/// the point cannot be evaluated.
pub fn stability_at(scene: &Scene, h: f64, note_dt: f64) -> Option<StabilityAt> {
    with_analysis(|report| stability_in(report?, scene, h, note_dt))
}

fn stability_in(
    report: &StabilityReport,
    scene: &Scene,
    h: f64,
    note_dt: f64,
) -> Option<StabilityAt> {
    let scheme = report
        .schemes
        .iter()
        .find(|s| s.name.starts_with(scene.position_update.scheme_prefix()))?;
    let sampler = scheme.sampler.as_ref()?;
    let nu = f64::from(scene.scheme.dimensions.saturating_sub(1));
    let overrides = [
        ("A", scene.scheme.a),
        ("B", scene.scheme.b),
        ("C", scene.scheme.c),
        ("H", h),
        ("sigma", scene.fluid.sigma),
        ("nu", nu),
        ("eta", scene.fluid.eta),
        ("rho", scene.fluid.rho),
    ];
    let dt_stable = sampler.sample(&overrides)?.bound;
    if !(note_dt.is_finite() && note_dt > 0.0) || dt_stable.is_nan() || dt_stable < 0.0 {
        return None;
    }
    if dt_stable == 0.0 {
        return Some(StabilityAt {
            scheme: scheme.name.clone(),
            dt_stable: None,
            note_over_stable: None,
            recommended: None,
            limited_by: "unstable",
        });
    }
    let (smaller, limited_by) = if note_dt <= dt_stable {
        (note_dt, "(1.9)")
    } else {
        (dt_stable, "stability")
    };
    Some(StabilityAt {
        scheme: scheme.name.clone(),
        dt_stable: Some(dt_stable),
        note_over_stable: Some(note_dt / dt_stable),
        recommended: Some(scene.safety * smaller),
        limited_by,
    })
}
