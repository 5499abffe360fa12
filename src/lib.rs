//! dtcheck: certifies a derivation of a surface-tension time-step limiter
//! with exact arithmetic, and evaluates the criterion at any precision.

#![warn(missing_docs)]

pub mod algebra;
pub mod check;
pub mod criterion;
pub mod figures;
pub mod formula;
pub mod model;
pub mod mutate;
pub mod physics;
pub mod render;
pub mod report;
pub mod scene;
pub mod syntax;
