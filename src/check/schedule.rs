//! The work of a check shared out among threads: the exact verdicts on the
//! calling thread while a helper computes the declared limits, then the
//! numeric cross-checks and the unstated-condition searches (which need
//! the verdicts) from one queue, taken in order by every thread.

use super::numeric;
use super::setup::{Setup, WorkBudget, FINDINGS_WORK, LIMITS_WORK, STEP_WORK};
use super::{
    consistency, findings, limits, step, Finding, InputsReport, LimitReport, NumericReport, Options,
};
use crate::algebra::context::Consulted;
use crate::syntax::ast::Derivation;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Mutex, OnceLock};

/// A piece of a check that is independent of the others once the exact
/// verdicts are known.
enum Task {
    /// The unstated-condition search for the symbol at this index.
    Unstated(usize),
    /// The numeric cross-check of the step at this index.
    Numeric(usize),
}

enum TaskResult {
    Unstated(Option<Finding>),
    Numeric(Option<NumericReport>),
}

/// What the threads computed, in the derivation's order.
pub(super) struct Done {
    /// The exact outcome of each step.
    pub(super) outcomes: Vec<step::Outcome>,
    /// The numeric cross-check of each step (when asked for).
    pub(super) numerics: Vec<Option<NumericReport>>,
    /// The unstated conditions found.
    pub(super) unstated: Vec<Finding>,
    /// The declared limits.
    pub(super) limits: Vec<LimitReport>,
    /// Whether the inputs are consistent, and the finding when not.
    pub(super) inputs: InputsReport,
    /// The finding about the inputs, if any.
    pub(super) inputs_finding: Option<Finding>,
}

/// Runs every layer of the check of `derivation` over `setup`.
pub(super) fn run(derivation: &Derivation, options: &Options, setup: &mut Setup<'_>) -> Done {
    let mut tasks = Vec::new();
    if options.findings {
        tasks.extend(
            findings::weakened_symbols(derivation)
                .into_iter()
                .map(Task::Unstated),
        );
    }
    if options.numeric {
        tasks.extend((0..derivation.steps.len()).map(Task::Numeric));
    }
    let helpers = if tasks.is_empty() && !options.limits {
        0
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get().clamp(2, 4)) - 1
    };
    // The exact verdicts, and the symbols whose signs each one read.
    let outcomes_cell: OnceLock<(Vec<step::Outcome>, Vec<Consulted>)> = OnceLock::new();
    let next = AtomicUsize::new(0);
    // The unstated-condition search shares one budget evenly, so that what
    // each symbol may do depends on the derivation only.
    let unstated_tasks = tasks
        .iter()
        .filter(|t| matches!(t, Task::Unstated(_)))
        .count()
        .max(1) as u64;
    let unstated_budget = WorkBudget::new(STEP_WORK, FINDINGS_WORK / unstated_tasks);
    let run = |own: &mut Setup<'_>,
               (outcomes, consulted): &(Vec<step::Outcome>, Vec<Consulted>)| {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(task) = tasks.get(i) else { break };
            done.push((
                i,
                match *task {
                    Task::Unstated(k) => TaskResult::Unstated(findings::unstated_condition(
                        own,
                        derivation,
                        &derivation.symbols[k],
                        outcomes,
                        consulted,
                        unstated_budget,
                    )),
                    Task::Numeric(k) => TaskResult::Numeric(numeric::cross_check(
                        derivation,
                        &derivation.steps[k],
                        &outcomes[k],
                        options,
                    )),
                },
            ));
        }
        done
    };
    let (send, receive) = mpsc::channel::<Setup<'_>>();
    let receive = Mutex::new(receive);
    let (limits, mut results, (inputs, inputs_finding)) = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..helpers)
            .map(|h| {
                let (receive, outcomes_cell, run) = (&receive, &outcomes_cell, &run);
                scope.spawn(move || {
                    let limits = if h == 0 && options.limits {
                        declared_limits(derivation, options)
                    } else {
                        Vec::new()
                    };
                    // The setup arrives once the exact verdicts are in the cell.
                    let received = receive.lock().map(|r| r.recv());
                    let done = match (received, outcomes_cell.get()) {
                        (Ok(Ok(mut own)), Some(outcomes)) => run(&mut own, outcomes),
                        _ => Vec::new(),
                    };
                    (limits, done)
                })
            })
            .collect();
        let outcomes: Vec<(step::Outcome, Consulted)> = derivation
            .steps
            .iter()
            .map(|s| {
                setup.cx.take_consulted();
                let outcome = step::check_step(setup, s);
                (outcome, setup.cx.take_consulted())
            })
            .collect();
        let outcomes = outcomes_cell.get_or_init(|| outcomes.into_iter().unzip());
        for _ in 0..helpers {
            // A helper that has gone has nothing left to receive.
            let _ = send.send(setup.clone());
        }
        // Cheap once the verdicts have lowered every relation.
        let inputs = consistency::check_inputs(setup);
        let mut own = setup.clone();
        let mut results = run(&mut own, outcomes);
        let mut limits = Vec::new();
        for h in handles {
            let (l, done) = h.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
            limits.extend(l);
            results.extend(done);
        }
        (limits, results, inputs)
    });
    results.sort_by_key(|(i, _)| *i);
    let (outcomes, _) = outcomes_cell.into_inner().unwrap_or_default();
    let mut numerics: Vec<Option<NumericReport>> = vec![None; derivation.steps.len()];
    let mut unstated = Vec::new();
    for ((_, r), task) in results.into_iter().zip(&tasks) {
        match (r, task) {
            (TaskResult::Numeric(n), Task::Numeric(k)) => numerics[*k] = n,
            (TaskResult::Unstated(f), _) => unstated.extend(f),
            _ => {}
        }
    }
    Done {
        outcomes,
        numerics,
        unstated,
        limits,
        inputs,
        inputs_finding,
    }
}

/// The declared limits, on a setup of their own (they need no verdict).
fn declared_limits(derivation: &Derivation, options: &Options) -> Vec<LimitReport> {
    let mut own = Setup::new(derivation);
    own.search_counterexamples = options.counterexamples;
    own.work = WorkBudget::new(STEP_WORK, LIMITS_WORK);
    derivation
        .limits
        .iter()
        .map(|l| limits::check_limit(&mut own, l, options))
        .collect()
}
