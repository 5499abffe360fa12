//! Findings: what a careful reader of the derivation should be told.
//!
//! The most important are unstated conditions. Each symbol has an assumed
//! domain (what the checker may use) and a stated one (what the note's words
//! guarantee). For every symbol where the two differ, all steps are checked
//! again with only the stated domain; a step that then loses its certificate
//! relies on the unstated part. Where the stated domain admits zero and the
//! assumed one does not, the premise of the first such step is also
//! evaluated at zero: if it then holds for every value of the other symbols,
//! the derivation gives no bound at all in that case, and the finding says so.

use super::report::{Finding, FindingKind, StepReport, Verdict};
use super::setup::{display_name, Kind, Setup, WorkBudget};
use super::step::{check_step, Outcome};
use crate::algebra::context::{Consulted, RatFun};
use crate::algebra::poly::Poly;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Derivation, Justification, SignClass, SymbolDecl};

/// The symbols whose stated domain is weaker than the assumed one, by index
/// in the derivation: each may give an [`unstated_condition`].
pub fn weakened_symbols(derivation: &Derivation) -> Vec<usize> {
    derivation
        .symbols
        .iter()
        .enumerate()
        .filter(|(_, d)| {
            d.stated
                .as_ref()
                .is_some_and(|s| s.value.sign != d.domain.value.sign)
        })
        .map(|(i, _)| i)
        .collect()
}

/// The condition on the symbol `decl` that the derivation uses but its
/// stated domain does not give, if any.
///
/// `base` is the setup the steps were checked in: its lowered relations are
/// reused where no weakened sign could have shaped them. The re-checks may
/// do the exact-algebra work `budget` allows; a step whose re-check reaches
/// the limit is listed as needing the condition, with that reason, since it
/// could not be shown not to.
pub fn unstated_condition(
    base: &Setup<'_>,
    derivation: &Derivation,
    decl: &SymbolDecl,
    steps: &[Outcome],
    consulted: &[Consulted],
    budget: WorkBudget,
) -> Option<Finding> {
    {
        let stated = decl.stated.as_ref()?;
        let assumed = decl.domain.value;
        if stated.value.sign == assumed.sign {
            return None;
        }
        let mut setup = base.clone();
        setup.search_counterexamples = false;
        setup.work = budget;
        let var = setup.vars[&decl.name.value];
        let weak = SignSet::of_class(stated.value.sign);
        setup.cx.set_symbol_sign(var, weak);
        setup.forget_sign_sensitive(var);
        let mut needing = Vec::new();
        let mut reasons = Vec::new();
        for ((s, report), used) in derivation.steps.iter().zip(steps).zip(consulted) {
            // A certificate found without reading the symbol's sign holds
            // whatever that sign is (see `Context::symbol_sign`); so does one
            // for a step that never mentions the symbol.
            if report.verdict != Verdict::Certified
                || !used.contains(var)
                || !mentions(derivation, s, &decl.name.value)
            {
                continue;
            }
            let weakened = check_step(&mut setup, s);
            if weakened.too_large {
                needing.push(s.id.value.clone());
                reasons.push(format!(
                    "{}: the re-check with only the stated domain is too large to do exactly, \
                     so the step may need it",
                    s.id.value
                ));
            } else if weakened.verdict != Verdict::Certified {
                needing.push(s.id.value.clone());
                if let Some(r) = weakened.reason {
                    reasons.push(format!("{}: {}", s.id.value, r));
                }
            } else if weakened.dropped_side_certified == Some(false)
                && report.dropped_side_certified == Some(true)
            {
                needing.push(s.id.value.clone());
                reasons.push(format!(
                    "{}: the dropped side of the square root is no longer certified, so the \
                     negative root cannot be discarded",
                    s.id.value
                ));
            }
        }
        if needing.is_empty() {
            return None;
        }
        let name = display_name(decl);
        let assumed_set = SignSet::of_class(assumed.sign);
        let mut message = format!(
            "the note states only {} ({}), but step{} {} need{} {name} {}",
            if stated.value.sign == SignClass::Real {
                format!("that {name} is real")
            } else {
                format!("{name} {weak}")
            },
            decl.meaning.value,
            if needing.len() == 1 { "" } else { "s" },
            needing.join(", "),
            if needing.len() == 1 { "s" } else { "" },
            assumed_set,
        );
        if !reasons.is_empty() {
            message.push_str(&format!(" (without it: {})", reasons.join("; ")));
        }
        if weak.may_be_zero() && !assumed_set.may_be_zero() {
            // With the declared signs, and the work the search has left.
            let mut at_zero = base.clone();
            at_zero.cx.set_work_limit(setup.work.allowance());
            if let Some(text) = boundary_case(
                &mut at_zero,
                derivation,
                &needing[0],
                &decl.name.value,
                &name,
            ) {
                message.push_str(". ");
                message.push_str(&text);
            }
        }
        Some(Finding {
            kind: FindingKind::Unstated,
            subject: format!("{name} {assumed_set}"),
            message,
            steps: needing,
        })
    }
}

/// Whether `name` occurs in the step, its premises or its rule.
fn mentions(derivation: &Derivation, step: &crate::syntax::ast::Step, name: &str) -> bool {
    use crate::syntax::ast::{Expr, ExprKind as K, RuleKind};
    fn in_expr(e: &Expr, name: &str) -> bool {
        match &e.kind {
            K::Number(_) => false,
            K::Symbol(s) => s == name,
            K::Neg(a) | K::Pow(a, _) | K::Call(_, a) => in_expr(a, name),
            K::Add(a, b) | K::Sub(a, b) | K::Mul(a, b) | K::Div(a, b) => {
                in_expr(a, name) || in_expr(b, name)
            }
        }
    }
    let in_relation =
        |r: &crate::syntax::ast::Relation| in_expr(&r.lhs, name) || in_expr(&r.rhs, name);
    if in_relation(&step.relation) {
        return true;
    }
    let Justification::Derived { premises, rule } = &step.justification else {
        return false;
    };
    let in_rule = match &rule.kind {
        RuleKind::Multiply(e) | RuleKind::Divide(e) | RuleKind::Add(e) | RuleKind::Subtract(e) => {
            in_expr(e, name)
        }
        _ => false,
    };
    in_rule
        || premises.iter().any(|p| {
            derivation
                .steps
                .iter()
                .any(|s| s.id.value == p.value && in_relation(&s.relation))
        })
}

/// What happens when `symbol` is zero: the premise of `step_id`, evaluated
/// there, may hold for every value of the other symbols.
fn boundary_case(
    setup: &mut Setup<'_>,
    derivation: &Derivation,
    step_id: &str,
    symbol: &str,
    name: &str,
) -> Option<String> {
    let step = derivation.steps.iter().find(|s| s.id.value == step_id)?;
    let Justification::Derived { premises, .. } = &step.justification else {
        return None;
    };
    let first = &premises.first()?.value;
    let premise = derivation.steps.iter().find(|s| s.id.value == *first)?;
    let var = setup.vars[symbol];
    let n = setup.normal(&premise.relation).ok()?;
    let zero = Poly::zero();
    let den = n.d.den.substitute(var, &zero);
    if setup.cx.sign_poly(&den).may_be_zero() {
        return None;
    }
    let at_zero = RatFun {
        num: n.d.num.substitute(var, &zero),
        den,
    };
    let sign = setup.cx.sign(&at_zero);
    if setup.cx.work_exhausted() {
        return None;
    }
    let always = sign.within(n.kind.true_signs());
    let never = sign.intersect(n.kind.true_signs()) == SignSet::EMPTY;
    (always || never)
        .then(|| {
            if always {
                format!(
                "At {name} = 0 the premise ({}) of step {step_id} holds whatever the values of \
                 the other symbols: the derivation gives no bound there (no limit from this \
                 effect)",
                premise.id.value
            )
            } else {
                format!(
                    "At {name} = 0 the premise ({}) of step {step_id} can never hold",
                    premise.id.value
                )
            }
        })
        .filter(|_| n.kind != Kind::Eq || always)
}

/// Steps that are implications only, with what they drop.
pub fn one_way_steps(steps: &[StepReport]) -> Vec<Finding> {
    steps
        .iter()
        .filter(|s| s.implication == Some(super::report::Implication::Implies))
        .map(|s| Finding {
            kind: FindingKind::OneWay,
            subject: format!("step {}", s.id),
            message: if s.notes.is_empty() {
                format!("step {} follows from its premise, but not conversely", s.id)
            } else {
                format!("step {} {}", s.id, s.notes.join("; "))
            },
            steps: vec![s.id.clone()],
        })
        .collect()
}

/// Given steps that no other step or limit uses.
pub fn unused_given(derivation: &Derivation) -> Vec<Finding> {
    let mut used = derivation.premise_ids();
    used.extend(derivation.limits.iter().map(|l| l.step.value.as_str()));
    derivation
        .steps
        .iter()
        .filter(|s| matches!(s.justification, Justification::Given { .. }))
        .filter(|s| !used.contains(s.id.value.as_str()))
        .map(|s| Finding {
            kind: FindingKind::Unused,
            subject: format!("step {}", s.id.value),
            message: format!(
                "step {} is taken as given and no later step uses it: nothing can contradict \
                 it but its dimensions",
                s.id.value
            ),
            steps: vec![s.id.value.clone()],
        })
        .collect()
}
