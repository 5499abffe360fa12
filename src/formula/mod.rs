//! A derivation's declared result, compiled once and evaluated at any
//! precision.
//!
//! [`Formula::from_result`] takes the side of the step a derivation names
//! with `result` (for the note, the right side of (1.9)) and flattens it
//! into a straight-line program over registers. [`Formula::evaluate`] runs
//! it in the arithmetic asked for, from inputs as typed ([`Decimal`]s):
//!
//! - `f32`, `f64-naive`: the formula as written, in hardware floats, from
//!   the binary64 reading of each input, with libm's functions (`cbrt` for
//!   `x^(1/3)`, `powf(x, 1/n)` for other roots; each within an ulp or so
//!   of its exact value, the formula's own conditioning aside);
//! - `f64`: a double-double significand with an unbounded integer
//!   exponent and a running error bound ([`bounded`](self)), rounded to
//!   binary64 once at the end, so that no intermediate overflows or
//!   underflows anywhere in the binary64 range of the inputs. Roots get an
//!   a-posteriori bound (the residual `yⁿ − x`), sin, cos, exp and log an
//!   MPFR enclosure at 128 bits rounded outward; whatever the operations,
//!   the result is proved within ½ ulp + 2⁻⁸ ulp of the exact value for
//!   each evaluation, or else is the correctly rounded value (see
//!   [`Formula::evaluate_binary64`]);
//! - `dd`: double-double accuracy with the exponent kept apart, from the
//!   typed decimals (roots by a Newton step in double-double, about 2⁻¹⁰⁴
//!   relative; sin, cos, exp and log through MPFR at 128 bits, rounded to
//!   double-double);
//! - `mpfr:BITS`: MPFR at that precision, from the typed decimals;
//! - `interval:BITS`: MPFR bounds rounded outward from enclosures of the
//!   typed decimals, so the exact value lies between them (MPFR's correctly
//!   rounded roots and functions with directed rounding; sin and cos also
//!   take in the extrema ±1 their argument's interval may hold);
//! - `correct`: the correctly rounded binary64 of the exact value at the
//!   binary64 inputs, by a Ziv loop over enclosures (see `formula::correct`).
//!
//! Inputs are checked against the symbols' declared domains first: the
//! result is certified only there. Nothing of the note is known here; the
//! note's hand-written kernels in [`crate::criterion`] are its fast path.
//! The compiled program is the one the checker's numeric cross-check runs
//! too (the module `program`).

mod approach;
mod batch;
mod bounded;
mod correct;
mod note;
mod number;
pub(crate) mod program;

pub use approach::{approach_arithmetics, approaches, Approach, ApproachPoint};
pub use correct::MAX_ZIV_BITS;
pub use number::{Enclosure, ScaledDd};

use bounded::{Bounded, Decision};
use note::NoteMap;

use crate::criterion::{Arithmetic, Decimal, DoubleDouble};
use crate::syntax::ast::{Constant, Derivation, Expr, Side, SignClass};
use number::Number;
use program::{Missing, Op, Program};
use rug::{Float, Rational};

/// A constant of the program in the forms the fast arithmetics read
/// (prepared once, so that they need no GMP per evaluation).
#[derive(Clone, Copy, Debug)]
struct Prepared {
    /// The nearest double-double.
    dd: DoubleDouble,
    /// That, with its error bound.
    bounded: Bounded,
}

/// Why an operation has no value.
const DIVISION_BY_ZERO: &str = "division by zero";
const NEGATIVE_POWER_OF_ZERO: &str = "a negative power of zero";
const SQRT_OF_NEGATIVE: &str = "the square root of a negative number";
const ROOT_OF_NEGATIVE: &str = "the root of a negative number";
const LOG_OF_NON_POSITIVE: &str = "the logarithm of a number that is not positive";

/// One input of a formula: a symbol of the derivation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Input {
    /// The name used in expressions and on the command line (`sigma`).
    pub name: String,
    /// The typeset name (`σ`).
    pub display: String,
    /// The declared sign the result is certified under.
    pub sign: SignClass,
    /// Whether only integers are allowed.
    pub integer: bool,
}

/// A derivation's result as a straight-line program.
#[derive(Clone, Debug)]
pub struct Formula {
    program: Program,
    /// [`Program::constants`], prepared.
    constants: Vec<Prepared>,
    inputs: Vec<Input>,
    /// `rhs of 1.9`: where the formula comes from.
    source: String,
    /// The expression compiled.
    expr: Expr,
    /// When the formula is the note's (1.9): its hand kernels' inputs.
    note: Option<NoteMap>,
}

/// Reusable storage for evaluating one formula many times at binary64
/// points: the registers of the compiled program, made once, and the note's
/// hand kernels' workspace. Make one per thread with [`Formula::workspace`].
#[derive(Debug, Default)]
pub struct Workspace {
    bounded: Vec<Bounded>,
    naive: Vec<f64>,
    hand_correct: crate::criterion::CorrectWorkspace,
}

/// Which way a formula's binary64 evaluations go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// The note's hand kernels where they apply (the default).
    Fastest,
    /// The general compiled program only (for tests and benchmarks that
    /// compare the two).
    General,
}

/// Why a derivation's result cannot be compiled.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FormulaError {
    /// The file has no `result` line.
    #[error("the derivation declares no `result`")]
    NoResult,
    /// The step named by `result` does not exist.
    #[error("the result names step `{0}`, which does not exist")]
    NoStep(String),
    /// A symbol of the result is not declared.
    #[error("the result uses `{0}`, which is not a declared symbol")]
    UnknownSymbol(String),
    /// The result uses an operation the evaluators do not have.
    #[error("the result uses {0}, which `eval` cannot evaluate")]
    Unsupported(String),
}

/// Why an evaluation gives no number.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvaluationError {
    /// The inputs are not the formula's: counted wrong.
    #[error("expected {expected} inputs, got {got}")]
    Count {
        /// How many the formula takes.
        expected: usize,
        /// How many were given.
        got: usize,
    },
    /// An input outside its symbol's declared domain.
    #[error(
        "{name} = {text} is outside its declared domain ({domain}), where the result is certified"
    )]
    Domain {
        /// The symbol.
        name: String,
        /// The value as typed.
        text: String,
        /// The domain in words (`> 0`, `≥ 0, integer`).
        domain: String,
    },
    /// A binary64-class arithmetic cannot represent an input.
    #[error("{name} = {text} is {what} the binary64 range; use --arith mpfr:BITS")]
    InputRange {
        /// The symbol.
        name: String,
        /// The value as typed.
        text: String,
        /// `below` or `beyond`.
        what: &'static str,
    },
    /// The formula is undefined at these inputs (a division by zero, the
    /// root of a negative number).
    #[error("the result is undefined at these inputs ({0})")]
    Undefined(&'static str),
    /// The value leaves the arithmetic's range.
    #[error("the result {what} in {arith}; use --arith mpfr:BITS")]
    Range {
        /// `overflows` or `underflows`.
        what: &'static str,
        /// The arithmetic.
        arith: String,
    },
    /// `correct` could not decide the rounding within its precision cap.
    #[error(
        "the correctly rounded binary64 is not decided at {bits} bits (the exact value may be \
         zero or lie on a rounding boundary); the enclosure is [{lo}, {hi}]"
    )]
    Undecided {
        /// The last precision tried.
        bits: u32,
        /// The enclosure's bounds, as text.
        lo: String,
        /// See `lo`.
        hi: String,
    },
}

/// The outcome of one evaluation. It displays as its arithmetic prints it,
/// with every digit it carries (binary64's shortest round trip, MPFR's
/// digits of its precision, an interval as `[lo, hi]`); formatting waits
/// until asked, so a loop that needs only [`Evaluation::f64`] pays nothing
/// for it.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The value rounded to binary64 (the midpoint of an interval).
    pub f64: f64,
    value: Computed,
}

#[derive(Clone, Debug)]
enum Computed {
    F32(f32),
    F64(f64),
    Dd(ScaledDd),
    Mpfr(Float),
    Interval(Enclosure),
}

impl Evaluation {
    /// The MPFR value, for an `mpfr:BITS` evaluation.
    pub fn mpfr(&self) -> Option<&Float> {
        match &self.value {
            Computed::Mpfr(x) => Some(x),
            _ => None,
        }
    }

    /// For an interval: its width relative to its midpoint's magnitude.
    pub fn relative_width(&self) -> Option<f64> {
        match &self.value {
            Computed::Interval(x) => {
                let p = x.lo.prec();
                let mid = Float::with_val(p, &x.lo + &x.hi) / 2u32;
                if mid.is_zero() {
                    return None;
                }
                let width = Float::with_val(p, &x.hi - &x.lo) / mid;
                Some(width.abs().to_f64())
            }
            _ => None,
        }
    }

    /// The value in any arithmetic as an MPFR number of `bits` bits (the
    /// midpoint of an interval).
    pub fn mpfr_value(&self, bits: u32) -> Float {
        match &self.value {
            Computed::F32(x) => Float::with_val(bits, *x),
            Computed::F64(x) => Float::with_val(bits, *x),
            Computed::Dd(x) => x.to_float(bits),
            Computed::Mpfr(x) => Float::with_val(bits, x),
            Computed::Interval(x) => Float::with_val(bits, &x.lo + &x.hi) / 2u32,
        }
    }

    /// The error of the binary64 number `x` in binary64 ulps of this value
    /// (exact to the value's own precision), for an MPFR evaluation used
    /// as a reference; `None` for other arithmetics.
    pub fn ulps_from(&self, x: f64) -> Option<f64> {
        match &self.value {
            Computed::Mpfr(exact) => Some(crate::criterion::ulp_error_f64(
                x,
                &crate::criterion::Mpfr::from_float(exact.clone()),
            )),
            _ => None,
        }
    }
}

impl std::fmt::Display for Evaluation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.value {
            Computed::F32(x) => write!(f, "{}", crate::criterion::Value::F32(*x)),
            Computed::F64(x) => f.write_str(&crate::criterion::shortest_f64(*x)),
            Computed::Dd(x) => f.write_str(&x.dd_text()),
            Computed::Mpfr(x) => f.write_str(&mpfr_text(x)),
            Computed::Interval(x) => write!(f, "[{}, {}]", mpfr_text(&x.lo), mpfr_text(&x.hi)),
        }
    }
}

impl Formula {
    /// Compile the side of the step that `derivation`'s `result` names.
    pub fn from_result(derivation: &Derivation) -> Result<Formula, FormulaError> {
        let decl = derivation.result.as_ref().ok_or(FormulaError::NoResult)?;
        let step = derivation
            .steps
            .iter()
            .find(|s| s.id.value == decl.step.value)
            .ok_or_else(|| FormulaError::NoStep(decl.step.value.clone()))?;
        let (side, word) = match decl.side.value {
            Side::Lhs => (&step.relation.lhs, "lhs"),
            Side::Rhs => (&step.relation.rhs, "rhs"),
        };
        let mut formula = Formula::compile(derivation, side)?;
        formula.source = format!("{word} of {}", step.id.value);
        Ok(formula)
    }

    /// Compile `expr` over `derivation`'s symbols.
    pub fn compile(derivation: &Derivation, expr: &Expr) -> Result<Formula, FormulaError> {
        let mut inputs: Vec<Input> = Vec::new();
        let mut leaf = |name: &str| {
            let decl = derivation.symbols.iter().find(|s| s.name.value == name)?;
            if let Some(Constant::Pi) = decl.constant.as_ref().map(|c| c.value) {
                return Some(Op::Pi);
            }
            let index = inputs
                .iter()
                .position(|i| i.name == name)
                .unwrap_or_else(|| {
                    inputs.push(Input {
                        name: name.to_string(),
                        display: decl
                            .display
                            .as_ref()
                            .map_or_else(|| name.to_string(), |d| d.value.clone()),
                        sign: decl.domain.value.sign,
                        integer: decl.domain.value.integer,
                    });
                    inputs.len() - 1
                });
            Some(Op::Input(index))
        };
        let program = Program::compile(expr, &mut leaf).map_err(|e| match e {
            Missing::Symbol(name) => FormulaError::UnknownSymbol(name),
            Missing::Exponent(n) => FormulaError::Unsupported(format!("the power {n}")),
        })?;
        let constants = program
            .constants()
            .iter()
            .map(|q| Prepared {
                dd: number::nearest_dd(q),
                bounded: Bounded::rational(q),
            })
            .collect();
        let mut formula = Formula {
            program,
            constants,
            inputs,
            source: expr.to_string(),
            expr: expr.clone(),
            note: None,
        };
        formula.note = NoteMap::recognise(&formula, expr);
        Ok(formula)
    }

    /// The inputs, in order of first occurrence in the formula.
    pub fn inputs(&self) -> &[Input] {
        &self.inputs
    }

    /// Where the formula comes from (`rhs of 1.9`).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The expression the formula was compiled from.
    pub fn expression(&self) -> &Expr {
        &self.expr
    }

    /// Whether the formula is the note's (1.9), so that its binary64
    /// evaluations may take the note's hand kernels (see [`Path`]).
    pub fn is_the_notes_bound(&self) -> bool {
        self.note.is_some()
    }

    #[cfg(test)]
    pub(crate) fn note_map(&self) -> Option<&NoteMap> {
        self.note.as_ref()
    }

    /// Storage for evaluating this formula at many binary64 points.
    pub fn workspace(&self) -> Workspace {
        Workspace {
            bounded: Vec::with_capacity(self.program.len()),
            naive: Vec::with_capacity(self.program.len()),
            ..Workspace::default()
        }
    }

    /// Run the program in double-double with an error bound, at binary64
    /// inputs, in `regs` (cleared first; no allocation once it has grown).
    fn run_bounded(&self, xs: &[f64], regs: &mut Vec<Bounded>) -> Result<Bounded, EvaluationError> {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                // SAFETY: the CPU has just been checked for AVX2 and FMA.
                return unsafe { self.run_bounded_fma(xs, regs) };
            }
        }
        self.run_bounded_in::<false>(xs, regs)
    }

    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn run_bounded_fma(
        &self,
        xs: &[f64],
        regs: &mut Vec<Bounded>,
    ) -> Result<Bounded, EvaluationError> {
        self.run_bounded_in::<true>(xs, regs)
    }

    #[inline(always)]
    fn run_bounded_in<const F: bool>(
        &self,
        xs: &[f64],
        regs: &mut Vec<Bounded>,
    ) -> Result<Bounded, EvaluationError> {
        regs.clear();
        let undefined = EvaluationError::Undefined;
        for &op in self.program.ops() {
            let r = &regs;
            let value = match op {
                Op::Constant(k) => self.constants[k].bounded,
                Op::Input(i) => Bounded::binary64(xs[i]),
                Op::Pi => Bounded::pi(),
                Op::Neg(a) => r[a].neg(),
                Op::Add(a, b) => r[a].add::<F>(r[b]),
                Op::Sub(a, b) => r[a].sub::<F>(r[b]),
                Op::Mul(a, b) => r[a].mul::<F>(r[b]),
                Op::Div(a, b) => r[a].div::<F>(r[b]).ok_or(undefined(DIVISION_BY_ZERO))?,
                Op::Pow(a, n) => r[a].powi::<F>(n).ok_or(undefined(NEGATIVE_POWER_OF_ZERO))?,
                Op::Abs(a) => r[a].abs(),
                Op::Sqrt(a) => r[a].sqrt::<F>().ok_or(undefined(SQRT_OF_NEGATIVE))?,
                Op::Root(a, n) => r[a].root::<F>(n).ok_or(undefined(ROOT_OF_NEGATIVE))?,
                Op::Sin(a) => r[a].sin(),
                Op::Cos(a) => r[a].cos(),
                Op::Exp(a) => r[a].exp(),
                Op::Log(a) => r[a].ln().ok_or(undefined(LOG_OF_NON_POSITIVE))?,
            };
            regs.push(value);
        }
        regs.last()
            .copied()
            .ok_or(EvaluationError::Undefined("an empty formula"))
    }

    /// Run the program in binary64 as written, in `regs`.
    fn run_naive(&self, xs: &[f64], regs: &mut Vec<f64>) -> Result<f64, EvaluationError> {
        regs.clear();
        for &op in self.program.ops() {
            let r = &regs;
            let value = naive_op(op, |a| r[a], |k| self.constants[k].dd.hi, |i| xs[i])
                .map_err(EvaluationError::Undefined)?;
            regs.push(value);
        }
        regs.last()
            .copied()
            .ok_or(EvaluationError::Undefined("an empty formula"))
    }

    /// Input `k`'s value from its text as a binary64 arithmetic reads it
    /// (`reading`, from [`crate::criterion::read_binary64`]), checked as
    /// [`Formula::evaluate`] checks a typed value: against the declared
    /// domain, exactly as typed, then against the binary64 range.
    pub fn binary64_input(
        &self,
        k: usize,
        text: &str,
        reading: &crate::criterion::Binary64Reading,
    ) -> Result<f64, EvaluationError> {
        let input = &self.inputs[k];
        let (zero, negative) = (reading.is_zero, reading.negative && !reading.is_zero);
        let sign_ok = reading.finite
            && match input.sign {
                SignClass::Positive => !zero && !negative,
                SignClass::Nonnegative => !negative,
                SignClass::Negative => negative,
                SignClass::Nonpositive => negative || zero,
                SignClass::Nonzero => !zero,
                SignClass::Real => true,
            };
        let x = reading.value;
        let integer_ok =
            !input.integer || (x.is_finite() && x.fract() == 0.0 && (x != 0.0 || zero));
        if !sign_ok || !integer_ok {
            return Err(EvaluationError::Domain {
                name: input.name.clone(),
                text: text.trim().to_string(),
                domain: domain_words(input),
            });
        }
        let what = if x.is_infinite() {
            Some("beyond")
        } else if x == 0.0 && !zero {
            Some("below")
        } else {
            None
        };
        match what {
            Some(what) => Err(EvaluationError::InputRange {
                name: input.name.clone(),
                text: text.trim().to_string(),
                what,
            }),
            None => Ok(x),
        }
    }

    /// Check binary64 inputs against the declared domains.
    fn check_binary64(&self, xs: &[f64]) -> Result<(), EvaluationError> {
        if xs.len() != self.inputs.len() {
            return Err(EvaluationError::Count {
                expected: self.inputs.len(),
                got: xs.len(),
            });
        }
        for (input, &x) in self.inputs.iter().zip(xs) {
            let sign_ok = x.is_finite()
                && match input.sign {
                    SignClass::Positive => x > 0.0,
                    SignClass::Nonnegative => x >= 0.0,
                    SignClass::Negative => x < 0.0,
                    SignClass::Nonpositive => x <= 0.0,
                    SignClass::Nonzero => x != 0.0,
                    SignClass::Real => true,
                };
            if !sign_ok || (input.integer && x.fract() != 0.0) {
                return Err(EvaluationError::Domain {
                    name: input.name.clone(),
                    text: crate::criterion::shortest_f64(x),
                    domain: domain_words(input),
                });
            }
        }
        Ok(())
    }

    /// Evaluate at binary64 inputs `xs` (one per input, in order) in one of
    /// the binary64 arithmetics, `f64-naive`, `f64` or `correct`, reusing
    /// `ws`; other arithmetics read the same binary64 values exactly and go
    /// through [`Formula::evaluate`]. `path` says whether the note's hand
    /// kernels may be used when the formula is the note's (1.9): they give
    /// the same `correct` bit for bit and an `f64` within the same bound.
    ///
    /// `f64` is within 1 ulp (in fact ½ ulp + 2⁻⁸ ulp) of the exact value,
    /// proved for each evaluation by the running error bound of
    /// [`bounded`](self); where that bound cannot show it (a result near a
    /// rounding boundary, a subnormal one, or one that cancels
    /// catastrophically), `f64` is the correctly rounded value from the Ziv
    /// loop. `correct` is decided by the same bound first, and by the Ziv
    /// loop otherwise.
    pub fn evaluate_binary64(
        &self,
        arith: Arithmetic,
        xs: &[f64],
        ws: &mut Workspace,
        path: Path,
    ) -> Result<f64, EvaluationError> {
        self.check_binary64(xs)?;
        self.evaluate_checked(arith, xs, ws, path)
    }

    fn evaluate_checked(
        &self,
        arith: Arithmetic,
        xs: &[f64],
        ws: &mut Workspace,
        path: Path,
    ) -> Result<f64, EvaluationError> {
        let range = |what: &'static str| EvaluationError::Range {
            what,
            arith: arith.to_string(),
        };
        let hand = match (&self.note, path, arith) {
            (Some(map), Path::Fastest, Arithmetic::F64 | Arithmetic::Correct) => map.params(xs),
            _ => None,
        };
        let finite = |y: f64| -> Result<f64, EvaluationError> {
            if y.is_infinite() {
                Err(range("overflows"))
            } else {
                Ok(y)
            }
        };
        match arith {
            Arithmetic::F64Naive => {
                let y = self.run_naive(xs, &mut ws.naive)?;
                if y.is_nan() {
                    return Err(EvaluationError::Undefined(
                        "an intermediate overflowed, giving ∞ − ∞ or ∞/∞",
                    ));
                }
                if y == 0.0 {
                    let exact = self.run_bounded(xs, &mut ws.bounded)?;
                    if exact.is_nonzero() {
                        return Err(range("underflows"));
                    }
                }
                finite(y)
            }
            Arithmetic::F64 => {
                if let Some(p) = hand {
                    let y = crate::criterion::Evaluator::new(Arithmetic::F64)
                        .dt(&p)
                        .map_or(f64::INFINITY, |v| v.to_f64());
                    return hand_range(y, range);
                }
                match self.run_bounded(xs, &mut ws.bounded)?.decide() {
                    Decision::Correct(y) | Decision::WithinOneUlp(y) => finite(y),
                    Decision::Undecided => finite(correct::correctly_rounded(self, xs, 128)?),
                }
            }
            Arithmetic::Correct => {
                if let Some(p) = hand {
                    let y = ws.hand_correct.dt(&p).unwrap_or(f64::INFINITY);
                    return hand_range(y, range);
                }
                match self.run_bounded(xs, &mut ws.bounded)?.decide() {
                    Decision::Correct(y) => finite(y),
                    _ => finite(correct::correctly_rounded(self, xs, 128)?),
                }
            }
            _ => {
                let values: Vec<Decimal> = xs.iter().map(|&x| Decimal::binary64(x)).collect();
                self.evaluate(arith, &values).map(|v| v.f64)
            }
        }
    }

    /// Run the program in one number type.
    fn run<N: Number>(&self, values: &[N], cx: N::Context) -> Result<N, EvaluationError> {
        let mut regs: Vec<N> = Vec::with_capacity(self.program.len());
        let undefined = EvaluationError::Undefined;
        let exact = self.program.constants();
        for &op in self.program.ops() {
            let r = &regs;
            let value = match op {
                Op::Constant(k) => N::constant(&exact[k], self.constants[k].dd, cx),
                Op::Input(i) => N::clone_value(&values[i]),
                Op::Pi => N::pi(cx),
                Op::Neg(a) => N::neg(&r[a]),
                Op::Add(a, b) => N::add(&r[a], &r[b]),
                Op::Sub(a, b) => N::sub(&r[a], &r[b]),
                Op::Mul(a, b) => N::mul(&r[a], &r[b]),
                Op::Div(a, b) => N::div(&r[a], &r[b]).ok_or(undefined(DIVISION_BY_ZERO))?,
                Op::Pow(a, n) => N::powi(&r[a], n).ok_or(undefined(NEGATIVE_POWER_OF_ZERO))?,
                Op::Abs(a) => N::abs(&r[a]),
                Op::Sqrt(a) => N::sqrt(&r[a]).ok_or(undefined(SQRT_OF_NEGATIVE))?,
                Op::Root(a, n) => N::root(&r[a], n).ok_or(undefined(ROOT_OF_NEGATIVE))?,
                Op::Sin(a) => N::sin(&r[a]),
                Op::Cos(a) => N::cos(&r[a]),
                Op::Exp(a) => N::exp(&r[a]),
                Op::Log(a) => N::ln(&r[a]).ok_or(undefined(LOG_OF_NON_POSITIVE))?,
            };
            regs.push(value);
        }
        regs.pop()
            .ok_or(EvaluationError::Undefined("an empty formula"))
    }

    /// Check `values` against the inputs' domains (exactly, as typed) and,
    /// for the binary64 arithmetics, against the binary64 range.
    fn check_inputs(&self, arith: Arithmetic, values: &[Decimal]) -> Result<(), EvaluationError> {
        if values.len() != self.inputs.len() {
            return Err(EvaluationError::Count {
                expected: self.inputs.len(),
                got: values.len(),
            });
        }
        let binary = matches!(
            arith,
            Arithmetic::F32 | Arithmetic::F64Naive | Arithmetic::F64 | Arithmetic::Correct
        );
        for (input, value) in self.inputs.iter().zip(values) {
            let (zero, negative) = (value.is_zero(), value.is_negative());
            let sign_ok = value.is_finite()
                && match input.sign {
                    SignClass::Positive => !zero && !negative,
                    SignClass::Nonnegative => !negative,
                    SignClass::Negative => negative,
                    SignClass::Nonpositive => negative || zero,
                    SignClass::Nonzero => !zero,
                    SignClass::Real => true,
                };
            let integer_ok = !input.integer || value.is_integer();
            if !sign_ok || !integer_ok {
                return Err(EvaluationError::Domain {
                    name: input.name.clone(),
                    text: value.text().to_string(),
                    domain: domain_words(input),
                });
            }
            if binary {
                let x = value.to_f64();
                let what = if x.is_infinite() {
                    Some("beyond")
                } else if x == 0.0 && !zero {
                    Some("below")
                } else {
                    None
                };
                if let Some(what) = what {
                    return Err(EvaluationError::InputRange {
                        name: input.name.clone(),
                        text: value.text().to_string(),
                        what,
                    });
                }
            }
        }
        Ok(())
    }

    /// A hardware float's result `y` passes unless it stands for a range
    /// error: ∞ is an overflow and NaN an undefined intermediate (∞ − ∞);
    /// a zero whose exact value is not zero (asked of the unbounded
    /// exponent evaluation) is an underflow, never a plausible 0.
    fn hardware_result(
        &self,
        y: f64,
        values: &[Decimal],
        range: impl Fn(&'static str) -> EvaluationError,
    ) -> Result<(), EvaluationError> {
        if y.is_nan() {
            return Err(EvaluationError::Undefined(
                "an intermediate overflowed, giving ∞ − ∞ or ∞/∞",
            ));
        }
        if y.is_infinite() {
            return Err(range("overflows"));
        }
        if y == 0.0 {
            let xs: Vec<ScaledDd> = values
                .iter()
                .map(|v| ScaledDd::binary64(v.to_f64(), ()))
                .collect();
            if self
                .run(&xs, ())
                .is_ok_and(|exact| exact.exponent().is_some())
            {
                return Err(range("underflows"));
            }
        }
        Ok(())
    }

    /// Evaluate the formula at `values` (one per input, in order) in `arith`.
    pub fn evaluate(
        &self,
        arith: Arithmetic,
        values: &[Decimal],
    ) -> Result<Evaluation, EvaluationError> {
        self.evaluate_with(arith, values, &mut self.workspace())
    }

    /// [`Formula::evaluate`], reusing `ws` (for many points).
    pub fn evaluate_with(
        &self,
        arith: Arithmetic,
        values: &[Decimal],
        ws: &mut Workspace,
    ) -> Result<Evaluation, EvaluationError> {
        self.check_inputs(arith, values)?;
        let exact = |values: &[Decimal]| -> Vec<Rational> {
            values
                .iter()
                .map(|v| v.exact().cloned().unwrap_or_default())
                .collect()
        };
        let range = |what: &'static str| EvaluationError::Range {
            what,
            arith: arith.to_string(),
        };
        match arith {
            Arithmetic::F32 => {
                let xs: Vec<f32> = values.iter().map(|v| v.to_f64() as f32).collect();
                let y = self.run(&xs, ())?;
                self.hardware_result(f64::from(y), values, range)?;
                Ok(Evaluation {
                    f64: f64::from(y),
                    value: Computed::F32(y),
                })
            }
            Arithmetic::F64Naive | Arithmetic::F64 | Arithmetic::Correct => {
                let xs: Vec<f64> = values.iter().map(Decimal::to_f64).collect();
                let y = self.evaluate_checked(arith, &xs, ws, Path::Fastest)?;
                Ok(Evaluation {
                    f64: y,
                    value: Computed::F64(y),
                })
            }
            Arithmetic::DoubleDouble => {
                // Double-double accuracy with the exponent kept apart, as the
                // note's `dd` does, from the typed decimals.
                let xs: Vec<ScaledDd> = exact(values)
                    .iter()
                    .map(|q| ScaledDd::rational(q, ()))
                    .collect();
                let y = self.run(&xs, ())?;
                Ok(Evaluation {
                    f64: y.to_f64(),
                    value: Computed::Dd(y),
                })
            }
            Arithmetic::Mpfr(p) => {
                let bits = p.bits();
                let xs: Vec<Float> = exact(values)
                    .iter()
                    .map(|q| Float::rational(q, bits))
                    .collect();
                let y = self.run(&xs, bits)?;
                Ok(Evaluation {
                    f64: y.to_f64(),
                    value: Computed::Mpfr(y),
                })
            }
            Arithmetic::Interval(p) => {
                let bits = p.bits();
                let xs: Vec<Enclosure> = exact(values)
                    .iter()
                    .map(|q| Enclosure::rational(q, bits))
                    .collect();
                let y = self.run(&xs, bits)?;
                let mid = Float::with_val(bits, &y.lo + &y.hi) / 2u32;
                Ok(Evaluation {
                    f64: mid.to_f64(),
                    value: Computed::Interval(y),
                })
            }
        }
    }
}

/// One operation of the program in binary64 as written (`f64-naive`), from
/// the registers before it, with libm's functions; the reason when it has
/// no value. Shared by the per-point and the batch loops.
#[inline(always)]
fn naive_op(
    op: Op,
    reg: impl Fn(usize) -> f64,
    constant: impl Fn(usize) -> f64,
    input: impl Fn(usize) -> f64,
) -> Result<f64, &'static str> {
    let r = |a| reg(a);
    Ok(match op {
        Op::Constant(k) => constant(k),
        Op::Input(i) => input(i),
        Op::Pi => std::f64::consts::PI,
        Op::Neg(a) => -r(a),
        Op::Add(a, b) => r(a) + r(b),
        Op::Sub(a, b) => r(a) - r(b),
        Op::Mul(a, b) => r(a) * r(b),
        Op::Div(a, b) => {
            if r(b) == 0.0 {
                return Err(DIVISION_BY_ZERO);
            }
            r(a) / r(b)
        }
        Op::Pow(a, n) => {
            if n < 0 && r(a) == 0.0 {
                return Err(NEGATIVE_POWER_OF_ZERO);
            }
            r(a).powi(n)
        }
        Op::Abs(a) => r(a).abs(),
        Op::Sqrt(a) => {
            if r(a) < 0.0 {
                return Err(SQRT_OF_NEGATIVE);
            }
            r(a).sqrt()
        }
        Op::Root(a, n) => {
            if r(a) < 0.0 {
                return Err(ROOT_OF_NEGATIVE);
            }
            match n {
                2 => r(a).sqrt(),
                3 => r(a).cbrt(),
                _ => r(a).powf(1.0 / f64::from(n)),
            }
        }
        Op::Sin(a) => r(a).sin(),
        Op::Cos(a) => r(a).cos(),
        Op::Exp(a) => r(a).exp(),
        Op::Log(a) => {
            if r(a) <= 0.0 {
                return Err(LOG_OF_NON_POSITIVE);
            }
            r(a).ln()
        }
    })
}

/// A hand kernel's binary64 result: ∞ is an overflow and 0 an underflow
/// (the note's bound is positive at every admissible point).
fn hand_range(
    y: f64,
    range: impl Fn(&'static str) -> EvaluationError,
) -> Result<f64, EvaluationError> {
    if y.is_infinite() {
        Err(range("overflows"))
    } else if y == 0.0 {
        Err(range("underflows"))
    } else {
        Ok(y)
    }
}

/// An MPFR value with the decimal digits its precision carries.
fn mpfr_text(x: &Float) -> String {
    let digits = ((f64::from(x.prec()) * std::f64::consts::LOG10_2).floor() as usize).max(1);
    x.to_string_radix(10, Some(digits))
}

fn domain_words(input: &Input) -> String {
    let sign = match input.sign {
        SignClass::Positive => "> 0",
        SignClass::Nonnegative => "≥ 0",
        SignClass::Negative => "< 0",
        SignClass::Nonpositive => "≤ 0",
        SignClass::Nonzero => "≠ 0",
        SignClass::Real => "real",
    };
    if input.integer {
        format!("{sign}, integer")
    } else {
        sign.to_string()
    }
}
