//! Diagnostics rendered with `codespan-reporting`: the offending text
//! underlined, its label, related places and `= help:` hints.
//!
//! Rendering is kept apart from [`Diagnostic`] so that the parser and the
//! checker produce plain data and never format output themselves.

use crate::syntax::diagnostic::{Diagnostic, Severity};
use crate::syntax::span::{line_column, Span};
use codespan_reporting::diagnostic::{Diagnostic as Report, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, termcolor::Ansi, Config};
use std::fmt::Write as _;

/// Render `diags` about `source` (read from `file_name`) as text: plain, or
/// with ANSI colours when `color` is set.
///
/// Each diagnostic shows `file:line:column`, the source line with the
/// primary place underlined and labelled, the related places, and each hint
/// as `= help: …`. Diagnostics are separated by a blank line.
pub fn render_diagnostics(
    file_name: &str,
    source: &str,
    diags: &[Diagnostic],
    color: bool,
) -> String {
    let file = SimpleFile::new(file_name, source);
    let config = Config::default();
    let mut out = String::new();
    for diag in diags {
        let report = to_report(source, diag);
        let rendered = if color {
            let mut ansi = Ansi::new(Vec::new());
            term::emit_to_write_style(&mut ansi, &config, &file, &report)
                .ok()
                .and_then(|()| String::from_utf8(ansi.into_inner()).ok())
        } else {
            term::emit_into_string(&config, &file, &report).ok()
        };
        match rendered {
            Some(text) => out.push_str(&text),
            // Only reachable with a span outside the file, which to_report
            // clamps away; fall back to the one-line form all the same.
            None => {
                out.push_str(&render_diagnostic_line(file_name, source, diag));
                out.push('\n');
            }
        }
    }
    out
}

/// One line: `file:line:col: error[code]: message`.
pub fn render_diagnostic_line(file_name: &str, source: &str, diag: &Diagnostic) -> String {
    let (line, column) = line_column(source, diag.span.start);
    let severity = match diag.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let mut out = String::new();
    let _ = write!(
        out,
        "{file_name}:{line}:{column}: {severity}[{}]: {}",
        diag.code, diag.message
    );
    out
}

fn to_report(source: &str, diag: &Diagnostic) -> Report<()> {
    let report = match diag.severity {
        Severity::Error => Report::error(),
        Severity::Warning => Report::warning(),
    };
    let mut labels = vec![Label::primary((), clamp(source, diag.span)).with_message(&diag.label)];
    labels.extend(
        diag.related
            .iter()
            .map(|(span, label)| Label::secondary((), clamp(source, *span)).with_message(label)),
    );
    report
        .with_code(diag.code)
        .with_message(&diag.message)
        .with_labels(labels)
        .with_notes(diag.hints.iter().map(|h| format!("help: {h}")).collect())
}

/// `span` as a range inside `source` on character boundaries.
fn clamp(source: &str, span: Span) -> std::ops::Range<usize> {
    let floor = |mut i: usize| {
        i = i.min(source.len());
        while !source.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let start = floor(span.start);
    let end = floor(span.end).max(start);
    start..end
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_rendering_shows_place_label_and_help() {
        let source = "step 1 a = b *\n";
        let diag = Diagnostic::error(
            "unexpected-token",
            Span::new(13, 14),
            "expected an expression",
        )
        .with_label("here")
        .with_related(Span::new(5, 6), "in this step")
        .with_hint("add a factor");
        let text = render_diagnostics("x.deriv", source, std::slice::from_ref(&diag), false);
        assert!(
            text.contains("error[unexpected-token]: expected an expression"),
            "{text}"
        );
        assert!(text.contains("x.deriv:1:14"), "{text}");
        assert!(text.contains("= help: add a factor"), "{text}");
        assert!(text.contains("in this step"), "{text}");
        assert!(!text.contains('\u{1b}'));
        let colored = render_diagnostics("x.deriv", source, std::slice::from_ref(&diag), true);
        assert!(colored.contains('\u{1b}'));
        assert_eq!(
            render_diagnostic_line("x.deriv", source, &diag),
            "x.deriv:1:14: error[unexpected-token]: expected an expression"
        );
    }

    #[test]
    fn out_of_range_spans_do_not_fail() {
        let diag = Diagnostic::error("x", Span::new(100, 200), "m");
        let text = render_diagnostics("f", "aé", &[diag], false);
        assert!(text.contains("error[x]"));
    }
}
