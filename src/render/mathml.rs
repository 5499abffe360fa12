//! MathML Core for expressions and relations, generated from the syntax tree.
//!
//! Equations in the report are typeset from the very trees the checker
//! certified, not from the note's LaTeX, so what a reader sees is what was
//! checked. Symbols appear under their typeset names (`display "σ"`); every
//! piece of text a user wrote is escaped here, because the result is inserted
//! into the page as markup. Quotients become `<mfrac>`, powers `<msup>`,
//! square roots `<msqrt>`; parentheses are added only where precedence needs
//! them.

use crate::syntax::ast::{Expr, ExprKind, Func, RelOp, Relation};
use rug::Rational;
use std::collections::HashMap;

/// Escape text for HTML/XML content and attributes.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Typesets expressions with a table of display names.
pub struct MathMl<'a> {
    names: &'a HashMap<String, String>,
}

fn precedence(e: &Expr) -> u8 {
    match &e.kind {
        ExprKind::Add(..) | ExprKind::Sub(..) => 1,
        ExprKind::Mul(..) => 2,
        ExprKind::Neg(_) => 3,
        ExprKind::Number(q) if *q < 0 => 3,
        // A typeset fraction is a self-contained box.
        ExprKind::Div(..) => 5,
        ExprKind::Number(q) if *q.denom() != 1 => 5,
        ExprKind::Pow(..) => 4,
        _ => 5,
    }
}

fn mo(op: &str) -> String {
    format!("<mo>{op}</mo>")
}

fn number(q: &Rational) -> String {
    if *q.denom() == 1 {
        if *q < 0 {
            return format!(
                "<mrow><mo>−</mo><mn>{}</mn></mrow>",
                q.numer().clone().abs()
            );
        }
        return format!("<mn>{}</mn>", q.numer());
    }
    let num = q.numer().clone().abs();
    let frac = format!("<mfrac><mn>{num}</mn><mn>{}</mn></mfrac>", q.denom());
    if *q < 0 {
        format!("<mrow><mo>−</mo>{frac}</mrow>")
    } else {
        frac
    }
}

impl<'a> MathMl<'a> {
    /// A typesetter using `names` (symbol name → typeset name) for symbols.
    pub fn new(names: &'a HashMap<String, String>) -> Self {
        MathMl { names }
    }

    fn symbol(&self, s: &str) -> String {
        let shown = self.names.get(s).map_or(s, String::as_str);
        let variant = if shown.chars().count() > 1 {
            // Multi-letter names (Δt, ∂p/∂n) stay upright-free but grouped.
            " mathvariant=\"italic\""
        } else {
            ""
        };
        format!("<mi{variant}>{}</mi>", escape(shown))
    }

    fn wrap(&self, e: &Expr, min: u8) -> String {
        let inner = self.expr(e);
        if precedence(e) < min {
            format!("<mrow><mo>(</mo>{inner}<mo>)</mo></mrow>")
        } else {
            inner
        }
    }

    /// An expression as a MathML fragment (without the `<math>` element).
    pub fn expr(&self, e: &Expr) -> String {
        match &e.kind {
            ExprKind::Number(q) => number(q),
            ExprKind::Symbol(s) => self.symbol(s),
            ExprKind::Neg(a) => format!("<mrow>{}{}</mrow>", mo("−"), self.wrap(a, 3)),
            ExprKind::Add(a, b) => {
                format!(
                    "<mrow>{}{}{}</mrow>",
                    self.wrap(a, 1),
                    mo("+"),
                    self.wrap(b, 2)
                )
            }
            ExprKind::Sub(a, b) => {
                format!(
                    "<mrow>{}{}{}</mrow>",
                    self.wrap(a, 1),
                    mo("−"),
                    self.wrap(b, 2)
                )
            }
            ExprKind::Mul(a, b) => {
                // A product with a number on the right, or two numbers, needs a
                // visible dot; otherwise juxtaposition, with a thin separator.
                let visible = matches!(b.kind, ExprKind::Number(_))
                    || matches!(
                        (&a.kind, &b.kind),
                        (ExprKind::Number(_), ExprKind::Number(_))
                    );
                let op = if visible { "·" } else { "\u{2062}" };
                format!(
                    "<mrow>{}{}{}</mrow>",
                    self.wrap(a, 2),
                    mo(op),
                    self.wrap(b, 3)
                )
            }
            ExprKind::Div(a, b) => {
                format!("<mfrac>{}{}</mfrac>", self.as_row(a), self.as_row(b))
            }
            ExprKind::Pow(a, n) => {
                let exponent = if n.value < 0 {
                    format!("<mrow><mo>−</mo><mn>{}</mn></mrow>", -n.value)
                } else {
                    format!("<mn>{}</mn>", n.value)
                };
                format!("<msup>{}{}</msup>", self.wrap(a, 5), exponent)
            }
            ExprKind::Call(f, a) => match f.value {
                Func::Sqrt => format!("<msqrt>{}</msqrt>", self.expr(a)),
                Func::Abs => format!(
                    "<mrow><mo fence=\"true\">|</mo>{}<mo fence=\"true\">|</mo></mrow>",
                    self.expr(a)
                ),
            },
        }
    }

    fn as_row(&self, e: &Expr) -> String {
        let inner = self.expr(e);
        if inner.starts_with("<mrow>") {
            inner
        } else {
            format!("<mrow>{inner}</mrow>")
        }
    }

    /// A relation as a complete `<math display="block">` element.
    pub fn relation(&self, r: &Relation) -> String {
        let op = match r.op.value {
            RelOp::Eq => "=",
            RelOp::Lt => "&lt;",
            RelOp::Le => "≤",
            RelOp::Gt => "&gt;",
            RelOp::Ge => "≥",
            RelOp::Ne => "≠",
        };
        format!(
            "<math display=\"block\"><mrow>{}{}{}</mrow></math>",
            self.expr(&r.lhs),
            mo(op),
            self.expr(&r.rhs)
        )
    }

    /// An expression as a complete inline `<math>` element.
    pub fn inline(&self, e: &Expr) -> String {
        format!("<math>{}</math>", self.expr(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_relation(src: &str) -> Relation {
        let full = format!(
            "symbol x \"a <b>\" display \"<x>\" sign real dim 1\nsymbol y \"y\" display \"σ\" sign positive dim 1\n\
             step 1 {src} given\n"
        );
        let d = crate::syntax::parse(&full).expect("parses");
        d.steps[0].relation.clone()
    }

    fn names() -> HashMap<String, String> {
        HashMap::from([
            ("x".to_string(), "<x>".to_string()),
            ("y".to_string(), "σ".to_string()),
        ])
    }

    #[test]
    fn fractions_powers_roots() {
        let names = names();
        let m = MathMl::new(&names);
        let r = first_relation("y = sqrt(x^2 + 1)/(2*y)");
        let html = m.relation(&r);
        assert!(html.contains("<mfrac>"));
        assert!(html.contains("<msqrt>"));
        assert!(html.contains("<msup><mi mathvariant=\"italic\">&lt;x&gt;</mi><mn>2</mn></msup>"));
        assert!(html.contains("<mi>σ</mi>"));
        assert!(!html.contains("<x>"), "user text must be escaped: {html}");
    }

    #[test]
    fn parentheses_only_where_needed() {
        let names = names();
        let m = MathMl::new(&names);
        let with = m.relation(&first_relation("y = (x + 1)*y"));
        assert!(with.contains("<mo>(</mo>"));
        let without = m.relation(&first_relation("y = x*y + 1"));
        assert!(!without.contains("<mo>(</mo>"));
        let rel = m.relation(&first_relation("y < x"));
        assert!(rel.contains("&lt;"));
    }
}
