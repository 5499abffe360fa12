//! The numeric cross-check of a step whose exact certificate is more than
//! `d_S = k·m·d_P`: the facts of [`crate::check::claims`], evaluated with
//! MPFR at the same kind of seeded random points as the other steps.
//!
//! A fact is contradicted only by a value that is clearly of the wrong
//! sign, or clearly nonzero where it must vanish: clearly meaning beyond
//! the rounding error of its own computation, which is taken at half the
//! working precision because a square root halves the bits of a value that
//! cancels. A value within that error says nothing, either way. The
//! implication (every premise holds ⇒ the step holds) is tested at the
//! points where every premise clearly holds; the step must not clearly
//! fail there. A step that is not certified claims nothing, so it always
//! agrees.

use super::program::{log2_abs, log2_sum, Machine, Program};
use super::{copy, difference, sample, satisfies, Compiled, Evaluator, ASSUMPTION_ATTEMPTS};
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{NumericReport, Verdict};
use crate::check::step::Outcome;
use crate::check::Options;
use crate::syntax::ast::{Derivation, RelOp, SignClass, Step};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rug::ops::NegAssign;
use rug::{Assign, Float};

/// A value's sign when it is clearly nonzero: beyond `2^log_tol` times the
/// magnitudes it was computed from.
fn clear_sign(v: &Float, log_magnitude: f64, log_tol: f64) -> Option<bool> {
    if v.is_zero() || log2_abs(v) <= log_magnitude + log_tol {
        return None;
    }
    Some(v.is_sign_negative())
}

/// Whether a sign set allows a clearly positive (`negative = false`) or
/// negative value.
fn allows(signs: crate::algebra::sign::SignSet, negative: bool) -> bool {
    use crate::algebra::sign::SignSet;
    let wanted = if negative { SignSet::NEG } else { SignSet::POS };
    wanted.within(signs)
}

enum Fact {
    Sign(Program, crate::algebra::sign::SignSet),
    Ratio(Program, Program, crate::algebra::sign::SignSet),
    Zero(Program),
    Substituted {
        step: Program,
        premise: Program,
        definitions: Vec<Compiled>,
        /// Slot of each substituted symbol and whether it takes the negative
        /// root of a square.
        unknowns: Vec<(usize, bool)>,
        k: i8,
    },
}

fn compile_fact(
    derivation: &Derivation,
    claim: &Claim,
    slot: &impl Fn(&str) -> Option<usize>,
) -> Option<Fact> {
    Some(match claim {
        Claim::Sign { expr, signs } => Fact::Sign(Program::compile(expr, slot)?, *signs),
        Claim::RatioSign { num, den, signs } => Fact::Ratio(
            Program::compile(num, slot)?,
            Program::compile(den, slot)?,
            *signs,
        ),
        Claim::Equal { a, b } => Fact::Zero(Program::compile(&claims::sub(a, b), slot)?),
        Claim::Substituted {
            step,
            premise,
            definitions,
            names,
            k,
        } => Fact::Substituted {
            step: Program::compile(step, slot)?,
            premise: Program::compile(premise, slot)?,
            definitions: definitions
                .iter()
                .map(|d| Compiled::new(d, slot))
                .collect::<Option<_>>()?,
            unknowns: names
                .iter()
                .map(|n| {
                    let s = slot(n)?;
                    let negative = matches!(
                        derivation.symbols[s].domain.value.sign,
                        SignClass::Negative | SignClass::Nonpositive
                    );
                    Some((s, negative))
                })
                .collect::<Option<_>>()?,
            k: *k,
        },
    })
}

/// Scratch values for the solver, and its tolerance.
struct Scratch {
    at: Vec<Float>,
    f0: Float,
    fh: Float,
    log_tol: f64,
}

/// `out` ← a value of the symbol at `slot` that satisfies `def` at `env`
/// (the other symbols fixed): from a linear secant, or from `X² = v` with
/// the root of the sign asked for; each candidate is accepted only if the
/// equation holds there to within `log_tol`.
fn solve(
    machine: &mut Machine,
    def: &Compiled,
    (slot, negative): (usize, bool),
    env: &[Float],
    scratch: &mut Scratch,
    out: &mut Float,
) -> bool {
    if def.op != RelOp::Eq {
        return false;
    }
    let Scratch {
        at,
        f0,
        fh,
        log_tol,
    } = scratch;
    let log_tol = *log_tol;
    copy(at, env);
    at[slot].assign(0);
    let Some(m0) = difference(machine, def, at, f0) else {
        return false;
    };
    let half = f64::from(out.prec() / 2);
    for k in (0..=64).flat_map(|i| [i * 128, -(i * 128)]) {
        at[slot].assign(Float::i_exp(1, k));
        let Some(mh) = difference(machine, def, at, fh) else {
            return false;
        };
        *fh -= &*f0;
        if log2_abs(fh) <= log2_sum(m0, mh) - half {
            continue;
        }
        // Linear: x = −f0·h/(f(h) − f0); square: x² = −f0·h²/(f(h) − f0).
        // Both before either is tested, which overwrites the scratch.
        let h = at[slot].clone();
        let ratio = Float::with_val(out.prec(), &*f0 / &*fh);
        out.assign(&ratio * &h);
        out.neg_assign();
        if holds_at(machine, def, slot, out, at, f0, log_tol) {
            return true;
        }
        out.assign(&h * &h);
        *out *= &ratio;
        out.neg_assign();
        if out.is_sign_negative() && !out.is_zero() {
            return false;
        }
        out.sqrt_mut();
        if negative {
            out.neg_assign();
        }
        return holds_at(machine, def, slot, out, at, f0, log_tol);
    }
    false
}

/// Whether `def` holds to within `log_tol` with the symbol at `slot` set to
/// `x` (in `at`, which it changes); `d` is scratch.
fn holds_at(
    machine: &mut Machine,
    def: &Compiled,
    slot: usize,
    x: &Float,
    at: &mut [Float],
    d: &mut Float,
    log_tol: f64,
) -> bool {
    at[slot].assign(x);
    let Some(m) = difference(machine, def, at, d) else {
        return false;
    };
    clear_sign(d, m, log_tol).is_none()
}

/// What one fact says at one point: `None` where it cannot be evaluated,
/// else whether it holds and its relative residual (`log₂`, for the
/// facts that are identities).
fn evaluate(
    machine: &mut Machine,
    fact: &Fact,
    env: &[Float],
    scratch: &mut Scratch,
    values: &mut [Float; 3],
    log_tol: f64,
) -> Option<(bool, f64)> {
    let [a, b, c] = values;
    match fact {
        Fact::Sign(p, signs) => {
            let n = machine.run(p, env)?;
            let ok = clear_sign(n.value, n.log_magnitude, log_tol)
                .is_none_or(|negative| allows(*signs, negative));
            Some((ok, f64::NEG_INFINITY))
        }
        Fact::Ratio(num, den, signs) => {
            let n = machine.run(num, env)?;
            let num_sign = clear_sign(n.value, n.log_magnitude, log_tol);
            let d = machine.run(den, env)?;
            let den_sign = clear_sign(d.value, d.log_magnitude, log_tol);
            let ok = match (num_sign, den_sign) {
                (Some(x), Some(y)) => allows(*signs, x != y),
                _ => true,
            };
            Some((ok, f64::NEG_INFINITY))
        }
        Fact::Zero(p) => {
            let n = machine.run(p, env)?;
            let residual = log2_abs(n.value) - n.log_magnitude;
            Some((
                clear_sign(n.value, n.log_magnitude, log_tol).is_none(),
                residual,
            ))
        }
        Fact::Substituted {
            step,
            premise,
            definitions,
            unknowns,
            k,
        } => {
            let mut point: Vec<Float> = env.to_vec();
            for &(slot, negative) in unknowns {
                let solved = definitions
                    .iter()
                    .any(|d| solve(machine, d, (slot, negative), &point, scratch, c));
                if !solved {
                    return None;
                }
                point[slot].assign(&*c);
            }
            let s = machine.run(step, &point)?;
            let ms = s.log_magnitude;
            a.assign(s.value);
            let p = machine.run(premise, &point)?;
            let mp = p.log_magnitude;
            b.assign(p.value);
            if *k != 1 {
                b.neg_assign();
            }
            *a -= &*b;
            let scale = log2_sum(ms, mp);
            let residual = log2_abs(a) - scale;
            Some((clear_sign(a, scale, log_tol).is_none(), residual))
        }
    }
}

/// Whether the relation `r` clearly holds (`Some(true)`), clearly fails
/// (`Some(false)`) or neither at `env`; `None` where it is undefined.
fn clearly(
    machine: &mut Machine,
    r: &Compiled,
    env: &[Float],
    d: &mut Float,
    log_tol: f64,
) -> Option<Option<bool>> {
    let m = difference(machine, r, env, d)?;
    let sign = clear_sign(d, m, log_tol);
    Some(match (r.op, sign) {
        (RelOp::Lt | RelOp::Le | RelOp::Gt | RelOp::Ge, Some(negative)) => Some(negative),
        (RelOp::Eq, Some(_)) => Some(false),
        (RelOp::Ne, Some(_)) => Some(true),
        _ => None,
    })
}

/// The cross-check of a step with [`Claims`].
pub(super) fn cross_check(
    derivation: &Derivation,
    step: &Step,
    premises: &[&Step],
    outcome: &Outcome,
    claims: &Claims,
    options: &Options,
    slot: &impl Fn(&str) -> Option<usize>,
) -> Option<NumericReport> {
    // Nothing a point can test (a premise that holds for every value of a
    // range): no numeric report rather than an empty one.
    if claims.facts.is_empty() && !claims.implication {
        return None;
    }
    let facts: Vec<Fact> = claims
        .facts
        .iter()
        .map(|c| compile_fact(derivation, c, slot))
        .collect::<Option<_>>()?;
    let relation = Compiled::new(&step.relation, slot)?;
    let premises: Vec<Compiled> = premises
        .iter()
        .map(|p| Compiled::new(&p.relation, slot))
        .collect::<Option<_>>()?;
    let assumed: Vec<Compiled> = derivation
        .assumptions
        .iter()
        .filter_map(|a| Compiled::new(&a.relation, slot))
        .collect();
    let prec = options.precision;
    let symbols = derivation.symbols.len();
    let mut ev = Evaluator::new(prec, symbols);
    let log_tol = ev.log_tol.max(-f64::from(prec) / 2.0 + 20.0);
    let seed = step
        .id
        .value
        .bytes()
        .fold(options.seed, |h, b| h.rotate_left(7) ^ b as u64);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut env: Vec<Float> = (0..symbols).map(|_| Float::new(prec)).collect();
    let mut scratch = Scratch {
        at: (0..symbols).map(|_| Float::new(prec)).collect(),
        f0: Float::new(prec),
        fh: Float::new(prec),
        log_tol,
    };
    let mut values = [Float::new(prec), Float::new(prec), Float::new(prec)];
    let mut d = Float::new(prec);
    let certified = outcome.verdict == Verdict::Certified;
    let (mut evaluated, mut holds, mut max_residual) = (0, true, f64::NEG_INFINITY);
    for i in 0..options.points {
        let admissible = (0..ASSUMPTION_ATTEMPTS).any(|_| {
            sample(derivation, step, &mut rng, i % 2 == 1, &mut env);
            assumed
                .iter()
                .all(|a| satisfies(&mut ev.machine, a, &env, &mut d))
        });
        if !admissible {
            continue;
        }
        let mut tested = false;
        for fact in &facts {
            if let Some((ok, residual)) = evaluate(
                &mut ev.machine,
                fact,
                &env,
                &mut scratch,
                &mut values,
                log_tol,
            ) {
                tested = true;
                holds &= ok;
                max_residual = max_residual.max(residual);
            }
        }
        if claims.implication {
            let all_hold = premises
                .iter()
                .all(|p| clearly(&mut ev.machine, p, &env, &mut d, log_tol) == Some(Some(true)));
            if all_hold {
                if let Some(verdict) = clearly(&mut ev.machine, &relation, &env, &mut d, log_tol) {
                    tested = true;
                    holds &= verdict != Some(false);
                }
            }
        }
        evaluated += usize::from(tested);
    }
    Some(NumericReport {
        points: evaluated,
        precision: prec,
        agrees: !certified || holds,
        max_residual: if max_residual == f64::NEG_INFINITY {
            0.0
        } else {
            max_residual.exp2()
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::sign::SignSet;

    /// The cross-check of a certified step `1` of `source` that claims
    /// `facts`.
    fn agrees(source: &str, facts: Vec<Claim>) -> bool {
        let d = crate::syntax::parse(source).expect("parses");
        let step = &d.steps[1];
        let premises: Vec<&Step> = vec![&d.steps[0]];
        let mut outcome = Outcome::new(Verdict::Certified);
        let claims = Claims::certified(facts);
        outcome.claims = Some(claims.clone());
        let names: Vec<&str> = d.symbols.iter().map(|s| s.name.value.as_str()).collect();
        let slot = |n: &str| names.iter().position(|m| *m == n);
        let report = cross_check(
            &d,
            step,
            &premises,
            &outcome,
            &claims,
            &Options::default(),
            &slot,
        )
        .expect("compiles");
        assert!(report.points > 0);
        report.agrees
    }

    const SOURCE: &str = "symbol x \"x\" sign positive dim 1\n\
                          step 0 x < 1 given\n\
                          step 1 x < 2 from 0 by weaken\n";

    #[test]
    fn a_true_certificate_agrees_and_a_false_one_does_not() {
        let d = crate::syntax::parse(SOURCE).expect("parses");
        let step = &d.steps[1].relation;
        let premise = &d.steps[0].relation;
        let slack = claims::sub(&claims::difference(step), &claims::difference(premise));
        // (x − 2) − (x − 1) = −1 < 0: the true slack of the weakening.
        assert!(agrees(
            SOURCE,
            vec![Claim::Sign {
                expr: slack.clone(),
                signs: SignSet::NEG
            }]
        ));
        // Claimed positive, it is wrong at every point.
        assert!(!agrees(
            SOURCE,
            vec![Claim::Sign {
                expr: slack,
                signs: SignSet::POS
            }]
        ));
        // x − 1 and x − 2 are not proportional with a positive factor
        // everywhere (between 1 and 2 they differ in sign).
        assert!(!agrees(
            SOURCE,
            vec![Claim::RatioSign {
                num: claims::difference(step),
                den: claims::difference(premise),
                signs: SignSet::POS
            }]
        ));
        assert!(!agrees(
            SOURCE,
            vec![Claim::Equal {
                a: step.rhs.clone(),
                b: premise.rhs.clone()
            }]
        ));
    }

    #[test]
    fn a_step_that_fails_where_its_premise_holds_disagrees() {
        // x < 1 does not give x < 1/2: the implication fails at x = 3/4.
        let wrong = "symbol x \"x\" sign positive dim 1\n\
                     step 0 x < 1 given\n\
                     step 1 x < 1/2 from 0 by weaken\n";
        assert!(!agrees(wrong, Vec::new()));
        assert!(agrees(SOURCE, Vec::new()));
    }

    #[test]
    fn only_clear_values_have_a_sign() {
        let v = Float::with_val(64, -1e-30);
        assert_eq!(clear_sign(&v, 0.0, -50.0), None);
        assert_eq!(clear_sign(&v, -120.0, -50.0), Some(true));
        assert_eq!(clear_sign(&Float::with_val(64, 3), 2.0, -50.0), Some(false));
    }
}
