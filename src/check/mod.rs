//! Certifying a derivation step by step.
//!
//! [`check`] runs every layer over a parsed derivation and returns a
//! [`Report`]: the exact verdict of each step ([`step`]), its dimensional
//! check, an independent re-evaluation with MPFR floats ([`numeric`]), the
//! conditions the derivation relies on without stating them ([`findings`]),
//! and the declared limits ([`limits`]). Nothing here knows the note: the
//! same code certifies any derivation written in the format.

pub mod claims;
mod consistency;
pub mod counterexample;
mod exact_solve;
mod explain;
pub mod findings;
pub mod limits;
mod linear;
pub mod numeric;
pub mod report;
mod rules;
mod schedule;
pub mod setup;
pub mod step;

use crate::algebra::dimension::{dimension_of, is_zero_literal, same, Dimension, Mismatch};
use crate::syntax::ast::{Derivation, Expr, Justification, RuleKind, Step};
use crate::syntax::span::Span;
pub use report::*;
pub use rules::weaken::implies;
use setup::{display_name, domain_words, Setup};

/// Settings of a check.
#[derive(Clone, Debug)]
pub struct Options {
    /// Working precision of the numeric cross-check, in bits.
    pub precision: u32,
    /// Number of random points of the numeric cross-check per step.
    pub points: usize,
    /// Seed of the numeric cross-check.
    pub seed: u64,
    /// Whether to look for unstated conditions (re-checks every step once per
    /// symbol whose stated domain is weaker than its assumed one).
    pub findings: bool,
    /// Whether to run the numeric cross-check at all.
    pub numeric: bool,
    /// Whether to compute the declared limits.
    pub limits: bool,
    /// Whether to search steps that are not certified for a refuting point
    /// (off when only the verdicts matter, as in the mutation self-test).
    pub counterexamples: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            precision: 256,
            points: 24,
            seed: 1,
            findings: true,
            numeric: true,
            limits: true,
            counterexamples: true,
        }
    }
}

/// Check a whole derivation.
///
/// The exact verdicts come first, on the calling thread; meanwhile another
/// thread computes the limits, which do not need them. Then the numeric
/// cross-checks and the unstated-condition searches, which do, are shared
/// out among all threads from one queue, heaviest first, so that the cores
/// stay balanced whatever the derivation (`schedule`).
pub fn check(derivation: &Derivation, options: &Options) -> Report {
    let mut setup = Setup::new(derivation);
    setup.search_counterexamples = options.counterexamples;
    let schedule::Done {
        outcomes,
        numerics,
        unstated,
        limits,
        inputs,
        inputs_finding,
    } = schedule::run(derivation, options, &mut setup);
    let mut steps = Vec::with_capacity(derivation.steps.len());
    let mut findings = Vec::new();
    for ((s, outcome), numeric) in derivation.steps.iter().zip(outcomes).zip(numerics) {
        let (step, step_findings) = step_report(&setup, s, outcome, numeric);
        steps.push(step);
        findings.extend(step_findings);
    }
    mark_uncertified_premises(&mut steps);
    rules::instance::refuse_unproved_laws(&mut steps, |id| {
        derivation.steps.iter().any(|s| {
            s.id.value == id
                && matches!(
                    &s.justification,
                    Justification::Derived { rule, .. } if matches!(rule.kind, RuleKind::Instance(_))
                )
        })
    });
    // An instance refused for its premise is itself uncertified for the
    // steps that use it.
    mark_uncertified_premises(&mut steps);
    let result = result_report(derivation, &steps);
    findings.extend(inputs_finding);
    findings.extend(declaration_dimensions(&setup, derivation));
    findings.extend(unstated);
    findings.extend(findings::one_way_steps(&steps));
    findings.extend(findings::unused_given(derivation));
    Report {
        title: derivation.title.as_ref().map(|t| t.value.clone()),
        symbols: derivation.symbols.iter().map(symbol_report).collect(),
        steps,
        findings,
        limits,
        inputs,
        result,
    }
}

/// A symbol as the report lists it.
fn symbol_report(s: &crate::syntax::ast::SymbolDecl) -> SymbolReport {
    SymbolReport {
        name: s.name.value.clone(),
        display: display_name(s),
        meaning: s.meaning.value.clone(),
        assumed: domain_words(&s.domain.value),
        stated: domain_words(&s.stated.as_ref().unwrap_or(&s.domain).value),
        dimension: Dimension::from_units(&s.dimension)
            .unwrap_or_default()
            .to_string(),
    }
}

/// One step's report from its exact outcome and numeric cross-check, with
/// the findings it raises on its own (a dimension mismatch, a numeric
/// disagreement with the exact verdict).
fn step_report(
    setup: &Setup<'_>,
    s: &Step,
    outcome: step::Outcome,
    numeric: Option<NumericReport>,
) -> (StepReport, Vec<Finding>) {
    let mut findings = Vec::new();
    let dimension = dimension_report(setup, s);
    if let Some(m) = &dimension.mismatch {
        findings.push(Finding {
            kind: FindingKind::Dimension,
            subject: format!("step {}", s.id.value),
            message: m.clone(),
            steps: vec![s.id.value.clone()],
        });
    }
    if let Some(n) = &numeric {
        if !n.agrees {
            findings.push(Finding {
                kind: FindingKind::Internal,
                subject: format!("step {}", s.id.value),
                message: format!(
                    "the numeric re-evaluation ({} points at {} bits, largest residual \
                     {:.3e}) disagrees with the exact verdict `{}`: this is a bug in \
                     dtcheck, please report it",
                    n.points, n.precision, n.max_residual, outcome.verdict
                ),
                steps: vec![s.id.value.clone()],
            });
        }
    }
    let (rule, premises) = match &s.justification {
        Justification::Given { reason, .. } => (
            reason
                .as_ref()
                .map_or_else(|| "given".to_string(), |r| format!("given: {}", r.value)),
            Vec::new(),
        ),
        Justification::Derived { premises, rule } => (
            step::rule_words(rule),
            premises.iter().map(|p| p.value.clone()).collect(),
        ),
    };
    let report = StepReport {
        id: s.id.value.clone(),
        title: s.title.as_ref().map(|t| t.value.clone()),
        relation: std::iter::once(&s.relation)
            .chain(&s.cases)
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(" or "),
        verdict: outcome.verdict,
        implication: outcome.implication,
        rule,
        premises,
        certificate: outcome.certificate,
        conditions: outcome.conditions,
        reason: outcome.reason,
        counterexample: outcome.counterexample,
        notes: outcome.notes,
        uncertified_premises: Vec::new(),
        dimension,
        numeric,
    };
    (report, findings)
}

/// The declared result and whether its step is certified.
fn result_report(derivation: &Derivation, steps: &[StepReport]) -> Option<ResultReport> {
    let decl = derivation.result.as_ref()?;
    let step = derivation
        .steps
        .iter()
        .find(|s| s.id.value == decl.step.value)?;
    let report = steps.iter().find(|s| s.id == decl.step.value)?;
    let expression = match decl.side.value {
        crate::syntax::ast::Side::Lhs => &step.relation.lhs,
        crate::syntax::ast::Side::Rhs => &step.relation.rhs,
    };
    let constants: Vec<&str> = derivation
        .symbols
        .iter()
        .filter(|s| s.constant.is_some())
        .map(|s| s.name.value.as_str())
        .collect();
    let mut inputs = Vec::new();
    expression.collect_symbols(&mut inputs);
    inputs.retain(|name| !constants.contains(&name.as_str()));
    let reason = match report.verdict {
        Verdict::Certified => None,
        Verdict::Given => Some(format!(
            "step {} is given, not derived: a result must be a certified step",
            step.id.value
        )),
        v => Some(format!(
            "step {} is {}: only a certified step can be the result",
            step.id.value,
            v.as_str()
        )),
    };
    Some(ResultReport {
        of: format!(
            "{} of {}",
            match decl.side.value {
                crate::syntax::ast::Side::Lhs => "lhs",
                crate::syntax::ast::Side::Rhs => "rhs",
            },
            step.id.value
        ),
        relation: step.relation.to_string(),
        expression: expression.to_string(),
        inputs,
        certified: reason.is_none(),
        reason,
    })
}

/// Fill in each step's [`StepReport::uncertified_premises`]: a premise that
/// is refuted or unproved, and, through a premise that is certified, the
/// steps that one rests on. A wrong step's consequences are then marked as
/// resting on it, whatever their own verdicts.
fn mark_uncertified_premises(steps: &mut [StepReport]) {
    let index: std::collections::HashMap<&str, usize> = steps
        .iter()
        .enumerate()
        .map(|(i, s)| (s.id.as_str(), i))
        .collect();
    // In dependency order: premises may follow the steps that use them.
    let mut done: Vec<Option<Vec<UncertifiedPremise>>> = vec![None; steps.len()];
    fn visit(
        i: usize,
        steps: &[StepReport],
        index: &std::collections::HashMap<&str, usize>,
        done: &mut Vec<Option<Vec<UncertifiedPremise>>>,
        depth: usize,
    ) -> Vec<UncertifiedPremise> {
        if let Some(d) = &done[i] {
            return d.clone();
        }
        let mut out: Vec<UncertifiedPremise> = Vec::new();
        // The parser refuses premise cycles; the depth bound only keeps a
        // malformed report from recursing without end.
        if depth <= steps.len() {
            for p in &steps[i].premises {
                let Some(&j) = index.get(p.as_str()) else {
                    continue;
                };
                let found = match steps[j].verdict {
                    Verdict::Refuted | Verdict::Unproved => vec![UncertifiedPremise {
                        id: steps[j].id.clone(),
                        verdict: steps[j].verdict,
                    }],
                    _ => visit(j, steps, index, done, depth + 1),
                };
                for f in found {
                    if !out.contains(&f) {
                        out.push(f);
                    }
                }
            }
        }
        done[i] = Some(out.clone());
        out
    }
    let marks: Vec<Vec<UncertifiedPremise>> = (0..steps.len())
        .map(|i| visit(i, steps, &index, &mut done, 0))
        .collect();
    for (s, m) in steps.iter_mut().zip(marks) {
        s.uncertified_premises = m;
    }
}

/// Dimension findings for the `assume` facts and the limits, which are
/// checked like steps: a fact or an expected behaviour that mixes
/// dimensions states nothing physical.
fn declaration_dimensions(setup: &Setup<'_>, derivation: &Derivation) -> Vec<Finding> {
    let mut findings = Vec::new();
    for a in &derivation.assumptions {
        let r = &a.relation;
        let report = relation_dimension(setup, &r.lhs, &r.rhs, None, "the two sides");
        if let Some(message) = report.mismatch {
            findings.push(Finding {
                kind: FindingKind::Dimension,
                subject: format!("assumption \"{}\"", a.name.value),
                message,
                steps: Vec::new(),
            });
        }
    }
    for l in &derivation.limits {
        let Some(step) = setup.steps.get(l.step.value.as_str()) else {
            continue;
        };
        let side = match l.side.value {
            crate::syntax::ast::Side::Lhs => &step.relation.lhs,
            crate::syntax::ast::Side::Rhs => &step.relation.rhs,
        };
        let report = relation_dimension(
            setup,
            side,
            &l.expected,
            None,
            "the side and its expected behaviour",
        );
        if let Some(message) = report.mismatch {
            findings.push(Finding {
                kind: FindingKind::Dimension,
                subject: format!("limit \"{}\"", l.name.value),
                message,
                steps: vec![l.step.value.clone()],
            });
        }
    }
    findings
}

fn mismatch_text(source_of: impl Fn(Span) -> String, m: &Mismatch) -> String {
    if m.left.0 == m.right.0 {
        // One expression whose dimension cannot be raised as written.
        return format!(
            "{}: `{}` has dimension {}",
            m.what,
            source_of(m.left.0),
            m.left.1
        );
    }
    format!(
        "{}: `{}` has dimension {} but `{}` has dimension {}",
        m.what,
        source_of(m.left.0),
        m.left.1,
        source_of(m.right.0),
        m.right.1
    )
}

/// The dimensional check of a step: both sides, every sum inside them, and
/// for `add`/`subtract` the added term.
fn dimension_report(setup: &Setup<'_>, s: &Step) -> DimensionReport {
    if let Some(unit) = &s.relation.unit {
        return unit_dimension(setup, &s.relation, unit);
    }
    for case in &s.cases {
        let report = relation_dimension(setup, &case.lhs, &case.rhs, None, "the two sides");
        if !report.consistent {
            return report;
        }
    }
    let added = match &s.justification {
        Justification::Derived { rule, .. } => match &rule.kind {
            RuleKind::Add(x) | RuleKind::Subtract(x) => Some(x),
            _ => None,
        },
        Justification::Given { .. } => None,
    };
    relation_dimension(
        setup,
        &s.relation.lhs,
        &s.relation.rhs,
        added,
        "the two sides",
    )
}

/// The dimensional check of a relation whose number on one side carries a
/// unit: the other side must have the unit's dimension.
fn unit_dimension(
    setup: &Setup<'_>,
    r: &crate::syntax::ast::Relation,
    unit: &crate::syntax::ast::UnitSuffix,
) -> DimensionReport {
    use crate::syntax::ast::Side;
    let want = Dimension::from_units(&unit.dimension).unwrap_or_default();
    let other = if unit.side == Side::Lhs {
        &r.rhs
    } else {
        &r.lhs
    };
    match dimension_of(other, &setup.dims) {
        Ok(d) if d == want => DimensionReport {
            consistent: true,
            dimension: Some(d.to_string()),
            mismatch: None,
        },
        Ok(d) => DimensionReport {
            consistent: false,
            dimension: None,
            mismatch: Some(format!(
                "the two sides: `{other}` has dimension {d} but the unit `{}` is {want}",
                crate::syntax::display::unit_text(&unit.dimension)
            )),
        },
        Err(m) => DimensionReport {
            consistent: false,
            dimension: None,
            mismatch: Some(mismatch_text(
                |span| find_expr(other, span).unwrap_or_default(),
                &m,
            )),
        },
    }
}

/// The dimensional check of two expressions that must agree (the sides of
/// a relation, or a limit's side and its expected behaviour), every sum
/// inside them, and a term added to both.
fn relation_dimension(
    setup: &Setup<'_>,
    lhs: &Expr,
    rhs: &Expr,
    added: Option<&Expr>,
    what: &'static str,
) -> DimensionReport {
    // A mismatch names sub-expressions by span: print the one found there.
    let text_of = |span: Span| {
        [lhs, rhs]
            .into_iter()
            .chain(added)
            .find_map(|e| find_expr(e, span))
            .unwrap_or_else(|| format!("bytes {}..{}", span.start, span.end))
    };
    let sides = dimension_of(lhs, &setup.dims).and_then(|l| {
        let rd = dimension_of(rhs, &setup.dims)?;
        if !is_zero_literal(lhs) && !is_zero_literal(rhs) {
            same(what, lhs.span, l, rhs.span, rd)?;
        }
        let l = if is_zero_literal(lhs) { rd } else { l };
        if let Some(x) = added {
            let xd = dimension_of(x, &setup.dims)?;
            same("the added term and the sides", x.span, xd, lhs.span, l)?;
        }
        Ok(l)
    });
    match sides {
        Ok(d) => DimensionReport {
            consistent: true,
            dimension: Some(d.to_string()),
            mismatch: None,
        },
        Err(m) => DimensionReport {
            consistent: false,
            dimension: None,
            mismatch: Some(mismatch_text(text_of, &m)),
        },
    }
}

fn find_expr(e: &crate::syntax::ast::Expr, span: Span) -> Option<String> {
    use crate::syntax::ast::ExprKind as K;
    if e.span == span {
        return Some(e.to_string());
    }
    match &e.kind {
        K::Number(_) | K::Symbol(_) => None,
        K::Neg(a) | K::Pow(a, _) | K::Call(_, a) => find_expr(a, span),
        K::Add(a, b) | K::Sub(a, b) | K::Mul(a, b) | K::Div(a, b) => {
            find_expr(a, span).or_else(|| find_expr(b, span))
        }
    }
}
