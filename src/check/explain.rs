//! Explaining a step that is not certified, so that a reader can tell a
//! wrong step from a true one the rule does not prove.
//!
//! - **The residual.** Every rule reduces to `d_S = k·m·d_P` between normal
//!   forms (see [`super::step`]); when it fails, `d_S − k·m·d_P` (for the `k`
//!   that leaves less) is what the step gets wrong, typeset: "after the
//!   rule, (1.8.3) differs from the premise by 2·Δt·A·B·C·η·H". When both
//!   sides share a denominator and only a term or two differ, those terms
//!   are named: "(1.8.3) has +Δt·A·B·C·η·H where the premise gives
//!   −Δt·A·B·C·η·H".
//! - **A rule that would prove it.** Simple exact checks: the step holds
//!   on its own (`identity`), or it is the premise times a constant or a
//!   factor of certified sign (`rearrange`, `multiply by …`).
//! - **The evidence.** What the counterexample search found: a point that
//!   refutes the step, or the points where the premises hold and the step
//!   held too (evidence, not proof, that it is true), or that no point
//!   satisfied the premises.

use super::counterexample::Tried;
use super::setup::{Kind, Normal, Setup};
use crate::algebra::context::RatFun;
use crate::algebra::poly::{Monomial, Poly};
use crate::algebra::sign::SignSet;
use crate::algebra::text::{ratfun_text, ratfun_typeset};
use rug::Rational;

/// Longest residual printed in full; a longer one is described by its size.
const LONGEST: usize = 160;

/// `r` typeset with the symbols' display names.
pub(super) fn typeset(setup: &Setup<'_>, r: &RatFun) -> String {
    ratfun_typeset(&setup.cx, r, &|v| setup.display(v))
}

/// A typeset expression, or its size when it is too long to read.
fn readable(setup: &Setup<'_>, r: &RatFun) -> String {
    let text = typeset(setup, r);
    if text.chars().count() <= LONGEST {
        text
    } else {
        format!(
            "an expression of {} terms over {} terms",
            r.num.len(),
            r.den.len()
        )
    }
}

/// A term `c·m/den` with its sign always shown: `+Δt·H`, `−2·A/σ`.
fn signed_term(setup: &Setup<'_>, m: &Monomial, c: &Rational, den: &Poly) -> String {
    let term = RatFun {
        num: Poly::monomial(m.clone(), Rational::from(c.abs_ref())),
        den: den.clone(),
    };
    let term = setup.cx.normalize(term.clone()).unwrap_or(term);
    let sign = if c.cmp0() == std::cmp::Ordering::Less {
        "−"
    } else {
        "+"
    };
    format!("{sign}{}", typeset(setup, &term))
}

/// Bring `a` and `b` over one denominator, if one divides the other.
fn common_denominator(a: &RatFun, b: &RatFun) -> Option<(Poly, Poly, Poly)> {
    if a.den == b.den {
        return Some((a.num.clone(), b.num.clone(), a.den.clone()));
    }
    if let Some(q) = b.den.div_exact(&a.den) {
        return Some((a.num.mul(&q), b.num.clone(), b.den.clone()));
    }
    let q = a.den.div_exact(&b.den)?;
    Some((a.num.clone(), b.num.mul(&q), a.den.clone()))
}

/// The terms in which the step (`step`, as lhs − rhs) and what the rule
/// gives (`given`) differ, when they are few and the rest agree.
fn differing_terms(setup: &Setup<'_>, name: &str, step: &RatFun, given: &RatFun) -> Option<String> {
    let (s, g, den) = common_denominator(step, given)?;
    let coefficient = |p: &Poly, m: &Monomial| {
        p.terms()
            .find(|(n, _)| *n == m)
            .map_or_else(Rational::new, |(_, c)| c.to_rational())
    };
    let mut monomials: Vec<&Monomial> = s.terms().chain(g.terms()).map(|(m, _)| m).collect();
    monomials.sort();
    monomials.dedup();
    let differing: Vec<(&Monomial, Rational, Rational)> = monomials
        .iter()
        .map(|m| (*m, coefficient(&s, m), coefficient(&g, m)))
        .filter(|(_, a, b)| a != b)
        .collect();
    // Worth naming only when most of the terms agree.
    if differing.is_empty() || differing.len() > 2 || differing.len() * 2 > monomials.len() {
        return None;
    }
    let parts: Vec<String> = differing
        .iter()
        .map(|(m, a, b)| match (a.cmp0(), b.cmp0()) {
            (_, std::cmp::Ordering::Equal) => format!(
                "{name} has {}, which the premise does not give",
                signed_term(setup, m, a, &den)
            ),
            (std::cmp::Ordering::Equal, _) => format!(
                "{name} lacks the term {} that the premise gives",
                signed_term(setup, m, b, &den)
            ),
            _ => format!(
                "{name} has {} where the premise gives {}",
                signed_term(setup, m, a, &den),
                signed_term(setup, m, b, &den)
            ),
        })
        .collect();
    Some(parts.join("; "))
}

/// Terms of each side tried as the scale of an equation's residual.
const SCALE_TERMS: usize = 6;

/// The scales `λ` tried for `d_S − λ·g`: `±1` and, for an equation (which
/// any nonzero factor rewrites equivalently), ratios of a term of `d_S` to
/// a term of `g`, so that a step that is a multiple of the premise up to a
/// few wrong terms shows only those.
fn scales(setup: &Setup<'_>, equation: bool, step: &RatFun, given: &RatFun) -> Vec<RatFun> {
    let one = RatFun::constant(Rational::from(1));
    let mut out = vec![one.clone(), setup.cx.neg(&one)];
    if !equation {
        return out;
    }
    for (ms, cs) in step.num.terms().take(SCALE_TERMS) {
        for (mg, cg) in given.num.terms().take(SCALE_TERMS) {
            let ratio = RatFun {
                num: Poly::monomial(ms.clone(), cs.clone()).mul(&given.den),
                den: Poly::monomial(mg.clone(), cg.clone()).mul(&step.den),
            };
            if let Ok(r) = setup.cx.normalize(ratio) {
                if !out.contains(&r) {
                    out.push(r);
                }
            }
        }
    }
    out
}

/// Why `d_S = k·m·d_P` fails for both `k`, in words: the residual after
/// the rule and, when few, the terms that differ. `name` is how the step
/// is called, `(1.8.3)`.
pub(super) fn residual(
    setup: &Setup<'_>,
    name: &str,
    premise: &Normal,
    conclusion: &Normal,
    m: &RatFun,
) -> Option<String> {
    let given = setup.cx.mul(m, &premise.d).ok()?;
    let equation = premise.kind == Kind::Eq && conclusion.kind == Kind::Eq;
    // (residual, the premise's side scaled, the scale, the residual's
    // weighted size), smallest first.
    let mut best: Option<(RatFun, RatFun, RatFun, usize)> = None;
    for scale in scales(setup, equation, &conclusion.d, &given) {
        // An inequality keeps its direction only with k·m > 0: compare with
        // the orientation the relation allows when that is known.
        if !equation
            && scale.as_constant().is_some_and(|c| c < 0)
            && setup.cx.sign(m) == SignSet::POS
        {
            continue;
        }
        let Ok(scaled) = setup.cx.mul(&scale, &given) else {
            continue;
        };
        let Ok(r) = setup.cx.sub(&conclusion.d, &scaled) else {
            continue;
        };
        // Another scale than ±1 (the rule's own) must at least halve the
        // residual to be worth the reader's while.
        let rule_scale = scale.as_constant().is_some_and(|c| c == 1 || c == -1);
        let size = (r.num.len() + r.den.len()) * if rule_scale { 1 } else { 2 };
        if best.as_ref().is_none_or(|(_, _, _, b)| size < *b) {
            best = Some((r, scaled, scale, size));
        }
    }
    let (r, scaled, scale, _) = best?;
    let times = match scale.as_constant() {
        Some(c) if c == 1 || c == -1 => String::new(),
        _ => format!(", times {},", typeset(setup, &scale)),
    };
    let mut text = format!(
        "after the rule, {name} (as lhs − rhs) differs from what the premise gives{times} by {}",
        readable(setup, &r)
    );
    if let Some(terms) = differing_terms(setup, name, &conclusion.d, &scaled) {
        text.push_str("; ");
        text.push_str(&terms);
    }
    Some(text)
}

/// A rule that proves the step, found by simple exact checks: the step
/// holds on its own, or it is the premise (`premise`, after the
/// substitution when `substituted`) times a factor of suitable certified
/// sign.
pub(super) fn proving_rule(
    setup: &Setup<'_>,
    premise: Option<&Normal>,
    conclusion: &Normal,
    substituted: bool,
) -> Option<String> {
    let own = setup.cx.sign(&conclusion.d);
    if (conclusion.kind == Kind::Eq && conclusion.d.is_zero())
        || (conclusion.kind != Kind::Eq && own.within(conclusion.kind.true_signs()))
    {
        return Some("the step holds on its own, under the declared signs: use `identity`".into());
    }
    let premise = premise?;
    if premise.d.is_zero() || (premise.kind == Kind::Eq) != (conclusion.kind == Kind::Eq) {
        return None;
    }
    let q = setup.cx.div(&conclusion.d, &premise.d).ok()?;
    let back = setup.cx.mul(&q, &premise.d).ok()?;
    if !setup.cx.equal(&back, &conclusion.d).ok()? {
        return None;
    }
    let sign = setup.cx.sign(&q);
    let fits = match (premise.kind, conclusion.kind) {
        (Kind::Eq, Kind::Eq) => !sign.may_be_zero(),
        (p, c) => sign == SignSet::POS && (p == c || (p == Kind::Lt && c == Kind::Le)),
    };
    if !fits {
        return None;
    }
    let rearranged = q
        .as_constant()
        .is_some_and(|c| c == 1 || (c == -1 && conclusion.kind == Kind::Eq));
    Some(match (rearranged, substituted) {
        (true, false) => "the step is the premise rearranged: use `rearrange`".to_string(),
        (true, true) => "the step is the premise after the substitution, rearranged: \
                         substitute in one step and `rearrange` in the next"
            .to_string(),
        (false, false) => format!(
            "the step is the premise multiplied by {}: use `multiply by {}`",
            typeset(setup, &q),
            ratfun_text(&setup.cx, &q)
        ),
        (false, true) => format!(
            "the step is the premise after the substitution, multiplied by {}: substitute \
             in one step and `multiply by {}` in the next",
            typeset(setup, &q),
            ratfun_text(&setup.cx, &q)
        ),
    })
}

/// The evidence part of a reason: what the search tried, and whether it
/// suggests the step is true (then `rule`, if one was found).
///
/// `identity_holds` says whether the rule's identity `d_S = k·m·d_P` held
/// (the step failed on a sign): then no other rule is needed, only the
/// sign.
pub(super) fn evidence(tried: &Tried, rule: Option<&str>, identity_holds: bool) -> String {
    let mut text = tried.describe();
    if tried.suggests_true() {
        match rule {
            Some(r) => {
                text.push_str("; ");
                text.push_str(r);
            }
            None if identity_holds => text.push_str(
                "; the rule's identity holds, so only the sign condition above is missing \
                 (state it in the symbols' `sign` domains or with `assume`)",
            ),
            None => text.push_str(
                "; no simple rule was found that proves it (try smaller steps, or `identity` \
                 if it holds on its own)",
            ),
        }
    }
    text
}
