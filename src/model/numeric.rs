//! Independent numeric evidence for a stability bound, in MPFR: the
//! spectral radius of `G` at the bound, and the recurrence `x⁺ = G·x`
//! itself iterated at `(1 ∓ ε)` times the bound.
//!
//! Nothing here decides a verdict; it is a second, floating-point witness
//! of what the exact chain certifies. The recurrence is iterated as
//! `x_N = G^N·x₀` with `N = 2^k`, by repeated squaring (`G^{2N} = G^N·G^N`,
//! the same products as `N` steps, grouped): the change of the spectral
//! radius at `1 ∓ 10⁻³` of the bound can be as small as 10⁻⁸ per step, so
//! a plain loop would need 10⁸ steps. Squaring stops once `|x_N|/|x₀|` has
//! left `[10⁻⁶, 10⁶]`, or after `2^200` steps. The working precision keeps
//! the rounding error of `k` squarings (about `k` ulps relative) far below
//! the effect measured.

use super::matrix::Matrix;
use crate::algebra::context::{Context, RatFun, Transcendental, VarKind};
use crate::algebra::poly::{Poly, Var};
use rug::ops::Pow;
use rug::{Float, Rational};
use std::collections::HashMap;

/// Values of the symbols, at one precision.
pub struct Point {
    /// Working precision in bits.
    pub prec: u32,
    /// Symbol → value.
    pub values: HashMap<Var, Float>,
}

impl Point {
    /// A point from exact values.
    pub fn new(prec: u32, exact: &[(Var, Rational)]) -> Point {
        Point {
            prec,
            values: exact
                .iter()
                .map(|(v, q)| (*v, Float::with_val(prec, q)))
                .collect(),
        }
    }

    fn var(&self, cx: &Context, v: Var) -> Option<Float> {
        match cx.kind(v) {
            VarKind::Symbol { .. } => self.values.get(&v).cloned(),
            VarKind::Sqrt { radicand } => {
                let r = self.poly(cx, radicand)?;
                (r >= 0).then(|| r.sqrt())
            }
            VarKind::Abs { inner } => Some(self.poly(cx, inner)?.abs()),
            VarKind::Root { radicand, index } => {
                let r = self.poly(cx, radicand)?;
                (r >= 0).then(|| r.root(*index))
            }
            VarKind::Function { func, num, den } => {
                let d = self.poly(cx, den)?;
                if d.is_zero() {
                    return None;
                }
                let x = self.poly(cx, num)? / d;
                Some(match func {
                    Transcendental::Sin => x.sin(),
                    Transcendental::Cos => x.cos(),
                    Transcendental::Exp => x.exp(),
                    Transcendental::Log if x > 0 => x.ln(),
                    Transcendental::Log => return None,
                })
            }
        }
    }

    /// The value of a polynomial, `None` if a symbol has no value.
    pub fn poly(&self, cx: &Context, p: &Poly) -> Option<Float> {
        let mut sum = Float::with_val(self.prec, 0);
        for (m, c) in p.terms() {
            let mut term = Float::with_val(self.prec, c.to_rational());
            for &(v, e) in m.factors() {
                let x = self.var(cx, v)?;
                term *= x.pow(e);
            }
            sum += term;
        }
        Some(sum)
    }

    /// The value of a rational function.
    pub fn ratfun(&self, cx: &Context, r: &RatFun) -> Option<Float> {
        let d = self.poly(cx, &r.den)?;
        if d.is_zero() {
            return None;
        }
        Some(self.poly(cx, &r.num)? / d)
    }
}

/// A numeric matrix, row-major.
#[derive(Clone, Debug)]
pub struct NumMatrix {
    n: usize,
    a: Vec<Float>,
}

impl NumMatrix {
    /// `G` evaluated at `point`.
    pub fn eval(cx: &Context, g: &Matrix, point: &Point) -> Option<NumMatrix> {
        let a = g
            .entries
            .iter()
            .map(|e| point.ratfun(cx, e))
            .collect::<Option<Vec<_>>>()?;
        Some(NumMatrix { n: g.rows, a })
    }

    fn mul(&self, other: &NumMatrix) -> NumMatrix {
        let n = self.n;
        let prec = self.a[0].prec();
        let mut a = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let mut s = Float::with_val(prec, 0);
                for k in 0..n {
                    s += Float::with_val(prec, &self.a[i * n + k] * &other.a[k * n + j]);
                }
                a.push(s);
            }
        }
        NumMatrix { n, a }
    }

    fn apply_norm(&self, x: &[Float]) -> Float {
        let n = self.n;
        let prec = self.a[0].prec();
        let mut s = Float::with_val(prec, 0);
        for i in 0..n {
            let mut y = Float::with_val(prec, 0);
            for (k, xk) in x.iter().enumerate() {
                y += Float::with_val(prec, &self.a[i * n + k] * xk);
            }
            s += y.square();
        }
        s.sqrt()
    }

    /// The largest modulus of an eigenvalue (for 1×1 and 2×2; `None`
    /// beyond).
    pub fn spectral_radius(&self) -> Option<Float> {
        match self.n {
            1 => Some(self.a[0].clone().abs()),
            2 => {
                let prec = self.a[0].prec();
                let tr = Float::with_val(prec, &self.a[0] + &self.a[3]);
                let det = Float::with_val(prec, &self.a[0] * &self.a[3])
                    - Float::with_val(prec, &self.a[1] * &self.a[2]);
                let disc =
                    Float::with_val(prec, tr.clone().square() - Float::with_val(prec, 4 * &det));
                if disc >= 0 {
                    let s = disc.sqrt();
                    let l1 = Float::with_val(prec, &tr + &s).abs() / 2u32;
                    let l2 = Float::with_val(prec, &tr - &s).abs() / 2u32;
                    Some(if l1 > l2 { l1 } else { l2 })
                } else {
                    Some(det.abs().sqrt())
                }
            }
            _ => None,
        }
    }
}

/// The outcome of iterating the recurrence.
#[derive(Clone, Debug)]
pub struct Iterated {
    /// `log₂ N`: the recurrence was applied `2^k` times.
    pub log2_steps: u32,
    /// `|x_N| / |x₀|` with `x₀ = (1, …, 1)`.
    pub growth: Float,
}

/// `|G^N·x₀|/|x₀|` for the first `N = 2^k` at which it leaves `[10⁻⁶,
/// 10⁶]` (or `k = 200`).
pub fn iterate(g: &NumMatrix) -> Iterated {
    let prec = g.a[0].prec();
    let x0: Vec<Float> = (0..g.n).map(|_| Float::with_val(prec, 1)).collect();
    let norm0 = Float::with_val(prec, g.n as u32).sqrt();
    let mut p = g.clone();
    let mut k = 0;
    loop {
        let growth = p.apply_norm(&x0) / &norm0;
        if k >= 200 || !(1e-6..=1e6).contains(&growth.to_f64()) {
            return Iterated {
                log2_steps: k,
                growth,
            };
        }
        p = p.mul(&p);
        k += 1;
    }
}
