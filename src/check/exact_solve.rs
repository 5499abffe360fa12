//! Solving one equation for one symbol at a point, exactly or by a rigorous
//! enclosure of a root.
//!
//! The point search ([`super::counterexample::find_point`]) must satisfy
//! equations among the premises exactly: a point drawn at random satisfies
//! none. Each equation `num/den = 0` is solved for one of its symbols once
//! the others have values (rationals, or rational enclosures such as π's):
//!
//! - **linear** in `v`: `v = −c₀/c₁`;
//! - **`v` under one square root**, `a + b·√R = 0` with `R` linear in `v`:
//!   the isolated root is `√R = −a/b`, which needs `−a/b ≥ 0`, and then
//!   `R = (a/b)²` is linear in `v`;
//! - **quadratic** in `v`: `v = (−c₁ ± √(c₁² − 4c₂c₀))/(2c₂)`, exact when
//!   the discriminant is the square of a rational;
//! - **anything else** in which `v` occurs: a sign change of the numerator
//!   between two values of `v`, narrowed by bisection.
//!
//! In the first three cases the value is a formula of the other values,
//! evaluated with interval arithmetic: its enclosure contains the formula's
//! value at the true point, which solves the equation. In the last case the
//! root is known only by its enclosure `[lo, hi]`, and it exists because
//! the numerator is continuous on `[lo, hi]` (every square root in it has a
//! radicand that is nonnegative on the whole interval, decided by a strict
//! interval evaluation; `|·|` and polynomials are continuous) and its signs
//! at `lo` and `hi`, decided exactly, are opposite: by the intermediate value
//! theorem it vanishes in between. Both arguments hold for every value of
//! the other symbols' enclosures, so for their true values too. Whether the
//! denominator is nonzero there is checked by the caller.

use super::setup::Normal;
use crate::algebra::context::{Context, VarKind};
use crate::algebra::interval::{Interval, PointEvaluator};
use crate::algebra::poly::{Poly, Var};
use crate::algebra::sign::SignSet;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rug::Rational;
use std::collections::HashMap;

/// A point: a value or an enclosure for each symbol that has one.
pub(super) type Point = HashMap<Var, Interval>;

/// How an equation is solved for a symbol, best first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Method {
    /// Linear in the symbol, which does not occur in the denominator.
    Linear,
    /// Linear in the symbol, which also occurs in the denominator (the
    /// solution is kept only where the denominator is nonzero).
    LinearOverDenominator,
    /// The symbol occurs only in the radicand of one square root (this
    /// variable), linearly.
    IsolatedRoot(Var),
    /// Quadratic in the symbol.
    Quadratic,
    /// Any other occurrence: a root enclosed by a sign change.
    SignChange,
}

impl Method {
    /// Whether the solution is known only as an enclosure whose root exists
    /// by a sign change (the others are formulas of the point's values).
    pub(super) fn encloses(self) -> bool {
        self == Method::SignChange
    }
}

/// Whether `p` depends on `v`: `v` occurs in it, or in the argument of a
/// square root or absolute value that occurs in it.
pub(super) fn depends_on(cx: &Context, p: &Poly, v: Var) -> bool {
    p.vars().into_iter().any(|w| {
        w == v
            || cx
                .kind(w)
                .arguments()
                .into_iter()
                .any(|inner| depends_on(cx, inner, v))
    })
}

/// The symbols `p` depends on (through its atoms too).
pub(super) fn symbols_of(cx: &Context, p: &Poly, out: &mut Vec<Var>) {
    for w in p.vars() {
        match cx.kind(w) {
            VarKind::Symbol { .. } => {
                if !out.contains(&w) {
                    out.push(w);
                }
            }
            kind => {
                for inner in kind.arguments() {
                    symbols_of(cx, inner, out)
                }
            }
        }
    }
}

/// The best way to solve the equation `n` for `v`, if there is one.
pub(super) fn method(cx: &Context, n: &Normal, v: Var) -> Option<Method> {
    let num = &n.d.num;
    if !depends_on(cx, num, v) {
        return None;
    }
    let free = |cs: &[Poly]| cs.iter().all(|c| !depends_on(cx, c, v));
    let cs = num.coefficients_in(v);
    let in_den = depends_on(cx, &n.d.den, v);
    match cs.len() {
        2 if free(&cs) => {
            return Some(if in_den {
                Method::LinearOverDenominator
            } else {
                Method::Linear
            })
        }
        3 if free(&cs) => return Some(Method::Quadratic),
        _ => {}
    }
    // v only in the radicand of one root, which occurs linearly.
    if cs.len() == 1 {
        let roots: Vec<Var> = num
            .vars()
            .into_iter()
            .filter(|&w| depends_on(cx, &Poly::var(w), v))
            .collect();
        if let [s] = roots[..] {
            if let VarKind::Sqrt { radicand } = cx.kind(s) {
                let ab = num.coefficients_in(s);
                let rs = radicand.coefficients_in(v);
                if ab.len() == 2 && free(&ab) && rs.len() == 2 && free(&rs) {
                    return Some(Method::IsolatedRoot(s));
                }
            }
        }
    }
    Some(Method::SignChange)
}

/// The outcome of solving at one point.
pub(super) enum Solved {
    /// Some symbol the equation needs has no value yet.
    Waiting,
    /// No solution at this point (a negative discriminant, a vanishing
    /// coefficient, no sign change found).
    Failed,
    /// A value, or an enclosure of a root.
    Value(Interval),
}

/// Solve `n` for `v` with `method` at `point`, where every other symbol of
/// `n` has a value, for a value in `signs` (the symbol's domain).
pub(super) fn solve(
    cx: &Context,
    n: &Normal,
    v: Var,
    method: Method,
    point: &Point,
    signs: SignSet,
    rng: &mut ChaCha8Rng,
) -> Solved {
    let mut needs = Vec::new();
    symbols_of(cx, &n.d.num, &mut needs);
    if needs.iter().any(|w| *w != v && !point.contains_key(w)) {
        return Solved::Waiting;
    }
    let value = match method {
        Method::Linear | Method::LinearOverDenominator => linear(cx, &n.d.num, v, point),
        Method::IsolatedRoot(s) => isolated_root(cx, &n.d.num, v, s, point),
        Method::Quadratic => quadratic(cx, &n.d.num, v, point, signs, rng),
        Method::SignChange => sign_change(cx, &n.d.num, v, point, signs, rng),
    };
    value.map_or(Solved::Failed, Solved::Value)
}

fn evaluate(cx: &Context, p: &Poly, point: &Point) -> Option<Interval> {
    PointEvaluator::new(cx, point).poly(p)
}

/// `c₀ + c₁·v = 0`: `v = −c₀/c₁`, with `c₁` decided nonzero.
fn linear(cx: &Context, num: &Poly, v: Var, point: &Point) -> Option<Interval> {
    let cs = num.coefficients_in(v);
    let c0 = evaluate(cx, &cs[0], point)?;
    let c1 = evaluate(cx, &cs[1], point)?;
    Some(c0.mul(&c1.inv()?).neg())
}

/// `a + b·√R = 0` with `R = r₀ + r₁·v`: `√R = −a/b ≥ 0`, so
/// `v = ((a/b)² − r₀)/r₁`.
fn isolated_root(cx: &Context, num: &Poly, v: Var, s: Var, point: &Point) -> Option<Interval> {
    let VarKind::Sqrt { radicand } = cx.kind(s) else {
        return None;
    };
    let ab = num.coefficients_in(s);
    let rs = radicand.coefficients_in(v);
    let a = evaluate(cx, &ab[0], point)?;
    let b = evaluate(cx, &ab[1], point)?;
    let root = a.mul(&b.inv()?).neg();
    // The root of a nonnegative radicand is nonnegative: −a/b < 0 has no
    // solution (squaring would give the other sign's).
    if root.lo.cmp0() == std::cmp::Ordering::Less {
        return None;
    }
    let r0 = evaluate(cx, &rs[0], point)?;
    let r1 = evaluate(cx, &rs[1], point)?;
    Some(root.square().sub(&r0).mul(&r1.inv()?))
}

/// `c₀ + c₁·v + c₂·v² = 0`: one of the two roots, in `signs` if either is.
fn quadratic(
    cx: &Context,
    num: &Poly,
    v: Var,
    point: &Point,
    signs: SignSet,
    rng: &mut ChaCha8Rng,
) -> Option<Interval> {
    let cs = num.coefficients_in(v);
    let c0 = evaluate(cx, &cs[0], point)?;
    let c1 = evaluate(cx, &cs[1], point)?;
    let c2 = evaluate(cx, &cs[2], point)?;
    let four = Interval::point(Rational::from(4));
    let discriminant = c1.square().sub(&four.mul(&c2).mul(&c0));
    if discriminant.lo.cmp0() == std::cmp::Ordering::Less {
        return None;
    }
    let root = discriminant.sqrt()?;
    let over = c2.mul(&Interval::point(Rational::from(2))).inv()?;
    let mut roots = [
        c1.neg().add(&root).mul(&over),
        c1.neg().sub(&root).mul(&over),
    ];
    if rng.random_bool(0.5) {
        roots.swap(0, 1);
    }
    roots.into_iter().find(|r| within(r, signs))
}

/// Whether every value of `x` lies in `signs`.
fn within(x: &Interval, signs: SignSet) -> bool {
    x.sign()
        .is_some_and(|s| SignSet::of_rational(&Rational::from(s)).within(signs))
}

/// Trial values of the symbol for a sign change: magnitudes from 10⁻³ to
/// 10³, with the signs the domain allows, ascending.
fn trial_values(signs: SignSet) -> Vec<Rational> {
    const MAGNITUDES: [(i64, i64); 11] = [
        (1, 1000),
        (1, 100),
        (1, 10),
        (1, 4),
        (1, 2),
        (1, 1),
        (2, 1),
        (4, 1),
        (10, 1),
        (100, 1),
        (1000, 1),
    ];
    let mut values = Vec::new();
    if signs.intersect(SignSet::NEG) != SignSet::EMPTY {
        values.extend(MAGNITUDES.iter().rev().map(|&q| -Rational::from(q)));
    }
    if signs.may_be_zero() {
        values.push(Rational::new());
    }
    if signs.intersect(SignSet::POS) != SignSet::EMPTY {
        values.extend(MAGNITUDES.iter().map(|&q| Rational::from(q)));
    }
    values
}

/// Bisection steps once a sign change is found: the enclosure is then
/// 2⁻⁴⁸ of the first bracket, narrow enough to decide a step that is
/// wrong by more than rounding.
const BISECTIONS: usize = 48;

/// The sign of `num` at `point` with `v = x`: `Some(0)` only for an exact
/// zero, `None` where it is not decided (or undefined).
fn sign_at(cx: &Context, num: &Poly, v: Var, x: &Rational, point: &mut Point) -> Option<i8> {
    point.insert(v, Interval::point(x.clone()));
    let s = evaluate(cx, num, point).and_then(|i| i.sign());
    point.remove(&v);
    s
}

/// A root of `num` in `v` enclosed by a sign change, then bisected.
fn sign_change(
    cx: &Context,
    num: &Poly,
    v: Var,
    point: &Point,
    signs: SignSet,
    rng: &mut ChaCha8Rng,
) -> Option<Interval> {
    let mut work = point.clone();
    let values = trial_values(signs);
    let signs_at: Vec<Option<i8>> = values
        .iter()
        .map(|x| sign_at(cx, num, v, x, &mut work))
        .collect();
    if let Some(i) = signs_at.iter().position(|s| *s == Some(0)) {
        return Some(Interval::point(values[i].clone()));
    }
    let brackets: Vec<usize> = (1..values.len())
        .filter(|&i| matches!((signs_at[i - 1], signs_at[i]), (Some(a), Some(b)) if a == -b))
        .collect();
    if brackets.is_empty() {
        return None;
    }
    let i = brackets[rng.random_range(0..brackets.len())];
    let (mut lo, mut hi) = (values[i - 1].clone(), values[i].clone());
    let lo_sign = signs_at[i - 1]?;
    for _ in 0..BISECTIONS {
        let mid = Rational::from(&lo + &hi) / 2u32;
        match sign_at(cx, num, v, &mid, &mut work) {
            Some(0) => return Some(Interval::point(mid)),
            Some(s) if s == lo_sign => lo = mid,
            Some(_) => hi = mid,
            // Not decided at the midpoint: keep the bracket found so far.
            None => break,
        }
    }
    let bracket = Interval { lo, hi };
    // Continuity on the whole bracket: the strict evaluation succeeds only
    // if every radicand is nonnegative throughout, for every value of the
    // other symbols' enclosures.
    work.insert(v, bracket.clone());
    PointEvaluator::strict(cx, &work).poly(num)?;
    Some(bracket)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::context::RatFun;
    use crate::check::setup::Kind;
    use rand::SeedableRng;

    fn normal(d: RatFun) -> Normal {
        Normal { d, kind: Kind::Eq }
    }

    #[test]
    fn a_root_under_a_square_root_is_solved_exactly() {
        // √(v + 1) − 3 = 0 ⇒ v = 8, with no enclosure.
        let mut cx = Context::new();
        let v = cx.add_symbol("v", SignSet::POS);
        let r = cx
            .add(
                &RatFun::poly(Poly::var(v)),
                &RatFun::constant(Rational::from(1)),
            )
            .unwrap();
        let root = cx.sqrt(&r).unwrap();
        let d = cx.sub(&root, &RatFun::constant(Rational::from(3))).unwrap();
        let n = normal(d);
        let m = method(&cx, &n, v).unwrap();
        assert!(matches!(m, Method::IsolatedRoot(_)), "{m:?}");
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let Solved::Value(x) = solve(&cx, &n, v, m, &Point::new(), SignSet::POS, &mut rng) else {
            panic!("solved");
        };
        assert_eq!(x, Interval::point(Rational::from(8)));
        // √(v + 1) + 3 = 0 has no solution: the isolated root is negative.
        let d = cx.add(&root, &RatFun::constant(Rational::from(3))).unwrap();
        let n = normal(d);
        assert!(matches!(
            solve(&cx, &n, v, m, &Point::new(), SignSet::POS, &mut rng),
            Solved::Failed
        ));
    }

    #[test]
    fn a_root_known_by_a_sign_change_is_enclosed() {
        // v·√v − 2 = 0: v = 2^(2/3), irrational, enclosed.
        let mut cx = Context::new();
        let v = cx.add_symbol("v", SignSet::POS);
        let vp = RatFun::poly(Poly::var(v));
        let root = cx.sqrt(&vp).unwrap();
        let d = cx
            .sub(
                &cx.mul(&vp, &root).unwrap(),
                &RatFun::constant(Rational::from(2)),
            )
            .unwrap();
        let n = normal(d);
        let m = method(&cx, &n, v).unwrap();
        assert_eq!(m, Method::SignChange);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let Solved::Value(x) = solve(&cx, &n, v, m, &Point::new(), SignSet::POS, &mut rng) else {
            panic!("solved");
        };
        // x³ = 4 somewhere in [lo, hi].
        let cube = |q: &Rational| Rational::from(q * q) * q;
        assert!(cube(&x.lo) < 4 && cube(&x.hi) > 4, "{x:?}");
        assert!(Rational::from(&x.hi - &x.lo) < Rational::from((1, 1u64 << 40)));
    }

    #[test]
    fn a_quadratic_with_a_square_discriminant_is_solved_exactly() {
        // v² − 5v + 6 = 0 ⇒ v ∈ {2, 3}.
        let mut cx = Context::new();
        let v = cx.add_symbol("v", SignSet::POS);
        let p = Poly::var(v)
            .mul(&Poly::var(v))
            .sub(&Poly::var(v).scale(Rational::from(5)))
            .add(&Poly::constant(Rational::from(6)));
        let n = normal(RatFun::poly(p));
        let m = method(&cx, &n, v).unwrap();
        assert_eq!(m, Method::Quadratic);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let Solved::Value(x) = solve(&cx, &n, v, m, &Point::new(), SignSet::POS, &mut rng) else {
            panic!("solved");
        };
        assert!(x.is_point() && (x.lo == 2 || x.lo == 3), "{x:?}");
    }
}
