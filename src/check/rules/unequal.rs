//! Relations written with `≠` (or `!=`).
//!
//! `d ≠ 0` survives any multiplier certified nonzero, of either sign: the
//! rules that multiply, divide, add, subtract, rearrange and substitute keep
//! it, and are then equivalences (⇔). The rules whose certificates compare
//! sizes (`take square roots`, powers, `split abs`, `transitivity`,
//! `weaken`, `solve for`) do not apply to it, and say so; `identity` proves
//! `e ≠ 0` from a certified sign of `e`.

use super::{certificate, quotient};
use crate::algebra::context::RatFun;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Normal, Setup};
use crate::check::step::Outcome;
use crate::syntax::ast::{RelOp, Relation, Rule, RuleKind, Step};

/// An unproved outcome when a `≠` relation meets a rule that cannot keep
/// it; `None` when the rule applies.
pub fn refuse_unsupported(step: &Step, premises: &[&Step], rule: &Rule) -> Option<Outcome> {
    let unequal = std::iter::once(step)
        .chain(premises.iter().copied())
        .any(|s| s.relation.op.value == RelOp::Ne);
    let keeps = matches!(
        rule.kind,
        RuleKind::Multiply(_)
            | RuleKind::Divide(_)
            | RuleKind::Add(_)
            | RuleKind::Subtract(_)
            | RuleKind::Rearrange
            | RuleKind::CompleteSquare
            | RuleKind::Substitute(_)
            | RuleKind::Identity
    );
    if !unequal || keeps {
        return None;
    }
    let mut o = Outcome::unproved(format!(
        "`{}` does not apply to `≠`: a relation `a != b` is kept by `multiply by`, `divide \
         by`, `add`, `subtract`, `rearrange` and `substitute` (with a nonzero multiplier), \
         and proved by `identity`",
        crate::check::step::rule_words(rule)
    ));
    o.claims = Some(Claims::default());
    Some(o)
}

/// Decide `d_S = k·m·d_P` when the premise or the step is a `≠`.
pub fn decide(
    setup: &mut Setup<'_>,
    premise: &Normal,
    conclusion: &Normal,
    m: &RatFun,
    m_text: &str,
    step: &Step,
    premise_relation: Option<&Relation>,
) -> Outcome {
    let refused = |reason: String| {
        let mut o = Outcome::unproved(reason);
        o.claims = Some(Claims::default());
        o
    };
    if premise.kind != Kind::Ne || conclusion.kind != Kind::Ne {
        return refused(
            "a `≠` relation gives a `≠` relation, and only a `≠` relation gives one".into(),
        );
    }
    let Ok(product) = setup.cx.mul(m, &premise.d) else {
        return refused("the expressions grow too large to expand exactly".into());
    };
    let Some((km, _)) = quotient(setup, &conclusion.d, &product)
        .filter(|(q, _)| q.as_constant().is_some_and(|c| c == 1 || c == -1))
    else {
        return refused(
            "the rule does not give this relation: after the rule, the two sides differ from \
             the step's by more than a rearrangement"
                .into(),
        );
    };
    let k = if km.as_constant().is_some_and(|c| c == 1) {
        1
    } else {
        -1
    };
    let sign = setup.cx.sign(m);
    if !sign.within(SignSet::NONZERO) || sign == SignSet::EMPTY {
        return refused(format!(
            "cannot certify that the multiplier {m_text} is nonzero (it is {sign} under the \
             assumptions): a zero multiplier turns `≠` into `0 ≠ 0`"
        ));
    }
    let mut o = Outcome::new(Verdict::Certified);
    o.orientation = Some(k);
    o.implication = Some(Implication::Equivalent);
    o.certificate = Some(certificate(
        setup,
        format!(
            "(step) = {}({m_text}) · (premise), both as lhs − rhs ≠ 0, the multiplier nonzero",
            if k == 1 { "" } else { "−" }
        ),
        m,
        sign,
    ));
    let ratio = if k == 1 { sign } else { sign.neg() };
    // After a substitution the premise as written is not the one compared.
    let facts = match premise_relation {
        Some(p) if matches!(ratio, SignSet::POS | SignSet::NEG) => vec![Claim::RatioSign {
            num: claims::difference(&step.relation),
            den: claims::difference(p),
            signs: ratio,
        }],
        _ => Vec::new(),
    };
    o.claims = Some(Claims::certified(facts));
    o
}
