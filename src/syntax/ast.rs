//! The syntax tree of a derivation file.
//!
//! These types are what the parser produces and what the checker consumes.
//! They record what the author wrote, with a [`Span`] on everything a
//! diagnostic may need to point at; they carry no meaning beyond that (no
//! simplification, no sign reasoning).

use super::span::{Span, Spanned};
use rug::Rational;

/// A whole derivation: a title, a symbol table, assumptions, steps, limits.
#[derive(Clone, Debug, Default)]
pub struct Derivation {
    /// The `title "…"` line, if any.
    pub title: Option<Spanned<String>>,
    /// `symbol` declarations, in file order.
    pub symbols: Vec<SymbolDecl>,
    /// `assume` declarations: extra facts about expressions.
    pub assumptions: Vec<Assumption>,
    /// `step` declarations, in file order.
    pub steps: Vec<Step>,
    /// `limit` declarations, in file order.
    pub limits: Vec<LimitDecl>,
    /// The `result` declaration: the certified bound the rest of the tool
    /// evaluates, if the file names one.
    pub result: Option<ResultDecl>,
    /// `scheme` declarations: the discrete models (see [`super::scheme`]).
    pub schemes: Vec<super::scheme::SchemeDecl>,
}

/// `result ( "lhs" | "rhs" ) "of" STEP-ID`: the side of a certified step
/// that `eval`, `bench` and the figures evaluate (for the note, the right
/// side of (1.9)).
#[derive(Clone, Debug)]
pub struct ResultDecl {
    /// Which side of the step's relation.
    pub side: Spanned<Side>,
    /// The step whose side is the result.
    pub step: Spanned<String>,
    /// The whole declaration.
    pub span: Span,
}

impl Derivation {
    /// The ids of the steps that some step names as a premise.
    pub fn premise_ids(&self) -> std::collections::HashSet<&str> {
        self.steps
            .iter()
            .filter_map(|s| match &s.justification {
                Justification::Derived { premises, .. } => Some(premises),
                Justification::Given { .. } => None,
            })
            .flatten()
            .map(|p| p.value.as_str())
            .collect()
    }
}

/// The sign part of a domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SignClass {
    /// `> 0`
    Positive,
    /// `>= 0`
    Nonnegative,
    /// `< 0`
    Negative,
    /// `<= 0`
    Nonpositive,
    /// `!= 0`
    Nonzero,
    /// no sign information
    Real,
}

/// The set of values a symbol may take: a sign class, possibly integers only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Domain {
    /// The sign the symbol is known to have.
    pub sign: SignClass,
    /// Whether the symbol takes integer values only.
    pub integer: bool,
}

/// A unit factor in a `dim` attribute, such as `s^-2`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitFactor {
    /// The unit's name as written: one of the SI base units `kg m s A K mol
    /// cd` (the parser rejects others).
    pub unit: String,
    /// Its exponent (1 when none is written).
    pub exponent: i32,
    /// Where the factor was written.
    pub span: Span,
}

/// A known mathematical constant a symbol may stand for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constant {
    /// π
    Pi,
}

/// `symbol NAME "meaning" …attributes`
#[derive(Clone, Debug)]
pub struct SymbolDecl {
    /// The name used in expressions (ASCII identifier).
    pub name: Spanned<String>,
    /// The note's legend for this symbol.
    pub meaning: Spanned<String>,
    /// How the symbol is typeset (`display "σ"`); the name when absent.
    pub display: Option<Spanned<String>>,
    /// What the checker may assume (`sign positive integer`).
    pub domain: Spanned<Domain>,
    /// What the note itself states (`stated nonnegative`); when absent the
    /// note is taken to state the full `domain`.
    pub stated: Option<Spanned<Domain>>,
    /// SI dimension (`dim kg s^-2`); an empty list means dimensionless.
    pub dimension: Vec<UnitFactor>,
    /// `constant pi`: the symbol is a known constant, not a parameter.
    pub constant: Option<Spanned<Constant>>,
    /// The whole declaration.
    pub span: Span,
}

/// `assume "name" RELATION`: a fact about an expression the checker may use.
#[derive(Clone, Debug)]
pub struct Assumption {
    /// A human-readable name.
    pub name: Spanned<String>,
    /// The fact.
    pub relation: Relation,
    /// The whole declaration.
    pub span: Span,
}

/// A comparison operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum RelOp {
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
    /// `!=` (also written `≠`)
    Ne,
}

/// `lhs OP rhs`
#[derive(Clone, Debug)]
pub struct Relation {
    /// Left-hand side.
    pub lhs: Expr,
    /// The operator and where it was written.
    pub op: Spanned<RelOp>,
    /// Right-hand side.
    pub rhs: Expr,
    /// The whole relation.
    pub span: Span,
}

/// A function applied to one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// `sqrt(x)`, the nonnegative square root.
    Sqrt,
    /// `abs(x)`
    Abs,
}

/// An expression node with its span.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What kind of node.
    pub kind: ExprKind,
    /// Where it was written (for parenthesised input, the parentheses included).
    pub span: Span,
}

impl Expr {
    /// Adds the names of the symbols `self` mentions to `names`, each once,
    /// in the order they first occur.
    pub fn collect_symbols(&self, names: &mut Vec<String>) {
        match &self.kind {
            ExprKind::Symbol(s) => {
                if !names.contains(s) {
                    names.push(s.clone());
                }
            }
            ExprKind::Number(_) => {}
            ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Call(_, a) => {
                a.collect_symbols(names)
            }
            ExprKind::Add(a, b)
            | ExprKind::Sub(a, b)
            | ExprKind::Mul(a, b)
            | ExprKind::Div(a, b) => {
                a.collect_symbols(names);
                b.collect_symbols(names);
            }
        }
    }
}

impl Relation {
    /// The names of the symbols the relation mentions (see
    /// [`Expr::collect_symbols`]).
    pub fn collect_symbols(&self, names: &mut Vec<String>) {
        self.lhs.collect_symbols(names);
        self.rhs.collect_symbols(names);
    }
}

/// The kinds of expression node.
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// An exact number: integer or decimal literal (`2`, `0.5`, `1e-3`).
    Number(Rational),
    /// A symbol, by name.
    Symbol(String),
    /// `-x`
    Neg(Box<Expr>),
    /// `a + b`
    Add(Box<Expr>, Box<Expr>),
    /// `a - b`
    Sub(Box<Expr>, Box<Expr>),
    /// `a * b`
    Mul(Box<Expr>, Box<Expr>),
    /// `a / b`
    Div(Box<Expr>, Box<Expr>),
    /// `base ^ n` with an integer exponent (possibly negative).
    Pow(Box<Expr>, Spanned<i64>),
    /// `sqrt(x)`, `abs(x)`
    Call(Spanned<Func>, Box<Expr>),
}

/// `step ID "title"? RELATION JUSTIFICATION`
#[derive(Clone, Debug)]
pub struct Step {
    /// The step's identifier, e.g. `1.5.3`.
    pub id: Spanned<String>,
    /// The note's words introducing the step, if given.
    pub title: Option<Spanned<String>>,
    /// What the step states.
    pub relation: Relation,
    /// Why it holds.
    pub justification: Justification,
    /// The whole declaration.
    pub span: Span,
}

/// Why a step holds.
#[derive(Clone, Debug)]
pub enum Justification {
    /// `given "reason"?`: a modelling assumption the note takes as given.
    Given {
        /// Optional words on where it comes from.
        reason: Option<Spanned<String>>,
        /// Where `given` was written.
        span: Span,
    },
    /// `from ID, ID by RULE` or (for rules needing no premise) `by RULE`.
    Derived {
        /// The premises, by step id, in the order written.
        premises: Vec<Spanned<String>>,
        /// The rule used.
        rule: Rule,
    },
}

/// A rule of inference with its span.
#[derive(Clone, Debug)]
pub struct Rule {
    /// Which rule.
    pub kind: RuleKind,
    /// Where it was written.
    pub span: Span,
}

/// The rules a step may name.
#[derive(Clone, Debug)]
pub enum RuleKind {
    /// `substitute X, Y`: replace the named symbols by what the other
    /// premises (equations solvable for them) say they equal.
    Substitute(Vec<Spanned<String>>),
    /// `multiply by EXPR` (both sides).
    Multiply(Expr),
    /// `divide by EXPR` (both sides).
    Divide(Expr),
    /// `add EXPR` (to both sides).
    Add(Expr),
    /// `subtract EXPR` (from both sides).
    Subtract(Expr),
    /// `rearrange`: the same relation, terms moved, expanded or collected.
    Rearrange,
    /// `complete the square`: a rearrangement that completes a square.
    CompleteSquare,
    /// `solve for X`: an equation linear in X solved for X.
    Solve(Spanned<String>),
    /// `take square roots`: from `x^2 < y` (or `<=`, `=`) to `x < sqrt(y)`.
    TakeSquareRoots,
    /// `identity`: the relation holds for all values (no premise).
    Identity,
    /// `split abs`: from `abs(x) < y` (or `<=`) one side of `-y < x < y`.
    SplitAbs,
    /// `square both sides`: `raise to power 2`, written in words.
    SquareBothSides,
    /// `raise to power N`: both sides raised to the integer power `N`.
    RaiseToPower(Spanned<i64>),
    /// `transitivity`: `a ⋈ b` and `b ⋈ c` give `a ⋈ c`.
    Transitivity,
    /// `weaken`: a bound replaced by a weaker one, certified as ⇒.
    Weaken,
}

/// The point a limit is taken at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitPoint {
    /// `-> 0`, from above.
    Zero,
    /// `-> inf`
    Infinity,
}

/// `limit "name" rhs|lhs of ID as X -> 0|inf: EXPR (order N)?`
///
/// At `0` the side must equal EXPR in the limit; at `inf` the ratio of the
/// side to EXPR must tend to 1. `order` asks for that many terms of the
/// expansion (default 3).
#[derive(Clone, Debug)]
pub struct LimitDecl {
    /// A human-readable name.
    pub name: Spanned<String>,
    /// Which side of the step's relation.
    pub side: Spanned<Side>,
    /// The step whose side is taken.
    pub step: Spanned<String>,
    /// The variable that tends to the point.
    pub variable: Spanned<String>,
    /// Where it tends.
    pub point: Spanned<LimitPoint>,
    /// The expected leading behaviour.
    pub expected: Expr,
    /// Number of expansion terms to show.
    pub order: Option<Spanned<u32>>,
    /// `error N`: the order to which side and expected must agree (at 0
    /// `side − expected = O(x^N)`, at ∞ `side/expected − 1 = O(1/x^N)`);
    /// without it only the leading behaviour is certified.
    pub error: Option<Spanned<u32>>,
    /// The whole declaration.
    pub span: Span,
}

/// A side of a relation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// `lhs`
    Lhs,
    /// `rhs`
    Rhs,
}
