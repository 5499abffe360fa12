//! Scenes: a small TOML file describes a concrete set-up (a fluid, the
//! number of dimensions, the particle spacing, the scheme constants and the
//! accuracy wanted) and gets the time-step bound with exactly the physics
//! and the precision it needs, beside the published criteria.
//!
//! The pipeline: [`parse_scene`] reads and validates the file (values with
//! units, every error with its span), [`evaluate`] computes a
//! [`SceneReport`] (serializable, for JSON and the HTML report), and
//! [`render_text`] / [`render_errors`] format for the terminal. Nothing here
//! reads files; the command line does.
//!
//! ```
//! use dtcheck::scene::{evaluate, parse_scene, EvalOptions};
//! let scene = parse_scene(r#"
//!     name = "Water droplet"
//!     dimensions = 3
//!     fluid = "water"
//!     spacing = "20 um"
//! "#).map_err(|e| format!("{e:?}"))?;
//! let report = evaluate(&scene, EvalOptions { measure_cost: false });
//! let note = report.points[0].note.as_ref().unwrap();
//! assert_eq!(note.regime, "capillary");
//! assert_eq!(report.arithmetic.chosen, "f64");
//! # Ok::<(), String>(())
//! ```

mod cost;
mod derived;
mod diagnostic;
mod error;
mod examples;
mod file;
mod precision;
mod report;
mod schema;
mod stability;
mod terms;
mod text;

pub use crate::units::{parse_quantity, parse_unit, shifted, Dimension, Quantity, UnitError};
pub use cost::ns_per_eval;
pub use derived::{
    evaluate_derived, names_a_derivation, parse_derived_scene, render_derived_text, Binding,
    DerivedPoint, DerivedScene, DerivedSceneReport, SceneValue, SimplerModel,
};
pub use diagnostic::{line_column, render_errors};
pub use error::{SceneError, SceneErrorKind};
pub use examples::EXAMPLES;
pub use file::{parse_scene, Override, Scene, SceneFluid, Spacing};
pub use precision::{
    binary64_safe, candidates, choose, mpfr_bits_for, mpfr_bound, Candidate, BINARY64_INPUTS,
};
pub use report::{
    evaluate, ArithmeticChoice, CandidateCost, EvalOptions, GvPair, NoteBound, PointReport,
    PublishedValue, SceneReport, COMPARED, FULL_FORMULA, REGIME_THRESHOLDS,
};
pub use schema::{DEFAULT_TOLERANCE, KEYS, MAX_COUNT};
pub use terms::{
    capillary_only_bound, capillary_only_difference, term_checks, viscous_only_bound,
    viscous_only_difference, TermCheck,
};
pub use text::render_text;

/// Parses and evaluates one scene source: what the report calls for each
/// example or user file (`Err` holds every error, for [`render_errors`]).
pub fn evaluate_source(source: &str, options: EvalOptions) -> Result<SceneReport, Vec<SceneError>> {
    parse_scene(source).map(|scene| evaluate(&scene, options))
}
