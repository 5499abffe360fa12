//! `substitute EXPR`: a compound expression, or some of its occurrences,
//! replaced by what an equation says it equals.
//!
//! The premises are the relation `P` to substitute into and an equation
//! `Q`, one side of which is `EXPR` (exactly, as rational functions: `d_1 +
//! d_2` matches `d_2 + d_1`) and the other `r`. The step `S` may replace
//! every occurrence of `EXPR` in `P` by `r`, or only some. Either way, a
//! symbol `v` of `EXPR` that `Q` determines — `Q` linear in `v`, with a
//! coefficient certified nonzero, so `Q ⇔ v = V` — is eliminated from both:
//! once `v` is replaced by `V` everywhere, every occurrence of `EXPR`
//! becomes `r` and a replaced occurrence agrees with one left alone. In the
//! frame of [`super::super::step`], the step is certified when `d_S[v ↦ V]
//! = q · d_P[v ↦ V]` with `q` certified positive for an inequality (nonzero
//! for an equation). Since `Q` gives `v = V`, `P ⇔ P[v ↦ V]` and `S ⇔ S[v
//! ↦ V]` where `Q` holds, so the step is an equivalence under `Q` (⇒ when
//! `<` becomes `≤`, or when `q` may vanish). Each symbol of `EXPR` is tried
//! in turn; the first that works is the certificate's.

use super::{certificate, failed_to_lower, kind_follows, lower, normal, not_certified, quotient};
use crate::algebra::context::RatFun;
use crate::algebra::lower::{Condition, LowerError, Requirement};
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{normal_with, Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, RelOp, Step};

/// One way of eliminating a symbol: its value, and both relations after.
struct Elimination {
    name: String,
    coefficient: RatFun,
    premise: Normal,
    conclusion: Normal,
}

/// `v` solved from `Q` (as `d_Q = 0`, linear in `v` with a nonzero
/// coefficient), and `P`, `S` with `v` replaced.
fn eliminate(
    setup: &mut Setup<'_>,
    name: &str,
    equation: &Normal,
    target: &Step,
    step: &Step,
    conditions: &mut Vec<Condition>,
) -> Result<Option<Elimination>, LowerError> {
    let Some(&var) = setup.vars.get(name) else {
        return Ok(None);
    };
    let d = &equation.d;
    if d.den.contains(var) || d.num.degree_in(var) != 1 {
        return Ok(None);
    }
    let cs = d.num.coefficients_in(var);
    let coefficient = RatFun::poly(cs[1].clone());
    if !setup.cx.sign(&coefficient).within(SignSet::NONZERO) {
        return Ok(None);
    }
    let value = RatFun {
        num: cs[0].neg(),
        den: cs[1].clone(),
    };
    let value = setup
        .cx
        .normalize(value)
        .map_err(|_| LowerError::TooLarge(step.span))?;
    let mut l = setup.lowerer();
    l.set_override(name, value);
    let premise = normal_with(&mut l, &target.relation)?;
    let conclusion = normal_with(&mut l, &step.relation)?;
    conditions.extend(l.take_conditions());
    Ok(Some(Elimination {
        name: name.to_string(),
        coefficient,
        premise,
        conclusion,
    }))
}

/// Check a `substitute EXPR` step: `premises[0]` is substituted into,
/// `premises[1]` is the equation for `expr`.
pub fn check(setup: &mut Setup<'_>, step: &Step, premises: &[&Step], expr: &Expr) -> Outcome {
    let (target, equation_step) = (premises[0], premises[1]);
    let mut conditions = Vec::new();
    let lowered = (|| {
        let p = normal(setup, &target.relation, &mut conditions)?;
        let q = normal(setup, &equation_step.relation, &mut conditions)?;
        let s = normal(setup, &step.relation, &mut conditions)?;
        let e = lower(setup, expr, &mut conditions)?;
        let lhs = lower(setup, &equation_step.relation.lhs, &mut conditions)?;
        let rhs = lower(setup, &equation_step.relation.rhs, &mut conditions)?;
        Ok::<_, LowerError>((p, q, s, e, lhs, rhs))
    })();
    let (p, q, s, e, lhs, rhs) = match lowered {
        Ok(v) => v,
        Err(err) => return failed_to_lower(err),
    };
    let searched = [p.clone(), q.clone()];
    let fail = |setup: &mut Setup<'_>, conditions: &[Condition], reason: String| {
        not_certified(setup, step, &searched, Some(&s), conditions, reason)
    };
    if equation_step.relation.op.value != RelOp::Eq {
        let reason = format!(
            "({}) is not an equation, so it does not say what `{expr}` equals",
            equation_step.id.value
        );
        return fail(setup, &conditions, reason);
    }
    let matches = |side: &RatFun| setup.cx.equal(side, &e) == Ok(true);
    let (r_text, found) = if matches(&lhs) {
        (&equation_step.relation.rhs, true)
    } else if matches(&rhs) {
        (&equation_step.relation.lhs, true)
    } else {
        (&equation_step.relation.rhs, false)
    };
    if !found {
        let reason = format!(
            "neither side of ({}) is `{expr}`: write the equation as `{expr} = r`",
            equation_step.id.value
        );
        return fail(setup, &conditions, reason);
    }
    let mut names = Vec::new();
    expr.collect_symbols(&mut names);
    let mut tried = Vec::new();
    for name in &names {
        if setup
            .derivation
            .symbols
            .iter()
            .any(|d| &d.name.value == name && d.constant.is_some())
        {
            continue;
        }
        let mut cs = Vec::new();
        let elimination = match eliminate(setup, name, &q, target, step, &mut cs) {
            Ok(Some(el)) => el,
            Ok(None) => continue,
            Err(err) => return failed_to_lower(err),
        };
        let Some((m, sign)) = quotient(setup, &elimination.conclusion.d, &elimination.premise.d)
        else {
            tried.push(name.clone());
            continue;
        };
        let (pk, sk) = (elimination.premise.kind, elimination.conclusion.kind);
        let ok = keeps_relation(pk, sk, sign);
        if !ok {
            tried.push(name.clone());
            continue;
        }
        conditions.extend(cs);
        conditions.push(Condition {
            requirement: Requirement::Nonzero,
            text: format!(
                "the coefficient of {} in ({})",
                elimination.name, equation_step.id.value
            ),
            span: equation_step.relation.span,
            certified: setup.cx.sign(&elimination.coefficient),
            value: elimination.coefficient.clone(),
        });
        let substitution = Substitution {
            step,
            target,
            equation: equation_step,
            expr,
            replacement: r_text,
        };
        let mut o = certified(setup, &substitution, &elimination, (&m, sign));
        o.conditions = condition_reports(setup, &conditions);
        return o;
    }
    let reason = if tried.is_empty() {
        format!(
            "({}) determines none of the symbols of `{expr}`: it must be linear in one of \
             them with a coefficient certified nonzero, so that the symbol can be eliminated",
            equation_step.id.value
        )
    } else {
        format!(
            "after eliminating {} by ({}), the step is not ({}) (up to a certified factor): \
             replacing `{expr}` by `{r_text}` does not give this relation",
            tried.join(" or "),
            equation_step.id.value,
            target.id.value
        )
    };
    fail(setup, &conditions, reason)
}

/// Whether a step `q` times the premise (after the elimination, `q` of
/// sign `sign`) keeps the premise's relation `pk` as the step's `sk`.
fn keeps_relation(pk: Kind, sk: Kind, sign: SignSet) -> bool {
    match (pk, sk) {
        (Kind::Eq, Kind::Eq) => true,
        (Kind::Ne, Kind::Ne) => sign.within(SignSet::NONZERO),
        (Kind::Eq | Kind::Ne, _) | (_, Kind::Eq | Kind::Ne) => false,
        _ => kind_follows(pk, sk) && sign == SignSet::POS,
    }
}

/// What a `substitute EXPR` step does, as its certificate names it.
struct Substitution<'a> {
    step: &'a Step,
    /// The relation substituted into.
    target: &'a Step,
    /// The equation for `expr`.
    equation: &'a Step,
    expr: &'a Expr,
    /// The side of the equation that replaces `expr`.
    replacement: &'a Expr,
}

/// The certified outcome of a substitution whose `elimination` makes the
/// step `m` times the premise (`m` of sign `sign`); the numeric layer
/// re-tests it as a substitution when `m = ±1`.
fn certified(
    setup: &Setup<'_>,
    sub: &Substitution<'_>,
    elimination: &Elimination,
    (m, sign): (&RatFun, SignSet),
) -> Outcome {
    let Substitution {
        step,
        target,
        equation,
        expr,
        replacement,
    } = sub;
    let (pk, sk) = (elimination.premise.kind, elimination.conclusion.kind);
    let equivalent = pk == sk && !sign.may_be_zero();
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(if equivalent {
        Implication::Equivalent
    } else {
        Implication::Implies
    });
    o.orientation = Some(1);
    o.certificate = Some(certificate(
        setup,
        format!(
            "({}) says {expr} = {replacement}; with {} eliminated by it (linear, coefficient \
             ≠ 0), (step) = m · ({}), both as lhs − rhs ⋈ 0",
            equation.id.value, elimination.name, target.id.value
        ),
        m,
        sign,
    ));
    o.notes.push(format!(
        "replaces {expr} by {replacement} as ({}) says, in any of its occurrences: certified \
         by eliminating {} from both relations",
        equation.id.value, elimination.name
    ));
    let k = match m.as_constant() {
        Some(c) if c == 1 => Some(1),
        Some(c) if c == -1 => Some(-1),
        _ => None,
    };
    let facts = match k {
        Some(k) => vec![Claim::Substituted {
            step: claims::difference(&step.relation),
            premise: claims::difference(&target.relation),
            definitions: vec![equation.relation.clone()],
            names: vec![elimination.name.clone()],
            k,
        }],
        None => Vec::new(),
    };
    o.claims = Some(Claims::certified(facts));
    o
}
