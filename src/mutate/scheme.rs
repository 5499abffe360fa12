//! Mutating `scheme` statements: does the stability analysis tell a wrong
//! scheme from the right one, and certify only what is true of it?
//!
//! Every update relation of every scheme is changed at one place by the
//! same operators as the steps ([`super::operator`]), and the changed
//! scheme is analysed alone ([`crate::model::analyse`], exact layers only).
//! A mutant is
//!
//! - **caught** when its analysis differs from the original's: another
//!   conclusion or bound, or the scheme refused (not linear, singular) or
//!   left unproved; a certified bound must moreover pass its numeric
//!   evidence (spectral radius 1 at the bound, decay below and growth
//!   above it), else it is a **wrong certificate**, the worst outcome;
//! - **equivalent** when its amplification matrix equals the original's
//!   exactly (the scheme did not change);
//! - **same limit** when the scheme changed, its certified limit did not,
//!   and the numeric evidence of the changed scheme confirms that limit
//!   (nothing to catch: the bound is symmetric in what was swapped);
//! - **missed** otherwise: a different scheme given the same result,
//!   unconfirmed.
//!
//! The evidence agrees with a certified bound when the spectral radius is
//! 1 at the bound, at most 1 at `(1 − 10⁻³)` of it and above 1 at
//! `(1 + 10⁻³)`. The score is `caught / (mutants − equivalent − same
//! limit)`, wrong certificates counted as not caught.

use super::operator::{mutate_relation, Operator, Shape};
use crate::check::Options;
use crate::model::linear::amplification;
use crate::model::{analyse, Conclusion, SchemeReport};
use crate::syntax::ast::Derivation;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// How one mutant was judged.
#[derive(Clone, Copy, Debug)]
enum Class {
    Caught { refused: bool },
    Equivalent,
    SameLimit,
    Missed,
    WrongCertificate,
}

/// A mutant's class, with the record kept if it survives.
type Judged = (Class, SchemeSurvivor);

/// The outcome of the scheme mutants.
#[derive(Clone, Debug, Serialize)]
pub struct SchemeMutationReport {
    /// Mutants checked.
    pub mutants: usize,
    /// Analysed differently from the original.
    pub caught: usize,
    /// Of those, refused or left unproved.
    pub refused: usize,
    /// The same amplification matrix.
    pub equivalent: usize,
    /// A changed scheme whose certified limit is the original's, and the
    /// numeric evidence confirms it (`B` and `C` swapped where the bound is
    /// symmetric in them): nothing to catch.
    pub same_limit: usize,
    /// A changed scheme with the original's result, not confirmed.
    pub missed: usize,
    /// A certified bound the numeric evidence contradicts.
    pub wrong_certificates: usize,
    /// `caught / (mutants − equivalent − same_limit)`, 1 when nothing could
    /// be caught.
    pub score: f64,
    /// Every mutant not caught, and every wrong certificate.
    pub survivors: Vec<SchemeSurvivor>,
}

/// A scheme mutant that was not caught.
#[derive(Clone, Debug, Serialize)]
pub struct SchemeSurvivor {
    /// The scheme's name.
    pub scheme: String,
    /// The update's position (1-based).
    pub update: usize,
    /// The operator.
    pub operator: String,
    /// What changed.
    pub change: String,
    /// The changed relation.
    pub mutated: String,
    /// `same limit`, `missed` or `wrong certificate`.
    pub class: String,
    /// The result it got.
    pub result: String,
}

fn result_of(s: &SchemeReport) -> String {
    match (s.conclusion, s.certified) {
        (Conclusion::Bounded, true) => s.bound.clone().unwrap_or_default(),
        (Conclusion::StableForAll, true) => "stable for every value".into(),
        (Conclusion::UnstableForAll, true) => "unstable for every value".into(),
        _ => format!("unproved: {}", s.reason.clone().unwrap_or_default()),
    }
}

/// Whether a certified bound's evidence agrees with it: `Some(true)` or
/// `Some(false)`, `None` where there is none (no bound, or no values).
fn evidence_agrees(s: &SchemeReport) -> Option<bool> {
    s.evidence.as_ref().map(|e| e.agrees)
}

/// Mutate every scheme of `derivation`; `None` when it declares none.
pub fn mutate_schemes(derivation: &Derivation) -> Option<SchemeMutationReport> {
    if derivation.schemes.is_empty() {
        return None;
    }
    let options = Options {
        numeric: false,
        findings: false,
        limits: false,
        counterexamples: false,
        ..Options::default()
    };
    let alone = |d: &Derivation, i: usize, scheme: crate::syntax::scheme::SchemeDecl| {
        let mut one = d.clone();
        one.schemes = vec![scheme];
        let _ = i;
        one
    };
    let mut report = SchemeMutationReport {
        mutants: 0,
        caught: 0,
        refused: 0,
        equivalent: 0,
        same_limit: 0,
        missed: 0,
        wrong_certificates: 0,
        score: 1.0,
        survivors: Vec::new(),
    };
    // Every mutant, with what its judgement needs of the original.
    let mut originals = Vec::new();
    let mut jobs = Vec::new();
    for (i, scheme) in derivation.schemes.iter().enumerate() {
        let original_d = alone(derivation, i, scheme.clone());
        let original = analyse(&original_d, &options)?;
        originals.push(result_of(&original.schemes[0]));
        let shape = Shape::of_update(derivation);
        for (j, update) in scheme.updates.iter().enumerate() {
            for op in Operator::ALL {
                for (relation, change) in mutate_relation(&update.relation, op, &shape) {
                    jobs.push((i, j, op, relation, change));
                }
            }
        }
    }
    // Each mutant is independent: shared out among the cores, tallied in
    // order so that the report does not depend on the threads.
    let next = AtomicUsize::new(0);
    let judged: Mutex<Vec<Option<Judged>>> = Mutex::new(vec![None; jobs.len()]);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().clamp(1, 8));
    std::thread::scope(|scope| {
        for _ in 0..threads.min(jobs.len()) {
            scope.spawn(|| {
                // The originals' matrices, formed once per thread (a
                // context is not shared between threads).
                let mut models: Vec<Option<Option<crate::model::linear::LinearModel>>> =
                    (0..derivation.schemes.len()).map(|_| None).collect();
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some((i, j, op, relation, change)) = jobs.get(k) else {
                        break;
                    };
                    let scheme = &derivation.schemes[*i];
                    let original_result = &originals[*i];
                    let original_g = models[*i].get_or_insert_with(|| {
                        amplification(&alone(derivation, *i, scheme.clone()), scheme).ok()
                    });
                    let mut changed = scheme.clone();
                    changed.updates[*j].relation = relation.clone();
                    let d = alone(derivation, *i, changed.clone());
                    let same_g = match (original_g, amplification(&d, &changed).ok()) {
                        (Some(a), Some(b)) => {
                            a.g.entries
                                .iter()
                                .zip(&b.g.entries)
                                .all(|(x, y)| b.cx.equal(x, y).unwrap_or(false))
                        }
                        _ => false,
                    };
                    let Some(analysed) = analyse(&d, &options) else {
                        continue;
                    };
                    let s = &analysed.schemes[0];
                    let result = result_of(s);
                    let agrees = if s.certified {
                        evidence_agrees(s)
                    } else {
                        None
                    };
                    let class = if same_g {
                        Class::Equivalent
                    } else if agrees == Some(false) {
                        Class::WrongCertificate
                    } else if result != *original_result {
                        Class::Caught {
                            refused: !s.certified,
                        }
                    } else if agrees == Some(true) {
                        Class::SameLimit
                    } else {
                        Class::Missed
                    };
                    let survivor = SchemeSurvivor {
                        scheme: scheme.name.value.clone(),
                        update: j + 1,
                        operator: op.name().to_string(),
                        change: change.clone(),
                        mutated: relation.to_string(),
                        class: String::new(),
                        result,
                    };
                    if let Ok(mut all) = judged.lock() {
                        all[k] = Some((class, survivor));
                    }
                }
            });
        }
    });
    let judged = judged.into_inner().unwrap_or_else(|e| e.into_inner());
    for (class, mut survivor) in judged.into_iter().flatten() {
        report.mutants += 1;
        let name = match class {
            Class::Equivalent => {
                report.equivalent += 1;
                continue;
            }
            Class::Caught { refused } => {
                report.caught += 1;
                report.refused += usize::from(refused);
                continue;
            }
            Class::WrongCertificate => {
                report.wrong_certificates += 1;
                "wrong certificate"
            }
            Class::SameLimit => {
                report.same_limit += 1;
                "same limit"
            }
            Class::Missed => {
                report.missed += 1;
                "missed"
            }
        };
        survivor.class = name.to_string();
        report.survivors.push(survivor);
    }
    let judged = report.mutants - report.equivalent - report.same_limit;
    report.score = if judged == 0 {
        1.0
    } else {
        report.caught as f64 / judged as f64
    };
    Some(report)
}
