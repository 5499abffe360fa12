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

use super::report::{NumericReport, Verdict};
use super::step::Outcome;
use super::Options;
use crate::syntax::ast::{
    Constant, Expr, ExprKind, Func, Justification, RelOp, Relation, RuleKind, SignClass, Step,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rug::float::Constant as MpfrConstant;
use rug::ops::Pow;
use rug::Float;
use std::collections::HashMap;

use super::setup::Setup;

/// Precision of the magnitudes: they only scale the tolerance, which has
/// 2⁴⁰ of headroom, so a few bits suffice and keep the cost down.
const MAG: u32 = 24;

/// A value and an upper bound of the magnitudes it was computed from.
#[derive(Clone, Debug)]
struct Num {
    value: Float,
    magnitude: Float,
}

type Env = HashMap<String, Float>;

fn eval(e: &Expr, env: &Env, prec: u32) -> Option<Num> {
    let num = |v: Float| {
        let m = Float::with_val(MAG, v.abs_ref());
        Num {
            value: v,
            magnitude: m,
        }
    };
    Some(match &e.kind {
        ExprKind::Number(q) => num(Float::with_val(prec, q)),
        ExprKind::Symbol(s) => num(env.get(s)?.clone()),
        ExprKind::Neg(a) => {
            let a = eval(a, env, prec)?;
            Num {
                value: -a.value,
                magnitude: a.magnitude,
            }
        }
        ExprKind::Add(a, b) | ExprKind::Sub(a, b) => {
            let (a, b) = (eval(a, env, prec)?, eval(b, env, prec)?);
            let value = if matches!(e.kind, ExprKind::Add(..)) {
                Float::with_val(prec, &a.value + &b.value)
            } else {
                Float::with_val(prec, &a.value - &b.value)
            };
            Num {
                value,
                magnitude: Float::with_val(MAG, &a.magnitude + &b.magnitude),
            }
        }
        ExprKind::Mul(a, b) => {
            let (a, b) = (eval(a, env, prec)?, eval(b, env, prec)?);
            Num {
                value: Float::with_val(prec, &a.value * &b.value),
                magnitude: Float::with_val(MAG, &a.magnitude * &b.magnitude),
            }
        }
        ExprKind::Div(a, b) => {
            let (a, b) = (eval(a, env, prec)?, eval(b, env, prec)?);
            if b.value.is_zero() {
                return None;
            }
            let babs = Float::with_val(MAG, b.value.abs_ref());
            Num {
                value: Float::with_val(prec, &a.value / &b.value),
                magnitude: Float::with_val(MAG, &a.magnitude / &babs),
            }
        }
        ExprKind::Pow(a, n) => {
            let a = eval(a, env, prec)?;
            if n.value < 0 && a.value.is_zero() {
                return None;
            }
            let n = n.value as i32;
            if n == 2 {
                return Some(Num {
                    value: Float::with_val(prec, a.value.square_ref()),
                    magnitude: Float::with_val(MAG, a.magnitude.square_ref()),
                });
            }
            let magnitude = if n >= 0 {
                Float::with_val(MAG, (&a.magnitude).pow(n))
            } else {
                Float::with_val(MAG, a.value.abs_ref()).pow(n)
            };
            Num {
                value: Float::with_val(prec, (&a.value).pow(n)),
                magnitude,
            }
        }
        ExprKind::Call(f, a) => {
            let a = eval(a, env, prec)?;
            match f.value {
                Func::Abs => Num {
                    value: a.value.abs(),
                    magnitude: a.magnitude,
                },
                Func::Sqrt => {
                    if a.value.is_sign_negative() && !a.value.is_zero() {
                        return None;
                    }
                    Num {
                        value: a.value.sqrt(),
                        magnitude: a.magnitude.sqrt(),
                    }
                }
            }
        }
    })
}

/// `lhs − rhs`, oriented as the exact layer's normal form.
fn difference(r: &Relation, env: &Env, prec: u32) -> Option<Num> {
    let (l, rr) = (eval(&r.lhs, env, prec)?, eval(&r.rhs, env, prec)?);
    let (a, b) = match r.op.value {
        RelOp::Gt | RelOp::Ge => (rr, l),
        _ => (l, rr),
    };
    Some(Num {
        value: Float::with_val(prec, &a.value - &b.value),
        magnitude: Float::with_val(MAG, &a.magnitude + &b.magnitude),
    })
}

fn sample(setup: &Setup<'_>, rng: &mut ChaCha8Rng, extreme: bool, prec: u32) -> Env {
    let mut env = Env::new();
    for d in &setup.derivation.symbols {
        let value = if let Some(c) = &d.constant {
            match c.value {
                Constant::Pi => Float::with_val(prec, MpfrConstant::Pi),
            }
        } else if d.domain.value.integer {
            Float::with_val(prec, rng.random_range(1..=3))
        } else {
            // m·2^e with 2^±996 ≈ 10^±300: exact and cheap to form.
            let exponent: i32 = if extreme {
                rng.random_range(-996..=996)
            } else {
                rng.random_range(-3..=3)
            };
            let mantissa: f64 = rng.random_range(1.0..2.0);
            let mut v = Float::with_val(prec, mantissa) << exponent;
            let sign = d.domain.value.sign;
            let may_zero = matches!(
                sign,
                SignClass::Nonnegative | SignClass::Nonpositive | SignClass::Real
            );
            if may_zero && rng.random_bool(0.1) {
                v = Float::new(prec);
            }
            let negative = match sign {
                SignClass::Negative | SignClass::Nonpositive => true,
                SignClass::Nonzero | SignClass::Real => rng.random_bool(0.5),
                _ => false,
            };
            if negative {
                -v
            } else {
                v
            }
        };
        env.insert(d.name.value.clone(), value);
    }
    env
}

/// Solve an equation linear in `name` numerically: directly when it reads
/// `name = e`, else by a secant whose step is chosen so the change in the
/// equation is not lost to rounding (terms may differ by 10⁶⁰⁰).
fn solve_linear(r: &Relation, name: &str, env: &Env, prec: u32) -> Option<Float> {
    let is_name = |e: &Expr| matches!(&e.kind, ExprKind::Symbol(s) if s == name);
    if r.op.value == RelOp::Eq {
        if is_name(&r.lhs) {
            return Some(eval(&r.rhs, env, prec)?.value);
        }
        if is_name(&r.rhs) {
            return Some(eval(&r.lhs, env, prec)?.value);
        }
    }
    let mut at = env.clone();
    at.insert(name.to_string(), Float::with_val(prec, 0));
    let f0 = difference(r, &at, prec)?;
    for k in (0..=64).flat_map(|i| [i * 128, -(i * 128)]) {
        let h = Float::with_val(prec, Float::i_exp(1, k));
        at.insert(name.to_string(), h.clone());
        let fh = difference(r, &at, prec)?;
        let change = Float::with_val(prec, &fh.value - &f0.value);
        let floor = Float::with_val(prec, &f0.magnitude + &fh.magnitude) >> (prec / 2);
        if Float::with_val(prec, change.abs_ref()) > floor {
            let slope = change / &h;
            return Some(-Float::with_val(prec, &f0.value / &slope));
        }
    }
    None
}

fn relative(value: &Float, scale: &Float, prec: u32) -> Float {
    if scale.is_zero() {
        Float::new(prec)
    } else {
        Float::with_val(prec, value.abs_ref()) / scale
    }
}

/// The relative residual of `d_S − k·m·d_P` at one point.
fn residual(step: &Step, premises: &[&Step], k: i8, env: &Env, prec: u32) -> Option<Float> {
    let Justification::Derived { rule, .. } = &step.justification else {
        return None;
    };
    let mut env_p = env.clone();
    if let RuleKind::Substitute(names) = &rule.kind {
        for name in names {
            let value = premises[1..]
                .iter()
                .find_map(|d| solve_linear(&d.relation, &name.value, env, prec))?;
            env_p.insert(name.value.clone(), value);
        }
    }
    let s = difference(&step.relation, &env_p, prec)?;
    if matches!(rule.kind, RuleKind::Identity) {
        let scale = s.magnitude.clone();
        return Some(if scale.is_zero() {
            Float::new(prec)
        } else {
            Float::with_val(prec, s.value.abs_ref()) / &scale
        });
    }
    let p = difference(&premises[0].relation, &env_p, prec)?;
    let m = match &rule.kind {
        RuleKind::Multiply(x) => eval(x, &env_p, prec)?.value,
        RuleKind::Divide(x) => {
            let x = eval(x, &env_p, prec)?.value;
            if x.is_zero() {
                return None;
            }
            Float::with_val(prec, 1 / &x)
        }
        RuleKind::Solve(v) => {
            // The solution the step states must satisfy the premise.
            let value = solve_linear(&step.relation, &v.value, &env_p, prec)?;
            let mut at = env_p.clone();
            at.insert(v.value.clone(), value);
            let p = difference(&premises[0].relation, &at, prec)?;
            return Some(relative(&p.value, &p.magnitude, prec));
        }
        _ => Float::with_val(prec, 1),
    };
    let km = if k == 1 { m } else { -m };
    let predicted = Float::with_val(prec, &km * &p.value);
    let diff = Float::with_val(prec, &s.value - &predicted);
    let scale = Float::with_val(
        prec,
        &s.magnitude + &Float::with_val(prec, km.abs_ref()) * &p.magnitude,
    );
    Some(if scale.is_zero() {
        Float::new(prec)
    } else {
        Float::with_val(prec, diff.abs_ref()) / &scale
    })
}

/// `take square roots`: the premise and `x² − y` must have the same sign.
fn same_sign_as_square(step: &Step, premise: &Step, env: &Env, prec: u32) -> Option<bool> {
    let r = &step.relation;
    let (x, y) = match (&r.lhs.kind, &r.rhs.kind) {
        (_, ExprKind::Call(_, y)) => (&r.lhs, &**y),
        (ExprKind::Call(_, y), _) => (&r.rhs, &**y),
        _ => return None,
    };
    let xv = eval(x, env, prec)?;
    let yv = eval(y, env, prec)?;
    let sq = Float::with_val(prec, xv.value.square_ref()) - &yv.value;
    let scale = Float::with_val(prec, xv.magnitude.square_ref()) + &yv.magnitude;
    let p = difference(&premise.relation, env, prec)?;
    let tol = Float::with_val(prec, Float::i_exp(1, -(prec as i32) + 40));
    let tiny = |v: &Float, m: &Float| {
        Float::with_val(prec, v.abs_ref()) <= Float::with_val(prec, m * &tol)
    };
    if tiny(&sq, &scale) || tiny(&p.value, &p.magnitude) {
        return Some(true);
    }
    Some(sq.is_sign_negative() == p.value.is_sign_negative())
}

/// Re-evaluate a derived step numerically and compare with its verdict.
pub fn cross_check(
    setup: &Setup<'_>,
    step: &Step,
    outcome: &Outcome,
    options: &Options,
) -> Option<NumericReport> {
    let Justification::Derived { premises, rule } = &step.justification else {
        return None;
    };
    let premises: Vec<&Step> = premises
        .iter()
        .filter_map(|p| setup.steps.get(p.value.as_str()).copied())
        .collect();
    let prec = options.precision;
    let seed = step
        .id
        .value
        .bytes()
        .fold(options.seed, |h, b| h.rotate_left(7) ^ b as u64);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let tol = Float::with_val(prec, Float::i_exp(1, -(prec as i32) + 40));
    let mut evaluated = 0;
    let mut max_residual = 0f64;
    let mut holds_everywhere = true;
    let mut sign_ok = true;
    for i in 0..options.points {
        let env = sample(setup, &mut rng, i % 2 == 1, prec);
        if matches!(rule.kind, RuleKind::TakeSquareRoots) {
            if let Some(ok) = same_sign_as_square(step, premises[0], &env, prec) {
                evaluated += 1;
                holds_everywhere &= ok;
            }
            continue;
        }
        if matches!(rule.kind, RuleKind::Identity) && step.relation.op.value != RelOp::Eq {
            // An inequality that holds everywhere: its sign is what to check.
            if let Some(d) = difference(&step.relation, &env, prec) {
                evaluated += 1;
                let strict = matches!(step.relation.op.value, RelOp::Lt | RelOp::Gt);
                let ok = d.value.is_sign_negative() && !d.value.is_zero()
                    || (!strict && d.value.is_zero());
                holds_everywhere &= ok;
            }
            continue;
        }
        let k = outcome.orientation.unwrap_or(1);
        let r = residual(step, &premises, k, &env, prec);
        let r_other = if outcome.orientation.is_none() {
            residual(step, &premises, -1, &env, prec)
        } else {
            None
        };
        let Some(r) = r else { continue };
        evaluated += 1;
        let best = match &r_other {
            Some(o) if *o < r => o.clone(),
            _ => r,
        };
        max_residual = max_residual.max(best.to_f64());
        if best > tol {
            holds_everywhere = false;
        }
        if outcome.verdict == Verdict::Certified
            && !matches!(rule.kind, RuleKind::Identity)
            && step.relation.op.value != RelOp::Eq
        {
            sign_ok &= multiplier_positive(rule, k, &env, prec).unwrap_or(true);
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
        max_residual,
    })
}

/// Whether `k` times the rule's multiplier is positive at `env` (`None`
/// where it is zero).
fn multiplier_positive(
    rule: &crate::syntax::ast::Rule,
    k: i8,
    env: &Env,
    prec: u32,
) -> Option<bool> {
    let m = match &rule.kind {
        RuleKind::Multiply(x) => eval(x, env, prec)?.value,
        RuleKind::Divide(x) => eval(x, env, prec)?.value,
        _ => return Some(true),
    };
    if m.is_zero() {
        return None;
    }
    Some((k == 1) != m.is_sign_negative())
}

/// The value of `e` at `env` (symbol name → value) with `prec` bits, or
/// `None` where it is undefined.
pub fn evaluate(e: &Expr, env: &HashMap<String, Float>, prec: u32) -> Option<Float> {
    eval(e, env, prec).map(|n| n.value)
}
