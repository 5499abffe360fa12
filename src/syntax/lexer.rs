//! The lexer: turns a derivation's source text into tokens with spans.
//!
//! It is responsible for everything below the grammar: whitespace and `#`
//! comments, string literals and their escapes, exact number literals (with
//! limits on their size), identifiers, step ids and operators. It never
//! stops at an error: a bad character or literal becomes an
//! [`TokenKind::Invalid`] token plus a diagnostic, and lexing goes on, so the
//! parser can report the file's other errors too.
//!
//! ```text
//! token   ::= STRING | NUMBER | IDENT | WORD | operator
//! STRING  ::= '"' { char | '\"' | '\\' } '"'          (on one line)
//! NUMBER  ::= DIGITS [ "." DIGITS ] [ ("e"|"E") ["+"|"-"] DIGITS ]
//! IDENT   ::= [A-Za-z_] [A-Za-z0-9_]*
//! WORD    ::= part { "." part }    part ::= [A-Za-z0-9_]+   (e.g. 1.5.3)
//! operator ::= + - * / ^ ( ) , : = < <= > >= != ->
//!              | "≤" | "≥" | "≠" | "·"             (the same as <= >= != *)
//! ```
//!
//! A UTF-8 byte-order mark (U+FEFF) is skipped at the very start of the
//! file, where editors put it; anywhere else it is an invisible character
//! and refused.
//!
//! Step ids and decimal numbers overlap (`1.8` is both), so the lexer keeps
//! the token's text reachable through its span and the parser decides by
//! context: after `step`, `from`, `,` (in premise lists) and `of` it reads any
//! of NUMBER, IDENT, WORD as a step id; inside expressions only NUMBER and
//! IDENT are meaningful.

use super::diagnostic::Diagnostic;
use super::span::Span;
use rug::{Integer, Rational};

/// Most significant digits a number literal may have.
pub(crate) const MAX_DIGITS: usize = 1000;
/// Most errors reported for one file.
pub(crate) const MAX_ERRORS: usize = 100;
/// Largest absolute decimal exponent a number literal may have.
pub(crate) const MAX_EXPONENT: i64 = 400;

/// What kind of token, with its value where it has one.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum TokenKind {
    /// A string literal, escapes resolved.
    Str(String),
    /// An exact number literal.
    Number(Rational),
    /// An identifier (also every keyword: they are contextual).
    Ident(String),
    /// A dotted word such as `1.5.3` or `1.9.root`; its text is the span's.
    Word,
    /// `+`
    Plus,
    /// `-`
    Minus,
    /// `*`
    Star,
    /// `/`
    Slash,
    /// `^`
    Caret,
    /// `(`
    LParen,
    /// `)`
    RParen,
    /// `[`
    LBracket,
    /// `]`
    RBracket,
    /// `,`
    Comma,
    /// `:`
    Colon,
    /// `=`
    Eq,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `!=` or `≠`
    Ne,
    /// `->`
    Arrow,
    /// `≈` or `~=`
    Approx,
    /// Something the lexer already reported as an error.
    Invalid,
    /// The end of the input.
    Eof,
}

/// A token, where it was written, and whether it starts a line.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Where it is.
    pub span: Span,
    /// Whether no other token precedes it on its line (used to find the next
    /// statement when recovering from an error).
    pub first_on_line: bool,
}

/// Split `source` into tokens, ending with one [`TokenKind::Eof`]; errors are
/// returned alongside, each bad spot being an [`TokenKind::Invalid`] token.
/// At most this many control characters are reported, one diagnostic each.
const MAX_CONTROL_REPORTS: usize = 5;

/// The byte-order mark, accepted as the first character of a file only.
const BYTE_ORDER_MARK: char = '\u{feff}';

/// A control character other than tab, line feed and carriage return.
pub(crate) fn is_forbidden_control(c: char) -> bool {
    c.is_control() && !matches!(c, '\t' | '\n' | '\r')
}

pub(crate) fn lex(source: &str) -> (Vec<Token>, Vec<Diagnostic>) {
    let mut lexer = Lexer {
        src: source,
        pos: 0,
        line_has_token: false,
        tokens: Vec::new(),
        errors: Vec::new(),
    };
    lexer.run();
    (lexer.tokens, lexer.errors)
}

struct Lexer<'a> {
    src: &'a str,
    pos: usize,
    line_has_token: bool,
    tokens: Vec<Token>,
    errors: Vec<Diagnostic>,
}

fn is_word_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

impl Lexer<'_> {
    /// Record an error; past [`MAX_ERRORS`] the rest are dropped (the file
    /// is hopeless by then, and memory stays bounded).
    fn report(&mut self, d: Diagnostic) {
        if self.errors.len() < MAX_ERRORS {
            self.errors.push(d);
        }
    }

    fn peek(&self) -> Option<char> {
        self.src[self.pos..].chars().next()
    }

    fn peek_at(&self, offset: usize) -> Option<char> {
        self.src.get(self.pos + offset..)?.chars().next()
    }

    fn push(&mut self, kind: TokenKind, start: usize) {
        self.tokens.push(Token {
            kind,
            span: Span::new(start, self.pos),
            first_on_line: !self.line_has_token,
        });
        self.line_has_token = true;
    }

    fn run(&mut self) {
        self.report_control_characters();
        self.report_stray_byte_order_marks();
        if self.src.starts_with(BYTE_ORDER_MARK) {
            self.pos = BYTE_ORDER_MARK.len_utf8();
        }
        while let Some(c) = self.peek() {
            let start = self.pos;
            match c {
                '\n' => {
                    self.pos += 1;
                    self.line_has_token = false;
                }
                c if c.is_whitespace() => self.pos += c.len_utf8(),
                // Already reported, wherever it is.
                BYTE_ORDER_MARK => self.pos += c.len_utf8(),
                '#' => {
                    let rest = &self.src[self.pos..];
                    self.pos += rest.find('\n').unwrap_or(rest.len());
                }
                '"' => self.string(),
                c if is_word_char(c) => self.word(),
                _ => {
                    self.pos += c.len_utf8();
                    let two = self.peek();
                    let kind = match (c, two) {
                        ('<', Some('=')) => Some(TokenKind::Le),
                        ('>', Some('=')) => Some(TokenKind::Ge),
                        ('-', Some('>')) => Some(TokenKind::Arrow),
                        ('!', Some('=')) => Some(TokenKind::Ne),
                        ('~', Some('=')) => Some(TokenKind::Approx),
                        _ => None,
                    };
                    if let Some(kind) = kind {
                        self.pos += 1;
                        self.push(kind, start);
                        continue;
                    }
                    let kind = match c {
                        '+' => TokenKind::Plus,
                        '-' => TokenKind::Minus,
                        '*' => TokenKind::Star,
                        '/' => TokenKind::Slash,
                        '^' => TokenKind::Caret,
                        '(' => TokenKind::LParen,
                        ')' => TokenKind::RParen,
                        '[' => TokenKind::LBracket,
                        ']' => TokenKind::RBracket,
                        ',' => TokenKind::Comma,
                        ':' => TokenKind::Colon,
                        '=' => TokenKind::Eq,
                        '<' => TokenKind::Lt,
                        '>' => TokenKind::Gt,
                        '≤' => TokenKind::Le,
                        '≥' => TokenKind::Ge,
                        '≠' => TokenKind::Ne,
                        '≈' => TokenKind::Approx,
                        '·' => TokenKind::Star,
                        _ => {
                            self.unknown_char(c, start);
                            TokenKind::Invalid
                        }
                    };
                    self.push(kind, start);
                }
            }
        }
        let end = self.src.len();
        self.tokens.push(Token {
            kind: TokenKind::Eof,
            span: Span::new(end, end),
            first_on_line: true,
        });
    }

    fn unknown_char(&mut self, c: char, start: usize) {
        let span = Span::new(start, self.pos);
        let mut d = Diagnostic::error(
            "unknown-character",
            span,
            format!("unexpected character `{c}`"),
        )
        .with_label("not part of the derivation language");
        d = match c {
            '×' => d.with_hint("write `*` (or `·`) for multiplication"),
            '−' => d.with_hint("write the ASCII `-` for minus"),
            '√' => d.with_hint("write `sqrt(x)` for a square root"),
            '[' | ']' | '{' | '}' => d.with_hint("only round parentheses `(` `)` group expressions"),
            c if !c.is_ascii() => d.with_hint(
                "names are ASCII; declare `symbol sigma \"…\" display \"σ\" …` to show a Greek letter",
            ),
            '!' => d.with_hint("write `!=` (or `≠`) for \"not equal\""),
            _ => d.with_hint("operators are + - * / ^ ( ) , : = < <= > >= != ->"),
        };
        self.report(d);
    }

    /// Control characters (terminal escape sequences among them) are refused
    /// anywhere in the file, comments included: text from a derivation is
    /// echoed to terminals, where they would act instead of being shown.
    fn report_control_characters(&mut self) {
        let bad: Vec<(usize, char)> = self
            .src
            .char_indices()
            .filter(|&(_, c)| is_forbidden_control(c))
            .collect();
        for &(at, c) in bad.iter().take(MAX_CONTROL_REPORTS) {
            self.report(
                Diagnostic::error(
                    "control-character",
                    Span::new(at, at + c.len_utf8()),
                    format!("control character U+{:04X} in the file", c as u32),
                )
                .with_label("not plain text")
                .with_hint(
                    "a derivation is plain text: remove the character (tabs and line breaks \
                     are the only control characters allowed)",
                ),
            );
        }
    }

    /// A byte-order mark after the first character is refused wherever it
    /// is, strings and comments included: it is invisible, so the text
    /// shown would not be the text read.
    fn report_stray_byte_order_marks(&mut self) {
        let stray: Vec<usize> = self
            .src
            .char_indices()
            .filter(|&(at, c)| c == BYTE_ORDER_MARK && at > 0)
            .map(|(at, _)| at)
            .collect();
        for at in stray.into_iter().take(MAX_CONTROL_REPORTS) {
            self.report(
                Diagnostic::error(
                    "byte-order-mark",
                    Span::new(at, at + BYTE_ORDER_MARK.len_utf8()),
                    "byte-order mark (U+FEFF) inside the file",
                )
                .with_label("invisible character")
                .with_hint(
                    "a byte-order mark is allowed only as the file's first character; remove \
                     this one",
                ),
            );
        }
    }

    fn string(&mut self) {
        let start = self.pos;
        self.pos += 1; // opening quote
        let mut value = String::new();
        let mut bad_escape = false;
        loop {
            match self.peek() {
                None | Some('\n') => {
                    let span = Span::new(start, self.pos);
                    self.report(
                        Diagnostic::error("unterminated-string", span, "unterminated string")
                            .with_label("this string is never closed")
                            .with_hint(
                                "close it with `\"` on the same line; strings cannot span lines",
                            ),
                    );
                    self.push(TokenKind::Invalid, start);
                    return;
                }
                Some('"') => {
                    self.pos += 1;
                    break;
                }
                Some('\\') => {
                    let esc_start = self.pos;
                    self.pos += 1;
                    match self.peek() {
                        Some(c @ ('"' | '\\')) => {
                            value.push(c);
                            self.pos += 1;
                        }
                        Some('\n') | None => {}
                        Some(c) => {
                            self.pos += c.len_utf8();
                            bad_escape = true;
                            self.report(
                                Diagnostic::error(
                                    "unknown-escape",
                                    Span::new(esc_start, self.pos),
                                    format!("unknown escape `\\{c}` in a string"),
                                )
                                .with_label("not a valid escape")
                                .with_hint("the only escapes are `\\\"` and `\\\\`"),
                            );
                        }
                    }
                }
                Some(c) => {
                    value.push(c);
                    self.pos += c.len_utf8();
                }
            }
        }
        let kind = if bad_escape {
            TokenKind::Invalid
        } else {
            TokenKind::Str(value)
        };
        self.push(kind, start);
    }

    /// A maximal run of `[A-Za-z0-9_.]`, plus the sign of an exponent when the
    /// run so far is a number's mantissa followed by `e`/`E`.
    fn word(&mut self) {
        let start = self.pos;
        while let Some(c) = self.peek() {
            let exponent_sign = (c == '+' || c == '-')
                && matches!(self.peek_at(1), Some(d) if d.is_ascii_digit())
                && is_mantissa_then_e(&self.src[start..self.pos]);
            if is_word_char(c) || c == '.' || exponent_sign {
                self.pos += 1;
            } else {
                break;
            }
        }
        let text = &self.src[start..self.pos];
        let span = Span::new(start, self.pos);
        let first = text.as_bytes()[0];
        let kind = if first.is_ascii_digit() && is_number_shape(text) {
            match number_value(text, span) {
                Ok(value) => TokenKind::Number(value),
                Err(d) => {
                    self.report(*d);
                    TokenKind::Invalid
                }
            }
        } else if !text.contains('.') && !first.is_ascii_digit() {
            TokenKind::Ident(text.to_string())
        } else if text.split('.').all(|part| !part.is_empty()) && !text.contains(['+', '-']) {
            TokenKind::Word
        } else {
            self.report(
                Diagnostic::error(
                    "malformed-number",
                    span,
                    format!("malformed number `{text}`"),
                )
                .with_label("not a number, a name or a step id")
                .with_hint(
                    "numbers look like `2`, `0.5`, `1e-3` or `2.5E+4`; step ids like `1.5.3`",
                ),
            );
            TokenKind::Invalid
        };
        self.push(kind, start);
    }
}

/// `DIGITS [. DIGITS] (e|E)`, i.e. a mantissa about to take an exponent sign.
fn is_mantissa_then_e(text: &str) -> bool {
    let Some(mantissa) = text.strip_suffix(['e', 'E']) else {
        return false;
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, "0"));
    !int.is_empty()
        && !frac.is_empty()
        && int.bytes().all(|b| b.is_ascii_digit())
        && frac.bytes().all(|b| b.is_ascii_digit())
}

/// Whether `text` matches `NUMBER` (see the module doc).
fn is_number_shape(text: &str) -> bool {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], Some(&text[i + 1..])),
        None => (text, None),
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let mantissa_ok = match mantissa.split_once('.') {
        Some((int, frac)) => digits(int) && digits(frac),
        None => digits(mantissa),
    };
    let exponent_ok = match exponent {
        None => true,
        Some(e) => digits(e.strip_prefix(['+', '-']).unwrap_or(e)),
    };
    mantissa_ok && exponent_ok
}

/// The exact value of a literal that [`is_number_shape`], within the limits.
fn number_value(text: &str, span: Span) -> Result<Rational, Box<Diagnostic>> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], &text[i + 1..]),
        None => (text, "0"),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = format!("{int}{frac}");
    if digits.len() > MAX_DIGITS {
        return Err(Box::new(
            Diagnostic::error(
                "number-too-long",
                span,
                format!(
                    "number literal has {} digits, more than {MAX_DIGITS}",
                    digits.len()
                ),
            )
            .with_label("too many digits")
            .with_hint("write it with an exponent, or as a product of shorter numbers"),
        ));
    }
    let exp_digits = exponent.trim_start_matches(['+', '-']);
    let negative = exponent.starts_with('-');
    // Compare digit strings first so that a huge exponent cannot overflow.
    let exp_abs = exp_digits.trim_start_matches('0');
    let too_large = || {
        let shown: String = text.chars().take(40).collect();
        let ellipsis = if shown.len() < text.len() { "…" } else { "" };
        Box::new(
            Diagnostic::error(
                "number-too-large",
                span,
                format!("the exponent of `{shown}{ellipsis}` is out of range"),
            )
            .with_label("exponent too large")
            .with_hint(format!(
                "exponents of number literals must lie between -{MAX_EXPONENT} and {MAX_EXPONENT}"
            )),
        )
    };
    if exp_abs.len() > 4 {
        return Err(too_large());
    }
    let exp_abs: i64 = if exp_abs.is_empty() {
        0
    } else {
        exp_abs.parse().map_err(|_| too_large())?
    };
    if exp_abs > MAX_EXPONENT {
        return Err(too_large());
    }
    let exp = if negative { -exp_abs } else { exp_abs };
    let scale = exp - frac.len() as i64;
    let numerator = Integer::from_str_radix(&digits, 10).map_err(|_| too_large())?;
    let power = Integer::from(Integer::u_pow_u(10, scale.unsigned_abs() as u32));
    Ok(if scale >= 0 {
        Rational::from(numerator * power)
    } else {
        Rational::from((numerator, power))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<TokenKind> {
        let (tokens, errors) = lex(src);
        assert!(errors.is_empty(), "{errors:?}");
        tokens.into_iter().map(|t| t.kind).collect()
    }

    fn number(src: &str) -> Rational {
        match kinds(src).as_slice() {
            [TokenKind::Number(n), TokenKind::Eof] => n.clone(),
            other => panic!("not one number: {other:?}"),
        }
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(number("0.5"), Rational::from((1, 2)));
        assert_eq!(number("1e-3"), Rational::from((1, 1000)));
        assert_eq!(number("2.5E+4"), Rational::from(25000));
        assert_eq!(number("0.1"), Rational::from((1, 10)));
        assert_eq!(number("007"), Rational::from(7));
        assert_eq!(number("1.25e1"), Rational::from((25, 2)));
    }

    #[test]
    fn step_ids_are_words() {
        assert_eq!(kinds("1.5.3"), vec![TokenKind::Word, TokenKind::Eof]);
        assert_eq!(kinds("1.9.root"), vec![TokenKind::Word, TokenKind::Eof]);
    }

    #[test]
    fn operators_and_first_on_line() {
        let (tokens, errors) = lex("a <= b -> c\n  >= # comment\n x");
        assert!(errors.is_empty());
        let kinds: Vec<_> = tokens.iter().map(|t| t.kind.clone()).collect();
        assert_eq!(
            kinds,
            vec![
                TokenKind::Ident("a".into()),
                TokenKind::Le,
                TokenKind::Ident("b".into()),
                TokenKind::Arrow,
                TokenKind::Ident("c".into()),
                TokenKind::Ge,
                TokenKind::Ident("x".into()),
                TokenKind::Eof,
            ]
        );
        let first: Vec<_> = tokens.iter().map(|t| t.first_on_line).collect();
        assert_eq!(
            first,
            vec![true, false, false, false, false, true, true, true]
        );
    }

    #[test]
    fn strings_and_escapes() {
        assert_eq!(
            kinds(r#""a \"q\" \\ σ""#),
            vec![TokenKind::Str("a \"q\" \\ σ".into()), TokenKind::Eof]
        );
        let (_, errors) = lex("\"open\nx");
        assert_eq!(errors[0].code, "unterminated-string");
        assert_eq!(errors[0].span, Span::new(0, 5));
    }

    #[test]
    fn absurd_numbers_are_refused() {
        for src in ["1e999999", "1e401", &"9".repeat(1001)] {
            let (tokens, errors) = lex(src);
            assert_eq!(errors.len(), 1, "{src}");
            assert_eq!(tokens[0].kind, TokenKind::Invalid);
        }
        assert_eq!(
            number("1e400"),
            Rational::from(Integer::from(Integer::u_pow_u(10, 400)))
        );
    }

    #[test]
    fn unknown_character_has_span() {
        let (tokens, errors) = lex("a § b");
        assert_eq!(errors[0].span, Span::new(2, 4));
        assert_eq!(tokens[1].kind, TokenKind::Invalid);
    }
}
