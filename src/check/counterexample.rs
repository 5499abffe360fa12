//! Searching for a point that refutes a step.
//!
//! A step the rule does not justify may still be true; it is refuted only by
//! a concrete point where every premise holds and the step does not. Points
//! are drawn (deterministically, seeded by the step id) from the symbols'
//! domains with exact rational values; equations among the premises are
//! satisfied exactly by solving each for a variable it is linear in. Truth is
//! decided with exact rational intervals, so a reported counterexample is a
//! proof, not a floating-point impression.

use super::report::Counterexample;
use super::setup::{Kind, Normal, Setup};
use crate::algebra::context::VarKind;
use crate::algebra::interval::{Interval, PointEvaluator};
use crate::algebra::lower::Condition;
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Constant, Justification, Step};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rug::{Integer, Rational};
use std::collections::HashMap;

/// Points tried before giving up.
const ATTEMPTS: usize = 400;

/// A seed from the step id, so reports are reproducible.
fn seed(id: &str) -> u64 {
    id.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

fn random_value(rng: &mut ChaCha8Rng, sign: SignSet, integer: bool) -> Rational {
    let magnitude = if integer {
        Rational::from(rng.random_range(1..=3))
    } else if rng.random_bool(0.2) {
        Rational::from((rng.random_range(1..=3), rng.random_range(2..=4)))
    } else {
        let mantissa = [1, 2, 3, 5, 7, 11][rng.random_range(0..6)];
        let exponent: i32 = rng.random_range(-2..=2);
        let ten = Rational::from(Integer::from(Integer::u_pow_u(10, exponent.unsigned_abs())));
        if exponent < 0 {
            Rational::from(mantissa) / ten
        } else {
            Rational::from(mantissa) * ten
        }
    };
    let may_zero = sign.may_be_zero() && rng.random_bool(0.1);
    if may_zero {
        return Rational::new();
    }
    let pos = sign.intersect(SignSet::POS) != SignSet::EMPTY;
    let neg = sign.intersect(SignSet::NEG) != SignSet::EMPTY;
    let negative = match (pos, neg) {
        (true, true) => rng.random_bool(0.5),
        (false, true) => true,
        _ => false,
    };
    if negative {
        -magnitude
    } else {
        magnitude
    }
}

/// Exact text of a rational: integers and finite decimals as such, else `p/q`.
pub fn rational_text(q: &Rational) -> String {
    if *q.denom() == 1 {
        return q.numer().to_string();
    }
    let mut d = q.denom().clone();
    let (mut twos, mut fives) = (0u32, 0u32);
    while d.is_divisible_u(2) {
        d /= 2;
        twos += 1;
    }
    while d.is_divisible_u(5) {
        d /= 5;
        fives += 1;
    }
    if d == 1 && twos.max(fives) <= 30 {
        let digits = twos.max(fives);
        let scaled = Rational::from(q * Integer::from(Integer::u_pow_u(10, digits)));
        let n = scaled.numer().clone();
        let negative = n < 0;
        let s = n.abs().to_string();
        let s = format!("{:0>width$}", s, width = digits as usize + 1);
        let (int, frac) = s.split_at(s.len() - digits as usize);
        return format!("{}{int}.{frac}", if negative { "-" } else { "" });
    }
    q.to_string()
}

fn pi_enclosure() -> Interval {
    let scale = Integer::from(Integer::u_pow_u(10, 20));
    let lo = Integer::from_str_radix("314159265358979323846", 10).unwrap_or_default();
    Interval {
        lo: Rational::from((lo.clone(), scale.clone())),
        hi: Rational::from((lo + 1, scale)),
    }
}

/// For the equations among `relations`, a variable to solve each for (a
/// symbol it is linear in, not a constant, each used once), where there
/// is one.
fn solve_plan(setup: &Setup<'_>, relations: &[Normal]) -> Vec<(usize, Var)> {
    let mut plan: Vec<(usize, Var)> = Vec::new();
    // Definitions (relations after the first) first: they give values to the
    // substituted symbols that the first premise then uses.
    let order: Vec<usize> = (1..relations.len())
        .chain(0..relations.len().min(1))
        .collect();
    for i in order {
        let n = &relations[i];
        if n.kind != Kind::Eq {
            continue;
        }
        let mut candidates: Vec<Var> =
            n.d.num
                .vars()
                .into_iter()
                .filter(|v| {
                    matches!(setup.cx.kind(*v), VarKind::Symbol { .. })
                        && n.d.num.degree_in(*v) == 1
                        && !n.d.den.contains(*v)
                        && !plan.iter().any(|(_, w)| w == v)
                        && setup.decls.get(v).is_some_and(|d| d.constant.is_none())
                })
                .collect();
        // Prefer unconstrained symbols: any value solves them.
        candidates.sort_by_key(|v| {
            let d = setup.decls[v];
            (
                d.domain.value.integer,
                setup.cx.symbol_sign(*v) != SignSet::ALL,
            )
        });
        // An equation with no symbol to solve for (an identity such as
        // x = x, or one non-linear in every symbol) is left to be checked
        // exactly at each point drawn.
        if let Some(&v) = candidates.first() {
            plan.push((i, v));
        }
    }
    plan
}

/// The value of `v` that solves `relation` (linear in `v`) at `point`: an
/// exact rational, or an enclosure when the point holds enclosures (π). The
/// solution is the exact real root; an enclosure of it is rigorous.
fn solve_for(
    setup: &Setup<'_>,
    relation: &Normal,
    v: Var,
    point: &HashMap<Var, Interval>,
) -> Option<Interval> {
    let cs = relation.d.num.coefficients_in(v);
    let mut ev = PointEvaluator::new(&setup.cx, point);
    let c0 = ev.poly(&cs[0])?;
    let c1 = ev.poly(&cs[1])?;
    // v = −c0/c1, with c1 certified nonzero.
    let inv = c1.inv()?;
    let products = [
        Rational::from(&c0.lo * &inv.lo),
        Rational::from(&c0.lo * &inv.hi),
        Rational::from(&c0.hi * &inv.lo),
        Rational::from(&c0.hi * &inv.hi),
    ];
    let lo = products.iter().min()?.clone();
    let hi = products.iter().max()?.clone();
    Some(Interval { lo: -hi, hi: -lo })
}

/// Whether every value of `x` lies in `signs`.
fn decided_within(x: &Interval, signs: SignSet) -> bool {
    x.sign()
        .is_some_and(|s| SignSet::of_rational(&Rational::from(s)).within(signs))
}

/// A point of the symbols' domains where every relation of `relations`
/// holds, and every `assume` fact and every condition in `conditions`
/// (divisors nonzero, radicands nonnegative), and `accept` says yes.
///
/// Values are drawn from `seed`; equations are satisfied exactly by
/// solving each for a variable it is linear in (in an order in which the
/// coefficients are known). Every other truth is decided with exact
/// rational intervals, π included through a rational enclosure, so the
/// point found is a proof, not a floating-point impression.
pub(super) fn find_point(
    setup: &Setup<'_>,
    relations: &[Normal],
    conditions: &[Condition],
    seed: u64,
    mut accept: impl FnMut(&mut PointEvaluator<'_>) -> bool,
) -> Option<HashMap<Var, Interval>> {
    let plan = solve_plan(setup, relations);
    let solved: Vec<Var> = plan.iter().map(|(_, v)| *v).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Declaration order, so the same seed gives the same point on every run.
    let mut symbols: Vec<Var> = setup.vars.values().copied().collect();
    symbols.sort_unstable();
    'attempt: for _ in 0..ATTEMPTS {
        let mut point: HashMap<Var, Interval> = HashMap::new();
        for &v in &symbols {
            if solved.contains(&v) {
                continue;
            }
            let decl = setup.decls[&v];
            let value = match decl.constant.as_ref().map(|c| c.value) {
                Some(Constant::Pi) => pi_enclosure(),
                None => Interval::point(random_value(
                    &mut rng,
                    setup.cx.symbol_sign(v),
                    decl.domain.value.integer,
                )),
            };
            point.insert(v, value);
        }
        // Solve in passes: an equation waits until its coefficients'
        // symbols have values.
        let mut pending: Vec<(usize, Var)> = plan.clone();
        while !pending.is_empty() {
            let before = pending.len();
            let mut still = Vec::new();
            for (i, v) in pending {
                match solve_for(setup, &relations[i], v, &point) {
                    Some(value) => {
                        let decl = setup.decls[&v];
                        let exact = value.lo == value.hi;
                        if !decided_within(&value, setup.cx.symbol_sign(v))
                            || (decl.domain.value.integer && !(exact && *value.lo.denom() == 1))
                        {
                            continue 'attempt;
                        }
                        point.insert(v, value);
                    }
                    None => still.push((i, v)),
                }
            }
            if still.len() == before {
                continue 'attempt;
            }
            pending = still;
        }
        let mut ev = PointEvaluator::new(&setup.cx, &point);
        // Solved equations hold by construction; the rest must be decided.
        let checked = relations
            .iter()
            .enumerate()
            .filter(|(i, _)| !plan.iter().any(|(j, _)| j == i))
            .map(|(_, n)| n)
            .chain(setup.assumed.iter().map(|(_, n)| n));
        for n in checked {
            match ev.ratfun(&n.d) {
                Some(x) if decided_within(&x, n.kind.true_signs()) => {}
                _ => continue 'attempt,
            }
        }
        // A relation is only meaningful where it is defined: every divisor
        // nonzero and every radicand nonnegative, including those a normal
        // form cancelled.
        for c in conditions {
            match ev.ratfun(&c.value) {
                Some(x) if decided_within(&x, c.requirement.signs()) => {}
                _ => continue 'attempt,
            }
        }
        // Solved values are defined only where their equation's divisors
        // are nonzero: evaluate each solved relation once more.
        for (i, _) in &plan {
            if ev.ratfun(&relations[*i].d).is_none() {
                continue 'attempt;
            }
        }
        if accept(&mut ev) {
            return Some(point);
        }
    }
    None
}

/// The side conditions of the premises of `step` (divisors, radicands), or
/// `None` if a premise cannot be lowered: then nothing can be claimed of
/// "every premise" at any point.
fn premise_conditions(setup: &mut Setup<'_>, step: &Step) -> Option<Vec<Condition>> {
    let Justification::Derived { premises, .. } = &step.justification else {
        return Some(Vec::new());
    };
    let mut conditions = Vec::new();
    for id in premises {
        let premise = *setup.steps.get(id.value.as_str())?;
        let (_, cs) = setup.normal_cached(&premise.relation).ok()?;
        conditions.extend(cs);
    }
    Some(conditions)
}

/// The point's values of the symbols named, as text: exact where the value
/// is exact, else an enclosure's midpoint marked `≈`; sorted by name.
pub(super) fn point_values(
    setup: &Setup<'_>,
    point: &HashMap<Var, Interval>,
    names: &[String],
) -> Vec<(String, String)> {
    let mut values: Vec<(String, String)> = names
        .iter()
        .filter_map(|name| {
            let v = setup.vars.get(name)?;
            let x = point.get(v)?;
            let text = if x.lo == x.hi {
                rational_text(&x.lo)
            } else {
                format!("≈{:.15}", x.midpoint_f64())
            };
            Some((setup.display(*v), text))
        })
        .collect();
    values.sort();
    values
}

/// The symbols a step and its premises mention, as written (a symbol a
/// normal form cancels, or one only under a root, is still a symbol of
/// the step).
fn step_symbols(setup: &Setup<'_>, step: &Step) -> Vec<String> {
    let mut names = Vec::new();
    step.relation.collect_symbols(&mut names);
    if let Justification::Derived { premises, .. } = &step.justification {
        for id in premises {
            if let Some(premise) = setup.steps.get(id.value.as_str()) {
                premise.relation.collect_symbols(&mut names);
            }
        }
    }
    names
}

/// A point where every premise holds and `conclusion` fails, if one is found.
pub fn search(
    setup: &mut Setup<'_>,
    premises: &[Normal],
    conclusion: &Normal,
    step: &Step,
) -> Option<Counterexample> {
    if !setup.search_counterexamples {
        return None;
    }
    let mut conditions = premise_conditions(setup, step)?;
    let (_, step_conditions) = setup.normal_cached(&step.relation).ok()?;
    conditions.extend(step_conditions);
    let sides = (
        setup.lowerer().lower(&step.relation.lhs).ok(),
        setup.lowerer().lower(&step.relation.rhs).ok(),
    );
    let point = find_point(setup, premises, &conditions, seed(&step.id.value), |ev| {
        ev.ratfun(&conclusion.d).is_some_and(|x| {
            x.sign().is_some() && !decided_within(&x, conclusion.kind.true_signs())
        })
    })?;
    let mut ev = PointEvaluator::new(&setup.cx, &point);
    let side = |ev: &mut PointEvaluator<'_>, r: &Option<_>| {
        r.as_ref().and_then(|r| ev.ratfun(r)).map_or_else(
            || "undefined".to_string(),
            |x| format!("{:.9e}", x.midpoint_f64()),
        )
    };
    let lhs = side(&mut ev, &sides.0);
    let rhs = side(&mut ev, &sides.1);
    let values = point_values(setup, &point, &step_symbols(setup, step));
    Some(Counterexample {
        values,
        lhs,
        rhs,
        explanation: if premises.is_empty() {
            "the relation fails at this point (decided with exact rational intervals)".into()
        } else {
            "every premise holds at this point and the step fails (decided with exact \
             rational intervals)"
                .into()
        },
    })
}

#[cfg(test)]
mod tests {
    use super::rational_text;
    use rug::Rational;

    #[test]
    fn rationals_print_exactly() {
        assert_eq!(rational_text(&Rational::from((7, 100))), "0.07");
        assert_eq!(rational_text(&Rational::from((-3, 2))), "-1.5");
        assert_eq!(rational_text(&Rational::from((1, 3))), "1/3");
        assert_eq!(rational_text(&Rational::from(500)), "500");
    }
}
