//! Cancelling known factors between numerator and denominator.
//!
//! The engine has no multivariate gcd, and a rational function built from
//! `G = M⁻¹·N` carries the same factor (the pivots, `ρH² + Δt·ηC` for the
//! note) in numerator and denominator once it is squared or summed. The
//! candidates are known, though: the primitive parts of the denominators of
//! `G`'s entries. Each is divided out of both, exactly, as often as it goes
//! into both; a factor that does not divide exactly stays.

use crate::algebra::coeff::Coeff;
use crate::algebra::context::{Context, RatFun, TooLarge};
use crate::algebra::poly::Poly;

/// The primitive part of `p`: without its monomial content and constant
/// content, and with a positive leading coefficient; `None` for a monomial.
pub fn primitive(p: &Poly) -> Option<Poly> {
    let m = p.monomial_content();
    let q = p.div_monomial(&m);
    if q.len() < 2 {
        return None;
    }
    let c = q.content();
    let mut q = q.scale(c.recip().unwrap_or(Coeff::ONE));
    if q.leading().is_some_and(|(_, c)| c.is_negative()) {
        q = q.neg();
    }
    Some(q)
}

/// `r` with every candidate factor divided out of numerator and
/// denominator as often as it divides both.
pub fn cancel(cx: &Context, r: &RatFun, candidates: &[Poly]) -> Result<RatFun, TooLarge> {
    let mut num = r.num.clone();
    let mut den = r.den.clone();
    for f in candidates {
        loop {
            let (Some(n), Some(d)) = (num.div_exact(f), den.div_exact(f)) else {
                break;
            };
            cx.charge(n.weight() + d.weight())?;
            num = n;
            den = d;
        }
    }
    cx.normalize(RatFun { num, den })
}
