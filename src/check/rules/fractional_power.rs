//! `raise to power p/q`: from `a ⋈ b` to `a^(p/q) ⋈' b^(p/q)` for sides
//! certified nonnegative (positive for `p < 0`).
//!
//! On `[0, ∞)` the map `x ↦ x^(p/q)` (`q ≥ 2`, in lowest terms) is a
//! bijection, increasing for `p > 0` and decreasing on `(0, ∞)` for
//! `p < 0`; so the relation is kept (reversed for `p < 0`) and the step is
//! an equivalence (⇔) for `=`, `<`, `≤` and `≠` alike. What is certified:
//! both sides of the premise have the sign the map needs, and the step's
//! sides are, exactly, the premise's sides raised to `p/q` (in either
//! order, the relation turned accordingly). Exact equality goes through
//! the algebra's canonical roots (`(x·√x)^(2/3) = x` for `x ≥ 0`), so a
//! true step the canonical forms do not see is unproved, never certified
//! wrongly.

use super::{failed_to_lower, kind_symbol, lower, normal, not_certified, sides};
use crate::algebra::context::RatFun;
use crate::algebra::lower::Condition;
use crate::algebra::sign::SignSet;
use crate::check::claims::{Claim, Claims};
use crate::check::report::{Certificate, Implication, SignFact, Verdict};
use crate::check::setup::{Kind, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Func, Step};
use crate::syntax::span::Spanned;

/// `e^(p/q)` as a syntax tree (the form the parser gives `e^(p/q)`).
fn raised(e: &Expr, p: i64, q: u32) -> Expr {
    let root = Expr {
        kind: ExprKind::Call(Spanned::new(Func::Root(q), e.span), Box::new(e.clone())),
        span: e.span,
    };
    if p == 1 {
        root
    } else {
        Expr {
            kind: ExprKind::Pow(Box::new(root), Spanned::new(p, e.span)),
            span: e.span,
        }
    }
}

/// Check a `raise to power p/q` step (`q ≥ 2`, the fraction in lowest
/// terms).
pub fn check(setup: &mut Setup<'_>, step: &Step, premise_step: &Step, p: i64, q: u32) -> Outcome {
    let mut conditions: Vec<Condition> = Vec::new();
    let (premise, conclusion) = match (
        normal(setup, &premise_step.relation, &mut conditions),
        normal(setup, &step.relation, &mut conditions),
    ) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return failed_to_lower(e),
    };
    let premises = [premise.clone()];
    let refuse = |setup: &mut Setup<'_>, conditions: &[Condition], reason: String| {
        not_certified(
            setup,
            step,
            &premises,
            Some(&conclusion),
            conditions,
            reason,
        )
    };
    let ps = sides(&premise_step.relation);
    let ss = sides(&step.relation);
    let mut side_values = Vec::new();
    for side in [ps.lo, ps.hi] {
        match lower(setup, side, &mut conditions) {
            Ok(v) => side_values.push(v),
            Err(e) => return failed_to_lower(e),
        }
    }
    if let Some(reason) = outside_domain(setup, premise_step, &side_values, (p, q)) {
        return refuse(setup, &conditions, reason);
    }
    // The step's sides must be the premise's raised, in one of two orders;
    // a decreasing map swaps them.
    let (lo_raised, hi_raised) = (raised(ps.lo, p, q), raised(ps.hi, p, q));
    let (want_lo, want_hi) = if p < 0 {
        (&hi_raised, &lo_raised)
    } else {
        (&lo_raised, &hi_raised)
    };
    let mut values = Vec::new();
    for e in [want_lo, want_hi, ss.lo, ss.hi] {
        match lower(setup, e, &mut conditions) {
            Ok(v) => values.push(v),
            Err(e) => return failed_to_lower(e),
        }
    }
    let same = |a: usize, b: usize| same_value(setup, &values[a], &values[b], q);
    let symmetric = matches!(ps.kind, Kind::Eq | Kind::Ne);
    let in_order = same(0, 2) && same(1, 3);
    let reversed = same(0, 3) && same(1, 2);
    let swapped = symmetric && reversed;
    if reversed && !symmetric && !in_order {
        let reason = format!(
            "x^({p}/{q}) is {} on the sides' domain, so the relation must be {}: expected \
             `{want_lo} {} {want_hi}`",
            if p < 0 { "decreasing" } else { "increasing" },
            if p < 0 { "reversed" } else { "kept" },
            kind_symbol(ps.kind),
        );
        return refuse(setup, &conditions, reason);
    }
    if !(in_order || swapped) {
        let reason = format!(
            "the step's sides are not those of ({}) raised to the power {p}/{q}: expected \
             `{want_lo} {} {want_hi}` (exactly, after simplification)",
            premise_step.id.value,
            kind_symbol(ps.kind),
        );
        return refuse(setup, &conditions, reason);
    }
    if ss.kind != ps.kind {
        let reason = format!(
            "x^({p}/{q}) is {} on the sides' domain, so ({}) `{}` gives a `{}` relation; the \
             step has `{}`",
            if p < 0 { "decreasing" } else { "increasing" },
            premise_step.id.value,
            premise_step.relation,
            kind_symbol(ps.kind),
            kind_symbol(ss.kind),
        );
        return refuse(setup, &conditions, reason);
    }
    let mut o = certified(setup, premise_step, &side_values, (p, q));
    o.conditions = condition_reports(setup, &conditions);
    let (lo, hi) = if in_order {
        (ss.lo, ss.hi)
    } else {
        (ss.hi, ss.lo)
    };
    o.claims = Some(Claims::certified(vec![
        Claim::Equal {
            a: want_lo.clone(),
            b: lo.clone(),
        },
        Claim::Equal {
            a: want_hi.clone(),
            b: hi.clone(),
        },
    ]));
    o
}

/// Why the premise's sides are outside the map's domain (both `≥ 0`, or
/// `> 0` for a negative exponent), if one is not certified in it.
fn outside_domain(
    setup: &Setup<'_>,
    premise_step: &Step,
    side_values: &[RatFun],
    (p, q): (i64, u32),
) -> Option<String> {
    let ps = sides(&premise_step.relation);
    let needed = if p < 0 { SignSet::POS } else { SignSet::NONNEG };
    let (side, _) = [ps.lo, ps.hi]
        .into_iter()
        .zip(side_values)
        .find(|(_, value)| !setup.cx.sign(value).within(needed))?;
    Some(format!(
        "raising to the power {p}/{q} needs both sides of ({}) {}: `{side}` is not \
         certified {}",
        premise_step.id.value,
        if p < 0 { "positive" } else { "nonnegative" },
        if p < 0 { "> 0" } else { "≥ 0" },
    ))
}

/// Whether `a` and `b` are equal as written or, both being `≥ 0`, have
/// equal `q`-th powers: √(H³/k) and H^(3/2)/√k have different canonical
/// forms, one square.
fn same_value(setup: &Setup<'_>, a: &RatFun, b: &RatFun, q: u32) -> bool {
    let cx = &setup.cx;
    if cx.equal(a, b).unwrap_or(false) {
        return true;
    }
    let nonneg = |v: &RatFun| cx.sign(v).within(SignSet::NONNEG);
    nonneg(a)
        && nonneg(b)
        && matches!(
            (cx.pow(a, i64::from(q)), cx.pow(b, i64::from(q))),
            (Ok(x), Ok(y)) if cx.equal(&x, &y).unwrap_or(false)
        )
}

/// The certified outcome: the map's monotony on its domain, the premise's
/// sides certified in it (`side_values`), and a note.
fn certified(
    setup: &Setup<'_>,
    premise_step: &Step,
    side_values: &[RatFun],
    (p, q): (i64, u32),
) -> Outcome {
    let ps = sides(&premise_step.relation);
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Equivalent);
    o.orientation = Some(1);
    let mut because_all = setup.because(&side_values[0]);
    for b in setup.because(&side_values[1]) {
        if !because_all.contains(&b) {
            because_all.push(b);
        }
    }
    o.certificate = Some(Certificate {
        identity: format!(
            "x ↦ x^({p}/{q}) is a strictly {} bijection of {}; (step) is ({}) with both sides \
             raised to {p}/{q}",
            if p < 0 { "decreasing" } else { "increasing" },
            if p < 0 { "(0, ∞)" } else { "[0, ∞)" },
            premise_step.id.value,
        ),
        multiplier: SignFact {
            expression: format!("{} and {}", ps.lo, ps.hi),
            sign: if p < 0 { "> 0" } else { "≥ 0" }.into(),
            because: because_all,
        },
    });
    o.notes.push(format!(
        "both sides of ({}) raised to the power {p}/{q}{}",
        premise_step.id.value,
        if p < 0 {
            ", which reverses the relation"
        } else {
            ""
        }
    ));
    o
}
