//! The `scheme` statement: the discrete model a derivation describes.
//!
//! A derivation's steps certify algebra; a `scheme` declares the time
//! discretisation behind them, so that its stability can be analysed
//! exactly ([`crate::model`]). This file holds the statement's syntax tree
//! and its name checks; the tokens are read by the parser
//! (`parser/scheme.rs`).
//!
//! ```text
//! scheme     ::= "scheme" STRING "bound" IDENT { clause }
//! clause     ::= "state" IDENT "->" IDENT { "," IDENT "->" IDENT }
//!              | "update" [ STRING ] relation [ "with" STEP-ID { "," STEP-ID } ]
//!              | "neighbours" IDENT "," IDENT "of" IDENT "mode" IDENT
//!              | "at" IDENT "=" [ "-" ] NUMBER { "," IDENT "=" [ "-" ] NUMBER }
//! ```
//!
//! `state OLD -> NEW` names a state variable (a declared symbol) and its
//! value after one step (a new name, not a symbol). Each `update` is a
//! relation, linear in the old and new state, that the step obeys;
//! `with ID` substitutes the equations `X = …` of the named steps (the
//! note's κ from (1.1)). `bound X` names the symbol whose admissible values
//! the stability analysis bounds (the time step). `neighbours L, R of U mode
//! S` reads `L` and `R` as the values of `U` at the neighbouring points of a
//! Fourier mode `e^{ijθ}` with `S = sin²(θ/2)`, so that `L + R = (2 − 4S)·U`
//! (a symmetric stencil) and the analysis holds for every `S` in `[0, 1]`.
//! `at` gives the parameter values of the numeric evidence (iterating the
//! recurrence at the bound).

use super::ast::{Derivation, Expr, ExprKind, Relation};
use super::diagnostic::Diagnostic;
use super::span::{Span, Spanned};
use rug::Rational;
use std::collections::{HashMap, HashSet};

/// `scheme "name" bound X …`
#[derive(Clone, Debug)]
pub struct SchemeDecl {
    /// The scheme's name, e.g. `"symplectic Euler"`.
    pub name: Spanned<String>,
    /// The symbol whose admissible values are bounded (the time step).
    pub bound: Spanned<String>,
    /// The state variables, old and new.
    pub state: Vec<StateVar>,
    /// The update relations.
    pub updates: Vec<Update>,
    /// A Fourier mode's neighbours, if the scheme has a stencil.
    pub neighbours: Option<Neighbours>,
    /// Parameter values for the numeric evidence.
    pub at: Vec<(Spanned<String>, Spanned<Rational>)>,
    /// The whole declaration.
    pub span: Span,
}

/// `state OLD -> NEW`
#[derive(Clone, Debug)]
pub struct StateVar {
    /// The value before the step: a declared symbol.
    pub old: Spanned<String>,
    /// The value after the step: a name local to the scheme.
    pub new: Spanned<String>,
}

/// `update ["words"] RELATION [with ID, …]`
#[derive(Clone, Debug)]
pub struct Update {
    /// The note's words for it.
    pub title: Option<Spanned<String>>,
    /// The relation between old and new state.
    pub relation: Relation,
    /// Steps whose equations `X = …` are substituted into it.
    pub with: Vec<Spanned<String>>,
    /// The whole clause.
    pub span: Span,
}

/// `neighbours L, R of U mode S`
#[derive(Clone, Debug)]
pub struct Neighbours {
    /// The value at the left neighbour (a name local to the scheme).
    pub left: Spanned<String>,
    /// The value at the right neighbour (a name local to the scheme).
    pub right: Spanned<String>,
    /// The state variable they are neighbours of.
    pub of: Spanned<String>,
    /// The declared symbol standing for sin²(θ/2).
    pub mode: Spanned<String>,
}

impl SchemeDecl {
    /// The names the scheme introduces: new state values and neighbours.
    pub fn local_names(&self) -> Vec<&Spanned<String>> {
        let mut names: Vec<&Spanned<String>> = self.state.iter().map(|s| &s.new).collect();
        if let Some(n) = &self.neighbours {
            names.push(&n.left);
            names.push(&n.right);
        }
        names
    }
}

fn expr_names<'e>(e: &'e Expr, out: &mut Vec<(&'e str, Span)>) {
    match &e.kind {
        ExprKind::Symbol(s) => out.push((s.as_str(), e.span)),
        ExprKind::Number(_) => {}
        ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Call(_, a) => expr_names(a, out),
        ExprKind::Add(a, b) | ExprKind::Sub(a, b) | ExprKind::Mul(a, b) | ExprKind::Div(a, b) => {
            expr_names(a, out);
            expr_names(b, out);
        }
    }
}

/// Name checks of every `scheme`: the state, mode and bound are declared
/// symbols, the new names are fresh and distinct, every name in an update
/// is a symbol or one of the scheme's own, `with` names existing steps, and
/// `at` names declared symbols once each.
pub(crate) fn resolve(derivation: &Derivation) -> Vec<Diagnostic> {
    let mut errors = Vec::new();
    let symbols: HashSet<&str> = derivation
        .symbols
        .iter()
        .map(|s| s.name.value.as_str())
        .collect();
    let steps: HashSet<&str> = derivation
        .steps
        .iter()
        .map(|s| s.id.value.as_str())
        .collect();
    let mut scheme_names: HashMap<&str, Span> = HashMap::new();
    for scheme in &derivation.schemes {
        if let Some(first) = scheme_names.insert(&scheme.name.value, scheme.name.span) {
            errors.push(
                Diagnostic::error(
                    "duplicate-scheme",
                    scheme.name.span,
                    format!("a second scheme named \"{}\"", scheme.name.value),
                )
                .with_label("declared again here")
                .with_related(first, "first declared here")
                .with_hint("give each scheme its own name"),
            );
        }
        must_be_symbol(&symbols, &scheme.bound, "bound variable", &mut errors);
        for s in &scheme.state {
            must_be_symbol(&symbols, &s.old, "state variable", &mut errors);
        }
        if let Some(n) = &scheme.neighbours {
            check_neighbours(scheme, n, &symbols, &mut errors);
        }
        let local = local_names(scheme, &symbols, &mut errors);
        check_shape(scheme, &mut errors);
        for u in &scheme.updates {
            check_update(u, (&symbols, &local), &steps, &mut errors);
        }
        check_at(scheme, &symbols, &mut errors);
    }
    errors
}

/// An error unless `name` (the scheme's `what`) is a declared symbol.
fn must_be_symbol(
    symbols: &HashSet<&str>,
    name: &Spanned<String>,
    what: &str,
    errors: &mut Vec<Diagnostic>,
) {
    if !symbols.contains(name.value.as_str()) {
        errors.push(
            Diagnostic::error(
                "unknown-symbol",
                name.span,
                format!("the {what} `{}` is not a declared symbol", name.value),
            )
            .with_label("not declared")
            .with_hint(format!(
                "declare it with `symbol {} \"…\" sign … dim …`",
                name.value
            )),
        );
    }
}

/// `neighbours L, R of U mode S`: `S` a declared symbol, `U` an old state
/// variable of this scheme.
fn check_neighbours(
    scheme: &SchemeDecl,
    n: &Neighbours,
    symbols: &HashSet<&str>,
    errors: &mut Vec<Diagnostic>,
) {
    must_be_symbol(symbols, &n.mode, "mode variable", errors);
    if scheme.state.iter().any(|s| s.old.value == n.of.value) {
        return;
    }
    errors.push(
        Diagnostic::error(
            "unknown-state",
            n.of.span,
            format!("`{}` is not a state variable of this scheme", n.of.value),
        )
        .with_label("not in `state`")
        .with_hint(
            match scheme.state.iter().find(|s| s.new.value == n.of.value) {
                Some(s) => format!(
                    "`{}` is the new value of `{}`: neighbours are of the old value, `{}`",
                    s.new.value, s.old.value, s.old.value
                ),
                None => "neighbours are values of a state variable: name it in `state`".to_string(),
            },
        ),
    );
}

/// The scheme's own names (new state values and neighbours), each fresh
/// (no declared symbol) and named once.
fn local_names<'s>(
    scheme: &'s SchemeDecl,
    symbols: &HashSet<&str>,
    errors: &mut Vec<Diagnostic>,
) -> HashMap<&'s str, Span> {
    let mut local: HashMap<&str, Span> = HashMap::new();
    for name in scheme.local_names() {
        if symbols.contains(name.value.as_str()) {
            errors.push(
                Diagnostic::error(
                    "scheme-name-is-symbol",
                    name.span,
                    format!("`{}` is already a declared symbol", name.value),
                )
                .with_label("a scheme's new names must be fresh")
                .with_hint("name the value after the step differently, e.g. `D1` for `D`"),
            );
        } else if let Some(first) = local.insert(&name.value, name.span) {
            errors.push(
                Diagnostic::error(
                    "duplicate-name",
                    name.span,
                    format!("`{}` is named twice in this scheme", name.value),
                )
                .with_label("named again here")
                .with_related(first, "first named here"),
            );
        }
    }
    local
}

/// A scheme has state, and one update per state variable.
fn check_shape(scheme: &SchemeDecl, errors: &mut Vec<Diagnostic>) {
    if scheme.state.is_empty() {
        errors.push(
            Diagnostic::error("empty-scheme", scheme.name.span, "the scheme has no state")
                .with_label("no `state` clause")
                .with_hint("write `state D -> D1, V -> V1`"),
        );
    }
    if scheme.updates.len() != scheme.state.len() {
        errors.push(
            Diagnostic::error(
                "scheme-arity",
                scheme.name.span,
                format!(
                    "the scheme has {} and {}",
                    counted(scheme.state.len(), "state variable"),
                    counted(scheme.updates.len(), "update")
                ),
            )
            .with_label("one update per state variable")
            .with_hint("each `update` determines one new value of the state"),
        );
    }
}

/// An update uses declared symbols and the scheme's own names (`local`),
/// and its `with` names existing steps.
fn check_update(
    u: &Update,
    (symbols, local): (&HashSet<&str>, &HashMap<&str, Span>),
    steps: &HashSet<&str>,
    errors: &mut Vec<Diagnostic>,
) {
    let mut uses = Vec::new();
    expr_names(&u.relation.lhs, &mut uses);
    expr_names(&u.relation.rhs, &mut uses);
    for (name, span) in uses {
        if !symbols.contains(name) && !local.contains_key(name) {
            errors.push(
                Diagnostic::error(
                    "unknown-symbol",
                    span,
                    format!("unknown symbol `{name}` in the scheme's update"),
                )
                .with_label("not declared")
                .with_hint(
                    "an update uses declared symbols and the scheme's new names \
                     (`state OLD -> NEW`)",
                ),
            );
        }
    }
    for id in &u.with {
        if !steps.contains(id.value.as_str()) {
            errors.push(
                Diagnostic::error(
                    "missing-premise",
                    id.span,
                    format!("no step `{}` to substitute", id.value),
                )
                .with_label("no such step")
                .with_hint("`with` names steps whose relation reads `X = …`"),
            );
        }
    }
}

/// `at` names declared symbols, each once.
fn check_at(scheme: &SchemeDecl, symbols: &HashSet<&str>, errors: &mut Vec<Diagnostic>) {
    let mut seen: HashMap<&str, Span> = HashMap::new();
    for (name, _) in &scheme.at {
        must_be_symbol(symbols, name, "parameter", errors);
        if let Some(first) = seen.insert(&name.value, name.span) {
            errors.push(
                Diagnostic::error(
                    "duplicate-name",
                    name.span,
                    format!("`{}` is given twice in `at`", name.value),
                )
                .with_label("given again here")
                .with_related(first, "first given here"),
            );
        }
    }
}

/// `n` and the noun, in the plural unless `n` is 1.
fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}
