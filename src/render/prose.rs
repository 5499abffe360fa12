//! Prose with formulas in it, typeset: the checker's messages, conditions,
//! certificates and limit statements write expressions in the derivation's
//! plain-text syntax (`cannot show that sigma*nu ≠ 0`); here each such
//! expression is found, parsed with the derivation's own parser
//! ([`crate::syntax::parse`]) into a syntax tree, and set as inline MathML
//! from that tree, its text kept as `alttext`. The words around it are
//! escaped and left as they are.
//!
//! A formula is found as a phrase of the plain-text syntax: symbols of the
//! derivation (by name or by typeset name), numbers, `sqrt(…)`, `abs(…)`,
//! the operators `* / ^` written without spaces, `+ −` and relations
//! written with a space on each side, and parentheses; `O(…)` and `…` are
//! read as the order of a remainder and the terms left out of a series. A
//! phrase becomes a formula only when it has an operator or a symbol with a
//! typeset name (a lone `A` or `2` stays a word) and only when it parses;
//! anything else stays text.

use super::layout::{Node, Sign};
use super::mathml::{escape, MathMl};
use super::quantity::{number_html, units_html};
use crate::syntax::ast::Expr;
use std::collections::{HashMap, HashSet};

/// Finds and typesets the formulas in prose.
pub struct Prose<'a> {
    math: &'a MathMl<'a>,
    /// Symbol names of the derivation.
    symbols: HashSet<String>,
    /// Typeset names that are not plain identifiers, longest first, with
    /// the symbol each stands for.
    displays: Vec<(String, String)>,
    /// The declarations every parse starts from.
    declarations: String,
    /// Stand-in symbols for `O(…)` and `…`, which the grammar lacks.
    big_o: String,
    ellipsis: String,
    /// The stem of stand-ins for numbers kept as written (`zz_num0`, …).
    number: String,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    /// A symbol of the derivation, by name.
    Symbol(String),
    Number,
    /// `sqrt`, `abs` or `O`, before a parenthesis.
    Function(&'static str),
    /// `+ - * / ^`, as the grammar writes it.
    Operator(char),
    Open,
    Close,
    /// A relation: MathML text and plain text.
    Relation(&'static str, &'static str),
    Ellipsis,
    Space,
    /// Anything else: a word, punctuation.
    Text,
}

#[derive(Clone, Debug)]
struct Token<'t> {
    kind: Kind,
    raw: &'t str,
}

fn is_identifier_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_identifier_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The length of a number literal at the start of `s` (digits, a decimal
/// part, an exponent), or 0.
fn number_length(s: &str) -> usize {
    let b = s.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = digits(0);
    if i == 0 {
        return 0;
    }
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        i = digits(i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
            j += 1;
        }
        let k = digits(j);
        if k > j {
            i = k;
        }
    }
    i
}

impl<'a> Prose<'a> {
    /// A finder for the symbols of `names` (symbol name → typeset name),
    /// typesetting with `math`.
    pub fn new(math: &'a MathMl<'a>, names: &HashMap<String, String>) -> Self {
        let symbols: HashSet<String> = names.keys().cloned().collect();
        let mut displays: Vec<(String, String)> = names
            .iter()
            .filter(|(name, shown)| {
                *name != *shown && !shown.chars().all(is_identifier_char) && !shown.is_empty()
            })
            .map(|(name, shown)| (shown.clone(), name.clone()))
            .collect();
        displays.sort_by(|a, b| b.0.len().cmp(&a.0.len()).then(a.0.cmp(&b.0)));
        let fresh = |stem: &str| {
            let mut name = stem.to_string();
            while symbols.contains(&name) {
                name.push('_');
            }
            name
        };
        let big_o = fresh("zz_order");
        let ellipsis = fresh("zz_more");
        let mut number = "zz_num".to_string();
        while symbols.iter().any(|s| s.starts_with(&number)) {
            number.push('_');
        }
        let mut names_sorted: Vec<&String> = symbols.iter().collect();
        names_sorted.sort();
        let mut declarations = String::new();
        for name in names_sorted.into_iter().chain([&big_o, &ellipsis]) {
            declarations.push_str(&format!("symbol {name} \"s\" sign real dim 1\n"));
        }
        Prose {
            math,
            symbols,
            displays,
            declarations,
            big_o,
            ellipsis,
            number,
        }
    }

    fn tokens<'t>(&self, text: &'t str) -> Vec<Token<'t>> {
        let mut out = Vec::new();
        let mut i = 0;
        while i < text.len() {
            let (kind, len) = self.token_at(text, i);
            out.push(Token {
                kind,
                raw: &text[i..i + len],
            });
            i += len;
        }
        out
    }

    /// The token that starts at byte `i` of `text`, and its length.
    fn token_at(&self, text: &str, i: usize) -> (Kind, usize) {
        let rest = &text[i..];
        let c = rest.chars().next().expect("not at the end");
        let free_before = text[..i]
            .chars()
            .next_back()
            .is_none_or(|c| !c.is_alphanumeric());
        // A typeset name, standing alone.
        if free_before {
            for (shown, name) in &self.displays {
                let free_after = || {
                    rest[shown.len()..]
                        .chars()
                        .next()
                        .is_none_or(|c| !c.is_alphanumeric())
                };
                if rest.starts_with(shown.as_str()) && free_after() {
                    return (Kind::Symbol(name.clone()), shown.len());
                }
            }
        }
        if is_identifier_start(c) {
            let len = rest
                .char_indices()
                .find(|(_, c)| !is_identifier_char(*c))
                .map_or(rest.len(), |(j, _)| j);
            let word = &rest[..len];
            let called = rest[len..].starts_with('(');
            let kind = if self.symbols.contains(word) {
                Kind::Symbol(word.to_string())
            } else if called && word == "sqrt" {
                Kind::Function("sqrt")
            } else if called && word == "abs" {
                Kind::Function("abs")
            } else if called && word == "O" {
                Kind::Function("O")
            } else {
                Kind::Text
            };
            return (kind, len);
        }
        if c.is_ascii_digit() {
            let len = number_length(rest);
            // `1.8.4` is a step, not a number; `64bit` is a word.
            let step = rest[len..].starts_with('.')
                && rest[len + 1..].starts_with(|c: char| c.is_ascii_digit());
            let glued = rest[len..].starts_with(|c: char| c.is_alphanumeric() || c == '_');
            if step || glued {
                let len = rest
                    .char_indices()
                    .find(|(_, c)| !(c.is_alphanumeric() || *c == '.' || *c == '_'))
                    .map_or(rest.len(), |(j, _)| j);
                return (Kind::Text, len);
            }
            return (Kind::Number, len);
        }
        if rest.starts_with("<=") {
            return (Kind::Relation("≤", "<="), 2);
        }
        if rest.starts_with(">=") {
            return (Kind::Relation("≥", ">="), 2);
        }
        let kind = match c {
            '+' => Kind::Operator('+'),
            '-' | '−' => Kind::Operator('-'),
            '*' | '·' => Kind::Operator('*'),
            '/' => Kind::Operator('/'),
            '^' => Kind::Operator('^'),
            '(' => Kind::Open,
            ')' => Kind::Close,
            '=' => Kind::Relation("=", "="),
            '<' => Kind::Relation("&lt;", "<"),
            '>' => Kind::Relation("&gt;", ">"),
            '≤' => Kind::Relation("≤", "<="),
            '≥' => Kind::Relation("≥", ">="),
            '≠' => Kind::Relation("≠", "≠"),
            '…' => Kind::Ellipsis,
            c if c.is_whitespace() => Kind::Space,
            _ => Kind::Text,
        };
        (kind, c.len_utf8())
    }

    /// `text` as HTML, its formulas typeset.
    pub fn html(&self, text: &str) -> String {
        self.typeset(text, false)
    }

    /// `text` as one formula when it is one (a symbol or a number alone
    /// too), and otherwise as [`Prose::html`] would show it.
    pub fn formula(&self, text: &str) -> String {
        self.typeset(text, true)
    }

    fn typeset(&self, text: &str, whole: bool) -> String {
        if !whole {
            if let Some(out) = self.typeset_marked(text) {
                return out;
            }
        }
        self.typeset_plain(text, whole)
    }

    /// Text with `` `quoted` `` parts or unit lists (`m s^-1`) in it: each
    /// quoted part as a formula when it is one (else as code), each unit
    /// list as units; `None` when the text has neither.
    fn typeset_marked(&self, text: &str) -> Option<String> {
        let quoted = text.matches('`').count() >= 2;
        let units = unit_lists(text);
        if !quoted && units.is_empty() {
            return None;
        }
        let mut out = String::new();
        let mut plain = String::new();
        let mut rest = text;
        let mut offset = 0;
        let flush = |plain: &mut String, out: &mut String| {
            if !plain.is_empty() {
                out.push_str(&self.typeset_plain(plain, false));
                plain.clear();
            }
        };
        while let Some(c) = rest.chars().next() {
            if let Some(&(_, end)) = units.iter().find(|(start, _)| *start == offset) {
                flush(&mut plain, &mut out);
                out.push_str(&units_html(&text[offset..end]));
                rest = &text[end..];
                offset = end;
                continue;
            }
            if c == '`' {
                if let Some(close) = rest[1..].find('`') {
                    flush(&mut plain, &mut out);
                    let inner = &rest[1..1 + close];
                    let formula = self.typeset_plain(inner, true);
                    if formula.starts_with("<math") && formula.ends_with("</math>") {
                        out.push_str(&formula);
                    } else {
                        out.push_str(&format!("<code>{}</code>", escape(inner)));
                    }
                    rest = &rest[close + 2..];
                    offset += close + 2;
                    continue;
                }
            }
            plain.push(c);
            rest = &rest[c.len_utf8()..];
            offset += c.len_utf8();
        }
        flush(&mut plain, &mut out);
        Some(out)
    }

    fn typeset_plain(&self, text: &str, whole: bool) -> String {
        let tokens = self.tokens(text);
        let mut out = String::new();
        let mut i = 0;
        while i < tokens.len() {
            match self.phrase_at(&tokens, i) {
                Some(end) => {
                    let (start, stop) = trim_parentheses(&tokens[i..end]);
                    let (start, stop) = (i + start, i + stop);
                    let phrase = &tokens[start..stop];
                    let everything = start == 0 && stop == tokens.len();
                    let typeset = if let [number] = phrase {
                        // A number in scientific notation reads 1 × 10⁻⁹.
                        (number.kind == Kind::Number && number.raw.contains(['e', 'E']))
                            .then(|| number_html(number.raw))
                    } else {
                        None
                    };
                    let typeset = typeset.or_else(|| {
                        (whole && everything || interesting(phrase))
                            .then(|| self.phrase(phrase))
                            .flatten()
                    });
                    for t in &tokens[i..start] {
                        out.push_str(&escape(t.raw));
                    }
                    match typeset {
                        Some(math) => out.push_str(&math),
                        None => {
                            for t in phrase {
                                out.push_str(&escape(t.raw));
                            }
                        }
                    }
                    for t in &tokens[stop..end] {
                        out.push_str(&escape(t.raw));
                    }
                    i = end;
                }
                None => {
                    out.push_str(&escape(tokens[i].raw));
                    i += 1;
                }
            }
        }
        out
    }

    /// The end of the phrase that starts at `i`, if one does: chunks of
    /// formula tokens without spaces, joined by ` + `, ` − ` or a relation
    /// with a space on each side.
    fn phrase_at(&self, tokens: &[Token<'_>], i: usize) -> Option<usize> {
        // Inside a chunk, `+` and `-` are signs (`(-x`, `^-1`); written
        // between two operands without spaces (`2-D`) they end it.
        let chunk_end = |j: usize| {
            let mut k = j;
            while k < tokens.len() && !matches!(tokens[k].kind, Kind::Space | Kind::Text) {
                let sign_position = k == j
                    || matches!(
                        tokens[k - 1].kind,
                        Kind::Open | Kind::Operator(_) | Kind::Relation(..)
                    );
                if matches!(tokens[k].kind, Kind::Operator('+' | '-')) && !sign_position {
                    break;
                }
                k += 1;
            }
            k
        };
        let has_operand = |a: usize, b: usize| {
            tokens[a..b].iter().any(|t| {
                matches!(
                    t.kind,
                    Kind::Symbol(_) | Kind::Number | Kind::Function(_) | Kind::Ellipsis
                )
            })
        };
        let first = chunk_end(i);
        if first == i || !has_operand(i, first) {
            return None;
        }
        // A phrase starts after a space, punctuation or the start.
        let after_break = |t: &Token<'_>| {
            t.kind == Kind::Space
                || (t.kind == Kind::Text && !t.raw.chars().all(is_identifier_char))
        };
        if i > 0 && !after_break(&tokens[i - 1]) {
            return None;
        }
        let mut end = first;
        loop {
            // ` op ` then another chunk with an operand.
            let is_joint = |k: usize| {
                matches!(
                    tokens.get(k).map(|t| &t.kind),
                    Some(Kind::Operator('+' | '-' | '*') | Kind::Relation(..))
                )
            };
            let spaced = tokens.get(end).is_some_and(|t| t.kind == Kind::Space)
                && is_joint(end + 1)
                && tokens.get(end + 2).is_some_and(|t| t.kind == Kind::Space);
            if !spaced {
                break;
            }
            let next = chunk_end(end + 3);
            if next == end + 3 || !has_operand(end + 3, next) {
                break;
            }
            end = next;
        }
        // A phrase ends before a space, punctuation or the end; glued to a
        // word or a sign (`2-D`) it is part of the word.
        match tokens.get(end) {
            None => {}
            Some(t) if t.kind == Kind::Space => {}
            Some(t) if t.kind == Kind::Text && !t.raw.chars().all(is_identifier_char) => {}
            Some(_) => return None,
        }
        Some(end)
    }

    /// `text` as one expression (no relation), if it is one and parses.
    pub fn node(&self, text: &str) -> Option<Node> {
        let tokens = self.tokens(text.trim());
        if tokens.is_empty() || self.phrase_at(&tokens, 0) != Some(tokens.len()) {
            return None;
        }
        let (mut nodes, relations) = self.phrase_nodes(&tokens)?;
        if !relations.is_empty() {
            return None;
        }
        nodes.pop()
    }

    /// `text` as a display formula when it is one relation (`a = b`), set
    /// on several lines if it is long; otherwise as [`Prose::formula`].
    pub fn display_relation(&self, text: &str) -> String {
        let tokens = self.tokens(text.trim());
        let whole = !tokens.is_empty() && self.phrase_at(&tokens, 0) == Some(tokens.len());
        if whole {
            if let Some((nodes, relations)) = self.phrase_nodes(&tokens) {
                if let ([lhs, rhs], [op]) = (nodes.as_slice(), relations.as_slice()) {
                    return self.math.display_relation(lhs, op, rhs, text.trim());
                }
            }
        }
        self.formula(text)
    }

    /// A phrase as one inline formula, if it parses.
    fn phrase(&self, phrase: &[Token<'_>]) -> Option<String> {
        let (nodes, relations) = self.phrase_nodes(phrase)?;
        let raw: String = phrase.iter().map(|t| t.raw).collect();
        Some(self.math.inline_chain(&nodes, &relations, &raw))
    }

    /// The expressions of a phrase and the relations between them.
    fn phrase_nodes(&self, phrase: &[Token<'_>]) -> Option<(Vec<Node>, Vec<&'static str>)> {
        let mut sides: Vec<String> = vec![String::new()];
        let mut relations: Vec<&'static str> = Vec::new();
        let mut written: Vec<String> = Vec::new();
        for t in phrase {
            match &t.kind {
                Kind::Relation(shown, _) => {
                    relations.push(shown);
                    sides.push(String::new());
                }
                kind => {
                    let side = sides.last_mut().expect("a side");
                    match kind {
                        Kind::Symbol(name) => side.push_str(name),
                        // A decimal keeps its digits (the parser would make
                        // it an exact fraction).
                        Kind::Number if t.raw.contains(['.', 'e', 'E']) => {
                            side.push_str(&format!("{}{}", self.number, written.len()));
                            written.push(t.raw.to_string());
                        }
                        Kind::Function("O") => side.push_str(&format!("{}*", self.big_o)),
                        Kind::Ellipsis => side.push_str(&self.ellipsis),
                        Kind::Operator(op) => side.push(*op),
                        Kind::Space => side.push(' '),
                        _ => side.push_str(t.raw),
                    }
                }
            }
        }
        let trees = self.parse_with(&sides, written.len())?;
        let nodes: Vec<Node> = trees
            .iter()
            .map(|e| self.restore(Node::of(e), &written))
            .collect();
        Some((nodes, relations))
    }

    /// Parses expressions in the derivation's syntax with its symbols, or
    /// `None` when any does not parse.
    pub fn parse(&self, expressions: &[String]) -> Option<Vec<Expr>> {
        self.parse_with(expressions, 0)
    }

    /// [`Prose::parse`] with `numbers` stand-ins for written numbers declared.
    fn parse_with(&self, expressions: &[String], numbers: usize) -> Option<Vec<Expr>> {
        if expressions
            .iter()
            .any(|e| e.trim().is_empty() || e.contains(['\n', '"', '#']))
        {
            return None;
        }
        let mut source = self.declarations.clone();
        for k in 0..numbers {
            source.push_str(&format!(
                "symbol {}{k} \"s\" sign real dim 1\n",
                self.number
            ));
        }
        for (i, e) in expressions.iter().enumerate() {
            source.push_str(&format!("step e{i}\n  {e} = 0\n  given\n"));
        }
        let derivation = crate::syntax::parse(&source).ok()?;
        if derivation.steps.len() != expressions.len() {
            return None;
        }
        Some(
            derivation
                .steps
                .into_iter()
                .map(|s| s.relation.lhs)
                .collect(),
        )
    }

    /// The stand-ins for `O(…)` and `…` put back.
    fn restore(&self, n: Node, written: &[String]) -> Node {
        let is = |n: &Node, name: &str| matches!(n, Node::Symbol(s) if s == name);
        match n {
            Node::Symbol(s) if s == self.ellipsis => Node::Ellipsis,
            Node::Symbol(s) if s.starts_with(&self.number) => {
                match s[self.number.len()..]
                    .parse::<usize>()
                    .ok()
                    .and_then(|k| written.get(k))
                {
                    Some(w) => Node::Written(w.clone()),
                    None => Node::Symbol(s),
                }
            }
            Node::Product {
                sign,
                numer,
                denom,
                above,
                below,
            } if above.first().is_some_and(|f| is(f, &self.big_o)) => {
                let rest = Node::Product {
                    sign: Sign::Plus,
                    numer,
                    denom,
                    above: above.into_iter().skip(1).collect(),
                    below,
                };
                let inner = match rest {
                    Node::Product {
                        numer,
                        denom,
                        above,
                        below,
                        ..
                    } if numer == 1 && denom == 1 && below.is_empty() && above.len() == 1 => {
                        above.into_iter().next().expect("one factor")
                    }
                    other => other,
                };
                let order = Node::BigO(Box::new(self.restore(inner, written)));
                if sign == Sign::Minus {
                    Node::Sum(vec![(Sign::Minus, order)])
                } else {
                    order
                }
            }
            Node::Sum(terms) => Node::Sum(
                terms
                    .into_iter()
                    .map(|(s, t)| (s, self.restore(t, written)))
                    .collect(),
            ),
            Node::Product {
                sign,
                numer,
                denom,
                above,
                below,
            } => Node::Product {
                sign,
                numer,
                denom,
                above: above
                    .into_iter()
                    .map(|f| self.restore(f, written))
                    .collect(),
                below: below
                    .into_iter()
                    .map(|f| self.restore(f, written))
                    .collect(),
            },
            Node::Power(b, k) => Node::Power(Box::new(self.restore(*b, written)), k),
            Node::FractionalPower(b, p, q) => {
                Node::FractionalPower(Box::new(self.restore(*b, written)), p, q)
            }
            Node::Function(name, a) => Node::Function(name, Box::new(self.restore(*a, written))),
            Node::Sqrt(a) => Node::Sqrt(Box::new(self.restore(*a, written))),
            Node::Abs(a) => Node::Abs(Box::new(self.restore(*a, written))),
            Node::BigO(a) => Node::BigO(Box::new(self.restore(*a, written))),
            other => other,
        }
    }
}

/// The byte ranges of the SI unit lists in `text` that have an exponent
/// (`m s^-1`, `kg m^-3`): factors `UNIT` or `UNIT^INT` separated by single
/// spaces, standing alone.
fn unit_lists(text: &str) -> Vec<(usize, usize)> {
    const UNITS: [&str; 7] = ["kg", "mol", "cd", "m", "s", "A", "K"];
    // The length of a unit factor at `at`, and whether it has an exponent.
    let factor = |at: usize| -> Option<(usize, bool)> {
        let rest = &text[at..];
        let unit = UNITS.iter().find(|u| rest.starts_with(**u))?;
        let mut len = unit.len();
        let mut powered = false;
        if let Some(e) = rest[len..].strip_prefix('^') {
            let sign = usize::from(e.starts_with(['-', '+']));
            let digits = e[sign..].chars().take_while(char::is_ascii_digit).count();
            if digits == 0 {
                return None;
            }
            len += 1 + sign + digits;
            powered = true;
        }
        let free_after = rest[len..]
            .chars()
            .next()
            .is_none_or(|c| !c.is_alphanumeric() && c != '^');
        free_after.then_some((len, powered))
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let free_before = text[..i]
            .chars()
            .next_back()
            .is_none_or(|c| !c.is_alphanumeric());
        if free_before {
            if let Some((len, powered)) = factor(i) {
                let (start, mut end, mut any_power) = (i, i + len, powered);
                while text[end..].starts_with(' ') {
                    match factor(end + 1) {
                        Some((len, powered)) => {
                            end += 1 + len;
                            any_power |= powered;
                        }
                        None => break,
                    }
                }
                if any_power {
                    out.push((start, end));
                    i = end;
                    continue;
                }
            }
        }
        i += text[i..].chars().next().map_or(1, char::len_utf8);
    }
    out
}

/// Whether a phrase is worth typesetting: it has an operator, a function,
/// a relation, or a symbol with a typeset name of its own.
fn interesting(phrase: &[Token<'_>]) -> bool {
    phrase.iter().any(|t| match &t.kind {
        Kind::Operator(_) | Kind::Function(_) | Kind::Relation(..) | Kind::Ellipsis => true,
        Kind::Symbol(name) => t.raw != name || name.chars().count() > 1,
        _ => false,
    })
}

/// The part of a phrase inside parentheses that open before it or close
/// after it: `(x + y` → `x + y`. A phrase wrapped whole in one pair keeps
/// it, since the words around may need it.
fn trim_parentheses(phrase: &[Token<'_>]) -> (usize, usize) {
    let mut depth: i64 = 0;
    let mut unmatched_close = 0;
    for t in phrase {
        match t.kind {
            Kind::Open => depth += 1,
            Kind::Close if depth == 0 => unmatched_close += 1,
            Kind::Close => depth -= 1,
            _ => {}
        }
    }
    let unmatched_open = depth as usize;
    let mut start = 0;
    let mut left = unmatched_open;
    while left > 0 && start < phrase.len() && phrase[start].kind == Kind::Open {
        start += 1;
        left -= 1;
    }
    let mut stop = phrase.len();
    let mut right = unmatched_close;
    while right > 0 && stop > start && phrase[stop - 1].kind == Kind::Close {
        stop -= 1;
        right -= 1;
    }
    (start, stop)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> HashMap<String, String> {
        HashMap::from([
            ("sigma".to_string(), "σ".to_string()),
            ("nu".to_string(), "ν".to_string()),
            ("dt".to_string(), "Δt".to_string()),
            ("eta".to_string(), "η".to_string()),
            ("A".to_string(), "A".to_string()),
            ("D".to_string(), "D".to_string()),
            ("dpdn".to_string(), "∂p/∂n".to_string()),
        ])
    }

    fn html(text: &str) -> String {
        let names = names();
        let math = MathMl::new(&names);
        Prose::new(&math, &names).html(text)
    }

    #[test]
    fn an_expression_in_a_sentence_is_typeset() {
        let h = html("cannot show that sigma*nu ≠ 0 from the assumptions");
        assert!(
            h.starts_with("cannot show that <math alttext=\"sigma*nu ≠ 0\">"),
            "{h}"
        );
        assert!(h.contains("<mi>σ</mi>") && h.contains("<mo>≠</mo>"), "{h}");
        assert!(h.ends_with("</math> from the assumptions"), "{h}");
    }

    #[test]
    fn words_numbers_and_steps_stay_text() {
        for text in [
            "A step 1.8.4 uses (1.1) and 2 ... 10",
            "a 2-D scene with f64-naive",
            "D is real",
        ] {
            assert_eq!(html(text), escape(text), "{text}");
        }
    }

    #[test]
    fn parentheses_of_the_sentence_stay_outside() {
        let h = html("(x = dt - 1/2*A*sigma/(nu)*eta)");
        assert!(h.starts_with("(x = <math"), "{h}");
        assert!(h.ends_with("</math>)"), "{h}");
        let visible = h
            .split("alttext=\"")
            .map(|p| p.split_once('"').map_or(p, |(_, rest)| rest));
        assert!(visible.skip(1).all(|p| !p.contains('*')), "{h}");
    }

    #[test]
    fn limit_statements_keep_their_order_terms() {
        let h = html("rhs of 1.9 = (A*eta/(sigma*nu)) · (1 + O(1/eta^2))");
        assert!(h.contains("<mi>O</mi>"), "{h}");
        assert!(!h.contains("zz_"), "{h}");
        let series = html("A*eta + (A/eta) + …");
        assert!(series.contains("<mi>…</mi>"), "{series}");
    }

    #[test]
    fn typeset_names_are_recognised() {
        let h = html("because σ > 0, Δt > 0 and ∂p/∂n ≠ 0");
        assert_eq!(h.matches("<math").count(), 3, "{h}");
    }

    #[test]
    fn decimals_keep_their_digits() {
        let names = names();
        let math = MathMl::new(&names);
        let prose = Prose::new(&math, &names);
        let h = prose.formula("Δt = 0.75");
        assert!(h.contains("<mn>0.75</mn>"), "{h}");
        let h = prose.formula("-1.5e-300");
        assert!(
            h.contains("<mo>×</mo><msup><mn>10</mn><mrow><mo>−</mo><mn>300</mn>"),
            "{h}"
        );
        let h = prose.formula("-1/5400");
        assert!(h.contains("<mfrac><mn>1</mn><mn>5400</mn></mfrac>"), "{h}");
    }

    #[test]
    fn numbers_in_scientific_notation_get_powers_of_ten() {
        assert_eq!(
            html("from 1e-9 to 2.5e3 m"),
            "from 1 × 10<sup>−9</sup> to 2.5 × 10<sup>3</sup> m"
        );
    }

    #[test]
    fn quoted_formulas_and_unit_lists_are_typeset() {
        let h = html("terms of a sum: `sigma` has dimension kg s^-2 but `A*D` has dimension m");
        assert!(
            h.contains(
                "<math alttext=\"sigma\"><mi>σ</mi></math> has dimension kg·s<sup>−2</sup> but"
            ),
            "{h}"
        );
        assert!(h.contains("<math alttext=\"A*D\">"), "{h}");
        assert!(h.ends_with("has dimension m"), "{h}");
        let code = html("where `error 4` asks for more");
        assert_eq!(code, "where <code>error 4</code> asks for more");
        // A word that merely starts like a unit is not one.
        assert_eq!(html("most s^2x"), "most s^2x");
    }

    proptest::proptest! {
        #[test]
        fn any_text_is_typeset_without_panicking_and_escaped(
            text in "[a-z A-Z0-9_*/^+()=<>.,`'\"&≠≤≥·−…σΔ∂/-]{0,60}"
        ) {
            let out = html(&text);
            // Every tag in the output is one the typesetter writes.
            for tag in out.split('<').skip(1) {
                let name: String = tag
                    .trim_start_matches('/')
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric())
                    .collect();
                proptest::prop_assert!(
                    name.starts_with('m') || ["code", "sup", "semantics", "annotation"].contains(&name.as_str()),
                    "unexpected tag {name:?} in {out:?}"
                );
            }
            let _ = Prose::new(&MathMl::new(&names()), &names()).formula(&text);
        }
    }

    #[test]
    fn what_does_not_parse_stays_text() {
        let h = html("see sigma*(nu");
        assert!(!h.contains("<math"), "{h}");
    }
}
