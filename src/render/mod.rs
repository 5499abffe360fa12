//! Rendering results for people: diagnostics and the checker's report for
//! the terminal, and the typeset formulas of the HTML report.
//!
//! Nothing here decides anything; it only formats data produced by
//! [`crate::syntax`] and [`crate::check`].

mod diagnostics;
pub mod layout;
pub mod mathml;
mod printable;
pub mod prose;
pub mod quantity;
mod stability;
mod terminal;
pub mod tex;

pub use diagnostics::{render_diagnostic_line, render_diagnostics};
pub use printable::printable;
pub use stability::render_stability;
pub use terminal::{render_report, render_step, uncertified_premises_text, verdict_counts};
