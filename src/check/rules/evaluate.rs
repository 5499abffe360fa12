//! `evaluate [within TOL]`: a numeric step, the value of an expression at
//! the exact values the premises give its symbols.
//!
//! The premises are **values**, equations `x = NUMBER` (a number with a
//! unit is converted to SI exactly when the file is read: `6371 km` is
//! 6371000), and at most one **formula**, an equation one side of which is
//! the step's expression side `X` (as rational functions). The step reads
//! `X ≈ c` (or `c ≈ X`, or `=`) with `c` a number. `X` — or, when some of
//! its symbols have no value, the formula's other side `E` — is lowered
//! with every symbol replaced by its exact rational value, and enclosed by
//! exact rational interval arithmetic ([`crate::algebra::interval`]: square
//! roots and π by rigorous rational bounds). Then:
//!
//! - `X = c` by `evaluate`: the enclosure must be the single rational `c`;
//! - `X ≈ c` by `evaluate within TOL`: the enclosure must lie in `[c −
//!   TOL·|c|, c + TOL·|c|]`, which is what `≈` means here: a relative error
//!   of at most `TOL`.
//!
//! Nothing is rounded on the way, so the verdict is a proof; when the
//! enclosure lies wholly outside that range the step is refuted, with the
//! premises' values as the counterexample. The step follows from its
//! premises (⇒). In the frame of [`super::super::step`] the multiplier is
//! the premise's value itself: `d_S` is a number and its certified sign (of
//! `TOL·|c| − |X − c|`) is the certificate. A `≈` relation is no equation,
//! so no other rule takes it, as a step or a premise
//! ([`refuse_approximate`]). The numeric cross-check re-evaluates `TOL·|c|
//! − |E − c|` with MPFR at the premises' values.

use super::instance::rename_expr;
use crate::algebra::context::{RatFun, VarKind};
use crate::algebra::interval::{Interval, PointEvaluator};
use crate::algebra::lower::{Condition, LowerError};
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{
    Certificate, ConditionReport, Counterexample, Implication, SignFact, Verdict,
};
use crate::check::setup::Setup;
use crate::check::step::{condition_reports, lower_failed, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Func, RelOp, Rule, RuleKind, Step};
use crate::syntax::span::{Span, Spanned};
use rug::Rational;
use std::collections::HashMap;

/// An unproved outcome when `≈` meets a rule other than `evaluate`.
pub fn refuse_approximate(step: &Step, premises: &[&Step], rule: &Rule) -> Option<Outcome> {
    if matches!(rule.kind, RuleKind::Evaluate(_)) {
        return premises
            .iter()
            .find(|p| p.relation.op.value == RelOp::Approx)
            .map(|p| {
                Outcome::unproved(format!(
                    "({}) is approximate (`≈`): an approximation is no value to evaluate with",
                    p.id.value
                ))
            });
    }
    let approximate = std::iter::once(step)
        .chain(premises.iter().copied())
        .find(|s| s.relation.op.value == RelOp::Approx)?;
    Some(Outcome::unproved(format!(
        "({}) is approximate (`≈`): only `evaluate within TOL` states an approximation, and \
         no rule takes one as a premise, since it is not an equation",
        approximate.id.value
    )))
}

fn has_symbols(e: &Expr) -> bool {
    let mut names = Vec::new();
    e.collect_symbols(&mut names);
    !names.is_empty()
}

/// The symbol and value of a premise `x = NUMBER` (either way round).
fn value_premise(p: &Step) -> Option<(&str, &Expr)> {
    let r = &p.relation;
    if r.op.value != RelOp::Eq {
        return None;
    }
    match (&r.lhs.kind, &r.rhs.kind) {
        (ExprKind::Symbol(s), _) if !has_symbols(&r.rhs) => Some((s, &r.rhs)),
        (_, ExprKind::Symbol(s)) if !has_symbols(&r.lhs) => Some((s, &r.lhs)),
        _ => None,
    }
}

fn number_text(q: &Rational) -> String {
    let f = q.numer().to_f64() / q.denom().to_f64();
    if q.denom() == &1 && q.numer().significant_bits() < 54 {
        q.to_string()
    } else {
        format!("{f:.6e}")
    }
}

/// The enclosure of `e` with the symbols of `values` replaced by theirs,
/// `None` where a symbol has no value or a root or quotient is undefined.
fn enclose(
    setup: &mut Setup<'_>,
    e: &Expr,
    values: &HashMap<String, Rational>,
    conditions: &mut Vec<Condition>,
) -> Result<Option<Interval>, LowerError> {
    let mut l = setup.lowerer();
    for (name, q) in values {
        l.set_override(name, RatFun::constant(q.clone()));
    }
    let r = l.lower(e)?;
    conditions.extend(l.take_conditions());
    let mut point = HashMap::new();
    for d in &setup.derivation.symbols {
        if d.constant.is_some() {
            if let Some(&v) = setup.vars.get(&d.name.value) {
                point.insert(v, Interval::pi());
            }
        }
    }
    // Every symbol left must be a constant with a value.
    let free = r
        .num
        .vars()
        .into_iter()
        .chain(r.den.vars())
        .any(|v| matches!(setup.cx.kind(v), VarKind::Symbol { .. }) && !point.contains_key(&v));
    if free {
        return Ok(None);
    }
    Ok(PointEvaluator::strict(&setup.cx, &point).ratfun(&r))
}

/// Why an `evaluate` step stops before its value is compared.
enum Stop {
    /// The step is unproved, for this reason.
    Unproved(String),
    /// An expression could not be lowered.
    Lower(LowerError),
}

impl From<LowerError> for Stop {
    fn from(e: LowerError) -> Self {
        Stop::Lower(e)
    }
}

impl Stop {
    fn outcome(self) -> Outcome {
        match self {
            Stop::Unproved(reason) => Outcome::unproved(reason),
            Stop::Lower(e) => lower_failed(e),
        }
    }
}

/// The step's sides `(X, c)`: the one with symbols, the number it is
/// compared with; an unproved outcome when the relation or its tolerance
/// does not fit `evaluate`.
fn evaluated_sides<'s>(
    step: &'s Step,
    tolerance: Option<&Spanned<Rational>>,
) -> Result<(&'s Expr, &'s Expr), Stop> {
    let r = &step.relation;
    match (r.op.value, tolerance) {
        (RelOp::Approx, None) => {
            return Err(Stop::Unproved(
                "a `≈` step declares its relative tolerance: write `by evaluate within 1e-3`"
                    .into(),
            ))
        }
        (RelOp::Eq, Some(_)) => {
            return Err(Stop::Unproved(
                "a step evaluated within a tolerance states `≈` (or `~=`), not `=`".into(),
            ))
        }
        (RelOp::Eq | RelOp::Approx, _) => {}
        _ => {
            return Err(Stop::Unproved(
                "`evaluate` gives an equation `X = c` or an approximation `X ≈ c`".into(),
            ))
        }
    }
    match (has_symbols(&r.lhs), has_symbols(&r.rhs)) {
        (true, false) => Ok((&r.lhs, &r.rhs)),
        (false, true) => Ok((&r.rhs, &r.lhs)),
        _ => Err(Stop::Unproved(
            "`evaluate` needs one side with symbols and the other a number, as in \
             `M ~= 5.97e24 kg`"
                .into(),
        )),
    }
}

/// What the premises of an `evaluate` step give: exact values and at most
/// one formula.
struct Givens<'s> {
    /// Each symbol's exact value.
    values: HashMap<String, Rational>,
    /// Each symbol's value as written, for the numeric cross-check.
    value_exprs: HashMap<&'s str, &'s Expr>,
    /// The formula premise, if any.
    formula: Option<&'s Step>,
}

/// Sort the premises into values and a formula, lowering each value
/// exactly; an unproved outcome for any premise that is neither.
fn read_givens<'s>(
    setup: &mut Setup<'_>,
    premises: &[&'s Step],
    conditions: &mut Vec<Condition>,
) -> Result<Givens<'s>, Stop> {
    let mut values: HashMap<String, Rational> = HashMap::new();
    let mut value_exprs: HashMap<&str, &Expr> = HashMap::new();
    let mut formulas = Vec::new();
    for p in premises {
        if let Some((name, value)) = value_premise(p) {
            let v = super::lower(setup, value, conditions)?;
            let Some(q) = v.as_constant() else {
                return Err(Stop::Unproved(format!(
                    "({}) gives `{name}` the value {value}, which is not a rational number: \
                     write the value as a decimal",
                    p.id.value
                )));
            };
            if values.insert(name.to_string(), q).is_some() {
                return Err(Stop::Unproved(format!(
                    "two premises give `{name}` a value"
                )));
            }
            value_exprs.insert(name, value);
        } else if p.relation.op.value == RelOp::Eq {
            formulas.push(*p);
        } else {
            return Err(Stop::Unproved(format!(
                "({}) is neither a value `x = NUMBER` nor an equation for the step's side",
                p.id.value
            )));
        }
    }
    if formulas.len() > 1 {
        return Err(Stop::Unproved(
            "`evaluate` takes values and at most one formula: derive the formula for the \
             step's side first"
                .into(),
        ));
    }
    Ok(Givens {
        values,
        value_exprs,
        formula: formulas.first().copied(),
    })
}

/// What was evaluated: the expression, the formula premise that led to it
/// (when it is not the step's side itself), and its enclosure.
struct Evaluated<'s> {
    expr: &'s Expr,
    via: Option<&'s str>,
    enclosure: Interval,
}

/// Enclose the step's side `x` at the values, or, when some of its symbols
/// have none, the formula premise's other side.
fn evaluate_side<'s>(
    setup: &mut Setup<'_>,
    x: &'s Expr,
    givens: &Givens<'s>,
    conditions: &mut Vec<Condition>,
) -> Result<Evaluated<'s>, Stop> {
    let values = &givens.values;
    let direct = enclose(setup, x, values, conditions)?;
    match (direct, givens.formula) {
        (Some(enclosure), _) => Ok(Evaluated {
            expr: x,
            via: None,
            enclosure,
        }),
        (None, Some(f)) => {
            let xv = super::lower(setup, x, conditions)?;
            let side = |setup: &mut Setup<'_>, e: &Expr, cs: &mut Vec<_>| {
                super::lower(setup, e, cs)
                    .ok()
                    .is_some_and(|v| setup.cx.equal(&v, &xv) == Ok(true))
            };
            let other = if side(setup, &f.relation.lhs, conditions) {
                &f.relation.rhs
            } else if side(setup, &f.relation.rhs, conditions) {
                &f.relation.lhs
            } else {
                return Err(Stop::Unproved(format!(
                    "neither side of ({}) is the step's `{x}`: write the formula as `{x} = …`",
                    f.id.value
                )));
            };
            match enclose(setup, other, values, conditions) {
                Ok(Some(enclosure)) => Ok(Evaluated {
                    expr: other,
                    via: Some(f.id.value.as_str()),
                    enclosure,
                }),
                Ok(None) => Err(Stop::Unproved(format!(
                    "`{other}` has a symbol no premise gives a value, or is undefined at \
                     the values: each of its symbols needs a premise `x = NUMBER`"
                ))),
                Err(e) => Err(Stop::Lower(e)),
            }
        }
        (None, None) => Err(Stop::Unproved(format!(
            "`{x}` has a symbol no premise gives a value, and no formula premise gives \
             it: each symbol needs a premise `x = NUMBER`"
        ))),
    }
}

/// The range `[c − TOL·|c|, c + TOL·|c|]` an evaluation must lie in, with
/// its slack `TOL·|c|` and the words that show it.
struct Target {
    c: Rational,
    tol: Rational,
    slack: Rational,
    lo: Rational,
    hi: Rational,
    words: String,
    /// Whether the step states `≈` within a tolerance (not `=`).
    approximate: bool,
}

impl Target {
    fn new(c: Rational, tolerance: Option<&Spanned<Rational>>) -> Self {
        let tol = tolerance.map_or_else(Rational::new, |t| t.value.clone());
        let slack = &tol * Rational::from(c.abs_ref());
        let (lo, hi) = (Rational::from(&c - &slack), Rational::from(&c + &slack));
        let words = if tolerance.is_some() {
            format!(
                "{} ± {} (relative {})",
                number_text(&c),
                number_text(&slack),
                number_text(&tol)
            )
        } else {
            number_text(&c)
        };
        Target {
            c,
            tol,
            slack,
            lo,
            hi,
            words,
            approximate: tolerance.is_some(),
        }
    }
}

/// The exact value of the number `c` the evaluation is compared with.
fn compared_value(
    setup: &mut Setup<'_>,
    c: &Expr,
    conditions: &mut Vec<Condition>,
) -> Result<Rational, Stop> {
    match super::lower(setup, c, conditions).map(|v| v.as_constant()) {
        Ok(Some(q)) => Ok(q),
        Ok(None) => Err(Stop::Unproved(format!(
            "`{c}` is not a rational number: the value an evaluation is compared with is \
             written as a number"
        ))),
        Err(e) => Err(Stop::Lower(e)),
    }
}

/// Check an `evaluate` step.
pub fn check(
    setup: &mut Setup<'_>,
    step: &Step,
    premises: &[&Step],
    tolerance: Option<&Spanned<Rational>>,
) -> Outcome {
    let (x, c) = match evaluated_sides(step, tolerance) {
        Ok(sides) => sides,
        Err(stop) => return stop.outcome(),
    };
    let mut conditions = Vec::new();
    let givens = match read_givens(setup, premises, &mut conditions) {
        Ok(g) => g,
        Err(stop) => return stop.outcome(),
    };
    let evaluated = match evaluate_side(setup, x, &givens, &mut conditions) {
        Ok(e) => e,
        Err(stop) => return stop.outcome(),
    };
    let target = match compared_value(setup, c, &mut conditions) {
        Ok(q) => Target::new(q, tolerance),
        Err(stop) => return stop.outcome(),
    };
    let enclosure = &evaluated.enclosure;
    let inside = enclosure.lo >= target.lo && enclosure.hi <= target.hi;
    let shown = if enclosure.is_point() {
        number_text(&enclosure.lo)
    } else {
        format!(
            "[{}, {}]",
            number_text(&enclosure.lo),
            number_text(&enclosure.hi)
        )
    };
    let conditions = condition_reports(setup, &conditions);
    if !inside {
        return missed(&evaluated, &target, &givens.values, &shown, conditions);
    }
    certified(x, &evaluated, target, &givens, &shown, conditions)
}

/// The outcome of an evaluation that is not within the target: refuted,
/// with the premises' values as the counterexample, when it lies wholly
/// outside; unproved when the enclosure only overlaps it.
fn missed(
    evaluated: &Evaluated<'_>,
    target: &Target,
    values: &HashMap<String, Rational>,
    shown: &str,
    conditions: Vec<ConditionReport>,
) -> Outcome {
    let (enclosure, range) = (&evaluated.enclosure, &target.words);
    let outside = enclosure.hi < target.lo || enclosure.lo > target.hi;
    let mut o = Outcome::unproved(format!(
        "at the premises' values `{}` lies in {shown}, which is {} {range}",
        evaluated.expr,
        if outside { "outside" } else { "not within" }
    ));
    o.conditions = conditions;
    o.claims = Some(Claims::default());
    if outside {
        o.verdict = Verdict::Refuted;
        let mut shown_values: Vec<(String, String)> = values
            .iter()
            .map(|(n, q)| (n.clone(), q.to_string()))
            .collect();
        shown_values.sort();
        o.counterexample = Some(Counterexample {
            values: shown_values,
            lhs: format!("{:.9e}", enclosure.midpoint_f64()),
            rhs: number_text(&target.c),
            explanation: format!(
                "every premise holds at these values and `{}` is enclosed in \
                 {shown} (exact rational intervals), outside {range}: the step fails",
                evaluated.expr
            ),
        });
    }
    o
}

/// The certified outcome of an evaluation within the target, with the
/// claim `TOL·|c| − |E − c| ≥ 0` the numeric layer re-evaluates at the
/// values.
fn certified(
    x: &Expr,
    evaluated: &Evaluated<'_>,
    target: Target,
    givens: &Givens<'_>,
    shown: &str,
    conditions: Vec<ConditionReport>,
) -> Outcome {
    let (expr, range) = (evaluated.expr, &target.words);
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Implies);
    o.orientation = Some(1);
    o.conditions = conditions;
    o.certificate = Some(Certificate {
        identity: format!(
            "{}`{expr}` at the premises' exact values is enclosed in {shown} (exact \
             rational intervals), within {range}",
            evaluated
                .via
                .map_or_else(String::new, |f| format!("({f}) gives `{x}` = `{expr}`; "))
        ),
        multiplier: SignFact {
            expression: "TOL·|c| − |X − c|".into(),
            sign: SignSet::NONNEG.relation().into(),
            because: Vec::new(),
        },
    });
    if target.approximate {
        o.notes.push(format!(
            "≈ to a relative {}: the value is {shown}",
            number_text(&target.tol)
        ));
    }
    let span = Span::default();
    let substituted = rename_expr(expr, &givens.value_exprs);
    let abs = |e: Expr| Expr {
        kind: ExprKind::Call(Spanned::new(Func::Abs, span), Box::new(e)),
        span,
    };
    let margin = claims::sub(
        &claims::number(target.slack, span),
        &abs(claims::sub(&substituted, &claims::number(target.c, span))),
    );
    o.claims = Some(Claims {
        facts: vec![Claim::Sign {
            expr: margin,
            signs: SignSet::NONNEG,
        }],
        implication: false,
    });
    o
}
