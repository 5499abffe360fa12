//! Reducing one stability condition `c(Δt) ≥ 0` to a statement about Δt,
//! written as a chain of derivation steps for the checker to certify.
//!
//! The reduction is planned here with the exact engine and then *proved*
//! by [`crate::check`] like any derivation (see [`super::chain`]): every
//! step below is one of the checker's rules, so a plan that is wrong is
//! reported unproved, never certified. The plan, for a condition `c`:
//!
//! 1. `c ≥ 0` itself, from the characteristic polynomial (an input), or
//!    `c ≥ 0 by identity` when the sign engine certifies it outright;
//! 2. `N ≥ 0`, multiplied by the denominator `E` (certified positive; the
//!    signs of `N` and `E` are flipped together when it is negative);
//! 3. `Q ≥ 0`, divided by `Δt^m` when `N = Δt^m·Q` (Δt > 0);
//! 4. then, by the shape of `Q = Σ q_k Δt^k`:
//!    - `Q` of certified sign `≥ 0`: `Q ≥ 0 by identity`, the condition
//!      holds for every Δt;
//!    - `Q` certified `< 0`: `Q < 0 by identity`, it holds for none;
//!    - degree 1, `q₁ < 0 ≤ q₀`: `Δt ≤ −q₀/q₁` by `divide by −q₁`;
//!    - degree 2, `q₂ < 0 ≤ q₀`: the monic `Δt² − pΔt − r ≤ 0` by `divide
//!      by −q₂` (the form of the note's (1.8)), `complete the square` with
//!      `h = p/2`, `take square roots` to `Δt − h ≤ √(h² + r)`, and `add h`
//!      to `Δt ≤ h + √(h² + r)`. Taking square roots keeps one side of
//!      `|Δt − h| ≤ √(h² + r)`; the other, `Δt − h + √(h² + r) > 0`, is a
//!      step of its own proved `by identity` (the other root is `≤ 0 <
//!      Δt`), so that the chain as a whole is an equivalence.
//!
//! Anything else is reported unproved with its shape.

use crate::algebra::context::{Context, RatFun, TooLarge};
use crate::algebra::poly::{Poly, Var};
use crate::algebra::sign::SignSet;
use crate::algebra::text::ratfun_text;
use rug::Rational;

/// What a condition says about the bound variable.
#[derive(Clone, Debug)]
pub enum Reduced {
    /// It holds for every admissible value.
    Always,
    /// It holds for none.
    Never,
    /// It holds exactly when the variable is at most `bound`.
    Upper {
        /// The bound.
        bound: RatFun,
    },
    /// The plan found no reduction (why).
    Unproved(String),
}

/// One planned step: id, relation text and justification text.
#[derive(Clone, Debug)]
pub struct PlannedStep {
    /// Step id in the generated derivation.
    pub id: String,
    /// The note-like words.
    pub title: String,
    /// The relation, in the derivation format.
    pub relation: String,
    /// `given "…"`, `from ID by RULE`, `by identity`.
    pub justification: String,
}

/// A condition's chain and what it reduces to.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The steps, first the condition itself.
    pub steps: Vec<PlannedStep>,
    /// The outcome the chain proves when all its steps are certified.
    pub outcome: Reduced,
}

fn text(cx: &Context, r: &RatFun) -> String {
    ratfun_text(cx, r)
}

fn paren(s: &str) -> String {
    format!("({s})")
}

fn poly_r(p: Poly) -> RatFun {
    RatFun::poly(p)
}

/// Plan the reduction of `condition ≥ 0` in the variable `x` (named
/// `x_name`), with step ids starting `prefix`.
pub fn plan(
    cx: &mut Context,
    condition: &RatFun,
    name: &str,
    x: Var,
    x_name: &str,
    prefix: &str,
) -> Result<Plan, TooLarge> {
    let c = cx.normalize(condition.clone())?;
    let mut steps = Vec::new();
    let mut k = 0;
    let id = |k: &mut usize| {
        *k += 1;
        format!("{prefix}.{k}")
    };
    if cx.sign(&c).within(SignSet::NONNEG) {
        // The condition itself, proved for every admissible value.
        steps.push(PlannedStep {
            id: id(&mut k),
            title: format!("stability condition {name}: it holds for every admissible value"),
            relation: format!("{} >= 0", text(cx, &c)),
            justification: "by identity".into(),
        });
        return Ok(Plan {
            steps,
            outcome: Reduced::Always,
        });
    }
    let first = id(&mut k);
    steps.push(PlannedStep {
        id: first.clone(),
        title: format!("stability condition {name}"),
        relation: format!("{} >= 0", text(cx, &c)),
        justification:
            "given \"a Jury condition of the characteristic polynomial of G, computed exactly\""
                .into(),
    });
    let mut last = first;
    // 2. clear the denominator.
    let den_sign = cx.sign_poly(&c.den);
    let (num, den) = if den_sign.within(SignSet::POS) {
        (c.num.clone(), c.den.clone())
    } else if den_sign.within(SignSet::NEG) {
        (c.num.neg(), c.den.neg())
    } else {
        return Ok(Plan {
            steps,
            outcome: Reduced::Unproved(format!(
                "the sign of the denominator {} is not certified",
                text(cx, &poly_r(c.den.clone()))
            )),
        });
    };
    if den.as_constant().is_none_or(|d| d != 1) {
        let step = id(&mut k);
        steps.push(PlannedStep {
            id: step.clone(),
            title: "clear the denominator".into(),
            relation: format!("{} >= 0", text(cx, &poly_r(num.clone()))),
            justification: format!(
                "from {last} by multiply by {}",
                paren(&text(cx, &poly_r(den)))
            ),
        });
        last = step;
    }
    // 3. divide by x^m.
    let coefficients = num.coefficients_in(x);
    let m = coefficients.iter().take_while(|q| q.is_zero()).count();
    let q: Vec<Poly> = coefficients[m..].to_vec();
    let mut qpoly = Poly::zero();
    for (i, qi) in q.iter().enumerate() {
        qpoly = qpoly.add(&qi.mul(&Poly::monomial(
            crate::algebra::poly::Monomial::var(x, i as u32),
            Rational::from(1),
        )));
    }
    if m > 0 {
        if !cx.var_sign(x).within(SignSet::POS) {
            return Ok(Plan {
                steps,
                outcome: Reduced::Unproved(format!("{x_name} is not declared positive")),
            });
        }
        let step = id(&mut k);
        let power = if m == 1 {
            x_name.to_string()
        } else {
            format!("{x_name}^{m}")
        };
        steps.push(PlannedStep {
            id: step.clone(),
            title: format!("divide by {power} > 0"),
            relation: format!("{} >= 0", text(cx, &poly_r(qpoly.clone()))),
            justification: format!("from {last} by divide by {power}"),
        });
        last = step;
    }
    let qs = cx.sign_poly(&qpoly);
    if qs.within(SignSet::NONNEG) {
        steps.push(PlannedStep {
            id: id(&mut k),
            title: "it holds for every admissible value".into(),
            relation: format!("{} >= 0", text(cx, &poly_r(qpoly))),
            justification: "by identity".into(),
        });
        return Ok(Plan {
            steps,
            outcome: Reduced::Always,
        });
    }
    if qs.within(SignSet::NEG) {
        steps.push(PlannedStep {
            id: id(&mut k),
            title: "it holds for no admissible value".into(),
            relation: format!("{} < 0", text(cx, &poly_r(qpoly))),
            justification: "by identity".into(),
        });
        return Ok(Plan {
            steps,
            outcome: Reduced::Never,
        });
    }
    let sign = |cx: &Context, p: &Poly| cx.sign_poly(p);
    match q.len() {
        2 if sign(cx, &q[1]).within(SignSet::NEG) && sign(cx, &q[0]).within(SignSet::NONNEG) => {
            let minus_q1 = poly_r(q[1].neg());
            let bound = cx.div(&poly_r(q[0].clone()), &minus_q1)?;
            steps.push(PlannedStep {
                id: id(&mut k),
                title: format!("the bound on {x_name}"),
                relation: format!("{x_name} <= {}", text(cx, &bound)),
                justification: format!("from {last} by divide by {}", paren(&text(cx, &minus_q1))),
            });
            Ok(Plan {
                steps,
                outcome: Reduced::Upper { bound },
            })
        }
        3 if sign(cx, &q[2]).within(SignSet::NEG) && sign(cx, &q[0]).within(SignSet::NONNEG) => {
            let minus_q2 = poly_r(q[2].neg());
            let p = cx.div(&poly_r(q[1].clone()), &minus_q2)?;
            let r = cx.div(&poly_r(q[0].clone()), &minus_q2)?;
            let step = id(&mut k);
            steps.push(PlannedStep {
                id: step.clone(),
                title: "the quadratic, monic".into(),
                relation: format!(
                    "{x_name}^2 - {}*{x_name} - {} <= 0",
                    paren(&text(cx, &p)),
                    paren(&text(cx, &r))
                ),
                justification: format!("from {last} by divide by {}", paren(&text(cx, &minus_q2))),
            });
            last = step;
            let half = cx.mul(&p, &RatFun::constant(Rational::from((1, 2))))?;
            let h2 = cx.mul(&half, &half)?;
            let radicand = cx.add(&h2, &r)?;
            if !cx.sign(&radicand).within(SignSet::NONNEG) {
                return Ok(Plan {
                    steps,
                    outcome: Reduced::Unproved("the discriminant's sign is not certified".into()),
                });
            }
            let root = cx.sqrt(&radicand)?;
            let bound = cx.add(&half, &root)?;
            let (ht, rt) = (paren(&text(cx, &half)), paren(&text(cx, &r)));
            let sqrt = format!("sqrt({ht}^2 + {rt})");
            let square = id(&mut k);
            steps.push(PlannedStep {
                id: square.clone(),
                title: "complete the square".into(),
                relation: format!("({x_name} - {ht})^2 - {ht}^2 - {rt} <= 0"),
                justification: format!("from {last} by complete the square"),
            });
            let roots = id(&mut k);
            steps.push(PlannedStep {
                id: roots.clone(),
                title: "take square roots: the upper side".into(),
                relation: format!("{x_name} - {ht} <= {sqrt}"),
                justification: format!("from {square} by take square roots"),
            });
            steps.push(PlannedStep {
                id: id(&mut k),
                title: "the dropped side holds for every admissible value (the other root is \
                        below zero)"
                    .into(),
                relation: format!("{x_name} - {ht} + {sqrt} > 0"),
                justification: "by identity".into(),
            });
            steps.push(PlannedStep {
                id: id(&mut k),
                title: format!("the bound on {x_name}: the positive root"),
                relation: format!("{x_name} <= {ht} + {sqrt}"),
                justification: format!("from {roots} by add {ht}"),
            });
            Ok(Plan {
                steps,
                outcome: Reduced::Upper { bound },
            })
        }
        d => Ok(Plan {
            steps,
            outcome: Reduced::Unproved(format!(
                "the condition is a polynomial of degree {} in {x_name} whose coefficients' \
                 signs do not give a single bound",
                d.saturating_sub(1)
            )),
        }),
    }
}
