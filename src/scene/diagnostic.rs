//! Scene errors for people: `file:line:column: message`, the source line
//! with the offending value underlined, and the hint.

use super::error::SceneError;
use std::fmt::Write;

/// 1-based line and column (in characters) of byte `offset` in `source`.
pub fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = &source[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, source[line_start..offset].chars().count() + 1)
}

/// Renders every error of one file.
pub fn render_errors(file_name: &str, source: &str, errors: &[SceneError]) -> String {
    let mut out = String::new();
    for e in errors {
        match &e.span {
            Some(span) => {
                let (line, column) = line_column(source, span.start);
                let _ = writeln!(out, "error: {file_name}:{line}:{column}: {e}");
                let text = source.lines().nth(line - 1).unwrap_or("");
                let gutter = line.to_string();
                let pad = " ".repeat(gutter.len());
                let end = span.end.min(source.len());
                // Underline to the end of the span or of the line, whichever is first.
                let width = source[span.start..end]
                    .lines()
                    .next()
                    .map_or(1, |s| s.chars().count().max(1));
                let _ = writeln!(out, "{pad} |");
                let _ = writeln!(out, "{gutter} | {text}");
                let _ = writeln!(
                    out,
                    "{pad} | {}{}",
                    " ".repeat(column - 1),
                    "^".repeat(width)
                );
            }
            None => {
                let _ = writeln!(out, "error: {file_name}: {e}");
            }
        }
        if let Some(hint) = e.hint() {
            let _ = writeln!(out, "  = hint: {hint}");
        }
    }
    // The quoted line and the messages come from the file: make them safe
    // to print (byte for byte, so the columns above stay right).
    crate::render::printable(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_count_from_one() {
        let s = "ab\ncdé\nf";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 3), (2, 1));
        assert_eq!(line_column(s, 8), (3, 1));
        assert_eq!(line_column(s, 7), (2, 4));
    }
}
