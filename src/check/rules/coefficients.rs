//! `compare coefficients of X`: from `for all X in [LO, HI]: P = Q` to one
//! coefficient equation.
//!
//! A polynomial in `X` that vanishes at every point of an interval with
//! more than one point vanishes identically: each of its coefficients (a
//! polynomial in the other symbols) is zero. So from a premise that holds
//! for all `X` of a range certified wider than a point, and whose
//! difference `P − Q` is a polynomial in `X` over a denominator free of it,
//! every `c_k = 0` follows, `c_k` the coefficient of `X^k` of the
//! numerator. The step must be one of them, up to a certified nonzero
//! factor: `A·x + B = 2·x + 3` for all `x` gives `A = 2` and `B = 3`. The
//! step says less than the premise: ⇒.

use super::{certificate, failed_to_lower, normal, not_certified, quotient, text};
use crate::algebra::context::{RatFun, VarKind};
use crate::algebra::poly::{Poly, Var};
use crate::algebra::sign::SignSet;
use crate::check::claims::Claims;
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::Step;

/// Whether `p` depends on `x` through an atom (a root, an absolute value
/// or a function of an expression in `x`).
fn through_atom(setup: &Setup<'_>, p: &Poly, x: Var) -> bool {
    p.vars().into_iter().any(|v| {
        !matches!(setup.cx.kind(v), VarKind::Symbol { .. })
            && setup
                .cx
                .kind(v)
                .arguments()
                .into_iter()
                .any(|a| a.contains(x) || through_atom(setup, a, x))
    })
}

/// Check a `compare coefficients of X` step.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise_step: &Step, name: &str) -> Outcome {
    let mut conditions = Vec::new();
    let (premise, conclusion) = match (
        normal(setup, &premise_step.relation, &mut conditions),
        normal(setup, &step.relation, &mut conditions),
    ) {
        (Ok(p), Ok(c)) => (p, c),
        (Err(e), _) | (_, Err(e)) => return failed_to_lower(e),
    };
    let refuse = |setup: &mut Setup<'_>, conditions: &[_], reason: String| {
        // The premise holds for all X, which no point can show: no search.
        let mut o = not_certified(setup, step, &[], None, conditions, reason);
        o.verdict = Verdict::Unproved;
        o
    };
    let quantified = premise_step
        .quantifier
        .as_ref()
        .filter(|q| q.variable.value == name);
    let Some(q) = quantified else {
        let reason = format!(
            "`compare coefficients of {name}` needs a premise `for all {name} in [LO, HI]: P = Q`; \
             ({}) is not quantified over `{name}`",
            premise_step.id.value
        );
        return refuse(setup, &conditions, reason);
    };
    let Some(&x) = setup.vars.get(name) else {
        return refuse(setup, &conditions, format!("unknown symbol `{name}`"));
    };
    if premise.kind != Kind::Eq || conclusion.kind != Kind::Eq {
        let reason = "comparing coefficients takes an equation that holds for every value of \
                      the range to an equation between coefficients"
            .to_string();
        return refuse(setup, &conditions, reason);
    }
    // The range must hold more than one point.
    let width = {
        let mut l = setup.lowerer();
        match (l.lower(&q.lo), l.lower(&q.hi)) {
            (Ok(lo), Ok(hi)) => setup.cx.sub(&hi, &lo).ok(),
            _ => None,
        }
    };
    if !width.is_some_and(|w| setup.cx.sign(&w) == SignSet::POS) {
        let reason = format!(
            "the range [{}, {}] is not certified to hold more than one point",
            q.lo, q.hi
        );
        return refuse(setup, &conditions, reason);
    }
    let d = &premise.d;
    if d.den.contains(x) || through_atom(setup, &d.den, x) || through_atom(setup, &d.num, x) {
        let reason = format!(
            "({}) is not a polynomial in {name} (over a denominator free of it): its difference \
             has {name} in a denominator, a root, an absolute value or a function",
            premise_step.id.value
        );
        return refuse(setup, &conditions, reason);
    }
    if conclusion.d.num.contains(x) || conclusion.d.den.contains(x) {
        let reason = format!("a coefficient of {name} does not depend on {name}; the step does");
        return refuse(setup, &conditions, reason);
    }
    let coefficients = d.num.coefficients_in(x);
    let found = coefficients.iter().enumerate().find_map(|(k, c)| {
        let base = RatFun::poly(c.clone());
        quotient(setup, &conclusion.d, &base)
            .filter(|(_, s)| s.within(SignSet::NONZERO))
            .map(|(m, s)| (k, base, m, s))
    });
    let Some((k, base, m, sign)) = found else {
        let listed: Vec<String> = coefficients
            .iter()
            .enumerate()
            .map(|(k, c)| format!("{name}^{k}: {} = 0", text(setup, &RatFun::poly(c.clone()))))
            .collect();
        let reason = format!(
            "the step is none of the coefficient equations of ({}) in {name}, which are: {}",
            premise_step.id.value,
            listed.join("; ")
        );
        return refuse(setup, &conditions, reason);
    };
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Implies);
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, &conditions);
    o.certificate = Some(certificate(
        setup,
        format!(
            "({}) holds for every {name} in [{}, {}], so each coefficient of its numerator in \
             {name} vanishes; (step) = m · (coefficient of {name}^{k}: {})",
            premise_step.id.value,
            q.lo,
            q.hi,
            text(setup, &base)
        ),
        &m,
        sign,
    ));
    o.notes.push(format!(
        "the coefficient of {name}^{k} of ({}); the others vanish too",
        premise_step.id.value
    ));
    // A premise for all X cannot be tested at a point.
    o.claims = Some(Claims {
        facts: Vec::new(),
        implication: false,
    });
    o
}
