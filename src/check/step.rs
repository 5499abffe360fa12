//! The exact check of one derived step.
//!
//! Every rule comes down to one identity between normal forms: the step's
//! `d_S` must equal `k · m · d_P`, where `d_P` is the premise's normal form
//! (after substitution, for `substitute`), `m` is the multiplier the rule
//! names (`X` for `multiply by X`, `1/X` for `divide by X`, `1` for
//! rearrangements, `den/coefficient` for `solve for`), and `k = ±1` accounts
//! for swapped sides. The identity is decided exactly by cross-multiplication
//! in the algebra context. What remains is a sign: an inequality survives only
//! a multiplier `k·m` certified positive; an equation any multiplier, and is
//! reversible when `m ≠ 0`. `take square roots` and `identity` have their own
//! shapes, described where they are checked.

use super::claims::Claims;
use super::counterexample::{self, Tried};
use super::explain;
use super::report::{Certificate, ConditionReport, Counterexample, Implication, SignFact, Verdict};
use super::rules;
use super::setup::{normal_with, Kind, Normal, Setup};
use crate::algebra::context::RatFun;
use crate::algebra::lower::{Condition, LowerError, Requirement};
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{ExprKind, Func, Justification, RelOp, Rule, RuleKind, Step};
use rug::Rational;

/// The exact outcome of checking one step.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The verdict.
    pub verdict: Verdict,
    /// ⇔ or ⇒ when certified.
    pub implication: Option<Implication>,
    /// The checked identity and multiplier.
    pub certificate: Option<Certificate>,
    /// Side conditions met.
    pub conditions: Vec<ConditionReport>,
    /// Why not certified.
    pub reason: Option<String>,
    /// A refuting point.
    pub counterexample: Option<Counterexample>,
    /// Remarks.
    pub notes: Vec<String>,
    /// The sign `k` of the identity `d_S = k·m·d_P`, when it holds (used by
    /// the numeric cross-check).
    pub orientation: Option<i8>,
    /// For `take square roots`: whether the dropped side was certified.
    pub dropped_side_certified: Option<bool>,
    /// What the counterexample search tried, when it found nothing.
    pub tried: Option<Tried>,
    /// A rule that would prove a step its own rule does not.
    pub proving_rule: Option<String>,
    /// Whether the rule's identity `d_S = k·m·d_P` was decided false (not
    /// merely left undecided): then its residual explains the failure.
    pub identity_fails: bool,
    /// Whether the step is unproved because its check reached the work
    /// limit (its reason then says so), not because the algebra fails.
    pub too_large: bool,
    /// For the rules (`check::rules`): what the numeric cross-check
    /// tests instead of `d_S = k·m·d_P` (`None`: that identity).
    pub claims: Option<Claims>,
}

impl Outcome {
    pub(super) fn new(verdict: Verdict) -> Self {
        Outcome {
            verdict,
            implication: None,
            certificate: None,
            conditions: Vec::new(),
            reason: None,
            counterexample: None,
            notes: Vec::new(),
            orientation: None,
            dropped_side_certified: None,
            tried: None,
            proving_rule: None,
            identity_fails: false,
            too_large: false,
            claims: None,
        }
    }

    /// Search for a counterexample to a step that is not certified: refuted
    /// if one is found, else what was tried is kept for the reason.
    fn search(
        &mut self,
        setup: &mut Setup<'_>,
        premises: &[Normal],
        conclusion: &Normal,
        step: &Step,
    ) {
        let found = counterexample::search_all(setup, premises, conclusion, step);
        self.counterexample = found.counterexample;
        self.tried = found.tried;
        if self.counterexample.is_some() {
            self.verdict = Verdict::Refuted;
        }
    }

    pub(super) fn unproved(reason: impl Into<String>) -> Self {
        let mut o = Outcome::new(Verdict::Unproved);
        o.reason = Some(reason.into());
        o
    }
}

/// The rule in words, as the report shows it.
pub fn rule_words(rule: &Rule) -> String {
    match &rule.kind {
        RuleKind::Substitute(names) => format!(
            "substitute {}",
            names
                .iter()
                .map(|n| n.value.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        RuleKind::Multiply(e) => format!("multiply by {e}"),
        RuleKind::Divide(e) => format!("divide by {e}"),
        RuleKind::Add(e) => format!("add {e}"),
        RuleKind::Subtract(e) => format!("subtract {e}"),
        RuleKind::Rearrange => "rearrange".into(),
        RuleKind::CompleteSquare => "complete the square".into(),
        RuleKind::Solve(v) => format!("solve for {}", v.value),
        RuleKind::TakeSquareRoots => "take square roots".into(),
        RuleKind::Identity => "identity".into(),
        RuleKind::SplitAbs => "split abs".into(),
        RuleKind::SquareBothSides => "square both sides".into(),
        RuleKind::RaiseToPower(n) => format!("raise to power {}", n.value),
        RuleKind::RaiseToFraction(f) => format!("raise to power {}/{}", f.value.0, f.value.1),
        RuleKind::WorstCase { variable, value } => {
            format!("worst case {} = {value}", variable.value)
        }
        RuleKind::CompareCoefficients(x) => format!("compare coefficients of {}", x.value),
        RuleKind::Transitivity => "transitivity".into(),
        RuleKind::Weaken => "weaken".into(),
        RuleKind::Instance(renamings) => {
            format!("instance with {}", rules::instance::words(renamings))
        }
        RuleKind::SubstituteExpr(e) => format!("substitute {e}"),
        RuleKind::CombineRoots => "combine roots".into(),
        RuleKind::Evaluate(None) => "evaluate".into(),
        // Numerator over denominator, each exact in binary64 for any
        // tolerance written with a few digits, so `1e-3` prints as written.
        RuleKind::Evaluate(Some(t)) => format!(
            "evaluate within {:e}",
            t.value.numer().to_f64() / t.value.denom().to_f64()
        ),
    }
}

pub(super) fn lower_failed(e: LowerError) -> Outcome {
    match e {
        LowerError::UnknownSymbol(s, _) => Outcome::unproved(format!("unknown symbol `{s}`")),
        LowerError::TooLarge(_) => {
            let mut o = Outcome::unproved("the expressions grow too large to expand exactly");
            o.too_large = true;
            o
        }
    }
}

pub(super) fn condition_reports(
    setup: &Setup<'_>,
    conditions: &[Condition],
) -> Vec<ConditionReport> {
    let mut out: Vec<ConditionReport> = Vec::new();
    for c in conditions {
        // A number that meets the requirement needs no certificate worth
        // showing; one that fails it (√(−1)) must stay, and fail the step.
        if c.holds() && c.value.as_constant().is_some() {
            continue;
        }
        let report = ConditionReport {
            requirement: match c.requirement {
                Requirement::Nonzero => "≠ 0".into(),
                Requirement::Nonnegative => "≥ 0".into(),
                Requirement::Positive => "> 0".into(),
            },
            expression: c.text.clone(),
            holds: c.holds(),
            because: setup.because(&c.value),
        };
        if !out
            .iter()
            .any(|o| o.expression == report.expression && o.requirement == report.requirement)
        {
            out.push(report);
        }
    }
    out
}

/// The reason of a step whose check reached the work limit.
pub fn too_large_reason(allowance: u64) -> String {
    if allowance == 0 {
        "too large to check exactly: the derivation's work limit was spent by the steps \
         before this one (see \"Limits on input\" in derivation/README.md)"
            .to_string()
    } else {
        format!(
            "too large to check exactly: the exact algebra needs more than the work limit of \
             {allowance} units for one step (see \"Limits on input\" in derivation/README.md); \
             split the step or simplify its expressions"
        )
    }
}

/// Check one derived step exactly, within the allowance `setup.work` gives
/// it (and take what it used off that budget).
///
/// A step whose check reaches the limit is unproved with
/// [`too_large_reason`], whatever else failed on the way: past the limit
/// every operation refuses and every sign is unknown, which can make a step
/// fail but never certify it. A counterexample found is a proof and stands.
pub fn check_step(setup: &mut Setup<'_>, step: &Step) -> Outcome {
    if matches!(step.justification, Justification::Given { .. }) {
        return Outcome::new(Verdict::Given);
    }
    let allowance = setup.work.allowance();
    setup.cx.set_work_limit(allowance);
    setup.search_ran_out = false;
    let mut outcome = match &step.quantifier {
        None => check_step_within(setup, step),
        Some(q) => match setup.enter(q) {
            Some(in_force) => {
                let outcome = check_step_within(setup, step);
                setup.leave(in_force);
                outcome
            }
            None => Outcome::unproved(format!(
                "the range of `{q}` is not certified: its ends must be polynomials (such as \
                 `0`, `pi`, `pi/2`) with the upper end certified at least the lower"
            )),
        },
    };
    let exhausted = setup.cx.work_exhausted();
    setup.work.spend(setup.cx.work_used());
    if exhausted && outcome.verdict == Verdict::Unproved && setup.search_ran_out {
        let reason = outcome.reason.take().unwrap_or_default();
        outcome.reason = Some(format!(
            "{reason}; the search for a counterexample stopped at the work limit"
        ));
        outcome.too_large = true;
    } else if exhausted && outcome.verdict == Verdict::Unproved {
        outcome.reason = Some(too_large_reason(allowance));
        outcome.too_large = true;
        outcome.implication = None;
    }
    outcome
}

fn check_step_within(setup: &mut Setup<'_>, step: &Step) -> Outcome {
    let Justification::Derived { premises, rule } = &step.justification else {
        return Outcome::new(Verdict::Given);
    };
    let premise_steps: Vec<&Step> = premises
        .iter()
        .filter_map(|p| setup.steps.get(p.value.as_str()).copied())
        .collect();
    if premise_steps.len() != premises.len() {
        return Outcome::unproved("a premise is missing");
    }
    if let Some(refused) = rules::evaluate::refuse_approximate(step, &premise_steps, rule) {
        return refused;
    }
    if let Some(refused) = rules::cases::refuse_cases(step, &premise_steps, rule) {
        return refused;
    }
    if let Some(refused) = rules::unequal::refuse_unsupported(step, &premise_steps, rule) {
        return refused;
    }
    let mut outcome = match &rule.kind {
        _ if !step.cases.is_empty() => rules::cases::check(setup, step, premise_steps[0]),
        RuleKind::TakeSquareRoots if !rules::roots::is_classic(step) => {
            rules::roots::check(setup, step, premise_steps[0])
        }
        RuleKind::TakeSquareRoots => square_roots(setup, step, premise_steps[0]),
        RuleKind::Identity => identity(setup, step),
        RuleKind::SplitAbs => rules::abs::split(setup, step, premise_steps[0]),
        RuleKind::SquareBothSides => rules::power::check(setup, step, premise_steps[0], 2),
        RuleKind::RaiseToPower(n) => rules::power::check(setup, step, premise_steps[0], n.value),
        RuleKind::WorstCase { variable, value } => {
            rules::worst_case::check(setup, step, premise_steps[0], &variable.value, value)
        }
        RuleKind::CompareCoefficients(x) => {
            rules::coefficients::check(setup, step, premise_steps[0], &x.value)
        }
        RuleKind::RaiseToFraction(f) => {
            let (p, q) = f.value;
            rules::fractional_power::check(setup, step, premise_steps[0], p, q)
        }
        RuleKind::Transitivity => rules::chain::check(setup, step, &premise_steps),
        RuleKind::Weaken => rules::weaken::check(setup, step, premise_steps[0]),
        RuleKind::Instance(renamings) => {
            rules::instance::check(setup, step, premise_steps[0], renamings)
        }
        RuleKind::SubstituteExpr(e) => {
            rules::substitute_expr::check(setup, step, &premise_steps, e)
        }
        RuleKind::CombineRoots => {
            rules::combine_roots::check(setup, step, premise_steps.first().copied())
        }
        RuleKind::Evaluate(tolerance) => {
            rules::evaluate::check(setup, step, &premise_steps, tolerance.as_ref())
        }
        _ => by_multiplier(setup, step, &premise_steps, rule),
    };
    if outcome.verdict == Verdict::Certified {
        if let Some(c) = outcome.conditions.iter().find(|c| !c.holds) {
            let reason = format!(
                "cannot show that {} {} from the assumptions",
                c.expression, c.requirement
            );
            outcome.verdict = Verdict::Unproved;
            outcome.implication = None;
            outcome.reason = Some(reason);
        }
    }
    // An unproved step says what was searched, whether the evidence
    // suggests it is true, and then which rule would prove it.
    if outcome.verdict == Verdict::Unproved {
        let rule = outcome.proving_rule.as_deref();
        let more = match &outcome.tried {
            Some(tried) => Some(explain::evidence(
                tried,
                rule,
                outcome.orientation.is_some(),
            )),
            None => rule.map(str::to_string),
        };
        if let Some(more) = more {
            outcome.reason = Some(match outcome.reason.take() {
                Some(r) => format!("{r}. {}", capitalized(&more)),
                None => more,
            });
        }
    }
    outcome
}

/// `text` with its first letter in upper case, to start a sentence.
fn capitalized(text: &str) -> String {
    let mut chars = text.chars();
    chars.next().map_or_else(String::new, |first| {
        first.to_uppercase().chain(chars).collect()
    })
}

/// The multiplier a rule names, lowered; `None` for rules that have none.
fn rule_multiplier(
    setup: &mut Setup<'_>,
    rule: &Rule,
    conditions: &mut Vec<Condition>,
) -> Result<(RatFun, String), LowerError> {
    let one = || RatFun::constant(Rational::from(1));
    Ok(match &rule.kind {
        RuleKind::Multiply(e) => {
            let mut l = setup.lowerer();
            let m = l.lower(e)?;
            conditions.extend(l.take_conditions());
            (m, e.to_string())
        }
        RuleKind::Divide(e) => {
            let mut l = setup.lowerer();
            let x = l.lower(e)?;
            let mut cs = l.take_conditions();
            let certified = l.context().sign(&x);
            cs.push(Condition {
                requirement: Requirement::Nonzero,
                text: e.to_string(),
                span: e.span,
                certified,
                value: x.clone(),
            });
            conditions.extend(cs);
            if x.is_zero() {
                // The failed condition above reports the division by zero.
                return Ok((one(), "1".into()));
            }
            let m = l
                .context()
                .inv(&x)
                .map_err(|_| LowerError::TooLarge(e.span))?;
            (m, format!("1/({e})"))
        }
        _ => (one(), "1".into()),
    })
}

fn by_multiplier(setup: &mut Setup<'_>, step: &Step, premises: &[&Step], rule: &Rule) -> Outcome {
    let mut conditions = Vec::new();
    // The premise in normal form, after substitution when asked.
    let premise = match premise_normal(setup, premises, rule, &mut conditions) {
        Ok(Ok(p)) => p,
        Ok(Err(outcome)) => return searched(setup, outcome, step, premises, None),
        Err(e) => return lower_failed(e),
    };
    let conclusion = match setup.normal_cached(&step.relation) {
        Ok((n, cs)) => {
            conditions.extend(cs);
            n
        }
        Err(e) => return lower_failed(e),
    };
    let (multiplier, multiplier_text) = match &rule.kind {
        RuleKind::Solve(v) => match solve_multiplier(setup, step, &premise, &v.value) {
            Ok(Ok(m)) => m,
            Ok(Err(outcome)) => return searched(setup, outcome, step, premises, Some(&premise)),
            Err(e) => return lower_failed(e),
        },
        _ => match rule_multiplier(setup, rule, &mut conditions) {
            Ok(m) => m,
            Err(e) => return lower_failed(e),
        },
    };
    let mut outcome = if premise.kind == Kind::Ne || conclusion.kind == Kind::Ne {
        let written =
            (!matches!(rule.kind, RuleKind::Substitute(_))).then(|| &premises[0].relation);
        rules::unequal::decide(
            setup,
            &premise,
            &conclusion,
            &multiplier,
            &multiplier_text,
            step,
            written,
        )
    } else {
        decide(setup, &premise, &conclusion, &multiplier, &multiplier_text)
    };
    if outcome.verdict != Verdict::Certified
        && matches!(rule.kind, RuleKind::Rearrange | RuleKind::CompleteSquare)
    {
        if let Some(cancelled) =
            rules::factor::cancel(setup, step, premises[0], &premise, &conclusion)
        {
            outcome = cancelled;
        }
    }
    if let RuleKind::Substitute(names) = &rule.kind {
        let names: Vec<String> = names.iter().map(|n| n.value.clone()).collect();
        if outcome.verdict == Verdict::Certified
            && rules::square_substitute::was_used(setup, premises, &names)
        {
            let k = outcome.orientation.unwrap_or(1);
            outcome.claims = Some(rules::square_substitute::claims(step, premises, &names, k));
        }
    }
    outcome.conditions = condition_reports(setup, &conditions);
    // Explaining costs more than deciding: only when the reasons will be
    // read (not when re-checking under weakened signs for a verdict).
    if outcome.verdict != Verdict::Certified && setup.search_counterexamples {
        if outcome.identity_fails {
            let name = format!("({})", step.id.value);
            if let Some(r) = explain::residual(setup, &name, &premise, &conclusion, &multiplier) {
                outcome.reason = Some(format!("the rule does not give this relation: {r}"));
            }
        }
        if let Some(search_premises) = premises_for_search(setup, premises) {
            outcome.search(setup, &search_premises, &conclusion, step);
        }
        if outcome.verdict != Verdict::Refuted {
            let substituted = matches!(rule.kind, RuleKind::Substitute(_));
            outcome.proving_rule =
                explain::proving_rule(setup, Some(&premise), &conclusion, substituted);
        }
    }
    outcome
}

/// A step whose rule does not apply (`outcome` says why) is still searched
/// for a counterexample: a wrong step is refuted whatever rule it names.
fn searched(
    setup: &mut Setup<'_>,
    mut outcome: Outcome,
    step: &Step,
    premises: &[&Step],
    premise: Option<&Normal>,
) -> Outcome {
    if !setup.search_counterexamples {
        return outcome;
    }
    let Ok((conclusion, _)) = setup.normal_cached(&step.relation) else {
        return outcome;
    };
    if let Some(search_premises) = premises_for_search(setup, premises) {
        outcome.search(setup, &search_premises, &conclusion, step);
    }
    if outcome.verdict != Verdict::Refuted {
        outcome.proving_rule = explain::proving_rule(setup, premise, &conclusion, false);
    }
    outcome
}

/// The premises as the counterexample search needs them: every premise's
/// own normal form, in order (definitions included, so substituted symbols
/// get values); `None` if one cannot be lowered.
fn premises_for_search(setup: &mut Setup<'_>, premises: &[&Step]) -> Option<Vec<Normal>> {
    premises
        .iter()
        .map(|p| setup.normal(&p.relation).ok())
        .collect()
}

/// The premise's normal form; for `substitute`, the first premise with the
/// named symbols replaced by what the other premises say they equal.
fn premise_normal(
    setup: &mut Setup<'_>,
    premises: &[&Step],
    rule: &Rule,
    conditions: &mut Vec<Condition>,
) -> Result<Result<Normal, Outcome>, LowerError> {
    let RuleKind::Substitute(names) = &rule.kind else {
        let (n, cs) = setup.normal_cached(&premises[0].relation)?;
        conditions.extend(cs);
        return Ok(Ok(n));
    };
    let mut values = Vec::new();
    for name in names {
        let Some(&var) = setup.vars.get(&name.value) else {
            return Ok(Err(Outcome::unproved(format!(
                "unknown symbol `{}`",
                name.value
            ))));
        };
        let mut found = None;
        for def in &premises[1..] {
            if def.relation.op.value != RelOp::Eq {
                continue;
            }
            let n = setup.normal(&def.relation)?;
            if n.d.den.contains(var) || n.d.num.degree_in(var) != 1 {
                // `X^2 = …` gives X when the sign of X is certified.
                if let Some(value) =
                    rules::square_substitute::value(setup, def, &n, var, &name.value, conditions)?
                {
                    found = Some(value);
                    break;
                }
                continue;
            }
            let cs = n.d.num.coefficients_in(var);
            let value = RatFun {
                num: cs[0].neg(),
                den: cs[1].clone(),
            };
            let coefficient = RatFun::poly(cs[1].clone());
            let certified = setup.cx.sign(&coefficient);
            conditions.push(Condition {
                requirement: Requirement::Nonzero,
                text: format!("the coefficient of {} in ({})", name.value, def.id.value),
                span: def.relation.span,
                certified,
                value: coefficient,
            });
            let value = setup
                .cx
                .normalize(value)
                .map_err(|_| LowerError::TooLarge(def.relation.span))?;
            found = Some(value);
            break;
        }
        let Some(value) = found else {
            return Ok(Err(Outcome::unproved(format!(
                "no premise after the first is an equation that can be solved for `{}`",
                name.value
            ))));
        };
        values.push((name.value.clone(), value));
    }
    let mut l = setup.lowerer();
    for (name, value) in values {
        l.set_override(&name, value);
    }
    let n = normal_with(&mut l, &premises[0].relation)?;
    conditions.extend(l.take_conditions());
    Ok(Ok(n))
}

/// `solve for v`: the premise must be an equation linear in `v`, the step
/// `v = e` with `e` free of `v`; the multiplier is `den / coefficient`.
fn solve_multiplier(
    setup: &mut Setup<'_>,
    step: &Step,
    premise: &Normal,
    name: &str,
) -> Result<Result<(RatFun, String), Outcome>, LowerError> {
    let Some(&var) = setup.vars.get(name) else {
        return Ok(Err(Outcome::unproved(format!("unknown symbol `{name}`"))));
    };
    let r = &step.relation;
    let is_var = |e: &crate::syntax::ast::Expr| matches!(&e.kind, ExprKind::Symbol(s) if s == name);
    let other = if is_var(&r.lhs) {
        &r.rhs
    } else if is_var(&r.rhs) {
        &r.lhs
    } else {
        return Ok(Err(Outcome::unproved(format!(
            "`solve for {name}` needs the step to read `{name} = …`"
        ))));
    };
    let other_value = setup.lowerer().lower(other)?;
    if other_value.num.contains(var) || other_value.den.contains(var) {
        return Ok(Err(Outcome::unproved(format!(
            "the right-hand side still contains {name}: not solved"
        ))));
    }
    if premise.kind != Kind::Eq || premise.d.den.contains(var) || premise.d.num.degree_in(var) != 1
    {
        return Ok(Err(Outcome::unproved(format!(
            "the premise is not an equation linear in {name}"
        ))));
    }
    let coefficient = premise.d.num.coefficients_in(var)[1].clone();
    let m = setup
        .cx
        .normalize(RatFun {
            num: premise.d.den.clone(),
            den: coefficient,
        })
        .map_err(|_| LowerError::TooLarge(r.span))?;
    Ok(Ok((m, format!("1/(the coefficient of {name})"))))
}

/// Decide `d_S = k·m·d_P` and the sign conditions for the relation kinds.
fn decide(
    setup: &mut Setup<'_>,
    premise: &Normal,
    conclusion: &Normal,
    m: &RatFun,
    m_text: &str,
) -> Outcome {
    let k = match orientation(setup, premise, conclusion, m) {
        Ok(Some(k)) => k,
        Ok(None) => {
            let mut o = Outcome::unproved(
                "the rule does not give this relation: after the rule, the two sides differ \
                 from the step's by more than a rearrangement",
            );
            o.identity_fails = true;
            return o;
        }
        Err(e) => return lower_failed(e),
    };
    let km = if k == 1 { m.clone() } else { setup.cx.neg(m) };
    let sign = setup.cx.sign(&km);
    let mut outcome = Outcome::new(Verdict::Certified);
    outcome.orientation = Some(k);
    let reversed = k == -1 && premise.kind != Kind::Eq;
    match (premise.kind, conclusion.kind) {
        (Kind::Eq, Kind::Eq) => {
            let m_sign = setup.cx.sign(m);
            outcome.implication = Some(if m_sign.may_be_zero() {
                Implication::Implies
            } else {
                Implication::Equivalent
            });
            outcome.certificate = Some(identity_certificate(setup, m, m_text, k, reversed));
        }
        (Kind::Eq, _) | (_, Kind::Eq) => {
            return Outcome::unproved(
                "the rule cannot turn an equation into an inequality or back",
            );
        }
        (p, c) => {
            let certificate = identity_certificate(setup, m, m_text, k, reversed);
            // An unproved outcome that still shows the identity, which holds.
            let unproved = |reason: String| {
                let mut o = Outcome::unproved(reason);
                o.certificate = Some(certificate.clone());
                o.orientation = Some(k);
                o
            };
            if sign == SignSet::POS {
                outcome.certificate = Some(certificate.clone());
                outcome.implication = Some(if p == c {
                    Implication::Equivalent
                } else if p == Kind::Lt && c == Kind::Le {
                    Implication::Implies
                } else {
                    return Outcome::unproved("a non-strict relation cannot give a strict one");
                });
            } else if sign == SignSet::ZERO {
                return unproved(format!(
                    "the multiplier {m_text} is zero: both sides become 0 and the relation is lost"
                ));
            } else if sign.within(SignSet::NONPOS) {
                return unproved(reversal_reason(setup, m, m_text, k, sign));
            } else {
                return unproved(format!(
                    "cannot certify the sign of the multiplier {m_text} (it is {sign} under the assumptions)"
                ));
            }
        }
    }
    outcome
}

/// The sign `k = ±1` with `d_S = k·m·d_P`, `None` when neither holds; an
/// error when the product grows too large to decide.
fn orientation(
    setup: &mut Setup<'_>,
    premise: &Normal,
    conclusion: &Normal,
    m: &RatFun,
) -> Result<Option<i8>, LowerError> {
    let too_large = |_| LowerError::TooLarge(Default::default());
    let product = setup.cx.mul(m, &premise.d).map_err(too_large)?;
    for k in [1i8, -1] {
        let candidate = if k == 1 {
            product.clone()
        } else {
            setup.cx.neg(&product)
        };
        if setup
            .cx
            .equal(&conclusion.d, &candidate)
            .map_err(too_large)?
        {
            return Ok(Some(k));
        }
    }
    Ok(None)
}

/// The certificate of `d_S = k·m·d_P`: the identity and the multiplier's
/// sign.
fn identity_certificate(
    setup: &Setup<'_>,
    m: &RatFun,
    m_text: &str,
    k: i8,
    reversed: bool,
) -> Certificate {
    Certificate {
        identity: format!(
            "(step) = {}{} · (premise), both as lhs − rhs ⋈ 0{}",
            if k == 1 { "" } else { "−" },
            if m_text == "1" {
                "1".to_string()
            } else {
                format!("({m_text})")
            },
            if reversed {
                "; the relation is reversed"
            } else {
                ""
            }
        ),
        multiplier: SignFact {
            expression: m_text.to_string(),
            sign: format!(
                "{}{}",
                setup.cx.sign(m).relation(),
                if reversed { " (relation reversed)" } else { "" }
            ),
            because: setup.because(m),
        },
    }
}

/// Why an inequality fails when `k·m` is nonpositive (its sign `sign`):
/// either the step reversed the relation itself, which no such rule does,
/// or the multiplier demands a reversal the step lacks.
fn reversal_reason(setup: &Setup<'_>, m: &RatFun, m_text: &str, k: i8, sign: SignSet) -> String {
    let m_sign = setup.cx.sign(m);
    if k == -1 && m_sign.within(SignSet::NONNEG) {
        // The step reversed the relation itself: the multiplier is not what
        // is wrong.
        if m_text == "1" {
            "the step reverses the relation of the premise (as lhs − rhs, the step \
             is −1 times the premise), but this rule never reverses a relation: \
             the step must keep the premise's relation"
                .to_string()
        } else {
            let because = setup.because(m);
            let simple = m_text.chars().all(|c| c.is_alphanumeric() || c == '_');
            format!(
                "the step reverses the relation of the premise (as lhs − rhs, the \
                 step is −{} times the premise), but the multiplier {m_text} is \
                 {}{}, which keeps the direction: the step must keep the premise's \
                 relation",
                if simple {
                    m_text.to_string()
                } else {
                    format!("({m_text})")
                },
                m_sign,
                if because.is_empty() {
                    String::new()
                } else {
                    format!(" because {}", because.join(", "))
                }
            )
        }
    } else {
        format!(
            "the multiplier {} is {} here: the relation must be reversed",
            if k == 1 {
                m_text.to_string()
            } else {
                format!("−({m_text})")
            },
            sign
        )
    }
}

/// `take square roots`: the step reads `x < √y` (or `≤`), the premise must be
/// `c·(x² − y) < 0` with `c > 0` certified and `y ≥ 0`. That gives
/// `|x| < √y`, so the step follows (⇒). The dropped side `−√y < x` is then
/// examined: when it is certified from the assumptions, nothing was lost.
fn square_roots(setup: &mut Setup<'_>, step: &Step, premise_step: &Step) -> Outcome {
    let r = &step.relation;
    if r.op.value == RelOp::Eq {
        return square_roots_of_equation(setup, step, premise_step);
    }
    let (x, y, strict) = match (r.op.value, &r.lhs.kind, &r.rhs.kind) {
        (RelOp::Lt | RelOp::Le, _, ExprKind::Call(f, y)) if f.value == Func::Sqrt => {
            (&r.lhs, &**y, r.op.value == RelOp::Lt)
        }
        (RelOp::Gt | RelOp::Ge, ExprKind::Call(f, y), _) if f.value == Func::Sqrt => {
            (&r.rhs, &**y, r.op.value == RelOp::Gt)
        }
        _ => {
            return Outcome::unproved(
                "`take square roots` needs a step of the form `x < sqrt(y)` or `x <= sqrt(y)`",
            )
        }
    };
    let mut conditions = Vec::new();
    let lowered = (|| {
        let (premise, cs) = setup.normal_cached(&premise_step.relation)?;
        conditions.extend(cs);
        let (conclusion, cs) = setup.normal_cached(r)?;
        conditions.extend(cs);
        let mut l = setup.lowerer();
        let xv = l.lower(x)?;
        let yv = l.lower(y)?;
        conditions.extend(l.take_conditions());
        Ok::<_, LowerError>((premise, conclusion, xv, yv))
    })();
    let (premise, conclusion, xv, yv) = match lowered {
        Ok(v) => v,
        Err(e) => return lower_failed(e),
    };
    let squared = setup.cx.mul(&xv, &xv).and_then(|x2| setup.cx.sub(&x2, &yv));
    let Ok(squared) = squared else {
        return lower_failed(LowerError::TooLarge(r.span));
    };
    // c = d_P / (x² − y) must be a positive quantity for which the identity
    // holds; try the ratio itself.
    let ratio = setup.cx.div(&premise.d, &squared);
    let ratio_ok = match &ratio {
        Ok(c) => {
            let back = setup.cx.mul(c, &squared);
            matches!(back.map(|b| setup.cx.equal(&b, &premise.d)), Ok(Ok(true)))
        }
        Err(_) => false,
    };
    let mut outcome = Outcome::new(Verdict::Certified);
    outcome.conditions = condition_reports(setup, &conditions);
    let c = match (ratio, ratio_ok) {
        (Ok(c), true) => c,
        _ => {
            let mut o = Outcome::unproved("the premise is not of the form c·(x² − y) ⋈ 0");
            o.conditions = outcome.conditions;
            o.search(setup, std::slice::from_ref(&premise), &conclusion, step);
            return o;
        }
    };
    let c_sign = setup.cx.sign(&c);
    let premise_strict = premise.kind == Kind::Lt;
    let failure = if c_sign != SignSet::POS {
        Some(format!(
            "cannot certify that the premise is a positive multiple of x² − y (multiple {c_sign})"
        ))
    } else if strict && !premise_strict {
        Some("a non-strict premise cannot give a strict root bound".to_string())
    } else {
        None
    };
    if let Some(reason) = failure {
        let mut o = Outcome::unproved(reason);
        o.conditions = outcome.conditions;
        o.search(setup, &[premise], &conclusion, step);
        return o;
    }
    outcome.orientation = Some(1);
    outcome.implication = Some(Implication::Implies);
    outcome.certificate = Some(Certificate {
        identity: format!("(premise) = c · (({x})^2 − ({y})), and x² < y ⇔ |x| < √y"),
        multiplier: SignFact {
            expression: crate::algebra::text::ratfun_text(&setup.cx, &c),
            sign: c_sign.relation().into(),
            because: setup.because(&c),
        },
    });
    // The dropped side: x + √y > 0.
    let dropped = setup
        .lowerer()
        .lower(&crate::syntax::ast::Expr {
            kind: ExprKind::Call(
                crate::syntax::span::Spanned::new(Func::Sqrt, y.span),
                Box::new(y.clone()),
            ),
            span: y.span,
        })
        .ok()
        .and_then(|root| setup.cx.add(&xv, &root).ok());
    match dropped {
        Some(sum) if setup.cx.sign(&sum) == SignSet::POS => {
            outcome.dropped_side_certified = Some(true);
            outcome.notes.push(format!(
                "keeps only x < √y of |x| < √y (x = {x}); the dropped side −√y < x holds \
                 anyway, since x + √y > 0 because {}: the other root of the quadratic is \
                 below every admissible value, so nothing is lost under the assumptions",
                setup.because(&sum).join(", ")
            ));
        }
        _ => {
            outcome.dropped_side_certified = Some(false);
            outcome.notes.push(format!(
                "keeps only x < √y of |x| < √y (x = {x}); the dropped side −√y < x is not \
                 certified: the step is one-way"
            ))
        }
    }
    outcome
}

/// `take square roots` of an equation: from `c·(x² − y) = 0` (`c ≠ 0`) to
/// `|x| = √y`, an equivalence; `x = √y` is accepted when `x ≥ 0` is
/// certified.
fn square_roots_of_equation(setup: &mut Setup<'_>, step: &Step, premise_step: &Step) -> Outcome {
    let r = &step.relation;
    let is_sqrt = |e: &crate::syntax::ast::Expr| matches!(&e.kind, ExprKind::Call(f, _) if f.value == Func::Sqrt);
    let (other, root) = if is_sqrt(&r.rhs) {
        (&r.lhs, &r.rhs)
    } else if is_sqrt(&r.lhs) {
        (&r.rhs, &r.lhs)
    } else {
        return Outcome::unproved(
            "`take square roots` of an equation needs `abs(x) = sqrt(y)` or `x = sqrt(y)`",
        );
    };
    let ExprKind::Call(_, y) = &root.kind else {
        return Outcome::unproved("expected `sqrt(y)`");
    };
    let (x, has_abs) = match &other.kind {
        ExprKind::Call(f, inner) if f.value == Func::Abs => (&**inner, true),
        _ => (other, false),
    };
    let lowered = (|| {
        let (premise, mut cs) = setup.normal_cached(&premise_step.relation)?;
        let (conclusion, more) = setup.normal_cached(r)?;
        cs.extend(more);
        let mut l = setup.lowerer();
        let xv = l.lower(x)?;
        let yv = l.lower(y)?;
        cs.extend(l.take_conditions());
        Ok::<_, LowerError>((premise, conclusion, xv, yv, cs))
    })();
    let (premise, conclusion, xv, yv, conditions) = match lowered {
        Ok(v) => v,
        Err(e) => return lower_failed(e),
    };
    let conditions = condition_reports(setup, &conditions);
    if premise.kind != Kind::Eq {
        return Outcome::unproved(
            "the premise of a square root of an equation must be an equation",
        );
    }
    let squared = setup.cx.mul(&xv, &xv).and_then(|x2| setup.cx.sub(&x2, &yv));
    let multiple = squared.and_then(|sq| {
        let c = setup.cx.div(&premise.d, &sq)?;
        let back = setup.cx.mul(&c, &sq)?;
        Ok((c, setup.cx.equal(&back, &premise.d)?))
    });
    let c = match multiple {
        Ok((c, true)) if !setup.cx.sign(&c).may_be_zero() => c,
        _ => {
            let mut o = Outcome::unproved("the premise is not a nonzero multiple of x² − y = 0");
            o.conditions = conditions;
            o.search(setup, &[premise], &conclusion, step);
            return o;
        }
    };
    if !has_abs && !setup.cx.sign(&xv).within(SignSet::NONNEG) {
        let mut o = Outcome::unproved(format!(
            "{x} may be negative, so x² = y gives |x| = √y, not x = √y: write abs({x})"
        ));
        o.conditions = conditions;
        o.search(setup, &[premise], &conclusion, step);
        return o;
    }
    let mut o = Outcome::new(Verdict::Certified);
    o.implication = Some(Implication::Equivalent);
    o.orientation = Some(1);
    o.conditions = conditions;
    o.certificate = Some(Certificate {
        identity: format!(
            "(premise) = c · (({x})^2 − ({y})) = 0, and x² = y ⇔ |x| = √y{}",
            if has_abs {
                String::new()
            } else {
                format!(" = {x} since {x} ≥ 0")
            }
        ),
        multiplier: SignFact {
            expression: crate::algebra::text::ratfun_text(&setup.cx, &c),
            sign: setup.cx.sign(&c).relation().into(),
            because: setup.because(&c),
        },
    });
    o
}

/// `identity`: the step's `lhs − rhs` must vanish identically.
fn identity(setup: &mut Setup<'_>, step: &Step) -> Outcome {
    let (n, conditions) = match setup.normal_cached(&step.relation) {
        Ok(v) => v,
        Err(e) => return lower_failed(e),
    };
    let mut outcome = if n.kind == Kind::Eq && n.d.is_zero() {
        let mut o = Outcome::new(Verdict::Certified);
        o.implication = Some(Implication::Equivalent);
        o.orientation = Some(1);
        o.certificate = Some(Certificate {
            identity: format!("lhs − rhs reduces to 0 with {}", setup.cx.atom_rules()),
            multiplier: SignFact {
                expression: "1".into(),
                sign: "> 0".into(),
                because: Vec::new(),
            },
        });
        o
    } else if n.kind != Kind::Eq && setup.cx.sign(&n.d).within(n.kind.true_signs()) {
        let mut o = Outcome::new(Verdict::Certified);
        o.implication = Some(Implication::Equivalent);
        o.orientation = Some(1);
        let sign = setup.cx.sign(&n.d);
        // The normal form of `>` is rhs − lhs; the reader wrote lhs first.
        let sign = if matches!(step.relation.op.value, RelOp::Gt | RelOp::Ge) {
            sign.neg()
        } else {
            sign
        };
        if n.kind == Kind::Ne {
            o.claims = Some(rules::identity::claims(step, &n));
        }
        o.certificate = Some(Certificate {
            identity: "lhs − rhs has a certified sign".into(),
            multiplier: SignFact {
                expression: "lhs − rhs".into(),
                sign: sign.relation().into(),
                because: setup.because(&n.d),
            },
        });
        o
    } else {
        let mut o = if n.kind == Kind::Eq {
            Outcome::unproved(identity_failure(setup, &n))
        } else {
            rules::identity::inequality(setup, step, &n)
        };
        if o.verdict == Verdict::Certified {
            o.conditions = condition_reports(setup, &conditions);
            return o;
        }
        o.search(setup, &[], &n, step);
        o
    };
    outcome.conditions = condition_reports(setup, &conditions);
    outcome
}

/// Why `identity` failed on an equation: what `lhs − rhs` reduces to.
/// (An inequality's reason comes from [`rules::identity::inequality`],
/// which says what it tried.)
fn identity_failure(setup: &Setup<'_>, n: &Normal) -> String {
    format!(
        "lhs − rhs does not reduce to 0: with {} it reduces to {}",
        setup.cx.atom_rules(),
        explain::typeset(setup, &n.d)
    )
}
