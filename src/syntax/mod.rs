//! Reading derivation files: lexer, parser, name resolution, diagnostics.
//!
//! [`parse`] is the one entry point: it turns a file's text into a
//! [`Derivation`](ast::Derivation) whose names all resolve, or into the list
//! of everything wrong with it. It never stops at the first error, never
//! panics, and bounds its recursion whatever the input.
//!
//! A derivation file is a sequence of statements (the full grammar is in the
//! parser's module documentation; the format is explained for authors in
//! `derivation/README.md`):
//!
//! ```text
//! title  "…"
//! symbol NAME "meaning" sign DOMAIN dim UNITS [display "…"] [stated DOMAIN] [constant pi]
//! assume "name" RELATION
//! step   ID ["title"] RELATION (given ["reason"] | [from ID, …] by RULE)
//! limit  "name" (lhs|rhs) of ID as X -> (0|inf): EXPR [order N]
//! ```
//!
//! where a relation is `EXPR OP EXPR` with `OP` one of `= < <= > >= !=` (or
//! `≤ ≥ ≠`), and
//! expressions are built from numbers, symbols, `+ - * / ^`, `sqrt(…)`,
//! `abs(…)` and parentheses.
//!
//! ```
//! let derivation = dtcheck::syntax::parse(
//!     "symbol x \"a length\" sign positive dim m\n\
//!      step 1 x^2 >= 0 by identity\n",
//! )
//! .expect("parses");
//! assert_eq!(derivation.steps[0].id.value, "1");
//! ```

pub mod ast;
pub mod diagnostic;
pub mod display;
pub mod scheme;
pub mod span;

mod lexer;
mod parser;
mod quantifier;
mod resolve;

use diagnostic::Diagnostic;
use span::Span;

/// Largest source text accepted, in bytes (256 KiB): with the work limits
/// of the checker ([`crate::check::setup::TOTAL_WORK`]) this bounds what a
/// check of any file costs (about 1 s and 200 MB at most).
pub const MAX_SOURCE_LEN: usize = 256 << 10;

/// Parse a derivation file and resolve its names.
///
/// Returns the syntax tree when the file is free of errors, and otherwise
/// every error found, in source order.
pub fn parse(source: &str) -> Result<ast::Derivation, Vec<Diagnostic>> {
    if source.len() > MAX_SOURCE_LEN {
        return Err(vec![Diagnostic::error(
            "file-too-large",
            Span::new(0, 0),
            format!(
                "the file is {} bytes long; at most {MAX_SOURCE_LEN} bytes are accepted",
                source.len()
            ),
        )
        .with_label("file starts here")
        .with_hint("split the derivation into several files")]);
    }
    let parsed = parser::parse_source(source);
    // After too many errors the parser stops; names declared in the unread
    // rest would then be reported missing, so resolution is skipped.
    let resolve_errors = if parsed.truncated {
        Vec::new()
    } else {
        let mut errors = resolve::resolve(&parsed);
        errors.extend(scheme::resolve(&parsed.derivation));
        errors
    };
    let parser::Parsed {
        derivation,
        mut errors,
        truncated: parsed_truncated,
        ..
    } = parsed;
    errors.extend(resolve_errors);
    if errors.is_empty() {
        Ok(derivation)
    } else {
        errors.sort_by_key(|d| d.span.start);
        if parsed_truncated || errors.len() > lexer::MAX_ERRORS {
            errors.truncate(lexer::MAX_ERRORS);
            let end = errors.last().map_or(0, |d| d.span.end);
            errors.push(
                Diagnostic::error(
                    "too-many-errors",
                    Span::new(end, end),
                    format!("stopped after {} errors", lexer::MAX_ERRORS),
                )
                .with_label("checking stopped here")
                .with_hint("fix the errors above and run again"),
            );
        }
        Err(errors)
    }
}

#[cfg(test)]
mod tests;
