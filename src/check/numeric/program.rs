//! Expressions compiled for repeated evaluation with MPFR floats.
//!
//! The cross-check evaluates the same few expressions at many points. A
//! [`Program`] is an expression flattened into a straight-line list of
//! operations over registers — the same operations the evaluator of a
//! derivation's result runs ([`crate::formula::program`]), so the two
//! cannot drift apart — and a [`Machine`] runs it again and again without
//! allocating: every register is an MPFR float made once, and every
//! operation writes its result into its own register in place.
//!
//! Alongside each value the machine carries an upper bound of the magnitudes
//! it was computed from (`|a| + |b|` for a sum, not `|a + b|`), which scales
//! the rounding-error tolerance. The bound only needs to be right to within a
//! factor of a few (the tolerance has 2⁴⁰ of headroom), so it is kept as a
//! binary logarithm in an `f64`: cheap, and free of overflow where the value
//! itself needs MPFR's exponent range (10⁻¹⁸⁰⁰ … 10¹⁸⁰⁰ in a product of six
//! extreme factors).

use crate::formula::program::{Op, Program as Straight};
use crate::syntax::ast::Expr;
use rug::float::Constant;
use rug::ops::Pow;
use rug::{Assign, Float};

/// An expression as a straight-line program (the operations every
/// evaluator shares, [`crate::formula::program`]); its value is the last
/// register.
#[derive(Clone, Debug)]
pub struct Program {
    inner: Straight,
}

impl Program {
    /// Compile `e`, with `slot` giving each symbol's index in the
    /// environment; `None` if some symbol has no slot.
    pub fn compile(e: &Expr, slot: &impl Fn(&str) -> Option<usize>) -> Option<Program> {
        let inner = Straight::compile(e, &mut |s| slot(s).map(Op::Input)).ok()?;
        Some(Program { inner })
    }

    fn len(&self) -> usize {
        self.inner.len()
    }
}

/// An upper bound of the binary logarithm of `|v|`, above it by less than
/// 1 (−∞ for zero): the exponent, which costs nothing to read.
pub fn log2_abs(v: &Float) -> f64 {
    v.get_exp().map_or(f64::NEG_INFINITY, f64::from)
}

/// `log₂(2^a + 2^b)`.
pub fn log2_sum(a: f64, b: f64) -> f64 {
    let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
    if lo == f64::NEG_INFINITY {
        return hi;
    }
    hi + (lo - hi).exp2().ln_1p() * std::f64::consts::LOG2_E
}

/// A value and the binary logarithm of the magnitudes it was computed from.
#[derive(Clone, Copy, Debug)]
pub struct Num<'m> {
    /// The value, rounded to the machine's precision.
    pub value: &'m Float,
    /// `log₂` of the magnitude bound (−∞ when every input was zero).
    pub log_magnitude: f64,
}

/// Registers for running programs at one precision.
#[derive(Debug)]
pub struct Machine {
    prec: u32,
    values: Vec<Float>,
    magnitudes: Vec<f64>,
    /// Where the last result of [`Machine::run_into`] is kept.
    results: Vec<(Float, f64)>,
}

impl Machine {
    /// An empty machine working with `prec` bits.
    pub fn new(prec: u32) -> Self {
        Machine {
            prec,
            values: Vec::new(),
            magnitudes: Vec::new(),
            results: Vec::new(),
        }
    }

    /// Run `p` with symbol values `env`; `None` where the expression is
    /// undefined (division by zero, the root of a negative number).
    pub fn run(&mut self, p: &Program, env: &[Float]) -> Option<Num<'_>> {
        while self.values.len() < p.len() {
            self.values.push(Float::new(self.prec));
            self.magnitudes.push(0.0);
        }
        for (i, op) in p.inner.ops().iter().enumerate() {
            let (before, rest) = self.values.split_at_mut(i);
            let out = &mut rest[0];
            let m = &mut self.magnitudes;
            let mag = match *op {
                Op::Constant(k) => {
                    out.assign(&p.inner.constants()[k]);
                    log2_abs(out)
                }
                // The checker gives π a slot of its own; a program compiled
                // elsewhere may still name it.
                Op::Pi => {
                    out.assign(Constant::Pi);
                    log2_abs(out)
                }
                Op::Input(s) => {
                    out.assign(&env[s]);
                    log2_abs(out)
                }
                Op::Neg(a) => {
                    out.assign(-&before[a]);
                    m[a]
                }
                Op::Add(a, b) => {
                    out.assign(&before[a] + &before[b]);
                    log2_sum(m[a], m[b])
                }
                Op::Sub(a, b) => {
                    out.assign(&before[a] - &before[b]);
                    log2_sum(m[a], m[b])
                }
                Op::Mul(a, b) => {
                    out.assign(&before[a] * &before[b]);
                    m[a] + m[b]
                }
                Op::Div(a, b) => {
                    if before[b].is_zero() {
                        return None;
                    }
                    out.assign(&before[a] / &before[b]);
                    m[a] - log2_abs(&before[b])
                }
                Op::Pow(a, n) => {
                    if n < 0 && before[a].is_zero() {
                        return None;
                    }
                    out.assign((&before[a]).pow(n));
                    match n {
                        0 => 0.0,
                        n if n > 0 => f64::from(n) * m[a],
                        n => f64::from(n) * log2_abs(&before[a]),
                    }
                }
                Op::Abs(a) => {
                    out.assign(before[a].abs_ref());
                    m[a]
                }
                Op::Sqrt(a) => {
                    if before[a].is_sign_negative() && !before[a].is_zero() {
                        return None;
                    }
                    out.assign(before[a].sqrt_ref());
                    m[a] / 2.0
                }
                Op::Root(a, n) => {
                    if before[a].is_sign_negative() && !before[a].is_zero() {
                        return None;
                    }
                    out.assign(before[a].root_ref(n));
                    m[a] / f64::from(n)
                }
                // The error of sin x, cos x is at most that of x (their
                // slopes are at most 1), and the value at most 1.
                Op::Sin(a) => {
                    out.assign(before[a].sin_ref());
                    m[a].max(0.0)
                }
                Op::Cos(a) => {
                    out.assign(before[a].cos_ref());
                    m[a].max(0.0)
                }
                // exp(x ± e) = exp(x)·(1 ± e…): the error scales with the value.
                Op::Exp(a) => {
                    out.assign(before[a].exp_ref());
                    log2_abs(out) + m[a].max(0.0)
                }
                // log(x ± e) = log x ± e/x.
                Op::Log(a) => {
                    if before[a].is_sign_negative() || before[a].is_zero() {
                        return None;
                    }
                    let slope = m[a] - log2_abs(&before[a]);
                    out.assign(before[a].ln_ref());
                    log2_abs(out).max(slope)
                }
            };
            m[i] = mag;
        }
        let last = p.len() - 1;
        Some(Num {
            value: &self.values[last],
            log_magnitude: self.magnitudes[last],
        })
    }

    /// Run `p` and keep its result in result slot `k` (so that several
    /// results can be combined afterwards); `false` where it is undefined.
    pub fn run_into(&mut self, k: usize, p: &Program, env: &[Float]) -> bool {
        while self.results.len() <= k {
            self.results.push((Float::new(self.prec), 0.0));
        }
        let Some(n) = self.run(p, env) else {
            return false;
        };
        let log_magnitude = n.log_magnitude;
        // Disjoint fields: the result slots are not registers.
        let value = &self.values[p.len() - 1];
        self.results[k].0.assign(value);
        self.results[k].1 = log_magnitude;
        true
    }

    /// Result slot `k`: the value and its log-magnitude.
    pub fn result(&self, k: usize) -> (&Float, f64) {
        let (v, m) = &self.results[k];
        (v, *m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::parse;

    fn program(text: &str) -> (Program, Vec<String>) {
        let source = format!(
            "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\n\
             step a\n    {text} = 0\n    given\n"
        );
        let d = parse(&source).expect("parses");
        let names = vec!["x".to_string(), "y".to_string()];
        let slot = |s: &str| names.iter().position(|n| n == s);
        let p = Program::compile(&d.steps[0].relation.lhs, &slot).expect("compiles");
        (p, names)
    }

    #[test]
    fn values_and_magnitudes() {
        let (p, _) = program("(x - y)^2/sqrt(abs(x)) + 1/2");
        let mut m = Machine::new(128);
        let env = [Float::with_val(128, 4), Float::with_val(128, 3)];
        let n = m.run(&p, &env).expect("defined");
        assert_eq!(*n.value, 1.0);
        // Magnitude: (4 + 3)² / 2 + 1/2 = 25, within the factor 2 that
        // reading exponents allows at each of the three reads.
        assert!(n.log_magnitude >= 25f64.log2() - 1.0);
        assert!(n.log_magnitude <= 25f64.log2() + 3.0);
    }

    #[test]
    fn undefined_points_are_none() {
        let (p, _) = program("1/(x - y)");
        let mut m = Machine::new(64);
        let env = [Float::with_val(64, 2), Float::with_val(64, 2)];
        assert!(m.run(&p, &env).is_none());
        let (p, _) = program("sqrt(x - y)");
        let env = [Float::with_val(64, 1), Float::with_val(64, 2)];
        assert!(m.run(&p, &env).is_none());
    }

    #[test]
    fn magnitudes_beyond_binary64() {
        let (p, _) = program("x^6*y");
        let mut m = Machine::new(64);
        let big = Float::with_val(64, Float::i_exp(1, 996));
        let env = [big.clone(), big];
        let n = m.run(&p, &env).expect("defined");
        assert_eq!(n.log_magnitude, 7.0 * 997.0);
        assert_eq!(n.value.get_exp(), Some(7 * 996 + 1));
    }

    #[test]
    fn log_sum() {
        assert_eq!(log2_sum(3.0, f64::NEG_INFINITY), 3.0);
        assert!((log2_sum(1.0, 1.0) - 2.0).abs() < 1e-15);
        assert_eq!(
            log2_sum(f64::NEG_INFINITY, f64::NEG_INFINITY),
            f64::NEG_INFINITY
        );
    }
}
