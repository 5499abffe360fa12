//! Diagnostics: what went wrong in a derivation file, where, and how to fix it.
//!
//! A [`Diagnostic`] is plain data. Rendering it for a terminal (with the
//! offending text underlined) lives in `crate::render`, so the parser and the
//! checker never format output themselves.

use super::span::Span;
use serde::Serialize;

/// How serious a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The file cannot be used as it is.
    Error,
    /// The file can be used, but something looks wrong.
    Warning,
}

/// One message about a place in a derivation file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// A short stable identifier of the failure mode, e.g. `unknown-symbol`.
    pub code: &'static str,
    /// What is wrong, in one sentence.
    pub message: String,
    /// The primary place, underlined when rendered.
    pub span: Span,
    /// A short label under the primary underline (what was expected, found).
    pub label: String,
    /// Further places worth showing, each with its own label.
    pub related: Vec<(Span, String)>,
    /// How to fix it.
    pub hints: Vec<String>,
}

impl Diagnostic {
    /// An error with `code` and `message` at `span`.
    pub fn error(code: &'static str, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            span,
            label: String::new(),
            related: Vec::new(),
            hints: Vec::new(),
        }
    }

    /// Set the label shown under the primary underline.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Add a hint saying how to fix the problem.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hints.push(hint.into());
        self
    }

    /// Point at a further place in the file.
    pub fn with_related(mut self, span: Span, label: impl Into<String>) -> Self {
        self.related.push((span, label.into()));
        self
    }
}
