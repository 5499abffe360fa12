//! Rendering results for people: diagnostics for the terminal.
//!
//! Nothing here decides anything; it only formats data produced by
//! [`crate::syntax`] (and, later, the checker).

mod diagnostics;

pub use diagnostics::{render_diagnostic_line, render_diagnostics};
