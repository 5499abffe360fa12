//! The part of a derivation that a change to one step can affect.
//!
//! A step's verdict depends on its own relation and rule and on its
//! premises' relations, never on their verdicts; its dimensional check on
//! its own relation only. So a change to step `k` can change the outcome of
//! `k` and of the steps that name `k` as a premise, and of nothing else.
//! The neighbourhood of `k` is those steps, checked as written, with the
//! other premises they need kept as `given` (their relations are read, but
//! not checked again), the symbols and assumptions unchanged. A mutant of
//! `k` is judged against the neighbourhood's own check, so that both checks
//! run in the same context, and the cost of a mutant does not grow with the
//! length of the derivation.

use crate::syntax::ast::{Derivation, Justification};
use std::collections::{BTreeSet, HashMap};

/// Step `k` and what it needs, as a derivation of its own.
#[derive(Clone, Debug)]
pub struct Neighbourhood {
    /// The smaller derivation.
    pub derivation: Derivation,
    /// The index of step `k` in it.
    pub position: usize,
}

/// For each step id, the indices of the steps naming it as a premise.
pub fn users(derivation: &Derivation) -> HashMap<&str, Vec<usize>> {
    let mut out: HashMap<&str, Vec<usize>> = HashMap::new();
    for (j, s) in derivation.steps.iter().enumerate() {
        if let Justification::Derived { premises, .. } = &s.justification {
            for p in premises {
                let list = out.entry(p.value.as_str()).or_default();
                if list.last() != Some(&j) {
                    list.push(j);
                }
            }
        }
    }
    out
}

/// The neighbourhood of step `k`; `users` is [`users`] of `derivation`.
pub fn of_step(
    derivation: &Derivation,
    users: &HashMap<&str, Vec<usize>>,
    k: usize,
) -> Neighbourhood {
    let index: HashMap<&str, usize> = derivation
        .steps
        .iter()
        .enumerate()
        .map(|(i, s)| (s.id.value.as_str(), i))
        .collect();
    let mut checked: BTreeSet<usize> = BTreeSet::from([k]);
    if let Some(u) = users.get(derivation.steps[k].id.value.as_str()) {
        checked.extend(u);
    }
    let mut kept = checked.clone();
    for &j in &checked {
        if let Justification::Derived { premises, .. } = &derivation.steps[j].justification {
            kept.extend(premises.iter().filter_map(|p| index.get(p.value.as_str())));
        }
    }
    let steps = kept
        .iter()
        .map(|&j| {
            let mut s = derivation.steps[j].clone();
            if !checked.contains(&j) {
                let span = s.relation.span;
                s.justification = Justification::Given { reason: None, span };
            }
            s
        })
        .collect();
    Neighbourhood {
        derivation: Derivation {
            title: derivation.title.clone(),
            symbols: derivation.symbols.clone(),
            assumptions: derivation.assumptions.clone(),
            steps,
            limits: Vec::new(),
            // What a mutant changes is judged by its steps; the result
            // only names one of them.
            result: None,
            schemes: Vec::new(),
        },
        position: kept.iter().position(|&j| j == k).unwrap_or_default(),
    }
}
