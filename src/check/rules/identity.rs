//! `identity` on an inequality (or `≠`) that the sign rules alone do not
//! certify: a sum of squares.
//!
//! The normal form `d = num/den ⋈ 0` holds everywhere when the sign of `den`
//! is certified and `∓num` is a sum of squares, plus terms whose signs the
//! domains certify: `x² − 2xy + y² ≥ 0` as `(x − y)²`, `a² + a·b + b² + 1 > 0`
//! as `(a + b/2)² + 3/4·b² + 1`. Strictness comes from a positive constant
//! square, or from the terms of certified sign. When neither works, the
//! reason lists what was tried.

use super::text;
use crate::algebra::context::RatFun;
use crate::algebra::poly::Poly;
use crate::algebra::sign::SignSet;
use crate::algebra::squares::{sum_of_squares, SumOfSquares};
use crate::check::claims::{self, Claim, Claims};
use crate::check::report::{Certificate, Implication, SignFact, Verdict};
use crate::check::setup::{Kind, Normal, Setup};
use crate::check::step::Outcome;
use crate::syntax::ast::{RelOp, Step};

/// `target ≥ 0` by squares, possibly after taking out the terms of
/// certified sign: the signs `target` is certified to take, with the
/// squares used.
fn nonnegative(setup: &Setup<'_>, target: &Poly) -> Option<(SignSet, SumOfSquares, Poly)> {
    if let Some(s) = sum_of_squares(target) {
        let sign = if s.strict {
            SignSet::POS
        } else {
            SignSet::NONNEG
        };
        return Some((sign, s, Poly::zero()));
    }
    // Take out the terms of certified sign the squares cannot use (not
    // squares themselves) first, then every term of certified sign.
    for keep_squares in [true, false] {
        let mut definite = Poly::zero();
        let mut rest = Poly::zero();
        for (m, c) in target.terms() {
            let term = Poly::monomial(m.clone(), c.clone());
            let square = m.factors().iter().all(|(_, e)| e % 2 == 0);
            let certified = setup.cx.sign_poly(&term).within(SignSet::NONNEG);
            if !m.is_one() && certified && !(keep_squares && square) {
                definite.add_assign(&term);
            } else {
                rest.add_assign(&term);
            }
        }
        if definite.is_zero() || rest.is_zero() {
            continue;
        }
        let Some(s) = sum_of_squares(&rest) else {
            continue;
        };
        let squares = if s.strict {
            SignSet::POS
        } else {
            SignSet::NONNEG
        };
        let sign = setup.cx.sign_poly(&definite).add(squares);
        return Some((sign, s, definite));
    }
    None
}

fn squares_text(setup: &Setup<'_>, s: &SumOfSquares) -> String {
    s.squares
        .iter()
        .map(|(w, l)| {
            let l = text(setup, &RatFun::poly(l.clone()));
            if *w == 1 {
                format!("({l})^2")
            } else {
                format!("{w}*({l})^2")
            }
        })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// Check `identity` for an inequality or `≠` the sign rules did not
/// certify: by squares, or unproved with what was tried.
pub fn inequality(setup: &mut Setup<'_>, step: &Step, n: &Normal) -> Outcome {
    let wanted = n.kind.true_signs();
    let structural = setup.cx.sign(&n.d);
    let den_sign = setup.cx.sign_poly(&n.d.den);
    // Signs as the reader wrote the step: lhs − rhs, not the normal form.
    let as_written = |s: SignSet| {
        if matches!(step.relation.op.value, RelOp::Gt | RelOp::Ge) {
            s.neg()
        } else {
            s
        }
    };
    let mut tried = vec![format!(
        "the sign rules give lhs − rhs {} under the assumptions{}",
        as_written(structural).relation(),
        if n.kind == Kind::Ne {
            String::new()
        } else {
            format!(" (needed: {})", as_written(wanted).relation())
        }
    )];
    let orientation = if den_sign == SignSet::POS {
        Some(-1)
    } else if den_sign == SignSet::NEG {
        Some(1)
    } else {
        tried.push(format!(
            "the denominator {} is {} under the assumptions, so the sign of the numerator \
             does not settle it",
            text(setup, &RatFun::poly(n.d.den.clone())),
            den_sign.relation()
        ));
        None
    };
    // d ≤ 0 ⇔ −num ≥ 0 for den > 0 (num ≥ 0 for den < 0); for ≠ either.
    let candidates: Vec<i32> = match (n.kind, orientation) {
        (_, None) => Vec::new(),
        (Kind::Ne, _) => vec![-1, 1],
        (_, Some(k)) => vec![k],
    };
    for k in candidates {
        let target = if k == -1 {
            n.d.num.neg()
        } else {
            n.d.num.clone()
        };
        let Some((sign, squares, definite)) = nonnegative(setup, &target) else {
            continue;
        };
        let enough = match n.kind {
            Kind::Lt | Kind::Ne => sign == SignSet::POS,
            _ => sign.within(SignSet::NONNEG),
        };
        if !enough {
            tried.push(format!(
                "{}(the numerator) = {}{} is only ≥ 0, and the step needs it > 0",
                if k == -1 { "−" } else { "" },
                squares_text(setup, &squares),
                definite_text(setup, &definite)
            ));
            continue;
        }
        // The sign of lhs − rhs as the reader wrote it.
        let d_sign = if k == -1 { sign.neg() } else { sign }.mul(den_sign);
        let shown = as_written(d_sign);
        let mut o = Outcome::new(Verdict::Certified);
        o.implication = Some(Implication::Equivalent);
        o.orientation = Some(1);
        o.certificate = Some(squares_certificate(
            setup,
            n,
            k,
            (&squares, &definite),
            shown,
        ));
        o.claims = Some(claims(step, n));
        return o;
    }
    if orientation.is_some() {
        tried.push(format!(
            "no sum of squares was found for ±(the numerator) {} (the whole of it, and what is \
             left after the terms of certified sign)",
            text(setup, &RatFun::poly(n.d.num.clone()))
        ));
    }
    Outcome::unproved(format!(
        "not certified to hold for all values: {}",
        tried.join("; ")
    ))
}

/// ` + definite` as text, or nothing when there are no terms of certified
/// sign beside the squares.
fn definite_text(setup: &Setup<'_>, definite: &Poly) -> String {
    if definite.is_zero() {
        String::new()
    } else {
        format!(" + {}", text(setup, &RatFun::poly(definite.clone())))
    }
}

/// The certificate of `lhs − rhs = ±(squares + definite) / den`, of the
/// sign `shown` as the step is written.
fn squares_certificate(
    setup: &Setup<'_>,
    n: &Normal,
    k: i32,
    (squares, definite): (&SumOfSquares, &Poly),
    shown: SignSet,
) -> Certificate {
    let den_sign = setup.cx.sign_poly(&n.d.den);
    Certificate {
        identity: format!(
            "lhs − rhs = {}({}{}) / ({}), a sum of squares{} over a denominator {}",
            if k == -1 { "−" } else { "" },
            squares_text(setup, squares),
            definite_text(setup, definite),
            text(setup, &RatFun::poly(n.d.den.clone())),
            if definite.is_zero() {
                ""
            } else {
                " plus terms of certified sign"
            },
            den_sign.relation()
        ),
        multiplier: SignFact {
            expression: "lhs − rhs".into(),
            sign: shown.relation().into(),
            because: setup.because(&n.d),
        },
    }
}

/// What the numeric cross-check tests for an inequality or `≠` identity:
/// lhs − rhs (as the normal form has it) has the certified sign everywhere.
pub fn claims(step: &Step, n: &Normal) -> Claims {
    Claims::certified(vec![Claim::Sign {
        expr: claims::difference(&step.relation),
        signs: n.kind.true_signs(),
    }])
}
