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
pub mod neighbourhood;
pub mod operator;
pub mod report;
pub mod sample;
pub mod scheme;
pub mod text;

use crate::check::setup::{Setup, STEP_WORK};
use crate::check::{check, Options, Report};
use crate::syntax::ast::Derivation;
use classify::Aftermath;
pub use operator::{Mutant, Operator};
pub use report::{
    Catch, CaughtDetail, MutationReport, StepTally, Survivor, SurvivorClass, Tally, PASS_SCORE,
};
pub use sample::SampleInfo;
use sample::StepCounts;
use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Settings of a mutation run.
#[derive(Clone, Debug)]
pub struct MutateOptions {
    /// At most this many mutants are checked: when more are generated, a
    /// sample stratified over steps and operators ([`sample`]).
    pub max_mutants: usize,
    /// The seed of that sample.
    pub seed: u64,
    /// The checker's settings for the baseline and every mutant.
    pub check: Options,
}

impl Default for MutateOptions {
    fn default() -> Self {
        MutateOptions {
            max_mutants: 400,
            seed: 1,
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

/// How far a run has got: reported once before the first mutant is checked
/// and after each one, so a caller can show progress.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Mutants checked and tallied so far.
    pub checked: usize,
    /// Mutants the run will check.
    pub total: usize,
}

/// Run the mutation self-test on `derivation`.
pub fn mutate(derivation: &Derivation, options: &MutateOptions) -> MutationReport {
    mutate_with(derivation, options, |_| {})
}

/// Run the mutation self-test on `derivation`, telling `on_progress` how far
/// it has got.
///
/// Mutants are streamed: one step's mutants are generated at a time, the
/// sampled ones checked a small batch at a time (in parallel) and tallied,
/// and each check's report is dropped once the mutant is judged. Memory
/// therefore depends on the derivation and the batch, not on the number of
/// mutants; only the survivors and catches kept for the report grow with it.
/// A mutant is checked in its step's [`neighbourhood`] only, against the
/// neighbourhood's own check, so its cost does not grow with the length of
/// the derivation either.
pub fn mutate_with(
    derivation: &Derivation,
    options: &MutateOptions,
    mut on_progress: impl FnMut(Progress),
) -> MutationReport {
    let baseline = check(derivation, &options.check);
    // The sample needs only how many mutants each (step, operator) has.
    let counts: Vec<StepCounts> = (0..derivation.steps.len())
        .map(|i| {
            let mut row = [0; sample::OPERATORS];
            for m in operator::mutants_of_step(derivation, i) {
                row[m.operator.index()] += 1;
            }
            row
        })
        .collect();
    let generated = counts.iter().flatten().sum();
    let plan = sample::plan(&counts, options.max_mutants, options.seed);
    let total = plan.len();
    on_progress(Progress { checked: 0, total });

    let users = neighbourhood::users(derivation);
    let mut run = Run {
        derivation,
        used: classify::used_steps(derivation),
        setup: Setup::new(derivation),
        tallies: Tallies::new(derivation),
        checked: 0,
        total,
    };
    // Checking the mutants is the whole cost and each is independent: a
    // batch uses every core, and is tallied in order so that the result does
    // not depend on the threads.
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8);
    let batch_size = threads * 4;
    let mut batch: Vec<(Mutant, Arc<Local>)> = Vec::with_capacity(batch_size);
    for (i, picks) in plan.picks.iter().enumerate() {
        if picks.is_empty() {
            continue;
        }
        let hood = neighbourhood::of_step(derivation, &users, i);
        let local = Arc::new(Local {
            baseline: check(&hood.derivation, &options.check),
            hood,
        });
        let mut wanted = picks.iter().peekable();
        for (k, m) in operator::mutants_of_step(derivation, i)
            .into_iter()
            .enumerate()
        {
            if wanted.peek() == Some(&&k) {
                wanted.next();
                batch.push((m, Arc::clone(&local)));
                if batch.len() == batch_size {
                    run.batch(&batch, options, threads, &mut on_progress);
                    batch.clear();
                }
            }
        }
    }
    run.batch(&batch, options, threads, &mut on_progress);
    let mut report = run
        .tallies
        .finish(derivation, &baseline, generated, plan.info);
    report.schemes = scheme::mutate_schemes(derivation);
    report
}

/// What a worker learns from checking one mutant: where it was caught, and
/// what a survivor's reason needs.
type Judged = (Vec<Catch>, Aftermath);

/// The neighbourhood of a step with mutants to check, and its own check.
struct Local {
    hood: neighbourhood::Neighbourhood,
    baseline: Report,
}

/// The state of a run between batches.
struct Run<'d> {
    derivation: &'d Derivation,
    used: HashSet<String>,
    setup: Setup<'d>,
    tallies: Tallies,
    checked: usize,
    total: usize,
}

impl Run<'_> {
    /// Check `batch` on up to `threads` threads, then judge and tally each
    /// mutant in order.
    fn batch(
        &mut self,
        batch: &[(Mutant, Arc<Local>)],
        options: &MutateOptions,
        threads: usize,
        on_progress: &mut impl FnMut(Progress),
    ) {
        if batch.is_empty() {
            return;
        }
        let derivation = self.derivation;
        let next = AtomicUsize::new(0);
        let results: Mutex<Vec<Option<Judged>>> = Mutex::new(vec![None; batch.len()]);
        std::thread::scope(|scope| {
            for _ in 0..threads.min(batch.len()) {
                scope.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((m, local)) = batch.get(i) else {
                        break;
                    };
                    let mut changed = local.hood.derivation.clone();
                    let at = local.hood.position;
                    changed.steps[at].relation = m.relation.clone();
                    let report = check(&changed, &options.check);
                    let judged = (
                        classify::catches(&local.baseline, &report),
                        Aftermath::of(&changed, at, &report),
                    );
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(judged);
                    }
                });
            }
        });
        let results = results.into_inner().unwrap_or_else(|e| e.into_inner());
        for ((m, _), judged) in batch.iter().zip(results) {
            // A worker that panicked left its slot empty: a checker panic is
            // a bug, and it must not pass for a caught or missed mutant.
            let (caught_at, aftermath) = judged.expect("a mutant check panicked");
            let original = &derivation.steps[m.step].relation;
            // Each judgement gets the same allowance, so that it does not
            // depend on what was judged before it.
            self.setup.cx.set_work_limit(STEP_WORK);
            let equivalent = classify::equivalence(&mut self.setup, original, &m.relation);
            // A survivor that is a weaker consequence (or a stronger given)
            // is true, not missed.
            let implied = if caught_at.is_empty() && equivalent.is_none() {
                self.setup.cx.set_work_limit(STEP_WORK);
                classify::implied(&mut self.setup, &derivation.steps[m.step], &m.relation)
            } else {
                None
            };
            self.tallies.add(
                derivation,
                &self.used,
                m,
                caught_at,
                (equivalent, implied),
                &aftermath,
            );
            self.checked += 1;
            on_progress(Progress {
                checked: self.checked,
                total: self.total,
            });
        }
    }
}

/// The counts and lists of a run, filled one mutant at a time.
struct Tallies {
    by_operator: Vec<Tally>,
    by_step: Vec<StepTally>,
    survivors: Vec<Survivor>,
    caught_details: Vec<CaughtDetail>,
}

impl Tallies {
    fn new(derivation: &Derivation) -> Self {
        Tallies {
            by_operator: Operator::ALL
                .iter()
                .map(|o| Tally {
                    name: o.name().into(),
                    ..Tally::default()
                })
                .collect(),
            by_step: derivation
                .steps
                .iter()
                .map(|s| StepTally {
                    counts: Tally {
                        name: s.id.value.clone(),
                        ..Tally::default()
                    },
                    caught_here: 0,
                })
                .collect(),
            survivors: Vec::new(),
            caught_details: Vec::new(),
        }
    }

    fn add(
        &mut self,
        derivation: &Derivation,
        used: &HashSet<String>,
        m: &Mutant,
        caught_at: Vec<Catch>,
        (equivalent, implied): (Option<String>, Option<String>),
        aftermath: &Aftermath,
    ) {
        let original = &derivation.steps[m.step];
        let (by_operator, by_step) = (&mut self.by_operator, &mut self.by_step);
        if !caught_at.is_empty() {
            for t in [
                &mut by_operator[m.operator.index()],
                &mut by_step[m.step].counts,
            ] {
                t.mutants += 1;
                t.caught += 1;
            }
            for c in &caught_at {
                if let Some(t) = by_step.iter_mut().find(|t| t.counts.name == c.step) {
                    t.caught_here += 1;
                }
            }
            self.caught_details.push(CaughtDetail {
                step: original.id.value.clone(),
                operator: m.operator,
                change: m.change.clone(),
                mutated: m.relation.to_string(),
                caught_at,
                equivalent,
            });
            return;
        }
        let (class, why) =
            classify::survivor_class(derivation, used, m.step, equivalent, implied, aftermath);
        for t in [
            &mut by_operator[m.operator.index()],
            &mut by_step[m.step].counts,
        ] {
            t.mutants += 1;
            match class {
                SurvivorClass::Equivalent => t.equivalent += 1,
                SurvivorClass::Unconstrained => t.unconstrained += 1,
                SurvivorClass::Implied => t.implied += 1,
                SurvivorClass::Missed => t.missed += 1,
            }
        }
        self.survivors.push(Survivor {
            step: original.id.value.clone(),
            operator: m.operator,
            change: m.change.clone(),
            original: original.relation.to_string(),
            mutated: m.relation.to_string(),
            class,
            why,
        });
    }

    fn finish(
        self,
        derivation: &Derivation,
        baseline: &Report,
        generated: usize,
        sample: SampleInfo,
    ) -> MutationReport {
        let count = |c: SurvivorClass| self.survivors.iter().filter(|s| s.class == c).count();
        let (equivalent, unconstrained, implied, missed) = (
            count(SurvivorClass::Equivalent),
            count(SurvivorClass::Unconstrained),
            count(SurvivorClass::Implied),
            count(SurvivorClass::Missed),
        );
        let caught = self.caught_details.len();
        let mutants = caught + self.survivors.len();
        let catchable = mutants - equivalent - unconstrained - implied;
        MutationReport {
            title: derivation.title.as_ref().map(|t| t.value.clone()),
            baseline_certified: baseline.all_certified(),
            generated,
            mutants,
            sample,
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
            by_operator: self.by_operator,
            by_step: self.by_step,
            survivors: self.survivors,
            caught_details: self.caught_details,
            schemes: None,
        }
    }
}
