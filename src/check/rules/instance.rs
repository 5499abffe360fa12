//! `instance of STEP with x -> e, …`: a law applied with its symbols renamed.
//!
//! The premise `P(x, y)` is read as a **law in the renamed symbols**: it
//! holds for every admissible value of each renamed `x` (its declared
//! domain), the other symbols fixed. From `∀x ∈ D. P(x, y)` follows `P(e, y)`
//! for any `e` certified to lie in `D`, so the step is certified when
//!
//! - each `e` lies in the domain of its `x`: its sign certified within
//!   the declared sign (`m > 0` needs `m₁ > 0` certified), and an integer
//!   expression (integer symbols and numbers under `+ − ·` and natural
//!   powers) when `x` is an integer;
//! - each `e` has the dimension of its `x`, so the instance is the same
//!   physical law;
//! - no renamed symbol appears in an `assume` fact (the law would only be
//!   known where that fact holds of `x`, which says nothing of `e`);
//! - no `e` mentions a symbol of the premise that keeps its meaning (that
//!   is, one not renamed itself): such a rename would capture it, tying
//!   the new quantity to one the law treats as independent of `x`;
//! - in the frame of [`super::super::step`], the step's normal form is
//!   `d_S = m · d_P[x ↦ e]` with the substitution applied to every `x` at
//!   once, `m` certified positive for an inequality (any certified
//!   multiple for an equation).
//!
//! The instance says less than the law, so the step is one-way (⇒). The
//! premise must be a law: a `given` step or one certified from such steps
//! and identities; the check of the whole derivation refuses an instance
//! of a premise that is not certified ([`refuse_unproved_laws`]). The
//! counterexample search looks for a point where the instance `P[x ↦ e]`
//! holds and the step does not.

use super::{certificate, failed_to_lower, kind_follows, lower, not_certified, quotient, text};
use crate::algebra::context::RatFun;
use crate::algebra::dimension::dimension_of;
use crate::algebra::lower::LowerError;
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Implication, StepReport, Verdict};
use crate::check::setup::{normal_with, Kind, Normal, Setup};
use crate::check::step::{condition_reports, Outcome};
use crate::syntax::ast::{Expr, ExprKind, Relation, Renaming, Step};
use std::collections::HashMap;

/// `e` with every symbol named in `map` replaced by its value at once.
pub fn rename_expr(e: &Expr, map: &HashMap<&str, &Expr>) -> Expr {
    let b = |x: &Expr| Box::new(rename_expr(x, map));
    let kind = match &e.kind {
        ExprKind::Symbol(s) => match map.get(s.as_str()) {
            Some(v) => return (*v).clone(),
            None => ExprKind::Symbol(s.clone()),
        },
        ExprKind::Number(q) => ExprKind::Number(q.clone()),
        ExprKind::Neg(a) => ExprKind::Neg(b(a)),
        ExprKind::Add(x, y) => ExprKind::Add(b(x), b(y)),
        ExprKind::Sub(x, y) => ExprKind::Sub(b(x), b(y)),
        ExprKind::Mul(x, y) => ExprKind::Mul(b(x), b(y)),
        ExprKind::Div(x, y) => ExprKind::Div(b(x), b(y)),
        ExprKind::Pow(x, n) => ExprKind::Pow(b(x), n.clone()),
        ExprKind::Call(f, x) => ExprKind::Call(f.clone(), b(x)),
    };
    Expr { kind, span: e.span }
}

/// `r` with the renamings applied to both sides.
pub fn rename_relation(r: &Relation, renamings: &[Renaming]) -> Relation {
    let map: HashMap<&str, &Expr> = renamings
        .iter()
        .map(|x| (x.symbol.value.as_str(), &x.value))
        .collect();
    Relation {
        lhs: rename_expr(&r.lhs, &map),
        op: r.op.clone(),
        rhs: rename_expr(&r.rhs, &map),
        span: r.span,
        unit: r.unit.clone(),
    }
}

/// Whether `e` takes integer values wherever its symbols do: integer
/// symbols and integers combined by `+`, `−`, `·` and natural powers.
fn is_integer_expr(setup: &Setup<'_>, e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Number(q) => q.denom() == &1,
        ExprKind::Symbol(s) => setup
            .derivation
            .symbols
            .iter()
            .any(|d| &d.name.value == s && d.domain.value.integer && d.constant.is_none()),
        ExprKind::Neg(a) => is_integer_expr(setup, a),
        ExprKind::Add(a, b) | ExprKind::Sub(a, b) | ExprKind::Mul(a, b) => {
            is_integer_expr(setup, a) && is_integer_expr(setup, b)
        }
        ExprKind::Pow(a, n) => n.value >= 0 && is_integer_expr(setup, a),
        ExprKind::Div(..) | ExprKind::Call(..) => false,
    }
}

/// Why the renamings cannot give an instance at all, before any algebra.
fn refusal(setup: &Setup<'_>, law: &Step, renamings: &[Renaming]) -> Option<String> {
    let mut law_symbols = Vec::new();
    law.relation.collect_symbols(&mut law_symbols);
    let renamed: Vec<&str> = renamings.iter().map(|r| r.symbol.value.as_str()).collect();
    let datum = |a: &Expr, b: &Expr| {
        let mut names = Vec::new();
        b.collect_symbols(&mut names);
        matches!(a.kind, ExprKind::Symbol(_)) && names.is_empty()
    };
    let rel = &law.relation;
    if datum(&rel.lhs, &rel.rhs) || datum(&rel.rhs, &rel.lhs) {
        return Some(format!(
            "({}) gives a symbol a value, `{rel}`: a datum is no law, and holds for no other \
             value of its symbol",
            law.id.value
        ));
    }
    for (i, r) in renamings.iter().enumerate() {
        let x = r.symbol.value.as_str();
        if renamed[..i].contains(&x) {
            return Some(format!(
                "`{x}` is renamed twice: each symbol of the law is replaced once"
            ));
        }
        if !law_symbols.iter().any(|s| s == x) {
            return Some(format!(
                "`{x}` does not occur in ({}), so there is nothing to rename: name a symbol \
                 of the law",
                law.id.value
            ));
        }
        let decl = setup.derivation.symbols.iter().find(|d| d.name.value == x);
        if decl.is_some_and(|d| d.constant.is_some()) {
            return Some(format!(
                "`{x}` is a constant, not a variable of the law: it cannot be renamed"
            ));
        }
        if let Some(a) = setup.derivation.assumptions.iter().find(|a| {
            let mut names = Vec::new();
            a.relation.collect_symbols(&mut names);
            names.iter().any(|n| n == x)
        }) {
            return Some(format!(
                "the assumption \"{}\" constrains `{x}`, so ({}) is known only where it holds \
                 of `{x}`, which says nothing of `{}`: an instance cannot carry it over",
                a.name.value, law.id.value, r.value
            ));
        }
        let mut used = Vec::new();
        r.value.collect_symbols(&mut used);
        if let Some(captured) = used
            .iter()
            .find(|u| law_symbols.contains(u) && !renamed.contains(&u.as_str()))
        {
            return Some(format!(
                "`{x} -> {}` would capture `{captured}`: `{captured}` occurs in ({}) with its \
                 own meaning, which the law treats as independent of `{x}`; rename \
                 `{captured}` too, or replace `{x}` by a fresh symbol",
                r.value, law.id.value
            ));
        }
        match (
            dimension_of(&r.symbol_expr(), &setup.dims),
            dimension_of(&r.value, &setup.dims),
        ) {
            (Ok(a), Ok(b)) if a != b => {
                return Some(format!(
                    "`{x}` has dimension {a} but `{}` has dimension {b}: an instance replaces a \
                     quantity by one of the same dimension",
                    r.value
                ))
            }
            (_, Err(m)) => {
                return Some(format!(
                    "`{}` mixes dimensions ({}), so it cannot replace `{x}`",
                    r.value, m.what
                ))
            }
            _ => {}
        }
        if decl.is_some_and(|d| d.domain.value.integer) && !is_integer_expr(setup, &r.value) {
            return Some(format!(
                "`{x}` is an integer, and `{}` is not certified to be one (only integer symbols \
                 and integers under `+`, `-`, `*` and natural powers are)",
                r.value
            ));
        }
    }
    None
}

impl Renaming {
    /// The renamed symbol as an expression.
    fn symbol_expr(&self) -> Expr {
        Expr {
            kind: ExprKind::Symbol(self.symbol.value.clone()),
            span: self.symbol.span,
        }
    }
}

/// The renamings in words: `m → m_1, a → a_1`.
pub fn words(renamings: &[Renaming]) -> String {
    renamings
        .iter()
        .map(|r| format!("{} → {}", r.symbol.value, r.value))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Check an `instance` step.
pub fn check(setup: &mut Setup<'_>, step: &Step, law: &Step, renamings: &[Renaming]) -> Outcome {
    let mut conditions = Vec::new();
    let renamed_relation = rename_relation(&law.relation, renamings);
    let lowered = (|| {
        let mut values = Vec::new();
        for r in renamings {
            values.push(lower(setup, &r.value, &mut conditions)?);
        }
        let mut l = setup.lowerer();
        for (r, v) in renamings.iter().zip(&values) {
            l.set_override(&r.symbol.value, v.clone());
        }
        let instance = normal_with(&mut l, &law.relation)?;
        conditions.extend(l.take_conditions());
        let conclusion = super::normal(setup, &step.relation, &mut conditions)?;
        Ok::<_, LowerError>((values, instance, conclusion))
    })();
    let (values, instance, conclusion) = match lowered {
        Ok(v) => v,
        Err(e) => return failed_to_lower(e),
    };
    let searched = std::slice::from_ref(&instance);
    if let Some(reason) = refusal(setup, law, renamings) {
        return not_certified(
            setup,
            step,
            searched,
            Some(&conclusion),
            &conditions,
            reason,
        );
    }
    // Each replacement in its symbol's domain.
    let mut facts = Vec::new();
    let mut domain_words = Vec::new();
    for (r, v) in renamings.iter().zip(&values) {
        let Some(&var) = setup.vars.get(&r.symbol.value) else {
            return Outcome::unproved(format!("unknown symbol `{}`", r.symbol.value));
        };
        match replacement_domain(setup, r, var, v) {
            Ok(Some((words, fact))) => {
                domain_words.push(words);
                facts.push(fact);
            }
            Ok(None) => {}
            Err(reason) => {
                return not_certified(
                    setup,
                    step,
                    searched,
                    Some(&conclusion),
                    &conditions,
                    reason,
                )
            }
        }
    }
    let multiple = quotient(setup, &conclusion.d, &instance.d);
    let failure = instance_failure(setup, (law, renamings), (&instance, &conclusion), &multiple);
    if let Some(reason) = failure {
        return not_certified(
            setup,
            step,
            searched,
            Some(&conclusion),
            &conditions,
            reason,
        );
    }
    let Some((m, sign)) = multiple else {
        unreachable!("checked above")
    };
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Implies);
    o.orientation = Some(1);
    o.conditions = condition_reports(setup, &conditions);
    o.certificate = Some(certificate(
        setup,
        format!(
            "(step) = m · ({})[{}], both as lhs − rhs ⋈ 0, every symbol replaced at once",
            law.id.value,
            words(renamings)
        ),
        &m,
        sign,
    ));
    o.notes.push(instance_note(law, renamings, &domain_words));
    if matches!(sign, SignSet::POS | SignSet::NEG) {
        facts.push(Claim::RatioSign {
            num: claims::difference(&step.relation),
            den: claims::difference(&renamed_relation),
            signs: sign,
        });
    }
    // The step does not follow from the law at the same point (only from
    // its instance), so the cross-check tests the facts alone.
    o.claims = Some(Claims {
        facts,
        implication: false,
    });
    o
}

/// Whether the replacement `v` of `r`'s symbol `var` lies in the symbol's
/// domain: when the domain is not everything, the words that certify it
/// and the claim the numeric layer re-tests; why not, otherwise.
fn replacement_domain(
    setup: &Setup<'_>,
    r: &Renaming,
    var: Var,
    v: &RatFun,
) -> Result<Option<(String, Claim)>, String> {
    let domain = setup.cx.var_sign(var);
    let sign = setup.cx.sign(v);
    if !sign.within(domain) {
        return Err(format!(
            "`{}` is {} in its domain, but `{}` is {sign} under the assumptions: the law \
             holds for every {} {}, and the replacement is not certified to be one",
            r.symbol.value,
            domain.relation(),
            r.value,
            r.symbol.value,
            domain.relation()
        ));
    }
    if domain == SignSet::ALL {
        return Ok(None);
    }
    let symbol = matches!(r.value.kind, ExprKind::Symbol(_));
    let because = setup.because(v);
    let words = format!(
        "{} {}{}",
        r.value,
        domain.relation(),
        if because.is_empty() || symbol {
            String::new()
        } else {
            format!(" because {}", because.join(", "))
        }
    );
    let fact = Claim::Sign {
        expr: r.value.clone(),
        signs: domain,
    };
    Ok(Some((words, fact)))
}

/// Why the step is not the instance: the instance says nothing, the step
/// is no certified multiple of it, or its relation does not follow
/// (`None`: it is the instance).
fn instance_failure(
    setup: &Setup<'_>,
    (law, renamings): (&Step, &[Renaming]),
    (instance, conclusion): (&Normal, &Normal),
    multiple: &Option<(RatFun, SignSet)>,
) -> Option<String> {
    match multiple {
        _ if instance.d.is_zero() => Some(format!(
            "with {} the law ({}) reduces to 0 ⋈ 0 and says nothing",
            words(renamings),
            law.id.value
        )),
        None => Some(format!(
            "the step is not ({}) with {} (up to a certified factor): as lhs − rhs the \
             instance is {}",
            law.id.value,
            words(renamings),
            text(setup, &instance.d)
        )),
        Some(_) if conclusion.kind == Kind::Eq || instance.kind == Kind::Eq => {
            (conclusion.kind != instance.kind).then(|| {
                "an instance keeps the law's relation: an equation gives an equation, an \
                 inequality an inequality"
                    .to_string()
            })
        }
        Some(_) if !kind_follows(instance.kind, conclusion.kind) => {
            Some("a non-strict law cannot give a strict instance".into())
        }
        Some((_, sign)) if *sign != SignSet::POS => Some(format!(
            "the step is the instance times a factor {sign} under the assumptions, not a \
             certified positive one"
        )),
        Some(_) => None,
    }
}

/// The note of a certified instance: which law, which renamings, and the
/// domains certified for the replacements.
fn instance_note(law: &Step, renamings: &[Renaming], domain_words: &[String]) -> String {
    let renamed: Vec<&str> = renamings.iter().map(|r| r.symbol.value.as_str()).collect();
    format!(
        "instance of ({}) with {}: holds wherever law ({}) holds for all {} in {} domain{}{}",
        law.id.value,
        words(renamings),
        law.id.value,
        renamed.join(", "),
        if renamed.len() == 1 { "its" } else { "their" },
        if renamed.len() == 1 { "" } else { "s" },
        if domain_words.is_empty() {
            String::new()
        } else {
            format!(" (certified: {})", domain_words.join("; "))
        }
    )
}

/// An instance of a premise that is not certified is not certified either:
/// the premise is then no law. Run on the reports once every verdict is in.
pub fn refuse_unproved_laws(steps: &mut [StepReport], is_instance: impl Fn(&str) -> bool) {
    for s in steps.iter_mut() {
        if s.verdict != Verdict::Certified || !is_instance(&s.id) {
            continue;
        }
        if let Some(p) = s.uncertified_premises.first() {
            s.verdict = Verdict::Unproved;
            s.implication = None;
            s.reason = Some(format!(
                "the premise is not a law: it rests on ({}), which is {}; an instance needs a \
                 law, a given step or one certified from given steps and identities",
                p.id, p.verdict
            ));
        }
    }
}
