//! `substitute X` from a premise `X^2 = …` when the sign of `X` is
//! certified.
//!
//! A definition `c₂·X² + c₀ = 0` (no term linear in `X`, `c₂` certified
//! nonzero) says `X² = v` with `v = −c₀/c₂`. When the domains certify
//! `X ≥ 0`, it gives `X = √v`; when `X ≤ 0`, `X = −√v`. No condition on
//! `v` is needed: wherever the definition holds, `v = X² ≥ 0`, so the root
//! is real and equals `X` there, which is all the substitution uses. The
//! rest is the `substitute` rule of [`crate::check::step`] unchanged.

use crate::algebra::context::RatFun;
use crate::algebra::lower::{Condition, LowerError, Requirement};
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::setup::{Kind, Normal, Setup};
use crate::syntax::ast::{RelOp, Step};

/// The value of `var` from the definition `def` (normal form `n`) when it
/// reads `X² = v` and the sign of `X` is certified; `None` otherwise.
pub fn value(
    setup: &mut Setup<'_>,
    def: &Step,
    n: &Normal,
    var: Var,
    name: &str,
    conditions: &mut Vec<Condition>,
) -> Result<Option<RatFun>, LowerError> {
    if n.kind != Kind::Eq || n.d.den.contains(var) || n.d.num.degree_in(var) != 2 {
        return Ok(None);
    }
    let cs = n.d.num.coefficients_in(var);
    if !cs[1].is_zero() {
        return Ok(None);
    }
    let sign = setup.cx.symbol_sign(var);
    let negative = if sign.within(SignSet::NONNEG) {
        false
    } else if sign.within(SignSet::NONPOS) {
        true
    } else {
        return Ok(None);
    };
    let too_large = |_| LowerError::TooLarge(def.relation.span);
    let coefficient = RatFun::poly(cs[2].clone());
    conditions.push(Condition {
        requirement: Requirement::Nonzero,
        text: format!("the coefficient of {name}^2 in ({})", def.id.value),
        span: def.relation.span,
        certified: setup.cx.sign(&coefficient),
        value: coefficient,
    });
    let square = setup
        .cx
        .normalize(RatFun {
            num: cs[0].neg(),
            den: cs[2].clone(),
        })
        .map_err(too_large)?;
    let root = setup.cx.sqrt(&square).map_err(too_large)?;
    Ok(Some(if negative { setup.cx.neg(&root) } else { root }))
}

/// Whether a `substitute` step took some symbol from a square: it has no
/// definition linear in it.
pub fn was_used(setup: &mut Setup<'_>, premises: &[&Step], names: &[String]) -> bool {
    names.iter().any(|name| {
        let Some(&var) = setup.vars.get(name) else {
            return false;
        };
        !premises[1..].iter().any(|def| {
            def.relation.op.value == RelOp::Eq
                && setup
                    .normal(&def.relation)
                    .is_ok_and(|n| !n.d.den.contains(var) && n.d.num.degree_in(var) == 1)
        })
    })
}

/// What the numeric cross-check re-tests for such a step: the identity
/// after a substitution it solves for itself, roots included.
pub fn claims(step: &Step, premises: &[&Step], names: &[String], k: i8) -> Claims {
    Claims::certified(vec![Claim::Substituted {
        step: claims::difference(&step.relation),
        premise: claims::difference(&premises[0].relation),
        definitions: premises[1..].iter().map(|p| p.relation.clone()).collect(),
        names: names.to_vec(),
        k,
    }])
}
