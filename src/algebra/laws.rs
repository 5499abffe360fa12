//! Property tests of the exact core: the laws every other layer relies on.
//!
//! Coefficients switch between a machine-word fast path and GMP rationals;
//! polynomials are sorted term maps; normalisation cancels and reduces
//! rational functions. Each law is checked on random inputs against plain
//! `rug::Rational` arithmetic or by evaluating at random rational points,
//! which is exact: a law that holds here holds, not nearly holds.

use super::coeff::Coeff;
use super::context::{Context, RatFun};
use super::poly::{Monomial, Poly, Var};
use super::sign::SignSet;
use proptest::prelude::*;
use rug::Rational;

/// Coefficients near the fast path's limits as well as small ones.
fn coeff() -> impl Strategy<Value = (i64, i64)> {
    let numerator = prop_oneof![
        -20i64..=20,
        Just(i64::MAX),
        Just(i64::MIN + 1),
        any::<i64>().prop_filter("not MIN", |n| *n != i64::MIN),
    ];
    let denominator = prop_oneof![1i64..=12, Just(i64::MAX), 1i64..=i64::MAX];
    (numerator, denominator)
}

fn rational((n, d): (i64, i64)) -> Rational {
    Rational::from((n, d))
}

/// A polynomial in three variables with up to five terms of degree ≤ 3 in
/// each variable.
fn poly() -> impl Strategy<Value = Poly> {
    prop::collection::vec(
        ((-9i64..=9, 1i64..=5), [0u32..=3, 0u32..=3, 0u32..=3]),
        0..=5,
    )
    .prop_map(|terms| {
        let mut p = Poly::zero();
        for ((n, d), exponents) in terms {
            let mut m = Monomial::one();
            for (x, e) in exponents.into_iter().enumerate() {
                if e > 0 {
                    m = m.mul(&Monomial::var(x as Var, e));
                }
            }
            p.add_term(m, Coeff::from((n, d)));
        }
        p
    })
}

/// A point with three rational coordinates, none zero (so that negative
/// powers of a variable are defined there).
fn point() -> impl Strategy<Value = [Rational; 3]> {
    std::array::from_fn::<_, 3, _>(|_| (1i64..=30, 1i64..=7, any::<bool>())).prop_map(|coords| {
        coords.map(|(n, d, negative)| {
            let q = Rational::from((n, d));
            if negative {
                -q
            } else {
                q
            }
        })
    })
}

/// The exact value of `p` at `at`.
fn value(p: &Poly, at: &[Rational; 3]) -> Rational {
    let mut sum = Rational::new();
    for (m, c) in p.terms() {
        let mut term = c.to_rational();
        for &(x, e) in m.factors() {
            for _ in 0..e {
                term *= &at[x as usize];
            }
        }
        sum += term;
    }
    sum
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn coefficients_agree_with_gmp_rationals(a in coeff(), b in coeff()) {
        let (ca, cb) = (Coeff::from(a), Coeff::from(b));
        let (qa, qb) = (rational(a), rational(b));
        prop_assert_eq!(ca.add(&cb).to_rational(), Rational::from(&qa + &qb));
        prop_assert_eq!(ca.sub(&cb).to_rational(), Rational::from(&qa - &qb));
        prop_assert_eq!(ca.mul(&cb).to_rational(), Rational::from(&qa * &qb));
        prop_assert_eq!(ca.neg().to_rational(), Rational::from(-&qa));
        match cb.recip() {
            Some(r) => prop_assert_eq!(r.to_rational(), Rational::from(qb.recip_ref())),
            None => prop_assert!(qb == 0),
        }
        if qb != 0 {
            let q = ca.div(&cb).expect("a nonzero divisor");
            prop_assert_eq!(q.to_rational(), Rational::from(&qa / &qb));
        }
        prop_assert_eq!(ca.cmp0(), qa.cmp0());
        prop_assert_eq!(ca.is_zero(), qa == 0);
    }

    #[test]
    fn polynomials_form_a_commutative_ring(p in poly(), q in poly(), r in poly()) {
        prop_assert_eq!(p.add(&q), q.add(&p));
        prop_assert_eq!(p.mul(&q), q.mul(&p));
        prop_assert_eq!(p.add(&q).add(&r), p.add(&q.add(&r)));
        prop_assert_eq!(p.mul(&q).mul(&r), p.mul(&q.mul(&r)));
        prop_assert_eq!(p.mul(&q.add(&r)), p.mul(&q).add(&p.mul(&r)));
        prop_assert_eq!(p.sub(&p), Poly::zero());
        prop_assert_eq!(p.add(&p.neg()), Poly::zero());
        prop_assert_eq!(p.mul(&Poly::one()), p.clone());
        prop_assert!(p.mul(&Poly::zero()).is_zero());
        // No zero coefficient is ever stored.
        prop_assert!(p.mul(&q).sub(&r).terms().all(|(_, c)| !c.is_zero()));
    }

    #[test]
    fn evaluation_is_a_ring_homomorphism(p in poly(), q in poly(), at in point()) {
        prop_assert_eq!(value(&p.add(&q), &at), value(&p, &at) + value(&q, &at));
        prop_assert_eq!(value(&p.mul(&q), &at), value(&p, &at) * value(&q, &at));
        let half = Rational::from((1, 2));
        prop_assert_eq!(value(&p.scale(half.clone()), &at), value(&p, &at) * half);
    }

    #[test]
    fn exact_division_undoes_multiplication(p in poly(), q in poly()) {
        prop_assume!(!q.is_zero());
        prop_assert_eq!(p.mul(&q).div_exact(&q), Some(p.clone()));
    }

    #[test]
    fn substitution_is_evaluation_at_the_substituted_value(
        p in poly(), v in poly(), at in point()
    ) {
        let substituted = p.substitute(0, &v);
        let mut moved = at.clone();
        moved[0] = value(&v, &at);
        prop_assert_eq!(value(&substituted, &at), value(&p, &moved));
    }

    #[test]
    fn normalisation_keeps_the_value_of_a_rational_function(
        num in poly(), den in poly(), factor in poly(), at in point()
    ) {
        let cx = context();
        prop_assume!(!den.is_zero() && !factor.is_zero());
        // A common factor for normalisation to cancel.
        let r = RatFun { num: num.mul(&factor), den: den.mul(&factor) };
        let den_value = value(&r.den, &at);
        prop_assume!(den_value != 0);
        let before = value(&r.num, &at) / den_value;
        let normal = cx.normalize(r).expect("small inputs stay within the work limit");
        let after_den = value(&normal.den, &at);
        // Cancelling can only remove zeros of the denominator, never add one.
        prop_assert!(after_den != 0);
        prop_assert_eq!(value(&normal.num, &at) / after_den, before);
    }

    #[test]
    fn context_arithmetic_keeps_values(
        a in poly(), b in poly(), c in poly(), at in point()
    ) {
        let cx = context();
        prop_assume!(!c.is_zero() && value(&c, &at) != 0);
        let ra = RatFun::poly(a.clone());
        let rb = RatFun { num: b.clone(), den: c.clone() };
        let eval = |r: &RatFun| {
            let d = value(&r.den, &at);
            (d != 0).then(|| value(&r.num, &at) / d)
        };
        let (va, vb) = (value(&a, &at), value(&b, &at) / value(&c, &at));
        prop_assert_eq!(eval(&cx.add(&ra, &rb).unwrap()), Some(Rational::from(&va + &vb)));
        prop_assert_eq!(eval(&cx.sub(&ra, &rb).unwrap()), Some(Rational::from(&va - &vb)));
        prop_assert_eq!(eval(&cx.mul(&ra, &rb).unwrap()), Some(Rational::from(&va * &vb)));
        if vb != 0 {
            prop_assert_eq!(eval(&cx.div(&ra, &rb).unwrap()), Some(Rational::from(&va / &vb)));
        }
        let squared = cx.pow(&rb, 2).unwrap();
        prop_assert_eq!(eval(&squared), Some(Rational::from(&vb * &vb)));
        prop_assert!(cx.equal(&cx.add(&ra, &rb).unwrap(), &cx.add(&rb, &ra).unwrap()).unwrap());
    }
}

/// A context with three real symbols and no assumptions.
fn context() -> Context {
    let mut cx = Context::new();
    for name in ["x", "y", "z"] {
        cx.add_symbol(name, SignSet::ALL);
    }
    cx
}
