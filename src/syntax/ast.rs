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
    /// `≈` (also written `~=`): equal to within the relative tolerance the
    /// step's `evaluate within TOL` declares.
    Approx,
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
    /// A unit written after a number on one side (`g = 9.81 m s^-2`): the
    /// number is then in SI units, this the unit's dimension.
    pub unit: Option<UnitSuffix>,
}

/// A unit written after the number on one side of a relation.
#[derive(Clone, Debug)]
pub struct UnitSuffix {
    /// The side whose number it qualifies.
    pub side: Side,
    /// The unit's dimension, in SI base units (`kg m s^-2` for `N`).
    pub dimension: Vec<UnitFactor>,
    /// Where the unit was written.
    pub span: Span,
}

/// A function applied to one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Func {
    /// `sqrt(x)`, the nonnegative square root.
    Sqrt,
    /// `abs(x)`
    Abs,
    /// The nonnegative `n`-th root, `n ≥ 2`, written as the power
    /// `x^(1/n)`; `x^(p/n)` is this root raised to the integer power `p`.
    Root(u32),
    /// `sin(x)`, x in radians.
    Sin,
    /// `cos(x)`, x in radians.
    Cos,
    /// `exp(x)`
    Exp,
    /// `log(x)`, the natural logarithm, for `x > 0`.
    Log,
}

impl Func {
    /// The functions written by name, with their names.
    pub const NAMED: [(&'static str, Func); 6] = [
        ("sqrt", Func::Sqrt),
        ("abs", Func::Abs),
        ("sin", Func::Sin),
        ("cos", Func::Cos),
        ("exp", Func::Exp),
        ("log", Func::Log),
    ];

    /// The function called `name` in a derivation file.
    pub fn named(name: &str) -> Option<Func> {
        Func::NAMED
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, f)| f)
    }

    /// The name written in a file (`None` for a root, written as a power).
    pub fn name(self) -> Option<&'static str> {
        Func::NAMED
            .iter()
            .find(|(_, f)| *f == self)
            .map(|&(n, _)| n)
    }

    /// Whether the function is one of `sin`, `cos`, `exp`, `log`, which
    /// take a dimensionless argument and give a dimensionless value.
    pub fn is_transcendental(self) -> bool {
        matches!(self, Func::Sin | Func::Cos | Func::Exp | Func::Log)
    }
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
    /// `sqrt(x)`, `abs(x)`, `sin(x)`, …, and `x^(1/n)`
    Call(Spanned<Func>, Box<Expr>),
}

/// `step ID "title"? RELATION JUSTIFICATION`
#[derive(Clone, Debug)]
pub struct Step {
    /// The step's identifier, e.g. `1.5.3`.
    pub id: Spanned<String>,
    /// The note's words introducing the step, if given.
    pub title: Option<Spanned<String>>,
    /// `for all X in [LO, HI]:` before the relation: the step states the
    /// relation for every value of `X` in the closed range.
    pub quantifier: Option<Quantifier>,
    /// What the step states.
    pub relation: Relation,
    /// Further results, for a step that states several joined by `or`
    /// (`x = a or x = b`): the step holds when one of them does.
    pub cases: Vec<Relation>,
    /// Why it holds.
    pub justification: Justification,
    /// The whole declaration.
    pub span: Span,
}

/// `for all X in [LO, HI]`: the bound variable and its closed range.
#[derive(Clone, Debug)]
pub struct Quantifier {
    /// The bound symbol (declared like any other).
    pub variable: Spanned<String>,
    /// The lower end of the range.
    pub lo: Expr,
    /// The upper end.
    pub hi: Expr,
    /// From `for` to the colon.
    pub span: Span,
}

impl Quantifier {
    /// Whether two quantifiers bind the same variable over the same range
    /// as written.
    pub fn same_as(&self, other: &Quantifier) -> bool {
        self.variable.value == other.variable.value
            && self.lo.to_string() == other.lo.to_string()
            && self.hi.to_string() == other.hi.to_string()
    }
}

impl std::fmt::Display for Quantifier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "for all {} in [{}, {}]",
            self.variable.value, self.lo, self.hi
        )
    }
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
    /// `raise to power (p/q)`: both sides raised to the fraction `p/q`
    /// (`q ≥ 2`, in lowest terms).
    RaiseToFraction(Spanned<(i64, u32)>),
    /// `transitivity`: `a ⋈ b` and `b ⋈ c` give `a ⋈ c`.
    Transitivity,
    /// `weaken`: a bound replaced by a weaker one, certified as ⇒.
    Weaken,
    /// `compare coefficients of X`: from `for all X in [LO, HI]: P = Q`, a
    /// polynomial identity in `X`, one of its coefficient equations.
    CompareCoefficients(Spanned<String>),
    /// `worst case X = V`: from a premise `for all X in [LO, HI]: R(X)`,
    /// the relation `R(V)` with `V` in the range; an equivalence when
    /// `R(V)` gives back `R(X)` for every `X` of the range.
    WorstCase {
        /// The bound variable.
        variable: Spanned<String>,
        /// The value it takes.
        value: Expr,
    },
    /// `instance of STEP with x -> e, …`: the premise, read as a law that
    /// holds for every admissible value of the renamed symbols, with each
    /// `x` replaced by `e` at once (the premise is the step's only one).
    Instance(Vec<Renaming>),
    /// `substitute EXPR`: a compound expression (or one occurrence of it)
    /// replaced by what the second premise, an equation `EXPR = r`, says it
    /// equals; certified after eliminating a symbol that equation
    /// determines.
    SubstituteExpr(Expr),
    /// `combine roots`: `√a·√b → √(ab)` and `√a/√b → √(a/b)` in the step
    /// (and its premise, if any), for certified nonnegative radicands.
    CombineRoots,
    /// `evaluate [within TOL]`: the step's side evaluated at the exact
    /// values the premises give its symbols; with `within`, a `≈` step
    /// holds to the relative tolerance `TOL`.
    Evaluate(Option<Spanned<Rational>>),
}

/// One `x -> e` of an `instance` justification.
#[derive(Clone, Debug)]
pub struct Renaming {
    /// The symbol of the law that is renamed.
    pub symbol: Spanned<String>,
    /// What replaces it.
    pub value: Expr,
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
