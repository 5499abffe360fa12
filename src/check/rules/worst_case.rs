//! `worst case X = V`: from `for all X in [LO, HI]: R(X)` to `R(V)`.
//!
//! Two things are certified. The *instance*: `V` lies in the range
//! (`V − LO ≥ 0`, `HI − V ≥ 0`) and the step is `R(V)`, rearranged (its
//! normal form a positive multiple of `R(V)`'s): that gives ⇒, for any `V`
//! in the range. The *worst case*: with the range in force, `R(V)` gives
//! back `R(X)` for every `X` of the range, because the slack `d(X) − d(V)`
//! of the normal forms `d ⋈ 0` is certified `≤ 0` there (the value `V`
//! is where `d` is largest). Then the step is equivalent to the premise
//! (⇔): `r·sin²(θ/2) ≤ ½` for all θ ∈ [0, π] is `r ≤ ½`, since
//! `r·sin²(θ/2) − r = −r·cos²(θ/2) ≤ 0`. An equation is an equivalence
//! only when its slack is identically zero. Without the worst case the
//! step stands as ⇒, and says why it is not ⇔.

use super::{certificate, failed_to_lower, kind_symbol, normal, not_certified, quotient, text};
use crate::algebra::context::RatFun;
use crate::algebra::lower::{Condition, LowerError, Requirement};
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{normal_with, Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Quantifier, Relation, Step};

/// `e` with the symbol `name` replaced by `value`.
fn substituted(e: &Expr, name: &str, value: &Expr) -> Expr {
    let b = |x: &Expr| Box::new(substituted(x, name, value));
    let kind = match &e.kind {
        ExprKind::Symbol(s) if s == name => return value.clone(),
        ExprKind::Number(_) | ExprKind::Symbol(_) => return e.clone(),
        ExprKind::Neg(a) => ExprKind::Neg(b(a)),
        ExprKind::Add(x, y) => ExprKind::Add(b(x), b(y)),
        ExprKind::Sub(x, y) => ExprKind::Sub(b(x), b(y)),
        ExprKind::Mul(x, y) => ExprKind::Mul(b(x), b(y)),
        ExprKind::Div(x, y) => ExprKind::Div(b(x), b(y)),
        ExprKind::Pow(a, n) => ExprKind::Pow(b(a), n.clone()),
        ExprKind::Call(f, a) => ExprKind::Call(f.clone(), b(a)),
    };
    Expr { kind, span: e.span }
}

/// The premise's relation at `X = V`, as written.
fn instance(r: &Relation, name: &str, value: &Expr) -> Relation {
    Relation {
        lhs: substituted(&r.lhs, name, value),
        rhs: substituted(&r.rhs, name, value),
        ..r.clone()
    }
}

/// Check a `worst case X = V` step.
pub fn check(
    setup: &mut Setup<'_>,
    step: &Step,
    premise_step: &Step,
    name: &str,
    value: &Expr,
) -> Outcome {
    let Some(q) = premise_step.quantifier.as_ref() else {
        // Name resolution refuses this; stay safe all the same.
        let mut o = Outcome::unproved(format!(
            "({}) is not quantified over `{name}`",
            premise_step.id.value
        ));
        o.claims = Some(Claims::default());
        return o;
    };
    let mut conditions: Vec<Condition> = Vec::new();
    let conclusion = match normal(setup, &step.relation, &mut conditions) {
        Ok(c) => c,
        Err(e) => return failed_to_lower(e),
    };
    let refuse = |setup: &mut Setup<'_>, conditions: &[Condition], reason: String| {
        // No counterexample search: the premise holds for all X, which a
        // point cannot show.
        let mut o = not_certified(setup, step, &[], None, conditions, reason);
        o.verdict = Verdict::Unproved;
        o
    };
    let mut mentioned = Vec::new();
    value.collect_symbols(&mut mentioned);
    if mentioned.iter().any(|m| m == name) {
        let reason = format!("the value `{value}` mentions `{name}` itself");
        return refuse(setup, &conditions, reason);
    }
    if let Err(e) = range_conditions(setup, value, q, &mut conditions) {
        return failed_to_lower(e);
    }
    if conditions.iter().any(|c| !c.holds()) {
        let reason = format!(
            "`{name} = {value}` is not certified to lie in the range [{}, {}] of ({})",
            q.lo, q.hi, premise_step.id.value
        );
        return refuse(setup, &conditions, reason);
    }
    // The instance R(V), lowered with X replaced.
    let inst_relation = instance(&premise_step.relation, name, value);
    let inst = {
        let mut l = setup.lowerer();
        let n = normal_with(&mut l, &inst_relation);
        conditions.extend(l.take_conditions());
        n
    };
    let inst = match inst {
        Ok(n) => n,
        Err(e) => return failed_to_lower(e),
    };
    let Some((m, sign)) = quotient(setup, &conclusion.d, &inst.d) else {
        let reason = format!(
            "the step is not ({}) at {name} = {value} rearranged: that instance reads `{}`",
            premise_step.id.value, inst_relation
        );
        return refuse(setup, &conditions, reason);
    };
    let kinds_agree = conclusion.kind == inst.kind;
    let sign_ok = match inst.kind {
        Kind::Eq | Kind::Ne => sign.within(SignSet::NONZERO),
        _ => sign == SignSet::POS,
    };
    if !kinds_agree || !sign_ok {
        let reason = format!(
            "({}) at {name} = {value} is `{inst_relation}`, a `{}` relation; the step is a \
             multiple of it by {} ({}), which does not keep the relation",
            premise_step.id.value,
            kind_symbol(inst.kind),
            text(setup, &m),
            sign.relation()
        );
        return refuse(setup, &conditions, reason);
    }
    let worst = worst_case_slack(setup, step, (premise_step, q), &inst);
    let equivalent = match (&worst, inst.kind) {
        (Some((s, _)), Kind::Eq | Kind::Ne) => s.is_zero(),
        (Some((_, sign)), _) => sign.within(SignSet::NONPOS),
        (None, _) => false,
    };
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(if equivalent {
        Implication::Equivalent
    } else {
        Implication::Implies
    });
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, &conditions);
    o.certificate = Some(certificate(
        setup,
        format!(
            "(step) = m · ({}) at {name} = {value}, with {value} in [{}, {}]",
            premise_step.id.value, q.lo, q.hi
        ),
        &m,
        sign,
    ));
    o.notes.push(worst_case_note(
        setup,
        premise_step,
        (name, value),
        &worst,
        equivalent,
    ));
    // The numbers test the instance; that the premise, which holds for all
    // X, implies the step cannot be tested at a point.
    o.claims = Some(Claims {
        facts: vec![Claim::RatioSign {
            num: claims::difference(&step.relation),
            den: claims::difference(&inst_relation),
            signs: sign,
        }],
        implication: false,
    });
    o
}

/// The side conditions `V − LO ≥ 0` and `HI − V ≥ 0` that put `V` in the
/// range, added to `conditions` with their certified signs.
fn range_conditions(
    setup: &mut Setup<'_>,
    value: &Expr,
    q: &Quantifier,
    conditions: &mut Vec<Condition>,
) -> Result<(), LowerError> {
    let lowered = {
        let mut l = setup.lowerer();
        let v = l
            .lower(value)
            .and_then(|v| Ok((v, l.lower(&q.lo)?, l.lower(&q.hi)?)));
        conditions.extend(l.take_conditions());
        v
    };
    let Ok((v, lo, hi)) = lowered else {
        return Err(LowerError::TooLarge(value.span));
    };
    for (what, d) in [
        (claims::sub(value, &q.lo).to_string(), setup.cx.sub(&v, &lo)),
        (claims::sub(&q.hi, value).to_string(), setup.cx.sub(&hi, &v)),
    ] {
        let Ok(d) = d else {
            return Err(LowerError::TooLarge(value.span));
        };
        let certified = setup.cx.sign(&d);
        conditions.push(Condition {
            requirement: Requirement::Nonnegative,
            text: what,
            span: value.span,
            certified,
            value: d,
        });
    }
    Ok(())
}

/// The slack `d(X) − d(V)` of the premise over its instance, with its sign
/// certified while the range is in force; `None` when the range cannot be
/// put in force or the slack cannot be formed.
fn worst_case_slack(
    setup: &mut Setup<'_>,
    step: &Step,
    (premise_step, q): (&Step, &Quantifier),
    inst: &Normal,
) -> Option<(RatFun, SignSet)> {
    let in_force = setup.enter(q)?;
    let body = setup.normal(&premise_step.relation);
    let slack = body.and_then(|b| {
        setup
            .cx
            .sub(&b.d, &inst.d)
            .map_err(|_| LowerError::TooLarge(step.span))
    });
    let sign = slack.as_ref().ok().map(|s| (s.clone(), setup.cx.sign(s)));
    setup.leave(in_force);
    sign
}

/// Whether `V` is the worst case (⇔), and why not when it is not.
fn worst_case_note(
    setup: &Setup<'_>,
    premise_step: &Step,
    (name, value): (&str, &Expr),
    worst: &Option<(RatFun, SignSet)>,
    equivalent: bool,
) -> String {
    match (worst, equivalent) {
        (Some((slack, _)), true) => format!(
            "{name} = {value} is the worst case: over the whole range the premise's difference \
             exceeds its value there by {} ≤ 0, so the step gives back ({}) (⇔)",
            text(setup, slack),
            premise_step.id.value
        ),
        (Some((slack, s)), false) => format!(
            "the instance {name} = {value} only (⇒): the premise's difference exceeds its \
             value there by {}, which is {} over the range, not certified ≤ 0",
            text(setup, slack),
            s.relation()
        ),
        (None, _) => format!(
            "the instance {name} = {value} only (⇒): the range of ({}) could not be put in force",
            premise_step.id.value
        ),
    }
}
