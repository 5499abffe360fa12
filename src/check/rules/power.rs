//! `square both sides` and `raise to power N`: from `a ⋈ b` to
//! `a^N ⋈' b^N`, the relation kept or reversed as the signs decide.
//!
//! The frame: with `q = (a^N − b^N)/(a − b)` (a polynomial for `N > 0`,
//! `−Σ aⁱb^(n−1−i) / (aⁿbⁿ)` for `N = −n`), the step's normal form must be
//! `d_S = r · (a^N − b^N) = r·q · d_P`, `r` the exact quotient with a
//! certified sign. What is left is the sign of `q` wherever the premise
//! holds. It is certified on abstract sides `A`, `B` carrying the certified
//! signs of `a` and `b`, three ways whose results are intersected: as is;
//! with `B = A + T` (the premise's slack `T = b − a`, positive for a strict
//! premise); and with `A = B − T`. So `0 ≤ a < b` gives `q = 2A + T > 0` for
//! squaring, and `a < b < 0` gives `q = −1/(AB) < 0` for the reciprocal,
//! which reverses the relation.
//!
//! An inequality step is an equivalence (⇔) when `x^N` is strictly
//! monotone on a set the domains certify holds both sides: any odd `N > 0`;
//! an even `N > 0` with both sides `≥ 0` (or both `≤ 0`); a negative `N`
//! with both sides of one strict sign. Otherwise it is one-way (⇒): `1 < b`
//! gives `1 < b²`, but `1 < b²` does not give `1 < b`. An equation gives
//! `a^N = b^N` (⇒), reversibly under the same conditions. For `N < 0` both
//! sides must be certified nonzero.

use super::{
    certificate, failed_to_lower, kind_symbol, lower, normal, not_certified, quotient, sides, Sides,
};
use crate::algebra::context::{Context, RatFun};
use crate::algebra::lower::{Condition, LowerError, Requirement};
use crate::algebra::poly::Poly;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::Step;
use rug::Rational;

/// `q(x, y) = (x^N − y^N)/(x − y)` over `x`, `y` in `cx`.
fn difference_quotient(cx: &Context, x: &RatFun, y: &RatFun, n: i64) -> Option<RatFun> {
    let k = n.unsigned_abs();
    let mut sum = RatFun::constant(Rational::new());
    for i in 0..k {
        let term = cx
            .mul(
                &cx.pow(x, i as i64).ok()?,
                &cx.pow(y, (k - 1 - i) as i64).ok()?,
            )
            .ok()?;
        sum = cx.add(&sum, &term).ok()?;
    }
    if n > 0 {
        return Some(sum);
    }
    // x^−k − y^−k = (y^k − x^k)/(x^k y^k) = −(x − y)·Σ / (x^k y^k)
    let den = cx
        .mul(&cx.pow(x, k as i64).ok()?, &cx.pow(y, k as i64).ok()?)
        .ok()?;
    cx.div(&cx.neg(&sum), &den).ok()
}

/// The signs `q(a, b)` may take wherever `a − b ⋈ 0` (`strict`: `<`) holds,
/// with `a`, `b` of the signs given; and whether `q` has one strict sign
/// whatever the premise.
fn quotient_sign(a: SignSet, b: SignSet, strict: bool, n: i64) -> (SignSet, bool) {
    // x^n for odd n > 0 is increasing on all reals: (a^n − b^n)/(a − b) is
    // > 0 for a ≠ b and n·a^(n−1) ≥ 0 at a = b. (The sign rules alone see
    // a² + ab + b² only as of unknown sign.)
    if n > 0 && n % 2 == 1 {
        let sign = if n == 1 || strict {
            SignSet::POS
        } else {
            SignSet::NONNEG
        };
        return (sign, n == 1);
    }
    let mut cx = Context::new();
    let av = RatFun::poly(Poly::var(cx.add_symbol("a", a)));
    let bv = RatFun::poly(Poly::var(cx.add_symbol("b", b)));
    let slack_sign = if strict {
        SignSet::POS
    } else {
        SignSet::NONNEG
    };
    let t = RatFun::poly(Poly::var(cx.add_symbol("t", slack_sign)));
    let direct = difference_quotient(&cx, &av, &bv, n).map_or(SignSet::ALL, |q| cx.sign(&q));
    let mut sign = direct;
    // b = a + t and a = b − t: the premise says how the sides compare.
    let above = cx.add(&av, &t).ok();
    let below = cx.sub(&bv, &t).ok();
    for (x, y) in [(Some(av.clone()), above), (below, Some(bv.clone()))] {
        if let (Some(x), Some(y)) = (x, y) {
            if let Some(q) = difference_quotient(&cx, &x, &y, n) {
                sign = sign.intersect(cx.sign(&q));
            }
        }
    }
    (sign, matches!(direct, SignSet::POS | SignSet::NEG))
}

/// Whether `x ↦ x^n` is injective (strictly monotone) on a set holding
/// values of signs `a` and `b`.
fn injective(a: SignSet, b: SignSet, n: i64) -> bool {
    let both = |s: SignSet| a.within(s) && b.within(s);
    if n > 0 && n % 2 != 0 {
        return true;
    }
    if n > 0 {
        both(SignSet::NONNEG) || both(SignSet::NONPOS)
    } else {
        both(SignSet::POS) || both(SignSet::NEG)
    }
}

/// Check a `square both sides` (`n = 2`) or `raise to power n` step.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise_step: &Step, n: i64) -> Outcome {
    let p = sides(&premise_step.relation);
    let mut conditions = Vec::new();
    let lowered = (|| {
        let premise = normal(setup, &premise_step.relation, &mut conditions)?;
        let conclusion = normal(setup, &step.relation, &mut conditions)?;
        let a = lower(setup, p.lo, &mut conditions)?;
        let b = lower(setup, p.hi, &mut conditions)?;
        Ok::<_, LowerError>((premise, conclusion, a, b))
    })();
    let (premise, conclusion, a, b) = match lowered {
        Ok(v) => v,
        Err(e) => return failed_to_lower(e),
    };
    let (sa, sb) = (setup.cx.sign(&a), setup.cx.sign(&b));
    if n < 0 {
        for (e, v, s) in [(p.lo, &a, sa), (p.hi, &b, sb)] {
            conditions.push(Condition {
                requirement: Requirement::Nonzero,
                text: e.to_string(),
                span: e.span,
                certified: s,
                value: v.clone(),
            });
        }
    }
    let premises = [premise.clone()];
    let base = setup
        .cx
        .pow(&a, n)
        .and_then(|an| setup.cx.pow(&b, n).and_then(|bn| setup.cx.sub(&an, &bn)));
    let Ok(base) = base else {
        return failed_to_lower(LowerError::TooLarge(step.span));
    };
    let shape = format!(
        "({lo})^{n} {op} ({hi})^{n}",
        lo = p.lo,
        hi = p.hi,
        op = kind_symbol(p.kind)
    );
    let Some((r, sign_r)) = quotient(setup, &conclusion.d, &base) else {
        let reason = format!(
            "the step is not the premise with both sides raised to the power {n}: expected \
             `{shape}` (or the relation reversed, up to a certified factor)"
        );
        return not_certified(
            setup,
            step,
            &premises,
            Some(&conclusion),
            &conditions,
            reason,
        );
    };
    let (sign_q, strictly_signed) = quotient_sign(sa, sb, p.kind == Kind::Lt, n);
    let mu = sign_r.mul(sign_q);
    let reversible = strictly_signed || injective(sa, sb, n);
    let failure = order_failure(&p, (sa, sb), conclusion.kind, (mu, sign_q), n);
    if let Some(reason) = failure {
        return not_certified(
            setup,
            step,
            &premises,
            Some(&conclusion),
            &conditions,
            reason,
        );
    }
    // The way back needs the same relation (`a < b` gives `a² ≤ b²`, which
    // does not give `a < b` back) and a multiplier that cannot vanish.
    let same_kind = p.kind == conclusion.kind;
    let implication = if reversible && same_kind && sign_r.within(SignSet::NONZERO) {
        Implication::Equivalent
    } else {
        Implication::Implies
    };
    let reversed = p.kind != Kind::Eq && sign_r == SignSet::NEG;
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(implication);
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, &conditions);
    // The whole multiplier r·q of d_S = r·q·d_P, with the sign found on
    // the premise's values.
    let q = difference_quotient(&setup.cx, &a, &b, n);
    let whole = q
        .and_then(|q| setup.cx.mul(&r, &q).ok())
        .unwrap_or(r.clone());
    o.certificate = Some(certificate(
        setup,
        format!(
            "(step) = r · ({shape} as lhs − rhs), and a^{n} − b^{n} = q · (a − b) with q {} \
             where the premise holds (a = {lo} is {sa}, b = {hi} is {sb}); the multiplier of \
             the premise is r·q{}",
            sign_q.relation(),
            if reversed {
                "; the relation is reversed"
            } else {
                ""
            },
            lo = p.lo,
            hi = p.hi,
        ),
        &whole,
        if p.kind == Kind::Eq {
            sign_r.mul(sign_q)
        } else {
            mu
        },
    ));
    if implication == Implication::Implies {
        o.notes
            .push(one_way_note(premise_step, &p, (sa, sb), conclusion.kind, n));
    }
    o.claims = Some(Claims::certified(vec![Claim::RatioSign {
        num: claims::difference(&step.relation),
        den: claims::sub(&claims::pow(p.lo, n), &claims::pow(p.hi, n)),
        signs: sign_r,
    }]));
    o
}

/// Why the powers do not compare as the step says (`None`: they do): the
/// kinds of relation do not match, or the sign `mu` of the multiplier
/// `r·q` is not the one the step's relation needs.
fn order_failure(
    p: &Sides<'_>,
    (sa, sb): (SignSet, SignSet),
    step_kind: Kind,
    (mu, sign_q): (SignSet, SignSet),
    n: i64,
) -> Option<String> {
    match (p.kind, step_kind) {
        (Kind::Eq, Kind::Eq) => None,
        (Kind::Eq, _) | (_, Kind::Eq) => Some(
            "raising to a power keeps an equation an equation and an inequality an inequality"
                .to_string(),
        ),
        (pk, ck) => {
            let needed = if ck == Kind::Lt {
                SignSet::POS
            } else {
                SignSet::NONNEG
            };
            if ck == Kind::Lt && pk != Kind::Lt {
                Some("a non-strict premise cannot give a strict power".into())
            } else if mu.within(needed) && mu != SignSet::EMPTY {
                None
            } else if mu.within(needed.neg()) && mu != SignSet::EMPTY {
                Some(format!(
                    "on the premise's values (with {} {}, {} {}), x^{n} reverses the relation: \
                     the step must compare the powers the other way",
                    p.lo, sa, p.hi, sb
                ))
            } else {
                Some(format!(
                    "cannot certify how x^{n} orders the sides: ({}) is {} and ({}) is {} under \
                     the assumptions, and (a^{n} − b^{n})/(a − b) is {} where the premise holds \
                     (squaring needs the smaller side ≥ 0, or the larger ≤ 0; a negative power \
                     needs both sides of one sign)",
                    p.lo, sa, p.hi, sb, sign_q
                ))
            }
        }
    }
}

/// Why a certified power step is one-way: `x^n` is not one-to-one on the
/// sides' values, or the step states a weaker relation than the premise.
fn one_way_note(
    premise_step: &Step,
    p: &Sides<'_>,
    (sa, sb): (SignSet, SignSet),
    step_kind: Kind,
    n: i64,
) -> String {
    if p.kind == step_kind {
        format!(
            "raises both sides of ({}) to the power {n}, which cannot be undone here: \
             x^{n} is not one-to-one on the values the sides may take ({} {sa}, {} {sb})",
            premise_step.id.value, p.lo, p.hi
        )
    } else {
        format!(
            "raises both sides of ({}) to the power {n} and states the result with {} \
             where {} holds: it says less than the premise",
            premise_step.id.value,
            kind_symbol(step_kind),
            kind_symbol(p.kind)
        )
    }
}
