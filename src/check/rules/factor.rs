//! `rearrange` (and `complete the square`) across a common factor:
//! `2*x = 2*y` from `x = y`, `sigma*x < sigma*y` from `x < y` with `σ > 0`.
//!
//! When the step's normal form is not `±1` times the premise's, it may
//! still be `m` times it for a factor `m` that was cancelled or introduced:
//! the exact quotient `m = d_S / d_P`, with its denominator certified
//! nonzero. For an equation (or `≠`) `m` must be certified nonzero, and the
//! step is equivalent to the premise; for an inequality `m` must be
//! certified positive — a negative factor is a reversal, which the step
//! must write (then the normal forms differ by a positive factor again).

use super::{certificate, kind_follows, quotient, text};
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Normal, Setup};
use crate::check::step::Outcome;
use crate::syntax::ast::Step;

/// The certified outcome when the step is the premise times a certified
/// common factor; `None` when it is not (the caller keeps its own verdict).
pub fn cancel(
    setup: &mut Setup<'_>,
    step: &Step,
    premise_step: &Step,
    premise: &Normal,
    conclusion: &Normal,
) -> Option<Outcome> {
    let equation = matches!(premise.kind, Kind::Eq | Kind::Ne);
    if equation && premise.kind != conclusion.kind {
        return None;
    }
    if !equation && !kind_follows(premise.kind, conclusion.kind) {
        return None;
    }
    let (m, sign) = quotient(setup, &conclusion.d, &premise.d)?;
    let needed = if equation {
        SignSet::NONZERO
    } else {
        SignSet::POS
    };
    if !sign.within(needed) || sign == SignSet::EMPTY {
        return None;
    }
    let mut o = Outcome::new(Verdict::Certified);
    o.orientation = Some(1);
    o.implication = Some(if premise.kind == conclusion.kind {
        Implication::Equivalent
    } else {
        Implication::Implies
    });
    o.certificate = Some(certificate(
        setup,
        format!(
            "(step) = m · (premise), both as lhs − rhs, with m = {} {}: a common factor \
             cancelled or introduced",
            text(setup, &m),
            sign.relation()
        ),
        &m,
        sign,
    ));
    let facts = if matches!(sign, SignSet::POS | SignSet::NEG) {
        vec![Claim::RatioSign {
            num: claims::difference(&step.relation),
            den: claims::difference(&premise_step.relation),
            signs: sign,
        }]
    } else {
        Vec::new()
    };
    o.claims = Some(Claims::certified(facts));
    Some(o)
}
