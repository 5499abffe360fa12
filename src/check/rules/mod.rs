//! The rules beyond `multiply`, `add`, `rearrange` and their kin: the moves
//! real derivations make (`split abs`, `square both sides`, `raise to power
//! N`, `take square roots` against any nonnegative bound, `transitivity`,
//! `weaken`, a rearrangement that cancels a common factor, `substitute X`
//! from `X^2 = …`, and relations written with `≠`).
//!
//! Each keeps the frame of [`super::step`]: the step's normal form `d_S` is
//! compared with an expression the rule builds from the premises, `d_S =
//! m·B`, and what remains is a certified sign — of the multiplier `m`
//! (found as the exact quotient `d_S / B`, its denominator certified
//! nonzero), and of whatever the rule adds (the slack `F − E` of `weaken`,
//! the sum `a + b` of `square both sides`). A rule that drops information
//! says so with ⇒; each records its side conditions, and the facts the
//! numeric cross-check re-tests ([`super::claims`]).

pub mod abs;
pub mod cases;
pub mod chain;
pub mod coefficients;
pub mod combine_roots;
pub mod evaluate;
pub mod factor;
pub mod fractional_power;
pub mod identity;
pub mod instance;
pub mod power;
pub mod roots;
pub mod square_substitute;
pub mod substitute_expr;
pub mod unequal;
pub mod weaken;
pub mod worst_case;

use super::counterexample;
use super::report::{Certificate, SignFact, Verdict};
use super::setup::{Kind, Normal, Setup};
use super::step::{condition_reports, lower_failed, Outcome};
use crate::algebra::context::RatFun;
use crate::algebra::lower::{Condition, LowerError};
use crate::algebra::sign::SignSet;
use crate::algebra::text::ratfun_text;
use crate::syntax::ast::{Expr, RelOp, Relation, Step};

/// A relation read as `lo ⋈ hi` with `⋈` one of `=`, `<`, `≤`, `≠`: the
/// sides of `>` and `≥` are swapped.
#[derive(Clone, Copy)]
pub struct Sides<'a> {
    /// The smaller side (either side of `=` and `≠`).
    pub lo: &'a Expr,
    /// The larger side.
    pub hi: &'a Expr,
    /// The relation of `lo − hi` to 0.
    pub kind: Kind,
}

/// The sides of `r` in the order of its normal form.
pub fn sides(r: &Relation) -> Sides<'_> {
    let kind = match r.op.value {
        RelOp::Eq | RelOp::Approx => Kind::Eq,
        RelOp::Lt | RelOp::Gt => Kind::Lt,
        RelOp::Le | RelOp::Ge => Kind::Le,
        RelOp::Ne => Kind::Ne,
    };
    match r.op.value {
        RelOp::Gt | RelOp::Ge => Sides {
            lo: &r.rhs,
            hi: &r.lhs,
            kind,
        },
        _ => Sides {
            lo: &r.lhs,
            hi: &r.rhs,
            kind,
        },
    }
}

/// The relation symbol of a kind, as the reports print it.
pub fn kind_symbol(kind: Kind) -> &'static str {
    match kind {
        Kind::Eq => "=",
        Kind::Lt => "<",
        Kind::Le => "≤",
        Kind::Ne => "≠",
    }
}

/// `e` lowered, its side conditions added to `conditions`.
pub fn lower(
    setup: &mut Setup<'_>,
    e: &Expr,
    conditions: &mut Vec<Condition>,
) -> Result<RatFun, LowerError> {
    let mut l = setup.lowerer();
    let v = l.lower(e)?;
    conditions.extend(l.take_conditions());
    Ok(v)
}

/// A relation's normal form, its side conditions added to `conditions`.
pub fn normal(
    setup: &mut Setup<'_>,
    r: &Relation,
    conditions: &mut Vec<Condition>,
) -> Result<Normal, LowerError> {
    let (n, cs) = setup.normal_cached(r)?;
    conditions.extend(cs);
    Ok(n)
}

/// The premise's and the step's normal forms, their side conditions added
/// to `conditions`.
pub fn premise_and_conclusion(
    setup: &mut Setup<'_>,
    premise_step: &Step,
    step: &Step,
    conditions: &mut Vec<Condition>,
) -> Result<(Normal, Normal), LowerError> {
    let premise = normal(setup, &premise_step.relation, conditions)?;
    let conclusion = normal(setup, &step.relation, conditions)?;
    Ok((premise, conclusion))
}

/// The exact quotient `d / base` and the signs it may take, when it is a
/// certified multiple: `base` is not zero, the quotient multiplies back to
/// `d` exactly, and its denominator is certified nonzero (the structural
/// sign of a fraction assumes its denominator is not 0, which a step must
/// not).
pub fn quotient(setup: &Setup<'_>, d: &RatFun, base: &RatFun) -> Option<(RatFun, SignSet)> {
    if base.is_zero() || vanishes_rationalised(setup, &base.num) {
        return None;
    }
    let cx = &setup.cx;
    let q = cx.div_cancelling(d, base).ok()?;
    let back = cx.mul(&q, base).ok()?;
    if !cx.equal(&back, d).ok()? {
        return None;
    }
    let den = cx.sign_poly(&q.den);
    if !den.within(SignSet::NONZERO) {
        return None;
    }
    let sign = cx.sign_poly(&q.num).mul(den);
    Some((q, sign))
}

/// Whether `p` is 0 in disguise: multiplied by the conjugates that
/// [`crate::algebra::context::Context::normalize`] uses to rationalise a
/// denominator, it vanishes (`u − |u|` times `u + |u|` is `u² − u² = 0`).
/// Dividing by such a `p` would make that rationalisation divide by zero.
fn vanishes_rationalised(setup: &Setup<'_>, p: &crate::algebra::poly::Poly) -> bool {
    use crate::algebra::context::VarKind;
    let cx = &setup.cx;
    let mut p = p.clone();
    for _ in 0..8 {
        let Some(atom) = p
            .vars()
            .into_iter()
            .rev()
            .find(|v| !matches!(cx.kind(*v), VarKind::Symbol { .. }))
        else {
            return false;
        };
        let cs = p.coefficients_in(atom);
        if cs.len() != 2 {
            return false;
        }
        let t = crate::algebra::poly::Poly::var(atom);
        let conjugate = cs[0].sub(&cs[1].mul(&t));
        p = match cx.mul_reduced(&p, &conjugate) {
            Ok(q) => q,
            Err(_) => return false,
        };
        if p.is_zero() {
            return true;
        }
    }
    false
}

/// A certificate: the identity in words and the multiplier with its sign.
pub fn certificate(
    setup: &Setup<'_>,
    identity: String,
    multiplier: &RatFun,
    sign: SignSet,
) -> Certificate {
    Certificate {
        identity,
        multiplier: SignFact {
            expression: ratfun_text(&setup.cx, multiplier),
            sign: sign.relation().into(),
            because: setup.because(multiplier),
        },
    }
}

/// `r` as text.
pub fn text(setup: &Setup<'_>, r: &RatFun) -> String {
    ratfun_text(&setup.cx, r)
}

/// An outcome that is not certified: unproved with `reason`, refuted when
/// a point is found where every premise holds and the step fails.
pub fn not_certified(
    setup: &mut Setup<'_>,
    step: &Step,
    premises: &[Normal],
    conclusion: Option<&Normal>,
    conditions: &[Condition],
    reason: impl Into<String>,
) -> Outcome {
    let mut o = Outcome::unproved(reason);
    o.conditions = condition_reports(setup, conditions);
    o.claims = Some(Default::default());
    if let Some(conclusion) = conclusion {
        o.counterexample = counterexample::search(setup, premises, conclusion, step);
        if o.counterexample.is_some() {
            o.verdict = Verdict::Refuted;
        }
    }
    o
}

/// The outcome of a step that could not be lowered.
pub fn failed_to_lower(e: LowerError) -> Outcome {
    let mut o = lower_failed(e);
    o.claims = Some(Default::default());
    o
}

/// Whether a premise of kind `premise` can give a step of kind `step` with
/// a positive multiplier: the same relation, or `<` weakened to `≤`.
pub fn kind_follows(premise: Kind, step: Kind) -> bool {
    premise == step || (premise == Kind::Lt && step == Kind::Le)
}
