//! Lowering syntax trees to exact rational functions.
//!
//! Lowering is where the side conditions of an expression appear: every
//! divisor must be certified nonzero and every radicand nonnegative. Each is
//! recorded as a [`Condition`] with the sign that was certified, so the
//! checker can say which conditions a step relies on and which it could not
//! establish. Symbols may be overridden by rational functions, which is how
//! substitution works.

use super::context::{Context, RatFun, TooLarge, Transcendental, VarKind};
use super::poly::{Poly, Var};
use super::sign::SignSet;
use crate::syntax::ast::{Expr, ExprKind, Func};
use crate::syntax::span::Span;
use std::collections::{BTreeSet, HashMap};

/// What a side condition requires.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Requirement {
    /// A divisor (or the base of a negative power) must not vanish.
    Nonzero,
    /// A radicand must not be negative.
    Nonnegative,
    /// The argument of a logarithm must be positive.
    Positive,
}

impl Requirement {
    /// The set of signs that satisfies the requirement.
    pub fn signs(self) -> SignSet {
        match self {
            Requirement::Nonzero => SignSet::NONZERO,
            Requirement::Nonnegative => SignSet::NONNEG,
            Requirement::Positive => SignSet::POS,
        }
    }
}

/// A side condition met while lowering an expression.
#[derive(Clone, Debug)]
pub struct Condition {
    /// What is required.
    pub requirement: Requirement,
    /// The expression it is required of, as written.
    pub text: String,
    /// Where it was written.
    pub span: Span,
    /// The signs certified for it.
    pub certified: SignSet,
    /// Its exact value.
    pub value: RatFun,
}

impl Condition {
    /// Whether the certified signs meet the requirement.
    pub fn holds(&self) -> bool {
        self.certified.within(self.requirement.signs())
    }
}

/// Why an expression could not be lowered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LowerError {
    /// A symbol with no variable (the resolver should have caught it).
    UnknownSymbol(String, Span),
    /// Expansion would exceed the term budget.
    TooLarge(Span),
}

/// Lowers expressions in one [`Context`].
pub struct Lowerer<'a> {
    cx: &'a mut Context,
    symbols: &'a HashMap<String, Var>,
    overrides: HashMap<String, RatFun>,
    conditions: Vec<Condition>,
    /// Symbols whose declared sign may have shaped the result: those inside
    /// an `abs` or `sqrt`, whose canonical form takes out factors of known
    /// sign. Everything else is lowered the same whatever the signs.
    sign_sensitive: BTreeSet<Var>,
}

impl<'a> Lowerer<'a> {
    /// A lowerer mapping symbol names to variables.
    pub fn new(cx: &'a mut Context, symbols: &'a HashMap<String, Var>) -> Self {
        Lowerer {
            cx,
            symbols,
            overrides: HashMap::new(),
            conditions: Vec::new(),
            sign_sensitive: BTreeSet::new(),
        }
    }

    /// Lower `name` as `value` from now on (substitution).
    pub fn set_override(&mut self, name: &str, value: RatFun) {
        self.overrides.insert(name.to_string(), value);
    }

    /// The context (for sign queries between lowerings).
    pub fn context(&mut self) -> &mut Context {
        self.cx
    }

    /// The side conditions met so far.
    pub fn take_conditions(&mut self) -> Vec<Condition> {
        std::mem::take(&mut self.conditions)
    }

    /// The symbols whose signs shaped what was lowered so far (see
    /// [`Lowerer`]'s field of that name).
    pub fn take_sign_sensitive(&mut self) -> BTreeSet<Var> {
        std::mem::take(&mut self.sign_sensitive)
    }

    fn note_sensitive(&mut self, r: &RatFun) {
        let mut stack: Vec<Var> = r.num.vars();
        stack.extend(r.den.vars());
        while let Some(v) = stack.pop() {
            match self.cx.kind(v) {
                VarKind::Symbol { .. } => {
                    self.sign_sensitive.insert(v);
                }
                kind => stack.extend(kind.arguments().into_iter().flat_map(|p| p.vars())),
            }
        }
    }

    fn require(&mut self, requirement: Requirement, e: &Expr, value: &RatFun) {
        let certified = self.cx.sign(value);
        self.conditions.push(Condition {
            requirement,
            text: e.to_string(),
            span: e.span,
            certified,
            value: value.clone(),
        });
    }

    /// Lower an expression.
    pub fn lower(&mut self, e: &Expr) -> Result<RatFun, LowerError> {
        let too_large = |_: TooLarge| LowerError::TooLarge(e.span);
        Ok(match &e.kind {
            ExprKind::Number(q) => RatFun::constant(q),
            ExprKind::Symbol(name) => {
                if let Some(r) = self.overrides.get(name) {
                    r.clone()
                } else {
                    let v = self
                        .symbols
                        .get(name)
                        .ok_or_else(|| LowerError::UnknownSymbol(name.clone(), e.span))?;
                    RatFun::poly(Poly::var(*v))
                }
            }
            ExprKind::Neg(a) => {
                let a = self.lower(a)?;
                self.cx.neg(&a)
            }
            ExprKind::Add(a, b) => {
                let (a, b) = (self.lower(a)?, self.lower(b)?);
                self.cx.add(&a, &b).map_err(too_large)?
            }
            ExprKind::Sub(a, b) => {
                let (a, b) = (self.lower(a)?, self.lower(b)?);
                self.cx.sub(&a, &b).map_err(too_large)?
            }
            ExprKind::Mul(a, b) => {
                let (a, b) = (self.lower(a)?, self.lower(b)?);
                self.cx.mul(&a, &b).map_err(too_large)?
            }
            ExprKind::Div(a, b) => {
                let a = self.lower(a)?;
                let bv = self.lower(b)?;
                self.require(Requirement::Nonzero, b, &bv);
                if bv.is_zero() {
                    // Division by an expression that is identically zero:
                    // the condition above fails; carry on with a harmless
                    // value so every other problem is still reported.
                    return Ok(a);
                }
                self.cx.div(&a, &bv).map_err(too_large)?
            }
            ExprKind::Pow(a, n) => {
                let av = self.lower(a)?;
                if n.value < 0 {
                    self.require(Requirement::Nonzero, a, &av);
                    if av.is_zero() {
                        return Ok(av);
                    }
                }
                self.cx.pow(&av, n.value).map_err(too_large)?
            }
            ExprKind::Call(func, a) => {
                let av = self.lower(a)?;
                self.note_sensitive(&av);
                match func.value {
                    Func::Abs => self.cx.abs(&av).map_err(too_large)?,
                    Func::Sqrt => {
                        self.require(Requirement::Nonnegative, a, &av);
                        self.cx.sqrt(&av).map_err(too_large)?
                    }
                    Func::Root(n) => {
                        self.require(Requirement::Nonnegative, a, &av);
                        self.cx.root(&av, n).map_err(too_large)?
                    }
                    Func::Sin => self
                        .cx
                        .function(Transcendental::Sin, &av)
                        .map_err(too_large)?,
                    Func::Cos => self
                        .cx
                        .function(Transcendental::Cos, &av)
                        .map_err(too_large)?,
                    Func::Exp => self
                        .cx
                        .function(Transcendental::Exp, &av)
                        .map_err(too_large)?,
                    Func::Log => {
                        self.require(Requirement::Positive, a, &av);
                        self.cx
                            .function(Transcendental::Log, &av)
                            .map_err(too_large)?
                    }
                }
            }
        })
    }
}
