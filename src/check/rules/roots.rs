//! `take square roots` against any bound certified nonnegative, and with
//! `abs`: from `x^2 < R^2` to `abs(x) < R` or `x < R`.
//!
//! The shapes `x < sqrt(y)` and `x = sqrt(y)` are checked in
//! [`crate::check::step`]; this module takes the others: a step `abs(x) ⋈ R`
//! or `x ⋈ R` (`⋈` one of `<`, `≤`, `=`) where `R` is any expression
//! certified `≥ 0` (a literal `1`, `sqrt(y)`, `2*H`). The premise must be
//! `c · (x² − R²) ⋈ 0` with `c > 0` certified (`c ≠ 0` for an equation).
//! Since `R ≥ 0`, `x² < R² ⇔ |x| < R`: the step with `abs` is an
//! equivalence (⇔; ⇒ when a strict premise gives a non-strict step). Without
//! `abs` it keeps the upper side `x < R` of `−R < x < R` and is one-way
//! (⇒), with a note when the dropped side `x + R > 0` is certified anyway;
//! an equation `x = R` needs `x ≥ 0` certified.

use super::{
    certificate, failed_to_lower, kind_follows, kind_symbol, lower, not_certified,
    premise_and_conclusion, quotient, sides,
};
use crate::algebra::context::RatFun;
use crate::algebra::lower::LowerError;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, Verdict};
use crate::check::setup::{Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Func, RelOp, Step};

fn call_argument(e: &Expr, func: Func) -> Option<&Expr> {
    match &e.kind {
        ExprKind::Call(f, inner) if f.value == func => Some(inner),
        _ => None,
    }
}

/// Whether the step has one of the shapes [`crate::check::step`] checks:
/// `x < sqrt(y)` (or `≤`, or the sides swapped with `>`, `≥`) without
/// `abs`, or an equation with a literal `sqrt`.
pub fn is_classic(step: &Step) -> bool {
    let r = &step.relation;
    if r.op.value == RelOp::Eq {
        return call_argument(&r.lhs, Func::Sqrt).is_some()
            || call_argument(&r.rhs, Func::Sqrt).is_some();
    }
    let s = sides(r);
    call_argument(s.hi, Func::Sqrt).is_some() && call_argument(s.lo, Func::Abs).is_none()
}

/// A reading of the step as `x ⋈ R` or `|x| ⋈ R`.
struct Reading<'a> {
    x: &'a Expr,
    root: &'a Expr,
    has_abs: bool,
}

fn read<'a>(x_side: &'a Expr, root: &'a Expr) -> Reading<'a> {
    match call_argument(x_side, Func::Abs) {
        Some(x) => Reading {
            x,
            root,
            has_abs: true,
        },
        None => Reading {
            x: x_side,
            root,
            has_abs: false,
        },
    }
}

/// The ways to read the step: for an inequality its smaller side is `x`
/// (or `abs(x)`); for an equation either side may be.
fn readings(step: &Step) -> Vec<Reading<'_>> {
    let r = &step.relation;
    if r.op.value == RelOp::Eq {
        let mut out = vec![read(&r.lhs, &r.rhs), read(&r.rhs, &r.lhs)];
        // `abs(x) = R` is read with the `abs` on the x side first.
        out.sort_by_key(|reading| !reading.has_abs);
        out
    } else {
        let s = sides(r);
        vec![read(s.lo, s.hi)]
    }
}

/// Check a `take square roots` step of a shape [`is_classic`] does not cover.
pub fn check(setup: &mut Setup<'_>, step: &Step, premise_step: &Step) -> Outcome {
    let mut conditions = Vec::new();
    let (premise, conclusion) =
        match premise_and_conclusion(setup, premise_step, step, &mut conditions) {
            Ok(v) => v,
            Err(e) => return failed_to_lower(e),
        };
    let premises = [premise.clone()];
    if conclusion.kind == Kind::Ne || premise.kind == Kind::Ne {
        return not_certified(
            setup,
            step,
            &premises,
            Some(&conclusion),
            &conditions,
            "`take square roots` needs `<`, `<=` or `=`",
        );
    }
    let mut last_reason = String::new();
    for reading in readings(step) {
        let parts = (|| {
            let x = lower(setup, reading.x, &mut conditions)?;
            let root = lower(setup, reading.root, &mut conditions)?;
            Ok::<_, LowerError>((x, root))
        })();
        let (x, root) = match parts {
            Ok(v) => v,
            Err(e) => return failed_to_lower(e),
        };
        match certify(
            setup,
            (step, premise_step),
            &reading,
            (&premise, &conclusion),
            (&x, &root),
        ) {
            Ok(mut o) => {
                o.conditions = condition_reports(setup, &conditions);
                return o;
            }
            // The first reading is the one the author meant most likely.
            Err(reason) if last_reason.is_empty() => last_reason = reason,
            Err(_) => {}
        }
    }
    not_certified(
        setup,
        step,
        &premises,
        Some(&conclusion),
        &conditions,
        last_reason,
    )
}

/// Certify the step under one reading: the root `R` must be certified
/// `≥ 0` and the premise a certified multiple of `x² − R²`; the rest
/// depends on whether the step is an equation.
fn certify(
    setup: &mut Setup<'_>,
    (step, premise_step): (&Step, &Step),
    reading: &Reading<'_>,
    (premise, conclusion): (&Normal, &Normal),
    (x, root): (&RatFun, &RatFun),
) -> Result<Outcome, String> {
    let (xt, rt) = (reading.x, reading.root);
    let root_sign = setup.cx.sign(root);
    if !root_sign.within(SignSet::NONNEG) {
        return Err(format!(
            "cannot certify that {rt} ≥ 0 (it is {root_sign} under the assumptions): \
             x² < R² gives |x| < R only for R ≥ 0"
        ));
    }
    let multiplier = squares_multiplier(setup, reading, premise, (x, root))?;
    let facts = vec![
        Claim::Sign {
            expr: rt.clone(),
            signs: SignSet::NONNEG,
        },
        Claim::RatioSign {
            num: claims::difference(&premise_step.relation),
            den: claims::sub(&claims::pow(xt, 2), &claims::pow(rt, 2)),
            signs: multiplier.1,
        },
    ];
    if conclusion.kind == Kind::Eq {
        certify_equation(
            setup,
            reading,
            (premise, conclusion),
            (x, root),
            multiplier,
            facts,
        )
    } else {
        certify_inequality(
            setup,
            step,
            reading,
            (premise, conclusion),
            (x, root),
            multiplier,
            facts,
        )
    }
}

/// The factor `c` (and its sign) with premise `= c · (x² − R²)`: certified
/// positive, or nonzero for an equation.
fn squares_multiplier(
    setup: &mut Setup<'_>,
    reading: &Reading<'_>,
    premise: &Normal,
    (x, root): (&RatFun, &RatFun),
) -> Result<(RatFun, SignSet), String> {
    let (xt, rt) = (reading.x, reading.root);
    let squares = setup
        .cx
        .mul(x, x)
        .and_then(|x2| {
            setup
                .cx
                .mul(root, root)
                .and_then(|r2| setup.cx.sub(&x2, &r2))
        })
        .map_err(|_| "the expressions grow too large to expand exactly".to_string())?;
    let needed = if premise.kind == Kind::Eq {
        SignSet::NONZERO
    } else {
        SignSet::POS
    };
    quotient(setup, &premise.d, &squares)
        .filter(|(_, s)| s.within(needed) && *s != SignSet::EMPTY)
        .ok_or_else(|| {
            format!(
                "the premise is not a positive multiple of ({xt})^2 − ({rt})^2 ⋈ 0, so its \
                 square roots are not {} against {rt}",
                if reading.has_abs {
                    format!("abs({xt})")
                } else {
                    xt.to_string()
                }
            )
        })
}

/// `x − R` or `|x| − R` as the reading has it: the form the step's
/// difference must be a multiple of.
fn root_difference(
    setup: &mut Setup<'_>,
    reading: &Reading<'_>,
    (x, root): (&RatFun, &RatFun),
) -> Result<RatFun, String> {
    let x_side = if reading.has_abs {
        setup
            .cx
            .abs(x)
            .map_err(|_| "the expressions grow too large".to_string())?
    } else {
        x.clone()
    };
    setup
        .cx
        .sub(&x_side, root)
        .map_err(|_| "the expressions grow too large".to_string())
}

/// An equation's square roots: the step must be `|x| = R`, or `x = R` with
/// x ≥ 0 certified.
fn certify_equation(
    setup: &mut Setup<'_>,
    reading: &Reading<'_>,
    (premise, conclusion): (&Normal, &Normal),
    (x, root): (&RatFun, &RatFun),
    (c, c_sign): (RatFun, SignSet),
    mut facts: Vec<Claim>,
) -> Result<Outcome, String> {
    let (xt, rt) = (reading.x, reading.root);
    if premise.kind != Kind::Eq {
        return Err("an inequality's square roots are an inequality".into());
    }
    // Either shape is d_S = ±(x − R) or ±(|x| − R), whose square-root form
    // the premise fixes; compare exactly.
    if !reading.has_abs {
        let sx = setup.cx.sign(x);
        if !sx.within(SignSet::NONNEG) {
            return Err(format!(
                "{xt} may be negative ({sx}), so x² = R² gives |x| = R, not x = R: write \
                 abs({xt})"
            ));
        }
        facts.push(Claim::Sign {
            expr: xt.clone(),
            signs: SignSet::NONNEG,
        });
    }
    let target = root_difference(setup, reading, (x, root))?;
    if quotient(setup, &conclusion.d, &target).is_none_or(|(_, s)| !s.within(SignSet::NONZERO)) {
        return Err(format!(
            "the step is not `{}{xt}{} = {rt}` up to a nonzero factor",
            if reading.has_abs { "abs(" } else { "" },
            if reading.has_abs { ")" } else { "" }
        ));
    }
    let mut o = Outcome::new(Verdict::Certified);
    o.orientation = Some(1);
    o.implication = Some(Implication::Equivalent);
    o.certificate = Some(certificate(
        setup,
        format!(
            "(premise) = c · (({xt})^2 − ({rt})^2) = 0 and {rt} ≥ 0, so |{xt}| = {rt}{}",
            if reading.has_abs {
                String::new()
            } else {
                format!(" = {xt} since {xt} ≥ 0")
            }
        ),
        &c,
        c_sign,
    ));
    o.claims = Some(Claims::certified(facts));
    Ok(o)
}

/// An inequality's square roots: the step is d_S = m · (|x| − R) or
/// m · (x − R) with m > 0; without `abs` it drops the lower side.
fn certify_inequality(
    setup: &mut Setup<'_>,
    step: &Step,
    reading: &Reading<'_>,
    (premise, conclusion): (&Normal, &Normal),
    (x, root): (&RatFun, &RatFun),
    (c, c_sign): (RatFun, SignSet),
    mut facts: Vec<Claim>,
) -> Result<Outcome, String> {
    let (xt, rt) = (reading.x, reading.root);
    let follows = kind_follows(premise.kind, conclusion.kind)
        || (premise.kind == Kind::Eq && conclusion.kind == Kind::Le);
    if !follows {
        return Err("a non-strict premise cannot give a strict root bound".into());
    }
    let target = root_difference(setup, reading, (x, root))?;
    let op = kind_symbol(conclusion.kind);
    let shape = if reading.has_abs {
        format!("abs({xt}) {op} {rt}")
    } else {
        format!("{xt} {op} {rt}")
    };
    if quotient(setup, &conclusion.d, &target).is_none_or(|(_, s)| s != SignSet::POS) {
        return Err(format!("the step is not `{shape}` up to a positive factor"));
    }
    let full = reading.has_abs && premise.kind == conclusion.kind;
    let mut o = Outcome::new(Verdict::Certified);
    o.orientation = Some(1);
    o.implication = Some(if full {
        Implication::Equivalent
    } else {
        Implication::Implies
    });
    o.certificate = Some(certificate(
        setup,
        format!(
            "(premise) = c · (({xt})^2 − ({rt})^2) {} 0 and {rt} ≥ 0, so |{xt}| {} {rt}",
            kind_symbol(premise.kind),
            kind_symbol(premise.kind)
        ),
        &c,
        c_sign,
    ));
    if !reading.has_abs {
        note_dropped_side(setup, &mut o, (xt, rt), (x, root), op);
    } else if !full {
        o.notes.push(format!(
            "gives {shape} from a premise that says more ({} instead of {op})",
            kind_symbol(premise.kind)
        ));
    }
    facts.push(Claim::RatioSign {
        num: claims::difference(&step.relation),
        den: if reading.has_abs {
            claims::sub(
                &Expr {
                    kind: ExprKind::Call(
                        crate::syntax::span::Spanned::new(Func::Abs, xt.span),
                        Box::new(xt.clone()),
                    ),
                    span: xt.span,
                },
                rt,
            )
        } else {
            claims::sub(xt, rt)
        },
        signs: SignSet::POS,
    });
    o.claims = Some(Claims::certified(facts));
    Ok(o)
}

/// Record whether the side `−R < x` that `x < R` drops from `|x| < R`
/// holds anyway (`x + R > 0` certified), and say so in a note.
fn note_dropped_side(
    setup: &mut Setup<'_>,
    o: &mut Outcome,
    (xt, rt): (&Expr, &Expr),
    (x, root): (&RatFun, &RatFun),
    op: &str,
) {
    let dropped = setup.cx.add(x, root).ok();
    let certified = dropped.is_some_and(|d| setup.cx.sign(&d) == SignSet::POS);
    o.dropped_side_certified = Some(certified);
    o.notes.push(if certified {
        format!(
            "keeps only {xt} {op} {rt} of |{xt}| {op} {rt}; the dropped side −({rt}) < {xt} \
             holds anyway, since {xt} + {rt} > 0 is certified: nothing is lost under the \
             assumptions"
        )
    } else {
        format!(
            "keeps only {xt} {op} {rt} of |{xt}| {op} {rt}; the dropped side −({rt}) {op} \
             {xt} is not certified: the step is one-way"
        )
    });
}
