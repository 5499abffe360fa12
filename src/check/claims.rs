//! What a certified step claims, in a form the numeric cross-check can test
//! without the exact layer's polynomials.
//!
//! The rules (`check::rules`) certify more than one identity: a sign
//! (`F − E ≥ 0` for `weaken`), that one difference is a positive multiple of
//! another (`d_S / (a² − b²) > 0` for `square both sides`), that two middle
//! terms agree (`transitivity`). Each such fact is stated here as
//! expressions built from the syntax the author wrote, so the numeric layer
//! can evaluate them at its own random points, with its own arithmetic.
//! Every fact holds at every admissible point (the declared domains and the
//! `assume` facts); [`Claims::implication`] adds the claim the rule exists
//! for: wherever every premise holds, the step holds.

use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Expr, ExprKind, RelOp, Relation};
use crate::syntax::span::{Span, Spanned};
use rug::Rational;

/// One fact about expressions of a step, true at every admissible point.
#[derive(Clone, Debug)]
pub enum Claim {
    /// `expr` has a sign in `signs`.
    Sign {
        /// The expression.
        expr: Expr,
        /// Its possible signs.
        signs: SignSet,
    },
    /// `num / den` has a sign in `signs` wherever both are nonzero: `num`
    /// is a multiple of `den` by a factor of that sign.
    RatioSign {
        /// The multiple.
        num: Expr,
        /// The base.
        den: Expr,
        /// The factor's possible signs.
        signs: SignSet,
    },
    /// `a = b`.
    Equal {
        /// One side.
        a: Expr,
        /// The other.
        b: Expr,
    },
    /// `step = k · premise` once each of `names` is replaced by its value
    /// from one of `definitions` (an equation linear in it, or one reading
    /// `X² = v`, taking the root of the sign the symbol is declared with).
    Substituted {
        /// The step's difference.
        step: Expr,
        /// The first premise's difference.
        premise: Expr,
        /// The equations defining the substituted symbols.
        definitions: Vec<Relation>,
        /// The substituted symbols.
        names: Vec<String>,
        /// The orientation `±1`.
        k: i8,
    },
}

/// What the numeric cross-check tests for a step checked by one of the
/// rules of `check::rules` (or a rearrangement that cancelled a factor).
#[derive(Clone, Debug, Default)]
pub struct Claims {
    /// Facts true at every admissible point (none for a step that is not
    /// certified: it claims nothing the numbers could contradict).
    pub facts: Vec<Claim>,
    /// Whether the step claims to hold wherever its premises hold.
    pub implication: bool,
}

impl Claims {
    /// The claims of a certified step: `facts`, and the implication.
    pub fn certified(facts: Vec<Claim>) -> Self {
        Claims {
            facts,
            implication: true,
        }
    }
}

fn node(kind: ExprKind, span: Span) -> Expr {
    Expr { kind, span }
}

/// `a − b`.
pub fn sub(a: &Expr, b: &Expr) -> Expr {
    node(
        ExprKind::Sub(Box::new(a.clone()), Box::new(b.clone())),
        a.span.to(b.span),
    )
}

/// `a · b`.
pub fn mul(a: &Expr, b: &Expr) -> Expr {
    node(
        ExprKind::Mul(Box::new(a.clone()), Box::new(b.clone())),
        a.span.to(b.span),
    )
}

/// `−a`.
pub fn neg(a: &Expr) -> Expr {
    node(ExprKind::Neg(Box::new(a.clone())), a.span)
}

/// `a^n`.
pub fn pow(a: &Expr, n: i64) -> Expr {
    node(
        ExprKind::Pow(Box::new(a.clone()), Spanned::new(n, a.span)),
        a.span,
    )
}

/// A number.
pub fn number(q: Rational, span: Span) -> Expr {
    node(ExprKind::Number(q), span)
}

/// The difference of a relation's normal form `d ⋈ 0`: `lhs − rhs`, or
/// `rhs − lhs` for `>` and `≥`.
pub fn difference(r: &Relation) -> Expr {
    match r.op.value {
        RelOp::Gt | RelOp::Ge => sub(&r.rhs, &r.lhs),
        _ => sub(&r.lhs, &r.rhs),
    }
}
