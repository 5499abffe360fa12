//! Rendering results for people: diagnostics and the checker's report for
//! the terminal.
//!
//! Nothing here decides anything; it only formats data produced by
//! [`crate::syntax`] and [`crate::check`].

mod diagnostics;
pub mod mathml;
mod printable;
mod terminal;

pub use diagnostics::{render_diagnostic_line, render_diagnostics};
pub use printable::printable;
pub use terminal::{render_report, uncertified_premises_text, verdict_counts};
