//! Solving a defining equation for one symbol, numerically, to the working
//! precision, with an estimate of the error of the solution.
//!
//! `substitute` and `solve for` need the value of a symbol that an equation
//! defines. When the equation reads `v = e`, that value is `e`. Otherwise
//! the equation is linear in `v` (the exact layer accepts nothing else), so
//! a secant through `v = 0` and one other point gives the root; but the
//! change of the equation between the two points may be small against the
//! magnitudes of its terms (they may differ by 10⁶⁰⁰), and then the secant
//! keeps only part of the precision. A second secant, through `v = 0` and
//! the first estimate, is as well conditioned as the equation itself and
//! polishes the root to the working precision. The result is then verified:
//! the equation must vanish there and be linear (its value at twice the
//! root must be minus its value at 0), or it is not the equation the exact
//! layer used. The estimated error is returned, so that the tolerance of
//! what is computed from the solution follows from it.

use super::program::{log2_abs, log2_sum, Machine};
use super::{copy, difference, value, Compiled};
use crate::syntax::ast::RelOp;
use rug::ops::NegAssign;
use rug::{Assign, Float};

/// Headroom of the checks that a solution is a root, in bits: the same as
/// the cross-check's own tolerance, since magnitudes are bounds only to
/// within a few factors of two per operation.
const HEADROOM: f64 = 40.0;

/// Working space of [`solve_defining`].
pub(super) struct Scratch<'a> {
    /// A copy of the point whose one symbol is moved.
    pub at: &'a mut [Float],
    /// Values of the equation.
    pub f0: &'a mut Float,
    pub f1: &'a mut Float,
}

/// Solve the equation `r` for the symbol at `slot` at the point `env`, into
/// `out`. Returns `log₂` of the estimated relative error of the solution
/// (about `−precision` when it is found to the working precision), or
/// `None` when the equation cannot be solved there or is not linear in the
/// symbol.
pub(super) fn solve_defining(
    machine: &mut Machine,
    r: &Compiled,
    slot: usize,
    env: &[Float],
    scratch: Scratch<'_>,
    out: &mut Float,
) -> Option<f64> {
    let prec = f64::from(out.prec());
    // Only an equation defines a symbol (as in the exact layer).
    if r.op != RelOp::Eq {
        return None;
    }
    {
        // `v = e`: the value is evaluated like any other expression, to the
        // working precision up to the rounding the tolerance allows for.
        if r.lhs_symbol == Some(slot) {
            return value(machine, &r.rhs, env, out).then_some(-prec);
        }
        if r.rhs_symbol == Some(slot) {
            return value(machine, &r.lhs, env, out).then_some(-prec);
        }
    }
    let Scratch { at, f0, f1 } = scratch;
    copy(at, env);
    at[slot].assign(0);
    let m0 = difference(machine, r, at, f0)?;
    if f0.is_zero() {
        // The root is 0 (if the equation is linear in the symbol at all:
        // verified below like any other root).
        out.assign(0);
        return verified(machine, r, slot, at, f0, m0, f1, out, prec).then_some(-prec);
    }
    // A first secant, with a step large enough that the change it measures
    // is not lost to rounding.
    let half = prec / 2.0;
    let mut found = false;
    for k in (0..=64).flat_map(|i| [i * 128, -(i * 128)]) {
        at[slot].assign(Float::i_exp(1, k));
        let mh = difference(machine, r, at, f1)?;
        // f1 ← the change, then out ← −f0·h/change.
        *f1 -= &*f0;
        if log2_abs(f1) > log2_sum(m0, mh) - half {
            out.assign(&*f0 * &at[slot]);
            *out /= &*f1;
            out.neg_assign();
            found = true;
            break;
        }
    }
    if !found || out.is_zero() {
        return None;
    }
    // Polish: the secant through 0 and the estimate. For a linear equation
    // the change it measures is about −f(0), as large as the equation's own
    // value, so the root comes out to the working precision.
    let mut log_error = f64::INFINITY;
    for _ in 0..2 {
        at[slot].assign(&*out);
        let m1 = difference(machine, r, at, f1)?;
        *f1 -= &*f0;
        if f1.is_zero() {
            return None;
        }
        out.assign(&*f0 * &at[slot]);
        *out /= &*f1;
        out.neg_assign();
        // Both values carry a rounding error of about 2^(m − prec); the
        // quotient's relative error is theirs over |f(0)| and |change|.
        let log_rounding = log2_sum(m0, m1) - prec;
        log_error = log_rounding - log2_abs(f0).min(log2_abs(f1)) + 2.0;
    }
    verified(machine, r, slot, at, f0, m0, f1, out, prec).then_some(log_error)
}

/// Whether `out` is a root of the linear equation `r` in the symbol at
/// `slot`: the equation vanishes there to within its rounding, and its
/// value at twice the root is minus its value `f0` (magnitude `m0`) at 0,
/// as it is for a linear equation and not for a nonlinear one.
#[allow(clippy::too_many_arguments)]
fn verified(
    machine: &mut Machine,
    r: &Compiled,
    slot: usize,
    at: &mut [Float],
    f0: &Float,
    m0: f64,
    f1: &mut Float,
    out: &Float,
    prec: f64,
) -> bool {
    let small = |v: &Float, scale: f64| v.is_zero() || log2_abs(v) <= scale - prec + HEADROOM;
    at[slot].assign(out);
    let Some(m1) = difference(machine, r, at, f1) else {
        return false;
    };
    if !small(f1, log2_sum(m0, m1)) {
        return false;
    }
    at[slot].assign(out * 2u32);
    let Some(m2) = difference(machine, r, at, f1) else {
        return false;
    };
    *f1 += f0;
    small(f1, log2_sum(m0, m2))
}
