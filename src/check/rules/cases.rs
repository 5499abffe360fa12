//! A step with two (or more) results: `x = a or x = b`, the roots of an
//! equation as cases.
//!
//! The step's results must be equations `L_i = R_i`, and it is given by
//! `solve for X` or `take square roots` from one equation `P`. A
//! disjunction of equations is one equation, `∏ (L_i − R_i) = 0`, so the
//! frame of [`super::super::step`] applies to that product: the step is
//! certified when `d_P = q · ∏ (L_i − R_i)` with `q` certified nonzero
//! (its denominator included), and it is then an equivalence (⇔): `x² = y`
//! gives `x = sqrt(y) or x = -sqrt(y)` for any `y ≥ 0` since `(x − √y)(x +
//! √y) = x² − y`, and `x^2 - 3*x + 2 = 0` gives `x = 1 or x = 2`.
//!
//! A counterexample is a point where `P` holds and every result fails,
//! which the search finds with the product as the step's normal form. No
//! rule takes a step with several results as its premise ([`refuse_cases`]):
//! each case is its own derivation.

use super::{certificate, failed_to_lower, normal, not_certified, quotient, text};
use crate::algebra::context::RatFun;
use crate::algebra::lower::LowerError;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{RelOp, Rule, RuleKind, Step};

/// An unproved outcome when a step with several results is a premise, or
/// states them by a rule that cannot give cases.
pub fn refuse_cases(step: &Step, premises: &[&Step], rule: &Rule) -> Option<Outcome> {
    if let Some(p) = premises.iter().find(|p| !p.cases.is_empty()) {
        return Some(Outcome::unproved(format!(
            "({}) has several results (`… or …`), which no rule takes as a premise: write \
             each case as a step of its own from the equation",
            p.id.value
        )));
    }
    if !step.cases.is_empty()
        && !matches!(rule.kind, RuleKind::Solve(_) | RuleKind::TakeSquareRoots)
    {
        return Some(Outcome::unproved(
            "a step with several results (`x = a or x = b`) is given by `solve for X` or \
             `take square roots` from one equation",
        ));
    }
    None
}

/// Check a step with several results from its one premise.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise: &Step) -> Outcome {
    let relations: Vec<_> = std::iter::once(&step.relation).chain(&step.cases).collect();
    if let Some(r) = relations.iter().find(|r| r.op.value != RelOp::Eq) {
        return Outcome::unproved(format!(
            "each result of a step with several must be an equation; `{r}` is not"
        ));
    }
    let mut conditions = Vec::new();
    let lowered = (|| {
        let p = normal(setup, &premise.relation, &mut conditions)?;
        let mut product = None;
        for r in &relations {
            let n = normal(setup, r, &mut conditions)?;
            product = Some(match product {
                None => n.d,
                Some(acc) => setup
                    .cx
                    .mul(&acc, &n.d)
                    .map_err(|_| LowerError::TooLarge(step.span))?,
            });
        }
        Ok::<_, LowerError>((
            p,
            product.unwrap_or_else(|| RatFun::constant(rug::Rational::from(1))),
        ))
    })();
    let (p, product) = match lowered {
        Ok(v) => v,
        Err(e) => return failed_to_lower(e),
    };
    let joined = Normal {
        d: product.clone(),
        kind: Kind::Eq,
    };
    let fail = |setup: &mut Setup<'_>, conditions: &[_], reason: String| {
        not_certified(
            setup,
            step,
            std::slice::from_ref(&p),
            Some(&joined),
            conditions,
            reason,
        )
    };
    if p.kind != Kind::Eq {
        return fail(
            setup,
            &conditions,
            format!(
                "({}) is not an equation: its cases are not roots",
                premise.id.value
            ),
        );
    }
    let Some((q, sign)) = quotient(setup, &p.d, &product) else {
        let reason = format!(
            "({}) (as lhs − rhs) is not a multiple of the product of the results, {}: the \
             results are not its roots",
            premise.id.value,
            text(setup, &product)
        );
        return fail(setup, &conditions, reason);
    };
    if !sign.within(SignSet::NONZERO) {
        let reason = format!(
            "({}) is the product of the results times {}, which is {sign} under the \
             assumptions, not certified nonzero",
            premise.id.value,
            text(setup, &q)
        );
        return fail(setup, &conditions, reason);
    }
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Equivalent);
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, &conditions);
    o.certificate = Some(certificate(
        setup,
        format!(
            "({}) = q · ∏ (lhs − rhs of each result), both as lhs − rhs; q ≠ 0, so the \
             premise holds exactly when one of the results does",
            premise.id.value
        ),
        &q,
        sign,
    ));
    o.notes.push(format!(
        "{} results: the premise holds exactly when one of them does",
        relations.len()
    ));
    let mut den = claims::difference(relations[0]);
    for r in &relations[1..] {
        den = claims::mul(&den, &claims::difference(r));
    }
    let mut facts = Vec::new();
    if matches!(sign, SignSet::POS | SignSet::NEG) {
        facts.push(Claim::RatioSign {
            num: claims::difference(&premise.relation),
            den,
            signs: sign,
        });
    }
    // The step is a disjunction: the cross-check cannot test it as one
    // relation wherever the premise holds.
    o.claims = Some(Claims {
        facts,
        implication: false,
    });
    o
}
