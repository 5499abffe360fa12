//! The straight-line programs every evaluator of expressions runs: an
//! expression flattened into a list of operations over registers, where
//! operation `k` writes register `k` and reads only earlier ones, and the
//! value of the expression is the last register.
//!
//! One [`Op`] serves both the compiled result of a derivation (evaluated in
//! every arithmetic by [`Formula`](super::Formula)) and the checker's MPFR
//! cross-check (`check::numeric`): the two run the same operations, so a
//! function the syntax gains is compiled once, here. The same operation on
//! the same registers is emitted once, so shared sub-expressions are
//! computed once. Constants are kept apart from the operations (an
//! [`Op::Constant`] is an index), which keeps an operation a few bytes
//! that every evaluator copies, and lets each evaluator prepare its own
//! form of the constants once (the formula's double-double ones).

use crate::syntax::ast::{Expr, ExprKind, Func};
use rug::Rational;
use std::collections::HashMap;

/// Index of a register (the operation that writes it).
pub(crate) type Reg = usize;

/// One operation of a program.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Op {
    /// The exact constant [`Program::constants`]`[k]`.
    Constant(usize),
    /// The `k`-th input (in the caller's numbering).
    Input(usize),
    /// π.
    Pi,
    Neg(Reg),
    Add(Reg, Reg),
    Sub(Reg, Reg),
    Mul(Reg, Reg),
    Div(Reg, Reg),
    /// An integer power (the parser keeps |n| ≤ 64).
    Pow(Reg, i32),
    Abs(Reg),
    Sqrt(Reg),
    /// The non-negative `n`-th root, `n ≥ 2` (`x^(1/n)`).
    Root(Reg, u32),
    Sin(Reg),
    Cos(Reg),
    Exp(Reg),
    /// The natural logarithm.
    Log(Reg),
}

/// Why an expression cannot be compiled.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Missing {
    /// A symbol the resolver does not know.
    Symbol(String),
    /// An integer exponent beyond `i32` (the parser never makes one).
    Exponent(i64),
}

/// An expression as a straight-line program.
#[derive(Clone, Debug, Default)]
pub(crate) struct Program {
    ops: Vec<Op>,
    constants: Vec<Rational>,
}

impl Program {
    /// Compile `e`, asking `leaf` what each symbol is (an [`Op::Input`] or
    /// [`Op::Pi`]); `None` from it fails the compilation.
    pub(crate) fn compile(
        e: &Expr,
        leaf: &mut impl FnMut(&str) -> Option<Op>,
    ) -> Result<Program, Missing> {
        let mut emitter = Emitter {
            program: Program::default(),
            seen: HashMap::new(),
            leaf,
        };
        emitter.emit(e)?;
        Ok(emitter.program)
    }

    /// The operations, in order; the value is the last register.
    pub(crate) fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// The exact constants that [`Op::Constant`] indexes.
    pub(crate) fn constants(&self) -> &[Rational] {
        &self.constants
    }

    /// The number of registers.
    pub(crate) fn len(&self) -> usize {
        self.ops.len()
    }
}

struct Emitter<'l, L> {
    program: Program,
    /// Each operation emitted, by value, with its register.
    seen: HashMap<Op, Reg>,
    leaf: &'l mut L,
}

impl<L: FnMut(&str) -> Option<Op>> Emitter<'_, L> {
    fn emit(&mut self, e: &Expr) -> Result<Reg, Missing> {
        let op = match &e.kind {
            ExprKind::Number(q) => {
                let constants = &mut self.program.constants;
                let k = match constants.iter().position(|c| c == q) {
                    Some(k) => k,
                    None => {
                        constants.push(q.clone());
                        constants.len() - 1
                    }
                };
                Op::Constant(k)
            }
            ExprKind::Symbol(name) => {
                (self.leaf)(name).ok_or_else(|| Missing::Symbol(name.clone()))?
            }
            ExprKind::Neg(a) => Op::Neg(self.emit(a)?),
            ExprKind::Add(a, b) => Op::Add(self.emit(a)?, self.emit(b)?),
            ExprKind::Sub(a, b) => Op::Sub(self.emit(a)?, self.emit(b)?),
            ExprKind::Mul(a, b) => Op::Mul(self.emit(a)?, self.emit(b)?),
            ExprKind::Div(a, b) => Op::Div(self.emit(a)?, self.emit(b)?),
            ExprKind::Pow(a, n) => {
                let n = i32::try_from(n.value).map_err(|_| Missing::Exponent(n.value))?;
                Op::Pow(self.emit(a)?, n)
            }
            ExprKind::Call(f, a) => {
                let a = self.emit(a)?;
                match f.value {
                    Func::Abs => Op::Abs(a),
                    Func::Sqrt => Op::Sqrt(a),
                    Func::Root(n) => Op::Root(a, n),
                    Func::Sin => Op::Sin(a),
                    Func::Cos => Op::Cos(a),
                    Func::Exp => Op::Exp(a),
                    Func::Log => Op::Log(a),
                }
            }
        };
        if let Some(&k) = self.seen.get(&op) {
            return Ok(k);
        }
        self.program.ops.push(op);
        let k = self.program.ops.len() - 1;
        self.seen.insert(op, k);
        Ok(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::parse;

    fn compile(text: &str) -> Program {
        let source = format!(
            "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\n\
             step a\n    {text} = 0\n    given\n"
        );
        let d = parse(&source).expect("parses");
        let names = ["x", "y"];
        Program::compile(&d.steps[0].relation.lhs, &mut |s| {
            names.iter().position(|n| *n == s).map(Op::Input)
        })
        .expect("compiles")
    }

    #[test]
    fn a_shared_sub_expression_is_one_register() {
        let p = compile("(x + y)^2 + sqrt(x + y) + 2*(x + y) + 2");
        let sums = p
            .ops()
            .iter()
            .filter(|o| matches!(o, Op::Add(0, 1)))
            .count();
        assert_eq!(sums, 1, "{:?}", p.ops());
        assert_eq!(p.constants().len(), 1, "one constant 2");
    }

    #[test]
    fn fractional_powers_and_functions_compile_to_their_operations() {
        let p = compile("x^(2/3) + exp(log(y)) + sin(x) - cos(y)");
        let ops = p.ops();
        let reg = |op: Op| ops.iter().position(|o| *o == op).expect("emitted");
        let (x, y) = (reg(Op::Input(0)), reg(Op::Input(1)));
        let cube_root = reg(Op::Root(x, 3));
        assert!(ops.contains(&Op::Pow(cube_root, 2)), "{ops:?}");
        let log = reg(Op::Log(y));
        for f in [Op::Exp(log), Op::Sin(x), Op::Cos(y)] {
            assert!(ops.contains(&f), "{f:?} in {ops:?}");
        }
    }

    #[test]
    fn an_unknown_symbol_is_named() {
        let source = "symbol x \"x\" sign real dim 1\nstep a\n    x = 0\n    given\n";
        let d = parse(source).expect("parses");
        let e = Program::compile(&d.steps[0].relation.lhs, &mut |_| None);
        assert_eq!(e.err(), Some(Missing::Symbol("x".into())));
    }
}
