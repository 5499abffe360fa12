//! The stability analysis of every `scheme` of a derivation, end to end:
//! amplification matrix, characteristic polynomial, Jury conditions,
//! planned reductions, one generated derivation certified by the checker,
//! the comparison with the derivation's result, and MPFR evidence.

use super::chain;
use super::jury;
use super::linear::{amplification, LinearModel};
use super::numeric::{iterate, NumMatrix, Point as NumPoint};
use super::reduce::{plan, Plan, Reduced};
use super::report::*;
use crate::algebra::context::{Context, RatFun, VarKind};
use crate::algebra::poly::{Poly, Var};
use crate::algebra::series::{Expander, Point};
use crate::algebra::sign::SignSet;
use crate::algebra::text::ratfun_text;
use crate::check::{Finding, FindingKind, Options, Verdict};
use crate::syntax::ast::{Derivation, Justification, LimitPoint, Side};
use crate::syntax::scheme::SchemeDecl;
use rug::ops::Pow;
use rug::{Float, Rational};

/// Working precision of the numeric evidence, in bits.
pub const EVIDENCE_PRECISION: u32 = 256;
/// The relative distance from the bound at which the recurrence is iterated.
pub const EPSILON: (i64, i64) = (1, 1000);

/// One scheme, prepared before the checker runs.
struct Prepared<'s> {
    decl: &'s SchemeDecl,
    model: Result<LinearModel, String>,
    charpoly: String,
    cayley_hamilton: bool,
    /// (condition name, expression text, mode value, plan).
    plans: Vec<(String, String, Option<i64>, Plan)>,
    /// The conclusion the plans give, before certification; for a bound,
    /// the index of the binding plan.
    planned: Planned,
    /// (variable name, point, scheme leading term, result leading term,
    /// both as derivation text, and the exact limit ratio).
    leads: Vec<Lead>,
}

#[derive(Clone, Debug)]
enum Planned {
    Bound(usize, RatFun),
    Always,
    Never,
    Unproved(String),
}

struct Lead {
    variable: String,
    point: Point,
    scheme: String,
    result: String,
    ratio: RatioLimit,
}

enum RatioLimit {
    Zero,
    Infinite,
    Finite(RatFun),
    Unknown(String),
}

/// The name of the generated limit of the result at `x → point`.
fn result_limit_name(x: &str, point: Point) -> String {
    format!("result as {x} -> {}", point_word(point))
}

fn point_word(p: Point) -> &'static str {
    match p {
        Point::Zero => "0",
        Point::Infinity => "inf",
    }
}

fn approach(x: &str, p: Point) -> String {
    format!("{x} → {}", if p == Point::Zero { "0" } else { "∞" })
}

/// `c·x^e` as derivation text for the series term of exponent `k` in `t`.
fn term_text(cx: &Context, c: &RatFun, x: &str, point: Point, k: i32) -> String {
    let e = if point == Point::Zero { k } else { -k };
    let coefficient = format!("({})", ratfun_text(cx, c));
    match e {
        0 => coefficient,
        1 => format!("{coefficient}*{x}"),
        e if e > 0 => format!("{coefficient}*{x}^{e}"),
        -1 => format!("{coefficient}/{x}"),
        e => format!("{coefficient}/{x}^{}", -e),
    }
}

/// The result's expression in the derivation, if declared.
fn result_side(derivation: &Derivation) -> Option<(String, &crate::syntax::ast::Expr, &str)> {
    let r = derivation.result.as_ref()?;
    let step = derivation
        .steps
        .iter()
        .find(|s| s.id.value == r.step.value)?;
    let (side, e) = match r.side.value {
        Side::Lhs => ("lhs", &step.relation.lhs),
        Side::Rhs => ("rhs", &step.relation.rhs),
    };
    Some((
        format!("{side} of {}", r.step.value),
        e,
        step.id.value.as_str(),
    ))
}

/// The (variable, point) pairs of the limits the derivation declares for
/// its result, each once.
fn result_limits(derivation: &Derivation, step: &str) -> Vec<(String, Point)> {
    let mut out: Vec<(String, Point)> = Vec::new();
    for l in &derivation.limits {
        if l.step.value != step {
            continue;
        }
        let p = match l.point.value {
            LimitPoint::Zero => Point::Zero,
            LimitPoint::Infinity => Point::Infinity,
        };
        if !out.iter().any(|(v, q)| *v == l.variable.value && *q == p) {
            out.push((l.variable.value.clone(), p));
        }
    }
    out
}

fn lead_of(cx: &mut Context, r: &RatFun, x: Var, point: Point) -> Result<(i32, RatFun), String> {
    let mut ex = Expander::new(cx, x, point, 4);
    let s = ex.ratfun(r).map_err(|e| format!("{e:?}"))?;
    let v = s.valuation().ok_or("the expression vanishes")?;
    Ok((v, s.terms[&v].clone()))
}

fn prepare<'s>(derivation: &Derivation, decl: &'s SchemeDecl, index: usize) -> Prepared<'s> {
    let mut p = Prepared {
        decl,
        model: Err(String::new()),
        charpoly: String::new(),
        cayley_hamilton: false,
        plans: Vec::new(),
        planned: Planned::Unproved(String::new()),
        leads: Vec::new(),
    };
    let mut model = match amplification(derivation, decl) {
        Ok(m) => m,
        Err(e) => {
            p.model = Err(e.0.clone());
            p.planned = Planned::Unproved(e.0);
            return p;
        }
    };
    let too_large = || "the expressions grow too large to handle exactly".to_string();
    let c = model.g.characteristic_polynomial(&model.cx).and_then(|c| {
        c.iter()
            .map(|e| super::cancel::cancel(&model.cx, e, &model.factors))
            .collect::<Result<Vec<_>, _>>()
    });
    let Ok(c) = c else {
        p.planned = Planned::Unproved(too_large());
        p.model = Ok(model);
        return p;
    };
    p.cayley_hamilton = model.g.annihilated_by(&model.cx, &c).unwrap_or(false);
    p.charpoly = charpoly_text(&model.cx, &c);
    let conditions = match jury::conditions(&model.cx, &c) {
        Ok(Some(mut cs)) => {
            for cond in &mut cs {
                match super::cancel::cancel(&model.cx, &cond.expression, &model.factors) {
                    Ok(e) => cond.expression = e,
                    Err(_) => {
                        p.planned = Planned::Unproved(too_large());
                        p.model = Ok(model);
                        return p;
                    }
                }
            }
            cs
        }
        Ok(None) => {
            p.planned = Planned::Unproved(format!(
                "the characteristic polynomial has degree {}; the closed-disc conditions are \
                 reduced for degrees 1 and 2 only",
                c.len() - 1
            ));
            p.model = Ok(model);
            return p;
        }
        Err(_) => {
            p.planned = Planned::Unproved(too_large());
            p.model = Ok(model);
            return p;
        }
    };
    let x = model.bound;
    let x_name = decl.bound.value.clone();
    let mut k = 0;
    for cond in &conditions {
        // A stencil's condition must hold for every mode S in [0, 1]; one
        // linear in S holds on [0, 1] exactly when it holds at both ends.
        let cases: Vec<(Option<i64>, RatFun)> = match model.mode {
            None => vec![(None, cond.expression.clone())],
            Some(s) => {
                let e = &cond.expression;
                if e.den.contains(s) || e.num.degree_in(s) > 1 {
                    p.planned = Planned::Unproved(format!(
                        "condition {} is not linear in the mode variable {}, so its ends do \
                         not decide it",
                        cond.name,
                        decl.neighbours.as_ref().map_or("", |n| &n.mode.value)
                    ));
                    p.model = Ok(model);
                    return p;
                }
                (0..=1)
                    .map(|v| {
                        let num = e.num.substitute(s, &Poly::constant(Rational::from(v)));
                        (
                            Some(v),
                            RatFun {
                                num,
                                den: e.den.clone(),
                            },
                        )
                    })
                    .collect()
            }
        };
        for (mode, expression) in cases {
            k += 1;
            let name = match (mode, &decl.neighbours) {
                (Some(v), Some(n)) => format!("{} at {} = {v}", cond.name, n.mode.value),
                _ => cond.name.clone(),
            };
            let prefix = format!("s{}.c{k}", index + 1);
            let expression_text = ratfun_text(&model.cx, &expression);
            match plan(&mut model.cx, &expression, &name, x, &x_name, &prefix) {
                Ok(pl) => p.plans.push((name, expression_text, mode, pl)),
                Err(_) => {
                    p.planned = Planned::Unproved(too_large());
                    p.model = Ok(model);
                    return p;
                }
            }
        }
    }
    p.planned = combine(&model.cx, &p.plans);
    if let (Planned::Bound(_, beta), Some((_, expr, step))) = (&p.planned, result_side(derivation))
    {
        let beta = beta.clone();
        let result = {
            let mut l = crate::algebra::lower::Lowerer::new(&mut model.cx, &model.vars);
            l.lower(expr).ok()
        };
        if let Some(result) = result {
            for (var, point) in result_limits(derivation, step) {
                let Some(&v) = model.vars.get(&var) else {
                    continue;
                };
                let ls = lead_of(&mut model.cx, &beta, v, point);
                let lr = lead_of(&mut model.cx, &result, v, point);
                let (Ok((vs, cs)), Ok((vr, cr))) = (ls, lr) else {
                    continue;
                };
                let ratio = if (vs > vr) == (point == Point::Zero) && vs != vr {
                    // At 0 a higher valuation is smaller; at ∞ (t = 1/x) too.
                    RatioLimit::Zero
                } else if vs != vr {
                    RatioLimit::Infinite
                } else {
                    let cx = &mut model.cx;
                    match (|| {
                        let q = cx.div(&cs, &cr)?;
                        let q2 = cx.mul(&q, &q)?;
                        Ok::<_, crate::algebra::context::TooLarge>(q2)
                    })() {
                        Ok(q2) if cx.sign(&q2).within(SignSet::POS) => match cx.sqrt(&q2) {
                            Ok(q) => RatioLimit::Finite(q),
                            Err(_) => RatioLimit::Unknown(too_large()),
                        },
                        Ok(_) => RatioLimit::Unknown("the ratio's sign is not certified".into()),
                        Err(_) => RatioLimit::Unknown(too_large()),
                    }
                };
                p.leads.push(Lead {
                    scheme: term_text(&model.cx, &cs, &var, point, vs),
                    result: term_text(&model.cx, &cr, &var, point, vr),
                    variable: var,
                    point,
                    ratio,
                });
            }
        }
    }
    p.model = Ok(model);
    p
}

fn charpoly_text(cx: &Context, c: &[RatFun]) -> String {
    let n = c.len() - 1;
    let mut parts = Vec::new();
    for k in (0..=n).rev() {
        if c[k].is_zero() {
            continue;
        }
        let coefficient = ratfun_text(cx, &c[k]);
        let power = match k {
            0 => String::new(),
            1 => "lambda".to_string(),
            k => format!("lambda^{k}"),
        };
        parts.push(match (coefficient.as_str(), power.is_empty()) {
            (_, true) => format!("({coefficient})"),
            ("1", false) => power,
            _ => format!("({coefficient})*{power}"),
        });
    }
    parts.join(" + ")
}

fn combine(cx: &Context, plans: &[(String, String, Option<i64>, Plan)]) -> Planned {
    let mut bounds: Vec<(usize, &RatFun)> = Vec::new();
    for (i, (name, _, _, pl)) in plans.iter().enumerate() {
        match &pl.outcome {
            Reduced::Never => return Planned::Never,
            Reduced::Unproved(why) => return Planned::Unproved(format!("{name}: {why}")),
            Reduced::Always => {}
            Reduced::Upper { bound } => bounds.push((i, bound)),
        }
    }
    let Some(&(first, _)) = bounds.first() else {
        return Planned::Always;
    };
    // The binding bound: one certified ≤ every other.
    for &(i, bi) in &bounds {
        let smallest = bounds.iter().all(|&(j, bj)| {
            j == i
                || cx
                    .sub(bj, bi)
                    .is_ok_and(|d| cx.sign(&d).within(SignSet::NONNEG))
        });
        if smallest {
            return Planned::Bound(i, bi.clone());
        }
    }
    let _ = first;
    Planned::Unproved(
        "several conditions bound the step, and which is the smallest is not certified".into(),
    )
}

/// Analyse every scheme of `derivation`; `None` when it declares none.
pub fn analyse(derivation: &Derivation, options: &Options) -> Option<StabilityReport> {
    if derivation.schemes.is_empty() {
        return None;
    }
    let prepared: Vec<Prepared<'_>> = derivation
        .schemes
        .iter()
        .enumerate()
        .map(|(i, s)| prepare(derivation, s, i))
        .collect();
    // The generated derivation.
    let title = format!(
        "Stability of the schemes of: {}",
        derivation
            .title
            .as_ref()
            .map_or("the derivation", |t| t.value.as_str())
    );
    let mut text = chain::preamble(derivation, &title);
    let result = result_side(derivation);
    if let Some((_, _, step)) = &result {
        if let Some(s) = derivation.steps.iter().find(|s| s.id.value == *step) {
            text.push_str(&format!(
                "\nstep result \"the derivation's result ({})\"\n    {}\n    given \"certified in the derivation\"\n",
                s.id.value, s.relation
            ));
        }
    }
    for p in &prepared {
        text.push_str(&format!(
            "\n# scheme \"{}\"\n",
            p.decl.name.value.replace('\n', " ")
        ));
        for (_, _, _, pl) in &p.plans {
            for s in &pl.steps {
                text.push_str(&format!(
                    "step {} \"{}\"\n    {}\n    {}\n",
                    s.id, s.title, s.relation, s.justification
                ));
            }
        }
    }
    let side_word = match derivation.result.as_ref().map(|r| r.side.value) {
        Some(Side::Lhs) => "lhs",
        _ => "rhs",
    };
    // The result's leading terms are declared once per limit point (every
    // scheme compares with the same ones), the schemes' once each; one term
    // of each expansion is enough (`order 1`).
    let mut result_limits: Vec<(String, Point)> = Vec::new();
    for (i, p) in prepared.iter().enumerate() {
        if let Planned::Bound(k, _) = &p.planned {
            let last = &p.plans[*k]
                .3
                .steps
                .last()
                .map(|s| s.id.clone())
                .unwrap_or_default();
            for (j, lead) in p.leads.iter().enumerate() {
                let pw = point_word(lead.point);
                text.push_str(&format!(
                    "limit \"s{}.l{j}\" rhs of {last} as {} -> {pw}: {} order 1\n",
                    i + 1,
                    lead.variable,
                    lead.scheme
                ));
                let key = (lead.variable.clone(), lead.point);
                if !result_limits.contains(&key) {
                    text.push_str(&format!(
                        "limit \"{}\" {side_word} of result as {} -> {pw}: {} order 1\n",
                        result_limit_name(&lead.variable, lead.point),
                        lead.variable,
                        lead.result
                    ));
                    result_limits.push(key);
                }
            }
        }
    }
    let checked = chain::certify(
        &text,
        &Options {
            findings: false,
            ..options.clone()
        },
    );
    let mut report = StabilityReport {
        schemes: Vec::new(),
        findings: Vec::new(),
        derivation: text,
        accuracy: None,
    };
    for (i, p) in prepared.into_iter().enumerate() {
        let scheme = assemble(derivation, p, i, &checked, &mut report.findings);
        report.schemes.push(scheme);
    }
    report.accuracy = report
        .schemes
        .first()
        .and_then(|s| accuracy_sentence(derivation, s));
    Some(report)
}

fn assemble(
    derivation: &Derivation,
    p: Prepared<'_>,
    index: usize,
    checked: &Result<crate::check::Report, String>,
    findings: &mut Vec<Finding>,
) -> SchemeReport {
    let decl = p.decl;
    let mut out = SchemeReport {
        name: decl.name.value.clone(),
        variable: decl.bound.value.clone(),
        state: decl.state.iter().map(|s| s.old.value.clone()).collect(),
        matrix: Vec::new(),
        characteristic_polynomial: p.charpoly.clone(),
        cayley_hamilton: p.cayley_hamilton,
        conditions: Vec::new(),
        conclusion: Conclusion::Unproved,
        bound: None,
        certified: false,
        reason: None,
        notes: Vec::new(),
        steps: Vec::new(),
        comparison: None,
        evidence: None,
        sampler: None,
    };
    let model = match p.model {
        Ok(m) => m,
        Err(e) => {
            out.reason = Some(e);
            return out;
        }
    };
    let n = model.g.rows;
    out.matrix = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| ratfun_text(&model.cx, model.g.at(i, j)))
                .collect()
        })
        .collect();
    let report = match checked {
        Ok(r) => r,
        Err(e) => {
            out.reason = Some(format!("the generated derivation does not parse: {e}"));
            return out;
        }
    };
    let verdict_of = |id: &str| report.steps.iter().find(|s| s.id == id);
    let mut all_certified = true;
    for (name, expression, _, pl) in &p.plans {
        let ids: Vec<String> = pl.steps.iter().map(|s| s.id.clone()).collect();
        let mut certified = true;
        let mut reason = None;
        for id in &ids {
            if let Some(s) = verdict_of(id) {
                out.steps.push(s.clone());
                if !matches!(s.verdict, Verdict::Certified | Verdict::Given) {
                    certified = false;
                    reason.get_or_insert_with(|| {
                        format!(
                            "step {id} is {}: {}",
                            s.verdict,
                            s.reason.clone().unwrap_or_default()
                        )
                    });
                }
                if s.dimension.consistent {
                    continue;
                }
                certified = false;
                reason.get_or_insert_with(|| format!("step {id}: dimensions disagree"));
            } else {
                certified = false;
            }
        }
        let (outcome, bound) = match &pl.outcome {
            Reduced::Always => ("always", None),
            Reduced::Never => ("never", None),
            Reduced::Upper { bound } => ("bound", Some(ratfun_text(&model.cx, bound))),
            Reduced::Unproved(why) => {
                certified = false;
                reason.get_or_insert_with(|| why.clone());
                ("unproved", None)
            }
        };
        all_certified &= certified;
        out.conditions.push(ConditionOutcome {
            name: name.clone(),
            expression: expression.clone(),
            outcome: outcome.to_string(),
            bound,
            steps: ids,
            certified,
            reason,
        });
    }
    let x = decl.bound.value.clone();
    if let Some(nb) = &decl.neighbours {
        out.notes.push(format!(
            "the Fourier symbol: {l} + {r} = (2 − 4·{s})·{u} for the mode e^(ijθ), {s} = \
             sin²(θ/2); every condition is linear in {s} (checked), so it holds for every {s} \
             in [0, 1] exactly when it holds at {s} = 0 and {s} = 1",
            l = nb.left.value,
            r = nb.right.value,
            s = nb.mode.value,
            u = nb.of.value
        ));
    }
    match &p.planned {
        Planned::Unproved(why) => {
            out.reason = Some(why.clone());
        }
        Planned::Always | Planned::Never | Planned::Bound(..)
            if !all_certified || !p.cayley_hamilton =>
        {
            out.reason = Some(if p.cayley_hamilton {
                out.conditions
                    .iter()
                    .find_map(|c| c.reason.clone())
                    .unwrap_or_else(|| "a step of the chain is not certified".into())
            } else {
                "the characteristic polynomial was not confirmed by Cayley–Hamilton".into()
            });
        }
        Planned::Always => {
            out.conclusion = Conclusion::StableForAll;
            out.certified = true;
        }
        Planned::Never => {
            out.conclusion = Conclusion::UnstableForAll;
            out.certified = true;
        }
        Planned::Bound(_, beta) => {
            out.conclusion = Conclusion::Bounded;
            out.certified = true;
            out.bound = Some(format!("{x} <= {}", ratfun_text(&model.cx, beta)));
            out.notes.extend(vanishing(&model, beta, derivation, &x));
        }
    }
    if let Planned::Bound(k, beta) = &p.planned {
        let mode_value = p.plans[*k].2;
        out.comparison = comparison(
            derivation, &model, decl, beta, &p.leads, index, report, mode_value,
        );
        out.evidence = evidence(&model, decl, beta, mode_value);
        out.sampler = sampler(derivation, &model, decl, beta, mode_value).map(Box::new);
        if let Some(c) = &out.comparison {
            if out.certified {
                if let Some(f) = finding(&out.name, c, out.bound.as_deref().unwrap_or_default()) {
                    findings.push(f);
                }
            }
        }
    }
    out
}

/// Remarks on a bound that is only `≥ 0`: which symbol at zero makes it
/// vanish (so no step is stable there).
fn vanishing(model: &LinearModel, beta: &RatFun, derivation: &Derivation, x: &str) -> Vec<String> {
    let cx = &model.cx;
    if cx.sign(beta).within(SignSet::POS) {
        return Vec::new();
    }
    let mut cx = cx.clone();
    let mut out = Vec::new();
    for s in &derivation.symbols {
        let Some(&v) = model.vars.get(&s.name.value) else {
            continue;
        };
        if cx.symbol_sign(v) != SignSet::NONNEG {
            continue;
        }
        cx.set_symbol_sign(v, SignSet::POS);
        if cx.sign(beta).within(SignSet::POS) {
            out.push(format!(
                "the bound is certified positive for {} > 0 only: at {} = 0 it is 0, and no {x} \
                 > 0 is stable",
                s.name.value, s.name.value
            ));
        }
        cx.set_symbol_sign(v, SignSet::NONNEG);
    }
    out
}

fn at_point(
    model: &LinearModel,
    decl: &SchemeDecl,
    mode_value: Option<i64>,
) -> Vec<(Var, Rational)> {
    let mut exact: Vec<(Var, Rational)> = decl
        .at
        .iter()
        .filter_map(|(n, q)| model.vars.get(&n.value).map(|v| (*v, q.value.clone())))
        .collect();
    if let (Some(s), Some(v)) = (model.mode, mode_value) {
        exact.push((s, Rational::from(v)));
    }
    exact
}

#[allow(clippy::too_many_arguments)]
fn comparison(
    derivation: &Derivation,
    model: &LinearModel,
    decl: &SchemeDecl,
    beta: &RatFun,
    leads: &[Lead],
    index: usize,
    report: &crate::check::Report,
    mode_value: Option<i64>,
) -> Option<Comparison> {
    let (of, expr, _) = result_side(derivation)?;
    let mut cx = model.cx.clone();
    let result = {
        let mut l = crate::algebra::lower::Lowerer::new(&mut cx, &model.vars);
        l.lower(expr).ok()?
    };
    let exact = at_point(model, decl, mode_value);
    let at = NumPoint::new(128, &exact);
    let mut limits = Vec::new();
    for (j, lead) in leads.iter().enumerate() {
        let checked: Vec<_> = report
            .limits
            .iter()
            .filter(|l| {
                l.name == format!("s{}.l{j}", index + 1)
                    || l.name == result_limit_name(&lead.variable, lead.point)
            })
            .cloned()
            .collect();
        let certified = checked.len() == 2 && checked.iter().all(|l| l.certified);
        let (ratio, coincide_when, ratio_at_point) = match &lead.ratio {
            RatioLimit::Zero => ("0".to_string(), None, Some(0.0)),
            RatioLimit::Infinite => ("inf".to_string(), None, Some(f64::INFINITY)),
            RatioLimit::Finite(q) => (
                ratfun_text(&cx, q),
                coincide(&cx, q),
                at.ratfun(&cx, q).map(|f| f.to_f64()),
            ),
            RatioLimit::Unknown(why) => (format!("unknown: {why}"), None, None),
        };
        let result_over_scheme = match &lead.ratio {
            RatioLimit::Finite(q) if !q.is_zero() => cx
                .div(&RatFun::constant(Rational::from(1)), q)
                .ok()
                .map(|w| ratfun_text(&cx, &w)),
            _ => None,
        };
        let result_is = ratio_at_point.map(|r| {
            if r > 1.0 {
                "stricter".to_string()
            } else if r < 1.0 {
                "looser".to_string()
            } else {
                "equal".to_string()
            }
        });
        limits.push(LimitComparison {
            approach: approach(&lead.variable, lead.point),
            scheme_leading: lead.scheme.clone(),
            result_leading: lead.result.clone(),
            certified,
            ratio,
            coincide_when,
            result_over_scheme,
            ratio_at_point,
            result_is,
            checked,
        });
    }
    // The table, across the first limit variable.
    let mut table = Vec::new();
    if let Some(lead) = leads.first() {
        if let Some(&v) = model.vars.get(&lead.variable) {
            let base = exact
                .iter()
                .find(|(w, _)| *w == v)
                .map(|(_, q)| q.clone())
                .filter(|q| *q != 0)
                .unwrap_or_else(|| Rational::from(1));
            let z = z_of(&mut cx, &result);
            for k in -3i32..=7 {
                let value = if k >= 0 {
                    base.clone() * Rational::from(rug::Integer::from(10).pow(k.unsigned_abs()))
                } else {
                    base.clone() / Rational::from(rug::Integer::from(10).pow(k.unsigned_abs()))
                };
                let mut pt = NumPoint::new(128, &exact);
                pt.values.insert(v, Float::with_val(128, &value));
                let (Some(s), Some(r)) = (pt.ratfun(&cx, beta), pt.ratfun(&cx, &result)) else {
                    continue;
                };
                let zv = z.as_ref().and_then(|(a, rr)| {
                    let a = pt.ratfun(&cx, a)?;
                    let rr = pt.ratfun(&cx, rr)?;
                    (rr > 0).then(|| (a / rr.sqrt()).to_f64())
                });
                let (s, r) = (s.to_f64(), r.to_f64());
                table.push(RatioRow {
                    at: format!("{:.3e}", value.to_f64()),
                    z: zv,
                    scheme: s,
                    result: r,
                    ratio: s / r,
                });
            }
        }
    }
    Some(Comparison {
        result: of,
        result_expression: expr.to_string(),
        limits,
        table,
    })
}

/// `(α, r)` when `result = α + √(α² + r)`, so that `Z = α/√r`
/// (`b/(2√c)` for the note's (1.9)).
fn z_of(cx: &mut Context, result: &RatFun) -> Option<(RatFun, RatFun)> {
    let atoms: Vec<Var> = result
        .num
        .vars()
        .into_iter()
        .filter(|v| matches!(cx.kind(*v), VarKind::Sqrt { .. }))
        .collect();
    let [s] = atoms.as_slice() else { return None };
    let s = *s;
    if result.num.degree_in(s) != 1 || result.den.contains(s) {
        return None;
    }
    let VarKind::Sqrt { radicand } = cx.kind(s).clone() else {
        return None;
    };
    let parts = result.num.coefficients_in(s);
    let alpha = cx
        .div(
            &RatFun::poly(parts[0].clone()),
            &RatFun::poly(result.den.clone()),
        )
        .ok()?;
    let w = cx
        .div(
            &RatFun::poly(parts[1].clone()),
            &RatFun::poly(result.den.clone()),
        )
        .ok()?;
    let w2x = cx
        .mul(&cx.mul(&w, &w).ok()?, &RatFun::poly(radicand))
        .ok()?;
    let r = cx.sub(&w2x, &cx.mul(&alpha, &alpha).ok()?).ok()?;
    Some((alpha, r))
}

/// `SYMBOL = VALUE` where the exact limit ratio `q` equals 1, when `q² − 1`
/// has a numerator linear in one symbol.
fn coincide(cx: &Context, q: &RatFun) -> Option<String> {
    let one = RatFun::constant(Rational::from(1));
    let has_atom = |r: &RatFun| {
        r.num
            .vars()
            .iter()
            .chain(r.den.vars().iter())
            .any(|v| !matches!(cx.kind(*v), VarKind::Symbol { .. }))
    };
    // q = 1 itself when q is rational; q² = 1 (q > 0) when it has roots.
    let d = if has_atom(q) {
        cx.sub(&cx.mul(q, q).ok()?, &one).ok()?
    } else {
        cx.sub(q, &one).ok()?
    };
    if d.is_zero() {
        return Some("always (the ratio is 1)".into());
    }
    let vars = d.num.vars();
    let [v] = vars.as_slice() else { return None };
    if !matches!(cx.kind(*v), VarKind::Symbol { .. }) || d.num.degree_in(*v) != 1 {
        return None;
    }
    let c = d.num.coefficients_in(*v);
    let value = c[0].as_constant()? / c[1].as_constant()?;
    let value = -value;
    let VarKind::Symbol { name } = cx.kind(*v) else {
        return None;
    };
    Some(format!("{name} = {value}"))
}

fn evidence(
    model: &LinearModel,
    decl: &SchemeDecl,
    beta: &RatFun,
    mode_value: Option<i64>,
) -> Option<Evidence> {
    let prec = EVIDENCE_PRECISION;
    let exact = at_point(model, decl, mode_value);
    let base = NumPoint::new(prec, &exact);
    let bound = base.ratfun(&model.cx, beta)?;
    if bound <= 0 {
        return None;
    }
    let at = |factor: &Float| {
        let mut p = NumPoint::new(prec, &exact);
        p.values
            .insert(model.bound, Float::with_val(prec, &bound * factor));
        NumMatrix::eval(&model.cx, &model.g, &p)
    };
    let one = Float::with_val(prec, 1);
    let g = at(&one)?;
    let rho = g.spectral_radius()?;
    let deviation = Float::with_val(prec, &rho - 1u32).abs();
    let tolerance = Float::with_val(prec, Float::i_exp(1, 20 - prec as i32));
    let eps = Float::with_val(prec, Rational::from(EPSILON));
    let mut iterations = Vec::new();
    let mut agrees = deviation <= tolerance;
    for (label, factor) in [
        ("1 - 1e-3", Float::with_val(prec, &one - &eps)),
        ("1 + 1e-3", Float::with_val(prec, &one + &eps)),
    ] {
        let g = at(&factor)?;
        let it = iterate(&g);
        let rho = g.spectral_radius()?;
        let excess = Float::with_val(prec, &rho - 1u32);
        agrees &= if label.starts_with("1 - ") {
            excess <= tolerance
        } else {
            excess > tolerance
        };
        iterations.push(IterationRow {
            factor: label.to_string(),
            value: format!("{:.6e}", Float::with_val(prec, &bound * &factor).to_f64()),
            log2_steps: it.log2_steps,
            growth: format!("{:.3e}", it.growth.to_f64()),
            spectral_radius: sci(&rho, 20),
            behaviour: if it.growth < 1 { "decays" } else { "grows" }.to_string(),
        });
    }
    Some(Evidence {
        point: exact
            .iter()
            .map(|(v, q)| {
                let name = match model.cx.kind(*v) {
                    VarKind::Symbol { name } => name.clone(),
                    _ => String::new(),
                };
                (name, q.to_string())
            })
            .collect(),
        precision: prec,
        bound: sci(&bound, 20),
        spectral_radius_at_bound: sci(&rho, 30),
        deviation: format!("{:.3e}", deviation.to_f64()),
        radius_is_one: deviation <= tolerance,
        iterations,
        agrees,
    })
}

fn sci(f: &Float, digits: usize) -> String {
    f.to_string_radix(10, Some(digits))
}

fn finding(name: &str, c: &Comparison, bound: &str) -> Option<Finding> {
    let mut parts = Vec::new();
    for l in &c.limits {
        if !l.certified {
            continue;
        }
        let how = match (l.ratio.as_str(), l.ratio_at_point) {
            ("0", _) => format!(
                "the stability bound vanishes faster than the result ({} against {}): the \
                 result is looser without bound and admits unstable steps",
                l.scheme_leading, l.result_leading
            ),
            ("inf", _) => format!(
                "the stability bound grows faster than the result ({} against {}): the \
                 result is stricter without bound",
                l.scheme_leading, l.result_leading
            ),
            (ratio, Some(r)) => {
                let at = match r.partial_cmp(&1.0) {
                    Some(std::cmp::Ordering::Greater) => {
                        format!("at the scheme's point the result is stricter by a factor {r:.3}")
                    }
                    Some(std::cmp::Ordering::Less) => format!(
                        "at the scheme's point the result is looser by a factor {:.3} (it admits \
                         unstable steps)",
                        1.0 / r
                    ),
                    _ => "at the scheme's point they coincide".to_string(),
                };
                let when = l
                    .coincide_when
                    .as_ref()
                    .map_or(String::new(), |w| format!(", equal for {w}"));
                format!("stability bound / result → {ratio}{when}; {at}")
            }
            (ratio, None) => format!("stability bound / result → {ratio}"),
        };
        parts.push(format!("as {}: {how}", l.approach));
    }
    if parts.is_empty() {
        return None;
    }
    Some(Finding {
        kind: FindingKind::Stability,
        subject: format!("{} against scheme \"{name}\"", c.result),
        message: format!(
            "the certified stability limit of the scheme is {bound}; {}",
            parts.join("; ")
        ),
        steps: Vec::new(),
    })
}

/// The exact objects of a bounded scheme, for evaluation elsewhere.
fn sampler(
    derivation: &Derivation,
    model: &LinearModel,
    decl: &SchemeDecl,
    beta: &RatFun,
    mode_value: Option<i64>,
) -> Option<super::sampler::Sampler> {
    let mut cx = model.cx.clone();
    let result = result_side(derivation).and_then(|(_, expr, _)| {
        let mut l = crate::algebra::lower::Lowerer::new(&mut cx, &model.vars);
        l.lower(expr).ok()
    });
    let z = result.as_ref().and_then(|r| z_of(&mut cx, r));
    Some(super::sampler::Sampler::new(
        cx,
        model.vars.clone(),
        model.g.clone(),
        model.bound,
        beta.clone(),
        result,
        z,
        at_point(model, decl, mode_value),
    ))
}

/// One sentence on what the accuracy requirement behind the result means
/// against `scheme`'s stability limit, from its certified limit
/// comparison: the exact limit of (result)/(scheme bound) in each limit,
/// and where the two coincide. The requirement is the given step that
/// introduces the symbol the coincidence is solved for (the note's (1.6)
/// and its `A`); without one the sentence speaks of the result alone.
fn accuracy_sentence(derivation: &Derivation, scheme: &SchemeReport) -> Option<String> {
    let c = scheme.comparison.as_ref()?;
    if !scheme.certified {
        return None;
    }
    let limits: Vec<&LimitComparison> = c.limits.iter().filter(|l| l.certified).collect();
    if limits.is_empty() {
        return None;
    }
    let result = c.result.rsplit(' ').next().unwrap_or(&c.result).to_string();
    let mut parts = Vec::new();
    let mut at_point = Vec::new();
    let mut coincide = Vec::new();
    for l in &limits {
        let what = if parts.is_empty() {
            format!(
                "the certified stability limit of scheme \"{}\"",
                scheme.name
            )
        } else {
            "it".to_string()
        };
        let how = match (l.ratio.as_str(), &l.result_over_scheme) {
            ("0", _) => format!("above {what} by a factor without bound"),
            ("inf", _) => format!("below {what} by a factor without bound"),
            (_, Some(w)) => {
                if let Some(r) = l.ratio_at_point.filter(|r| *r > 0.0) {
                    at_point.push(format!("{:.3}", 1.0 / r));
                }
                if let Some(when) = &l.coincide_when {
                    coincide.push(format!("{when} ({})", l.approach));
                }
                format!("{w} times {what}")
            }
            _ => continue,
        };
        parts.push(format!("{how} as {}", l.approach));
    }
    if parts.is_empty() {
        return None;
    }
    // The symbol the coincidence is solved for names the requirement.
    let symbol = limits.iter().find_map(|l| {
        l.coincide_when
            .as_ref()?
            .split(" = ")
            .next()
            .map(str::to_string)
    });
    let requirement = symbol.as_ref().and_then(|name| {
        derivation.steps.iter().find(|s| {
            matches!(s.justification, Justification::Given { .. })
                && s.relation
                    .to_string()
                    .split(|ch: char| !ch.is_alphanumeric() && ch != '_')
                    .any(|w| w == name)
        })
    });
    let mut sentence = match requirement {
        Some(s) => format!(
            "With the accuracy requirement ({}), {}, ({result}) is ",
            s.id.value, s.relation
        ),
        None => format!("({result}) is "),
    };
    sentence.push_str(&parts.join(" and "));
    if !at_point.is_empty() {
        sentence.push_str(&format!(
            " ({} at the scheme's point)",
            at_point.join(" and ")
        ));
    }
    if !coincide.is_empty() {
        sentence.push_str(&format!(
            "; the two coincide only at {}",
            coincide.join(" and ")
        ));
    }
    sentence.push('.');
    Some(sentence)
}
