//! Printing polynomials and rational functions of a [`Context`] as text:
//! in the derivation format's expression syntax (so a printed term can be
//! pasted back into a derivation file), or typeset for prose (`2·Δt·H³`,
//! `√(…)`, `|…|`, the symbols' display names).

use super::coeff::Coeff;
use super::context::{Context, RatFun, VarKind};
use super::poly::{Monomial, Poly, Var};
use rug::Rational;

/// How to print.
struct Style<'a> {
    /// Typeset for reading rather than the input syntax.
    typeset: bool,
    /// A symbol's name as printed.
    name: &'a dyn Fn(Var, &str) -> String,
}

impl Style<'_> {
    fn times(&self) -> &'static str {
        if self.typeset {
            "·"
        } else {
            "*"
        }
    }
}

fn superscript(e: u32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    e.to_string()
        .bytes()
        .map(|b| DIGITS[usize::from(b - b'0')])
        .collect()
}

fn var_text(cx: &Context, s: &Style<'_>, v: Var) -> String {
    match cx.kind(v) {
        VarKind::Symbol { name } => (s.name)(v, name),
        VarKind::Sqrt { radicand } if s.typeset => format!("√({})", poly_styled(cx, s, radicand)),
        VarKind::Abs { inner } if s.typeset => format!("|{}|", poly_styled(cx, s, inner)),
        VarKind::Sqrt { radicand } => format!("sqrt({})", poly_styled(cx, s, radicand)),
        VarKind::Abs { inner } => format!("abs({})", poly_styled(cx, s, inner)),
        VarKind::Root { radicand, index } => {
            format!("({})^(1/{index})", poly_styled(cx, s, radicand))
        }
        VarKind::Function { func, num, den } => {
            let arg = if den.as_constant().is_some_and(|c| c == 1) {
                poly_styled(cx, s, num)
            } else {
                format!(
                    "({})/({})",
                    poly_styled(cx, s, num),
                    poly_styled(cx, s, den)
                )
            };
            format!("{}({arg})", func.name())
        }
    }
}

fn monomial_text(cx: &Context, s: &Style<'_>, m: &Monomial) -> String {
    m.factors()
        .iter()
        .map(|&(v, e)| {
            let base = var_text(cx, s, v);
            match (e, s.typeset) {
                (1, _) => base,
                (_, true) => format!("{base}{}", superscript(e)),
                (_, false) => format!("{base}^{e}"),
            }
        })
        .collect::<Vec<_>>()
        .join(s.times())
}

/// The sign of a term's coefficient, the text before its monomial, and
/// the text after it (a typeset denominator: `y/2` rather than `1/2·y`).
fn coefficient_parts(s: &Style<'_>, c: &Coeff, monomial_is_one: bool) -> (bool, String, String) {
    let negative = c.is_negative();
    let a = Rational::from(c.to_rational().abs_ref());
    let times = s.times();
    if s.typeset && !monomial_is_one && *a.denom() != 1 {
        let before = if *a.numer() == 1 {
            String::new()
        } else {
            format!("{}{times}", a.numer())
        };
        return (negative, before, format!("/{}", a.denom()));
    }
    let text = if monomial_is_one {
        a.to_string()
    } else if a == 1 {
        String::new()
    } else if *a.denom() == 1 {
        format!("{}{times}", a.numer())
    } else if *a.numer() == 1 {
        format!("1/{}{times}", a.denom())
    } else {
        format!("{a}{times}")
    };
    (negative, text, String::new())
}

fn poly_styled(cx: &Context, s: &Style<'_>, p: &Poly) -> String {
    if p.is_zero() {
        return "0".into();
    }
    let mut terms: Vec<(&Monomial, &Coeff)> = p.terms().collect();
    terms.sort_by(|a, b| b.0.degree().cmp(&a.0.degree()).then_with(|| b.0.cmp(a.0)));
    let mut out = String::new();
    let minus = if s.typeset { "−" } else { "-" };
    for (i, (m, c)) in terms.iter().enumerate() {
        let (negative, prefix, suffix) = coefficient_parts(s, c, m.is_one());
        match (i, negative) {
            (0, true) => out.push_str(minus),
            (0, false) => {}
            (_, true) => {
                out.push(' ');
                out.push_str(minus);
                out.push(' ');
            }
            (_, false) => out.push_str(" + "),
        }
        out.push_str(&prefix);
        out.push_str(&monomial_text(cx, s, m));
        out.push_str(&suffix);
    }
    out
}

fn wrapped(cx: &Context, s: &Style<'_>, p: &Poly) -> String {
    let t = poly_styled(cx, s, p);
    let starts_negative = t.starts_with('-') || t.starts_with('−');
    if p.len() > 1 || starts_negative || t.contains(s.times()) {
        format!("({t})")
    } else {
        t
    }
}

fn ratfun_styled(cx: &Context, s: &Style<'_>, r: &RatFun) -> String {
    if r.den.as_constant().is_some_and(|c| c == 1) {
        return poly_styled(cx, s, &r.num);
    }
    // A single term's rational coefficient joins the denominator when
    // typeset: `−T²·g/(4·π²)`, not `−T²·g/4/π²`.
    if s.typeset && r.num.len() == 1 {
        if let Some((_, c)) = r.num.terms().next() {
            let q = c.to_rational();
            if *q.denom() != 1 {
                let d = Rational::from(q.denom().clone());
                let folded = RatFun {
                    num: r.num.scale(d.clone()),
                    den: r.den.scale(d),
                };
                return ratfun_styled(cx, s, &folded);
            }
        }
    }
    let num = poly_styled(cx, s, &r.num);
    let num = if r.num.len() > 1 {
        format!("({num})")
    } else {
        num
    };
    format!("{num}/{}", wrapped(cx, s, &r.den))
}

const AS_WRITTEN: Style<'static> = Style {
    typeset: false,
    name: &|_, name| name.to_string(),
};

/// A rational function as text.
pub fn ratfun_text(cx: &Context, r: &RatFun) -> String {
    ratfun_styled(cx, &AS_WRITTEN, r)
}

/// A rational function typeset for prose, each symbol printed by `name`
/// (its display name): `2·Δt·A·B·C·η·H`, `H³/(σ·ν)`, `√(…)`, `|…|`.
pub fn ratfun_typeset(cx: &Context, r: &RatFun, name: &dyn Fn(Var) -> String) -> String {
    let style = Style {
        typeset: true,
        name: &|v, _| name(v),
    };
    ratfun_styled(cx, &style, r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::sign::SignSet;

    #[test]
    fn typeset_and_as_written() {
        let mut cx = Context::new();
        let dt = cx.add_symbol("dt", SignSet::POS);
        let h = cx.add_symbol("H", SignSet::POS);
        let p = Poly::var(dt)
            .mul(&Poly::var(h).mul(&Poly::var(h)).mul(&Poly::var(h)))
            .scale(Rational::from(2))
            .sub(&Poly::constant(Rational::from(1)))
            .add(&Poly::var(h).scale(Rational::from((3, 4))));
        let r = RatFun {
            num: p,
            den: Poly::var(h),
        };
        assert_eq!(ratfun_text(&cx, &r), "(2*dt*H^3 + 3/4*H - 1)/H");
        let name = |v: Var| {
            if v == dt {
                "Δt".to_string()
            } else {
                "H".to_string()
            }
        };
        assert_eq!(ratfun_typeset(&cx, &r, &name), "(2·Δt·H³ + 3·H/4 − 1)/H");
    }
}
