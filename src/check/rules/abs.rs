//! `split abs`: from `abs(x) < y` (or `≤`) to one side of `−y < x < y`.
//!
//! `|x| < y` holds exactly when both `x < y` and `−y < x` hold, whatever
//! the sign of `y`. A step states one side: the *upper* side `x − y ⋈ 0`
//! or the *lower* side `−y − x ⋈ 0`, written in any rearranged form: its
//! normal form must be `m · (x − y)` or `m · (−y − x)` with `m` certified
//! positive. Each side alone is weaker than the premise, so each step is
//! one-way (⇒); the two sides together are equivalent to it. `|x| > y` and
//! `|x| = y` are disjunctions (`x > y` or `x < −y`), which no single step
//! states, and are refused.

use super::{
    certificate, failed_to_lower, kind_follows, kind_symbol, lower, normal, not_certified,
    quotient, sides, text,
};
use crate::algebra::context::RatFun;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Func, Step};

/// The argument of `abs(…)` when `e` is one.
fn abs_argument(e: &Expr) -> Option<&Expr> {
    match &e.kind {
        ExprKind::Call(f, inner) if f.value == Func::Abs => Some(inner),
        _ => None,
    }
}

/// `−y` as text, parenthesised unless `y` is a number or a symbol.
fn negated(y: &Expr) -> String {
    match y.kind {
        ExprKind::Number(_) | ExprKind::Symbol(_) => format!("-{y}"),
        _ => format!("-({y})"),
    }
}

/// Check a `split abs` step.
pub fn split(setup: &mut Setup<'_>, step: &Step, premise_step: &Step) -> Outcome {
    let p = sides(&premise_step.relation);
    let mut conditions = Vec::new();
    let (premise, conclusion) = match (
        normal(setup, &premise_step.relation, &mut conditions),
        normal(setup, &step.relation, &mut conditions),
    ) {
        (Ok(p), Ok(c)) => (p, c),
        (Err(e), _) | (_, Err(e)) => return failed_to_lower(e),
    };
    let premises = [premise.clone()];
    let refuse = |setup: &mut Setup<'_>, conditions: &[_], reason: String| {
        not_certified(
            setup,
            step,
            &premises,
            Some(&conclusion),
            conditions,
            reason,
        )
    };
    let x = match bounded_argument(premise_step) {
        Ok(x) => x,
        Err(reason) => return refuse(setup, &conditions, reason),
    };
    let y = p.hi;
    let (xv, yv) = match (
        lower(setup, x, &mut conditions),
        lower(setup, y, &mut conditions),
    ) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return failed_to_lower(e),
    };
    let (upper, lower_side) = match (
        setup.cx.sub(&xv, &yv),
        setup.cx.sub(&setup.cx.neg(&yv), &xv),
    ) {
        (Ok(u), Ok(l)) => (u, l),
        _ => return failed_to_lower(crate::algebra::lower::LowerError::TooLarge(step.span)),
    };
    if matches!(conclusion.kind, Kind::Eq | Kind::Ne) {
        let reason = "a side of −y < x < y is an inequality: write `x < y` or `-y < x`";
        return refuse(setup, &conditions, reason.into());
    }
    let found = [("upper", &upper), ("lower", &lower_side)]
        .into_iter()
        .find_map(|(name, base)| {
            quotient(setup, &conclusion.d, base)
                .filter(|(_, s)| *s == crate::algebra::sign::SignSet::POS)
                .map(|(m, s)| (name, base.clone(), m, s))
        });
    let Some((side, _, m, sign)) = found else {
        let reason = format!(
            "the step is neither side of −y {op} x {op} y with x = {x} and y = {y}: the upper \
             side reads `{x} {op} {y}`, the lower side `{} {op} {x}` (each up to a positive \
             factor)",
            negated(y),
            op = kind_symbol(p.kind)
        );
        return refuse(setup, &conditions, reason);
    };
    if !kind_follows(p.kind, conclusion.kind) {
        let reason = format!(
            "|x| ≤ y gives only the non-strict sides: the {side} side must read `{}` with ≤",
            if side == "upper" {
                format!("{x} <= {y}")
            } else {
                format!("{} <= {x}", negated(y))
            }
        );
        return refuse(setup, &conditions, reason);
    }
    let mut o = certified(setup, step, (x, y), p.kind, side, (&m, sign));
    o.conditions = condition_reports(setup, &conditions);
    o
}

/// The `x` of a premise `abs(x) < y` or `abs(x) <= y` (either way round);
/// why the premise is refused, otherwise.
fn bounded_argument(premise_step: &Step) -> Result<&Expr, String> {
    let p = sides(&premise_step.relation);
    match (abs_argument(p.lo), abs_argument(p.hi), p.kind) {
        (Some(x), _, Kind::Lt | Kind::Le) => Ok(x),
        (_, Some(_), Kind::Lt | Kind::Le) => Err(format!(
            "the premise ({}) bounds |x| from below: |x| > y means x > y or x < −y, two \
             cases that no single step states; `split abs` needs `abs(x) < y` or `abs(x) <= y`",
            premise_step.id.value
        )),
        (Some(_), _, _) | (_, Some(_), _) => Err(format!(
            "the premise ({}) is `{}`: |x| = y means x = y or x = −y, two cases; \
             `split abs` needs `abs(x) < y` or `abs(x) <= y`",
            premise_step.id.value, premise_step.relation
        )),
        _ => Err(format!(
            "`split abs` needs a premise of the form `abs(x) < y` or `abs(x) <= y` (or \
             `y > abs(x)`); ({}) is `{}`",
            premise_step.id.value, premise_step.relation
        )),
    }
}

/// The certified outcome of a step that is the `side` ("upper" or
/// "lower") of `−y ⋈ x ⋈ y`, `m` times it with `m` of sign `sign`.
fn certified(
    setup: &Setup<'_>,
    step: &Step,
    (x, y): (&Expr, &Expr),
    kind: Kind,
    side: &str,
    (m, sign): (&RatFun, SignSet),
) -> Outcome {
    let op = kind_symbol(kind);
    let (side_text, side_expr) = if side == "upper" {
        (format!("{x} {op} {y}"), claims::sub(x, y))
    } else {
        (
            format!("{} {op} {x}", negated(y)),
            claims::sub(&claims::neg(y), x),
        )
    };
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Implies);
    o.orientation = Some(1);
    o.certificate = Some(certificate(
        setup,
        format!(
            "|x| {op} y ⇔ −y {op} x {op} y with x = {x}, y = {y}; (step) = m · ({side} side: \
             {side_text}), m = {}",
            text(setup, m),
        ),
        m,
        sign,
    ));
    o.notes.push(format!(
        "keeps the {side} side {side_text} of |{x}| {op} {y}; the two sides together are \
         equivalent to it"
    ));
    o.claims = Some(Claims::certified(vec![Claim::RatioSign {
        num: claims::difference(&step.relation),
        den: side_expr,
        signs: sign,
    }]));
    o
}
