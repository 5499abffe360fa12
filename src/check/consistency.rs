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

use super::counterexample::{find_point, point_values, Searched};
use super::linear::{infeasible, Fact};
use super::report::{Finding, FindingKind, InputsReport, InputsStatus};
use super::setup::Kind;
use super::setup::{Normal, Setup, STEP_WORK};
use crate::algebra::context::{RatFun, VarKind};
use crate::algebra::interval::{Interval, PointEvaluator};
use crate::algebra::lower::Condition;
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Justification, Quantifier, RelOp, Relation};
use rug::Rational;
use std::collections::BTreeMap;
use std::collections::HashMap;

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
    /// `for all X in [LO, HI]`, for a quantified given step.
    quantifier: Option<&'d Quantifier>,
}

/// Points tried for inputs quantified with `for all` (each a new search).
const QUANTIFIED_ATTEMPTS: u64 = 24;

/// Pieces the range of a `for all` is cut into to enclose its relation.
const RANGE_PIECES: u32 = 64;

/// `d ⋈ 0` as a linear fact in the symbols, when it is one: the numerator
/// of degree at most 1 in symbols only, over a constant denominator.
fn linear_fact(setup: &Setup<'_>, n: &Normal) -> Option<Fact> {
    if n.kind == Kind::Ne {
        return None;
    }
    let den = n.d.den.as_constant()?;
    let scale = if den < 0 {
        Rational::from(-1)
    } else {
        Rational::from(1)
    };
    let mut coefficients = BTreeMap::new();
    let mut constant = Rational::new();
    for (m, c) in n.d.num.terms() {
        let c = &scale * c.to_rational();
        match m.factors() {
            [] => constant = c,
            [(v, 1)] if matches!(setup.cx.kind(*v), VarKind::Symbol { .. }) => {
                coefficients.insert(*v, c);
            }
            _ => return None,
        }
    }
    Some(Fact {
        coefficients,
        constant,
        strict: n.kind == Kind::Lt,
        equation: n.kind == Kind::Eq,
    })
}

/// Why the linear inputs, with the signs of their symbols, have no common
/// solution, when Fourier–Motzkin elimination shows it.
fn linear_contradiction(setup: &Setup<'_>, linear: &[(String, Fact)]) -> Option<String> {
    // Alone, each fact was already checked against the signs.
    if linear.len() < 2 {
        return None;
    }
    let mut facts: Vec<Fact> = linear.iter().map(|(_, f)| f.clone()).collect();
    let mut symbols: Vec<Var> = facts
        .iter()
        .flat_map(|f| f.coefficients.keys().copied())
        .collect();
    symbols.sort_unstable();
    symbols.dedup();
    let mut signs = Vec::new();
    for &v in &symbols {
        let sign = setup.cx.declared_sign(v);
        let (coefficient, strict, equation) = if sign == SignSet::ZERO {
            (1, false, true)
        } else if sign.within(SignSet::NONNEG) {
            (-1, sign == SignSet::POS, false)
        } else if sign.within(SignSet::NONPOS) {
            (1, sign == SignSet::NEG, false)
        } else {
            continue;
        };
        facts.push(Fact {
            coefficients: BTreeMap::from([(v, Rational::from(coefficient))]),
            constant: Rational::new(),
            strict,
            equation,
        });
        signs.push(format!("{} {sign}", setup.display(v)));
    }
    if !infeasible(&facts) {
        return None;
    }
    let names: Vec<String> = linear
        .iter()
        .map(|(n, _)| {
            if n.starts_with("the assumption") {
                n.clone()
            } else {
                format!("step {n}")
            }
        })
        .collect();
    Some(format!(
        "no admissible point satisfies {}{}: eliminating the symbols one at a time \
         (Fourier–Motzkin, exact) ends in a false relation between numbers",
        names.join(", "),
        if signs.is_empty() {
            String::new()
        } else {
            format!(" with {}", signs.join(", "))
        }
    ))
}

/// The signs the values of `x` take.
fn signs_of(x: &Interval) -> SignSet {
    let mut s = SignSet::EMPTY;
    if x.lo < 0 {
        s = s.union(SignSet::NEG);
    }
    if x.lo <= 0 && x.hi >= 0 {
        s = s.union(SignSet::ZERO);
    }
    if x.hi > 0 {
        s = s.union(SignSet::POS);
    }
    s
}

/// Whether `normal` holds at `point` for every value of `var` in
/// `[lo, hi]`: the range, taken at the point and widened outward, is cut
/// into pieces on each of which an exact interval enclosure of the
/// relation's difference has the right sign. A proof when it says yes.
fn holds_over_range(
    setup: &Setup<'_>,
    point: &HashMap<Var, Interval>,
    var: Var,
    range: (&RatFun, &RatFun),
    normal: &Normal,
) -> bool {
    let mut ev = PointEvaluator::strict(&setup.cx, point);
    let (Some(lo), Some(hi)) = (ev.ratfun(range.0), ev.ratfun(range.1)) else {
        return false;
    };
    let (from, to) = (lo.lo, hi.hi);
    if from > to {
        return false;
    }
    let width = Rational::from(&to - &from);
    (0..RANGE_PIECES).all(|k| {
        let at = |j: u32| &from + Rational::from(&width * j) / RANGE_PIECES;
        let mut here = point.clone();
        here.insert(
            var,
            Interval {
                lo: at(k),
                hi: at(k + 1),
            },
        );
        let mut ev = PointEvaluator::strict(&setup.cx, &here);
        matches!(ev.ratfun(&normal.d), Some(x) if signs_of(&x).within(normal.kind.true_signs()))
    })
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
            quantifier: s.quantifier.as_ref(),
        })
        .collect();
    for a in &derivation.assumptions {
        let index = setup.assumed.iter().position(|(n, _)| *n == a.name.value);
        inputs.push(Input {
            name: format!("the assumption \"{}\"", a.name.value),
            relation: &a.relation,
            assumption: index,
            quantifier: None,
        });
    }
    inputs
}

/// The inputs' report, and a finding when they are not shown consistent.
type Checked = (InputsReport, Option<Finding>);

/// A verdict on the inputs reached before a witness is searched for.
enum Settled {
    /// An exact argument shows they cannot hold together.
    Inconsistent(String),
    /// They cannot be evaluated well enough to search.
    NotShown(String),
}

impl Settled {
    fn report(self, names: Vec<String>) -> Checked {
        match self {
            Settled::Inconsistent(reason) => inconsistent(names, reason),
            Settled::NotShown(reason) => not_shown(names, reason),
        }
    }
}

/// What a witness point must satisfy: the unquantified given steps, with
/// the side conditions of every input.
struct Constraints {
    normals: Vec<Normal>,
    /// The name of each relation in `normals`.
    given_names: Vec<String>,
    conditions: Vec<Condition>,
    /// The symbols the inputs mention, for the witness.
    symbols: Vec<String>,
}

/// A quantified input: its variable, its range and its relation.
type QuantifiedInput = (Var, RatFun, RatFun, Normal);

/// Check the inputs; the report, and a finding when they are not shown
/// consistent.
pub(super) fn check_inputs(setup: &mut Setup<'_>) -> Checked {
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
    let settled = constraints(setup, &inputs).and_then(|constraints| {
        quantified_inputs(setup, &inputs).map(|quantified| (constraints, quantified))
    });
    let (mut constraints, quantified) = match settled {
        Ok(v) => v,
        Err(settled) => return settled.report(names),
    };
    let (found, attempt) = search_witness(setup, &constraints, &quantified);
    if found.point.is_none() && setup.cx.work_exhausted() {
        return not_shown(
            names,
            "the search for a point where every input holds reached the work limit of exact \
             arithmetic"
                .into(),
        );
    }
    let verified = found.point.as_ref().is_some_and(|point| {
        quantified
            .iter()
            .all(|(var, lo, hi, n)| holds_over_range(setup, point, *var, (lo, hi), n))
    });
    match found.point {
        Some(_) if !verified => {
            let steps: Vec<String> = inputs
                .iter()
                .filter_map(|i| i.quantifier.map(|q| format!("step {} ({q})", i.name)))
                .collect();
            not_shown(
                names,
                format!(
                    "no point was found at which {} holds over the whole range ({} points \
                     tried, each decided with exact interval enclosures on {RANGE_PIECES} \
                     pieces of the range)",
                    steps.join(" and "),
                    attempt + 1
                ),
            )
        }
        Some(point) => {
            // A bound variable has no value of its own.
            constraints.symbols.retain(|name| {
                !inputs
                    .iter()
                    .any(|i| i.quantifier.is_some_and(|q| q.variable.value == *name))
            });
            let witness = point_values(setup, &point, &constraints.symbols);
            let report = InputsReport {
                status: InputsStatus::Consistent,
                inputs: names,
                witness,
                explanation: if quantified.is_empty() {
                    "every given step, assume fact and side condition holds at this point of \
                     the declared domains (decided with exact rational intervals)"
                        .into()
                } else {
                    format!(
                        "every given step, assume fact and side condition holds at this point \
                         of the declared domains, the quantified ones for every value of their \
                         range (decided with exact rational intervals, the range in \
                         {RANGE_PIECES} pieces)"
                    )
                },
            };
            (report, None)
        }
        None => not_shown(names, no_witness_reason(&found, &constraints.given_names)),
    }
}

/// Lower every input once, settling the inputs inconsistent when one of
/// them, or their linear facts together, cannot hold.
fn constraints(setup: &mut Setup<'_>, inputs: &[Input<'_>]) -> Result<Constraints, Settled> {
    let mut out = Constraints {
        normals: Vec::new(),
        given_names: Vec::new(),
        conditions: Vec::new(),
        symbols: Vec::new(),
    };
    // A relation given twice constrains the point once.
    let mut seen: Vec<String> = Vec::new();
    let mut linear: Vec<(String, Fact)> = Vec::new();
    for input in inputs {
        let text = input.relation.to_string();
        if seen.contains(&text) {
            continue;
        }
        seen.push(text);
        input.relation.collect_symbols(&mut out.symbols);
        let Ok((normal, cs)) = setup.normal_cached(input.relation) else {
            return Err(Settled::NotShown(format!(
                "{} is too large to evaluate exactly",
                input.name
            )));
        };
        if let Some(reason) = contradiction(setup, input, &normal, &cs) {
            return Err(Settled::Inconsistent(reason));
        }
        if input.quantifier.is_none() {
            if let Some(fact) = linear_fact(setup, &normal) {
                linear.push((input.name.clone(), fact));
            }
        }
        // The `assume` facts in the context are checked by the point search
        // itself; the rest are relations the point must satisfy.
        // A quantified step must hold for every value of its variable: a
        // point shows nothing about it, so the search leaves it out (and
        // the verdict below says so).
        if input.assumption.is_none() && input.quantifier.is_none() {
            out.normals.push(normal);
            out.given_names.push(input.name.clone());
        }
        out.conditions.extend(cs);
    }
    if let Some(reason) = linear_contradiction(setup, &linear) {
        return Err(Settled::Inconsistent(reason));
    }
    Ok(out)
}

/// The quantified inputs with their ranges lowered: each is decided over
/// its whole range at a point the search found for the others.
fn quantified_inputs(
    setup: &mut Setup<'_>,
    inputs: &[Input<'_>],
) -> Result<Vec<QuantifiedInput>, Settled> {
    let mut quantified = Vec::new();
    for input in inputs.iter().filter(|i| i.quantifier.is_some()) {
        let q = input.quantifier.expect("filtered");
        let var = setup.vars.get(&q.variable.value).copied();
        let mut l = setup.lowerer();
        let (Some(var), Ok(lo), Ok(hi)) = (var, l.lower(&q.lo), l.lower(&q.hi)) else {
            return Err(Settled::NotShown(format!(
                "the range of step {} cannot be evaluated",
                input.name
            )));
        };
        let Ok((normal, _)) = setup.normal_cached(input.relation) else {
            return Err(Settled::NotShown(format!(
                "{} is too large to evaluate exactly",
                input.name
            )));
        };
        quantified.push((var, lo, hi, normal));
    }
    Ok(quantified)
}

/// Search for a witness of the constraints; while the quantified inputs
/// fail over their ranges at the point found, several more points are
/// tried. The search and the attempts it took.
fn search_witness(
    setup: &Setup<'_>,
    constraints: &Constraints,
    quantified: &[QuantifiedInput],
) -> (Searched, u64) {
    let (normals, conditions) = (&constraints.normals, &constraints.conditions);
    let mut found = find_point(setup, normals, conditions, SEED, |_| true);
    let mut attempt = 0;
    while let Some(point) = &found.point {
        let all = quantified
            .iter()
            .all(|(var, lo, hi, n)| holds_over_range(setup, point, *var, (lo, hi), n));
        if all || attempt == QUANTIFIED_ATTEMPTS {
            break;
        }
        attempt += 1;
        found = find_point(setup, normals, conditions, SEED + attempt, |_| true);
    }
    (found, attempt)
}

/// Why no witness was found, naming the equations no symbol could be
/// solved for: points meet those only by chance, and they are where to
/// look.
fn no_witness_reason(found: &Searched, given_names: &[String]) -> String {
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
    format!(
        "no point of the declared domains was found at which every given step and \
         assume fact holds ({} points drawn{unsolved}), and no contradiction among \
         them was proved: the derived steps may be vacuous",
        found.drawn
    )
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

fn inconsistent(inputs: Vec<String>, reason: String) -> Checked {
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

fn not_shown(inputs: Vec<String>, reason: String) -> Checked {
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
