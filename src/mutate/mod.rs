//! The mutation self-test: how good is the checker at noticing a wrong step?
//!
//! [`mutate`] makes systematic one-place changes to the relation of every
//! step, given steps included ([`operator`]), runs the checker on each
//! changed derivation, and sorts the outcomes ([`classify`]): caught, or
//! surviving because the change is equivalent, because it sits in a given
//! step nothing depends on, or because the checker missed it. Nothing here
//! knows the note: operators work on the shape of the syntax tree only.
//!
//! The checker runs with the numeric cross-check, the unstated-condition
//! search and the limits switched off ([`MutateOptions::default`]): whether
//! a mutant is caught is decided by the exact verdicts and the dimensional
//! check alone, and the skipped layers would multiply the run time without
//! changing any verdict.

pub mod classify;
pub mod operator;
pub mod report;
pub mod text;

use crate::check::setup::Setup;
use crate::check::{check, Options};
use crate::syntax::ast::Derivation;
pub use operator::{Mutant, Operator};
pub use report::{
    Catch, CaughtDetail, MutationReport, StepTally, Survivor, SurvivorClass, Tally, PASS_SCORE,
};

/// Settings of a mutation run.
#[derive(Clone, Debug)]
pub struct MutateOptions {
    /// At most this many mutants are checked (spread over steps and
    /// operators when more are generated).
    pub max_mutants: usize,
    /// The checker's settings for the baseline and every mutant.
    pub check: Options,
}

impl Default for MutateOptions {
    fn default() -> Self {
        MutateOptions {
            max_mutants: 400,
            check: Options {
                numeric: false,
                findings: false,
                limits: false,
                // A mutant is caught when a verdict falls; where it fell to
                // (refuted or unproved) does not change the score.
                counterexamples: false,
                ..Options::default()
            },
        }
    }
}

/// Run the mutation self-test on `derivation`.
pub fn mutate(derivation: &Derivation, options: &MutateOptions) -> MutationReport {
    let baseline = check(derivation, &options.check);
    let all = operator::generate(derivation);
    let generated = all.len();
    let mutants = operator::select(all, options.max_mutants);
    let used = classify::used_steps(derivation);
    let mut setup = Setup::new(derivation);

    let mut by_operator: Vec<Tally> = Operator::ALL
        .iter()
        .map(|o| Tally {
            name: o.name().into(),
            ..Tally::default()
        })
        .collect();
    let mut by_step: Vec<StepTally> = derivation
        .steps
        .iter()
        .map(|s| StepTally {
            counts: Tally {
                name: s.id.value.clone(),
                ..Tally::default()
            },
            caught_here: 0,
        })
        .collect();
    let mut survivors = Vec::new();
    let mut caught_details = Vec::new();

    // Checking the mutants is the whole cost and each is independent: use
    // every core, then tally in order so the result does not depend on it.
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8);
    let reports: Vec<crate::check::Report> = std::thread::scope(|scope| {
        let chunk = mutants.len().div_ceil(threads).max(1);
        let handles: Vec<_> = mutants
            .chunks(chunk)
            .map(|part| {
                scope.spawn(move || {
                    part.iter()
                        .map(|m| check(&m.apply(derivation), &options.check))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a mutant check panicked"))
            .collect()
    });

    for (m, report) in mutants.iter().zip(reports) {
        let original = &derivation.steps[m.step];
        let caught_at = classify::catches(&baseline, &report);
        let equivalent = classify::equivalence(&mut setup, &original.relation, &m.relation);
        let op_index = Operator::ALL
            .iter()
            .position(|o| *o == m.operator)
            .unwrap_or(0);
        let tallies = [&mut by_operator[op_index], &mut by_step[m.step].counts];
        if !caught_at.is_empty() {
            for t in tallies {
                t.mutants += 1;
                t.caught += 1;
            }
            for c in &caught_at {
                if let Some(t) = by_step.iter_mut().find(|t| t.counts.name == c.step) {
                    t.caught_here += 1;
                }
            }
            caught_details.push(CaughtDetail {
                step: original.id.value.clone(),
                operator: m.operator,
                change: m.change.clone(),
                mutated: m.relation.to_string(),
                caught_at,
                equivalent,
            });
            continue;
        }
        let implied = if equivalent.is_none() {
            classify::implied(&mut setup, original, &m.relation)
        } else {
            None
        };
        let (class, why) =
            classify::survivor_class(derivation, &used, m.step, equivalent, implied, &report);
        for t in tallies {
            t.mutants += 1;
            match class {
                SurvivorClass::Equivalent => t.equivalent += 1,
                SurvivorClass::Unconstrained => t.unconstrained += 1,
                SurvivorClass::Implied => t.implied += 1,
                SurvivorClass::Missed => t.missed += 1,
            }
        }
        survivors.push(Survivor {
            step: original.id.value.clone(),
            operator: m.operator,
            change: m.change.clone(),
            original: original.relation.to_string(),
            mutated: m.relation.to_string(),
            class,
            why,
        });
    }

    let count = |c: SurvivorClass| survivors.iter().filter(|s| s.class == c).count();
    let (equivalent, unconstrained, implied, missed) = (
        count(SurvivorClass::Equivalent),
        count(SurvivorClass::Unconstrained),
        count(SurvivorClass::Implied),
        count(SurvivorClass::Missed),
    );
    let caught = caught_details.len();
    let catchable = mutants.len() - equivalent - unconstrained - implied;
    MutationReport {
        title: derivation.title.as_ref().map(|t| t.value.clone()),
        baseline_certified: baseline.all_certified(),
        generated,
        mutants: mutants.len(),
        caught,
        equivalent,
        unconstrained,
        implied,
        missed,
        score: if catchable == 0 {
            1.0
        } else {
            caught as f64 / catchable as f64
        },
        by_operator,
        by_step,
        survivors,
        caught_details,
    }
}
