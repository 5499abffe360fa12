//! Fourier–Motzkin elimination: whether linear facts have a common
//! solution.
//!
//! The inputs of a derivation (given steps, `assume` facts, the symbols'
//! signs) are often linear in the symbols: `λ = −1/τ` is not, but
//! `x ≥ 1`, `x + y ≤ 0` and `y > 0` are, and they contradict each other
//! only together. Eliminating one symbol at a time (each pair of a lower
//! and an upper bound on it gives a fact without it) ends with facts
//! between numbers; one that is false (`0 < 0`, `1 ≤ 0`) proves that the
//! facts have no common solution, exactly, in rational arithmetic. The
//! elimination stops (and proves nothing) when the facts grow past a bound,
//! so it decides small systems and never runs long.

use rug::Rational;
use std::collections::BTreeMap;

/// `Σ coefficient·x + constant ⋈ 0`, `⋈` one of `<`, `≤`, `=`.
#[derive(Clone, Debug, PartialEq)]
pub struct Fact {
    /// Coefficients by variable (no zero entries).
    pub coefficients: BTreeMap<u32, Rational>,
    /// The constant term.
    pub constant: Rational,
    /// Whether the fact is strict (`< 0`).
    pub strict: bool,
    /// Whether it is an equation (`= 0`).
    pub equation: bool,
}

/// Most facts the elimination may hold at once.
const MAX_FACTS: usize = 400;

/// `a + k·b`, dropping zero coefficients.
fn combine(a: &Fact, k: &Rational, b: &Fact) -> Fact {
    let mut coefficients = a.coefficients.clone();
    for (v, c) in &b.coefficients {
        let entry = coefficients.entry(*v).or_default();
        *entry += Rational::from(k * c);
        if *entry == 0 {
            coefficients.remove(v);
        }
    }
    Fact {
        coefficients,
        constant: &a.constant + Rational::from(k * &b.constant),
        strict: a.strict || b.strict,
        equation: false,
    }
}

/// A fact between numbers that is false.
fn false_constant(f: &Fact) -> bool {
    f.coefficients.is_empty()
        && if f.equation {
            f.constant != 0
        } else if f.strict {
            f.constant >= 0
        } else {
            f.constant > 0
        }
}

/// Whether the facts certainly have no common real solution. `false` means
/// "not shown": they may have one, or the elimination grew too large.
pub fn infeasible(facts: &[Fact]) -> bool {
    let mut facts: Vec<Fact> = facts.to_vec();
    loop {
        if facts.iter().any(false_constant) {
            return true;
        }
        facts.retain(|f| !f.coefficients.is_empty());
        // An equation eliminates its first variable by substitution.
        if let Some(i) = facts.iter().position(|f| f.equation) {
            let eq = facts.swap_remove(i);
            let (&v, c) = eq.coefficients.iter().next().expect("not constant");
            let c = c.clone();
            facts = facts
                .iter()
                .map(|f| match f.coefficients.get(&v) {
                    Some(a) => {
                        let mut g = combine(f, &(-Rational::from(a / &c)), &eq);
                        g.equation = f.equation;
                        g
                    }
                    None => f.clone(),
                })
                .collect();
            continue;
        }
        // The variable with the fewest lower × upper pairs goes first.
        let mut counts: BTreeMap<u32, (usize, usize)> = BTreeMap::new();
        for f in &facts {
            for (v, c) in &f.coefficients {
                let e = counts.entry(*v).or_default();
                if *c > 0 {
                    e.0 += 1;
                } else {
                    e.1 += 1;
                }
            }
        }
        let Some((&v, _)) = counts.iter().min_by_key(|(_, (p, n))| p * n) else {
            return false;
        };
        let (with, without): (Vec<Fact>, Vec<Fact>) = facts
            .into_iter()
            .partition(|f| f.coefficients.contains_key(&v));
        let (upper, lower): (Vec<&Fact>, Vec<&Fact>) =
            with.iter().partition(|f| f.coefficients[&v] > 0);
        let mut next = without;
        for u in &upper {
            for l in &lower {
                // u: a·v + … ⋈ 0 (a > 0), l: b·v + … ⋈ 0 (b < 0):
                // u − (a/b)·l has no v and is a sum of two facts ⋈ 0.
                let k = -Rational::from(&u.coefficients[&v] / &l.coefficients[&v]);
                next.push(combine(u, &k, l));
                if next.len() > MAX_FACTS {
                    return false;
                }
            }
        }
        facts = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(cs: &[(u32, i64)], constant: i64, strict: bool, equation: bool) -> Fact {
        Fact {
            coefficients: cs.iter().map(|&(v, c)| (v, Rational::from(c))).collect(),
            constant: Rational::from(constant),
            strict,
            equation,
        }
    }

    #[test]
    fn two_bounds_that_cross_are_infeasible() {
        // 1 − x ≤ 0 (x ≥ 1), x + y ≤ 0, −y < 0 (y > 0).
        let facts = [
            fact(&[(0, -1)], 1, false, false),
            fact(&[(0, 1), (1, 1)], 0, false, false),
            fact(&[(1, -1)], 0, true, false),
        ];
        assert!(infeasible(&facts));
        // Without y > 0, x = 1, y = −1 satisfies the rest.
        assert!(!infeasible(&facts[..2]));
    }

    #[test]
    fn strictness_and_equations_count() {
        // x ≤ 0 and −x ≤ 0 meet at 0; x < 0 and −x ≤ 0 do not.
        assert!(!infeasible(&[
            fact(&[(0, 1)], 0, false, false),
            fact(&[(0, -1)], 0, false, false)
        ]));
        assert!(infeasible(&[
            fact(&[(0, 1)], 0, true, false),
            fact(&[(0, -1)], 0, false, false)
        ]));
        // x + 1 = 0 with −x < 0 (x > 0).
        assert!(infeasible(&[
            fact(&[(0, 1)], 1, false, true),
            fact(&[(0, -1)], 0, true, false)
        ]));
    }
}
