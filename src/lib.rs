//! dtcheck: certifies a derivation of a surface-tension time-step limiter
//! with exact arithmetic, and evaluates the criterion at any precision.
//!
//! For a solver, [`timestep`] is the stable entry point: Δt of the note's
//! bound (1.9) for one set of parameters ([`timestep::dt`],
//! [`timestep::dt_f64`], [`timestep::dt_correct`]) or for columns of them
//! ([`timestep::dt_batch`]), in any arithmetic ([`Arithmetic`]). With
//! `default-features = false, features = ["criterion"]` this is all that
//! is built (no clap, tera or plotters):
//!
//! ```
//! use dtcheck::timestep::{dt_f64, Inputs};
//! let water = Inputs {
//!     a: 0.5, b: 0.5, c: 4.0, h: 1e-3, sigma: 0.0728, nu: 2.0, eta: 1e-3, rho: 998.2,
//! };
//! let dt = dt_f64(&water)?;
//! assert!((dt - 1.3126e-3).abs() < 1e-6);
//! # Ok::<(), dtcheck::timestep::Error>(())
//! ```
//!
//! Features: `criterion` (the evaluator and [`timestep`]), `checker` (the
//! exact checker of derivations: `syntax`, `algebra`, `check`, `render`,
//! `mutate`, `formula`), `scene` (scene files and fluid data), `report`
//! (the HTML report and its figures) and `cli` (the binary, default).

#![deny(missing_docs)]

#[cfg(feature = "checker")]
pub(crate) mod algebra;
#[cfg(feature = "checker")]
pub mod check;
#[cfg(feature = "criterion")]
pub mod criterion;
#[cfg(feature = "report")]
pub mod figures;
#[cfg(feature = "checker")]
pub mod formula;
#[cfg(feature = "checker")]
pub mod model;
#[cfg(feature = "checker")]
pub mod mutate;
#[cfg(feature = "scene")]
pub mod physics;
#[cfg(feature = "checker")]
pub mod render;
#[cfg(feature = "report")]
pub mod report;
#[cfg(feature = "scene")]
pub mod scene;
#[cfg(feature = "checker")]
pub mod syntax;
#[cfg(feature = "criterion")]
pub mod timestep;
#[cfg(feature = "checker")]
pub mod units;

#[cfg(feature = "criterion")]
pub use criterion::Arithmetic;
