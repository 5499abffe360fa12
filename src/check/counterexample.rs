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
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Constant, Step};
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

/// For each equation premise, a variable to solve it for.
fn solve_plan(setup: &Setup<'_>, premises: &[Normal]) -> Option<Vec<(usize, Var)>> {
    let mut plan: Vec<(usize, Var)> = Vec::new();
    // Definitions (premises after the first) first: they give values to the
    // substituted symbols that the first premise then uses.
    let order: Vec<usize> = (1..premises.len())
        .chain(0..premises.len().min(1))
        .collect();
    for i in order {
        let n = &premises[i];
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
        plan.push((i, *candidates.first()?));
    }
    Some(plan)
}

/// Whether variable `v` occurs in any of the relations.
fn mentioned(premises: &[Normal], conclusion: &Normal, v: Var) -> bool {
    premises
        .iter()
        .chain(std::iter::once(conclusion))
        .any(|n| n.d.num.contains(v) || n.d.den.contains(v))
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
    let plan = solve_plan(setup, premises)?;
    let sides = (
        setup.lowerer().lower(&step.relation.lhs).ok(),
        setup.lowerer().lower(&step.relation.rhs).ok(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(seed(&step.id.value));
    // Declaration order, so the same seed gives the same point on every run.
    let mut symbols: Vec<Var> = setup.vars.values().copied().collect();
    symbols.sort_unstable();
    'attempt: for _ in 0..ATTEMPTS {
        let mut point: HashMap<Var, Interval> = HashMap::new();
        let solved: Vec<Var> = plan.iter().map(|(_, v)| *v).collect();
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
        for &(i, v) in &plan {
            let cs = premises[i].d.num.coefficients_in(v);
            let mut ev = PointEvaluator::new(&setup.cx, &point);
            let (Some(c0), Some(c1)) = (ev.poly(&cs[0]), ev.poly(&cs[1])) else {
                continue 'attempt;
            };
            if c0.lo != c0.hi || c1.lo != c1.hi || c1.lo == 0 {
                continue 'attempt;
            }
            let value = -Rational::from(&c0.lo / &c1.lo);
            let decl = setup.decls[&v];
            if !SignSet::of_rational(&value).within(setup.cx.symbol_sign(v))
                || (decl.domain.value.integer && *value.denom() != 1)
            {
                continue 'attempt;
            }
            point.insert(v, Interval::point(value));
        }
        let mut ev = PointEvaluator::new(&setup.cx, &point);
        // The point must satisfy the `assume` facts as well as the premises.
        for p in premises.iter().chain(setup.assumed.iter().map(|(_, n)| n)) {
            match ev.ratfun(&p.d).and_then(|x| x.sign()) {
                Some(s) if SignSet::of_rational(&Rational::from(s)).within(p.kind.true_signs()) => {
                }
                _ => continue 'attempt,
            }
        }
        let Some(s) = ev.ratfun(&conclusion.d).and_then(|x| x.sign()) else {
            continue;
        };
        if SignSet::of_rational(&Rational::from(s)).within(conclusion.kind.true_signs()) {
            continue;
        }
        let side = |ev: &mut PointEvaluator<'_>, r: &Option<_>| {
            r.as_ref().and_then(|r| ev.ratfun(r)).map_or_else(
                || "undefined".to_string(),
                |x| format!("{:.9e}", x.midpoint_f64()),
            )
        };
        let lhs = side(&mut ev, &sides.0);
        let rhs = side(&mut ev, &sides.1);
        let mut values: Vec<(String, String)> = point
            .iter()
            .filter(|(v, _)| mentioned(premises, conclusion, **v))
            .map(|(v, x)| {
                let text = if x.lo == x.hi {
                    rational_text(&x.lo)
                } else {
                    format!("≈{:.15}", x.midpoint_f64())
                };
                (setup.display(*v), text)
            })
            .collect();
        values.sort();
        return Some(Counterexample {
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
        });
    }
    None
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
