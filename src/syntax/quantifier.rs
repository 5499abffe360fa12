//! The structural rules of `for all X in [LO, HI]:` steps.
//!
//! A quantified step states its relation for every `X` of the range, so the
//! checker may reason about it pointwise, with `LO ≤ X ≤ HI` in force. That
//! is sound only if `X` means the same thing everywhere it occurs: a symbol
//! bound by a quantifier occurs only in steps quantified over it (with the
//! same range, when one is the premise of the other), or as the variable of
//! `worst case X = V`, which is how a quantifier is dropped. The ends of a
//! range do not mention the variable. These checks need the whole file and
//! no algebra, so they run with name resolution.

use super::ast::*;
use super::diagnostic::Diagnostic;
use std::collections::HashMap;

/// Report every misuse of a bound variable.
pub(super) fn check(derivation: &Derivation, errors: &mut Vec<Diagnostic>) {
    // The first step binding each variable, for the messages.
    let mut binders: HashMap<&str, &Step> = HashMap::new();
    for step in &derivation.steps {
        if let Some(q) = &step.quantifier {
            binders.entry(q.variable.value.as_str()).or_insert(step);
            let mut ends = Vec::new();
            q.lo.collect_symbols(&mut ends);
            q.hi.collect_symbols(&mut ends);
            if ends.contains(&q.variable.value) {
                errors.push(
                    Diagnostic::error(
                        "range-mentions-variable",
                        q.span,
                        format!(
                            "the range of `{}` mentions `{}` itself",
                            q.variable.value, q.variable.value
                        ),
                    )
                    .with_label("range")
                    .with_hint(
                        "the ends of `for all X in [LO, HI]` are fixed: write them without X",
                    ),
                );
            }
        }
    }
    if binders.is_empty() {
        return;
    }
    let steps: HashMap<&str, &Step> = derivation
        .steps
        .iter()
        .map(|s| (s.id.value.as_str(), s))
        .collect();
    for step in &derivation.steps {
        let mut names = Vec::new();
        step.relation.collect_symbols(&mut names);
        let bound_here = step.quantifier.as_ref().map(|q| q.variable.value.as_str());
        for name in &names {
            let Some(binder) = binders.get(name.as_str()) else {
                continue;
            };
            if bound_here != Some(name.as_str()) {
                errors.push(
                    Diagnostic::error(
                        "unbound-variable",
                        step.relation.span,
                        format!(
                            "`{name}` is bound by `for all` in step {}, but step {} uses it \
                             without a quantifier",
                            binder.id.value, step.id.value
                        ),
                    )
                    .with_label(format!("mentions `{name}`"))
                    .with_related(binder.id.span, "quantified here")
                    .with_hint(format!(
                        "quantify this step too (`for all {name} in [LO, HI]: …`), or use another \
                         symbol for a fixed value"
                    )),
                );
            }
        }
        let Justification::Derived { premises, rule } = &step.justification else {
            continue;
        };
        for p in premises {
            let Some(premise) = steps.get(p.value.as_str()) else {
                continue;
            };
            if let Some(problem) = mismatch(step, premise, rule) {
                errors.push(
                    Diagnostic::error("quantifier-mismatch", p.span, problem.0)
                        .with_label("this premise")
                        .with_hint(problem.1),
                );
            }
        }
    }
}

/// Why `premise` cannot be used by `step` with `rule`, as a message and a
/// hint.
fn mismatch(step: &Step, premise: &Step, rule: &Rule) -> Option<(String, String)> {
    let dropping = match &rule.kind {
        RuleKind::WorstCase { variable, .. } | RuleKind::CompareCoefficients(variable) => {
            Some(variable)
        }
        _ => None,
    };
    if let Some(variable) = dropping {
        let rule_name = if matches!(rule.kind, RuleKind::WorstCase { .. }) {
            format!("worst case {}", variable.value)
        } else {
            format!("compare coefficients of {}", variable.value)
        };
        let quantified = premise
            .quantifier
            .as_ref()
            .is_some_and(|q| q.variable.value == variable.value);
        if !quantified {
            return Some((
                format!(
                    "`{rule_name}` needs a premise quantified over `{}`; step {} is not",
                    variable.value, premise.id.value
                ),
                format!(
                    "write step {} as `for all {} in [LO, HI]: …`",
                    premise.id.value, variable.value
                ),
            ));
        }
        if step
            .quantifier
            .as_ref()
            .is_some_and(|q| q.variable.value == variable.value)
        {
            return Some((
                format!("`{rule_name}` drops the quantifier: the step must not keep it"),
                "remove `for all …:` from this step".into(),
            ));
        }
        return None;
    }
    match (&step.quantifier, &premise.quantifier) {
        (_, None) => None,
        (Some(s), Some(p)) if s.same_as(p) => None,
        (Some(s), Some(p)) => Some((
            format!(
                "step {} is quantified `{s}` but its premise {} is `{p}`",
                step.id.value, premise.id.value
            ),
            "a premise must have the same quantifier, or none".into(),
        )),
        (None, Some(p)) => Some((
            format!(
                "premise {} holds `{p}`; step {} drops the quantifier without saying for which value",
                premise.id.value, step.id.value
            ),
            format!("use `by worst case {} = VALUE`, or keep the quantifier", p.variable.value),
        )),
    }
}
