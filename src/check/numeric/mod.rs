//! The independent numeric cross-check.
//!
//! Each derived step is re-evaluated from its syntax trees with MPFR floats
//! (256 bits by default) at seeded random points of the symbols' domains,
//! half at ordinary magnitudes and half spread over 10⁻³⁰⁰ … 10³⁰⁰. It never
//! looks at the exact layer's polynomials: it evaluates the identity
//! `d_S = k·m·d_P` that the exact layer claims (or denies) directly, with an
//! error bound from the magnitudes of the terms. A certified step whose
//! identity fails numerically, or a rejected identity that holds at every
//! point, is a disagreement, reported as an internal error.

mod claims;
mod program;
mod solve;

use super::report::{NumericReport, Verdict};
use super::step::Outcome;
use super::Options;
use crate::syntax::ast::{
    Constant, Derivation, Expr, ExprKind, Justification, RelOp, Relation, Rule, RuleKind,
    SignClass, Step,
};
use program::{log2_abs, log2_sum, Machine, Program};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rug::float::Constant as MpfrConstant;
use rug::ops::{NegAssign, SubFrom};
use rug::{Assign, Float};
use solve::{solve_defining, Scratch};
use std::collections::HashMap;

/// A relation compiled for evaluation, oriented as the exact layer's normal
/// form: its [`difference`] is `lhs − rhs`, or `rhs − lhs` for `>` and `≥`.
struct Compiled {
    lhs: Program,
    rhs: Program,
    op: RelOp,
    /// The environment slot of a side that is a bare symbol.
    lhs_symbol: Option<usize>,
    rhs_symbol: Option<usize>,
}

impl Compiled {
    fn new(r: &Relation, slot: &impl Fn(&str) -> Option<usize>) -> Option<Self> {
        let bare = |e: &Expr| match &e.kind {
            ExprKind::Symbol(s) => slot(s),
            _ => None,
        };
        Some(Compiled {
            lhs: Program::compile(&r.lhs, slot)?,
            rhs: Program::compile(&r.rhs, slot)?,
            op: r.op.value,
            lhs_symbol: bare(&r.lhs),
            rhs_symbol: bare(&r.rhs),
        })
    }
}

/// The numeric state of one cross-check: registers and scratch values,
/// allocated once and reused at every point.
struct Evaluator {
    machine: Machine,
    /// `log₂` of the relative tolerance.
    log_tol: f64,
    /// The point with substituted symbols replaced by their solutions.
    env_p: Vec<Float>,
    /// The point a secant moves one symbol of.
    at: Vec<Float>,
    /// Scratch values.
    s: Float,
    p: Float,
    m: Float,
    t: Float,
    u: Float,
}

impl Evaluator {
    fn new(prec: u32, symbols: usize) -> Self {
        let f = || Float::new(prec);
        Evaluator {
            machine: Machine::new(prec),
            log_tol: -f64::from(prec) + 40.0,
            env_p: (0..symbols).map(|_| f()).collect(),
            at: (0..symbols).map(|_| f()).collect(),
            s: f(),
            p: f(),
            m: f(),
            t: f(),
            u: f(),
        }
    }
}

/// `d` of the relation at `env` into `out`; the log-magnitude, or `None`
/// where a side is undefined.
fn difference(machine: &mut Machine, r: &Compiled, env: &[Float], out: &mut Float) -> Option<f64> {
    if !machine.run_into(0, &r.lhs, env) || !machine.run_into(1, &r.rhs, env) {
        return None;
    }
    let (l, ml) = machine.result(0);
    let (rr, mr) = machine.result(1);
    match r.op {
        RelOp::Gt | RelOp::Ge => out.assign(rr - l),
        _ => out.assign(l - rr),
    }
    Some(log2_sum(ml, mr))
}

/// Draws per point before giving up on meeting the `assume` facts.
const ASSUMPTION_ATTEMPTS: usize = 64;

/// Whether the relation `r` holds at `env` (`false` where undefined). Only
/// used to pick points, so rounding at the boundary does not matter.
fn satisfies(machine: &mut Machine, r: &Compiled, env: &[Float], d: &mut Float) -> bool {
    if difference(machine, r, env, d).is_none() {
        return false;
    }
    match r.op {
        RelOp::Eq | RelOp::Approx => d.is_zero(),
        RelOp::Lt | RelOp::Gt => d.is_sign_negative() && !d.is_zero(),
        RelOp::Le | RelOp::Ge => d.is_sign_negative() || d.is_zero(),
        RelOp::Ne => !d.is_zero(),
    }
}

/// The value of `p` at `env` into `out`; `false` where it is undefined.
fn value(machine: &mut Machine, p: &Program, env: &[Float], out: &mut Float) -> bool {
    machine.run(p, env).map(|n| out.assign(n.value)).is_some()
}

fn copy(to: &mut [Float], from: &[Float]) {
    for (t, f) in to.iter_mut().zip(from) {
        t.assign(f);
    }
}

/// `log₂(|v| / 2^log_scale)`, −∞ when `v` is zero or the scale is.
fn log_relative(v: &Float, log_scale: f64) -> f64 {
    if log_scale == f64::NEG_INFINITY {
        return f64::NEG_INFINITY;
    }
    log2_abs(v) - log_scale
}

/// A random point of the symbols' domains; for a step quantified `for all
/// X in [LO, HI]`, `X` drawn in the range at that point (its ends included).
fn sample(
    derivation: &Derivation,
    step: &Step,
    rng: &mut ChaCha8Rng,
    extreme: bool,
    env: &mut [Float],
) {
    sample_domains(derivation, rng, extreme, env);
    let Some(q) = &step.quantifier else { return };
    let slot = |name: &str| derivation.symbols.iter().position(|d| d.name.value == name);
    let Some(x) = slot(&q.variable.value) else {
        return;
    };
    let (Some(lo), Some(hi)) = (
        Program::compile(&q.lo, &slot),
        Program::compile(&q.hi, &slot),
    ) else {
        return;
    };
    let prec = env[x].prec();
    let mut machine = Machine::new(prec);
    let Some(lo) = machine.run(&lo, env).map(|n| n.value.clone()) else {
        return;
    };
    let Some(hi) = machine.run(&hi, env).map(|n| n.value.clone()) else {
        return;
    };
    let t: f64 = match rng.random_range(0..8) {
        0 => 0.0,
        1 => 1.0,
        _ => rng.random_range(0.0..1.0),
    };
    let width = Float::with_val(prec, &hi - &lo);
    env[x].assign(&lo + width * t);
}

fn sample_domains(derivation: &Derivation, rng: &mut ChaCha8Rng, extreme: bool, env: &mut [Float]) {
    for (d, v) in derivation.symbols.iter().zip(env.iter_mut()) {
        if let Some(c) = &d.constant {
            match c.value {
                Constant::Pi => v.assign(MpfrConstant::Pi),
            }
            continue;
        }
        if d.domain.value.integer {
            v.assign(rng.random_range(1i32..=3));
            continue;
        }
        // m·2^e with 2^±996 ≈ 10^±300: exact and cheap to form.
        let exponent: i32 = if extreme {
            rng.random_range(-996..=996)
        } else {
            rng.random_range(-3..=3)
        };
        let mantissa: f64 = rng.random_range(1.0..2.0);
        v.assign(mantissa);
        *v <<= exponent;
        let sign = d.domain.value.sign;
        let may_zero = matches!(
            sign,
            SignClass::Nonnegative | SignClass::Nonpositive | SignClass::Real
        );
        if may_zero && rng.random_bool(0.1) {
            v.assign(0);
        }
        let negative = match sign {
            SignClass::Negative | SignClass::Nonpositive => true,
            SignClass::Nonzero | SignClass::Real => rng.random_bool(0.5),
            _ => false,
        };
        if negative {
            v.neg_assign();
        }
    }
}

/// A derived step, compiled.
struct CompiledStep {
    relation: Compiled,
    premises: Vec<Compiled>,
    /// `multiply by`/`divide by`: the expression.
    factor: Option<Program>,
    /// `substitute`: the environment slots of the substituted symbols.
    substituted: Vec<usize>,
    /// `solve for`: the slot of the unknown.
    unknown: Option<usize>,
    /// `take square roots`: `x` and `y` of `x ⋈ √y`.
    root: Option<(Program, Program)>,
}

impl CompiledStep {
    fn new(
        step: &Step,
        premises: &[&Step],
        rule: &Rule,
        slot: &impl Fn(&str) -> Option<usize>,
    ) -> Option<Self> {
        let factor = match &rule.kind {
            RuleKind::Multiply(x) | RuleKind::Divide(x) => Some(Program::compile(x, slot)?),
            _ => None,
        };
        let substituted = match &rule.kind {
            RuleKind::Substitute(names) => names
                .iter()
                .map(|n| slot(&n.value))
                .collect::<Option<_>>()?,
            _ => Vec::new(),
        };
        let unknown = match &rule.kind {
            RuleKind::Solve(v) => Some(slot(&v.value)?),
            _ => None,
        };
        let r = &step.relation;
        let root = match (&r.lhs.kind, &r.rhs.kind) {
            (_, ExprKind::Call(_, y)) => Some((&r.lhs, &**y)),
            (ExprKind::Call(_, y), _) => Some((&r.rhs, &**y)),
            _ => None,
        }
        .filter(|_| matches!(rule.kind, RuleKind::TakeSquareRoots))
        .and_then(|(x, y)| Some((Program::compile(x, slot)?, Program::compile(y, slot)?)));
        Some(CompiledStep {
            relation: Compiled::new(r, slot)?,
            premises: premises
                .iter()
                .map(|p| Compiled::new(&p.relation, slot))
                .collect::<Option<_>>()?,
            factor,
            substituted,
            unknown,
            root,
        })
    }
}

/// The relative residual of `d_S − k·m·d_P` at one point, as `log₂`, and
/// the tolerance it is held to there: the cross-check's own, widened by the
/// estimated error of any symbol solved for beyond the working precision.
fn residual(
    ev: &mut Evaluator,
    step: &CompiledStep,
    rule: &RuleKind,
    k: i8,
    env: &[Float],
) -> Option<(f64, f64)> {
    let Evaluator {
        machine,
        log_tol,
        env_p,
        at,
        s,
        p,
        m,
        t,
        u,
    } = ev;
    let prec = f64::from(s.prec());
    // Bits by which the solved values fall short of the working precision.
    let mut excess: f64 = 0.0;
    copy(env_p, env);
    for &slot in &step.substituted {
        let log_error = step.premises[1..].iter().find_map(|d| {
            let scratch = Scratch {
                at: &mut at[..],
                f0: &mut *t,
                f1: &mut *u,
            };
            solve_defining(machine, d, slot, env, scratch, m)
        })?;
        excess = excess.max(log_error + prec);
        env_p[slot].assign(&*m);
    }
    let tolerance = *log_tol + excess;
    let ms = difference(machine, &step.relation, env_p, s)?;
    if matches!(rule, RuleKind::Identity) {
        return Some((log_relative(s, ms), tolerance));
    }
    let mp = difference(machine, &step.premises[0], env_p, p)?;
    match rule {
        RuleKind::Multiply(_) | RuleKind::Divide(_) => {
            if !value(machine, step.factor.as_ref()?, env_p, m) {
                return None;
            }
            if matches!(rule, RuleKind::Divide(_)) {
                if m.is_zero() {
                    return None;
                }
                m.recip_mut();
            }
        }
        RuleKind::Solve(_) => {
            // The solution the step states must satisfy the premise.
            let unknown = step.unknown?;
            let scratch = Scratch {
                at: &mut at[..],
                f0: t,
                f1: u,
            };
            let log_error = solve_defining(machine, &step.relation, unknown, env_p, scratch, m)?;
            let tolerance = tolerance.max(*log_tol + log_error + prec);
            env_p[unknown].assign(&*m);
            let mp = difference(machine, &step.premises[0], env_p, p)?;
            return Some((log_relative(p, mp), tolerance));
        }
        _ => m.assign(1),
    }
    if k != 1 {
        m.neg_assign();
    }
    // t ← s − k·m·p
    t.assign(&*m * &*p);
    t.sub_from(&*s);
    let scale = log2_sum(ms, log2_abs(m) + mp);
    Some((log_relative(t, scale), tolerance))
}

/// `take square roots`: the premise and `x² − y` must have the same sign.
fn same_sign_as_square(ev: &mut Evaluator, step: &CompiledStep, env: &[Float]) -> Option<bool> {
    let (x, y) = step.root.as_ref()?;
    let Evaluator {
        machine, s, p, m, ..
    } = ev;
    let xn = machine.run(x, env)?;
    let mx = xn.log_magnitude;
    m.assign(xn.value);
    let yn = machine.run(y, env)?;
    let my = yn.log_magnitude;
    // s ← x² − y
    s.assign(m.square_ref());
    *s -= yn.value;
    let scale = log2_sum(2.0 * mx, my);
    let mp = difference(machine, &step.premises[0], env, p)?;
    let log_tol = ev.log_tol;
    let tiny = |v: &Float, m: f64| v.is_zero() || log2_abs(v) <= m + log_tol;
    if tiny(s, scale) || tiny(p, mp) {
        return Some(true);
    }
    Some(s.is_sign_negative() == p.is_sign_negative())
}

/// Re-evaluate a derived step numerically and compare with its verdict.
pub fn cross_check(
    derivation: &Derivation,
    step: &Step,
    outcome: &Outcome,
    options: &Options,
) -> Option<NumericReport> {
    let Justification::Derived { premises, rule } = &step.justification else {
        return None;
    };
    let premises: Vec<&Step> = premises
        .iter()
        .filter_map(|p| derivation.steps.iter().find(|s| s.id.value == p.value))
        .collect();
    let symbols = &derivation.symbols;
    let slots: HashMap<&str, usize> = symbols
        .iter()
        .enumerate()
        .map(|(i, d)| (d.name.value.as_str(), i))
        .collect();
    let slot = |name: &str| slots.get(name).copied();
    if let Some(claims) = &outcome.claims {
        return claims::cross_check(derivation, step, &premises, outcome, claims, options, &slot);
    }
    let compiled = CompiledStep::new(step, &premises, rule, &slot)?;
    let assumed: Vec<Compiled> = derivation
        .assumptions
        .iter()
        .filter_map(|a| Compiled::new(&a.relation, &slot))
        .collect();
    let prec = options.precision;
    let mut ev = Evaluator::new(prec, symbols.len());
    let seed = step
        .id
        .value
        .bytes()
        .fold(options.seed, |h, b| h.rotate_left(7) ^ b as u64);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut env: Vec<Float> = symbols.iter().map(|_| Float::new(prec)).collect();
    let mut d = Float::new(prec);
    let mut evaluated = 0;
    let mut max_log_residual = f64::NEG_INFINITY;
    let mut holds_everywhere = true;
    let mut sign_ok = true;
    for i in 0..options.points {
        // Points must satisfy the `assume` facts too; a fact that random
        // points never meet (an equation) leaves the step unevaluated.
        let admissible = (0..ASSUMPTION_ATTEMPTS).any(|_| {
            sample(derivation, step, &mut rng, i % 2 == 1, &mut env);
            assumed
                .iter()
                .all(|a| satisfies(&mut ev.machine, a, &env, &mut d))
        });
        if !admissible {
            continue;
        }
        if matches!(rule.kind, RuleKind::TakeSquareRoots) {
            if let Some(ok) = same_sign_as_square(&mut ev, &compiled, &env) {
                evaluated += 1;
                holds_everywhere &= ok;
            }
            continue;
        }
        if matches!(rule.kind, RuleKind::Identity) && step.relation.op.value != RelOp::Eq {
            // An inequality that holds everywhere: its sign is what to check.
            if let Some(log_magnitude) =
                difference(&mut ev.machine, &compiled.relation, &env, &mut d)
            {
                // A difference within rounding of zero (a + b − a with b far
                // below a) decides nothing at this precision; for a strict
                // claim, neither does an exact zero.
                let strict = matches!(step.relation.op.value, RelOp::Lt | RelOp::Gt);
                let undecided = if d.is_zero() {
                    strict
                } else {
                    log2_abs(&d) < log_magnitude + ev.log_tol
                };
                if undecided {
                    continue;
                }
                evaluated += 1;
                holds_everywhere &= d.is_sign_negative() || d.is_zero();
            }
            continue;
        }
        let k = outcome.orientation.unwrap_or(1);
        let r = residual(&mut ev, &compiled, &rule.kind, k, &env);
        let r_other = if outcome.orientation.is_none() {
            residual(&mut ev, &compiled, &rule.kind, -1, &env)
        } else {
            None
        };
        let Some((r, tolerance)) = r else { continue };
        evaluated += 1;
        // Each orientation against its own tolerance: the other may fit.
        let fits = r <= tolerance || r_other.is_some_and(|(o, tol)| o <= tol);
        let best = r_other.map_or(r, |(o, _)| o.min(r));
        max_log_residual = max_log_residual.max(best);
        if !fits {
            holds_everywhere = false;
        }
        if outcome.verdict == Verdict::Certified
            && !matches!(rule.kind, RuleKind::Identity)
            && step.relation.op.value != RelOp::Eq
        {
            sign_ok &= multiplier_positive(&mut ev, &compiled, k, &env).unwrap_or(true);
        }
    }
    let shape_only = matches!(rule.kind, RuleKind::TakeSquareRoots)
        || (matches!(rule.kind, RuleKind::Identity) && step.relation.op.value != RelOp::Eq);
    let agrees = match (outcome.verdict, outcome.orientation) {
        (Verdict::Certified, _) => holds_everywhere && sign_ok,
        // "Unproved" claims nothing the numbers could contradict; neither do
        // the sign patterns of a rejected square root or inequality.
        (Verdict::Unproved | Verdict::Given, _) => true,
        _ if shape_only => true,
        // Refuted although the identity holds (a sign failed): the numbers
        // must confirm the identity.
        (_, Some(_)) => holds_everywhere || evaluated == 0,
        // Refuted because the identity fails: some point must show it.
        (_, None) => !holds_everywhere || evaluated == 0,
    };
    Some(NumericReport {
        points: evaluated,
        precision: prec,
        agrees,
        max_residual: max_log_residual.exp2(),
    })
}

/// Whether `k` times the rule's multiplier is positive at `env` (`None`
/// where it is zero or there is no multiplier).
fn multiplier_positive(
    ev: &mut Evaluator,
    step: &CompiledStep,
    k: i8,
    env: &[Float],
) -> Option<bool> {
    let m = ev.machine.run(step.factor.as_ref()?, env)?.value;
    if m.is_zero() {
        return None;
    }
    Some((k == 1) != m.is_sign_negative())
}

/// Expressions compiled once over a fixed list of symbol names, then
/// evaluated at many points by one machine (no compilation or register
/// allocation per point).
pub struct PointEvaluator {
    programs: Vec<Program>,
    machine: Machine,
}

impl PointEvaluator {
    /// Compile `exprs` over `names` (the order of the values given to
    /// [`PointEvaluator::value`]); `None` if an expression uses another name.
    pub fn new(exprs: &[&Expr], names: &[&str], prec: u32) -> Option<Self> {
        let slot = |s: &str| names.iter().position(|n| *n == s);
        let programs = exprs
            .iter()
            .map(|e| Program::compile(e, &slot))
            .collect::<Option<Vec<_>>>()?;
        Some(PointEvaluator {
            programs,
            machine: Machine::new(prec),
        })
    }

    /// The value of the `i`-th expression at `values`, or `None` where it is
    /// undefined.
    pub fn value(&mut self, i: usize, values: &[Float]) -> Option<Float> {
        let program = self.programs.get(i)?;
        self.machine.run(program, values).map(|n| n.value.clone())
    }
}
