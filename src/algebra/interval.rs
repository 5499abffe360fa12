//! Exact rational intervals, for evaluating expressions with square roots at
//! a rational point without any floating point.
//!
//! Used to certify counterexamples: if the interval of `lhs − rhs` at a point
//! lies entirely on the wrong side of zero, the relation is false there, and
//! that is a proof. Square roots are enclosed by integer square roots at a
//! scale of about 2⁻²⁰⁰ relative to the value.

use super::context::{Context, RatFun, Transcendental, VarKind};
use super::poly::{Poly, Var};
use rug::float::{Constant, Round};
use rug::Float;
use rug::{Integer, Rational};
use std::cmp::Ordering;
use std::collections::HashMap;

/// A closed interval `[lo, hi]` of rationals.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Interval {
    /// Lower end.
    pub lo: Rational,
    /// Upper end.
    pub hi: Rational,
}

/// Bits of relative accuracy for enclosed square roots.
const SQRT_BITS: u32 = 200;

impl Interval {
    /// The point interval `[q, q]`.
    pub fn point(q: Rational) -> Self {
        Interval {
            lo: q.clone(),
            hi: q,
        }
    }

    /// `self + o`.
    pub fn add(&self, o: &Interval) -> Interval {
        Interval {
            lo: Rational::from(&self.lo + &o.lo),
            hi: Rational::from(&self.hi + &o.hi),
        }
    }

    /// What an operation on it costs, for the work limit: for `w` 64-bit
    /// words, `16 + w + w²/4`, as for a big coefficient
    /// ([`super::coeff::Coeff::words`]).
    fn words(&self) -> u64 {
        let bits =
            |q: &Rational| u64::from(q.numer().significant_bits() + q.denom().significant_bits());
        let w = (bits(&self.lo) + bits(&self.hi)) / 64;
        16 + w + w * w / 4
    }

    /// `-self`.
    pub fn neg(&self) -> Interval {
        Interval {
            lo: Rational::from(-&self.hi),
            hi: Rational::from(-&self.lo),
        }
    }

    /// `self − o`.
    pub fn sub(&self, o: &Interval) -> Interval {
        self.add(&o.neg())
    }

    /// `self²`: tighter than `self · self`, which forgets that both factors
    /// are the same value.
    pub fn square(&self) -> Interval {
        let a = self.abs();
        Interval {
            lo: Rational::from(&a.lo * &a.lo),
            hi: Rational::from(&a.hi * &a.hi),
        }
    }

    /// An enclosure of π, 10⁻²⁰ wide: how the exact layers evaluate the
    /// constant `pi`.
    pub fn pi() -> Interval {
        let scale = Integer::from(Integer::u_pow_u(10, 20));
        let lo = Integer::from(314_159_265_358_979_323u64) * 1000u32 + 846u32;
        Interval {
            lo: Rational::from((lo.clone(), scale.clone())),
            hi: Rational::from((lo + 1, scale)),
        }
    }

    /// Whether both ends are the same rational: the value is known exactly.
    pub fn is_point(&self) -> bool {
        self.lo == self.hi
    }

    /// `self · o`.
    pub fn mul(&self, o: &Interval) -> Interval {
        let products = [
            Rational::from(&self.lo * &o.lo),
            Rational::from(&self.lo * &o.hi),
            Rational::from(&self.hi * &o.lo),
            Rational::from(&self.hi * &o.hi),
        ];
        let lo = products.iter().min().cloned().unwrap_or_default();
        let hi = products.iter().max().cloned().unwrap_or_default();
        Interval { lo, hi }
    }

    /// `1/x`, or `None` if the interval contains zero.
    pub fn inv(&self) -> Option<Interval> {
        if self.lo.cmp0() != Ordering::Greater && self.hi.cmp0() != Ordering::Less {
            return None;
        }
        Some(Interval {
            lo: Rational::from(1 / &self.hi),
            hi: Rational::from(1 / &self.lo),
        })
    }

    /// `|self|`.
    pub fn abs(&self) -> Interval {
        if self.lo.cmp0() != Ordering::Less {
            self.clone()
        } else if self.hi.cmp0() != Ordering::Greater {
            Interval {
                lo: Rational::from(-&self.hi),
                hi: Rational::from(-&self.lo),
            }
        } else {
            let hi = Rational::from(-&self.lo).max(self.hi.clone());
            Interval {
                lo: Rational::new(),
                hi,
            }
        }
    }

    /// An enclosure of `√x` for every `x ≥ 0` of the interval (`None` if
    /// none is); exact for the square of a rational.
    pub fn sqrt(&self) -> Option<Interval> {
        if self.hi.cmp0() == Ordering::Less {
            return None;
        }
        if self.is_point() {
            if let Some(root) = exact_sqrt(&self.lo) {
                return Some(Interval::point(root));
            }
        }
        let lo = if self.lo.cmp0() == Ordering::Greater {
            sqrt_bound(&self.lo, false)
        } else {
            Rational::new()
        };
        Some(Interval {
            lo,
            hi: sqrt_bound(&self.hi, true),
        })
    }

    /// `-1`, `0` or `1` if every value has that sign; `None` otherwise.
    pub fn sign(&self) -> Option<i8> {
        if self.lo.cmp0() == Ordering::Greater {
            Some(1)
        } else if self.hi.cmp0() == Ordering::Less {
            Some(-1)
        } else if self.lo.cmp0() == Ordering::Equal && self.hi.cmp0() == Ordering::Equal {
            Some(0)
        } else {
            None
        }
    }

    /// The midpoint, as a float for display.
    pub fn midpoint_f64(&self) -> f64 {
        Rational::from(&self.lo + &self.hi).to_f64() / 2.0
    }
}

/// Bits of MPFR precision for the enclosures of roots beyond the square
/// root and of `sin`, `cos`, `exp`, `log`: each is computed with outward
/// rounding, so the rational ends of the result enclose the true values.
const FUNCTION_BITS: u32 = 96;

/// A rational bound of `q`: the float below (`Round::Down`) or above it.
fn float_bound(q: &Rational, round: Round) -> Float {
    Float::with_val_round(FUNCTION_BITS, q, round).0
}

impl Interval {
    /// An enclosure of `x^(1/n)` over the nonnegative part (`None` if none
    /// is nonnegative).
    pub fn root(&self, n: u32) -> Option<Interval> {
        if self.hi.cmp0() == Ordering::Less {
            return None;
        }
        let lo = if self.lo.cmp0() == Ordering::Greater {
            let mut x = float_bound(&self.lo, Round::Down);
            x.root_round(n, Round::Down);
            x.to_rational()?
        } else {
            Rational::new()
        };
        let mut x = float_bound(&self.hi, Round::Up);
        x.root_round(n, Round::Up);
        Some(Interval {
            lo,
            hi: x.to_rational()?,
        })
    }

    /// An enclosure of `f(x)` over the interval (for `log`, `None` unless
    /// it is positive).
    pub fn function(&self, f: Transcendental) -> Option<Interval> {
        let ends = |map: &dyn Fn(&mut Float, Round)| -> Option<(Rational, Rational)> {
            let mut lo = float_bound(&self.lo, Round::Down);
            let mut hi = float_bound(&self.hi, Round::Up);
            map(&mut lo, Round::Down);
            map(&mut hi, Round::Up);
            Some((lo.to_rational()?, hi.to_rational()?))
        };
        match f {
            Transcendental::Exp => {
                let (lo, hi) = ends(&|x, r| {
                    x.exp_round(r);
                })?;
                Some(Interval { lo, hi })
            }
            Transcendental::Log => {
                if self.lo.cmp0() != Ordering::Greater {
                    return None;
                }
                let (lo, hi) = ends(&|x, r| {
                    x.ln_round(r);
                })?;
                Some(Interval { lo, hi })
            }
            Transcendental::Sin | Transcendental::Cos => Some(self.trig(f)),
        }
    }

    /// `sin` or `cos` over the interval: the values at both ends, widened
    /// to ±1 wherever a maximum or minimum may lie between them.
    fn trig(&self, f: Transcendental) -> Interval {
        let whole = Interval {
            lo: Rational::from(-1),
            hi: Rational::from(1),
        };
        let lo = float_bound(&self.lo, Round::Down);
        let hi = float_bound(&self.hi, Round::Up);
        let turn = Float::with_val(FUNCTION_BITS, Constant::Pi) * 2u32;
        if Float::with_val(FUNCTION_BITS, &hi - &lo) >= turn {
            return whole;
        }
        let value = |x: &Float, r: Round| {
            let mut y = x.clone();
            match f {
                Transcendental::Sin => y.sin_round(r),
                _ => y.cos_round(r),
            };
            y.to_rational()
        };
        let (Some(a_lo), Some(a_hi), Some(b_lo), Some(b_hi)) = (
            value(&lo, Round::Down),
            value(&lo, Round::Up),
            value(&hi, Round::Down),
            value(&hi, Round::Up),
        ) else {
            return whole;
        };
        let mut out = Interval {
            lo: a_lo.min(b_lo),
            hi: a_hi.max(b_hi),
        };
        // Extremes at phase + k·2π: sin has its maximum at π/2, its
        // minimum at −π/2; cos at 0 and π. A generous margin on the turn
        // count keeps the test on the safe side of rounding.
        let quarter = Float::with_val(FUNCTION_BITS, Constant::Pi) / 2u32;
        let (max_at, min_at) = match f {
            Transcendental::Sin => (quarter.clone(), Float::with_val(FUNCTION_BITS, -&quarter)),
            _ => (
                Float::with_val(FUNCTION_BITS, 0),
                Float::with_val(FUNCTION_BITS, &quarter * 2u32),
            ),
        };
        let may_contain = |phase: &Float| {
            let t_lo = Float::with_val(FUNCTION_BITS, &lo - phase) / &turn;
            let t_hi = Float::with_val(FUNCTION_BITS, &hi - phase) / &turn;
            let margin = |t: &Float| Float::with_val(FUNCTION_BITS, t.abs_ref()) * 1e-20 + 1e-20;
            let from = Float::with_val(FUNCTION_BITS, &t_lo - margin(&t_lo)).ceil();
            let to = Float::with_val(FUNCTION_BITS, &t_hi + margin(&t_hi)).floor();
            from <= to
        };
        if may_contain(&max_at) {
            out.hi = Rational::from(1);
        }
        if may_contain(&min_at) {
            out.lo = Rational::from(-1);
        }
        out.lo = out.lo.max(Rational::from(-1));
        out.hi = out.hi.min(Rational::from(1));
        out
    }
}

/// `√q` when it is rational (`q ≥ 0` with a square numerator and
/// denominator).
fn exact_sqrt(q: &Rational) -> Option<Rational> {
    if q.cmp0() == Ordering::Less
        || !q.numer().is_perfect_square()
        || !q.denom().is_perfect_square()
    {
        return None;
    }
    Some(Rational::from((
        q.numer().clone().sqrt(),
        q.denom().clone().sqrt(),
    )))
}

/// A lower (`up == false`) or upper bound of `√q`, `q > 0`.
fn sqrt_bound(q: &Rational, up: bool) -> Rational {
    // Choose a scale 2^k so that √(q·4^k) has about SQRT_BITS bits.
    let magnitude = q.numer().significant_bits() as i64 - q.denom().significant_bits() as i64;
    let k = (SQRT_BITS as i64 - magnitude / 2).max(0) as u32;
    let scaled = Rational::from(q << (2 * k));
    let n = if up {
        scaled.ceil().into_numer_denom().0
    } else {
        scaled.floor().into_numer_denom().0
    };
    let mut r = n.clone().sqrt();
    if up && Integer::from(&r * &r) < n {
        r += 1;
    }
    Rational::from((r, Integer::from(1) << k))
}

/// Evaluates polynomials of a [`Context`] at a point given for its symbols.
pub struct PointEvaluator<'a> {
    cx: &'a Context,
    values: HashMap<Var, Option<Interval>>,
    /// Whether a square root is defined only where its whole radicand
    /// interval is nonnegative (see [`PointEvaluator::strict`]).
    strict: bool,
}

impl<'a> PointEvaluator<'a> {
    /// An evaluator with the symbols' values (points or enclosures).
    pub fn new(cx: &'a Context, point: &HashMap<Var, Interval>) -> Self {
        PointEvaluator {
            cx,
            values: point.iter().map(|(v, x)| (*v, Some(x.clone()))).collect(),
            strict: false,
        }
    }

    /// An evaluator for which a square root is undefined unless its radicand
    /// is nonnegative at every value of the point's intervals. Ordinarily a
    /// radicand interval that reaches below zero gives the roots of its
    /// nonnegative part; strictly, an expression that evaluates is defined,
    /// and continuous, on the whole box the intervals span.
    pub fn strict(cx: &'a Context, point: &HashMap<Var, Interval>) -> Self {
        PointEvaluator {
            strict: true,
            ..PointEvaluator::new(cx, point)
        }
    }

    fn var(&mut self, v: Var) -> Option<Interval> {
        if let Some(x) = self.values.get(&v) {
            return x.clone();
        }
        let value = match self.cx.kind(v) {
            VarKind::Symbol { .. } => None,
            VarKind::Sqrt { radicand } => {
                let r = radicand.clone();
                let x = self.poly(&r)?;
                if self.strict && x.lo.cmp0() == Ordering::Less {
                    None
                } else {
                    x.sqrt()
                }
            }
            VarKind::Abs { inner } => {
                let i = inner.clone();
                Some(self.poly(&i)?.abs())
            }
            VarKind::Root { radicand, index } => {
                let (r, n) = (radicand.clone(), *index);
                let x = self.poly(&r)?;
                if self.strict && x.lo.cmp0() == Ordering::Less {
                    None
                } else {
                    x.root(n)
                }
            }
            VarKind::Function { func, num, den } => {
                let (f, num, den) = (*func, num.clone(), den.clone());
                let n = self.poly(&num)?;
                let d = self.poly(&den)?;
                self.cx.charge(1_000).ok()?;
                n.mul(&d.inv()?).function(f)
            }
        };
        self.values.insert(v, value.clone());
        value
    }

    /// An enclosure of `p` at the point (`None` if a symbol has no value,
    /// an atom is undefined there, or the context's work limit is reached:
    /// exact rationals grow with every product).
    pub fn poly(&mut self, p: &Poly) -> Option<Interval> {
        let mut sum = Interval::point(Rational::new());
        for (m, c) in p.terms() {
            let mut term = Interval::point(c.to_rational());
            for &(v, e) in m.factors() {
                let x = self.var(v)?;
                for _ in 0..e {
                    // Four products of rationals, and their comparisons.
                    self.cx.charge(4 * (term.words() + x.words())).ok()?;
                    term = term.mul(&x);
                }
            }
            self.cx.charge(2 * (term.words() + sum.words())).ok()?;
            sum = sum.add(&term);
        }
        Some(sum)
    }

    /// An enclosure of `r` at the point (`None` where the denominator may
    /// vanish).
    pub fn ratfun(&mut self, r: &RatFun) -> Option<Interval> {
        let n = self.poly(&r.num)?;
        let d = self.poly(&r.den)?;
        Some(n.mul(&d.inv()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::sign::SignSet;

    #[test]
    fn sqrt_enclosure_is_tight_and_correct() {
        let two = Interval::point(Rational::from(2));
        let r = two.sqrt().unwrap();
        assert!(Rational::from(&r.lo * &r.lo) <= 2);
        assert!(Rational::from(&r.hi * &r.hi) >= 2);
        let width = Rational::from(&r.hi - &r.lo);
        assert!(width < Rational::from((1, Integer::from(1) << 190)));
        let tiny = Interval::point(Rational::from((
            1,
            Integer::from(Integer::u_pow_u(10, 300)),
        )));
        let r = tiny.sqrt().unwrap();
        assert!(Rational::from(&r.lo * &r.lo) <= tiny.lo);
        assert!(Rational::from(&r.hi * &r.hi) >= tiny.lo);
        assert!(r.lo > 0);
    }

    #[test]
    fn evaluates_atoms() {
        let mut cx = Context::new();
        let x = cx.add_symbol("x", SignSet::POS);
        let s = cx.sqrt(&RatFun::poly(Poly::var(x))).unwrap();
        // √x − 3 at x = 9 is 0 (the enclosure contains 0); at x = 10 it is > 0
        let e = cx.sub(&s, &RatFun::constant(Rational::from(3))).unwrap();
        let at = |q: i64| {
            let point = HashMap::from([(x, Interval::point(Rational::from(q)))]);
            PointEvaluator::new(&cx, &point).ratfun(&e).unwrap()
        };
        assert_eq!(at(9).sign(), Some(0));
        assert_eq!(at(10).sign(), Some(1));
        assert_eq!(at(8).sign(), Some(-1));
    }
}
