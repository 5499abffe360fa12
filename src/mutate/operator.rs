//! The mutation operators and the systematic list of mutants of a derivation.
//!
//! Each operator rewrites one place of one step's relation: a node of the
//! expression tree (a sign, an exponent, a factor, a number, an occurrence of
//! a symbol) or the relation as a whole (its operator, or a pair of symbols
//! exchanged throughout it). The operators only look at the shape of the
//! syntax tree, never at what a step means, so any derivation in the format
//! gets the same treatment. Mutants come out in a fixed order: steps in file
//! order, then operators in [`Operator::ALL`] order, then places in
//! pre-order (left-hand side first).

use crate::syntax::ast::{
    Derivation, Expr, ExprKind, Func, Justification, RelOp, Relation, RuleKind,
};
use crate::syntax::span::Spanned;
use rug::Rational;
use serde::Serialize;

/// A way of changing a relation at one place.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Operator {
    /// `a + b → a − b`, `a − b → a + b`, `−x → x`.
    FlipSign,
    /// `x^n → x^(n+1)` and `x^(n−1)`, skipping exponent 0.
    Exponent,
    /// `a·b → a`, `a·b → b`, `a/b → a`.
    DropFactor,
    /// `a/b → b/a`.
    SwapQuotient,
    /// `< ↔ >`, `≤ ↔ ≥`.
    ReverseInequality,
    /// `n → n+1` for integers, `1/n → 1/(n+1)`, other `q → q+1`.
    Constant,
    /// Two distinct symbols of the relation exchanged everywhere in it.
    SwapSymbols,
    /// One occurrence of a symbol `x` replaced by `x + 1`.
    PlusOne,
    /// `< ↔ ≤`, `> ↔ ≥`: the relation made strict or non-strict (what
    /// `transitivity`, `weaken`, the powers and `split abs` must get right).
    Strictness,
    /// `abs(x) → x`: an absolute value dropped (what `split abs` and
    /// `take square roots` must notice).
    DropAbs,
    /// `sin ↔ cos`, `exp ↔ log`, `x^(1/q) → x^(1/(q+1))`: the wrong
    /// function (what the identities of the functions and the fractional
    /// powers must get right).
    SwapFunction,
    /// One occurrence of a symbol replaced by another declared symbol of
    /// the same dimension (not a constant): the slip of a symbol not
    /// renamed in an instance of a law, or not replaced in a substitution.
    OtherSymbol,
}

impl Operator {
    /// Every operator, in the order mutants are generated.
    pub const ALL: [Operator; 12] = [
        Operator::FlipSign,
        Operator::Exponent,
        Operator::DropFactor,
        Operator::SwapQuotient,
        Operator::ReverseInequality,
        Operator::Constant,
        Operator::SwapSymbols,
        Operator::PlusOne,
        Operator::Strictness,
        Operator::DropAbs,
        Operator::SwapFunction,
        Operator::OtherSymbol,
    ];

    /// The operator's position in [`Operator::ALL`].
    pub fn index(self) -> usize {
        Operator::ALL
            .iter()
            .position(|o| *o == self)
            .unwrap_or_default()
    }

    /// The operator's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Operator::FlipSign => "flip-sign",
            Operator::Exponent => "exponent",
            Operator::DropFactor => "drop-factor",
            Operator::SwapQuotient => "swap-quotient",
            Operator::ReverseInequality => "reverse-inequality",
            Operator::Constant => "constant",
            Operator::SwapSymbols => "swap-symbols",
            Operator::PlusOne => "plus-one",
            Operator::Strictness => "strictness",
            Operator::DropAbs => "drop-abs",
            Operator::SwapFunction => "swap-function",
            Operator::OtherSymbol => "other-symbol",
        }
    }
}

/// One mutant: a single step's relation changed at one place.
#[derive(Clone, Debug)]
pub struct Mutant {
    /// Index of the mutated step in [`Derivation::steps`].
    pub step: usize,
    /// The operator applied.
    pub operator: Operator,
    /// What changed, e.g. ``a + b` → `a - b``.
    pub change: String,
    /// The step's relation after the change.
    pub relation: Relation,
}

impl Mutant {
    /// The derivation with this mutant's step replaced.
    pub fn apply(&self, derivation: &Derivation) -> Derivation {
        let mut d = derivation.clone();
        d.steps[self.step].relation = self.relation.clone();
        d
    }
}

/// Every mutant of every step, in the documented order.
pub fn generate(derivation: &Derivation) -> Vec<Mutant> {
    (0..derivation.steps.len())
        .flat_map(|i| mutants_of_step(derivation, i))
        .collect()
}

/// The mutants of step `i`, operators in [`Operator::ALL`] order and places
/// in pre-order: one step's share of [`generate`], so that a run can hold
/// the mutants of one step at a time.
pub fn mutants_of_step(derivation: &Derivation, i: usize) -> Vec<Mutant> {
    let step = &derivation.steps[i];
    let mut out = Vec::new();
    let cx = Shape::of(derivation, i);
    for op in Operator::ALL {
        for (relation, change) in mutate_relation(&step.relation, op, &cx) {
            out.push(Mutant {
                step: i,
                operator: op,
                change,
                relation,
            });
        }
    }
    out
}

/// What the operators may know of a step beyond its relation: whether it
/// is approximate, and the symbols each of its symbols may be confused
/// with.
pub(crate) struct Shape {
    /// The relation is `≈`, or a premise of one: a constant is changed by
    /// a factor of 2, since a change of 1 lies within any tolerance of a
    /// large number.
    approximate: bool,
    /// For [`Operator::OtherSymbol`]: each symbol's declared alternatives
    /// of the same dimension.
    others: Vec<(String, Vec<String>)>,
}

impl Shape {
    /// The shape of a relation of a scheme's update: exact, with the
    /// derivation's symbols as alternatives.
    pub(crate) fn of_update(derivation: &Derivation) -> Shape {
        Shape {
            approximate: false,
            others: Shape::alternatives(derivation),
        }
    }

    /// Each symbol's declared alternatives of the same dimension.
    fn alternatives(derivation: &Derivation) -> Vec<(String, Vec<String>)> {
        let dims = |d: &crate::syntax::ast::SymbolDecl| {
            crate::algebra::dimension::Dimension::from_units(&d.dimension)
        };
        derivation
            .symbols
            .iter()
            .filter(|d| d.constant.is_none())
            .map(|d| {
                let alternatives = derivation
                    .symbols
                    .iter()
                    .filter(|o| {
                        o.constant.is_none() && o.name.value != d.name.value && dims(o) == dims(d)
                    })
                    .map(|o| o.name.value.clone())
                    .collect();
                (d.name.value.clone(), alternatives)
            })
            .collect()
    }

    fn of(derivation: &Derivation, i: usize) -> Shape {
        let step = &derivation.steps[i];
        let others = Shape::alternatives(derivation);
        // A value an approximation is evaluated from moves it by a
        // fraction too: its constants change by a factor of 2 as well.
        let feeds_approximation = derivation.steps.iter().any(|s| {
            matches!(&s.justification, Justification::Derived { rule, premises }
                if matches!(rule.kind, RuleKind::Evaluate(Some(_)))
                    && premises.iter().any(|p| p.value == step.id.value))
        });
        Shape {
            approximate: step.relation.op.value == RelOp::Approx || feeds_approximation,
            others,
        }
    }
}

/// The mutants of one relation under one operator, with their descriptions.
pub(crate) fn mutate_relation(r: &Relation, op: Operator, cx: &Shape) -> Vec<(Relation, String)> {
    match op {
        Operator::ReverseInequality => {
            let reversed = match r.op.value {
                RelOp::Eq | RelOp::Ne | RelOp::Approx => return Vec::new(),
                RelOp::Lt => RelOp::Gt,
                RelOp::Gt => RelOp::Lt,
                RelOp::Le => RelOp::Ge,
                RelOp::Ge => RelOp::Le,
            };
            let mut m = r.clone();
            m.op = Spanned::new(reversed, r.op.span);
            let change = format!("`{}` → `{}`", r.op.value.ascii(), reversed.ascii());
            vec![(m, change)]
        }
        Operator::Strictness => {
            let changed = match r.op.value {
                RelOp::Eq | RelOp::Ne | RelOp::Approx => return Vec::new(),
                RelOp::Lt => RelOp::Le,
                RelOp::Le => RelOp::Lt,
                RelOp::Gt => RelOp::Ge,
                RelOp::Ge => RelOp::Gt,
            };
            let mut m = r.clone();
            m.op = Spanned::new(changed, r.op.span);
            let change = format!("`{}` → `{}`", r.op.value.ascii(), changed.ascii());
            vec![(m, change)]
        }
        Operator::SwapSymbols => {
            let mut names = Vec::new();
            symbols_in(&r.lhs, &mut names);
            symbols_in(&r.rhs, &mut names);
            let mut out = Vec::new();
            for (i, a) in names.iter().enumerate() {
                for b in &names[i + 1..] {
                    let mut m = r.clone();
                    m.lhs = swap_symbols(&r.lhs, a, b);
                    m.rhs = swap_symbols(&r.rhs, a, b);
                    out.push((m, format!("swap `{a}` and `{b}`")));
                }
            }
            out
        }
        _ => {
            let mut out = Vec::new();
            for (lhs, change) in variants(&r.lhs, op, cx) {
                let mut m = r.clone();
                m.lhs = lhs;
                out.push((m, change));
            }
            for (rhs, change) in variants(&r.rhs, op, cx) {
                let mut m = r.clone();
                m.rhs = rhs;
                out.push((m, change));
            }
            out
        }
    }
}

/// Distinct symbol names in first-occurrence order.
fn symbols_in(e: &Expr, names: &mut Vec<String>) {
    match &e.kind {
        ExprKind::Symbol(s) => {
            if !names.contains(s) {
                names.push(s.clone());
            }
        }
        ExprKind::Number(_) => {}
        ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Call(_, a) => symbols_in(a, names),
        ExprKind::Add(a, b) | ExprKind::Sub(a, b) | ExprKind::Mul(a, b) | ExprKind::Div(a, b) => {
            symbols_in(a, names);
            symbols_in(b, names);
        }
    }
}

fn swap_symbols(e: &Expr, a: &str, b: &str) -> Expr {
    map_children(e, &|c| swap_symbols(c, a, b), |kind| match kind {
        ExprKind::Symbol(s) if s == a => Some(ExprKind::Symbol(b.to_string())),
        ExprKind::Symbol(s) if s == b => Some(ExprKind::Symbol(a.to_string())),
        _ => None,
    })
}

/// `e` with `f` applied to every child; a leaf is replaced by `leaf(kind)`
/// when that gives something.
fn map_children(
    e: &Expr,
    f: &dyn Fn(&Expr) -> Expr,
    leaf: impl Fn(&ExprKind) -> Option<ExprKind>,
) -> Expr {
    let b = |x: &Expr| Box::new(f(x));
    let kind = match &e.kind {
        k @ (ExprKind::Number(_) | ExprKind::Symbol(_)) => leaf(k).unwrap_or_else(|| k.clone()),
        ExprKind::Neg(a) => ExprKind::Neg(b(a)),
        ExprKind::Pow(a, n) => ExprKind::Pow(b(a), n.clone()),
        ExprKind::Call(func, a) => ExprKind::Call(func.clone(), b(a)),
        ExprKind::Add(x, y) => ExprKind::Add(b(x), b(y)),
        ExprKind::Sub(x, y) => ExprKind::Sub(b(x), b(y)),
        ExprKind::Mul(x, y) => ExprKind::Mul(b(x), b(y)),
        ExprKind::Div(x, y) => ExprKind::Div(b(x), b(y)),
    };
    Expr { kind, span: e.span }
}

/// Every way of applying `op` at one node of `e`: the node itself first,
/// then its children left to right.
fn variants(e: &Expr, op: Operator, cx: &Shape) -> Vec<(Expr, String)> {
    let mut out: Vec<(Expr, String)> = local(e, op, cx)
        .into_iter()
        .map(|n| {
            let change = format!("`{e}` → `{n}`");
            (n, change)
        })
        .collect();
    let rebuild = |kind: ExprKind| Expr { kind, span: e.span };
    match &e.kind {
        ExprKind::Number(_) | ExprKind::Symbol(_) => {}
        ExprKind::Neg(a) => {
            for (a, c) in variants(a, op, cx) {
                out.push((rebuild(ExprKind::Neg(Box::new(a))), c));
            }
        }
        ExprKind::Pow(a, n) => {
            for (a, c) in variants(a, op, cx) {
                out.push((rebuild(ExprKind::Pow(Box::new(a), n.clone())), c));
            }
        }
        ExprKind::Call(func, a) => {
            for (a, c) in variants(a, op, cx) {
                out.push((rebuild(ExprKind::Call(func.clone(), Box::new(a))), c));
            }
        }
        ExprKind::Add(x, y) | ExprKind::Sub(x, y) | ExprKind::Mul(x, y) | ExprKind::Div(x, y) => {
            let with = |x: Expr, y: Expr| {
                let (x, y) = (Box::new(x), Box::new(y));
                rebuild(match &e.kind {
                    ExprKind::Add(..) => ExprKind::Add(x, y),
                    ExprKind::Sub(..) => ExprKind::Sub(x, y),
                    ExprKind::Mul(..) => ExprKind::Mul(x, y),
                    _ => ExprKind::Div(x, y),
                })
            };
            for (x2, c) in variants(x, op, cx) {
                out.push((with(x2, (**y).clone()), c));
            }
            for (y2, c) in variants(y, op, cx) {
                out.push((with((**x).clone(), y2), c));
            }
        }
    }
    out
}

/// The rewrites of `op` at the node `e` itself.
fn local(e: &Expr, op: Operator, cx: &Shape) -> Vec<Expr> {
    let node = |kind: ExprKind| Expr { kind, span: e.span };
    let boxed = |x: &Expr| Box::new(x.clone());
    match (op, &e.kind) {
        (Operator::FlipSign, ExprKind::Add(a, b)) => vec![node(ExprKind::Sub(boxed(a), boxed(b)))],
        (Operator::FlipSign, ExprKind::Sub(a, b)) => vec![node(ExprKind::Add(boxed(a), boxed(b)))],
        (Operator::FlipSign, ExprKind::Neg(a)) => vec![(**a).clone()],
        (Operator::Exponent, ExprKind::Pow(a, n)) => [n.value + 1, n.value - 1]
            .into_iter()
            .filter(|&k| k != 0)
            .map(|k| node(ExprKind::Pow(boxed(a), Spanned::new(k, n.span))))
            .collect(),
        (Operator::DropFactor, ExprKind::Mul(a, b)) => vec![(**a).clone(), (**b).clone()],
        (Operator::DropFactor, ExprKind::Div(a, _)) => vec![(**a).clone()],
        (Operator::SwapQuotient, ExprKind::Div(a, b)) => {
            vec![node(ExprKind::Div(boxed(b), boxed(a)))]
        }
        (Operator::Constant, ExprKind::Number(q)) if cx.approximate => {
            vec![node(ExprKind::Number(q.clone() * Rational::from(2)))]
        }
        (Operator::Constant, ExprKind::Number(q)) => vec![node(ExprKind::Number(next_constant(q)))],
        (Operator::OtherSymbol, ExprKind::Symbol(s)) => cx
            .others
            .iter()
            .filter(|(name, _)| name == s)
            .flat_map(|(_, alternatives)| alternatives)
            .map(|o| node(ExprKind::Symbol(o.clone())))
            .collect(),
        (Operator::DropAbs, ExprKind::Call(f, a)) if f.value == Func::Abs => vec![(**a).clone()],
        (Operator::SwapFunction, ExprKind::Call(f, a)) => {
            let other = match f.value {
                Func::Sin => Func::Cos,
                Func::Cos => Func::Sin,
                Func::Exp => Func::Log,
                Func::Log => Func::Exp,
                Func::Root(q) => Func::Root(q + 1),
                Func::Sqrt | Func::Abs => return Vec::new(),
            };
            vec![node(ExprKind::Call(Spanned::new(other, f.span), boxed(a)))]
        }
        (Operator::PlusOne, ExprKind::Symbol(_)) => vec![node(ExprKind::Add(
            Box::new(e.clone()),
            Box::new(node(ExprKind::Number(Rational::from(1)))),
        ))],
        _ => Vec::new(),
    }
}

/// The changed constant: integers and unit fractions move to their
/// neighbour (`2 → 3`, `1/2 → 1/3`), anything else gains 1.
fn next_constant(q: &Rational) -> Rational {
    if *q.numer() == 1 && *q.denom() > 1 {
        Rational::from((1, q.denom().clone() + 1u32))
    } else {
        q.clone() + 1u32
    }
}
