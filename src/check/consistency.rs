//! Whether a derivation's inputs can hold at all.
//!
//! Every derived step is certified *from* the `given` steps and the
//! `assume` facts under the declared signs. If no admissible point
//! satisfies all of them together, every such certificate is vacuous:
//! anything follows from a contradiction. So before the verdicts are taken
//! to mean anything, the inputs are shown consistent by a witness: a point
//! of the declared domains, with exact values (rational enclosures for π),
//! at which every given step, every `assume` fact and every side condition
//! holds, decided exactly ([`find_point`]). When no witness is found, an
//! exact argument may show the inputs inconsistent: an input whose two sides
//! are certified, under the declared signs, to compare the wrong way, or one
//! that is undefined everywhere. If neither, the report says that the inputs
//! were not shown consistent; it is never silent.

use super::counterexample::{find_point, point_values};
use super::report::{Finding, FindingKind, InputsReport, InputsStatus};
use super::setup::{Normal, Setup, STEP_WORK};
use crate::algebra::lower::Condition;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Justification, RelOp, Relation};

/// The seed of the witness search (any fixed value: reports are
/// reproducible).
const SEED: u64 = 0x1a2b_3c4d;

/// One input: a given step or an `assume` fact.
struct Input<'d> {
    /// How the report names it: `1.3` or `the assumption "x below one"`.
    name: String,
    relation: &'d Relation,
    /// Its index among the context's assumptions, for an `assume` fact.
    assumption: Option<usize>,
}

/// The given steps and `assume` facts of the derivation.
fn inputs<'d>(setup: &Setup<'d>) -> Vec<Input<'d>> {
    let derivation = setup.derivation;
    let mut inputs: Vec<Input<'d>> = derivation
        .steps
        .iter()
        .filter(|s| matches!(s.justification, Justification::Given { .. }))
        .map(|s| Input {
            name: s.id.value.clone(),
            relation: &s.relation,
            assumption: None,
        })
        .collect();
    for a in &derivation.assumptions {
        let index = setup.assumed.iter().position(|(n, _)| *n == a.name.value);
        inputs.push(Input {
            name: format!("the assumption \"{}\"", a.name.value),
            relation: &a.relation,
            assumption: index,
        });
    }
    inputs
}

/// Check the inputs; the report, and a finding when they are not shown
/// consistent.
pub(super) fn check_inputs(setup: &mut Setup<'_>) -> (InputsReport, Option<Finding>) {
    let inputs = inputs(setup);
    let names: Vec<String> = inputs.iter().map(|i| i.name.clone()).collect();
    if inputs.is_empty() {
        let report = InputsReport {
            status: InputsStatus::Consistent,
            inputs: names,
            witness: Vec::new(),
            explanation: "there are no given steps or assume facts: every admissible point \
                          of the declared domains will do"
                .into(),
        };
        return (report, None);
    }
    // This check has a step's worth of exact work of its own, whatever the
    // verdicts before it spent.
    setup.cx.set_work_limit(STEP_WORK);
    let mut normals: Vec<Normal> = Vec::new();
    let mut given_names: Vec<String> = Vec::new();
    let mut conditions: Vec<Condition> = Vec::new();
    let mut symbols = Vec::new();
    // A relation given twice constrains the point once.
    let mut seen: Vec<String> = Vec::new();
    for input in &inputs {
        let text = input.relation.to_string();
        if seen.contains(&text) {
            continue;
        }
        seen.push(text);
        input.relation.collect_symbols(&mut symbols);
        let Ok((normal, cs)) = setup.normal_cached(input.relation) else {
            return not_shown(
                names,
                format!("{} is too large to evaluate exactly", input.name),
            );
        };
        if let Some(reason) = contradiction(setup, input, &normal, &cs) {
            return inconsistent(names, reason);
        }
        // The `assume` facts in the context are checked by the point search
        // itself; the rest are relations the point must satisfy.
        if input.assumption.is_none() {
            normals.push(normal);
            given_names.push(input.name.clone());
        }
        conditions.extend(cs);
    }
    let found = find_point(setup, &normals, &conditions, SEED, |_| true);
    if found.point.is_none() && setup.cx.work_exhausted() {
        return not_shown(
            names,
            "the search for a point where every input holds reached the work limit of exact \
             arithmetic"
                .into(),
        );
    }
    match found.point {
        Some(point) => {
            let witness = point_values(setup, &point, &symbols);
            let report = InputsReport {
                status: InputsStatus::Consistent,
                inputs: names,
                witness,
                explanation: "every given step, assume fact and side condition holds at this \
                              point of the declared domains (decided with exact rational \
                              intervals)"
                    .into(),
            };
            (report, None)
        }
        None => {
            // Which equations no symbol could be solved for: points meet
            // those only by chance, and they are where to look.
            let unsolved: Vec<&str> = found
                .unsolved
                .iter()
                .filter_map(|&i| given_names.get(i).map(String::as_str))
                .collect();
            let unsolved = match &unsolved[..] {
                [] => String::new(),
                [one] => format!("; step {one} could not be solved for any of its symbols"),
                many => format!(
                    "; steps {} could not be solved for any of their symbols",
                    many.join(", ")
                ),
            };
            not_shown(
                names,
                format!(
                    "no point of the declared domains was found at which every given step and \
                     assume fact holds ({} points drawn{unsolved}), and no contradiction among \
                     them was proved: the derived steps may be vacuous",
                    found.drawn
                ),
            )
        }
    }
}

/// Why `input` can hold nowhere, if that is certified: its two sides
/// compare the wrong way under the declared signs (the other inputs'
/// `assume` facts included), or it divides by zero everywhere.
fn contradiction(
    setup: &Setup<'_>,
    input: &Input<'_>,
    normal: &Normal,
    conditions: &[Condition],
) -> Option<String> {
    for c in conditions {
        if c.certified.intersect(c.requirement.signs()) == SignSet::EMPTY {
            return Some(format!(
                "{} is undefined at every admissible point: it needs `{}` {}, which is never \
                 the case",
                input.name,
                c.text,
                c.requirement.signs().relation()
            ));
        }
    }
    // An `assume` fact must not be used to decide itself.
    let sign = match input.assumption {
        Some(i) => setup.cx.sign_without_assumption(&normal.d, i),
        None => setup.cx.sign(&normal.d),
    };
    if sign.intersect(normal.kind.true_signs()) != SignSet::EMPTY {
        return None;
    }
    let because = setup.because(&normal.d);
    let relation = input.relation;
    // The normal form is lhs − rhs, or rhs − lhs for `>` and `≥`.
    let (first, second) = match relation.op.value {
        RelOp::Gt | RelOp::Ge => (&relation.rhs, &relation.lhs),
        _ => (&relation.lhs, &relation.rhs),
    };
    Some(format!(
        "no admissible point satisfies {} (`{relation}`): {first} − ({second}) is certified \
         {}{}, so the relation never holds",
        input.name,
        sign.relation(),
        if because.is_empty() {
            String::new()
        } else {
            format!(" because {}", because.join(", "))
        }
    ))
}

fn inconsistent(inputs: Vec<String>, reason: String) -> (InputsReport, Option<Finding>) {
    let finding = Finding {
        kind: FindingKind::Inputs,
        subject: "the inputs are inconsistent".into(),
        message: format!(
            "{reason}. Every step derived from them is certified vacuously, and means nothing"
        ),
        steps: Vec::new(),
    };
    let report = InputsReport {
        status: InputsStatus::Inconsistent,
        inputs,
        witness: Vec::new(),
        explanation: reason,
    };
    (report, Some(finding))
}

fn not_shown(inputs: Vec<String>, reason: String) -> (InputsReport, Option<Finding>) {
    let finding = Finding {
        kind: FindingKind::Inputs,
        subject: "the inputs were not shown consistent".into(),
        message: reason.clone(),
        steps: Vec::new(),
    };
    let report = InputsReport {
        status: InputsStatus::NotShown,
        inputs,
        witness: Vec::new(),
        explanation: reason,
    };
    (report, Some(finding))
}
