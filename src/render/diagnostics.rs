//! Diagnostics rendered with `codespan-reporting`: the offending text
//! underlined, its label, related places and `= help:` hints.
//!
//! Rendering is kept apart from [`Diagnostic`] so that the parser and the
//! checker produce plain data and never format output themselves.

use super::printable;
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
    // What a file holds reaches the terminal only through `printable`; it
    // keeps byte offsets, so the spans stay right.
    let (file_name, source) = (&*printable(file_name), &*printable(source));
    let safe: Vec<Diagnostic> = diags.iter().map(printable_diagnostic).collect();
    let diags = &safe[..];
    let file = SimpleFile::new(file_name, source);
    let config = Config::default();
    let mut out = String::new();
    for diag in diags {
        if touches_long_line(source, diag) {
            out.push_str(&render_compact(file_name, source, diag));
            continue;
        }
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

/// `diag` with its texts (which may quote the file) made printable.
fn printable_diagnostic(diag: &Diagnostic) -> Diagnostic {
    let mut safe = diag.clone();
    safe.message = printable(&diag.message).into_owned();
    safe.label = printable(&diag.label).into_owned();
    for (_, label) in &mut safe.related {
        *label = printable(label).into_owned();
    }
    for hint in &mut safe.hints {
        *hint = printable(hint).into_owned();
    }
    safe
}

/// Source lines longer than this are not quoted (a generated file may have
/// a line of a megabyte, and each diagnostic would repeat it).
const MAX_QUOTED_LINE: usize = 1000;

/// Whether a place the diagnostic shows lies on a line too long to quote.
fn touches_long_line(source: &str, diag: &Diagnostic) -> bool {
    let spans = std::iter::once(diag.span).chain(diag.related.iter().map(|(s, _)| *s));
    spans.into_iter().any(|span| {
        let range = clamp(source, span);
        let start = source[..range.start].rfind('\n').map_or(0, |i| i + 1);
        let end = source[range.end..]
            .find('\n')
            .map_or(source.len(), |i| range.end + i);
        end - start > MAX_QUOTED_LINE
    })
}

/// The diagnostic without quoted source: header, location, label, hints.
fn render_compact(file_name: &str, source: &str, diag: &Diagnostic) -> String {
    let (line, column) = line_column(source, diag.span.start);
    let severity = match diag.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let mut out = String::new();
    let _ = writeln!(out, "{severity}[{}]: {}", diag.code, diag.message);
    let _ = writeln!(
        out,
        "  ┌─ {file_name}:{line}:{column} (line too long to show)"
    );
    if !diag.label.is_empty() {
        let _ = writeln!(out, "  = {}", diag.label);
    }
    for (span, label) in &diag.related {
        let (line, column) = line_column(source, span.start);
        let _ = writeln!(out, "  = {file_name}:{line}:{column}: {label}");
    }
    for hint in &diag.hints {
        let _ = writeln!(out, "  = help: {hint}");
    }
    out.push('\n');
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
    fn long_lines_are_not_quoted() {
        let source = format!("step 1 {}§", "x".repeat(2000));
        let diag = Diagnostic::error("unknown-character", Span::new(2007, 2009), "unexpected")
            .with_label("here")
            .with_hint("remove it");
        let text = render_diagnostics("f.deriv", &source, &[diag], false);
        assert_eq!(
            text,
            "error[unknown-character]: unexpected\n  ┌─ f.deriv:1:2008 (line too long to show)\n  = here\n  = help: remove it\n\n"
        );
    }

    #[test]
    fn out_of_range_spans_do_not_fail() {
        let diag = Diagnostic::error("x", Span::new(100, 200), "m");
        let text = render_diagnostics("f", "aé", &[diag], false);
        assert!(text.contains("error[x]"));
    }
}
