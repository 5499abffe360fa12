//! Printing polynomials and rational functions of a [`Context`] as text in
//! the derivation format's expression syntax (so a printed term can be
//! pasted back into a derivation file).

use super::coeff::Coeff;
use super::context::{Context, RatFun, VarKind};
use super::poly::{Monomial, Poly, Var};
use rug::Rational;

fn var_text(cx: &Context, v: Var) -> String {
    match cx.kind(v) {
        VarKind::Symbol { name } => name.clone(),
        VarKind::Sqrt { radicand } => format!("sqrt({})", poly_text(cx, radicand)),
        VarKind::Abs { inner } => format!("abs({})", poly_text(cx, inner)),
    }
}

fn monomial_text(cx: &Context, m: &Monomial) -> String {
    m.factors()
        .iter()
        .map(|&(v, e)| {
            let base = var_text(cx, v);
            if e == 1 {
                base
            } else {
                format!("{base}^{e}")
            }
        })
        .collect::<Vec<_>>()
        .join("*")
}

fn coefficient_prefix(c: &Coeff, monomial_is_one: bool) -> (bool, String) {
    let negative = c.is_negative();
    let a = Rational::from(c.to_rational().abs_ref());
    let text = if monomial_is_one {
        a.to_string()
    } else if a == 1 {
        String::new()
    } else if *a.denom() == 1 {
        format!("{}*", a.numer())
    } else if *a.numer() == 1 {
        format!("1/{}*", a.denom())
    } else {
        format!("{a}*")
    };
    (negative, text)
}

/// A polynomial as text, highest total degree first.
pub fn poly_text(cx: &Context, p: &Poly) -> String {
    if p.is_zero() {
        return "0".into();
    }
    let mut terms: Vec<(&Monomial, &Coeff)> = p.terms().collect();
    terms.sort_by(|a, b| b.0.degree().cmp(&a.0.degree()).then_with(|| b.0.cmp(a.0)));
    let mut out = String::new();
    for (i, (m, c)) in terms.iter().enumerate() {
        let (negative, prefix) = coefficient_prefix(c, m.is_one());
        match (i, negative) {
            (0, true) => out.push('-'),
            (0, false) => {}
            (_, true) => out.push_str(" - "),
            (_, false) => out.push_str(" + "),
        }
        out.push_str(&prefix);
        out.push_str(&monomial_text(cx, m));
    }
    out
}

fn wrapped(cx: &Context, p: &Poly) -> String {
    let t = poly_text(cx, p);
    if p.len() > 1 || t.starts_with('-') || t.contains('*') {
        format!("({t})")
    } else {
        t
    }
}

/// A rational function as text.
pub fn ratfun_text(cx: &Context, r: &RatFun) -> String {
    if r.den.as_constant().is_some_and(|c| c == 1) {
        return poly_text(cx, &r.num);
    }
    let num = poly_text(cx, &r.num);
    let num = if r.num.len() > 1 {
        format!("({num})")
    } else {
        num
    };
    format!("{num}/{}", wrapped(cx, &r.den))
}
