//! `weaken`: from a bound to a weaker one, certified as ⇒.
//!
//! With both relations as `d ⋈ 0`, the step must be `d_S = c·d_P + g` for a
//! positive constant `c` and a *slack* `g` whose sign the domains certify:
//! `g ≤ 0` gives `d_S ≤ c·d_P`, so `d_P < 0 ⇒ d_S < 0`. From `x < E` the
//! step `x < F` has `g = E − F`: it holds when `F − E ≥ 0` is certified. A
//! strict step from a non-strict premise (or an equation) needs `g < 0`:
//! from `x ≤ E` to `x < F` when `F − E > 0`. `c` is 1 or the ratio of the
//! coefficients of a term both relations share (so `2·x < E` weakens to
//! `x < F` with `c = 1/2`). The step claims less than the premise: ⇒.

use super::{
    certificate, failed_to_lower, kind_follows, kind_symbol, not_certified, premise_and_conclusion,
    quotient, text,
};
use crate::algebra::context::RatFun;
use crate::algebra::lower::LowerError;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{ConditionReport, Implication, Verdict};
use crate::check::setup::{Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Relation, Step};
use rug::Rational;

/// Most shared terms tried for the constant `c`.
const MAX_SCALES: usize = 8;

/// The positive constants `c` to try: 1, then the ratios of the
/// coefficients of terms both normal forms have.
fn scales(setup: &Setup<'_>, step: &Normal, premise: &Normal) -> Vec<Rational> {
    let mut out = vec![Rational::from(1)];
    let shared = step
        .d
        .num
        .terms()
        .filter_map(|(m, cs)| {
            let cp = premise.d.num.terms().find(|(mp, _)| *mp == m)?.1;
            Some((cs.clone(), cp.clone()))
        })
        .take(MAX_SCALES);
    for (cs, cp) in shared {
        let ratio = RatFun {
            num: crate::algebra::poly::Poly::constant(cs).mul(&premise.d.den),
            den: crate::algebra::poly::Poly::constant(cp).mul(&step.d.den),
        };
        let Some(c) = setup.cx.normalize(ratio).ok().and_then(|r| r.as_constant()) else {
            continue;
        };
        if c > 0 && !out.contains(&c) {
            out.push(c);
        }
    }
    out
}

/// Check a `weaken` step.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise_step: &Step) -> Outcome {
    let mut conditions = Vec::new();
    let (premise, conclusion) =
        match premise_and_conclusion(setup, premise_step, step, &mut conditions) {
            Ok(v) => v,
            Err(e) => return failed_to_lower(e),
        };
    let premises = [premise.clone()];
    if matches!(conclusion.kind, Kind::Eq | Kind::Ne) || premise.kind == Kind::Ne {
        return not_certified(
            setup,
            step,
            &premises,
            Some(&conclusion),
            &conditions,
            "`weaken` turns a bound (`<`, `<=`, or an equation) into a weaker inequality \
             `<` or `<=`",
        );
    }
    // What the slack must be: ≤ 0, or < 0 when the step is strict and the
    // premise is not.
    let needed = if conclusion.kind == Kind::Lt && premise.kind != Kind::Lt {
        SignSet::NEG
    } else {
        SignSet::NONPOS
    };
    let mut tried = Vec::new();
    for c in scales(setup, &conclusion, &premise) {
        let cf = RatFun::constant(c.clone());
        let slack = setup
            .cx
            .mul(&cf, &premise.d)
            .and_then(|cp| setup.cx.sub(&conclusion.d, &cp));
        let Ok(slack) = slack else {
            return failed_to_lower(LowerError::TooLarge(step.span));
        };
        let sign = setup.cx.sign(&slack);
        if sign.within(needed) && sign != SignSet::EMPTY {
            return certified(setup, step, premise_step, &conditions, &c, &slack, sign);
        }
        tried.push((c, slack, sign));
    }
    let (c, slack, sign) = &tried[0];
    let scale = if *c == 1 {
        String::new()
    } else {
        format!("{c}·")
    };
    let looser = setup.cx.neg(slack);
    let reason = format!(
        "the step is not a certified weakening of ({}): it loosens the bound by {} \
         ({scale}premise − step, both as lhs − rhs), which is {} under the assumptions; \
         `weaken` needs it certified {}",
        premise_step.id.value,
        text(setup, &looser),
        sign.neg().relation(),
        needed.neg().relation(),
    );
    not_certified(
        setup,
        step,
        &premises,
        Some(&conclusion),
        &conditions,
        reason,
    )
}

fn certified(
    setup: &mut Setup<'_>,
    step: &Step,
    premise_step: &Step,
    conditions: &[crate::algebra::lower::Condition],
    c: &Rational,
    slack: &RatFun,
    sign: SignSet,
) -> Outcome {
    let scale = if *c == 1 {
        String::new()
    } else {
        format!("{c} · ")
    };
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Implies);
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, conditions);
    // The slack as the author reads it: how much looser the new bound is.
    let looser = setup.cx.neg(slack);
    o.conditions.push(ConditionReport {
        requirement: sign.neg().relation().into(),
        expression: format!("the slack {}", text(setup, &looser)),
        holds: true,
        because: setup.because(slack),
    });
    let p = &premise_step.relation;
    let cf = RatFun::constant(c.clone());
    o.certificate = Some(certificate(
        setup,
        format!(
            "(step) = {scale}(premise) − s, both as lhs − rhs, with the slack s = {} {}: the \
             premise's {} 0 gives the step's {} 0",
            text(setup, &looser),
            sign.neg().relation(),
            kind_symbol(super::sides(p).kind),
            kind_symbol(super::sides(&step.relation).kind)
        ),
        &cf,
        SignSet::POS,
    ));
    o.notes.push(format!(
        "weakens ({}) to a looser bound: the step follows from it, not conversely",
        premise_step.id.value
    ));
    let scaled = claims::mul(&claims::number(c.clone(), p.span), &claims::difference(p));
    o.claims = Some(Claims::certified(vec![Claim::Sign {
        expr: claims::sub(&claims::difference(&step.relation), &scaled),
        signs: sign,
    }]));
    o
}

/// Why `to` follows from `from` under the declared domains, when that is
/// certified the way `weaken` certifies a step: the same relation up to a
/// positive factor (`<` weakened to `≤` allowed), or one looser by a slack
/// of certified sign. `None` proves nothing.
pub fn implies(setup: &mut Setup<'_>, from: &Relation, to: &Relation) -> Option<String> {
    let a = setup.normal(from).ok()?;
    let b = setup.normal(to).ok()?;
    if matches!(b.kind, Kind::Eq | Kind::Ne) || a.kind == Kind::Ne {
        return None;
    }
    if let Some((_, sign)) = quotient(setup, &b.d, &a.d) {
        if sign == SignSet::POS && kind_follows(a.kind, b.kind) {
            return Some(format!(
                "`{to}` says less than `{from}`: the same relation, {} made {}",
                kind_symbol(a.kind),
                kind_symbol(b.kind)
            ));
        }
    }
    let needed = if b.kind == Kind::Lt && a.kind != Kind::Lt {
        SignSet::NEG
    } else {
        SignSet::NONPOS
    };
    for c in scales(setup, &b, &a) {
        let cf = RatFun::constant(c);
        let slack = setup
            .cx
            .mul(&cf, &a.d)
            .and_then(|ca| setup.cx.sub(&b.d, &ca))
            .ok()?;
        let sign = setup.cx.sign(&slack);
        if sign.within(needed) && sign != SignSet::EMPTY {
            return Some(format!(
                "`{to}` follows from `{from}`: it is looser by {} ({} under the assumptions)",
                text(setup, &setup.cx.neg(&slack)),
                sign.neg().relation()
            ));
        }
    }
    None
}
