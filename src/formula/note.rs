//! The note's hand-written kernels as the fast path of a formula that *is*
//! the note's bound (1.9).
//!
//! A formula qualifies when its inputs are the note's eight parameters by
//! name (`A`, `B`, `C`, `H`, `sigma`, `nu`, `eta`, `rho`) and its
//! expression equals
//!
//! ```text
//! b/2 + sqrt(b^2/4 + c),   b = A*B*C*eta*H/(sigma*nu),   c = A*B*rho*H^3/(sigma*nu)
//! ```
//!
//! as an exact identity of rational functions with square-root atoms,
//! decided by the checker's algebra under the formula's own declared signs
//! (the signs its inputs are checked against before any evaluation). The
//! two are then the same real function on every admissible point, so the
//! correctly rounded binary64 of either is the same number, and the hand
//! kernels' `f64` (proved within 1 ulp) meets the general `f64`'s bound.
//! A point the hand kernels do not take (ν other than 1 or 2) goes the
//! general way. No floating point decides whether the fast path applies.

use super::Formula;
use crate::algebra::context::Context;
use crate::algebra::lower::Lowerer;
use crate::algebra::sign::SignSet;
use crate::criterion::{ParamName, Params, RawParams};
use crate::syntax::ast::{Expr, SignClass};
use std::collections::HashMap;

/// The note's bound as the hand kernels compute it, over its parameters.
const NOTE_BOUND: &str = "A*B*C*eta*H/(2*sigma*nu) \
    + sqrt((A*B*C*eta*H/(2*sigma*nu))^2 + A*B*rho*H^3/(sigma*nu))";

/// Which input of the formula is which parameter of the note.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct NoteMap {
    slots: [(ParamName, usize); 8],
    /// Whether every point the hand kernels take lies in the formula's
    /// declared domains, so a batch they accept needs no check of its own.
    hand_within_domains: bool,
}

impl NoteMap {
    /// The mapping, when `formula` (compiled from `expr`) is the note's
    /// (1.9) by exact algebra; `None` otherwise.
    pub(crate) fn recognise(formula: &Formula, expr: &Expr) -> Option<NoteMap> {
        let inputs = formula.inputs();
        // An `integer` domain only narrows where the identity is used.
        if inputs.len() != 8 {
            return None;
        }
        let mut slots = Vec::with_capacity(8);
        for (k, input) in inputs.iter().enumerate() {
            slots.push((ParamName::from_name(&input.name)?, k));
        }
        let slots: [(ParamName, usize); 8] = slots.try_into().ok()?;
        let mut distinct: Vec<ParamName> = slots.iter().map(|s| s.0).collect();
        distinct.sort_by_key(|p| p.as_str());
        distinct.dedup();
        if distinct.len() != 8 {
            return None;
        }
        let canonical = canonical_expr()?;
        let mut cx = Context::new();
        let symbols: HashMap<String, _> = inputs
            .iter()
            .map(|i| (i.name.clone(), cx.add_symbol(&i.name, sign_set(i.sign))))
            .collect();
        let mut lowerer = Lowerer::new(&mut cx, &symbols);
        let mine = lowerer.lower(expr).ok()?;
        let note = lowerer.lower(&canonical).ok()?;
        let hand_within_domains = inputs.iter().all(|i| {
            let name = ParamName::from_name(&i.name);
            // The hand kernels take A, B, C, H, σ, ρ > 0, η ≥ 0, ν ∈ {1, 2}.
            match i.sign {
                SignClass::Real => true,
                SignClass::Nonnegative => true,
                SignClass::Positive | SignClass::Nonzero => name != Some(ParamName::Eta),
                SignClass::Negative | SignClass::Nonpositive => false,
            }
        });
        cx.equal(&mine, &note).ok()?.then_some(NoteMap {
            slots,
            hand_within_domains,
        })
    }

    /// The formula's columns in the hand kernels' order `[A, B, C, H, σ,
    /// ν, η, ρ]`.
    pub(crate) fn raw_columns<'a>(&self, columns: &[&'a [f64]]) -> [&'a [f64]; 8] {
        let column = |p: ParamName| {
            let k = self.slots.iter().find(|s| s.0 == p).map_or(0, |s| s.1);
            columns[k]
        };
        [
            column(ParamName::A),
            column(ParamName::B),
            column(ParamName::C),
            column(ParamName::H),
            column(ParamName::Sigma),
            column(ParamName::Nu),
            column(ParamName::Eta),
            column(ParamName::Rho),
        ]
    }

    /// See the field of that name.
    pub(crate) fn hand_within_domains(&self) -> bool {
        self.hand_within_domains
    }

    /// The note's parameters at a binary64 point in the formula's input
    /// order, when the hand kernels take it.
    pub(crate) fn params(&self, xs: &[f64]) -> Option<Params> {
        let mut raw = RawParams::default();
        for (name, k) in self.slots {
            raw.set(name, xs[k]);
        }
        Params::new(raw).ok().filter(|p| !p.has_no_limit())
    }
}

fn sign_set(class: SignClass) -> SignSet {
    SignSet::of_class(class)
}

/// [`NOTE_BOUND`] parsed, through a file that declares its symbols.
fn canonical_expr() -> Option<Expr> {
    let mut text = String::new();
    for p in ParamName::ALL {
        text.push_str(&format!("symbol {p} \"\" sign positive dim 1\n"));
    }
    text.push_str(&format!("step n.1 {NOTE_BOUND} > 0 given\n"));
    let derivation = crate::syntax::parse(&text).ok()?;
    derivation.steps.first().map(|s| s.relation.lhs.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn formula(text: &str) -> Formula {
        let derivation = crate::syntax::parse(text).expect("parses");
        Formula::from_result(&derivation).expect("compiles")
    }

    const SYMBOLS: &str = "symbol A \"\" sign positive dim 1\n\
        symbol B \"\" sign positive dim 1\nsymbol C \"\" sign positive dim 1\n\
        symbol H \"\" sign positive dim 1\nsymbol sigma \"\" sign positive dim 1\n\
        symbol nu \"\" sign positive dim 1\nsymbol eta \"\" sign nonnegative dim 1\n\
        symbol rho \"\" sign positive dim 1\nsymbol dt \"\" sign positive dim 1\n";

    #[test]
    fn the_notes_file_is_recognised() {
        let derivation =
            crate::syntax::parse(include_str!("../../derivation/surface-tension.deriv"))
                .expect("the note parses");
        let f = Formula::from_result(&derivation).expect("compiles");
        assert!(f.note_map().is_some());
    }

    #[test]
    fn the_bound_written_otherwise_is_recognised_and_a_different_one_is_not() {
        let same = formula(&format!(
            "{SYMBOLS}step s dt < (A*B*C*eta*H/(sigma*nu) \
             + sqrt((A*B*C*eta*H/(sigma*nu))^2 + 4*A*B*rho*H^3/(sigma*nu)))/2 given\n\
             result rhs of s\n"
        ));
        assert!(same.note_map().is_some());
        let other = formula(&format!(
            "{SYMBOLS}step s dt < A*B*C*eta*H/(2*sigma*nu) \
             + sqrt((A*B*C*eta*H/(2*sigma*nu))^2 + A*B*rho*H^2/(sigma*nu)) given\n\
             result rhs of s\n"
        ));
        assert!(other.note_map().is_none());
    }
}
