//! The checker's working state for one derivation: the algebra context with a
//! variable per symbol, the symbols' dimensions and names, and relations in
//! normal form.

use crate::algebra::context::{Consulted, Context, RatFun, VarKind};
use crate::algebra::dimension::Dimension;
use crate::algebra::lower::{Condition, LowerError, Lowerer};
use crate::algebra::poly::Var;
use crate::algebra::sign::SignSet;
use crate::syntax::ast::{Derivation, Domain, RelOp, Relation, SignClass, Step, SymbolDecl};
use crate::syntax::span::Span;
use rug::Rational;
use std::collections::{BTreeSet, HashMap};

/// The relation of a normal form `d ⋈ 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `d = 0`
    Eq,
    /// `d < 0`
    Lt,
    /// `d ≤ 0`
    Le,
    /// `d ≠ 0`
    Ne,
}

impl Kind {
    /// The signs of `d` that make the relation true.
    pub fn true_signs(self) -> SignSet {
        match self {
            Kind::Eq => SignSet::ZERO,
            Kind::Lt => SignSet::NEG,
            Kind::Le => SignSet::NONPOS,
            Kind::Ne => SignSet::NONZERO,
        }
    }
}

/// Work a step's exact check may do, its counterexample search included, in
/// the units of the algebra's work limit (tens of ms; the note's largest
/// step needs 14000); a step that needs more is unproved, "too large to
/// check exactly". The limits are documented in derivation/README.md,
/// "Limits on input".
pub const STEP_WORK: u64 = crate::algebra::context::DEFAULT_WORK_LIMIT;

/// Work all the exact step checks of one derivation may do together; once
/// it is spent, the remaining steps are not checked (unproved, too large).
pub const TOTAL_WORK: u64 = 10 * STEP_WORK;

/// Work all the declared limits may do together, each at most
/// [`STEP_WORK`].
pub const LIMITS_WORK: u64 = 2 * STEP_WORK;

/// Work the unstated-condition search may do, shared evenly among the
/// symbols it examines, each step's re-check at most [`STEP_WORK`].
pub const FINDINGS_WORK: u64 = 2 * STEP_WORK;

/// The exact-algebra work a sequence of checks may still do: each check at
/// most `per_step`, all together at most what is `left`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WorkBudget {
    /// The most one check may use.
    pub per_step: u64,
    /// What all checks from now on may use together.
    pub left: u64,
}

impl WorkBudget {
    /// A budget of `total` in all, `per_step` at most for each check.
    pub fn new(per_step: u64, total: u64) -> Self {
        WorkBudget {
            per_step,
            left: total,
        }
    }

    /// What the next check may use.
    pub fn allowance(&self) -> u64 {
        self.per_step.min(self.left)
    }

    /// Take off what a check used (at most its allowance).
    pub fn spend(&mut self, used: u64) {
        self.left = self.left.saturating_sub(used.min(self.allowance()));
    }
}

impl Default for WorkBudget {
    fn default() -> Self {
        WorkBudget::new(STEP_WORK, TOTAL_WORK)
    }
}

/// A relation as `d ⋈ 0` with `d = lhs − rhs` (or `rhs − lhs` for `>`, `≥`).
#[derive(Clone, Debug)]
pub struct Normal {
    /// The difference.
    pub d: RatFun,
    /// The relation to zero.
    pub kind: Kind,
}

/// A lowered relation with its side conditions and the symbols whose signs
/// shaped it.
#[derive(Clone)]
struct CachedNormal {
    normal: Normal,
    conditions: Vec<Condition>,
    sign_sensitive: BTreeSet<Var>,
    /// The symbols whose signs were read while lowering it.
    consulted: Consulted,
}

/// Working state shared by all checks of one derivation.
#[derive(Clone)]
pub struct Setup<'d> {
    /// The derivation.
    pub derivation: &'d Derivation,
    /// The algebra context (symbols first, atoms as they are met).
    pub cx: Context,
    /// Symbol name → variable.
    pub vars: HashMap<String, Var>,
    /// Symbol name → SI dimension.
    pub dims: HashMap<String, Dimension>,
    /// Step id → step.
    pub steps: HashMap<&'d str, &'d Step>,
    /// Variable → its declaration.
    pub decls: HashMap<Var, &'d SymbolDecl>,
    /// Whether steps that are not certified are searched for a refuting
    /// point (off when re-checking under weakened assumptions, where only the
    /// verdict matters).
    pub search_counterexamples: bool,
    /// Whether the counterexample search of the step being checked ran into
    /// the work limit (the exact check before it did not): the step's own
    /// reason then stands, with a word on the search.
    pub search_ran_out: bool,
    /// Normal forms of relations already lowered (without substitution),
    /// by the relation's span: a step's conclusion is the next step's
    /// premise, and lowering is the checker's main cost.
    normals: HashMap<Span, CachedNormal>,
    /// The `assume` facts as normal forms, with their names, in the order
    /// the context holds them.
    pub assumed: Vec<(String, Normal)>,
    /// The exact-algebra work the step checks made with this setup may
    /// still do ([`crate::check::step::check_step`] takes each step's
    /// allowance from it).
    pub work: WorkBudget,
}

/// A quantifier in force (see [`Setup::enter`]).
#[must_use = "a quantifier in force must be left"]
pub struct InForce {
    /// The bound symbol.
    pub var: Var,
    declared: SignSet,
}

impl<'d> Setup<'d> {
    /// Build the context for `derivation` with the declared domains.
    pub fn new(derivation: &'d Derivation) -> Self {
        let mut cx = Context::new();
        let mut vars = HashMap::new();
        let mut dims = HashMap::new();
        let mut decls = HashMap::new();
        for s in &derivation.symbols {
            let v = cx.add_symbol(&s.name.value, SignSet::of_class(s.domain.value.sign));
            vars.insert(s.name.value.clone(), v);
            decls.insert(v, s);
            if s.constant.is_some() {
                // `constant pi` is the only constant there is.
                cx.set_pi(v);
            }
            dims.insert(
                s.name.value.clone(),
                Dimension::from_units(&s.dimension).unwrap_or_default(),
            );
        }
        let steps = derivation
            .steps
            .iter()
            .map(|s| (s.id.value.as_str(), s))
            .collect();
        let mut setup = Setup {
            derivation,
            cx,
            vars,
            dims,
            steps,
            decls,
            search_counterexamples: true,
            search_ran_out: false,
            normals: HashMap::new(),
            assumed: Vec::new(),
            work: WorkBudget::default(),
        };
        for a in &derivation.assumptions {
            if let Ok(n) = setup.normal(&a.relation) {
                let sign = n.kind.true_signs();
                let den_sign = setup.cx.sign_poly(&n.d.den);
                if setup.cx.add_assumption(&n.d.num, sign.mul(den_sign)) {
                    setup.assumed.push((a.name.value.clone(), n));
                }
            }
        }
        setup
    }

    /// A lowerer over this setup's context.
    pub fn lowerer(&mut self) -> Lowerer<'_> {
        Lowerer::new(&mut self.cx, &self.vars)
    }

    /// A relation in normal form (side conditions discarded).
    pub fn normal(&mut self, r: &Relation) -> Result<Normal, LowerError> {
        let mut l = self.lowerer();
        normal_with(&mut l, r)
    }

    /// A relation's normal form and the side conditions met lowering it,
    /// computed once.
    pub fn normal_cached(&mut self, r: &Relation) -> Result<(Normal, Vec<Condition>), LowerError> {
        if let Some(hit) = self.normals.get(&r.span) {
            self.cx.note_consulted(hit.consulted);
            // The lowered form does not depend on the signs (see
            // `forget_sign_sensitive`), but whether its conditions hold does.
            let conditions = hit
                .conditions
                .iter()
                .map(|c| Condition {
                    certified: self.cx.sign(&c.value),
                    ..c.clone()
                })
                .collect();
            return Ok((hit.normal.clone(), conditions));
        }
        let outer = self.cx.take_consulted();
        let mut l = self.lowerer();
        let n = normal_with(&mut l, r);
        let conditions = l.take_conditions();
        let sign_sensitive = l.take_sign_sensitive();
        let consulted = self.cx.take_consulted();
        self.cx.note_consulted(outer.union(consulted));
        let n = n?;
        // A form lowered past the work limit may have signs left unknown
        // that more work would find: it must not stand in for the real one.
        if self.cx.work_exhausted() {
            return Ok((n, conditions));
        }
        self.normals.insert(
            r.span,
            CachedNormal {
                normal: n.clone(),
                conditions: conditions.clone(),
                sign_sensitive,
                consulted,
            },
        );
        Ok((n, conditions))
    }

    /// Drop the cached normal forms that the sign of `v` may have shaped,
    /// before checking again with another sign for `v`.
    pub fn forget_sign_sensitive(&mut self, v: Var) {
        self.normals.retain(|_, c| !c.sign_sensitive.contains(&v));
    }

    /// Put `for all X in [LO, HI]` in force: `X` ranges over `[LO, HI]`
    /// (and takes the sign the range certifies) until [`Setup::leave`].
    /// `None` when an end does not lower to a polynomial, the range is not
    /// certified nonempty, or the symbol is unknown: then nothing is in
    /// force and the step cannot use the range.
    pub fn enter(&mut self, q: &crate::syntax::ast::Quantifier) -> Option<InForce> {
        let &var = self.vars.get(&q.variable.value)?;
        let mut l = self.lowerer();
        let lo = l.lower(&q.lo).ok()?;
        let hi = l.lower(&q.hi).ok()?;
        let polynomial = |r: &RatFun| {
            let c = r.den.as_constant()?;
            Some(r.num.scale(Rational::from(1) / c))
        };
        let (lo, hi) = (polynomial(&lo)?, polynomial(&hi)?);
        let width = RatFun::poly(hi.sub(&lo));
        if !self.cx.sign(&width).within(SignSet::NONNEG) {
            return None;
        }
        let declared = self.cx.declared_sign(var);
        let mut sign = declared;
        let lo_sign = self.cx.sign(&RatFun::poly(lo.clone()));
        let hi_sign = self.cx.sign(&RatFun::poly(hi.clone()));
        if lo_sign.within(SignSet::NONNEG) {
            sign = sign.intersect(if lo_sign == SignSet::POS {
                SignSet::POS
            } else {
                SignSet::NONNEG
            });
        }
        if hi_sign.within(SignSet::NONPOS) {
            sign = sign.intersect(if hi_sign == SignSet::NEG {
                SignSet::NEG
            } else {
                SignSet::NONPOS
            });
        }
        self.cx.set_symbol_sign(var, sign);
        self.cx.set_range(var, Some((lo, hi)));
        self.forget_sign_sensitive(var);
        Some(InForce { var, declared })
    }

    /// End what [`Setup::enter`] put in force.
    pub fn leave(&mut self, in_force: InForce) {
        self.cx.set_symbol_sign(in_force.var, in_force.declared);
        self.cx.set_range(in_force.var, None);
        self.forget_sign_sensitive(in_force.var);
    }

    /// The typeset name of a symbol variable.
    pub fn display(&self, v: Var) -> String {
        self.decls
            .get(&v)
            .map(|d| display_name(d))
            .unwrap_or_else(|| format!("x{v}"))
    }

    /// The symbol assumptions `expr`'s sign rests on: every symbol occurring
    /// in it (atoms included) with its assumed domain, if not merely real.
    pub fn because(&self, r: &RatFun) -> Vec<String> {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<Var> = r.num.vars();
        stack.extend(r.den.vars());
        while let Some(v) = stack.pop() {
            match self.cx.kind(v) {
                VarKind::Symbol { .. } => {
                    seen.insert(v);
                }
                kind => stack.extend(kind.arguments().into_iter().flat_map(|p| p.vars())),
            }
        }
        let mut reasons: Vec<String> = seen
            .into_iter()
            .filter_map(|v| {
                let sign = self.cx.declared_sign(v);
                (sign != SignSet::ALL).then(|| format!("{} {}", self.display(v), sign))
            })
            .collect();
        // An `assume` fact is named when the sign is weaker without it.
        if !self.assumed.is_empty() {
            let sign = self.cx.sign(r);
            for (i, (name, _)) in self.assumed.iter().enumerate() {
                if self.cx.sign_without_assumption(r, i) != sign {
                    reasons.push(format!("the assumption \"{name}\""));
                }
            }
        }
        reasons
    }
}

/// The typeset name of a declared symbol.
pub fn display_name(d: &SymbolDecl) -> String {
    d.display
        .as_ref()
        .map_or_else(|| d.name.value.clone(), |s| s.value.clone())
}

/// A domain in words: `> 0`, `≥ 0, integer`.
pub fn domain_words(d: &Domain) -> String {
    let sign = match d.sign {
        SignClass::Real => "real".to_string(),
        other => SignSet::of_class(other).relation().to_string(),
    };
    if d.integer {
        format!("{sign}, integer")
    } else {
        sign
    }
}

/// Lower a relation to normal form with `lowerer`, keeping its conditions.
pub fn normal_with(l: &mut Lowerer<'_>, r: &Relation) -> Result<Normal, LowerError> {
    let lhs = l.lower(&r.lhs)?;
    let rhs = l.lower(&r.rhs)?;
    let (a, b, kind) = match r.op.value {
        // `≈` is read as `=` for the dimensional check and the reports
        // only: no rule but `evaluate` takes it (`rules::evaluate`).
        RelOp::Eq | RelOp::Approx => (lhs, rhs, Kind::Eq),
        RelOp::Lt => (lhs, rhs, Kind::Lt),
        RelOp::Le => (lhs, rhs, Kind::Le),
        RelOp::Gt => (rhs, lhs, Kind::Lt),
        RelOp::Ge => (rhs, lhs, Kind::Le),
        RelOp::Ne => (lhs, rhs, Kind::Ne),
    };
    let d = l
        .context()
        .sub(&a, &b)
        .map_err(|_| LowerError::TooLarge(r.span))?;
    Ok(Normal { d, kind })
}
