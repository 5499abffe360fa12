//! Judging one mutant: did the checker flag it, and if not, why not.
//!
//! A mutant is caught when a step the unmutated derivation certifies stops
//! being certified (refuted or unproved), or a step whose dimensions agreed
//! no longer does. A survivor is *equivalent* when its relation says exactly
//! what the original says — decided with the algebra engine, never guessed:
//! both relations go to normal form `d ⋈ 0` and the new `d` must be a
//! positive multiple of the old (any nonzero multiple for an equation), the
//! multiple certified by exact sign reasoning under the declared domains. A
//! survivor in a given step that no step uses as a premise is
//! *unconstrained*. A survivor is *implied* when it is no wrong step,
//! decided as `weaken` decides: a derived step made weaker (it still
//! follows), a given step made stronger (what follows from it still does).
//! Anything else is a miss.

use super::report::{Catch, SurvivorClass};
use crate::algebra::context::RatFun;
use crate::algebra::interval::{Interval, PointEvaluator};
use crate::algebra::sign::SignSet;
use crate::check::counterexample::rational_text;
use crate::check::setup::{Kind, Setup};
use crate::check::{implies, Report, Verdict};
use crate::syntax::ast::{Derivation, Justification, Relation, SignClass, Step};
use rug::Rational;
use std::collections::{HashMap, HashSet};

/// Every step where `mutated` flags something `baseline` did not.
pub fn catches(baseline: &Report, mutated: &Report) -> Vec<Catch> {
    let mut out = Vec::new();
    for (before, after) in baseline.steps.iter().zip(&mutated.steps) {
        let verdict_fell = before.verdict == Verdict::Certified
            && matches!(after.verdict, Verdict::Refuted | Verdict::Unproved);
        let dimension_broke = before.dimension.consistent && !after.dimension.consistent;
        if verdict_fell || dimension_broke {
            out.push(Catch {
                step: after.id.clone(),
                verdict: after.verdict,
                reason: verdict_fell.then(|| after.reason.clone()).flatten(),
                counterexample: after.counterexample.is_some(),
                dimension: after.dimension.mismatch.clone(),
            });
        }
    }
    out
}

/// Why `mutated` states the same as `original`, if it provably does.
///
/// `setup` must be built over a derivation declaring the same symbols.
pub fn equivalence(
    setup: &mut Setup<'_>,
    original: &Relation,
    mutated: &Relation,
) -> Option<String> {
    let old = setup.normal(original).ok()?;
    let new = setup.normal(mutated).ok()?;
    if old.kind != new.kind {
        return None;
    }
    let cx = &setup.cx;
    if old.d.is_zero() && new.d.is_zero() {
        // `0 = 0` and `0 <= 0` hold everywhere, `0 < 0` nowhere: the same
        // truth either way.
        let truth = if old.kind == Kind::Lt {
            "nowhere"
        } else {
            "everywhere"
        };
        return Some(format!(
            "lhs − rhs is identically 0 before and after: both hold {truth}"
        ));
    }
    if old.d.is_zero() || new.d.is_zero() {
        return None;
    }
    if cx.equal(&new.d, &old.d).ok()? {
        return Some("same normal form: lhs − rhs is unchanged as a rational function".into());
    }
    // The multiple new/old: a constant, or a function whose sign the
    // assumptions certify.
    let ratio = cx.normalize(cx.div_cancelling(&new.d, &old.d).ok()?).ok()?;
    let needed = if old.kind == Kind::Eq {
        SignSet::NONZERO
    } else {
        SignSet::POS
    };
    if let Some(c) = ratio.as_constant() {
        let ok = if old.kind == Kind::Eq { c != 0 } else { c > 0 };
        return ok.then(|| {
            format!(
                "lhs − rhs is {} times the original's{}",
                rational_text(&c),
                if old.kind == Kind::Eq {
                    " in an equation"
                } else {
                    ""
                }
            )
        });
    }
    if sign_varies(setup, &ratio) {
        return None;
    }
    let cx = &setup.cx;
    let sign = cx.sign(&ratio);
    if sign != SignSet::EMPTY && sign.within(needed) {
        let because = setup.because(&ratio);
        return Some(format!(
            "lhs − rhs is the original's times a factor {} under the assumptions ({})",
            sign.relation(),
            because.join(", ")
        ));
    }
    None
}

/// Why a surviving mutant is no wrong step, if that is certified: a derived
/// step's changed relation follows from the original (it says less, and
/// still follows from the premises), or a given step's changed relation
/// implies the original (a stronger input, from which every derived step
/// still follows). Decided as the `weaken` rule decides ([`implies`]).
pub fn implied(setup: &mut Setup<'_>, original: &Step, mutated: &Relation) -> Option<String> {
    match original.justification {
        Justification::Given { .. } => implies(setup, mutated, &original.relation).map(|why| {
            format!("a stronger given: {why}, so what is derived from it still follows")
        }),
        Justification::Derived { .. } => implies(setup, &original.relation, mutated)
            .map(|why| format!("a weaker consequence: {why}, a true step")),
    }
}

/// Whether `r` takes different signs (zero counting as one) at a few fixed
/// points of the declared domains that meet the `assume` facts: then no
/// sign certificate exists, and the structural search, which can be slow on
/// large quotients with roots, is skipped. Decided with exact intervals.
fn sign_varies(setup: &Setup<'_>, r: &RatFun) -> bool {
    const MAGNITUDES: [(i64, i64); 4] = [(1, 3), (2, 1), (7, 5), (5, 1)];
    let mut symbols: Vec<_> = setup.decls.iter().collect();
    symbols.sort_by_key(|(v, _)| **v);
    let mut seen: Option<i8> = None;
    for k in 0..MAGNITUDES.len() {
        let mut point = HashMap::new();
        for (i, (&v, decl)) in symbols.iter().enumerate() {
            let value = if decl.constant.is_some() {
                Interval::pi()
            } else {
                let (p, q) = MAGNITUDES[(k + i) % MAGNITUDES.len()];
                let magnitude = Rational::from((p, q));
                let negative = match decl.domain.value.sign {
                    SignClass::Negative | SignClass::Nonpositive => true,
                    SignClass::Nonzero | SignClass::Real => (k + i) % 2 == 1,
                    _ => false,
                };
                Interval::point(if negative { -magnitude } else { magnitude })
            };
            point.insert(v, value);
        }
        let mut ev = PointEvaluator::new(&setup.cx, &point);
        let admissible = setup.assumed.iter().all(|(_, n)| {
            ev.ratfun(&n.d)
                .and_then(|x| x.sign())
                .is_some_and(|s| SignSet::of_ordering(s.cmp(&0)).within(n.kind.true_signs()))
        });
        if !admissible {
            continue;
        }
        let Some(sign) = ev.ratfun(r).and_then(|x| x.sign()) else {
            continue;
        };
        if seen.is_some_and(|s| s != sign) {
            return true;
        }
        seen = Some(sign);
    }
    false
}

/// The ids of the steps some step names as a premise.
pub fn used_steps(derivation: &Derivation) -> HashSet<String> {
    derivation
        .premise_ids()
        .into_iter()
        .map(str::to_string)
        .collect()
}

/// What a survivor's class and reason need from the check of its mutant,
/// so the full report can be dropped as soon as the mutant is judged.
#[derive(Clone, Debug)]
pub struct Aftermath {
    /// The mutated step's own verdict on the mutant.
    pub own: Option<Verdict>,
    /// The steps that use the mutated one as a premise, each as
    /// `id (rule, verdict)`.
    pub users: Vec<String>,
}

impl Aftermath {
    /// Read from the check of the derivation with step `step` mutated.
    pub fn of(derivation: &Derivation, step: usize, mutated: &Report) -> Aftermath {
        let id = &derivation.steps[step].id.value;
        Aftermath {
            own: mutated.steps.get(step).map(|r| r.verdict),
            users: mutated
                .steps
                .iter()
                .filter(|r| r.premises.iter().any(|p| p == id))
                .map(|r| format!("{} ({}, {})", r.id, r.rule, verdict_word(r.verdict)))
                .collect(),
        }
    }
}

/// The class of a survivor and the one-line reason.
pub fn survivor_class(
    derivation: &Derivation,
    used: &HashSet<String>,
    step: usize,
    equivalent: Option<String>,
    implied: Option<String>,
    aftermath: &Aftermath,
) -> (SurvivorClass, String) {
    if let Some(why) = equivalent {
        return (SurvivorClass::Equivalent, why);
    }
    if let Some(why) = implied {
        return (SurvivorClass::Implied, why);
    }
    let s = &derivation.steps[step];
    let id = &s.id.value;
    let given = matches!(s.justification, Justification::Given { .. });
    if given && !used.contains(id) {
        return (
            SurvivorClass::Unconstrained,
            format!(
                "step {id} is given and no step uses it as a premise: only its dimensions could \
                 contradict it, and they still agree"
            ),
        );
    }
    // Say what accepted the change, so a reader can see which check is weak.
    let own = match aftermath.own {
        Some(Verdict::Given) | None => format!("step {id} is given and"),
        Some(Verdict::Certified) => format!("step {id} is still certified from its premises, and"),
        Some(v) => format!(
            "step {id} was not certified even before the change ({} now), so no verdict of \
             it can fall; and",
            verdict_word(v)
        ),
    };
    let why = if aftermath.users.is_empty() {
        format!("{own} no step uses it; the relation is not equivalent to the original")
    } else {
        format!(
            "{own} the steps using it flag nothing new: {}; the relation is not equivalent to the \
             original",
            aftermath.users.join("; ")
        )
    };
    (SurvivorClass::Missed, why)
}

fn verdict_word(v: Verdict) -> &'static str {
    match v {
        Verdict::Certified => "certified",
        Verdict::Refuted => "refuted",
        Verdict::Unproved => "unproved",
        Verdict::Given => "given",
    }
}
