//! The parser: turns tokens into a [`Derivation`] syntax tree.
//!
//! It is a recursive-descent parser over the tokens of [`super::lexer`]. It
//! is responsible for the grammar below and for nothing semantic: names are
//! resolved, and premises checked, in [`super::resolve`]. It never stops at
//! the first error: after one it skips to the next statement keyword that
//! starts a line and carries on, so a run reports all of a file's errors.
//!
//! # Grammar
//!
//! Keywords are contextual identifiers. Newlines are whitespace; `#` starts
//! a comment that runs to the end of the line.
//!
//! ```text
//! file          ::= { statement }
//! statement     ::= title | symbol | assume | step | limit | result | scheme
//!                   (scheme: see `crate::syntax::scheme`)
//! title         ::= "title" STRING
//! symbol        ::= "symbol" IDENT STRING { attribute }
//!                   (each attribute at most once, in any order; "sign" and
//!                    "dim" are required)
//! attribute     ::= "display" STRING | "sign" domain | "stated" domain
//!                 | "dim" units | "constant" "pi"
//! domain        ::= sign-word [ "integer" ]
//! sign-word     ::= "positive" | "nonnegative" | "negative" | "nonpositive"
//!                 | "nonzero" | "real"
//! units         ::= "1" | unit-factor { unit-factor }
//! unit-factor   ::= UNIT [ "^" SIGNED-INT ]
//! UNIT          ::= "kg" | "m" | "s" | "A" | "K" | "mol" | "cd"
//! assume        ::= "assume" STRING relation
//! step          ::= "step" STEP-ID [ STRING ] [ quantifier ] relation { "or" relation }
//!                   justification
//! quantifier    ::= "for" "all" IDENT "in" "[" expr "," expr "]" ":"
//! justification ::= "given" [ STRING ]
//!                 | [ "from" STEP-ID { "," STEP-ID } ] "by" rule
//!                 | "instance" "of" STEP-ID "with" renaming { "," renaming }
//! renaming      ::= IDENT "->" expr
//! rule          ::= "substitute" IDENT { "," IDENT } | "substitute" expr
//!                 | "multiply" "by" expr | "divide" "by" expr
//!                 | "add" expr | "subtract" expr
//!                 | "rearrange" | "complete" "the" "square"
//!                 | "solve" "for" IDENT | "take" "square" "roots"
//!                 | "identity" | "split" "abs" | "square" "both" "sides"
//!                 | "raise" "to" "power" exponent | "transitivity" | "weaken"
//!                 | "worst" "case" IDENT "=" expr | "compare" "coefficients" "of" IDENT
//!                 | "combine" "roots" | "evaluate" [ "within" NUMBER ]
//! limit         ::= "limit" STRING ( "lhs" | "rhs" ) "of" STEP-ID
//!                   "as" IDENT "->" ( "0" | "inf" ) ":" expr [ "order" INT ] [ "error" INT ]
//! result        ::= "result" ( "lhs" | "rhs" ) "of" STEP-ID   (at most one)
//! relation      ::= expr [ unit ] relop expr [ unit ]   (at most one unit)
//! relop         ::= "=" | "<" | "<=" | ">" | ">=" | "!=" | "~="
//!                   (`≤`, `≥`, `≠`, `≈` are the same as `<=`, `>=`, `!=`,
//!                    `~=`, and `·` is `*`)
//! unit          ::= the unit syntax of src/scene/units.rs, after a side
//!                   with no symbol (`9.81 m s^-2`, `6371 km`)
//! expr          ::= term { ( "+" | "-" ) term }
//! term          ::= unary { ( "*" | "/" ) unary }
//! unary         ::= "-" unary | power
//! power         ::= atom [ "^" exponent ]
//! exponent      ::= SIGNED-INT | "(" SIGNED-INT [ "/" INT ] ")"
//!                   (`x^(p/q)` is the q-th root of x to the power p, q <= 64)
//! atom          ::= NUMBER | IDENT | FUNCTION "(" expr ")" | "(" expr ")"
//! FUNCTION      ::= "sqrt" | "abs" | "sin" | "cos" | "exp" | "log"
//!                   (`sin`, `cos`, `exp`, `log` are functions only before
//!                    `(`; elsewhere they are symbol names)
//! SIGNED-INT    ::= [ "+" | "-" ] INT          (|value| <= 64)
//! STEP-ID       ::= part { "." part }          part ::= [A-Za-z0-9_]+
//! ```
//!
//! Binary operators associate to the left; `^` binds tighter than unary
//! minus (`-x^2` is `-(x^2)`), and a power cannot itself be raised to a
//! power without parentheses (`a^b^c` is an error).
//!
//! # Limits
//!
//! Whatever the input, parsing terminates without panicking and with bounded
//! recursion: parentheses, calls and unary minus nest at most
//! [`MAX_NESTING`] deep, an expression tree is at most [`MAX_HEIGHT`] high
//! (so later passes may recurse over it), and exponents lie within
//! ±[`MAX_POWER`].

use super::ast::*;
use super::diagnostic::Diagnostic;
use super::lexer::{lex, Token, TokenKind, MAX_ERRORS};
use super::span::{Span, Spanned};
use std::collections::HashSet;

mod scheme;

/// Deepest nesting of parentheses, calls and unary minus.
pub(crate) const MAX_NESTING: usize = 64;
/// Highest expression tree, counting its leaves: a sum or product of n terms
/// is n high, so a 256-term sum is accepted and a 257-term one refused.
pub(crate) const MAX_HEIGHT: u32 = 256;
/// Largest absolute value of an exponent.
pub(crate) const MAX_POWER: i64 = 64;
/// Largest denominator of a fractional exponent (the index of a root).
pub(crate) const MAX_ROOT: u32 = 64;
/// Largest `order` of a limit expansion.
const MAX_ORDER: u32 = 64;

/// The keywords that start a statement.
pub(crate) const STATEMENT_KEYWORDS: [&str; 7] = [
    "title", "symbol", "assume", "step", "limit", "result", "scheme",
];
/// Keywords that may follow a relation, and so never start an expression.
const JUSTIFICATION_KEYWORDS: [&str; 5] = ["given", "from", "by", "instance", "or"];
const ATTRIBUTE_KEYWORDS: [&str; 5] = ["display", "sign", "stated", "dim", "constant"];
/// The SI base units a `dim` attribute may name.
pub(crate) const SI_UNITS: [&str; 7] = ["kg", "m", "s", "A", "K", "mol", "cd"];
const SIGN_WORDS: [&str; 6] = [
    "positive",
    "nonnegative",
    "negative",
    "nonpositive",
    "nonzero",
    "real",
];
/// Every rule, as the hint of a missing or unknown rule lists them.
const RULE_HINT: &str = "rules are `substitute X`, `multiply by E`, `divide by E`, `add E`, \
    `subtract E`, `rearrange`, `complete the square`, `solve for X`, `take square roots`, \
    `identity`, `split abs`, `square both sides`, `raise to power N` (or `(p/q)`), \
    `transitivity`, `weaken`, `worst case X = V`, `compare coefficients of X`, `combine roots`, \
    `evaluate within TOL`; or justify with `instance of STEP with x -> e`";
/// The rule names, for suggestions.
pub(crate) const RULE_WORDS: [&str; 20] = [
    "substitute",
    "multiply",
    "divide",
    "add",
    "subtract",
    "rearrange",
    "complete",
    "solve",
    "take",
    "identity",
    "split",
    "square",
    "raise",
    "transitivity",
    "weaken",
    "worst",
    "compare",
    "instance",
    "combine",
    "evaluate",
];

/// What the parser produced: the tree, the errors, and the names of the
/// declarations that were cut short by an error (so that name resolution does
/// not report them a second time as missing).
pub(crate) struct Parsed {
    /// The statements that parsed (with placeholders where a non-fatal error
    /// was reported).
    pub derivation: Derivation,
    /// Lexer and parser errors, in source order.
    pub errors: Vec<Diagnostic>,
    /// Step ids whose declaration failed to parse after the id.
    pub broken_steps: HashSet<String>,
    /// Symbol names whose declaration failed to parse after the name.
    pub broken_symbols: HashSet<String>,
    /// Whether parsing stopped early, after [`MAX_ERRORS`] errors.
    pub truncated: bool,
}

/// Lex and parse `source`.
pub(crate) fn parse_source(source: &str) -> Parsed {
    let (tokens, errors) = lex(source);
    let mut parser = Parser {
        src: source,
        tokens,
        pos: 0,
        errors,
        derivation: Derivation::default(),
        broken_steps: HashSet::new(),
        broken_symbols: HashSet::new(),
        truncated: false,
    };
    parser.file();
    Parsed {
        derivation: parser.derivation,
        errors: parser.errors,
        broken_steps: parser.broken_steps,
        broken_symbols: parser.broken_symbols,
        truncated: parser.truncated,
    }
}

/// An error was reported; skip to the next statement.
struct Recover;

type PResult<T> = Result<T, Recover>;

/// An expression with the height of its tree, a symbol or number counting
/// 1: a sum or product of n terms is n high, as derivation/README.md says.
type Measured = (Expr, u32);

struct Parser<'a> {
    src: &'a str,
    tokens: Vec<Token>,
    pos: usize,
    errors: Vec<Diagnostic>,
    derivation: Derivation,
    broken_steps: HashSet<String>,
    broken_symbols: HashSet<String>,
    truncated: bool,
}

/// `text` cut to a length fit for a message.
fn shorten(text: &str) -> String {
    const MAX: usize = 40;
    if text.chars().count() <= MAX {
        text.to_string()
    } else {
        let cut: String = text.chars().take(MAX).collect();
        format!("{cut}…")
    }
}

impl<'a> Parser<'a> {
    // ---- token access -------------------------------------------------

    fn peek(&self) -> &Token {
        // The token list always ends with Eof, and `pos` never passes it.
        &self.tokens[self.pos.min(self.tokens.len() - 1)]
    }

    fn peek_kind(&self) -> &TokenKind {
        &self.peek().kind
    }

    /// The kind of the token `n` places after the next one, if any.
    fn peek_nth_kind(&self, n: usize) -> Option<&TokenKind> {
        self.tokens.get(self.pos + n).map(|t| &t.kind)
    }

    fn advance(&mut self) -> Token {
        let token = self.peek().clone();
        if token.kind != TokenKind::Eof {
            self.pos += 1;
        }
        token
    }

    /// The span of the last token consumed.
    fn prev_span(&self) -> Span {
        match self.pos.checked_sub(1) {
            Some(i) => self.tokens[i].span,
            None => Span::default(),
        }
    }

    fn text(&self, span: Span) -> &'a str {
        self.src.get(span.start..span.end).unwrap_or("")
    }

    fn at_keyword(&self, keyword: &str) -> bool {
        matches!(self.peek_kind(), TokenKind::Ident(name) if name == keyword)
    }

    fn at_statement_start(&self) -> bool {
        matches!(self.peek_kind(), TokenKind::Ident(name) if STATEMENT_KEYWORDS.contains(&name.as_str()))
    }

    fn eat(&mut self, kind: &TokenKind) -> Option<Token> {
        (self.peek_kind() == kind).then(|| self.advance())
    }

    fn describe(&self, token: &Token) -> String {
        match &token.kind {
            TokenKind::Eof => "the end of the file".to_string(),
            TokenKind::Str(_) => "a string".to_string(),
            TokenKind::Number(_) => format!("the number `{}`", shorten(self.text(token.span))),
            TokenKind::Invalid => "an invalid token".to_string(),
            _ => format!("`{}`", shorten(self.text(token.span))),
        }
    }

    /// Report `expected WHAT, found …` at the current token (unless the lexer
    /// already reported it) and return [`Recover`].
    fn expected(&mut self, what: &str, hint: Option<String>) -> Recover {
        let token = self.peek().clone();
        if token.kind != TokenKind::Invalid {
            let found = self.describe(&token);
            let mut d = Diagnostic::error(
                "unexpected-token",
                token.span,
                format!("expected {what}, found {found}"),
            )
            .with_label(format!("expected {what}"));
            if let Some(hint) = hint.or_else(|| self.generic_hint(&token)) {
                d = d.with_hint(hint);
            }
            self.error(d);
        }
        Recover
    }

    fn generic_hint(&self, token: &Token) -> Option<String> {
        if token.first_on_line && self.at_statement_start() {
            return Some(format!(
                "the statement before this `{}` is incomplete",
                self.text(token.span)
            ));
        }
        None
    }

    /// `did you mean `KEYWORD`?` when the current token is a near miss.
    fn did_you_mean(&self, keywords: &[&str]) -> Option<String> {
        let TokenKind::Ident(word) = self.peek_kind() else {
            return None;
        };
        nearest(word, keywords.iter().copied()).map(|near| format!("did you mean `{near}`?"))
    }

    fn error(&mut self, d: Diagnostic) {
        self.errors.push(d);
    }

    /// Skip to the next statement keyword that starts a line.
    fn recover(&mut self) {
        while !(self.peek_kind() == &TokenKind::Eof
            || (self.peek().first_on_line && self.at_statement_start()))
        {
            self.advance();
        }
    }

    // ---- statements ---------------------------------------------------

    fn file(&mut self) {
        while self.peek_kind() != &TokenKind::Eof {
            if self.errors.len() >= MAX_ERRORS {
                self.truncated = true;
                break;
            }
            let keyword = match self.peek_kind() {
                TokenKind::Ident(name) if STATEMENT_KEYWORDS.contains(&name.as_str()) => {
                    name.clone()
                }
                _ => {
                    let general =
                        "statements start with `title`, `symbol`, `assume`, `step`, `limit` or `result`";
                    // A misspelt attribute on a symbol's continuation line
                    // also lands here.
                    let keywords: Vec<&str> = STATEMENT_KEYWORDS
                        .iter()
                        .chain(&ATTRIBUTE_KEYWORDS)
                        .copied()
                        .collect();
                    let hint = match self.did_you_mean(&keywords) {
                        Some(near) => format!("{near} ({general})"),
                        None => general.to_string(),
                    };
                    let _ = self.expected("a statement", Some(hint));
                    self.advance();
                    self.recover();
                    continue;
                }
            };
            let start = self.advance().span;
            let result = match keyword.as_str() {
                "title" => self.title(start),
                "symbol" => self.symbol(start),
                "assume" => self.assume(start),
                "step" => self.step(start),
                "result" => self.result(start),
                "scheme" => self.scheme(start),
                _ => self.limit(start),
            };
            match result {
                Ok(()) => self.end_of_statement(),
                Err(Recover) => self.recover(),
            }
        }
    }

    fn end_of_statement(&mut self) {
        // Something else starting a line is reported by `file` as a bad
        // statement, with a keyword suggestion.
        if self.peek_kind() == &TokenKind::Eof
            || self.at_statement_start()
            || self.peek().first_on_line
        {
            return;
        }
        // The offending token is on the statement's last line.
        let hint = match self.peek_kind() {
            TokenKind::Ident(_) | TokenKind::Number(_) | TokenKind::LParen | TokenKind::Word => {
                "is an operator such as `*` missing? There is no implicit multiplication"
            }
            _ => "a statement ends here; the next one starts with `title`, `symbol`, `assume`, `step` or `limit`",
        };
        let _ = self.expected("the end of the statement", Some(hint.into()));
        self.advance();
        self.recover();
    }

    fn title(&mut self, start: Span) -> PResult<()> {
        let text = self.string("the title in quotes, as in `title \"…\"`")?;
        if let Some(first) = &self.derivation.title {
            let first_span = first.span;
            self.error(
                Diagnostic::error(
                    "duplicate-title",
                    start.to(text.span),
                    "the title is given twice",
                )
                .with_label("second title")
                .with_related(first_span, "first title")
                .with_hint("keep one `title` line"),
            );
        } else {
            self.derivation.title = Some(text);
        }
        Ok(())
    }

    fn symbol(&mut self, start: Span) -> PResult<()> {
        let name = self.ident("a symbol name", None)?;
        let result = self.symbol_rest(start, name.clone());
        if result.is_err() {
            self.broken_symbols.insert(name.value);
        }
        result
    }

    fn symbol_rest(&mut self, start: Span, name: Spanned<String>) -> PResult<()> {
        let meaning = self.string_with_hint(
            "the symbol's meaning in quotes",
            format!(
                "declare it as `symbol {} \"meaning\" sign … dim …`",
                name.value
            ),
        )?;
        let mut display: Option<Spanned<String>> = None;
        let mut domain: Option<Spanned<Domain>> = None;
        let mut stated: Option<Spanned<Domain>> = None;
        let mut dimension: Option<(Vec<UnitFactor>, Span)> = None;
        let mut constant: Option<Spanned<Constant>> = None;
        loop {
            let keyword = match self.peek_kind() {
                TokenKind::Ident(word) if ATTRIBUTE_KEYWORDS.contains(&word.as_str()) => {
                    word.clone()
                }
                _ => break,
            };
            let key_span = self.advance().span;
            let first: Option<Span> = match keyword.as_str() {
                "display" => {
                    let value =
                        self.string("the displayed form in quotes, as in `display \"σ\"`")?;
                    let first = display.as_ref().map(|d| d.span);
                    display.get_or_insert(Spanned::new(value.value, key_span.to(value.span)));
                    first
                }
                "sign" | "stated" => {
                    let value = self.domain(&keyword)?;
                    let value = Spanned::new(value.value, key_span.to(value.span));
                    let slot = if keyword == "sign" {
                        &mut domain
                    } else {
                        &mut stated
                    };
                    let first = slot.as_ref().map(|d| d.span);
                    slot.get_or_insert(value);
                    first
                }
                "dim" => {
                    let (units, span) = self.units()?;
                    let first = dimension.as_ref().map(|d| d.1);
                    dimension.get_or_insert((units, key_span.to(span)));
                    first
                }
                _ => {
                    let span = self.constant()?;
                    let first = constant.as_ref().map(|c| c.span);
                    constant.get_or_insert(Spanned::new(Constant::Pi, key_span.to(span)));
                    first
                }
            };
            if let Some(first) = first {
                self.error(
                    Diagnostic::error(
                        "duplicate-attribute",
                        key_span.to(self.prev_span()),
                        format!("`{keyword}` is given twice for symbol `{}`", name.value),
                    )
                    .with_label("given again here")
                    .with_related(first, "first given here")
                    .with_hint(format!("keep one `{keyword}`")),
                );
            }
        }
        // A word starting a line ends the declaration (attributes may be on
        // continuation lines, so only if it is none); the file level then
        // reports it, suggesting the statement keyword it may misspell.
        let ends = self.peek_kind() == &TokenKind::Eof
            || self.at_statement_start()
            || (self.peek().first_on_line && matches!(self.peek_kind(), TokenKind::Ident(_)));
        if !ends {
            let general =
                "attributes are `display \"…\"`, `sign …`, `stated …`, `dim …` and `constant pi`";
            let hint = match self.did_you_mean(&ATTRIBUTE_KEYWORDS) {
                Some(near) => format!("{near} ({general})"),
                None => general.to_string(),
            };
            return Err(self.expected("a symbol attribute or a new statement", Some(hint)));
        }
        let domain = domain.unwrap_or_else(|| {
            self.error(
                Diagnostic::error(
                    "missing-sign",
                    name.span,
                    format!("symbol `{}` has no `sign`", name.value),
                )
                .with_label("declared without a sign")
                .with_hint(
                    "add `sign positive`, `nonnegative`, `negative`, `nonpositive`, `nonzero` or `real` \
                     (what the checker may assume; `real` when nothing is known)",
                ),
            );
            Spanned::new(Domain { sign: SignClass::Real, integer: false }, name.span)
        });
        let dimension = match dimension {
            Some((units, _)) => units,
            None => {
                self.error(
                    Diagnostic::error(
                        "missing-dim",
                        name.span,
                        format!("symbol `{}` has no `dim`", name.value),
                    )
                    .with_label("declared without a dimension")
                    .with_hint("add `dim 1` for a dimensionless quantity, or its SI units, e.g. `dim kg m^-3`"),
                );
                Vec::new()
            }
        };
        let span = start.to(self.prev_span());
        self.derivation.symbols.push(SymbolDecl {
            name,
            meaning,
            display,
            domain,
            stated,
            dimension,
            constant,
            span,
        });
        Ok(())
    }

    fn domain(&mut self, keyword: &str) -> PResult<Spanned<Domain>> {
        let hint = format!(
            "write `{keyword}` followed by one of `positive`, `nonnegative`, `negative`, `nonpositive`, `nonzero`, `real`, optionally then `integer`"
        );
        let token = self.peek().clone();
        let sign = match &token.kind {
            TokenKind::Ident(word) => match word.as_str() {
                "positive" => SignClass::Positive,
                "nonnegative" => SignClass::Nonnegative,
                "negative" => SignClass::Negative,
                "nonpositive" => SignClass::Nonpositive,
                "nonzero" => SignClass::Nonzero,
                "real" => SignClass::Real,
                other => {
                    let mut d = Diagnostic::error(
                        "unknown-sign",
                        token.span,
                        format!("unknown sign `{}`", shorten(other)),
                    )
                    .with_label("not a sign class");
                    if let Some(near) = nearest(other, SIGN_WORDS.iter().copied()) {
                        d = d.with_hint(format!("did you mean `{near}`?"));
                    }
                    self.error(d.with_hint(hint));
                    return Err(Recover);
                }
            },
            _ => return Err(self.expected(&format!("a sign class after `{keyword}`"), Some(hint))),
        };
        self.advance();
        let integer = self.at_keyword("integer");
        if integer {
            self.advance();
        }
        Ok(Spanned::new(
            Domain { sign, integer },
            token.span.to(self.prev_span()),
        ))
    }

    fn units(&mut self) -> PResult<(Vec<UnitFactor>, Span)> {
        let start = self.peek().span;
        if matches!(self.peek_kind(), TokenKind::Number(_)) && self.text(start) == "1" {
            self.advance();
            return Ok((Vec::new(), start));
        }
        let mut factors = Vec::new();
        let mut any = false;
        loop {
            let token = self.peek().clone();
            let TokenKind::Ident(unit) = &token.kind else {
                break;
            };
            // Units may continue on the next line, but a word there that is
            // no unit more likely starts something else (a misspelt keyword).
            if ATTRIBUTE_KEYWORDS.contains(&unit.as_str())
                || STATEMENT_KEYWORDS.contains(&unit.as_str())
                || (token.first_on_line && !SI_UNITS.contains(&unit.as_str()))
            {
                break;
            }
            any = true;
            self.advance();
            let exponent = if self.eat(&TokenKind::Caret).is_some() {
                self.signed_int("an integer exponent for the unit")?.value
            } else {
                1
            };
            if SI_UNITS.contains(&unit.as_str()) {
                factors.push(UnitFactor {
                    unit: unit.clone(),
                    exponent: exponent as i32,
                    span: token.span.to(self.prev_span()),
                });
            } else {
                let mut d = Diagnostic::error(
                    "unknown-unit",
                    token.span,
                    format!("unknown unit `{}`", shorten(unit)),
                )
                .with_label("not an SI base unit");
                if let Some(expansion) = derived_unit(unit) {
                    d = d.with_hint(format!("write `{unit}` in base units: `{expansion}`"));
                }
                self.error(d.with_hint("dimensions are written in the SI base units kg m s A K mol cd, e.g. `dim kg m^-1 s^-2`; `dim 1` for none"));
            }
        }
        if !any {
            return Err(self.expected(
                "units after `dim`",
                Some("write `dim 1` for a dimensionless quantity, or SI base units such as `dim kg m^-3`".into()),
            ));
        }
        Ok((factors, start.to(self.prev_span())))
    }

    fn constant(&mut self) -> PResult<Span> {
        if self.at_keyword("pi") {
            return Ok(self.advance().span);
        }
        Err(self.expected(
            "`pi` after `constant`",
            Some("the only known constant is `pi`".into()),
        ))
    }

    fn assume(&mut self, start: Span) -> PResult<()> {
        let name = self.string("the assumption's name in quotes, as in `assume \"name\" x > 0`")?;
        let relation = self.relation()?;
        if relation.op.value == RelOp::Approx {
            self.error(
                Diagnostic::error(
                    "approximate-assumption",
                    relation.op.span,
                    "an assumption is an exact fact, not an approximation",
                )
                .with_label("`≈` here")
                .with_hint(
                    "state the value as a given step and evaluate with `evaluate within TOL`",
                ),
            );
            return Err(Recover);
        }
        let span = start.to(self.prev_span());
        self.derivation.assumptions.push(Assumption {
            name,
            relation,
            span,
        });
        Ok(())
    }

    fn step(&mut self, start: Span) -> PResult<()> {
        let id = self.step_id("a step id such as `1.5.3`")?;
        let result = self.step_rest(start, id.clone());
        if result.is_err() {
            self.broken_steps.insert(id.value);
        }
        result
    }

    fn step_rest(&mut self, start: Span, id: Spanned<String>) -> PResult<()> {
        let title = match self.peek_kind() {
            TokenKind::Str(_) => Some(self.string("")?),
            _ => None,
        };
        let quantifier = if self.at_keyword("for") {
            Some(self.quantifier()?)
        } else {
            None
        };
        let relation = self.relation()?;
        let mut cases = Vec::new();
        while self.at_keyword("or") {
            self.advance();
            cases.push(self.relation()?);
        }
        let justification = self.justification()?;
        if let (Some(case), Justification::Given { .. }) = (cases.first(), &justification) {
            self.error(
                Diagnostic::error(
                    "given-cases",
                    case.span,
                    "a given step states one relation, not several cases",
                )
                .with_label("a second result")
                .with_hint("cases are derived, by `solve for X` or `take square roots`"),
            );
            return Err(Recover);
        }
        let span = start.to(self.prev_span());
        self.derivation.steps.push(Step {
            id,
            title,
            quantifier,
            relation,
            cases,
            justification,
            span,
        });
        Ok(())
    }

    /// `for all X in [LO, HI]:`
    fn quantifier(&mut self) -> PResult<Quantifier> {
        let start = self.advance().span;
        self.keyword(
            "all",
            "`all` after `for`, as in `for all theta in [0, pi]:`",
        )?;
        let token = self.peek().clone();
        let TokenKind::Ident(name) = &token.kind else {
            return Err(self.expected(
                "the bound symbol after `for all`",
                Some("write `for all theta in [0, pi]: RELATION`".into()),
            ));
        };
        self.advance();
        let variable = Spanned::new(name.clone(), token.span);
        self.keyword("in", "`in [LO, HI]` after the bound symbol")?;
        if self.eat(&TokenKind::LBracket).is_none() {
            return Err(self.expected(
                "`[` to open the range",
                Some("the range is closed and written `[LO, HI]`, as in `[0, pi]`".into()),
            ));
        }
        let (lo, _) = self.expr(0)?;
        if self.eat(&TokenKind::Comma).is_none() {
            return Err(self.expected("`,` between the ends of the range", None));
        }
        let (hi, _) = self.expr(0)?;
        if self.eat(&TokenKind::RBracket).is_none() {
            return Err(self.expected("`]` to close the range", None));
        }
        let Some(colon) = self.eat(&TokenKind::Colon) else {
            return Err(self.expected(
                "`:` after the range",
                Some("write `for all theta in [0, pi]: RELATION`".into()),
            ));
        };
        Ok(Quantifier {
            variable,
            lo,
            hi,
            span: start.to(colon.span),
        })
    }

    fn justification(&mut self) -> PResult<Justification> {
        if self.at_keyword("given") {
            let span = self.advance().span;
            let reason = match self.peek_kind() {
                TokenKind::Str(_) => Some(self.string("")?),
                _ => None,
            };
            return Ok(Justification::Given { reason, span });
        }
        if self.at_keyword("instance") {
            return self.instance();
        }
        let mut premises = Vec::new();
        if self.at_keyword("from") {
            self.advance();
            premises.push(self.step_id("a premise's step id after `from`")?);
            while self.eat(&TokenKind::Comma).is_some() {
                premises.push(self.step_id("a premise's step id after `,`")?);
            }
            if !self.at_keyword("by") {
                return Err(self.expected(
                    "`,` or `by` after the premises",
                    Some("write `from 1.1, 1.2 by RULE`".into()),
                ));
            }
        }
        if !self.at_keyword("by") {
            let token = self.peek().clone();
            let hint = match token.kind {
                TokenKind::Ident(_)
                | TokenKind::Number(_)
                | TokenKind::LParen
                | TokenKind::Word
                    if !token.first_on_line =>
                {
                    "is an operator such as `*` missing? There is no implicit multiplication"
                        .to_string()
                }
                _ => "justify the step with `given`, `by RULE` or `from ID, … by RULE`".to_string(),
            };
            return Err(self.expected(
                "`given`, `from` or `by` after the step's relation",
                Some(hint),
            ));
        }
        self.advance();
        let rule = self.rule()?;
        Ok(Justification::Derived { premises, rule })
    }

    /// `instance of STEP with x -> e, …`: the premise is named in the
    /// justification itself, since an instance has exactly one.
    fn instance(&mut self) -> PResult<Justification> {
        let start = self.advance().span;
        self.keyword("of", "`of STEP` after `instance`")?;
        let law = self.step_id("the step id of the law after `instance of`")?;
        if !self.at_keyword("with") {
            return Err(self.expected(
                "`with` after the law's step id",
                Some("write `instance of 1.1 with m -> m_1, a -> a_1`".into()),
            ));
        }
        self.advance();
        let mut renamings = Vec::new();
        loop {
            let symbol = self.ident(
                "the symbol of the law to rename",
                Some("write `x -> e`: the law's symbol `x`, then what replaces it".into()),
            )?;
            if self.eat(&TokenKind::Arrow).is_none() {
                return Err(self.expected(
                    "`->` after the renamed symbol",
                    Some(format!("write `{} -> e`", symbol.value)),
                ));
            }
            let (value, _) = self.expr(0)?;
            renamings.push(Renaming { symbol, value });
            if self.eat(&TokenKind::Comma).is_none() {
                break;
            }
        }
        Ok(Justification::Derived {
            premises: vec![law],
            rule: Rule {
                kind: RuleKind::Instance(renamings),
                span: start.to(self.prev_span()),
            },
        })
    }

    fn rule(&mut self) -> PResult<Rule> {
        let token = self.peek().clone();
        let TokenKind::Ident(word) = &token.kind else {
            return Err(self.expected("a rule after `by`", Some(RULE_HINT.into())));
        };
        let kind = match word.as_str() {
            "substitute" => {
                self.advance();
                self.substitute_rule()?
            }
            "multiply" | "divide" => {
                let multiply = word == "multiply";
                self.advance();
                self.keyword("by", &format!("`by` after `{word}`"))?;
                let (expr, _) = self.expr(0)?;
                if multiply {
                    RuleKind::Multiply(expr)
                } else {
                    RuleKind::Divide(expr)
                }
            }
            "add" | "subtract" => {
                let add = word == "add";
                self.advance();
                let (expr, _) = self.expr(0)?;
                if add {
                    RuleKind::Add(expr)
                } else {
                    RuleKind::Subtract(expr)
                }
            }
            "rearrange" => {
                self.advance();
                RuleKind::Rearrange
            }
            "identity" => {
                self.advance();
                RuleKind::Identity
            }
            "complete" => {
                self.advance();
                self.keyword("the", "`the square` after `complete`")?;
                self.keyword("square", "`square` after `complete the`")?;
                RuleKind::CompleteSquare
            }
            "solve" => {
                self.advance();
                self.keyword("for", "`for` after `solve`")?;
                RuleKind::Solve(self.ident("the symbol to solve for", None)?)
            }
            "take" => {
                self.advance();
                self.keyword("square", "`square roots` after `take`")?;
                self.keyword("roots", "`roots` after `take square`")?;
                RuleKind::TakeSquareRoots
            }
            "split" => {
                self.advance();
                self.keyword("abs", "`abs` after `split`")?;
                RuleKind::SplitAbs
            }
            "square" => {
                self.advance();
                self.keyword("both", "`both sides` after `square`")?;
                self.keyword("sides", "`sides` after `square both`")?;
                RuleKind::SquareBothSides
            }
            "raise" => {
                self.advance();
                self.keyword("to", "`to power N` after `raise`")?;
                self.keyword("power", "`power N` after `raise to`")?;
                self.rule_exponent()?
            }
            "transitivity" => {
                self.advance();
                RuleKind::Transitivity
            }
            "evaluate" => {
                self.advance();
                RuleKind::Evaluate(self.evaluate_tolerance()?)
            }
            "combine" => {
                self.advance();
                self.keyword("roots", "`roots` after `combine`")?;
                RuleKind::CombineRoots
            }
            "weaken" => {
                self.advance();
                RuleKind::Weaken
            }
            "compare" => {
                self.advance();
                self.keyword("coefficients", "`coefficients of X` after `compare`")?;
                self.keyword("of", "`of X` after `compare coefficients`")?;
                RuleKind::CompareCoefficients(self.compared_symbol()?)
            }
            "worst" => {
                self.advance();
                self.keyword("case", "`case X = V` after `worst`")?;
                self.worst_case_rule()?
            }
            other => return Err(self.unknown_rule(other, token.span)),
        };
        Ok(Rule {
            kind,
            span: token.span.to(self.prev_span()),
        })
    }

    /// Report a word after `by` that names no rule, with the nearest rule
    /// name if one is close.
    fn unknown_rule(&mut self, word: &str, span: Span) -> Recover {
        let mut d = Diagnostic::error(
            "unknown-rule",
            span,
            format!("unknown rule `{}`", shorten(word)),
        )
        .with_label("not a rule");
        if let Some(near) = nearest(word, RULE_WORDS.iter().copied()) {
            d = d.with_hint(format!("did you mean `{near}`?"));
        }
        self.error(d.with_hint(RULE_HINT));
        Recover
    }

    /// After `substitute`: `X, Y` names symbols; any other expression is a
    /// compound substitution.
    fn substitute_rule(&mut self) -> PResult<RuleKind> {
        let (first, _) = self.expr(0)?;
        Ok(match first.kind {
            ExprKind::Symbol(name) => {
                let mut names = vec![Spanned::new(name, first.span)];
                while self.eat(&TokenKind::Comma).is_some() {
                    names.push(self.ident("the name of a symbol to substitute after `,`", None)?);
                }
                RuleKind::Substitute(names)
            }
            _ => RuleKind::SubstituteExpr(first),
        })
    }

    /// After `evaluate`: `within TOL`, a relative tolerance strictly
    /// between 0 and 1, if given.
    fn evaluate_tolerance(&mut self) -> PResult<Option<Spanned<rug::Rational>>> {
        if !self.at_keyword("within") {
            return Ok(None);
        }
        self.advance();
        let token = self.peek().clone();
        let TokenKind::Number(q) = token.kind else {
            return Err(self.expected("a relative tolerance after `within`, such as `1e-3`", None));
        };
        self.advance();
        if q <= 0 || q >= 1 {
            self.error(
                Diagnostic::error(
                    "tolerance-range",
                    token.span,
                    "a relative tolerance lies strictly between 0 and 1",
                )
                .with_label("not in (0, 1)")
                .with_hint(
                    "write the relative error allowed as a fraction, not a \
                     percentage: `1e-3` for 0.1 %, `0.05` for 5 %",
                ),
            );
            return Err(Recover);
        }
        Ok(Some(Spanned::new(q, token.span)))
    }

    /// After `compare coefficients of`: the symbol.
    fn compared_symbol(&mut self) -> PResult<Spanned<String>> {
        let token = self.peek().clone();
        let TokenKind::Ident(name) = &token.kind else {
            return Err(self.expected(
                "the symbol after `compare coefficients of`",
                Some("write `compare coefficients of x`".into()),
            ));
        };
        self.advance();
        Ok(Spanned::new(name.clone(), token.span))
    }

    /// After `worst case`: `X = V`, the bound symbol and its value.
    fn worst_case_rule(&mut self) -> PResult<RuleKind> {
        let token = self.peek().clone();
        let TokenKind::Ident(name) = &token.kind else {
            return Err(self.expected(
                "the bound symbol after `worst case`",
                Some("write `worst case theta = pi`".into()),
            ));
        };
        self.advance();
        let variable = Spanned::new(name.clone(), token.span);
        if self.eat(&TokenKind::Eq).is_none() {
            return Err(self.expected(
                "`=` after the bound symbol",
                Some("write `worst case theta = pi`".into()),
            ));
        }
        let (value, _) = self.expr(0)?;
        Ok(RuleKind::WorstCase { variable, value })
    }

    /// The exponent of `raise to power N`: a nonzero integer, bare or in
    /// parentheses, within ±[`MAX_POWER`], or a fraction `(p/q)`.
    fn rule_exponent(&mut self) -> PResult<RuleKind> {
        let what = "an exponent after `raise to power`, such as `2`, `-1` or `(1/3)`";
        let (value, denom, span) = if let Some(open) = self.eat(&TokenKind::LParen) {
            let value = self.signed_int(what)?;
            let denom = if self.eat(&TokenKind::Slash).is_some() {
                self.root_index()?
            } else {
                1
            };
            let Some(close) = self.eat(&TokenKind::RParen) else {
                return Err(self.expected(
                    "`)` after the exponent",
                    Some("a parenthesised exponent is an integer or a fraction, as in `(-1)` or `(1/3)`".into()),
                ));
            };
            (value.value, denom, open.span.to(close.span))
        } else {
            let value = self.signed_int(what)?;
            (value.value, 1, value.span)
        };
        if value == 0 {
            self.error(
                Diagnostic::error(
                    "zero-power",
                    span,
                    "raising both sides to the power 0 makes them both 1",
                )
                .with_label("exponent 0")
                .with_hint("use a nonzero exponent, such as `2` or `-1`"),
            );
            return Err(Recover);
        }
        let g = gcd(value.unsigned_abs(), u64::from(denom));
        let (value, denom) = (value / g as i64, denom / g as u32);
        Ok(if denom == 1 {
            RuleKind::RaiseToPower(Spanned::new(value, span))
        } else {
            RuleKind::RaiseToFraction(Spanned::new((value, denom), span))
        })
    }

    /// `lhs` or `rhs`, for a limit or the result.
    fn side(&mut self, example: &str) -> PResult<Spanned<Side>> {
        let token = self.peek().clone();
        let side = match &token.kind {
            TokenKind::Ident(w) if w == "lhs" => Side::Lhs,
            TokenKind::Ident(w) if w == "rhs" => Side::Rhs,
            _ => {
                return Err(self.expected(
                    "`lhs` or `rhs`",
                    Some(format!(
                        "say which side of the step's relation is taken, as in {example}"
                    )),
                ))
            }
        };
        self.advance();
        Ok(Spanned::new(side, token.span))
    }

    fn result(&mut self, start: Span) -> PResult<()> {
        let side = self.side("`result rhs of 1.9`")?;
        self.keyword("of", "`of` after the side")?;
        let step = self.step_id("the id of the step whose side is the result")?;
        let span = start.to(self.prev_span());
        if let Some(first) = &self.derivation.result {
            let first = first.span;
            self.error(
                Diagnostic::error("duplicate-result", span, "a second `result`")
                    .with_label("the result is declared again here")
                    .with_related(first, "first declared here")
                    .with_hint("a derivation has one result: keep one `result` line"),
            );
            return Ok(());
        }
        self.derivation.result = Some(ResultDecl { side, step, span });
        Ok(())
    }

    fn limit(&mut self, start: Span) -> PResult<()> {
        let name = self
            .string("the limit's name in quotes, as in `limit \"name\" rhs of 1.9 as x -> 0: …`")?;
        let side = self.side("`limit \"name\" rhs of 1.9 as x -> 0: …`")?;
        self.keyword("of", "`of` after the side")?;
        let step = self.step_id("the id of the step whose side is taken")?;
        self.keyword("as", "`as` after the step id")?;
        let variable = self.ident("the variable of the limit", None)?;
        if self.eat(&TokenKind::Arrow).is_none() {
            return Err(self.expected("`->` after the limit's variable", None));
        }
        let token = self.peek().clone();
        let point =
            match &token.kind {
                TokenKind::Number(n) if *n == 0 => LimitPoint::Zero,
                TokenKind::Ident(w) if w == "inf" => LimitPoint::Infinity,
                _ => return Err(self.expected(
                    "`0` or `inf` after `->`",
                    Some(
                        "limits are taken as the variable tends to `0` (from above) or to `inf`"
                            .into(),
                    ),
                )),
            };
        self.advance();
        let point = Spanned::new(point, token.span);
        if self.eat(&TokenKind::Colon).is_none() {
            return Err(self.expected("`:` before the expected expression", None));
        }
        let (expected, _) = self.expr(0)?;
        // `order N` and `error N`, each at most once, in either order.
        let (mut order, mut error) = (None, None);
        loop {
            let (slot, what, example) = if self.at_keyword("order") {
                (&mut order, "order", "`order 3`")
            } else if self.at_keyword("error") {
                (&mut error, "error", "`error 4`")
            } else {
                break;
            };
            let keyword = self.advance().span;
            if let Some(first) = slot.as_ref().map(|f: &Spanned<u32>| f.span) {
                self.error(
                    Diagnostic::error(
                        "duplicate-attribute",
                        keyword,
                        format!("`{what}` is given twice in this limit"),
                    )
                    .with_label("given again here")
                    .with_related(first, "first given here")
                    .with_hint(format!("keep one `{what}`")),
                );
            }
            let token = self.peek().clone();
            match &token.kind {
                TokenKind::Number(n) if n.is_integer() && *n >= 1 && *n <= MAX_ORDER => {
                    self.advance();
                    let value = n.numer().to_u32().unwrap_or(MAX_ORDER);
                    *slot = Some(Spanned::new(value, token.span));
                }
                _ => {
                    return Err(self.expected(
                        &format!("a whole number after `{what}`"),
                        Some(format!("write e.g. {example}; at most {MAX_ORDER}")),
                    ))
                }
            }
        }
        let span = start.to(self.prev_span());
        self.derivation.limits.push(LimitDecl {
            name,
            side,
            step,
            variable,
            point,
            expected,
            order,
            error,
            span,
        });
        Ok(())
    }

    // ---- small pieces -------------------------------------------------

    fn string(&mut self, what: &str) -> PResult<Spanned<String>> {
        match self.peek_kind().clone() {
            TokenKind::Str(value) => Ok(Spanned::new(value, self.advance().span)),
            _ => Err(self.expected(what, None)),
        }
    }

    fn string_with_hint(&mut self, what: &str, hint: String) -> PResult<Spanned<String>> {
        match self.peek_kind().clone() {
            TokenKind::Str(value) => Ok(Spanned::new(value, self.advance().span)),
            _ => Err(self.expected(what, Some(hint))),
        }
    }

    fn ident(&mut self, what: &str, hint: Option<String>) -> PResult<Spanned<String>> {
        match self.peek_kind().clone() {
            TokenKind::Ident(name) => Ok(Spanned::new(name, self.advance().span)),
            _ => Err(self.expected(what, hint)),
        }
    }

    fn keyword(&mut self, keyword: &str, what: &str) -> PResult<Span> {
        if self.at_keyword(keyword) {
            Ok(self.advance().span)
        } else {
            Err(self.expected(what, None))
        }
    }

    fn step_id(&mut self, what: &str) -> PResult<Spanned<String>> {
        let token = self.peek().clone();
        let text = self.text(token.span);
        let ok = matches!(
            token.kind,
            TokenKind::Number(_) | TokenKind::Ident(_) | TokenKind::Word
        ) && text.split('.').all(|part| {
            !part.is_empty() && part.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
        });
        if ok {
            self.advance();
            Ok(Spanned::new(text.to_string(), token.span))
        } else {
            Err(self.expected(what, Some("step ids are dot-separated parts of letters, digits and `_`, like `1.5.3` or `1.9.root`".into())))
        }
    }

    /// `[+|-] INT` with |value| <= MAX_POWER.
    fn signed_int(&mut self, what: &str) -> PResult<Spanned<i64>> {
        let start = self.peek().span;
        let negative = match self.peek_kind() {
            TokenKind::Minus => {
                self.advance();
                true
            }
            TokenKind::Plus => {
                self.advance();
                false
            }
            _ => false,
        };
        let token = self.peek().clone();
        let TokenKind::Number(n) = &token.kind else {
            return Err(self.expected(
                what,
                Some("exponents are integer literals such as `2` or `-1`, or fractions in parentheses such as `(3/2)`".into()),
            ));
        };
        self.advance();
        let span = start.to(token.span);
        if !n.is_integer() {
            self.error(
                Diagnostic::error(
                    "non-integer-exponent",
                    span,
                    format!("exponent `{}` is not an integer", shorten(self.text(span))),
                )
                .with_label("not an integer")
                .with_hint("write a fractional exponent as a fraction in parentheses: `x^(1/2)`, `H^(3/2)`"),
            );
            return Err(Recover);
        }
        let magnitude = n.numer().to_i64().filter(|m| *m <= MAX_POWER);
        let Some(magnitude) = magnitude else {
            self.error(
                Diagnostic::error(
                    "exponent-too-large",
                    span,
                    format!("exponent `{}` is too large", shorten(self.text(span))),
                )
                .with_label(format!("at most {MAX_POWER} in absolute value"))
                .with_hint(format!(
                    "exponents are limited to ±{MAX_POWER} so that exact expansion stays small; \
                     introduce a symbol for the power, or split the step"
                )),
            );
            return Err(Recover);
        };
        Ok(Spanned::new(
            if negative { -magnitude } else { magnitude },
            span,
        ))
    }

    // ---- relations and expressions ------------------------------------

    fn relation(&mut self) -> PResult<Relation> {
        let (mut lhs, _) = self.expr(0)?;
        let mut unit = self.unit_suffix(&mut lhs, Side::Lhs)?;
        let op = match self.relop() {
            Some(op) => op,
            None => {
                let token = self.peek().clone();
                if token.kind != TokenKind::Invalid {
                    let found = self.describe(&token);
                    let mut d = Diagnostic::error(
                        "missing-relation",
                        token.span,
                        format!("expected a comparison (`=`, `<`, `<=`, `>`, `>=`) after the expression, found {found}"),
                    )
                    .with_label("expected `=`, `<`, `<=`, `>` or `>=`")
                    .with_related(lhs.span, "this expression is not compared with anything");
                    let hint = match token.kind {
                        TokenKind::Ident(_) | TokenKind::Number(_) | TokenKind::LParen | TokenKind::Word
                            if !token.first_on_line && !self.at_justification_keyword() =>
                        {
                            "is an operator such as `*` missing? There is no implicit multiplication"
                        }
                        _ => "a step or assumption states a relation, such as `lhs = rhs` or `lhs < rhs`",
                    };
                    d = d.with_hint(hint);
                    self.error(d);
                }
                return Err(Recover);
            }
        };
        let (mut rhs, _) = self.expr(0)?;
        if let Some(u) = self.unit_suffix(&mut rhs, Side::Rhs)? {
            if let Some(first) = &unit {
                self.error(
                    Diagnostic::error(
                        "two-units",
                        u.span,
                        "a relation may give a unit to one side's number only",
                    )
                    .with_label("second unit")
                    .with_related(first.span, "first unit")
                    .with_hint(
                        "give one side's number its unit; the other side takes its dimension \
                         from its symbols (to relate two bare quantities, such as \
                         `6371 km = 6.371e6 m`, name one with a symbol)",
                    ),
                );
                return Err(Recover);
            }
            unit = Some(u);
        }
        if let Some(extra) = self.relop() {
            self.error(
                Diagnostic::error(
                    "chained-relation",
                    extra.span,
                    "a relation has exactly one comparison",
                )
                .with_label("second comparison")
                .with_related(op.span, "first comparison")
                .with_hint("write `a < b < c` as two steps, `a < b` and `b < c`"),
            );
            return Err(Recover);
        }
        let span = lhs.span.to(self.prev_span());
        Ok(Relation {
            lhs,
            op,
            rhs,
            span,
            unit,
        })
    }

    /// A unit after a side that is a number (`9.81 m s^-2`, `5.97e24 kg`,
    /// `6371 km`), in the unit syntax of the scenes (`src/scene/units.rs`):
    /// the number is converted to SI exactly (a power of ten), and the
    /// unit's dimension kept for the dimensional check.
    fn unit_suffix(&mut self, side: &mut Expr, which: Side) -> PResult<Option<UnitSuffix>> {
        let mut names = Vec::new();
        side.collect_symbols(&mut names);
        let starts = matches!(self.peek_kind(), TokenKind::Ident(w)
            if !self.peek().first_on_line && !self.at_justification_keyword()
                && !STATEMENT_KEYWORDS.contains(&w.as_str()));
        if !names.is_empty() || !starts {
            return Ok(None);
        }
        let saved = self.pos;
        let first = self.peek().span;
        let mut last = first;
        let mut after_caret = false;
        loop {
            let token = self.peek().clone();
            let part = match &token.kind {
                TokenKind::Ident(w) => {
                    !token.first_on_line
                        && !JUSTIFICATION_KEYWORDS.contains(&w.as_str())
                        && !STATEMENT_KEYWORDS.contains(&w.as_str())
                }
                TokenKind::Caret | TokenKind::Slash | TokenKind::Star => true,
                TokenKind::LParen | TokenKind::RParen => true,
                TokenKind::Minus | TokenKind::Number(_) => after_caret,
                _ => false,
            };
            if !part {
                break;
            }
            after_caret = matches!(token.kind, TokenKind::Caret)
                || (after_caret && token.kind == TokenKind::Minus);
            last = self.advance().span;
        }
        let span = first.to(last);
        let text = self.text(span).to_string();
        // A word that is no unit is left to the relation's own errors (a
        // missing `*`, most likely).
        let Ok((shift, dimension)) = crate::units::parse_unit(&text) else {
            self.pos = saved;
            return Ok(None);
        };
        let scale = if shift >= 0 {
            rug::Rational::from(rug::Integer::from(rug::Integer::u_pow_u(
                10,
                shift.unsigned_abs(),
            )))
        } else {
            rug::Rational::from((
                rug::Integer::from(1),
                rug::Integer::from(rug::Integer::u_pow_u(10, shift.unsigned_abs())),
            ))
        };
        let number = Expr {
            kind: ExprKind::Number(scale.clone()),
            span,
        };
        let value = std::mem::replace(
            side,
            Expr {
                kind: ExprKind::Number(rug::Rational::new()),
                span,
            },
        );
        let whole = value.span.to(span);
        *side = match (shift, value.kind) {
            (0, kind) => Expr { kind, span: whole },
            // A plain number takes the power of ten in (`6371 km` is 6371000).
            (_, ExprKind::Number(q)) => Expr {
                kind: ExprKind::Number(q * scale),
                span: whole,
            },
            (_, kind) => Expr {
                kind: ExprKind::Mul(
                    Box::new(Expr {
                        kind,
                        span: value.span,
                    }),
                    Box::new(number),
                ),
                span: whole,
            },
        };
        side.span = whole;
        let factors = [("kg", dimension.kg), ("m", dimension.m), ("s", dimension.s)]
            .into_iter()
            .filter(|(_, e)| *e != 0)
            .map(|(u, e)| UnitFactor {
                unit: u.to_string(),
                exponent: e,
                span,
            })
            .collect();
        Ok(Some(UnitSuffix {
            side: which,
            dimension: factors,
            span,
        }))
    }

    fn at_justification_keyword(&self) -> bool {
        JUSTIFICATION_KEYWORDS.iter().any(|k| self.at_keyword(k))
    }

    fn relop(&mut self) -> Option<Spanned<RelOp>> {
        let op = match self.peek_kind() {
            TokenKind::Eq => RelOp::Eq,
            TokenKind::Lt => RelOp::Lt,
            TokenKind::Le => RelOp::Le,
            TokenKind::Gt => RelOp::Gt,
            TokenKind::Ge => RelOp::Ge,
            TokenKind::Ne => RelOp::Ne,
            TokenKind::Approx => RelOp::Approx,
            _ => return None,
        };
        Some(Spanned::new(op, self.advance().span))
    }

    /// Check the height of a node about to be built.
    fn height(&mut self, height: u32, span: Span) -> PResult<u32> {
        if height > MAX_HEIGHT {
            self.error(
                Diagnostic::error(
                    "too-deep",
                    span,
                    format!(
                        "expression too large: its operations nest more than {MAX_HEIGHT} deep \
                         (a sum or product of n terms counts n)"
                    ),
                )
                .with_label("too many operations in one expression")
                .with_hint(format!(
                    "at most {MAX_HEIGHT} terms in one sum or product; split the relation over \
                     several steps"
                )),
            );
            return Err(Recover);
        }
        Ok(height)
    }

    /// Refuse to nest deeper than MAX_NESTING, before recursing.
    fn nest(&mut self, depth: usize) -> PResult<usize> {
        if depth >= MAX_NESTING {
            let span = self.peek().span;
            self.error(
                Diagnostic::error(
                    "too-deep",
                    span,
                    format!("expression nested too deeply: more than {MAX_NESTING} levels"),
                )
                .with_label("nesting limit reached here")
                .with_hint("parentheses, `sqrt`, `abs` and unary minus may nest at most 64 deep; simplify or split the step"),
            );
            return Err(Recover);
        }
        Ok(depth + 1)
    }

    fn expr(&mut self, depth: usize) -> PResult<Measured> {
        let (mut lhs, mut height) = self.term(depth)?;
        loop {
            let add = match self.peek_kind() {
                TokenKind::Plus => true,
                TokenKind::Minus => false,
                _ => break,
            };
            self.advance();
            let (rhs, h) = self.term(depth)?;
            let span = lhs.span.to(rhs.span);
            height = self.height(height.max(h) + 1, span)?;
            let (l, r) = (Box::new(lhs), Box::new(rhs));
            let kind = if add {
                ExprKind::Add(l, r)
            } else {
                ExprKind::Sub(l, r)
            };
            lhs = Expr { kind, span };
        }
        Ok((lhs, height))
    }

    fn term(&mut self, depth: usize) -> PResult<Measured> {
        let (mut lhs, mut height) = self.unary(depth)?;
        loop {
            let mul = match self.peek_kind() {
                TokenKind::Star => true,
                TokenKind::Slash => false,
                _ => break,
            };
            self.advance();
            let (rhs, h) = self.unary(depth)?;
            let span = lhs.span.to(rhs.span);
            height = self.height(height.max(h) + 1, span)?;
            let (l, r) = (Box::new(lhs), Box::new(rhs));
            let kind = if mul {
                ExprKind::Mul(l, r)
            } else {
                ExprKind::Div(l, r)
            };
            lhs = Expr { kind, span };
        }
        Ok((lhs, height))
    }

    fn unary(&mut self, depth: usize) -> PResult<Measured> {
        if self.peek_kind() == &TokenKind::Minus {
            let inner_depth = self.nest(depth)?;
            let minus = self.advance().span;
            let (inner, h) = self.unary(inner_depth)?;
            let span = minus.to(inner.span);
            let height = self.height(h + 1, span)?;
            return Ok((
                Expr {
                    kind: ExprKind::Neg(Box::new(inner)),
                    span,
                },
                height,
            ));
        }
        self.power(depth)
    }

    fn power(&mut self, depth: usize) -> PResult<Measured> {
        let (base, h) = self.atom(depth)?;
        let Some(caret) = self.eat(&TokenKind::Caret) else {
            return Ok((base, h));
        };
        let (numer, denom, exponent_span) = if let Some(open) = self.eat(&TokenKind::LParen) {
            let value = self.signed_int("an integer or a fraction `p/q` after `(`")?;
            let denom = if self.eat(&TokenKind::Slash).is_some() {
                self.root_index()?
            } else {
                1
            };
            let Some(close) = self.eat(&TokenKind::RParen) else {
                return Err(self.expected(
                    "`)` after the exponent",
                    Some(
                        "a parenthesised exponent is an integer or a fraction of two integers, \
                         as in `x^(-2)` or `H^(3/2)`"
                            .into(),
                    ),
                ));
            };
            (value.value, denom, open.span.to(close.span))
        } else {
            let value = self.signed_int("an integer exponent after `^`")?;
            (value.value, 1, value.span)
        };
        let span = base.span.to(exponent_span);
        if let Some(second) = self.eat(&TokenKind::Caret) {
            self.error(
                Diagnostic::error(
                    "chained-power",
                    second.span,
                    "a power cannot be raised to a power without parentheses",
                )
                .with_label("second `^`")
                .with_related(caret.span, "first `^`")
                .with_hint(format!(
                    "write `({})^…` to raise the power",
                    shorten(self.text(span))
                )),
            );
            return Err(Recover);
        }
        let height = self.height(h + 1, span)?;
        // p/q in lowest terms: x^(p/q) is the q-th root of x raised to p.
        let g = gcd(numer.unsigned_abs(), u64::from(denom));
        let (numer, denom) = (numer / g as i64, denom / g as u32);
        let base = if denom == 1 {
            base
        } else {
            let root = Spanned::new(Func::Root(denom), exponent_span);
            let kind = ExprKind::Call(root, Box::new(base));
            if numer == 1 {
                return Ok((Expr { kind, span }, height));
            }
            Expr { kind, span }
        };
        Ok((
            Expr {
                kind: ExprKind::Pow(Box::new(base), Spanned::new(numer, exponent_span)),
                span,
            },
            height,
        ))
    }

    /// The denominator `q` of a fractional exponent `p/q`: 2 ≤ q ≤ MAX_ROOT.
    fn root_index(&mut self) -> PResult<u32> {
        let token = self.peek().clone();
        let index = match &token.kind {
            TokenKind::Number(n) if n.is_integer() => n.numer().to_u32(),
            _ => None,
        };
        match index {
            Some(q) if (1..=MAX_ROOT).contains(&q) => {
                self.advance();
                Ok(q)
            }
            _ => {
                self.error(
                    Diagnostic::error(
                        "bad-root-index",
                        token.span,
                        format!(
                            "`{}` cannot be the denominator of a fractional exponent (the root index)",
                            shorten(self.text(token.span))
                        ),
                    )
                    .with_label(format!("a whole number from 1 to {MAX_ROOT}"))
                    .with_hint(
                        "write a fractional exponent as `x^(p/q)`, e.g. `H^(3/2)` or `x^(1/3)`",
                    ),
                );
                Err(Recover)
            }
        }
    }

    fn atom(&mut self, depth: usize) -> PResult<Measured> {
        let token = self.peek().clone();
        match &token.kind {
            TokenKind::Number(n) => {
                self.advance();
                Ok((
                    Expr {
                        kind: ExprKind::Number(n.clone()),
                        span: token.span,
                    },
                    1,
                ))
            }
            TokenKind::Ident(name)
                if Func::named(name).is_some()
                    && (matches!(name.as_str(), "sqrt" | "abs")
                        || matches!(self.peek_nth_kind(1), Some(TokenKind::LParen))) =>
            {
                let func = Func::named(name).expect("checked above");
                self.advance();
                let inner_depth = self.nest(depth)?;
                let Some(open) = self.eat(&TokenKind::LParen) else {
                    return Err(self.expected(
                        &format!("`(` after `{name}`"),
                        Some(format!(
                            "functions take their argument in parentheses: `{name}(x)`"
                        )),
                    ));
                };
                let (arg, h) = self.expr(inner_depth)?;
                self.close_paren(open.span)?;
                let span = token.span.to(self.prev_span());
                let height = self.height(h + 1, span)?;
                let func = Spanned::new(func, token.span);
                Ok((
                    Expr {
                        kind: ExprKind::Call(func, Box::new(arg)),
                        span,
                    },
                    height,
                ))
            }
            TokenKind::Ident(name) if !JUSTIFICATION_KEYWORDS.contains(&name.as_str()) => {
                self.advance();
                Ok((
                    Expr {
                        kind: ExprKind::Symbol(name.clone()),
                        span: token.span,
                    },
                    1,
                ))
            }
            TokenKind::LParen => {
                let inner_depth = self.nest(depth)?;
                let open = self.advance().span;
                let (mut inner, h) = self.expr(inner_depth)?;
                self.close_paren(open)?;
                inner.span = open.to(self.prev_span());
                Ok((inner, h))
            }
            _ => {
                // Name the previous token only when it asks for an operand.
                let what = match self.pos.checked_sub(1).map(|i| &self.tokens[i]) {
                    Some(prev) if self.asks_for_operand(prev) => {
                        format!("an expression after `{}`", shorten(self.text(prev.span)))
                    }
                    _ => "an expression".to_string(),
                };
                let hint = self.expression_hint(&token);
                Err(self.expected(&what, hint))
            }
        }
    }

    /// Whether `token` must be followed by an operand: an operator, `(`, `:`
    /// or a keyword taking an expression.
    fn asks_for_operand(&self, token: &Token) -> bool {
        use TokenKind::*;
        match &token.kind {
            Plus | Minus | Star | Slash | Caret | LParen | Comma | Colon | Eq | Lt | Le | Gt
            | Ge | Ne | Arrow => true,
            Ident(word) => matches!(word.as_str(), "by" | "add" | "subtract"),
            _ => false,
        }
    }

    fn expression_hint(&self, token: &Token) -> Option<String> {
        let text = self.text(token.span);
        match token.kind {
            TokenKind::Plus => Some("there is no unary `+`; drop it".into()),
            TokenKind::RParen => Some("an operand is missing before this `)`".into()),
            TokenKind::Star | TokenKind::Slash | TokenKind::Caret => Some(format!(
                "two operators in a row: an operand is missing before this `{text}`"
            )),
            TokenKind::Eq
            | TokenKind::Lt
            | TokenKind::Le
            | TokenKind::Gt
            | TokenKind::Ge
            | TokenKind::Ne => Some(format!(
                "a relation compares exactly two expressions: an operand is missing \
                     before this `{text}`, or it is one relation too many"
            )),
            TokenKind::Ident(_) => Some(format!(
                "`{text}` is a keyword: is the expression before it missing?"
            )),
            TokenKind::Str(_) => {
                Some("strings are not expressions; a step's title comes right after its id".into())
            }
            TokenKind::Word => {
                // `2x`: a number run into a name; `1.5.3`: a step id.
                let name = text.trim_start_matches(|c: char| c.is_ascii_digit() || c == '.');
                let number = &text[..text.len() - name.len()];
                if !number.is_empty() && !name.is_empty() && !name.contains('.') {
                    Some(format!(
                        "there is no implicit multiplication: write `{}*{}`",
                        shorten(number),
                        shorten(name)
                    ))
                } else {
                    Some(
                        "step ids such as `1.5.3` appear only after `step`, `from`, `,` and `of`"
                            .into(),
                    )
                }
            }
            _ if token.first_on_line && self.at_statement_start() => Some(format!(
                "the expression ends before this `{text}`: is a term missing?"
            )),
            _ => None,
        }
    }

    fn close_paren(&mut self, open: Span) -> PResult<()> {
        if self.eat(&TokenKind::RParen).is_some() {
            return Ok(());
        }
        let token = self.peek().clone();
        if token.kind != TokenKind::Invalid {
            let found = self.describe(&token);
            self.error(
                Diagnostic::error(
                    "unclosed-paren",
                    token.span,
                    format!("expected `)` or an operator, found {found}"),
                )
                .with_label("expected `)`")
                .with_related(open, "to close this `(`")
                .with_hint("every `(` needs a matching `)`"),
            );
        }
        Err(Recover)
    }
}

/// The candidate nearest to `name` by edit distance, if it is near enough to
/// be a plausible typo.
pub(crate) fn nearest<'c>(
    name: &str,
    candidates: impl Iterator<Item = &'c str>,
) -> Option<&'c str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .map(|c| (edit_distance(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Edit distance counting insertions, deletions, substitutions and swaps of
/// adjacent characters (optimal string alignment), by characters; inputs
/// are cut to 64 characters, as they are names.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().take(64).collect();
    let b: Vec<char> = b.chars().take(64).collect();
    let width = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * width];
    for (i, cell) in d.iter_mut().step_by(width).enumerate() {
        *cell = i;
    }
    for (j, cell) in d.iter_mut().take(width).enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[(i - 1) * width + j] + 1)
                .min(d[i * width + j - 1] + 1)
                .min(d[(i - 1) * width + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * width + j - 2] + 1);
            }
            d[i * width + j] = best;
        }
    }
    d[a.len() * width + b.len()]
}

/// Common derived units, written in SI base units.
fn derived_unit(unit: &str) -> Option<&'static str> {
    Some(match unit {
        "N" => "kg m s^-2",
        "Pa" => "kg m^-1 s^-2",
        "J" => "kg m^2 s^-2",
        "W" => "kg m^2 s^-3",
        "Hz" => "s^-1",
        "g" => "kg (with the value scaled)",
        "cm" | "mm" | "km" => "m (with the value scaled)",
        "degC" | "C" | "celsius" => "K",
        _ => return None,
    })
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.max(1)
}
