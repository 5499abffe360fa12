//! From a `scheme` statement to its amplification matrix.
//!
//! Each update relation is lowered exactly (with the equations of its
//! `with` steps substituted) to `d = lhs − rhs`, whose numerator must be
//! linear and homogeneous in the old and new state: `Σ a_j·x⁺_j + Σ b_j·x_j
//! = 0`. Stacking the updates gives `M·x⁺ = N·x` with `N = −[b]`, and the
//! amplification matrix is `G = M⁻¹·N`, solved exactly with certified
//! pivots. A Fourier stencil (`neighbours L, R of U mode S`) is reduced
//! first: `L` and `R` must enter with the same coefficient (a symmetric
//! stencil, so `L + R = 2cos θ·U` is real), and are replaced by
//! `(1 − 2S)·U` each.

use super::matrix::{Matrix, MatrixError};
use crate::algebra::context::{Context, RatFun};
use crate::algebra::poly::{Poly, Var};
use crate::algebra::sign::SignSet;
use crate::check::setup::Setup;
use crate::syntax::ast::{Derivation, ExprKind, RelOp};
use crate::syntax::scheme::SchemeDecl;
use rug::Rational;
use std::collections::HashMap;

/// A scheme lowered into one algebra context.
pub struct LinearModel {
    /// The context: the derivation's symbols with their declared signs and
    /// assumptions, then the scheme's new names.
    pub cx: Context,
    /// Symbol and local name → variable.
    pub vars: HashMap<String, Var>,
    /// The old state variables, in `state` order.
    pub state: Vec<Var>,
    /// The amplification matrix `G`, with `x⁺ = G·x`.
    pub g: Matrix,
    /// The bound variable (the time step).
    pub bound: Var,
    /// The mode variable `S` of a Fourier stencil.
    pub mode: Option<Var>,
    /// The primitive denominators of `G`'s entries: the factors that
    /// [`super::cancel::cancel`] removes from derived expressions.
    pub factors: Vec<Poly>,
}

/// Why a scheme could not be brought to `x⁺ = G·x`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError(pub String);

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn err<T>(message: impl Into<String>) -> Result<T, ModelError> {
    Err(ModelError(message.into()))
}

const TOO_LARGE: &str = "the expressions grow too large to handle exactly";

/// Lower `scheme` of `derivation` and form its amplification matrix.
pub fn amplification(
    derivation: &Derivation,
    scheme: &SchemeDecl,
) -> Result<LinearModel, ModelError> {
    let setup = Setup::new(derivation);
    let mut cx = setup.cx;
    let mut vars = setup.vars;
    for name in scheme.local_names() {
        let v = cx.add_symbol(&name.value, SignSet::ALL);
        vars.insert(name.value.clone(), v);
    }
    let var = |name: &str| vars.get(name).copied();
    let Some(bound) = var(&scheme.bound.value) else {
        return err(format!("`{}` is not a symbol", scheme.bound.value));
    };
    let old: Vec<Var> = scheme
        .state
        .iter()
        .filter_map(|s| var(&s.old.value))
        .collect();
    let new: Vec<Var> = scheme
        .state
        .iter()
        .filter_map(|s| var(&s.new.value))
        .collect();
    let n = old.len();
    if n == 0 || new.len() != n || scheme.updates.len() != n {
        return err("a scheme needs one update per state variable");
    }
    let stencil = match &scheme.neighbours {
        Some(nb) => {
            let (Some(l), Some(r), Some(u), Some(s)) = (
                var(&nb.left.value),
                var(&nb.right.value),
                var(&nb.of.value),
                var(&nb.mode.value),
            ) else {
                return err("the stencil names an unknown symbol");
            };
            Some((l, r, u, s))
        }
        None => None,
    };
    let mut m = Matrix::zero(n, n);
    let mut nn = Matrix::zero(n, n);
    for (i, update) in scheme.updates.iter().enumerate() {
        let mut lowerer = crate::algebra::lower::Lowerer::new(&mut cx, &vars);
        for id in &update.with {
            let Some(step) = derivation.steps.iter().find(|s| s.id.value == id.value) else {
                return err(format!("no step `{}`", id.value));
            };
            let ExprKind::Symbol(x) = &step.relation.lhs.kind else {
                return err(format!(
                    "step {} does not read `X = …`, so `with {}` has nothing to substitute",
                    id.value, id.value
                ));
            };
            if step.relation.op.value != RelOp::Eq {
                return err(format!("step {} is not an equation", id.value));
            }
            let value = lowerer
                .lower(&step.relation.rhs)
                .map_err(|_| ModelError(TOO_LARGE.into()))?;
            lowerer.set_override(x, value);
        }
        let lhs = lowerer.lower(&update.relation.lhs);
        let rhs = lowerer.lower(&update.relation.rhs);
        let conditions = lowerer.take_conditions();
        let (Ok(lhs), Ok(rhs)) = (lhs, rhs) else {
            return err(TOO_LARGE);
        };
        if update.relation.op.value != RelOp::Eq {
            return err(format!("update {} is not an equation", i + 1));
        }
        if let Some(c) = conditions.iter().find(|c| !c.holds()) {
            return err(format!(
                "in update {}, `{}` is not certified {} by the declared signs",
                i + 1,
                c.text,
                match c.requirement {
                    crate::algebra::lower::Requirement::Nonzero => "≠ 0",
                    crate::algebra::lower::Requirement::Nonnegative => "≥ 0",
                    crate::algebra::lower::Requirement::Positive => "> 0",
                }
            ));
        }
        let d = cx
            .sub(&lhs, &rhs)
            .map_err(|_| ModelError(TOO_LARGE.into()))?;
        let mut num = d.num.clone();
        let state_vars: Vec<Var> = old.iter().chain(&new).copied().collect();
        if state_vars.iter().any(|v| d.den.contains(*v))
            || stencil.is_some_and(|(l, r, _, _)| d.den.contains(l) || d.den.contains(r))
        {
            return err(format!(
                "update {} divides by the state: it is not linear in it",
                i + 1
            ));
        }
        if let Some((l, r, u, s)) = stencil {
            let cl = num.coefficients_in(l);
            let cr = num.coefficients_in(r);
            let coefficient = |c: &Vec<Poly>| c.get(1).cloned().unwrap_or_else(Poly::zero);
            if cl.len() > 2 || cr.len() > 2 || coefficient(&cl) != coefficient(&cr) {
                return err(format!(
                    "update {}: the neighbours do not enter symmetrically (with one \
                     coefficient), so the Fourier symbol is not real; a real analysis \
                     needs a symmetric stencil",
                    i + 1
                ));
            }
            // L = R = (1 − 2S)·U: their sum is 2cos θ·U with S = sin²(θ/2).
            let half = Poly::one().sub(&Poly::var(s).scale(Rational::from(2)));
            let value = half.mul(&Poly::var(u));
            num = num.substitute(l, &value).substitute(r, &value);
        }
        for (mono, coeff) in num.terms() {
            let degree: u32 = state_vars.iter().map(|v| mono.exponent(*v)).sum();
            if degree != 1 {
                return err(format!(
                    "update {} is not linear and homogeneous in the state (a term of degree \
                     {degree} in it)",
                    i + 1
                ));
            }
            let (j, is_new) = match state_vars.iter().position(|v| mono.exponent(*v) == 1) {
                Some(p) if p < n => (p, false),
                Some(p) => (p - n, true),
                None => return err("internal: no state variable in a linear term"),
            };
            let x = state_vars[if is_new { j + n } else { j }];
            let rest = RatFun::poly(Poly::monomial(mono.with_exponent(x, 0), coeff.clone()));
            let target = if is_new { &mut m } else { &mut nn };
            let cell = &mut target.entries[i * n + j];
            let sum = cx
                .add(cell, &rest)
                .map_err(|_| ModelError(TOO_LARGE.into()))?;
            *cell = sum;
        }
    }
    // M·x⁺ + B·x = 0 ⇒ x⁺ = M⁻¹·(−B)·x.
    for e in &mut nn.entries {
        *e = cx.neg(e);
    }
    let g = m.solve(&cx, &nn).map_err(|e| match e {
        MatrixError::TooLarge => ModelError(TOO_LARGE.into()),
        MatrixError::Singular(c) => ModelError(format!(
            "the updates do not determine the new state: no pivot of column {} is certified \
             nonzero (is an update missing, or is the implicit system singular?)",
            c + 1
        )),
    })?;
    let mode = stencil.map(|(_, _, _, s)| s);
    let mut factors: Vec<Poly> = Vec::new();
    for e in &g.entries {
        if let Some(f) = super::cancel::primitive(&e.den) {
            if !factors.contains(&f) {
                factors.push(f);
            }
        }
    }
    let mut g = g;
    for e in &mut g.entries {
        *e = super::cancel::cancel(&cx, e, &factors).map_err(|_| ModelError(TOO_LARGE.into()))?;
    }
    Ok(LinearModel {
        factors,
        cx,
        vars,
        state: old,
        g,
        bound,
        mode,
    })
}
