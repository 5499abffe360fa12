//! Reading a `scheme` statement (grammar and meaning in
//! [`crate::syntax::scheme`]). A child of the parser so that it uses the
//! parser's own token access, relations and error recovery.

use super::{PResult, Parser};
use crate::syntax::lexer::TokenKind;
use crate::syntax::scheme::{Neighbours, SchemeDecl, StateVar, Update};
use crate::syntax::span::{Span, Spanned};

impl Parser<'_> {
    /// `scheme "name" bound X { clause }`, after the keyword.
    pub(super) fn scheme(&mut self, start: Span) -> PResult<()> {
        let name = self
            .string("the scheme's name in quotes, as in `scheme \"symplectic Euler\" bound dt`")?;
        self.keyword(
            "bound",
            "`bound` and the step-size symbol after the scheme's name",
        )?;
        let bound = self.ident(
            "the symbol the stability analysis bounds (the time step)",
            None,
        )?;
        let mut scheme = SchemeDecl {
            name,
            bound,
            state: Vec::new(),
            updates: Vec::new(),
            neighbours: None,
            at: Vec::new(),
            span: start,
        };
        loop {
            if self.at_keyword("state") {
                self.advance();
                loop {
                    let old = self.ident("a state variable (a declared symbol)", None)?;
                    if self.eat(&TokenKind::Arrow).is_none() {
                        return Err(self.expected(
                            "`->` and the name of the value after the step",
                            Some("write `state D -> D1`".into()),
                        ));
                    }
                    let new = self.ident("the name of the value after the step", None)?;
                    scheme.state.push(StateVar { old, new });
                    if self.eat(&TokenKind::Comma).is_none() {
                        break;
                    }
                }
            } else if self.at_keyword("update") {
                let first = self.advance().span;
                let title = match self.peek_kind() {
                    TokenKind::Str(_) => Some(self.string("")?),
                    _ => None,
                };
                let relation = self.relation()?;
                let mut with = Vec::new();
                if self.at_keyword("with") {
                    self.advance();
                    with.push(self.step_id("a step id after `with`")?);
                    while self.eat(&TokenKind::Comma).is_some() {
                        with.push(self.step_id("a step id after `,`")?);
                    }
                }
                let span = first.to(self.prev_span());
                scheme.updates.push(Update {
                    title,
                    relation,
                    with,
                    span,
                });
            } else if self.at_keyword("neighbours") {
                let first = self.advance().span;
                let left = self.ident("the left neighbour's name", None)?;
                if self.eat(&TokenKind::Comma).is_none() {
                    return Err(self.expected("`,` and the right neighbour's name", None));
                }
                let right = self.ident("the right neighbour's name", None)?;
                self.keyword("of", "`of` and the state variable")?;
                let of = self.ident("the state variable", None)?;
                self.keyword("mode", "`mode` and the symbol standing for sin²(θ/2)")?;
                let mode = self.ident("the mode symbol", None)?;
                if scheme.neighbours.is_some() {
                    self.error(
                        crate::syntax::diagnostic::Diagnostic::error(
                            "duplicate-attribute",
                            first,
                            "`neighbours` is given twice in this scheme",
                        )
                        .with_label("given again here")
                        .with_hint("a scheme has one stencil"),
                    );
                }
                scheme.neighbours = Some(Neighbours {
                    left,
                    right,
                    of,
                    mode,
                });
            } else if self.at_keyword("at") {
                self.advance();
                loop {
                    let name = self.ident("a parameter's name", None)?;
                    if self.eat(&TokenKind::Eq).is_none() {
                        return Err(self.expected("`=` and the parameter's value", None));
                    }
                    let negative = self.eat(&TokenKind::Minus).is_some();
                    let token = self.peek().clone();
                    let TokenKind::Number(n) = &token.kind else {
                        return Err(self.expected(
                            "a number",
                            Some("values are exact decimals such as `0.5` or `1e-3`".into()),
                        ));
                    };
                    let value = if negative { -n.clone() } else { n.clone() };
                    self.advance();
                    scheme.at.push((name, Spanned::new(value, token.span)));
                    if self.eat(&TokenKind::Comma).is_none() {
                        break;
                    }
                }
            } else {
                break;
            }
        }
        scheme.span = start.to(self.prev_span());
        self.derivation.schemes.push(scheme);
        Ok(())
    }
}
