//! `combine roots`: `√a·√b = √(ab)` and `√a/√b = √(a/b)` for certified
//! signs.
//!
//! The algebra keeps each square root as an atom of its own, so `√a·√b`
//! and `√(ab)` are different atoms and no rearrangement relates them. This
//! rule rewrites, in the step and in its premise (if any), every product of
//! square roots within one product into the root of the product, `√u·√v →
//! √(u·v)`, each `u`, `v` certified `≥ 0` (else `√u·√v` is not `√(uv)`:
//! `√(−1)·√(−1) = −1`), and every quotient `√u/√v → √(u/v)` with `u ≥ 0`
//! and `v > 0` certified. The rewritten relations have the values of the
//! written ones wherever the conditions hold. Then, in the frame of
//! [`super::super::step`]:
//!
//! - without a premise (`by combine roots`), the rewritten step must hold
//!   identically: `d_S' = 0` for an equation, a certified sign of `d_S'`
//!   for an inequality (⇔);
//! - with one, `d_S' = q · d_P'` with `q` certified positive for an
//!   inequality (⇔, or ⇒ when `<` becomes `≤`) and any certified multiple
//!   for an equation (⇔ when `q ≠ 0`).
//!
//! The numeric cross-check re-tests each rewrite, `√u·√v = √(uv)`, at its
//! own points, and the signs of the radicands.

use super::{certificate, failed_to_lower, kind_follows, lower, not_certified, quotient};
use crate::algebra::context::RatFun;
use crate::algebra::lower::LowerError;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{normal_with, Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Func, Relation, Step};
use crate::syntax::span::Spanned;

/// What a rewrite needs and did.
#[derive(Default)]
struct Rewrites {
    /// Radicands that must be `≥ 0` (with `true`: `> 0`).
    radicands: Vec<(Expr, bool)>,
    /// Each rewrite, the written product and its combined root.
    pairs: Vec<(Expr, Expr)>,
}

fn sqrt_arg(e: &Expr) -> Option<&Expr> {
    match &e.kind {
        ExprKind::Call(f, a) if f.value == Func::Sqrt => Some(a),
        _ => None,
    }
}

fn node(kind: ExprKind, like: &Expr) -> Expr {
    Expr {
        kind,
        span: like.span,
    }
}

fn sqrt_of(arg: Expr, like: &Expr) -> Expr {
    node(
        ExprKind::Call(Spanned::new(Func::Sqrt, like.span), Box::new(arg)),
        like,
    )
}

/// The factors of a product `a·b·c`, left to right.
fn factors<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match &e.kind {
        ExprKind::Mul(a, b) => {
            factors(a, out);
            factors(b, out);
        }
        _ => out.push(e),
    }
}

/// `e` with its products and quotients of roots combined.
fn combine(e: &Expr, rw: &mut Rewrites) -> Expr {
    let b = |x: &Expr, rw: &mut Rewrites| Box::new(combine(x, rw));
    match &e.kind {
        ExprKind::Mul(..) => {
            let mut fs = Vec::new();
            factors(e, &mut fs);
            let fs: Vec<Expr> = fs.into_iter().map(|f| combine(f, rw)).collect();
            let roots: Vec<&Expr> = fs.iter().filter_map(sqrt_arg).collect();
            let mut kept: Vec<Expr> = fs
                .iter()
                .filter(|f| sqrt_arg(f).is_none())
                .cloned()
                .collect();
            if roots.len() >= 2 {
                let mut arg = roots[0].clone();
                for r in &roots[1..] {
                    arg = node(ExprKind::Mul(Box::new(arg), Box::new((*r).clone())), e);
                }
                for r in &roots {
                    rw.radicands.push(((*r).clone(), false));
                }
                let written: Vec<Expr> = fs
                    .iter()
                    .filter(|f| sqrt_arg(f).is_some())
                    .cloned()
                    .collect();
                let merged = sqrt_of(arg, e);
                rw.pairs.push((product(&written, e), merged.clone()));
                kept.push(merged);
            } else {
                kept = fs;
            }
            product(&kept, e)
        }
        ExprKind::Div(x, y) => {
            let (x, y) = (combine(x, rw), combine(y, rw));
            // `c·√u / √v`: the root of the numerator's product takes the
            // divisor in.
            let mut fs = Vec::new();
            factors(&x, &mut fs);
            let roots = fs.iter().filter(|f| sqrt_arg(f).is_some()).count();
            match (roots, sqrt_arg(&y)) {
                (1, Some(v)) => {
                    let mut kept = Vec::new();
                    for f in &fs {
                        match sqrt_arg(f) {
                            Some(u) => {
                                rw.radicands.push((u.clone(), false));
                                rw.radicands.push((v.clone(), true));
                                let merged = sqrt_of(
                                    node(
                                        ExprKind::Div(Box::new(u.clone()), Box::new(v.clone())),
                                        e,
                                    ),
                                    e,
                                );
                                rw.pairs.push((
                                    node(
                                        ExprKind::Div(Box::new((*f).clone()), Box::new(y.clone())),
                                        e,
                                    ),
                                    merged.clone(),
                                ));
                                kept.push(merged);
                            }
                            None => kept.push((*f).clone()),
                        }
                    }
                    product(&kept, e)
                }
                _ => node(ExprKind::Div(Box::new(x.clone()), Box::new(y)), e),
            }
        }
        ExprKind::Neg(a) => node(ExprKind::Neg(b(a, rw)), e),
        ExprKind::Add(x, y) => node(ExprKind::Add(b(x, rw), b(y, rw)), e),
        ExprKind::Sub(x, y) => node(ExprKind::Sub(b(x, rw), b(y, rw)), e),
        ExprKind::Pow(x, n) => node(ExprKind::Pow(b(x, rw), n.clone()), e),
        ExprKind::Call(f, x) => node(ExprKind::Call(f.clone(), b(x, rw)), e),
        ExprKind::Number(_) | ExprKind::Symbol(_) => e.clone(),
    }
}

fn product(fs: &[Expr], like: &Expr) -> Expr {
    let mut it = fs.iter().cloned();
    let first = it
        .next()
        .unwrap_or_else(|| claims::number(1.into(), like.span));
    it.fold(first, |acc, f| {
        node(ExprKind::Mul(Box::new(acc), Box::new(f)), like)
    })
}

fn combined(r: &Relation, rw: &mut Rewrites) -> Relation {
    Relation {
        lhs: combine(&r.lhs, rw),
        op: r.op.clone(),
        rhs: combine(&r.rhs, rw),
        span: r.span,
        unit: r.unit.clone(),
    }
}

/// Check a `combine roots` step, with no premise or one.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise: Option<&Step>) -> Outcome {
    let mut rw = Rewrites::default();
    let s_rel = combined(&step.relation, &mut rw);
    let p_rel = premise.map(|p| combined(&p.relation, &mut rw));
    let mut conditions = Vec::new();
    let lowered = (|| {
        let mut l = setup.lowerer();
        let s = normal_with(&mut l, &s_rel)?;
        let p = match &p_rel {
            Some(r) => Some(normal_with(&mut l, r)?),
            None => None,
        };
        conditions.extend(l.take_conditions());
        let written = super::normal(setup, &step.relation, &mut conditions)?;
        let mut radicands = Vec::new();
        for (r, strict) in &rw.radicands {
            radicands.push((lower(setup, r, &mut conditions)?, *strict));
        }
        Ok::<_, LowerError>((s, p, written, radicands))
    })();
    let (s, p, written, radicands) = match lowered {
        Ok(v) => v,
        Err(e) => return failed_to_lower(e),
    };
    let searched: Vec<Normal> = p.iter().cloned().collect();
    let fail = |setup: &mut Setup<'_>, conditions: &[_], reason: String| {
        not_certified(setup, step, &searched, Some(&written), conditions, reason)
    };
    if rw.pairs.is_empty() {
        return fail(
            setup,
            &conditions,
            "there is no product or quotient of square roots to combine: write `sqrt(a)*sqrt(b)` \
             or `sqrt(a)/sqrt(b)`"
                .into(),
        );
    }
    let mut facts = match radicand_facts(setup, &rw, &radicands) {
        Ok(facts) => facts,
        Err(reason) => {
            // A side condition that is not certified is no wrong step to
            // refute: the step is left unproved.
            let mut o = Outcome::unproved(reason);
            o.conditions = condition_reports(setup, &conditions);
            o.claims = Some(Claims::default());
            return o;
        }
    };
    for (a, b) in &rw.pairs {
        facts.push(Claim::Equal {
            a: a.clone(),
            b: b.clone(),
        });
    }
    let combined_text = rw
        .pairs
        .iter()
        .map(|(a, b)| format!("{a} = {b}"))
        .collect::<Vec<_>>()
        .join(", ");
    let relating = match (&p, &p_rel) {
        (Some(pn), Some(p_rel)) => {
            from_premise(setup, (&s, &s_rel), (pn, p_rel), &combined_text, &mut facts)
        }
        _ => holds_identically(setup, &s, &combined_text),
    };
    let (m, sign, implication, identity) = match relating {
        Ok(v) => v,
        Err(reason) => return fail(setup, &conditions, reason),
    };
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(implication);
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, &conditions);
    o.certificate = Some(certificate(setup, identity, &m, sign));
    o.notes.push(format!(
        "combines square roots: {combined_text} (radicands certified)"
    ));
    o.claims = Some(Claims {
        facts,
        implication: p.is_some(),
    });
    o
}

/// The certified sign facts of the radicands each rewrite needs; why not,
/// for the first that is not certified.
fn radicand_facts(
    setup: &Setup<'_>,
    rw: &Rewrites,
    radicands: &[(RatFun, bool)],
) -> Result<Vec<Claim>, String> {
    let mut facts = Vec::new();
    for ((expr, strict), (value, _)) in rw.radicands.iter().zip(radicands) {
        let wanted = if *strict {
            SignSet::POS
        } else {
            SignSet::NONNEG
        };
        let sign = setup.cx.sign(value);
        if !sign.within(wanted) {
            return Err(format!(
                "cannot show that {expr} {} (it is {sign} under the assumptions): √u·√v = √(uv) \
                 and √u/√v = √(u/v) need the radicands nonnegative (the divisor's positive)",
                wanted.relation()
            ));
        }
        facts.push(Claim::Sign {
            expr: expr.clone(),
            signs: wanted,
        });
    }
    Ok(facts)
}

/// How the rewritten step relates to what it is checked against: the
/// multiplier, its sign, the implication and the identity in words.
type Relating = (RatFun, SignSet, Implication, String);

/// Without a premise: the rewritten step must hold identically.
/// `combined`: the rewrites, as the reason names them.
fn holds_identically(setup: &Setup<'_>, s: &Normal, combined: &str) -> Result<Relating, String> {
    let holds = if s.kind == Kind::Eq {
        s.d.is_zero()
    } else {
        setup.cx.sign(&s.d).within(s.kind.true_signs())
    };
    if !holds {
        return Err(format!(
            "with {combined} the step does not hold identically"
        ));
    }
    Ok((
        RatFun::constant(rug::Rational::from(1)),
        SignSet::POS,
        Implication::Equivalent,
        "with the roots combined, lhs − rhs reduces to 0 or has a certified sign".into(),
    ))
}

/// With a premise: the rewritten step must be a certified multiple of the
/// rewritten premise that keeps its relation; the claim of that multiple's
/// sign is added to `facts`.
fn from_premise(
    setup: &mut Setup<'_>,
    (s, s_rel): (&Normal, &Relation),
    (pn, p_rel): (&Normal, &Relation),
    combined: &str,
    facts: &mut Vec<Claim>,
) -> Result<Relating, String> {
    let Some((m, sign)) = quotient(setup, &s.d, &pn.d) else {
        return Err(format!(
            "with {combined} the step is not the premise rearranged (up to a certified \
             factor)"
        ));
    };
    let implication = match (pn.kind, s.kind) {
        (Kind::Eq, Kind::Eq) if !sign.may_be_zero() => Implication::Equivalent,
        (Kind::Eq, Kind::Eq) => Implication::Implies,
        (pk, sk) if pk != Kind::Eq && sk != Kind::Eq && sign == SignSet::POS => {
            if pk == sk {
                Implication::Equivalent
            } else if kind_follows(pk, sk) {
                Implication::Implies
            } else {
                return Err("a non-strict relation cannot give a strict one".into());
            }
        }
        _ => {
            return Err(format!(
                "with the roots combined the step is the premise times a factor \
                 {sign}, which does not keep its relation"
            ))
        }
    };
    if matches!(sign, SignSet::POS | SignSet::NEG) {
        facts.push(Claim::RatioSign {
            num: claims::difference(s_rel),
            den: claims::difference(p_rel),
            signs: sign,
        });
    }
    Ok((
        m,
        sign,
        implication,
        "(step) = m · (premise), both as lhs − rhs ⋈ 0 with the roots combined".into(),
    ))
}
