//! The algebra context: what each variable means, and exact arithmetic on
//! rational functions that respects it.
//!
//! Variables are either symbols of the derivation (with a declared sign) or
//! atoms created on demand: `√P` (an `s` with `s ≥ 0` and `s² = P`) and `|Q|`
//! (an `a` with `a ≥ 0` and `a² = Q²`). Every product is reduced with these
//! rules, so a polynomial that reduces to zero is zero for every admissible
//! value: a zero test here is a proof. (The converse need not hold: two atoms
//! can be related in ways the rules do not see, so a nonzero result is only
//! "not proved equal", and refutation needs a counterexample.)
//!
//! Sign certification is structural, in the spirit of Lean's `positivity`:
//! the sign of a monomial from the signs of its variables, of a sum from its
//! terms, of `a + b·√R` by comparing `b²R` with `a²`.

use super::coeff::Coeff;
use super::poly::{Monomial, Poly, Var};
use super::sign::SignSet;
use rug::ops::Pow;
use rug::{Integer, Rational};
use std::collections::HashMap;

/// A quotient of two polynomials.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RatFun {
    /// Numerator.
    pub num: Poly,
    /// Denominator (never zero).
    pub den: Poly,
}

impl RatFun {
    /// A polynomial as a rational function.
    pub fn poly(p: Poly) -> Self {
        RatFun {
            num: p,
            den: Poly::one(),
        }
    }

    /// A rational constant.
    pub fn constant(q: impl Into<Coeff>) -> Self {
        RatFun::poly(Poly::constant(q))
    }

    /// Whether the numerator is zero.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// The value if this is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        Some(self.num.as_constant()? / self.den.as_constant()?)
    }
}

/// What a variable stands for.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum VarKind {
    /// A symbol of the derivation.
    Symbol {
        /// Its name in expressions.
        name: String,
    },
    /// `√radicand`, radicand certified nonnegative.
    Sqrt {
        /// The radicand (only variables of lower index occur in it).
        radicand: Poly,
    },
    /// `|inner|`.
    Abs {
        /// The argument (only variables of lower index occur in it).
        inner: Poly,
    },
    /// `radicand^(1/index)`, `index ≥ 3`, radicand certified nonnegative
    /// (index 2 is [`VarKind::Sqrt`]).
    Root {
        /// The radicand (only variables of lower index occur in it).
        radicand: Poly,
        /// Which root.
        index: u32,
    },
    /// `func(num/den)`.
    Function {
        /// Which function.
        func: Transcendental,
        /// The argument's numerator (only variables of lower index occur in
        /// it, as in `den`).
        num: Poly,
        /// The argument's denominator.
        den: Poly,
    },
}

/// The functions that are atoms with identities rather than algebraic rules:
/// `cos² = 1 − sin²` (of the same argument), `sin`, `cos` ∈ [−1, 1] with
/// their signs on the quadrants, `exp > 0`, `log x` of the sign of `x − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Transcendental {
    /// `sin`
    Sin,
    /// `cos`
    Cos,
    /// `exp`
    Exp,
    /// `log`, natural
    Log,
}

impl Transcendental {
    /// The function's name in a derivation file.
    pub fn name(self) -> &'static str {
        match self {
            Transcendental::Sin => "sin",
            Transcendental::Cos => "cos",
            Transcendental::Exp => "exp",
            Transcendental::Log => "log",
        }
    }
}

impl VarKind {
    /// The polynomials the atom is a function of (none for a symbol).
    pub fn arguments(&self) -> Vec<&Poly> {
        match self {
            VarKind::Symbol { .. } => Vec::new(),
            VarKind::Sqrt { radicand } | VarKind::Root { radicand, .. } => vec![radicand],
            VarKind::Abs { inner } => vec![inner],
            VarKind::Function { num, den, .. } => vec![num, den],
        }
    }
}

/// Expressions grow too large to expand (a bound on the work, not a bug).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLarge;

/// Largest degree a power may produce.
const MAX_DEGREE: u64 = 512;

/// Largest number of terms a product may have before expansion is refused.
const TERM_BUDGET: usize = 50_000;

/// The work a context may do before every operation refuses with
/// [`TooLarge`], unless the caller sets another limit
/// ([`Context::set_work_limit`]); the checker sets one per step.
pub const DEFAULT_WORK_LIMIT: u64 = 1_000_000;

/// The work done by exact algebra, in words touched: a product of
/// polynomials costs `a.len()·b.weight() + b.len()·a.weight()` (see
/// [`Poly::weight`]), a sum the weights of both, an exact division a
/// product per round, a sign query the weight of every polynomial it looks
/// at, an exact interval product the words of both. On the machines this
/// was measured on, 10⁶ units took 4 to 20 ms and at most a few MB.
///
/// Once the limit is passed every operation that charges fails with
/// [`TooLarge`], and a sign query answers "any sign": both can only make a
/// step unproved, never certified, so the limit bounds the time and memory
/// of a check without changing what it may conclude.
#[derive(Clone, Debug)]
struct Work {
    used: std::cell::Cell<u64>,
    limit: std::cell::Cell<u64>,
}

impl Default for Work {
    fn default() -> Self {
        Work {
            used: std::cell::Cell::new(0),
            limit: std::cell::Cell::new(DEFAULT_WORK_LIMIT),
        }
    }
}

/// Rounds of rationalising a denominator in [`Context::normalize`]: each
/// removes one square-root or absolute-value atom, and no expression of the
/// format nests more than a few (a denominator still holding one after
/// that is left as it is, which is correct, only less tidy).
const RATIONALISE_ROUNDS: usize = 8;

/// How deep the sign rules may recurse into atoms (√ inside |·| inside √ …)
/// before settling for what is known: deeper nests do not occur in real
/// derivations, and each level multiplies the work.
const SIGN_RULE_DEPTH: u32 = 6;

/// Which atom [`Context::atom`] interns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum AtomKind {
    /// √p.
    Sqrt,
    /// |p|.
    Abs,
}

/// Variables, their meaning and their signs.
#[derive(Clone, Debug, Default)]
pub struct Context {
    kinds: Vec<VarKind>,
    symbol_signs: HashMap<Var, SignSet>,
    atoms: HashMap<VarKind, Var>,
    /// The variable that stands for π, if the derivation has one: the
    /// exact values of `sin` and `cos` at multiples of π/6 and π/4, and
    /// their signs on quadrants, need it.
    pi: Option<Var>,
    /// Closed ranges `[lo, hi]` of variables bound by `for all`, in force
    /// while a quantified step is checked.
    ranges: HashMap<Var, (Poly, Poly)>,
    assumptions: Vec<(Poly, SignSet)>,
    /// Signs of atoms, which are asked for again and again while certifying
    /// (cleared whenever a symbol's sign or an assumption changes), with the
    /// symbols consulted to find them.
    atom_signs: std::cell::RefCell<HashMap<Var, (SignSet, Consulted)>>,
    /// Signs of polynomials with atoms, by the depth they were decided at:
    /// the search below recurses into the same parts again and again
    /// (cleared with `atom_signs`).
    poly_signs: std::cell::RefCell<HashMap<(Poly, u32), (SignSet, Consulted)>>,
    /// The symbols whose signs were read since [`Context::take_consulted`].
    consulted: std::cell::Cell<Consulted>,
    /// The work done since the limit was set, and the limit.
    work: Work,
}

/// A set of symbols whose signs were read, as a bit mask: bit `v` for
/// symbol `v`, and the last bit for every variable from 63 on (so the set
/// errs on the side of "consulted").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Consulted(u64);

impl Consulted {
    /// No symbol.
    pub const NONE: Consulted = Consulted(0);

    fn bit(v: Var) -> u64 {
        1u64 << v.min(63)
    }

    /// Whether the sign of `v` may have been read.
    pub fn contains(self, v: Var) -> bool {
        self.0 & Consulted::bit(v) != 0
    }

    /// Both sets.
    pub fn union(self, other: Consulted) -> Consulted {
        Consulted(self.0 | other.0)
    }
}

impl Context {
    /// An empty context.
    pub fn new() -> Self {
        Context::default()
    }

    // ----- the work limit ----------------------------------------------

    /// Allow `limit` units of work from now on (see `Work`), forgetting
    /// what was done before.
    pub fn set_work_limit(&self, limit: u64) {
        self.work.used.set(0);
        self.work.limit.set(limit);
    }

    /// The work done since the limit was last set.
    pub fn work_used(&self) -> u64 {
        self.work.used.get()
    }

    /// Whether the work limit was passed since it was last set: a failure
    /// since then may be the limit's, not the mathematics'.
    pub fn work_exhausted(&self) -> bool {
        self.work.used.get() > self.work.limit.get()
    }

    /// Account for `units` of work; [`TooLarge`] once past the limit.
    pub fn charge(&self, units: u64) -> Result<(), TooLarge> {
        let used = self.work.used.get().saturating_add(units);
        self.work.used.set(used);
        if used > self.work.limit.get() {
            Err(TooLarge)
        } else {
            Ok(())
        }
    }

    /// The work left before the limit.
    fn work_left(&self) -> u64 {
        self.work.limit.get().saturating_sub(self.work.used.get())
    }

    /// Declare a symbol with the signs it may take; returns its variable.
    pub fn add_symbol(&mut self, name: &str, sign: SignSet) -> Var {
        let v = self.kinds.len() as Var;
        self.kinds.push(VarKind::Symbol {
            name: name.to_string(),
        });
        self.symbol_signs.insert(v, sign);
        v
    }

    /// Change the signs a symbol may take (used to ask "does this step still
    /// hold if only what the note states is assumed?").
    pub fn set_symbol_sign(&mut self, v: Var, sign: SignSet) {
        self.symbol_signs.insert(v, sign);
        self.clear_sign_caches();
    }

    /// The signs a symbol may take.
    ///
    /// Every use of a symbol's sign goes through here, and is recorded: a
    /// computation that never read the sign of `v` gives the same result
    /// whatever sign `v` is declared with.
    pub fn symbol_sign(&self, v: Var) -> SignSet {
        self.note_consulted(Consulted(Consulted::bit(v)));
        self.symbol_signs.get(&v).copied().unwrap_or(SignSet::ALL)
    }

    /// The signs a symbol is declared with, without recording the read: for
    /// describing a result, never for computing one.
    pub fn declared_sign(&self, v: Var) -> SignSet {
        self.symbol_signs.get(&v).copied().unwrap_or(SignSet::ALL)
    }

    /// The symbols whose signs were read since the last call, and start
    /// recording afresh.
    pub fn take_consulted(&self) -> Consulted {
        self.consulted.replace(Consulted::NONE)
    }

    /// Record that the signs of `c` were read (a cached result that was
    /// computed from them is being reused).
    pub fn note_consulted(&self, c: Consulted) {
        self.consulted.set(self.consulted.get().union(c));
    }

    /// Record the fact `p ∈ sign`.
    /// Returns whether it was kept (a zero polynomial says nothing).
    pub fn add_assumption(&mut self, p: &Poly, sign: SignSet) -> bool {
        self.clear_sign_caches();
        if let Some((q, flip)) = normal_form(p) {
            self.assumptions
                .push((q, if flip { sign.neg() } else { sign }));
            return true;
        }
        false
    }

    /// Number of assumptions kept by [`Context::add_assumption`].
    pub fn assumption_count(&self) -> usize {
        self.assumptions.len()
    }

    /// The signs `r` may take when assumption `i` (in the order added) is
    /// left out: what that assumption contributes to a certificate. It
    /// copies the context, so it is for reports, not for the search.
    pub fn sign_without_assumption(&self, r: &RatFun, i: usize) -> SignSet {
        // The copy and the work done in it count against this context.
        let copy: u64 = self
            .kinds
            .iter()
            .map(|k| match k {
                VarKind::Symbol { .. } => 4,
                kind => kind.arguments().iter().map(|p| p.weight()).sum(),
            })
            .sum::<u64>()
            + self
                .assumptions
                .iter()
                .map(|(p, _)| p.weight())
                .sum::<u64>();
        if self.charge(copy).is_err() {
            return SignSet::ALL;
        }
        let mut without = self.clone();
        if i < without.assumptions.len() {
            without.assumptions.remove(i);
        }
        without.atom_signs.borrow_mut().clear();
        without.poly_signs.borrow_mut().clear();
        let sign = without.sign(r);
        let _ = self.charge(without.work_used().saturating_sub(self.work_used()));
        if self.work_exhausted() {
            return SignSet::ALL;
        }
        sign
    }

    /// What variable `v` stands for.
    pub fn kind(&self, v: Var) -> &VarKind {
        &self.kinds[v as usize]
    }

    /// Whether an atom (a square root or an absolute value) occurs in `p`;
    /// a scan that allocates nothing, for the common case of none.
    fn has_atom(&self, p: &Poly) -> bool {
        p.terms().any(|(m, _)| {
            m.factors()
                .iter()
                .any(|(v, _)| !matches!(self.kind(*v), VarKind::Symbol { .. }))
        })
    }

    /// Number of variables (symbols and atoms).
    pub fn var_count(&self) -> usize {
        self.kinds.len()
    }

    // ----- arithmetic ---------------------------------------------------

    /// Apply the atom rules `s² → P`, `|Q|² → Q²` until no atom occurs with
    /// exponent 2 or more.
    pub fn reduce(&self, mut p: Poly) -> Result<Poly, TooLarge> {
        if !self.has_atom(&p) {
            return Ok(p);
        }
        let mut atoms: Vec<Var> = p
            .vars()
            .into_iter()
            .filter(|v| !matches!(self.kind(*v), VarKind::Symbol { .. }))
            .collect();
        // Highest first: an atom's rule mentions only lower variables, so
        // once an atom is reduced, later steps never reintroduce it.
        while let Some(a) = atoms.pop() {
            let Some((period, power)) = self.power_rule(a)? else {
                continue;
            };
            if p.degree_in(a) < period {
                continue;
            }
            let coefficients = p.coefficients_in(a);
            let mut out = Poly::zero();
            let mut powers = vec![Poly::one()]; // powers[q] = power^q
            for (k, c) in coefficients.iter().enumerate() {
                if c.is_zero() {
                    continue;
                }
                let (q, r) = (k / period as usize, (k % period as usize) as u32);
                while powers.len() <= q {
                    let next = self.mul_poly(powers.last().expect("one power"), &power)?;
                    powers.push(next);
                }
                let mut term = self.mul_poly(c, &powers[q])?;
                if r > 0 {
                    term = term.mul_monomial(&Monomial::var(a, r));
                }
                self.charge(term.weight())?;
                out.add_assign(&term);
            }
            p = out;
            for v in p.vars() {
                if v < a && !atoms.contains(&v) && !matches!(self.kind(v), VarKind::Symbol { .. }) {
                    atoms.push(v);
                    atoms.sort_unstable();
                }
            }
        }
        Ok(p)
    }

    fn mul_poly(&self, a: &Poly, b: &Poly) -> Result<Poly, TooLarge> {
        if a.len().saturating_mul(b.len()) > TERM_BUDGET {
            return Err(TooLarge);
        }
        let (la, lb) = (a.len() as u64, b.len() as u64);
        self.charge(la.saturating_mul(b.weight()) + lb.saturating_mul(a.weight()))?;
        Ok(a.mul(b))
    }

    /// `a + b`, charged.
    fn add_poly(&self, a: &Poly, b: &Poly) -> Result<Poly, TooLarge> {
        self.charge(a.weight() + b.weight())?;
        Ok(a.add(b))
    }

    /// [`Poly::div_exact`], charged; [`TooLarge`] when the division needs
    /// more than the work left.
    fn div_exact(&self, a: &Poly, d: &Poly) -> Result<Option<Poly>, TooLarge> {
        let left = self.work_left();
        let mut work = left;
        match a.div_exact_within(d, &mut work) {
            Ok(quotient) => {
                self.charge(left - work)?;
                Ok(quotient)
            }
            Err(_) => {
                // The division stopped at the limit: the limit is spent.
                let _ = self.charge(left.saturating_add(1));
                Err(TooLarge)
            }
        }
    }

    /// `a · b`, reduced.
    pub fn mul_reduced(&self, a: &Poly, b: &Poly) -> Result<Poly, TooLarge> {
        self.reduce(self.mul_poly(a, b)?)
    }

    /// `a + b`.
    pub fn add(&self, a: &RatFun, b: &RatFun) -> Result<RatFun, TooLarge> {
        if a.den == b.den {
            return self.normalize(RatFun {
                num: self.add_poly(&a.num, &b.num)?,
                den: a.den.clone(),
            });
        }
        // Use the larger denominator when one divides the other, to keep
        // expressions such as x/(2y) + z/y small.
        if let Some(q) = self.div_exact(&b.den, &a.den)? {
            let num = self.add_poly(&self.mul_reduced(&a.num, &q)?, &b.num)?;
            return self.normalize(RatFun {
                num,
                den: b.den.clone(),
            });
        }
        if let Some(q) = self.div_exact(&a.den, &b.den)? {
            let num = self.add_poly(&a.num, &self.mul_reduced(&b.num, &q)?)?;
            return self.normalize(RatFun {
                num,
                den: a.den.clone(),
            });
        }
        let num = self.add_poly(
            &self.mul_reduced(&a.num, &b.den)?,
            &self.mul_reduced(&b.num, &a.den)?,
        )?;
        let den = self.mul_reduced(&a.den, &b.den)?;
        self.normalize(RatFun { num, den })
    }

    /// `-a`.
    pub fn neg(&self, a: &RatFun) -> RatFun {
        RatFun {
            num: a.num.neg(),
            den: a.den.clone(),
        }
    }

    /// `a - b`.
    pub fn sub(&self, a: &RatFun, b: &RatFun) -> Result<RatFun, TooLarge> {
        self.add(a, &self.neg(b))
    }

    /// `a · b`.
    pub fn mul(&self, a: &RatFun, b: &RatFun) -> Result<RatFun, TooLarge> {
        let num = self.mul_reduced(&a.num, &b.num)?;
        let den = self.mul_reduced(&a.den, &b.den)?;
        self.normalize(RatFun { num, den })
    }

    /// `1 / a`; the caller has certified `a ≠ 0`.
    pub fn inv(&self, a: &RatFun) -> Result<RatFun, TooLarge> {
        debug_assert!(
            !a.num.is_zero(),
            "inv of zero: the caller must certify a ≠ 0"
        );
        self.normalize(RatFun {
            num: a.den.clone(),
            den: a.num.clone(),
        })
    }

    /// `a / b`; the caller has certified `b ≠ 0`.
    pub fn div(&self, a: &RatFun, b: &RatFun) -> Result<RatFun, TooLarge> {
        debug_assert!(
            !b.num.is_zero(),
            "division by zero: the caller must certify b ≠ 0"
        );
        self.mul(a, &self.inv(b)?)
    }

    /// `a / b` with a common polynomial factor of the numerators cancelled
    /// when one numerator divides the other (`normalize` alone cancels only
    /// monomials, constants, and a denominator dividing its numerator); the
    /// caller has certified `b ≠ 0`.
    pub fn div_cancelling(&self, a: &RatFun, b: &RatFun) -> Result<RatFun, TooLarge> {
        if let Some(n) = a.num.div_exact(&b.num) {
            return self.normalize(RatFun {
                num: self.mul_reduced(&n, &b.den)?,
                den: a.den.clone(),
            });
        }
        if !a.num.is_zero() {
            if let Some(n) = b.num.div_exact(&a.num) {
                return self.normalize(RatFun {
                    num: b.den.clone(),
                    den: self.mul_reduced(&n, &a.den)?,
                });
            }
        }
        self.div(a, b)
    }

    /// `a^n` for any integer `n` (`a ≠ 0` certified by the caller if `n < 0`).
    pub fn pow(&self, a: &RatFun, n: i64) -> Result<RatFun, TooLarge> {
        // Nested powers multiply degrees ((x^64)^64 has degree 4096): refuse
        // what no derivation needs before the coefficients explode.
        let degree = u64::from(a.num.degree().max(a.den.degree()));
        if degree.saturating_mul(n.unsigned_abs()) > MAX_DEGREE {
            return Err(TooLarge);
        }
        let base = if n < 0 { self.inv(a)? } else { a.clone() };
        let mut result = RatFun::constant(Rational::from(1));
        let mut square = base;
        let mut k = n.unsigned_abs();
        while k > 0 {
            if k & 1 == 1 {
                result = self.mul(&result, &square)?;
            }
            k >>= 1;
            if k > 0 {
                square = self.mul(&square, &square)?;
            }
        }
        Ok(result)
    }

    /// Whether `a = b` is proved by the atom rules (cross-multiplied).
    pub fn equal(&self, a: &RatFun, b: &RatFun) -> Result<bool, TooLarge> {
        let lhs = self.mul_reduced(&a.num, &b.den)?;
        let rhs = self.mul_reduced(&b.num, &a.den)?;
        self.charge(lhs.weight() + rhs.weight())?;
        Ok(lhs.sub(&rhs).is_zero())
    }

    /// Bring a quotient to a tidy form: no square-root or absolute-value atom
    /// in the denominator, common monomials and constants cancelled, and the
    /// denominator primitive with a positive leading coefficient.
    pub fn normalize(&self, r: RatFun) -> Result<RatFun, TooLarge> {
        let RatFun { mut num, mut den } = r;
        if num.is_zero() {
            return Ok(RatFun::constant(Rational::new()));
        }
        // Rationalise: (n)/(a + b·t) = n·(a − b·t)/(a² − b²·t²).
        for _ in 0..RATIONALISE_ROUNDS {
            if !self.has_atom(&den) {
                break;
            }
            let Some(atom) = den
                .vars()
                .into_iter()
                .rev()
                .find(|v| !matches!(self.kind(*v), VarKind::Symbol { .. }))
            else {
                break;
            };
            let cs = den.coefficients_in(atom);
            // Only an atom whose square reduces (√P, |Q|, cos) can be
            // rationalised this way; for any other the conjugate may vanish
            // where the denominator does not.
            if cs.len() != 2 || !matches!(self.power_rule(atom)?, Some((2, _))) {
                break;
            }
            let t = Poly::var(atom);
            let conjugate = cs[0].sub(&cs[1].mul(&t));
            let rationalised = self.mul_reduced(&den, &conjugate)?;
            // u − |u| times u + |u| is u² − u² = 0: the conjugate vanishes
            // somewhere the denominator need not; keep the denominator.
            if rationalised.is_zero() {
                break;
            }
            num = self.mul_reduced(&num, &conjugate)?;
            den = rationalised;
        }
        if let Some(c) = den.as_constant() {
            return Ok(RatFun::poly(num.scale(1 / c)));
        }
        let g = num.monomial_content().gcd(&den.monomial_content());
        if !g.is_one() {
            num = num.div_monomial(&g);
            den = den.div_monomial(&g);
        }
        // Exact division is tried only when the leading terms allow it: a
        // full attempt on every product would dominate the run time.
        let may_divide = match (num.leading(), den.leading()) {
            (Some((nm, _)), Some((dm, _))) => nm.div(dm).is_some() && den.len() <= num.len(),
            _ => false,
        };
        if may_divide {
            if let Some(q) = self.div_exact(&num, &den)? {
                return Ok(RatFun::poly(q));
            }
        }
        let lead_negative = den.leading().is_some_and(|(_, c)| c.is_negative());
        let mut content = den.content();
        if lead_negative {
            content = content.neg();
        }
        if content.is_one() {
            return Ok(RatFun { num, den });
        }
        let inverse = content.recip().unwrap_or(Coeff::ONE);
        Ok(RatFun {
            num: num.scale(inverse.clone()),
            den: den.scale(inverse),
        })
    }

    // ----- atoms ----------------------------------------------------------

    fn atom(&mut self, kind: AtomKind, p: Poly) -> Var {
        self.intern(match kind {
            AtomKind::Sqrt => VarKind::Sqrt { radicand: p },
            AtomKind::Abs => VarKind::Abs { inner: p },
        })
    }

    /// The variable of an atom, created on first use.
    fn intern(&mut self, kind: VarKind) -> Var {
        if let Some(&v) = self.atoms.get(&kind) {
            return v;
        }
        let v = self.kinds.len() as Var;
        self.kinds.push(kind.clone());
        self.atoms.insert(kind, v);
        v
    }

    /// The rule `a^period → power` of atom `a`, if it has one: `√P² = P`,
    /// `|Q|² = Q²`, `(P^(1/n))^n = P`, `cos(u)² = 1 − sin(u)²`.
    fn power_rule(&self, a: Var) -> Result<Option<(u32, Poly)>, TooLarge> {
        Ok(match self.kind(a) {
            VarKind::Symbol { .. } => None,
            VarKind::Sqrt { radicand } => Some((2, radicand.clone())),
            VarKind::Abs { inner } => Some((2, self.mul_poly(inner, inner)?)),
            VarKind::Root { radicand, index } => Some((*index, radicand.clone())),
            VarKind::Function {
                func: Transcendental::Cos,
                num,
                den,
            } => {
                let sine = VarKind::Function {
                    func: Transcendental::Sin,
                    num: num.clone(),
                    den: den.clone(),
                };
                let s = *self
                    .atoms
                    .get(&sine)
                    .expect("a cosine's sine is made first");
                let s2 = Poly::monomial(Monomial::var(s, 2), Coeff::ONE);
                Some((2, Poly::one().sub(&s2)))
            }
            VarKind::Function { .. } => None,
        })
    }

    /// The reduction rules of the atoms in play, in words: the two of
    /// square roots and absolute values always, the others once an atom of
    /// their kind exists.
    pub fn atom_rules(&self) -> String {
        let mut rules = vec!["√u·√u = u", "|u|·|u| = u²"];
        if self.kinds.iter().any(|k| matches!(k, VarKind::Root { .. })) {
            rules.push("(u^(1/n))^n = u");
        }
        if self.kinds.iter().any(|k| {
            matches!(
                k,
                VarKind::Function {
                    func: Transcendental::Cos,
                    ..
                }
            )
        }) {
            rules.push("cos²u = 1 − sin²u");
        }
        match rules.split_last() {
            Some((last, [only])) => format!("{only} and {last}"),
            Some((last, rest)) => format!("{}, and {last}", rest.join(", ")),
            None => String::new(),
        }
    }

    /// Declare `pi` to be the variable standing for π.
    pub fn set_pi(&mut self, pi: Var) {
        self.pi = Some(pi);
        self.clear_sign_caches();
    }

    /// While a quantified step is checked: `v` ranges over `[lo, hi]`
    /// (`None` ends it).
    pub fn set_range(&mut self, v: Var, range: Option<(Poly, Poly)>) {
        match range {
            Some(r) => self.ranges.insert(v, r),
            None => self.ranges.remove(&v),
        };
        self.clear_sign_caches();
    }

    fn clear_sign_caches(&self) {
        self.atom_signs.borrow_mut().clear();
        self.poly_signs.borrow_mut().clear();
    }

    /// `a^(1/n)` for `n ≥ 2`; the caller has certified `a ≥ 0`. Perfect
    /// n-th powers of constants and of nonnegative variables are taken out.
    pub fn root(&mut self, a: &RatFun, n: u32) -> Result<RatFun, TooLarge> {
        if n == 2 {
            return self.sqrt(a);
        }
        if a.is_zero() || n == 1 {
            return Ok(a.clone());
        }
        // (num/den)^(1/n) = (num·den^(n−1))^(1/n) / den, den > 0 after a
        // sign flip of both (a ≥ 0).
        let (num, den) = if self.sign_poly(&a.den).within(SignSet::NEG) {
            (a.num.neg(), a.den.neg())
        } else {
            (a.num.clone(), a.den.clone())
        };
        let den_power = self.pow(&RatFun::poly(den.clone()), i64::from(n) - 1)?;
        let radicand = self.mul_reduced(&num, &den_power.num)?;
        if let Some(power) = self.monomial_root(&radicand, n)? {
            return self.div(&power, &RatFun::poly(den));
        }
        let content = radicand.content();
        let m = radicand.monomial_content();
        let rest = radicand
            .div_monomial(&m)
            .scale(content.recip().unwrap_or(Coeff::ONE));
        let (p, q) = content.parts();
        let pq = Integer::from(&p * &q.clone().pow(n - 1));
        let (k, f) = power_part(&pq, n);
        self.charge(5_000 * (u64::from(pq.significant_bits()) / 64 + 1))?;
        let mut outside = Poly::constant(Rational::from((k, q)));
        let mut inside = rest.scale(Rational::from(f));
        for &(v, e) in m.factors() {
            let whole = e / n;
            if whole > 0 && self.var_sign(v).within(SignSet::NONNEG) {
                outside = outside.mul_monomial(&Monomial::var(v, whole));
                inside = inside.mul_monomial(&Monomial::var(v, e % n));
            } else {
                inside = inside.mul_monomial(&Monomial::var(v, e));
            }
        }
        let root = match inside.as_constant() {
            Some(c) if c == 1 => Poly::one(),
            _ => Poly::var(self.intern(VarKind::Root {
                radicand: inside,
                index: n,
            })),
        };
        let num = self.mul_reduced(&outside, &root)?;
        self.div(&RatFun::poly(num), &RatFun::poly(den))
    }

    /// `m^(1/n)` for a monomial `m` of nonnegative symbols and square roots
    /// of them, as one power of each symbol: `(x·√x)^(1/3) = √x`,
    /// `(x²)^(1/4) = √x`. `None` for anything else.
    fn monomial_root(&mut self, radicand: &Poly, n: u32) -> Result<Option<RatFun>, TooLarge> {
        let mut terms = radicand.terms();
        let (Some((m, c)), None) = (terms.next(), terms.next()) else {
            return Ok(None);
        };
        if c.to_rational() != 1 || m.is_one() {
            return Ok(None);
        }
        // Exponents of the symbols, doubled (a square root gives half).
        let mut doubled: Vec<(Var, u64)> = Vec::new();
        for &(v, e) in m.factors() {
            let (w, twice) = match self.kind(v) {
                VarKind::Symbol { .. } => (v, 2 * u64::from(e)),
                VarKind::Sqrt { radicand } => match radicand.vars().as_slice() {
                    [w] if *radicand == Poly::var(*w)
                        && matches!(self.kind(*w), VarKind::Symbol { .. }) =>
                    {
                        (*w, u64::from(e))
                    }
                    _ => return Ok(None),
                },
                _ => return Ok(None),
            };
            if !self.var_sign(w).within(SignSet::NONNEG) {
                return Ok(None);
            }
            match doubled.iter_mut().find(|(x, _)| *x == w) {
                Some((_, t)) => *t += twice,
                None => doubled.push((w, twice)),
            }
        }
        // Π w^(t/(2n)), each power in lowest terms: the whole part times
        // the atom w^(1/d) raised to r < d. One atom per symbol and index,
        // so k^(2/3) and (k^(1/3))² are the same.
        let mut out = Monomial::one();
        for (w, t) in doubled {
            let index = 2 * u64::from(n);
            let g = gcd_u64(index, t);
            let (t, d) = (t / g, index / g);
            let whole = u32::try_from(t / d).map_err(|_| TooLarge)?;
            let r = u32::try_from(t % d).map_err(|_| TooLarge)?;
            let d = u32::try_from(d).map_err(|_| TooLarge)?;
            out = out.mul(&Monomial::var(w, whole));
            if r > 0 {
                let atom = if d == 2 {
                    self.atom(AtomKind::Sqrt, Poly::var(w))
                } else {
                    self.intern(VarKind::Root {
                        radicand: Poly::var(w),
                        index: d,
                    })
                };
                out = out.mul(&Monomial::var(atom, r));
            }
        }
        let p = self.reduce(Poly::monomial(out, Rational::from(1)))?;
        Ok(Some(RatFun::poly(p)))
    }

    /// `f(a)`, with its exact value where one is known (`sin 0`, `cos π`,
    /// `sin(π/6)`, `exp 0`, `log 1`, …) and the symmetries `sin(−u) =
    /// −sin u`, `cos(−u) = cos u`; the caller has certified `a > 0` for
    /// `log`.
    pub fn function(&mut self, f: Transcendental, a: &RatFun) -> Result<RatFun, TooLarge> {
        use Transcendental::*;
        if let Some(value) = self.exact_value(f, a)? {
            return Ok(value);
        }
        let negative = a.num.leading().is_some_and(|(_, c)| c.is_negative())
            != a.den.leading().is_some_and(|(_, c)| c.is_negative());
        let (arg, sign) = match f {
            Sin | Cos if negative => (self.neg(a), if f == Sin { -1 } else { 1 }),
            _ => (a.clone(), 1),
        };
        let key = |func| VarKind::Function {
            func,
            num: arg.num.clone(),
            den: arg.den.clone(),
        };
        // A cosine's rule mentions the sine of the same argument, which must
        // be the lower variable.
        let sine = self.intern(key(Sin));
        let v = match f {
            Sin => sine,
            other => self.intern(key(other)),
        };
        Ok(RatFun::poly(Poly::monomial(
            Monomial::var(v, 1),
            Rational::from(sign),
        )))
    }

    /// The exact value of `f(a)` where it is elementary.
    fn exact_value(&mut self, f: Transcendental, a: &RatFun) -> Result<Option<RatFun>, TooLarge> {
        use Transcendental::*;
        if let Some(c) = a.as_constant() {
            return Ok(match f {
                Sin if c == 0 => Some(RatFun::constant(Rational::new())),
                Cos | Exp if c == 0 => Some(RatFun::constant(Rational::from(1))),
                Log if c == 1 => Some(RatFun::constant(Rational::new())),
                _ => None,
            });
        }
        // sin and cos at c·π with 12·c an integer.
        let Some(pi) = self.pi else { return Ok(None) };
        if !matches!(f, Sin | Cos) {
            return Ok(None);
        }
        let Some(den) = a.den.as_constant() else {
            return Ok(None);
        };
        let mut terms = a.num.terms();
        let (Some((m, c)), None) = (terms.next(), terms.next()) else {
            return Ok(None);
        };
        if m.factors() != [(pi, 1)] {
            return Ok(None);
        }
        let multiple = c.to_rational() / den;
        // In twelfths of π, shifted by a quarter turn for cos.
        let twelfths = Rational::from(&multiple * 12u32);
        if !twelfths.is_integer() {
            return Ok(None);
        }
        let mut k = twelfths.numer().clone();
        if f == Cos {
            k += 6;
        }
        let k = k.mod_u(24);
        let (sign, k) = if k >= 12 { (-1, k - 12) } else { (1, k) };
        let k = if k > 6 { 12 - k } else { k };
        // sin(k·π/12) for k = 0..6, where it is elementary.
        let value = match k {
            0 => RatFun::constant(Rational::new()),
            2 => RatFun::constant(Rational::from((1, 2))),
            3 => {
                let r = self.sqrt(&RatFun::constant(Rational::from(2)))?;
                self.mul(&r, &RatFun::constant(Rational::from((1, 2))))?
            }
            4 => {
                let r = self.sqrt(&RatFun::constant(Rational::from(3)))?;
                self.mul(&r, &RatFun::constant(Rational::from((1, 2))))?
            }
            6 => RatFun::constant(Rational::from(1)),
            _ => return Ok(None),
        };
        Ok(Some(if sign < 0 { self.neg(&value) } else { value }))
    }

    /// `|a|` with every factor whose sign is certified taken out of the
    /// absolute value.
    pub fn abs(&mut self, a: &RatFun) -> Result<RatFun, TooLarge> {
        let num = RatFun::poly(self.abs_poly(&a.num)?);
        let den = RatFun::poly(self.abs_poly(&a.den)?);
        self.div(&num, &den)
    }

    fn abs_poly(&mut self, p: &Poly) -> Result<Poly, TooLarge> {
        let s = self.sign_poly(p);
        if s.within(SignSet::NONNEG) {
            return Ok(p.clone());
        }
        if s.within(SignSet::NONPOS) {
            return Ok(p.neg());
        }
        let content = p.content();
        let m = p.monomial_content();
        let rest = p
            .div_monomial(&m)
            .scale(content.recip().unwrap_or(Coeff::ONE));
        let mut out = Poly::constant(content);
        for &(v, e) in m.factors() {
            let sv = self.var_sign(v);
            let factor = if e % 2 == 0 || sv.within(SignSet::NONNEG) {
                Poly::monomial(Monomial::var(v, e), Rational::from(1))
            } else if sv.within(SignSet::NONPOS) {
                Poly::monomial(Monomial::var(v, e), Rational::from(-1))
            } else {
                let a = self.atom(AtomKind::Abs, Poly::var(v));
                Poly::monomial(
                    Monomial::var(v, e - 1).mul(&Monomial::var(a, 1)),
                    Rational::from(1),
                )
            };
            out = self.mul_reduced(&out, &factor)?;
        }
        let rest_sign = self.sign_poly(&rest);
        let rest_abs = if rest_sign.within(SignSet::NONNEG) {
            rest
        } else if rest_sign.within(SignSet::NONPOS) {
            rest.neg()
        } else {
            let oriented = if rest.leading().is_some_and(|(_, c)| c.is_negative()) {
                rest.neg()
            } else {
                rest
            };
            if oriented.as_constant().is_some() {
                oriented
            } else {
                Poly::var(self.atom(AtomKind::Abs, oriented))
            }
        };
        self.mul_reduced(&out, &rest_abs)
    }

    /// `√a`; the caller has certified `a ≥ 0`. Square factors that can be
    /// seen (rational squares, even powers of variables) are taken out.
    pub fn sqrt(&mut self, a: &RatFun) -> Result<RatFun, TooLarge> {
        if a.is_zero() {
            return Ok(a.clone());
        }
        // √(n/d) = √(n·d) / |d|
        let nd = self.mul_reduced(&a.num, &a.den)?;
        let abs_den = RatFun::poly(self.abs_poly(&a.den)?);
        let content = nd.content();
        let m = nd.monomial_content();
        let rest = nd
            .div_monomial(&m)
            .scale(content.recip().unwrap_or(Coeff::ONE));
        // content = p/q ⇒ √content = √(p·q)/q = k·√f / q with p·q = k²·f.
        let (p, q) = content.parts();
        let pq = Integer::from(&p * &q);
        // Trial division by the odd numbers below 10⁴, each a pass over pq.
        self.charge(5_000 * (u64::from(pq.significant_bits()) / 64 + 1))?;
        let (k, f) = square_part(&pq);
        let mut outside = Poly::constant(Rational::from((k, q)));
        let mut inside = rest.scale(Rational::from(f));
        for &(v, e) in m.factors() {
            let half = e / 2;
            if half > 0 {
                let sv = self.var_sign(v);
                let factor = if half % 2 == 0 || sv.within(SignSet::NONNEG) {
                    Poly::monomial(Monomial::var(v, half), Rational::from(1))
                } else if sv.within(SignSet::NONPOS) {
                    Poly::monomial(Monomial::var(v, half), Rational::from(-1))
                } else {
                    let a = self.atom(AtomKind::Abs, Poly::var(v));
                    Poly::monomial(
                        Monomial::var(v, half - 1).mul(&Monomial::var(a, 1)),
                        Rational::from(1),
                    )
                };
                outside = self.mul_reduced(&outside, &factor)?;
            }
            if e % 2 == 1 {
                inside = inside.mul_monomial(&Monomial::var(v, 1));
            }
        }
        let root = match inside.as_constant() {
            Some(c) if c == 1 => Poly::one(),
            _ => Poly::var(self.atom(AtomKind::Sqrt, inside)),
        };
        let num = self.mul_reduced(&outside, &root)?;
        let num = RatFun::poly(num);
        self.div(&num, &abs_den)
    }

    // ----- signs ------------------------------------------------------------

    /// The signs variable `v` may take.
    pub fn var_sign(&self, v: Var) -> SignSet {
        if let VarKind::Symbol { .. } = self.kind(v) {
            return self.symbol_sign(v);
        }
        if let Some(&(s, used)) = self.atom_signs.borrow().get(&v) {
            self.note_consulted(used);
            return s;
        }
        let outer = self.take_consulted();
        let s = self.atom_sign(v);
        let used = self.take_consulted();
        self.note_consulted(outer.union(used));
        // A sign found short of work may be weaker than the atom's; it must
        // not stand in for the real one once more work is allowed.
        if !self.work_exhausted() {
            self.atom_signs.borrow_mut().insert(v, (s, used));
        }
        s
    }

    fn atom_sign(&self, v: Var) -> SignSet {
        match self.kind(v) {
            VarKind::Symbol { .. } => self.symbol_sign(v),
            VarKind::Sqrt { radicand } => {
                let s = self.sign_poly(radicand);
                if s == SignSet::POS {
                    SignSet::POS
                } else {
                    SignSet::NONNEG
                }
            }
            VarKind::Abs { inner } => {
                if self.sign_poly(inner).may_be_zero() {
                    SignSet::NONNEG
                } else {
                    SignSet::POS
                }
            }
            VarKind::Root { radicand, .. } => {
                if self.sign_poly(radicand) == SignSet::POS {
                    SignSet::POS
                } else {
                    SignSet::NONNEG
                }
            }
            VarKind::Function { func, num, den } => self.function_sign(*func, num, den),
        }
    }

    /// The sign of `f(num/den)`: `exp` is positive, `log x` has the sign of
    /// `x − 1`, and `sin`, `cos` have a sign where the argument's range
    /// (under the ranges of bound variables) lies within a half turn.
    fn function_sign(&self, f: Transcendental, num: &Poly, den: &Poly) -> SignSet {
        match f {
            Transcendental::Exp => SignSet::POS,
            Transcendental::Log => {
                let d = self.sign_poly(den);
                self.sign_poly(&num.sub(den))
                    .mul(d.intersect(SignSet::NONZERO))
            }
            Transcendental::Sin | Transcendental::Cos => {
                let Some(pi) = self.pi else {
                    return SignSet::ALL;
                };
                let Some((lo, hi)) = self.argument_range(num, den) else {
                    return SignSet::ALL;
                };
                let pi = RatFun::poly(Poly::var(pi));
                let scaled = |q: (i32, u32)| RatFun::poly(pi.num.scale(Rational::from(q)));
                // sin ≥ 0 on [0, π], ≤ 0 on [−π, 0]; cos ≥ 0 on [−π/2, π/2],
                // ≤ 0 on [π/2, 3π/2].
                let quadrants = match f {
                    Transcendental::Sin => [((0, 1), (1, 1), 1), ((-1, 1), (0, 1), -1)],
                    _ => [((-1, 2), (1, 2), 1), ((1, 2), (3, 2), -1)],
                };
                for (from, to, sign) in quadrants {
                    let (Ok(above), Ok(below)) =
                        (self.sub(&lo, &scaled(from)), self.sub(&scaled(to), &hi))
                    else {
                        continue;
                    };
                    let (a, b) = (self.sign(&above), self.sign(&below));
                    if a.within(SignSet::NONNEG) && b.within(SignSet::NONNEG) {
                        let strict = a == SignSet::POS && b == SignSet::POS;
                        return match (sign, strict) {
                            (1, true) => SignSet::POS,
                            (1, false) => SignSet::NONNEG,
                            (_, true) => SignSet::NEG,
                            _ => SignSet::NONPOS,
                        };
                    }
                }
                SignSet::ALL
            }
        }
    }

    /// Bounds `lo ≤ num/den ≤ hi` from the ranges of bound variables, when
    /// the argument is affine in at most one of them (otherwise `None`).
    fn argument_range(&self, num: &Poly, den: &Poly) -> Option<(RatFun, RatFun)> {
        let here = RatFun {
            num: num.clone(),
            den: den.clone(),
        };
        let ranged: Vec<Var> = num
            .vars()
            .into_iter()
            .chain(den.vars())
            .filter(|v| self.ranges.contains_key(v))
            .collect();
        match ranged.as_slice() {
            [] => Some((here.clone(), here)),
            [v, ..] if ranged.iter().all(|w| w == v) => {
                let v = *v;
                if den.contains(v) || num.degree_in(v) != 1 {
                    return None;
                }
                let slope = RatFun {
                    num: num.coefficients_in(v)[1].clone(),
                    den: den.clone(),
                };
                let (lo, hi) = &self.ranges[&v];
                let at = |x: &Poly| RatFun {
                    num: num.substitute(v, x),
                    den: den.clone(),
                };
                let s = self.sign(&slope);
                if s.within(SignSet::NONNEG) {
                    Some((at(lo), at(hi)))
                } else if s.within(SignSet::NONPOS) {
                    Some((at(hi), at(lo)))
                } else {
                    None
                }
            }
            _ => None,
        }
    }

    /// The range of a bounded variable: `sin`, `cos` in [−1, 1] (or the
    /// half of it their sign allows), a bound variable in its range.
    fn bounded_range(&self, t: Var) -> Option<(Poly, Poly)> {
        if let Some(r) = self.ranges.get(&t) {
            return Some(r.clone());
        }
        match self.kind(t) {
            VarKind::Function {
                func: Transcendental::Sin | Transcendental::Cos,
                ..
            } => {
                let s = self.var_sign(t);
                let lo = if s.within(SignSet::NONNEG) { 0 } else { -1 };
                let hi = if s.within(SignSet::NONPOS) { 0 } else { 1 };
                Some((
                    Poly::constant(Rational::from(lo)),
                    Poly::constant(Rational::from(hi)),
                ))
            }
            _ => None,
        }
    }

    /// `p = a + b·t` (or `a + b·t²`) for a bounded `t`: an affine function
    /// of `t` (of `t²`) takes its extremes at the ends of the range, so the
    /// signs at both ends decide the sign everywhere between.
    fn bounded_rule(&self, p: &Poly, depth: u32) -> SignSet {
        let mut best = SignSet::ALL;
        for t in p.vars().into_iter().rev() {
            let Some((lo, hi)) = self.bounded_range(t) else {
                continue;
            };
            let cs = p.coefficients_in(t);
            let ends = match cs.len() {
                2 => [p.substitute(t, &lo), p.substitute(t, &hi)],
                3 if cs[1].is_zero() && !self.ranges.contains_key(&t) => {
                    // t² ranges over [0, max(lo², hi²)] = [0, 1] unless the
                    // sign confines t to [0, 0].
                    let top = if lo.is_zero() && hi.is_zero() { 0 } else { 1 };
                    [cs[0].clone(), cs[0].add(&cs[2].scale(Rational::from(top)))]
                }
                _ => continue,
            };
            let a = self.sign_poly_depth(&ends[0], depth + 1);
            let b = self.sign_poly_depth(&ends[1], depth + 1);
            let sign = if a == SignSet::POS && b == SignSet::POS {
                SignSet::POS
            } else if a == SignSet::NEG && b == SignSet::NEG {
                SignSet::NEG
            } else if a.within(SignSet::NONNEG) && b.within(SignSet::NONNEG) {
                SignSet::NONNEG
            } else if a.within(SignSet::NONPOS) && b.within(SignSet::NONPOS) {
                SignSet::NONPOS
            } else {
                SignSet::ALL
            };
            best = best.intersect(sign);
            if is_decided(best) {
                return best;
            }
        }
        best
    }

    fn monomial_sign(&self, m: &Monomial, c: &Coeff) -> SignSet {
        m.factors()
            .iter()
            .fold(SignSet::of_ordering(c.cmp0()), |acc, &(v, e)| {
                acc.mul(self.var_sign(v).pow(e))
            })
    }

    /// The signs a polynomial may take under the assumptions.
    pub fn sign_poly(&self, p: &Poly) -> SignSet {
        self.sign_poly_depth(p, 0)
    }

    fn sign_poly_depth(&self, p: &Poly, depth: u32) -> SignSet {
        if p.is_zero() {
            return SignSet::ZERO;
        }
        // Past the work limit nothing is known: "any sign" is always true.
        // Matching the assumptions costs a normal form of `p` as well.
        let looks = if self.assumptions.is_empty() { 1 } else { 3 };
        if self.charge(looks * p.weight()).is_err() {
            return SignSet::ALL;
        }
        // Only polynomials with roots or absolute values are worth keeping:
        // the rules recurse on them, and every other one is decided fast.
        if !self.has_atom(p) {
            return self.sign_poly_search(p, depth);
        }
        let key = (p.clone(), depth);
        if let Some(&(s, used)) = self.poly_signs.borrow().get(&key) {
            self.note_consulted(used);
            return s;
        }
        let outer = self.take_consulted();
        let s = self.sign_poly_search(p, depth);
        let used = self.take_consulted();
        self.note_consulted(outer.union(used));
        // A sign found with the work limit passed is "unknown" for want of
        // work, not of facts: it is not kept for a later, fresher budget.
        if !self.work_exhausted() {
            self.poly_signs.borrow_mut().insert(key, (s, used));
        }
        s
    }

    fn sign_poly_search(&self, p: &Poly, depth: u32) -> SignSet {
        let mut best = p.terms().fold(SignSet::ZERO, |acc, (m, c)| {
            acc.add(self.monomial_sign(m, c))
        });
        if is_decided(best) {
            return best;
        }
        if let Some(s) = self.assumed_sign(p) {
            best = best.intersect(s);
            if is_decided(best) {
                return best;
            }
        }
        if depth >= SIGN_RULE_DEPTH {
            return best;
        }
        best = best.intersect(self.sqrt_rule(p, depth));
        if is_decided(best) {
            return best;
        }
        best = best.intersect(self.bounded_rule(p, depth));
        if is_decided(best) {
            return best;
        }
        // A monomial factor apart: r − r·s² = r·(1 − s²).
        let m = p.monomial_content();
        if !m.is_one() {
            let rest = p.div_monomial(&m);
            let sign = self
                .monomial_sign(&m, &Coeff::ONE)
                .mul(self.sign_poly_depth(&rest, depth + 1));
            best = best.intersect(sign);
            if is_decided(best) {
                return best;
            }
        }
        // Take out the terms of definite sign and try the rest on its own:
        // Δt·(…) > 0 plus (√R − b) ≥ 0 is positive although neither rule
        // sees it for the whole sum.
        for wanted in [SignSet::NONNEG, SignSet::NONPOS] {
            let mut definite = Poly::zero();
            let mut rest = Poly::zero();
            for (m, c) in p.terms() {
                // Terms with a square root stay with the rest, where the
                // square-root rule can weigh them against the others.
                let has_root = m
                    .factors()
                    .iter()
                    .any(|(v, _)| matches!(self.kind(*v), VarKind::Sqrt { .. }));
                let target = if !has_root && self.monomial_sign(m, c).within(wanted) {
                    &mut definite
                } else {
                    &mut rest
                };
                target.add_term(m.clone(), c.clone());
            }
            if definite.is_zero() || rest.is_zero() {
                continue;
            }
            let d = self.sign_poly_depth(&definite, depth + 1);
            let r = self.sign_poly_depth(&rest, depth + 1);
            best = best.intersect(d.add(r));
            if is_decided(best) {
                return best;
            }
        }
        best
    }

    fn assumed_sign(&self, p: &Poly) -> Option<SignSet> {
        let (q, flip) = normal_form(p)?;
        if let Some((_, s)) = self.assumptions.iter().find(|(a, _)| *a == q) {
            return Some(if flip { s.neg() } else { *s });
        }
        // p = c·a + d for an assumed a and constants c, d: `π > 3` gives
        // π − 2 > 0 and 6 − 2π < 0.
        let (p_terms, p_constant) = split_constant(p);
        let (lead, lead_c) = p_terms.leading()?;
        let mut best: Option<SignSet> = None;
        for (a, s) in &self.assumptions {
            let (a_terms, a_constant) = split_constant(a);
            let Some((a_lead, a_lead_c)) = a_terms.leading() else {
                continue;
            };
            if a_lead != lead {
                continue;
            }
            let Some(c) = lead_c.div(a_lead_c) else {
                continue;
            };
            if a_terms.scale(c.clone()) != p_terms {
                continue;
            }
            let d = p_constant.sub(&c.mul(&a_constant));
            let sign = SignSet::of_ordering(c.cmp0())
                .mul(*s)
                .add(SignSet::of_ordering(d.cmp0()));
            best = Some(best.map_or(sign, |b| b.intersect(sign)));
        }
        best
    }

    /// `a + b·√R`: the sign follows from the signs of `a` and `b`, or, when
    /// they differ, from the sign of `b²R − a²`.
    fn sqrt_rule(&self, p: &Poly, depth: u32) -> SignSet {
        let mut best = SignSet::ALL;
        for s in p.vars().into_iter().rev() {
            let VarKind::Sqrt { radicand } = self.kind(s) else {
                continue;
            };
            let cs = p.coefficients_in(s);
            if cs.len() != 2 {
                continue;
            }
            let (a, b) = (&cs[0], &cs[1]);
            let sa = self.sign_poly_depth(a, depth + 1);
            let sbs = self.sign_poly_depth(b, depth + 1).mul(self.var_sign(s));
            let simple = sa.add(sbs);
            best = best.intersect(simple);
            if is_decided(best) {
                return best;
            }
            let Ok(b2r) = self
                .mul_reduced(b, b)
                .and_then(|b2| self.mul_reduced(&b2, radicand))
            else {
                continue;
            };
            let Ok(a2) = self.mul_reduced(a, a) else {
                continue;
            };
            let t = self.sign_poly_depth(&b2r.sub(&a2), depth + 1);
            let from_squares = if sa.within(SignSet::NONPOS) && sbs.within(SignSet::NONNEG) {
                t
            } else if sa.within(SignSet::NONNEG) && sbs.within(SignSet::NONPOS) {
                t.neg()
            } else {
                SignSet::ALL
            };
            best = best.intersect(from_squares);
            if is_decided(best) {
                return best;
            }
        }
        best
    }

    /// The signs a rational function may take.
    pub fn sign(&self, r: &RatFun) -> SignSet {
        let d = self.sign_poly(&r.den);
        self.sign_poly(&r.num).mul(d.intersect(SignSet::NONZERO))
    }
}

fn is_decided(s: SignSet) -> bool {
    matches!(
        s,
        SignSet::POS | SignSet::NEG | SignSet::ZERO | SignSet::EMPTY
    )
}

/// `p` without its constant term, and that term.
fn split_constant(p: &Poly) -> (Poly, Coeff) {
    let mut rest = Poly::zero();
    let mut constant = Coeff::ZERO;
    for (m, c) in p.terms() {
        if m.is_one() {
            constant = c.clone();
        } else {
            rest.add_term(m.clone(), c.clone());
        }
    }
    (rest, constant)
}

/// `p` scaled to coprime integer coefficients with a positive leading
/// coefficient, and whether that flipped its sign.
fn normal_form(p: &Poly) -> Option<(Poly, bool)> {
    let (_, lead) = p.leading()?;
    let flip = lead.is_negative();
    let mut c = p.content();
    if flip {
        c = c.neg();
    }
    Some((p.scale(c.recip()?), flip))
}

fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Split `n > 0` as `k^e · f` with the e-th powers of primes below 10⁴
/// taken out of `f`, and `f` itself when it is a perfect e-th power.
fn power_part(n: &Integer, e: u32) -> (Integer, Integer) {
    let mut k = Integer::from(1);
    let mut f = Integer::from(1);
    let mut rest = n.clone().abs();
    let mut p = 2u32;
    while p < 10_000 && rest > 1 {
        let mut count = 0u32;
        while rest.is_divisible_u(p) {
            rest /= p;
            count += 1;
        }
        k *= Integer::from(p).pow(count / e);
        f *= Integer::from(p).pow(count % e);
        p += if p == 2 { 1 } else { 2 };
    }
    let (root, remainder) = rest.clone().root_rem(Integer::new(), e);
    if remainder == 0 {
        k *= root;
    } else {
        f *= rest;
    }
    (k, f)
}

/// Split `n > 0` as `k² · f` with small prime squares taken out of `f`
/// (trial division up to 10⁴, then a perfect-square test of the rest).
fn square_part(n: &Integer) -> (Integer, Integer) {
    let mut k = Integer::from(1);
    let mut f = Integer::from(1);
    let mut rest = n.clone().abs();
    let mut p = 2u32;
    while p < 10_000 && rest > 1 {
        let pp = Integer::from(p) * p;
        while rest.is_divisible_u(p) {
            if rest.is_divisible(&pp) {
                rest /= &pp;
                k *= p;
            } else {
                rest /= p;
                f *= p;
            }
        }
        p += if p == 2 { 1 } else { 2 };
    }
    if rest.is_perfect_square() {
        k *= rest.sqrt();
    } else {
        f *= rest;
    }
    (k, f)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> RatFun {
        RatFun::constant(Rational::from(n))
    }

    #[test]
    fn sign_reads_are_recorded_through_cached_atoms() {
        let mut cx = Context::new();
        let x = cx.add_symbol("x", SignSet::POS);
        let y = cx.add_symbol("y", SignSet::POS);
        let z = cx.add_symbol("z", SignSet::ALL);
        let sum = cx.add(&RatFun::poly(Poly::var(x)), &q(1)).unwrap();
        let root = cx.sqrt(&sum).unwrap();
        cx.take_consulted();
        // √(x + 1) · y: the atom's sign is computed from x's.
        let p = cx.mul(&root, &RatFun::poly(Poly::var(y))).unwrap();
        assert_eq!(cx.sign(&p), SignSet::POS);
        let first = cx.take_consulted();
        assert!(first.contains(x) && first.contains(y) && !first.contains(z));
        // Asked again, the atom's sign comes from the cache: x still counts.
        assert_eq!(cx.sign(&root), SignSet::POS);
        let again = cx.take_consulted();
        assert!(again.contains(x) && !again.contains(y));
        // Describing a sign is not using it.
        cx.declared_sign(z);
        assert_eq!(cx.take_consulted(), Consulted::NONE);
    }

    #[test]
    fn square_root_atom_reduces() {
        let mut cx = Context::new();
        let x = cx.add_symbol("x", SignSet::POS);
        let one_plus_x = cx.add(&RatFun::poly(Poly::var(x)), &q(1)).unwrap();
        let s = cx.sqrt(&one_plus_x).unwrap();
        let s2 = cx.mul(&s, &s).unwrap();
        assert!(cx.equal(&s2, &one_plus_x).unwrap());
        assert_eq!(cx.sign(&s), SignSet::POS);
    }

    #[test]
    fn sqrt_takes_out_squares() {
        let mut cx = Context::new();
        let x = cx.add_symbol("x", SignSet::POS);
        let y = cx.add_symbol("y", SignSet::ALL);
        // √(4x²) = 2x for x > 0
        let x2 = cx.pow(&RatFun::poly(Poly::var(x)), 2).unwrap();
        let r = cx.sqrt(&cx.mul(&q(4), &x2).unwrap()).unwrap();
        assert_eq!(r, RatFun::poly(Poly::var(x).scale(Rational::from(2))));
        // √(y²) = |y|
        let y2 = cx.pow(&RatFun::poly(Poly::var(y)), 2).unwrap();
        let r = cx.sqrt(&y2).unwrap();
        let a = cx.abs(&RatFun::poly(Poly::var(y))).unwrap();
        assert!(cx.equal(&r, &a).unwrap());
        // √(1/x) · √x = 1
        let inv = cx.inv(&RatFun::poly(Poly::var(x))).unwrap();
        let r1 = cx.sqrt(&inv).unwrap();
        let r2 = cx.sqrt(&RatFun::poly(Poly::var(x))).unwrap();
        let p = cx.mul(&r1, &r2).unwrap();
        assert!(cx.equal(&p, &q(1)).unwrap());
    }

    #[test]
    fn abs_takes_out_certified_factors() {
        let mut cx = Context::new();
        let t = cx.add_symbol("t", SignSet::POS);
        let d = cx.add_symbol("d", SignSet::NONZERO);
        let e = RatFun::poly(Poly::var(t).mul(&Poly::var(d)).neg());
        let a = cx.abs(&e).unwrap();
        let expected = cx
            .mul(
                &RatFun::poly(Poly::var(t)),
                &cx.clone().abs(&RatFun::poly(Poly::var(d))).unwrap(),
            )
            .unwrap();
        assert!(cx.equal(&a, &expected).unwrap());
        assert_eq!(cx.sign(&a), SignSet::POS);
    }

    #[test]
    fn sign_of_root_minus_half_b() {
        // √(b² + c) − b ≥ 0 for b ≥ 0, c > 0: decided by squaring.
        let mut cx = Context::new();
        let b = cx.add_symbol("b", SignSet::NONNEG);
        let c = cx.add_symbol("c", SignSet::POS);
        let bp = RatFun::poly(Poly::var(b));
        let radicand = cx
            .add(&cx.mul(&bp, &bp).unwrap(), &RatFun::poly(Poly::var(c)))
            .unwrap();
        let root = cx.sqrt(&radicand).unwrap();
        let diff = cx.sub(&root, &bp).unwrap();
        assert_eq!(cx.sign(&diff), SignSet::POS);
        let diff = cx.sub(&bp, &root).unwrap();
        assert_eq!(cx.sign(&diff), SignSet::NEG);
        // Without c > 0 the difference may vanish.
        cx.set_symbol_sign(c, SignSet::NONNEG);
        assert_eq!(cx.sign(&cx.sub(&root, &bp).unwrap()), SignSet::NONNEG);
    }

    #[test]
    fn rational_square_parts() {
        assert_eq!(
            square_part(&Integer::from(72)),
            (Integer::from(6), Integer::from(2))
        );
        assert_eq!(
            square_part(&Integer::from(1)),
            (Integer::from(1), Integer::from(1))
        );
        let big = Integer::from(1_000_003u32) * 1_000_003u32 * 5u32;
        assert_eq!(
            square_part(&big),
            (Integer::from(1_000_003u32), Integer::from(5))
        );
    }
}
