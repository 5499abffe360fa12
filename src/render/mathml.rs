//! MathML Core for expressions and relations, generated from the syntax tree.
//!
//! Equations in the report are typeset from the very trees the checker
//! certified, not from the note's LaTeX, so what a reader sees is what was
//! checked. The tree is first regrouped for display ([`Node`]: one fraction
//! per chain of products and quotients, its number in front, signs folded
//! into the sums), then written as MathML: quotients become `<mfrac>`,
//! powers `<msup>` with their base in parentheses unless it is a single
//! symbol or number, square roots `<msqrt>`.
//!
//! Symbols appear under their typeset names (`display "σ"`), typeset the
//! way TeX would: one letter italic, capital Greek upright, an operator
//! prefix upright before an italic letter (`Δt` is upright Δ, italic t), a
//! name with a slash as a fraction (`∂p/∂n`), a name with an underscore
//! with a subscript, any other multi-letter name upright.
//!
//! Every formula carries its plain-text form as `alttext` (what a screen
//! reader or a copy gets); display formulas also carry a TeX annotation. A
//! display relation wider than [`LINE_EM`] is set on several lines, broken
//! before a `+` or `−` of its longer side. Every piece of text a user wrote
//! is escaped here, because the result is inserted into the page as markup.

use super::layout::{text_width, width, Node, Sign};
use super::tex::Tex;
use crate::syntax::ast::{Expr, RelOp, Relation};
use rug::Integer;
use std::collections::HashMap;

/// The widest a display formula may be on one line, in em of its font:
/// the text column of an A4 page (about 16.5 cm) at the formulas' size.
pub const LINE_EM: f64 = 30.0;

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

/// A relation operator: MathML text, plain text, TeX.
pub fn relation_operator(op: RelOp) -> (&'static str, &'static str, &'static str) {
    match op {
        RelOp::Eq => ("=", "=", "="),
        RelOp::Lt => ("&lt;", "<", "<"),
        RelOp::Le => ("≤", "<=", "\\le"),
        RelOp::Gt => ("&gt;", ">", ">"),
        RelOp::Ge => ("≥", ">=", "\\ge"),
        RelOp::Ne => ("≠", "!=", "\\ne"),
        RelOp::Approx => ("≈", "~=", "\\approx"),
    }
}

/// Typesets expressions with a table of display names.
pub struct MathMl<'a> {
    names: &'a HashMap<String, String>,
}

fn mo(op: &str) -> String {
    format!("<mo>{op}</mo>")
}

const INVISIBLE_TIMES: &str = "<mo>\u{2062}</mo>";

/// `(inner)`: parentheses that grow with a tall content (a fraction, a
/// root over a fraction), and keep the text size around a flat one, as
/// TeX's `\left(` and `(`.
fn parenthesised(inner: &str, tall: bool) -> String {
    if tall {
        format!("<mrow><mo>(</mo>{inner}<mo>)</mo></mrow>")
    } else {
        format!("<mrow><mo stretchy=\"false\">(</mo>{inner}<mo stretchy=\"false\">)</mo></mrow>")
    }
}

/// A thin space between two fractions side by side, whose bars would
/// otherwise touch.
const BETWEEN_FRACTIONS: &str = "<mspace width=\"0.17em\"/>";

fn row(items: &[String]) -> String {
    if items.len() == 1 {
        items[0].clone()
    } else {
        format!("<mrow>{}</mrow>", items.concat())
    }
}

/// A number as written, `1.5e-3` as 1.5 × 10⁻³, with a true minus sign.
fn written_number(w: &str) -> String {
    let minus = |s: &str| -> String {
        match s.strip_prefix('-') {
            Some(d) => format!("<mrow><mo>−</mo><mn>{}</mn></mrow>", escape(d)),
            None => format!("<mn>{}</mn>", escape(s.strip_prefix('+').unwrap_or(s))),
        }
    };
    match w.split_once(['e', 'E']) {
        Some((mantissa, exponent)) => format!(
            "<mrow>{}<mo>×</mo><msup><mn>10</mn>{}</msup></mrow>",
            minus(mantissa),
            minus(exponent)
        ),
        None => minus(w),
    }
}

/// Whether `c` is a letter a TeX author would set upright in a name: the
/// capital Greek letters.
fn upright_letter(c: char) -> bool {
    ('\u{391}'..='\u{3A9}').contains(&c)
}

/// An operator written before a variable inside one name (`Δt`, `∂p`, `∇u`).
fn prefix_operator(c: char) -> bool {
    matches!(c, 'Δ' | '∂' | '∇' | 'δ')
}

/// One token of a symbol's name (no slash, no underscore).
fn name_token(text: &str) -> String {
    let mut chars = text.chars();
    let (Some(first), rest) = (chars.next(), chars.as_str()) else {
        return "<mi></mi>".into();
    };
    if rest.is_empty() {
        return if upright_letter(first) {
            format!("<mi mathvariant=\"normal\">{}</mi>", escape(text))
        } else {
            format!("<mi>{}</mi>", escape(text))
        };
    }
    if prefix_operator(first) && rest.chars().all(char::is_alphanumeric) {
        let operator = if first == '∂' {
            // ∂ is slanted in TeX, like the variable after it.
            "<mi>∂</mi>".to_string()
        } else {
            format!("<mi mathvariant=\"normal\">{first}</mi>")
        };
        return format!("<mrow>{operator}{}</mrow>", name_token(rest));
    }
    // A multi-letter name is upright, as MathML sets it by default.
    format!("<mi>{}</mi>", escape(text))
}

/// A symbol's typeset name as MathML.
pub fn symbol_markup(shown: &str) -> String {
    if let Some((above, below)) = shown.split_once('/') {
        if !above.is_empty() && !below.is_empty() {
            return format!(
                "<mfrac>{}{}</mfrac>",
                symbol_markup(above),
                symbol_markup(below)
            );
        }
    }
    if let Some((base, sub)) = shown.split_once('_') {
        if !base.is_empty() && !sub.is_empty() {
            return format!("<msub>{}{}</msub>", name_token(base), name_token(sub));
        }
    }
    name_token(shown)
}

impl<'a> MathMl<'a> {
    /// A typesetter using `names` (symbol name → typeset name) for symbols.
    pub fn new(names: &'a HashMap<String, String>) -> Self {
        MathMl { names }
    }

    /// The typeset name of a symbol.
    pub fn shown<'s>(&'s self, name: &'s str) -> &'s str {
        self.names.get(name).map_or(name, String::as_str)
    }

    fn is_fraction_symbol(&self, n: &Node) -> bool {
        matches!(n, Node::Symbol(s) if self.shown(s).contains('/'))
    }

    /// Whether `n` is taller than a line of text: it has a fraction in it.
    fn is_tall(&self, n: &Node) -> bool {
        match n {
            Node::Product {
                denom,
                above,
                below,
                ..
            } => !below.is_empty() || *denom != 1 || above.iter().any(|f| self.is_tall(f)),
            Node::Symbol(_) => self.is_fraction_symbol(n),
            Node::Sum(terms) => terms.iter().any(|(_, t)| self.is_tall(t)),
            Node::Power(a, _)
            | Node::FractionalPower(a, ..)
            | Node::Function(_, a)
            | Node::Sqrt(a)
            | Node::Abs(a)
            | Node::BigO(a) => self.is_tall(a),
            Node::Integer(_) | Node::Written(_) | Node::Ellipsis => false,
        }
    }

    /// `n` in parentheses of the right size.
    fn parenthesised(&self, n: &Node) -> String {
        parenthesised(&self.node(n), self.is_tall(n))
    }

    /// The estimated width of `n` in em.
    pub fn width(&self, n: &Node) -> f64 {
        width(n, &|s: &str| text_width(self.shown(s)))
    }

    /// A displayed node as a MathML fragment.
    pub fn node(&self, n: &Node) -> String {
        match n {
            Node::Integer(i) => format!("<mn>{i}</mn>"),
            Node::Written(w) => written_number(w),
            Node::Symbol(s) => symbol_markup(self.shown(s)),
            Node::Ellipsis => "<mi>…</mi>".into(),
            Node::Sum(terms) => {
                let mut items = Vec::new();
                for (i, (sign, term)) in terms.iter().enumerate() {
                    match (i, sign) {
                        (0, Sign::Plus) => {}
                        (_, Sign::Plus) => items.push(mo("+")),
                        (_, Sign::Minus) => items.push(mo("−")),
                    }
                    items.push(self.term(term));
                }
                row(&items)
            }
            Node::Product {
                sign,
                numer,
                denom,
                above,
                below,
            } => self.product(*sign, numer, denom, above, below),
            Node::Power(base, k) => {
                let exponent = if *k < 0 {
                    format!("<mrow><mo>−</mo><mn>{}</mn></mrow>", k.unsigned_abs())
                } else {
                    format!("<mn>{k}</mn>")
                };
                format!("<msup>{}{exponent}</msup>", self.base(base))
            }
            Node::FractionalPower(base, p, q) => {
                let minus = if *p < 0 { "<mo>−</mo>" } else { "" };
                format!(
                    "<msup>{}<mrow>{minus}<mn>{}</mn><mo>/</mo><mn>{q}</mn></mrow></msup>",
                    self.base(base),
                    p.unsigned_abs()
                )
            }
            Node::Function(name, a) => format!(
                "<mrow><mi>{name}</mi><mo>&#x2061;</mo>{}</mrow>",
                parenthesised(&self.node(a), self.is_tall(a))
            ),
            Node::Sqrt(a) => format!("<msqrt>{}</msqrt>", self.node(a)),
            Node::Abs(a) => {
                let stretch = if self.is_tall(a) {
                    ""
                } else {
                    " stretchy=\"false\""
                };
                format!(
                    "<mrow><mo fence=\"true\" form=\"prefix\"{stretch}>|</mo>{}<mo fence=\"true\" form=\"postfix\"{stretch}>|</mo></mrow>",
                    self.node(a)
                )
            }
            Node::BigO(a) => format!("<mrow><mi>O</mi>{}</mrow>", self.parenthesised(a)),
        }
    }

    /// A term of a sum: a nested sum keeps its parentheses.
    fn term(&self, n: &Node) -> String {
        if matches!(n, Node::Sum(_)) {
            self.parenthesised(n)
        } else {
            self.node(n)
        }
    }

    /// The base of a power: parenthesised unless it is one symbol, a
    /// number, a root or an absolute value.
    fn base(&self, n: &Node) -> String {
        let bare = match n {
            Node::Integer(_) | Node::Sqrt(_) | Node::Abs(_) => true,
            Node::Written(w) => !w.contains(['e', 'E', '-']),
            Node::Symbol(_) => !self.is_fraction_symbol(n),
            _ => false,
        };
        if bare {
            self.node(n)
        } else {
            self.parenthesised(n)
        }
    }

    /// Factors side by side, with a number in front when it is not 1.
    fn factors(&self, coefficient: &Integer, factors: &[&Node]) -> String {
        let mut items = Vec::new();
        let mut last_is_number = false;
        if *coefficient != 1 || factors.is_empty() {
            items.push(format!("<mn>{coefficient}</mn>"));
            last_is_number = true;
        }
        let alone = factors.len() == 1 && items.is_empty();
        for f in factors {
            let starts_with_number = match f {
                Node::Integer(_) | Node::Written(_) => true,
                Node::Power(b, _) => matches!(**b, Node::Integer(_)),
                _ => false,
            };
            if !items.is_empty() {
                // Two numbers side by side need a visible dot.
                items.push(if last_is_number && starts_with_number {
                    mo("·")
                } else {
                    INVISIBLE_TIMES.to_string()
                });
            }
            items.push(if matches!(f, Node::Sum(_)) && !alone {
                self.parenthesised(f)
            } else {
                self.node(f)
            });
            last_is_number = matches!(f, Node::Integer(_) | Node::Written(_));
        }
        row(&items)
    }

    fn product(
        &self,
        sign: Sign,
        numer: &Integer,
        denom: &Integer,
        above: &[Node],
        below: &[Node],
    ) -> String {
        let fraction = !below.is_empty() || *denom != 1;
        // Above the bar only what is flat: a symbol that is itself a
        // fraction (∂p/∂n), or a tall factor beside flat ones ((x + √y)·ab/c),
        // follows the fraction instead, as a factor of its own.
        let flat_above = above.iter().any(|f| !self.is_tall(f));
        let beside_bar =
            |f: &Node| fraction && (self.is_fraction_symbol(f) || (flat_above && self.is_tall(f)));
        let (after, inside): (Vec<&Node>, Vec<&Node>) = above.iter().partition(|f| beside_bar(f));
        let mut items = Vec::new();
        if sign == Sign::Minus {
            items.push(mo("−"));
        }
        if fraction {
            let below: Vec<&Node> = below.iter().collect();
            items.push(format!(
                "<mfrac>{}{}</mfrac>",
                self.factors(numer, &inside),
                self.factors(denom, &below)
            ));
        } else {
            items.push(self.factors(numer, &inside));
        }
        for f in after {
            items.push(INVISIBLE_TIMES.to_string());
            items.push(BETWEEN_FRACTIONS.to_string());
            items.push(self.factor_beside(f));
        }
        row(&items)
    }

    /// A factor standing beside a fraction: a sum keeps its parentheses.
    fn factor_beside(&self, f: &Node) -> String {
        if matches!(f, Node::Sum(_)) {
            self.parenthesised(f)
        } else {
            self.node(f)
        }
    }

    /// An expression as a MathML fragment (without the `<math>` element).
    pub fn expr(&self, e: &Expr) -> String {
        self.node(&Node::of(e))
    }

    /// A relation as a complete `<math display="block">` element, on
    /// several lines when it is wider than [`LINE_EM`].
    pub fn relation(&self, r: &Relation) -> String {
        let (op, ascii_op, tex_op) = relation_operator(r.op.value);
        let lhs = Node::of(&r.lhs);
        let rhs = Node::of(&r.rhs);
        let ascii = format!("{} {ascii_op} {}", r.lhs, r.rhs);
        let tex = Tex::new(self.names);
        let tex_text = format!("{} {tex_op} {}", tex.node(&lhs), tex.node(&rhs));
        let body = self.lines(&lhs, op, &rhs);
        format!(
            "<math display=\"block\" alttext=\"{}\"><semantics>{body}<annotation encoding=\"application/x-tex\">{}</annotation></semantics></math>",
            escape(&ascii),
            escape(&tex_text)
        )
    }

    /// `lhs op rhs` (`op` as MathML text) as a display formula with only its
    /// plain text as annotation.
    pub fn display_relation(&self, lhs: &Node, op: &str, rhs: &Node, ascii: &str) -> String {
        format!(
            "<math display=\"block\" alttext=\"{}\">{}</math>",
            escape(ascii),
            self.lines(lhs, op, rhs)
        )
    }

    /// `lhs op rhs` on one line, or broken before the terms of its longer
    /// side into a left-aligned table of lines.
    fn lines(&self, lhs: &Node, op: &str, rhs: &Node) -> String {
        let (lw, rw) = (self.width(lhs), self.width(rhs));
        let one_line = || {
            format!(
                "<mrow>{}{}{}</mrow>",
                self.node(lhs),
                mo(op),
                self.node(rhs)
            )
        };
        if lw + rw + 1.5 <= LINE_EM {
            return one_line();
        }
        if lw >= rw {
            let tail = format!("{}{}", mo(op), self.node(rhs));
            self.broken(None, lhs, &tail).unwrap_or_else(one_line)
        } else {
            let head = format!("{}{}", self.node(lhs), mo(op));
            self.broken(Some((&head, lw + 1.5)), rhs, "")
                .unwrap_or_else(one_line)
        }
    }

    /// A sum on as many lines as it needs: `head` (markup and width) before
    /// its first term, `tail` after its last; `None` when `n` is no sum.
    fn broken(&self, head: Option<(&str, f64)>, n: &Node, tail: &str) -> Option<String> {
        let Node::Sum(terms) = n else {
            return None;
        };
        if terms.len() < 2 {
            return None;
        }
        // Greedy: as many terms on a line as fit.
        let mut lines: Vec<Vec<String>> = vec![Vec::new()];
        let mut used = 0.0;
        if let Some((markup, w)) = head {
            lines[0].push(markup.to_string());
            used = w;
        }
        let mut terms_on_line = 0;
        for (i, (sign, term)) in terms.iter().enumerate() {
            let w = self.width(term)
                + if i > 0 || *sign == Sign::Minus {
                    1.25
                } else {
                    0.0
                };
            // `+ …` never stands alone on a line.
            let last_ellipsis = matches!(term, Node::Ellipsis);
            if terms_on_line > 0 && used + w > LINE_EM && !last_ellipsis {
                lines.push(Vec::new());
                used = 2.0;
                terms_on_line = 0;
            }
            let line = lines.last_mut().expect("a line");
            match (i, sign) {
                (0, Sign::Plus) => {}
                (_, Sign::Plus) => line.push(mo("+")),
                (_, Sign::Minus) => line.push(mo("−")),
            }
            line.push(self.term(term));
            used += w;
            terms_on_line += 1;
        }
        if lines.len() == 1 {
            return None;
        }
        lines.last_mut().expect("a line").push(tail.to_string());
        let rows: Vec<String> = lines
            .iter()
            .enumerate()
            .map(|(i, items)| {
                let indent = if i == 0 {
                    String::new()
                } else {
                    "<mspace width=\"2em\"/>".to_string()
                };
                format!(
                    "<mtr><mtd style=\"text-align: left\"><mrow>{indent}{}</mrow></mtd></mtr>",
                    items.concat()
                )
            })
            .collect();
        Some(format!(
            "<mtable displaystyle=\"true\">{}</mtable>",
            rows.concat()
        ))
    }

    /// Factors shown side by side with `·` (`(…) · (1 + O(…))`) as a
    /// display formula; one factor that is a long sum is set on several
    /// lines.
    pub fn display_factors(&self, factors: &[Node], ascii: &str) -> String {
        let body = match factors {
            [one] => self.broken(None, one, "").unwrap_or_else(|| self.node(one)),
            _ => {
                let items: Vec<String> = factors.iter().map(|f| self.base(f)).collect();
                format!("<mrow>{}</mrow>", items.join(&mo("·")))
            }
        };
        format!(
            "<math display=\"block\" alttext=\"{}\">{body}</math>",
            escape(ascii)
        )
    }

    /// An expression as a complete inline `<math>` element, its plain text
    /// as `alttext`.
    pub fn inline(&self, e: &Expr) -> String {
        self.inline_node(&Node::of(e), &e.to_string())
    }

    /// A displayed node as a complete inline `<math>` element.
    pub fn inline_node(&self, n: &Node, ascii: &str) -> String {
        format!(
            "<math alttext=\"{}\">{}</math>",
            escape(ascii),
            self.node(n)
        )
    }

    /// An expression as an inline formula in display style: fractions at
    /// full size, for a formula that stands on its own in a sentence.
    pub fn inline_display(&self, e: &Expr) -> String {
        format!(
            "<math displaystyle=\"true\" alttext=\"{}\">{}</math>",
            escape(&e.to_string()),
            self.expr(e)
        )
    }

    /// Nodes joined by relation operators (`a ≠ 0`, `x = y < z`) as one
    /// inline `<math>` element; `ops` are MathML operator texts.
    pub fn inline_chain(&self, nodes: &[Node], ops: &[&str], ascii: &str) -> String {
        let mut items = Vec::new();
        for (i, n) in nodes.iter().enumerate() {
            if i > 0 {
                items.push(mo(ops[i - 1]));
            }
            items.push(self.node(n));
        }
        format!("<math alttext=\"{}\">{}</math>", escape(ascii), row(&items))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_relation(src: &str) -> Relation {
        let full = format!(
            "symbol x \"a <b>\" display \"<x>\" sign real dim 1\nsymbol y \"y\" display \"σ\" sign positive dim 1\n\
             symbol dt \"t\" display \"Δt\" sign positive dim 1\nsymbol g \"g\" display \"∂p/∂n\" sign real dim 1\n\
             step 1 {src} given\n"
        );
        let d = crate::syntax::parse(&full).expect("parses");
        d.steps[0].relation.clone()
    }

    fn names() -> HashMap<String, String> {
        HashMap::from([
            ("x".to_string(), "<x>".to_string()),
            ("y".to_string(), "σ".to_string()),
            ("dt".to_string(), "Δt".to_string()),
            ("g".to_string(), "∂p/∂n".to_string()),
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
        assert!(
            html.contains("<msup><mi>&lt;x&gt;</mi><mn>2</mn></msup>"),
            "{html}"
        );
        assert!(html.contains("<mi>σ</mi>"));
        assert!(!html.contains("<x>"), "user text must be escaped: {html}");
        assert!(
            html.contains("alttext=\"y = sqrt(x^2 + 1)/(2*y)\""),
            "{html}"
        );
        assert!(html.contains("<annotation encoding=\"application/x-tex\">"));
    }

    #[test]
    fn parentheses_only_where_needed() {
        let names = names();
        let m = MathMl::new(&names);
        let with = m.relation(&first_relation("y = (x + 1)*y"));
        assert!(with.contains("(</mo>"));
        // Around a flat sum the parentheses keep the size of the text.
        assert!(with.contains("<mo stretchy=\"false\">(</mo>"), "{with}");
        let without = m.relation(&first_relation("y = x*y + 1"));
        assert!(!without.contains("(</mo>"));
        let tall = m.relation(&first_relation("y = (x/y + 1)*y"));
        assert!(tall.contains("<mo>(</mo>"), "{tall}");
        let rel = m.relation(&first_relation("y < x"));
        assert!(rel.contains("&lt;"));
    }

    #[test]
    fn a_power_of_a_fraction_is_parenthesised() {
        let names = names();
        let m = MathMl::new(&names);
        let html = m.relation(&first_relation("y = (x/y)^2"));
        assert!(
            html.contains("<msup><mrow><mo>(</mo><mfrac>"),
            "the fraction must sit inside the parentheses: {html}"
        );
    }

    #[test]
    fn a_half_goes_to_the_denominator() {
        let names = names();
        let m = MathMl::new(&names);
        let html = m.relation(&first_relation("y = 1/2*x*y/(x + y)*x"));
        // One fraction: x·σ·x over 2(x + σ); no fraction inside a numerator.
        assert_eq!(html.matches("<mfrac>").count(), 1, "{html}");
        assert!(
            html.contains("<mn>2</mn><mo>\u{2062}</mo><mrow><mo stretchy=\"false\">(</mo>"),
            "{html}"
        );
    }

    #[test]
    fn delta_t_is_an_upright_delta_before_an_italic_t() {
        let names = names();
        let m = MathMl::new(&names);
        let html = m.relation(&first_relation("dt = y"));
        assert!(
            html.contains("<mrow><mi mathvariant=\"normal\">Δ</mi><mi>t</mi></mrow>"),
            "{html}"
        );
    }

    #[test]
    fn a_derivative_name_is_a_fraction_kept_beside_a_quotient() {
        let names = names();
        let m = MathMl::new(&names);
        let html = m.relation(&first_relation("1/y*g = 1"));
        assert!(
            html.contains(
                "<mfrac><mrow><mi>∂</mi><mi>p</mi></mrow><mrow><mi>∂</mi><mi>n</mi></mrow></mfrac>"
            ),
            "{html}"
        );
        // 1/σ, then ∂p/∂n beside it: not ∂p/∂n inside a numerator.
        assert!(html.contains("<mfrac><mn>1</mn><mi>σ</mi></mfrac><mo>\u{2062}</mo><mspace width=\"0.17em\"/><mfrac>"), "{html}");
    }

    #[test]
    fn a_tall_factor_is_not_put_inside_a_numerator() {
        let names = names();
        let m = MathMl::new(&names);
        let html = m.relation(&first_relation("(x/y + sqrt(x))*x*y/(y + 1) = 0"));
        // x·σ/(σ + 1) first, then the parenthesised sum: no fraction in a
        // numerator.
        assert!(
            html.contains("<mfrac><mrow><mi>&lt;x&gt;</mi><mo>\u{2062}</mo><mi>σ</mi></mrow>"),
            "{html}"
        );
        let numerator = html.split("<mfrac>").nth(1).expect("a fraction");
        assert!(!numerator.starts_with("<mrow><mo"), "{html}");
    }

    #[test]
    fn a_factor_one_is_not_shown() {
        let names = names();
        let m = MathMl::new(&names);
        let html = m.relation(&first_relation("x*1/(y)*(x + y) = 0"));
        assert!(!html.contains("<mn>1</mn>"), "{html}");
    }

    #[test]
    fn a_long_relation_is_set_on_several_lines() {
        let names = names();
        let m = MathMl::new(&names);
        let long = (0..12)
            .map(|i| format!("x^{}*y", i + 2))
            .collect::<Vec<_>>()
            .join(" - ");
        let html = m.relation(&first_relation(&format!("{long} = 0")));
        assert!(html.contains("<mtable"), "{html}");
        assert!(html.matches("<mtr>").count() >= 2, "{html}");
        let short = m.relation(&first_relation("x + y = 0"));
        assert!(!short.contains("<mtable"));
    }
}
