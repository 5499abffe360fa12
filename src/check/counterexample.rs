//! Searching for a point that refutes a step.
//!
//! A step the rule does not justify may still be true; it is refuted only by
//! a concrete point where every premise holds and the step does not. Points
//! are drawn (deterministically, seeded by the step id) from the symbols'
//! domains with exact rational values; equations among the premises are
//! satisfied by solving each for one of its symbols (`exact_solve`:
//! exactly, or by a rigorous enclosure of a root). Truth is decided with
//! exact rational intervals, so a reported counterexample is a proof, not a
//! floating-point impression. A search that finds nothing says what it
//! tried ([`Tried`]), so that "unproved" can tell a likely true step from a
//! search that could not satisfy the premises.

use super::exact_solve::{self, Method, Point, Solved};
use super::report::Counterexample;
use super::setup::{Kind, Normal, Setup};
use crate::algebra::interval::{Interval, PointEvaluator};
use crate::algebra::lower::{Condition, Requirement};
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Constant, Expr, ExprKind, Justification, Step};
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

/// For the equations among `relations`, a symbol to solve each for and
/// how (each symbol used once, never a constant), where there is one.
fn solve_plan(setup: &Setup<'_>, relations: &[Normal]) -> Vec<(usize, Var, Method)> {
    let mut plan: Vec<(usize, Var, Method)> = Vec::new();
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
        let mut symbols = Vec::new();
        exact_solve::symbols_of(&setup.cx, &n.d.num, &mut symbols);
        let mut candidates: Vec<(Var, Method)> = symbols
            .into_iter()
            .filter(|v| {
                !plan.iter().any(|(_, w, _)| w == v)
                    && setup.decls.get(v).is_some_and(|d| d.constant.is_none())
            })
            .filter_map(|v| {
                let m = exact_solve::method(&setup.cx, n, v)?;
                // An integer symbol needs an exact integer: only a linear
                // equation is likely to give one.
                let integer = setup.decls[&v].domain.value.integer;
                (!integer || m == Method::Linear).then_some((v, m))
            })
            .collect();
        // The simplest method first; then unconstrained symbols, which any
        // value solves; then declaration order, for reproducible points.
        candidates.sort_by_key(|&(v, m)| {
            let d = setup.decls[&v];
            (
                m,
                d.domain.value.integer,
                setup.cx.symbol_sign(v) != SignSet::ALL,
                v,
            )
        });
        // An equation with no symbol to solve for (an identity such as
        // x = x) is left to be checked exactly at each point drawn.
        if let Some(&(v, m)) = candidates.first() {
            plan.push((i, v, m));
        }
    }
    plan
}

/// Whether every value of `x` lies in `signs`.
fn decided_within(x: &Interval, signs: SignSet) -> bool {
    x.sign()
        .is_some_and(|s| SignSet::of_rational(&Rational::from(s)).within(signs))
}

/// What a point search tried, whether or not it found a point.
#[derive(Clone, Debug, Default)]
pub(super) struct Searched {
    /// The point found.
    pub point: Option<Point>,
    /// Points drawn.
    pub drawn: usize,
    /// Points at which every relation, assumption and condition held (and
    /// which were therefore offered to `accept`).
    pub admissible: usize,
    /// The equations among the relations (by index) that could not be solved
    /// for any symbol: they are only met by chance.
    pub unsolved: Vec<usize>,
    /// For the point found, the symbols known only by an enclosure of a root
    /// (found by a sign change), with the relation each solves.
    pub enclosed: Vec<(Var, usize)>,
}

/// A point of the symbols' domains where every relation of `relations`
/// holds, and every `assume` fact and every condition in `conditions`
/// (divisors nonzero, radicands nonnegative), and `accept` says yes; and
/// what was tried.
///
/// Values are drawn from `seed`; equations are satisfied by solving each
/// for one of its symbols ([`exact_solve`]), in an order in which the other
/// symbols have values. Every other truth is decided with exact rational
/// intervals, π included through a rational enclosure, so the point found
/// is a proof, not a floating-point impression.
pub(super) fn find_point(
    setup: &Setup<'_>,
    relations: &[Normal],
    conditions: &[Condition],
    seed: u64,
    mut accept: impl FnMut(&mut PointEvaluator<'_>) -> bool,
) -> Searched {
    let plan = solve_plan(setup, relations);
    let solved: Vec<Var> = plan.iter().map(|(_, v, _)| *v).collect();
    let mut searched = Searched {
        unsolved: relations
            .iter()
            .enumerate()
            .filter(|(i, n)| n.kind == Kind::Eq && !plan.iter().any(|(j, _, _)| j == i))
            .map(|(i, _)| i)
            .collect(),
        ..Searched::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Declaration order, so the same seed gives the same point on every run.
    let mut symbols: Vec<Var> = setup.vars.values().copied().collect();
    symbols.sort_unstable();
    'attempt: for _ in 0..ATTEMPTS {
        searched.drawn += 1;
        let mut point: Point = HashMap::new();
        for &v in &symbols {
            if solved.contains(&v) {
                continue;
            }
            let decl = setup.decls[&v];
            let value = match decl.constant.as_ref().map(|c| c.value) {
                Some(Constant::Pi) => Interval::pi(),
                None => Interval::point(random_value(
                    &mut rng,
                    setup.cx.symbol_sign(v),
                    decl.domain.value.integer,
                )),
            };
            point.insert(v, value);
        }
        // Solve in passes: an equation waits until its other symbols have
        // values.
        let mut pending: Vec<(usize, Var, Method)> = plan.clone();
        let mut enclosed = Vec::new();
        while !pending.is_empty() {
            let before = pending.len();
            let mut still = Vec::new();
            for (i, v, m) in pending {
                let signs = setup.cx.symbol_sign(v);
                match exact_solve::solve(&setup.cx, &relations[i], v, m, &point, signs, &mut rng) {
                    Solved::Value(value) => {
                        let decl = setup.decls[&v];
                        if !decided_within(&value, signs)
                            || (decl.domain.value.integer
                                && !(value.is_point() && *value.lo.denom() == 1))
                        {
                            continue 'attempt;
                        }
                        if m.encloses() && !value.is_point() {
                            enclosed.push((v, i));
                        }
                        point.insert(v, value);
                    }
                    Solved::Failed => continue 'attempt,
                    Solved::Waiting => still.push((i, v, m)),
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
            .filter(|(i, _)| !plan.iter().any(|(j, _, _)| j == i))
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
        for (i, _, _) in &plan {
            if ev.ratfun(&relations[*i].d).is_none() {
                continue 'attempt;
            }
        }
        searched.admissible += 1;
        if accept(&mut ev) {
            searched.point = Some(point);
            searched.enclosed = enclosed;
            return searched;
        }
    }
    searched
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

/// What a counterexample search tried, for a step it did not refute.
#[derive(Clone, Debug, Default)]
pub struct Tried {
    /// Points drawn.
    pub drawn: usize,
    /// Points at which every premise, assumption and side condition held.
    pub admissible: usize,
    /// Admissible points at which the step was decided to hold.
    pub held: usize,
    /// The equations among the premises (by id) that could not be solved
    /// for any symbol, so that points satisfy them only by chance.
    pub unsolved: Vec<String>,
}

impl Tried {
    /// Whether the step held at every admissible point, and there were
    /// some: numeric evidence (not a proof) that it is true.
    pub fn suggests_true(&self) -> bool {
        self.admissible > 0 && self.held == self.admissible
    }

    /// What was searched, in words: "no counterexample among 400 points
    /// drawn, …".
    pub fn describe(&self) -> String {
        let mut text = if self.admissible == 0 {
            format!(
                "no counterexample: none of the {} points drawn satisfies every premise",
                self.drawn
            )
        } else if self.held == self.admissible {
            format!(
                "no counterexample among {} points drawn: at the {} where every premise holds, \
                 the step holds too (numeric evidence, not a proof, that it is true)",
                self.drawn, self.admissible
            )
        } else {
            format!(
                "no counterexample among {} points drawn: of the {} where every premise holds, \
                 the step holds at {} and is not decided at the others",
                self.drawn, self.admissible, self.held
            )
        };
        match &self.unsolved[..] {
            [] => {}
            [one] => text.push_str(&format!(
                "; premise {one} could not be solved for any of its symbols"
            )),
            many => text.push_str(&format!(
                "; premises {} could not be solved for any of their symbols",
                many.join(", ")
            )),
        }
        text
    }
}

/// The result of a counterexample search.
#[derive(Clone, Debug, Default)]
pub struct Search {
    /// A point where every premise holds and the step fails.
    pub counterexample: Option<Counterexample>,
    /// What was tried, when no counterexample was found and a search ran.
    pub tried: Option<Tried>,
}

/// A point where every premise holds and `conclusion` fails, if one is
/// found (see [`search_all`], which also says what was tried).
pub fn search(
    setup: &mut Setup<'_>,
    premises: &[Normal],
    conclusion: &Normal,
    step: &Step,
) -> Option<Counterexample> {
    search_all(setup, premises, conclusion, step).counterexample
}

/// Search for a point where every premise (the step's premises, in order,
/// as `premises`) holds and `conclusion` fails; notes in the setup when the
/// search, not the exact check before it, used up the step's work.
pub fn search_all(
    setup: &mut Setup<'_>,
    premises: &[Normal],
    conclusion: &Normal,
    step: &Step,
) -> Search {
    let before = setup.cx.work_exhausted();
    let found = search_within(setup, premises, conclusion, step);
    if !before && setup.cx.work_exhausted() {
        setup.search_ran_out = true;
    }
    found
}

/// [`search_all`] without the bookkeeping of the work.
fn search_within(
    setup: &mut Setup<'_>,
    premises: &[Normal],
    conclusion: &Normal,
    step: &Step,
) -> Search {
    if !setup.search_counterexamples {
        return Search::default();
    }
    let Some(mut conditions) = premise_conditions(setup, step) else {
        return Search::default();
    };
    let Ok((_, step_conditions)) = setup.normal_cached(&step.relation) else {
        return Search::default();
    };
    conditions.extend(step_conditions);
    // A quantified step is claimed for its range only: the point's value
    // of the bound variable must lie in it.
    if let Some(q) = &step.quantifier {
        let mut l = setup.lowerer();
        let x = l.lower(&Expr {
            kind: ExprKind::Symbol(q.variable.value.clone()),
            span: q.variable.span,
        });
        let (Ok(x), Ok(lo), Ok(hi)) = (x, l.lower(&q.lo), l.lower(&q.hi)) else {
            return Search::default();
        };
        for (text, value) in [
            (
                format!("{} − ({})", q.variable.value, q.lo),
                setup.cx.sub(&x, &lo),
            ),
            (
                format!("({}) − {}", q.hi, q.variable.value),
                setup.cx.sub(&hi, &x),
            ),
        ] {
            let Ok(value) = value else {
                return Search::default();
            };
            conditions.push(Condition {
                requirement: Requirement::Nonnegative,
                text,
                span: q.span,
                certified: SignSet::ALL,
                value,
            });
        }
    }
    let sides = (
        setup.lowerer().lower(&step.relation.lhs).ok(),
        setup.lowerer().lower(&step.relation.rhs).ok(),
    );
    let mut held = 0;
    let searched = find_point(setup, premises, &conditions, seed(&step.id.value), |ev| {
        let Some(x) = ev.ratfun(&conclusion.d) else {
            return false;
        };
        if decided_within(&x, conclusion.kind.true_signs()) {
            held += 1;
            return false;
        }
        x.sign().is_some()
    });
    let premise_ids: Vec<&str> = match &step.justification {
        Justification::Derived { premises, .. } => {
            premises.iter().map(|p| p.value.as_str()).collect()
        }
        Justification::Given { .. } => Vec::new(),
    };
    let id_of = |i: usize| {
        premise_ids
            .get(i)
            .map_or_else(|| i.to_string(), |s| s.to_string())
    };
    let Some(point) = searched.point else {
        return Search {
            counterexample: None,
            tried: Some(Tried {
                drawn: searched.drawn,
                admissible: searched.admissible,
                held,
                unsolved: searched.unsolved.iter().map(|&i| id_of(i)).collect(),
            }),
        };
    };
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
    let mut explanation = if premises.is_empty() {
        "the relation fails at this point (decided with exact rational intervals)".to_string()
    } else {
        "every premise holds at this point and the step fails (decided with exact rational \
         intervals)"
            .to_string()
    };
    for (v, i) in &searched.enclosed {
        explanation.push_str(&format!(
            "; {} is a root of premise {} known by an enclosure: the premise's lhs − rhs is \
             continuous and changes sign across it, so a root lies inside, and everything \
             was decided for every value of the enclosure",
            setup.display(*v),
            id_of(*i)
        ));
    }
    Search {
        counterexample: Some(Counterexample {
            values,
            lhs,
            rhs,
            explanation,
        }),
        tried: None,
    }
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
