//! Truncated Laurent series in one variable, with exact coefficients.
//!
//! Used for limits: a side of a relation is expanded in `t = x` (for
//! `x → 0⁺`) or `t = 1/x` (for `x → ∞`). Coefficients are rational functions
//! of the other symbols (square roots of them included), so the expansion is
//! exact term by term. Square roots and absolute values whose argument depends
//! on `x` are expanded too: `√R = √r₀ · t^(v/2) · (1 + u)^(1/2)` with the
//! binomial series, where the leading coefficient `r₀` must be certified
//! positive. A series knows how far it is exact: terms are known below
//! `end`, the rest is `O(t^end)`.

use super::context::{Context, RatFun, TooLarge, VarKind};
use super::poly::{Monomial, Poly, Var};
use super::sign::SignSet;
use rug::Rational;
use std::collections::{BTreeMap, HashMap};

/// Where the expansion variable tends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Point {
    /// `x → 0⁺`, `t = x`.
    Zero,
    /// `x → ∞`, `t = 1/x`.
    Infinity,
}

/// Why a series could not be formed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SeriesError {
    /// Expressions grew beyond the term budget.
    TooLarge,
    /// A leading coefficient's sign is not certified (text says which).
    Uncertified(String),
    /// A square root of a series with odd valuation (a half-integer power).
    HalfPower,
}

impl From<TooLarge> for SeriesError {
    fn from(_: TooLarge) -> Self {
        SeriesError::TooLarge
    }
}

/// `Σ c_k t^k` for `k < end`, plus `O(t^end)`.
#[derive(Clone, Debug)]
pub struct Series {
    /// Nonzero coefficients by exponent.
    pub terms: BTreeMap<i32, RatFun>,
    /// First exponent not known (`i32::MAX` for an exact finite sum).
    pub end: i32,
}

impl Series {
    fn constant(c: RatFun) -> Self {
        let mut terms = BTreeMap::new();
        if !c.is_zero() {
            terms.insert(0, c);
        }
        Series {
            terms,
            end: i32::MAX,
        }
    }

    /// The lowest exponent with a nonzero coefficient.
    pub fn valuation(&self) -> Option<i32> {
        self.terms.keys().next().copied()
    }
}

/// Builds series of one context's expressions in one variable.
pub struct Expander<'a> {
    cx: &'a mut Context,
    x: Var,
    point: Point,
    /// Number of terms kept after a division or square root.
    terms: i32,
    atom_series: HashMap<Var, Series>,
}

impl<'a> Expander<'a> {
    /// An expander in `x` at `point`, keeping `terms` relative terms.
    pub fn new(cx: &'a mut Context, x: Var, point: Point, terms: i32) -> Self {
        Expander {
            cx,
            x,
            point,
            terms,
            atom_series: HashMap::new(),
        }
    }

    fn depends_on_x(&self, v: Var) -> bool {
        if v == self.x {
            return true;
        }
        match self.cx.kind(v) {
            VarKind::Symbol { .. } => false,
            kind => kind
                .arguments()
                .into_iter()
                .any(|p| p.vars().iter().any(|w| self.depends_on_x(*w))),
        }
    }

    fn add(&self, a: &Series, b: &Series) -> Result<Series, SeriesError> {
        let end = a.end.min(b.end);
        let mut terms = BTreeMap::new();
        for (k, c) in a.terms.iter().chain(b.terms.iter()) {
            if *k >= end {
                continue;
            }
            let sum = match terms.remove(k) {
                Some(prev) => self.cx.add(&prev, c)?,
                None => c.clone(),
            };
            if !sum.is_zero() {
                terms.insert(*k, sum);
            }
        }
        Ok(Series { terms, end })
    }

    fn scale(&self, a: &Series, c: &RatFun) -> Result<Series, SeriesError> {
        let mut terms = BTreeMap::new();
        for (k, v) in &a.terms {
            let p = self.cx.mul(v, c)?;
            if !p.is_zero() {
                terms.insert(*k, p);
            }
        }
        Ok(Series { terms, end: a.end })
    }

    fn mul(&self, a: &Series, b: &Series) -> Result<Series, SeriesError> {
        let va = a.valuation().unwrap_or(a.end.min(i32::MAX / 4));
        let vb = b.valuation().unwrap_or(b.end.min(i32::MAX / 4));
        let end = a.end.saturating_add(vb).min(b.end.saturating_add(va));
        let mut terms: BTreeMap<i32, RatFun> = BTreeMap::new();
        for (i, ca) in &a.terms {
            for (j, cb) in &b.terms {
                let k = i + j;
                if k >= end {
                    continue;
                }
                let p = self.cx.mul(ca, cb)?;
                let sum = match terms.remove(&k) {
                    Some(prev) => self.cx.add(&prev, &p)?,
                    None => p,
                };
                if !sum.is_zero() {
                    terms.insert(k, sum);
                }
            }
        }
        Ok(Series { terms, end })
    }

    /// Split `a = c₀ t^v (1 + u)` with `u = O(t)`.
    fn split(&self, a: &Series) -> Result<(i32, RatFun, Series), SeriesError> {
        let v = a.valuation().ok_or_else(|| {
            SeriesError::Uncertified("the series vanishes to the order computed".into())
        })?;
        let c0 = a.terms[&v].clone();
        let inv = self.cx.inv(&c0)?;
        let mut u = BTreeMap::new();
        for (k, c) in &a.terms {
            if *k == v {
                continue;
            }
            u.insert(k - v, self.cx.mul(c, &inv)?);
        }
        let end = if a.end == i32::MAX {
            self.terms
        } else {
            (a.end - v).min(self.terms)
        };
        Ok((v, c0, Series { terms: u, end }))
    }

    /// `Σ_k coef_k · u^k` for a series `u = O(t)`, to the relative order.
    fn compose(&self, u: &Series, coefficients: &[Rational]) -> Result<Series, SeriesError> {
        let mut result = Series::constant(RatFun::constant(Rational::from(1)));
        result.end = u.end;
        let mut power = result.clone();
        for c in coefficients.iter().skip(1) {
            power = self.mul(&power, u)?;
            if power.terms.is_empty() {
                break;
            }
            let term = self.scale(&power, &RatFun::constant(c.clone()))?;
            result = self.add(&result, &term)?;
        }
        Ok(result)
    }

    fn shift(&self, a: &Series, by: i32) -> Series {
        Series {
            terms: a.terms.iter().map(|(k, c)| (k + by, c.clone())).collect(),
            end: a.end.saturating_add(by),
        }
    }

    /// `1/a`; the leading coefficient must be certified nonzero.
    pub fn inv(&mut self, a: &Series) -> Result<Series, SeriesError> {
        let (v, c0, u) = self.split(a)?;
        if self.cx.sign(&c0).may_be_zero() {
            return Err(SeriesError::Uncertified(format!(
                "the leading coefficient {} may vanish",
                super::text::ratfun_text(self.cx, &c0)
            )));
        }
        // 1/(1+u) = Σ (−u)^k
        let n = u.end.max(1) as usize + 1;
        let coefficients: Vec<Rational> = (0..n)
            .map(|k| Rational::from(if k % 2 == 0 { 1 } else { -1 }))
            .collect();
        let inner = self.compose(&u, &coefficients)?;
        let scaled = self.scale(&inner, &self.cx.inv(&c0)?)?;
        Ok(self.shift(&scaled, -v))
    }

    /// `√a`; the leading coefficient must be certified positive and the
    /// valuation even.
    pub fn sqrt(&mut self, a: &Series) -> Result<Series, SeriesError> {
        if a.terms.is_empty() {
            return Ok(a.clone());
        }
        let (v, c0, u) = self.split(a)?;
        if v % 2 != 0 {
            return Err(SeriesError::HalfPower);
        }
        if self.cx.sign(&c0) != SignSet::POS {
            return Err(SeriesError::Uncertified(format!(
                "the leading coefficient {} of a radicand is not certified positive",
                super::text::ratfun_text(self.cx, &c0)
            )));
        }
        let root = self.cx.sqrt(&c0)?;
        // (1+u)^(1/2) = Σ binom(1/2, k) u^k
        let n = u.end.max(1) as usize + 1;
        let mut coefficients = Vec::with_capacity(n);
        let mut b = Rational::from(1);
        for k in 0..n {
            coefficients.push(b.clone());
            b *= Rational::from((1, 2)) - Rational::from(k as i64);
            b /= Rational::from(k as i64 + 1);
        }
        let inner = self.compose(&u, &coefficients)?;
        let scaled = self.scale(&inner, &root)?;
        Ok(self.shift(&scaled, v / 2))
    }

    fn var_series(&mut self, v: Var) -> Result<Series, SeriesError> {
        if v == self.x {
            let mut terms = BTreeMap::new();
            let k = match self.point {
                Point::Zero => 1,
                Point::Infinity => -1,
            };
            terms.insert(k, RatFun::constant(Rational::from(1)));
            return Ok(Series {
                terms,
                end: i32::MAX,
            });
        }
        if !self.depends_on_x(v) {
            return Ok(Series::constant(RatFun::poly(Poly::var(v))));
        }
        if let Some(s) = self.atom_series.get(&v) {
            return Ok(s.clone());
        }
        let s = match self.cx.kind(v).clone() {
            VarKind::Sqrt { radicand } => {
                let r = self.poly(&radicand)?;
                self.sqrt(&r)?
            }
            VarKind::Abs { inner } => {
                let i = self.poly(&inner)?;
                let lead = i.valuation().map(|k| i.terms[&k].clone());
                match lead.map(|c| self.cx.sign(&c)) {
                    Some(SignSet::POS) => i,
                    Some(SignSet::NEG) => self.scale(&i, &RatFun::constant(Rational::from(-1)))?,
                    _ => {
                        return Err(SeriesError::Uncertified(
                            "the sign inside an absolute value is not certified".into(),
                        ))
                    }
                }
            }
            VarKind::Root { .. } | VarKind::Function { .. } => {
                return Err(SeriesError::Uncertified(
                    "no expansion of roots beyond the square root or of sin, cos, exp, log yet"
                        .into(),
                ))
            }
            VarKind::Symbol { .. } => unreachable!("symbols other than x do not depend on x"),
        };
        self.atom_series.insert(v, s.clone());
        Ok(s)
    }

    /// The series of a polynomial.
    pub fn poly(&mut self, p: &Poly) -> Result<Series, SeriesError> {
        let mut sum = Series::constant(RatFun::constant(Rational::new()));
        for (m, c) in p.terms() {
            // The factors free of x form one constant coefficient; only the
            // others need series products.
            let mut free = Monomial::one();
            let mut dependent = Vec::new();
            for &(v, e) in m.factors() {
                if self.depends_on_x(v) {
                    dependent.push((v, e));
                } else {
                    free = free.mul(&Monomial::var(v, e));
                }
            }
            let mut term = Series::constant(RatFun::poly(Poly::monomial(free, c.clone())));
            for (v, e) in dependent {
                let s = self.var_series(v)?;
                for _ in 0..e {
                    term = self.mul(&term, &s)?;
                }
            }
            sum = self.add(&sum, &term)?;
        }
        Ok(sum)
    }

    /// The series of a rational function.
    pub fn ratfun(&mut self, r: &RatFun) -> Result<Series, SeriesError> {
        let n = self.poly(&r.num)?;
        let d = self.poly(&r.den)?;
        let inv = self.inv(&d)?;
        self.mul(&n, &inv)
    }

    /// `a − b`.
    pub fn sub(&self, a: &Series, b: &Series) -> Result<Series, SeriesError> {
        let neg = self.scale(b, &RatFun::constant(Rational::from(-1)))?;
        self.add(a, &neg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_one_plus_x_squared() {
        // √(c + x²) at x → 0 = √c + x²/(2√c) − x⁴/(8c^(3/2)) + …
        let mut cx = Context::new();
        let x = cx.add_symbol("x", SignSet::NONNEG);
        let c = cx.add_symbol("c", SignSet::POS);
        let r = RatFun::poly(Poly::var(x).mul(&Poly::var(x)).add(&Poly::var(c)));
        let root = cx.sqrt(&r).unwrap();
        let mut ex = Expander::new(&mut cx, x, Point::Zero, 6);
        let s = ex.ratfun(&root).unwrap();
        assert_eq!(s.valuation(), Some(0));
        assert!(!s.terms.contains_key(&1));
        assert!(s.terms.contains_key(&2));
        assert!(s.end >= 5);
        // the x² coefficient times 2√c is 1
        let sqrt_c = ex.cx.sqrt(&RatFun::poly(Poly::var(c))).unwrap();
        let two = RatFun::constant(Rational::from(2));
        let check = ex
            .cx
            .mul(&ex.cx.mul(&s.terms[&2], &sqrt_c).unwrap(), &two)
            .unwrap();
        assert!(ex
            .cx
            .equal(&check, &RatFun::constant(Rational::from(1)))
            .unwrap());
    }

    #[test]
    fn large_x_expansion() {
        // √(x² + c) at x → ∞ = x + c/(2x) + …, in t = 1/x: t⁻¹ + (c/2) t + …
        let mut cx = Context::new();
        let x = cx.add_symbol("x", SignSet::POS);
        let c = cx.add_symbol("c", SignSet::POS);
        let r = RatFun::poly(Poly::var(x).mul(&Poly::var(x)).add(&Poly::var(c)));
        let root = cx.sqrt(&r).unwrap();
        let mut ex = Expander::new(&mut cx, x, Point::Infinity, 5);
        let s = ex.ratfun(&root).unwrap();
        assert_eq!(s.valuation(), Some(-1));
        let half_c = RatFun::poly(Poly::var(c).scale(Rational::from((1, 2))));
        assert!(ex.cx.equal(&s.terms[&1], &half_c).unwrap());
    }
}
