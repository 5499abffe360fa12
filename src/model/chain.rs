//! The stability analysis as a derivation of its own, certified by the
//! same checker as the note.
//!
//! The planned reductions ([`super::reduce`]), the derivation's result and
//! the limits of both are written out as a derivation file — the symbols
//! and assumptions of the original, then the steps — parsed, and checked
//! with [`crate::check::check`]. So every step of a stability bound gets
//! the note's layers: exact verdict with certificate, side conditions,
//! dimensions, the 256-bit numeric cross-check, and unstated conditions.
//! The text is kept in the report, so a reader can run `dtcheck verify` on
//! it.

use crate::check::{check, Options, Report};
use crate::syntax::ast::{Constant, Derivation, Domain, SignClass, SymbolDecl};

fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn domain(d: &Domain) -> String {
    let sign = match d.sign {
        SignClass::Positive => "positive",
        SignClass::Nonnegative => "nonnegative",
        SignClass::Negative => "negative",
        SignClass::Nonpositive => "nonpositive",
        SignClass::Nonzero => "nonzero",
        SignClass::Real => "real",
    };
    if d.integer {
        format!("{sign} integer")
    } else {
        sign.to_string()
    }
}

fn symbol(s: &SymbolDecl) -> String {
    let mut out = format!("symbol {} {}\n   ", s.name.value, quoted(&s.meaning.value));
    if let Some(d) = &s.display {
        out.push_str(&format!(" display {}", quoted(&d.value)));
    }
    out.push_str(&format!(" sign {}", domain(&s.domain.value)));
    if let Some(st) = &s.stated {
        out.push_str(&format!(" stated {}", domain(&st.value)));
    }
    if s.dimension.is_empty() {
        out.push_str(" dim 1");
    } else {
        out.push_str(" dim");
        for f in &s.dimension {
            if f.exponent == 1 {
                out.push_str(&format!(" {}", f.unit));
            } else {
                out.push_str(&format!(" {}^{}", f.unit, f.exponent));
            }
        }
    }
    if let Some(c) = &s.constant {
        match c.value {
            Constant::Pi => out.push_str(" constant pi"),
        }
    }
    out.push('\n');
    out
}

/// The symbols and assumptions of `derivation`, as derivation text.
pub fn preamble(derivation: &Derivation, title: &str) -> String {
    let mut out = format!("title {}\n\n", quoted(title));
    for s in &derivation.symbols {
        out.push_str(&symbol(s));
    }
    for a in &derivation.assumptions {
        out.push_str(&format!(
            "assume {} {}\n",
            quoted(&a.name.value),
            a.relation
        ));
    }
    out
}

/// Parse and check a generated derivation; `Err` carries the parser's
/// messages (a bug in the generator, reported rather than hidden).
pub fn certify(text: &str, options: &Options) -> Result<Report, String> {
    let derivation = crate::syntax::parse(text).map_err(|diags| {
        diags
            .iter()
            .map(|d| d.message.clone())
            .collect::<Vec<_>>()
            .join("; ")
    })?;
    Ok(check(&derivation, options))
}
