//! The one implementation of the bound (1.9), generic over [`Arith`].
//!
//! With the shared factor k = AB/(σν), the time scales are b = k·C·η·H and
//! c = k·ρ·H³, and Δt = b/2 + √(b²/4 + c). For arithmetics that track
//! exponents, every input is split into a mantissa in [1, 2) and a power of
//! two; the mantissas of b and c are formed from mantissas only (each ratio
//! stays within (2⁻¹, 2⁶)) by [`Arith::set_ratio`], and the exponents,
//! those of k shared by both, are summed as integers. A common scale 2ˢ, chosen from the
//! exponents of b/2 and √c, brings the larger of the two near 1 before the
//! square root, and the result is rescaled once at the end. So no
//! intermediate overflows or underflows (b² and H³ never exist unscaled),
//! the factor 2 is never lost when b² is negligible, and the only
//! underflow or overflow is the final, correctly placed one of Δt itself.
//! Without exponent tracking the same code is the note's formula as written,
//! evaluated left to right: ½·(ABCηH/(σν)) + √((½·ABCηH/(σν))² + ABρH³/(σν)).
//!
//! The inputs are binary64 [`Params`], or [`TypedParams`] whose exact
//! mantissas each arithmetic reads at its own precision
//! ([`Arith::set_mantissa`]) with the exponents as integers, so a typed
//! `1e-400` is as good an input as any other.

use super::arith::{split_f64, Arith};
use super::params::{ParamName, Params};
use super::typed::TypedParams;

/// The inputs of one evaluation.
#[derive(Clone, Copy)]
enum Inputs<'a> {
    Binary64(&'a Params),
    Typed(&'a TypedParams),
}

impl Inputs<'_> {
    fn has_no_limit(self) -> bool {
        match self {
            Inputs::Binary64(p) => p.has_no_limit(),
            Inputs::Typed(p) => p.has_no_limit(),
        }
    }
}

/// The outcome of evaluating (1.9).
#[derive(Clone, Debug, PartialEq)]
pub enum Bound<T> {
    /// A finite limit Δt < `dt`, with the time scales behind it.
    Limited(Limit<T>),
    /// σν = 0: no surface-tension limit on the time step at all.
    NoLimit,
}

impl<T> Bound<T> {
    /// The limit, if there is one.
    pub fn limit(&self) -> Option<&Limit<T>> {
        match self {
            Bound::Limited(limit) => Some(limit),
            Bound::NoLimit => None,
        }
    }

    /// Applies `f` to every number in the result.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Bound<U> {
        match self {
            Bound::Limited(l) => Bound::Limited(Limit {
                dt: f(l.dt),
                b: f(l.b),
                c: f(l.c),
                z: f(l.z),
            }),
            Bound::NoLimit => Bound::NoLimit,
        }
    }
}

/// A finite bound with the two time scales of (1.8) and the regime number.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit<T> {
    /// The largest stable time step: b/2 + √(b²/4 + c).
    pub dt: T,
    /// The viscous time scale b = ABCηH/(σν) (a time).
    pub b: T,
    /// The capillary scale c = ABρH³/(σν) (a time squared).
    pub c: T,
    /// The regime number Z = b/(2√c): Δt/√c = Z + √(Z² + 1).
    pub z: T,
}

/// Which side of the family Δt/√c = Z + √(Z² + 1) a parameter set lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// Z < 0.1: surface tension dominates, Δt ≈ √c ∝ H^{3/2}.
    Capillary,
    /// 0.1 ≤ Z ≤ 10: both terms matter.
    Mixed,
    /// Z > 10: viscosity dominates, Δt ≈ b ∝ H.
    Viscous,
}

impl Regime {
    /// Classifies a regime number Z.
    pub fn from_z(z: f64) -> Regime {
        if z < 0.1 {
            Regime::Capillary
        } else if z > 10.0 {
            Regime::Viscous
        } else {
            Regime::Mixed
        }
    }

    /// Lower-case name: `capillary`, `mixed`, `viscous`.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Capillary => "capillary",
            Regime::Mixed => "mixed",
            Regime::Viscous => "viscous",
        }
    }
}

/// Reusable storage for evaluating the bound many times in one arithmetic
/// without allocating (what matters for MPFR).
#[derive(Clone, Debug)]
pub struct Workspace<T> {
    /// After `evaluate_scaled`: b/2 · 2⁻ˢ.
    half_b: T,
    /// After `evaluate_scaled`: c · 2⁻²ˢ.
    c: T,
    /// After `evaluate_scaled`: Δt · 2⁻ˢ.
    dt: T,
    /// One typed input at a time.
    input: T,
}

impl<T: Arith> Workspace<T> {
    /// Allocates the workspace once.
    pub fn new(precision: T::Precision) -> Workspace<T> {
        Workspace {
            half_b: T::zero(precision),
            c: T::zero(precision),
            dt: T::zero(precision),
            input: T::zero(precision),
        }
    }

    /// Evaluates Δt only (the batch kernel), or `None` when σν = 0.
    #[inline(always)]
    pub fn dt(&mut self, params: &Params) -> Option<T> {
        self.dt_of(Inputs::Binary64(params))
    }

    /// Δt at typed inputs, read at the arithmetic's own precision, or
    /// `None` when σν = 0.
    pub fn dt_typed(&mut self, params: &TypedParams) -> Option<T> {
        self.dt_of(Inputs::Typed(params))
    }

    /// Δt, b, c and Z at typed inputs, read at the arithmetic's own
    /// precision.
    pub fn bound_typed(&mut self, params: &TypedParams) -> Bound<T> {
        self.bound_of(Inputs::Typed(params))
    }

    #[inline(always)]
    fn dt_of(&mut self, params: Inputs<'_>) -> Option<T> {
        let s = self.evaluate_scaled(params)?;
        let mut dt = self.dt.clone();
        dt.mul_pow2(s);
        Some(dt)
    }

    /// Evaluates Δt into `out` without allocating; returns false when σν = 0
    /// (and leaves `out` unchanged).
    #[inline(always)]
    pub fn dt_into(&mut self, params: &Params, out: &mut T) -> bool {
        match self.evaluate_scaled(Inputs::Binary64(params)) {
            Some(s) => {
                out.set(&self.dt);
                out.mul_pow2(s);
                true
            }
            None => false,
        }
    }

    /// Evaluates Δt together with b, c and Z.
    pub fn bound(&mut self, params: &Params) -> Bound<T> {
        self.bound_of(Inputs::Binary64(params))
    }

    fn bound_of(&mut self, params: Inputs<'_>) -> Bound<T> {
        let Some(s) = self.evaluate_scaled(params) else {
            return Bound::NoLimit;
        };
        let mut dt = self.dt.clone();
        dt.mul_pow2(s);
        // b, c and Z from their own mantissas and exponents: in the common
        // scaling of Δt the smaller time scale may have underflowed, although
        // it is representable on its own.
        let (e_half_b, e_c) = self.mantissas(params);
        let mut b = self.half_b.clone();
        b.mul_pow2(e_half_b + 1);
        let mut c = self.c.clone();
        c.mul_pow2(e_c);
        // Z = (b/2)/√c: an even exponent for c keeps the root exact in scale.
        let (mut root, e_root) = if e_c.rem_euclid(2) == 0 {
            (self.c.clone(), e_c / 2)
        } else {
            let mut twice = self.c.clone();
            twice.mul_pow2(1);
            (twice, (e_c - 1) / 2)
        };
        root.sqrt();
        let mut z = self.half_b.clone();
        z.div(&root);
        z.mul_pow2(e_half_b - e_root);
        Bound::Limited(Limit { dt, b, c, z })
    }

    /// Leaves the mantissas of b/2 and c in the workspace and returns their
    /// exponents (0 for arithmetics that do not track them).
    #[inline(always)]
    fn mantissas(&mut self, p: Inputs<'_>) -> (i64, i64) {
        match p {
            Inputs::Binary64(p) => self.binary64_mantissas(p),
            Inputs::Typed(p) => self.typed_mantissas(p),
        }
    }

    /// [`Workspace::mantissas`] for typed inputs: the same products, of the
    /// mantissas as the arithmetic reads them, in the same order.
    fn typed_mantissas(&mut self, p: &TypedParams) -> (i64, i64) {
        let Workspace {
            half_b, c, input, ..
        } = self;
        // Sets `x` to a positive input's mantissa (its binary64 without
        // exponent tracking) and returns the exponent.
        let read = |x: &mut T, name: ParamName| -> i64 {
            let input = p.input(name);
            match (&input.split, T::TRACKS_EXPONENTS) {
                (Some(split), true) => {
                    x.set_mantissa(&split.mantissa);
                    split.exponent
                }
                _ => {
                    x.set_f64(input.decimal.to_f64());
                    0
                }
            }
        };
        let times = |x: &mut T, input: &mut T, name| {
            let e = read(input, name);
            x.mul(input);
            e
        };
        let over = |x: &mut T, input: &mut T, name| {
            let e = read(input, name);
            x.div(input);
            e
        };
        // ν ∈ {1, 2} here: mantissa 1, exponent 0 or 1.
        let (nu, enu) = if T::TRACKS_EXPONENTS {
            (1.0, i64::from(p.nu() == 2))
        } else {
            (f64::from(p.nu()), 0)
        };
        let eta_zero = p.get(ParamName::Eta).is_zero();

        let ea = read(c, ParamName::A);
        let eb = times(c, input, ParamName::B);
        if eta_zero {
            half_b.set_f64(0.0);
        } else {
            half_b.set(c);
        }
        let erho = times(c, input, ParamName::Rho);
        let mut eh = 0;
        for _ in 0..3 {
            eh = times(c, input, ParamName::H);
        }
        let esigma = over(c, input, ParamName::Sigma);
        if nu != 1.0 {
            c.div_f64(nu);
        }
        let e_shared = ea + eb - esigma - enu;
        let e_c = e_shared + erho + 3 * eh;
        if eta_zero {
            return (e_c.div_euclid(2) - 1000, e_c);
        }
        let ec = times(half_b, input, ParamName::C);
        let eeta = times(half_b, input, ParamName::Eta);
        times(half_b, input, ParamName::H);
        over(half_b, input, ParamName::Sigma);
        if nu != 1.0 {
            half_b.div_f64(nu);
        }
        (e_shared + ec + eeta + eh - 1, e_c)
    }

    #[inline(always)]
    fn binary64_mantissas(&mut self, p: &Params) -> (i64, i64) {
        let split = |x: f64| {
            if T::TRACKS_EXPONENTS {
                split_f64(x)
            } else {
                (x, 0)
            }
        };
        let (a, ea) = split(p.a());
        let (b, eb) = split(p.b());
        let (cc, ec) = split(p.c());
        let (h, eh) = split(p.h());
        let (sigma, esigma) = split(p.sigma());
        // ν ∈ {1, 2} here: mantissa 1, exponent 0 or 1.
        let (nu, enu) = if T::TRACKS_EXPONENTS {
            (1.0, i64::from(p.nu() == 2))
        } else {
            (f64::from(p.nu()), 0)
        };
        let (eta, eeta) = split(p.eta());
        let (rho, erho) = split(p.rho());

        // b = AB·CηH/(σν) and c = AB·ρH³/(σν) share the factor AB/(σν);
        // their mantissas are formed from mantissas only and the powers of
        // two of the shared factor enter both exponents.
        let divisor = sigma * nu;
        let e_shared = ea + eb - esigma - enu;
        if eta == 0.0 {
            self.half_b.set_f64(0.0);
        } else {
            self.half_b.set_ratio(&[a, b, cc, eta, h], divisor);
        }
        self.c.set_ratio(&[a, b, rho, h, h, h], divisor);
        let e_c = e_shared + erho + 3 * eh;
        // Without viscosity b is zero and its exponent must not steer s.
        let e_half_b = if p.eta() == 0.0 {
            e_c.div_euclid(2) - 1000
        } else {
            e_shared + ec + eeta + eh - 1
        };

        (e_half_b, e_c)
    }

    /// The heart of the matter: leaves Δt·2⁻ˢ, (b/2)·2⁻ˢ and c·2⁻²ˢ in the
    /// workspace and returns s, or `None` when σν = 0.
    #[inline(always)]
    fn evaluate_scaled(&mut self, p: Inputs<'_>) -> Option<i64> {
        if p.has_no_limit() {
            return None;
        }
        let (e_half_b, e_c) = self.mantissas(p);
        let s = if T::TRACKS_EXPONENTS {
            e_half_b.max(e_c.div_euclid(2))
        } else {
            0
        };
        // The smaller of the two may underflow here: it is then below
        // 2⁻¹⁰²² relative to the larger and cannot affect Δt.
        self.half_b.mul_pow2(e_half_b - s);
        self.c.mul_pow2(e_c - 2 * s);

        // Δt·2⁻ˢ = b'/2 + √((b'/2)² + c'): no cancellation, all terms ≥ 0.
        self.dt.set(&self.half_b);
        self.dt.square();
        self.dt.add(&self.c);
        self.dt.sqrt();
        self.dt.add(&self.half_b);
        Some(s)
    }
}

/// Evaluates (1.9) once in arithmetic `T` (allocating a fresh workspace;
/// use [`Workspace`] in loops).
pub fn bound<T: Arith>(params: &Params, precision: T::Precision) -> Bound<T> {
    Workspace::<T>::new(precision).bound(params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::{Decimal, DoubleDouble, Interval, Mpfr, Precision, Sampler};
    use rug::Float;

    fn typed_of(p: &Params) -> TypedParams {
        TypedParams::new(ParamName::ALL.map(|n| Decimal::binary64(p.get(n)))).expect("valid")
    }

    /// Typed inputs that are binary64 numbers go through the same
    /// operations as the binary64 inputs: bit for bit the same in MPFR
    /// (which reads both exactly from 53 bits on), within the dd bound in
    /// double-double (dd × dd products instead of dd × f64).
    #[test]
    fn typed_binary64_inputs_give_the_binary64_results() {
        let points: Vec<Params> = Sampler::new(5).take(400).collect();
        let p = Precision::new(113).expect("in range");
        let mut mpfr = Workspace::<Mpfr>::new(p);
        let mut interval = Workspace::<Interval>::new(p);
        let mut dd = Workspace::<DoubleDouble>::new(());
        let mut reference = Workspace::<Mpfr>::new(Precision::new(1024).expect("in range"));
        for params in &points {
            let typed = typed_of(params);
            assert_eq!(mpfr.bound(params), mpfr.bound_typed(&typed), "{params:?}");
            assert_eq!(interval.dt(params), interval.dt_typed(&typed), "{params:?}");
            let exact = reference.dt(params).expect("σν > 0");
            let got = dd.dt_typed(&typed).expect("σν > 0");
            if got.hi.is_finite() && got.hi.abs() > 2f64.powi(-960) && got.hi < 2f64.powi(1000) {
                let sum = Float::with_val(2200, got.hi) + got.lo;
                let err = Float::with_val(2200, &sum - exact.as_float()).abs() / exact.as_float();
                assert!(err.to_f64() < 2f64.powi(-96), "{params:?}");
            }
        }
    }

    /// An interval at typed decimals encloses the bound at the decimals.
    #[test]
    fn typed_intervals_enclose_the_decimal_bound() {
        let texts = ["0.1", "0.3", "0.7", "1e-400", "1e-350", "2", "0.1", "0.9"];
        let typed =
            TypedParams::new(texts.map(|t| Decimal::parse(t).expect("a number"))).expect("valid");
        let mut narrow = Workspace::<Interval>::new(Precision::new(64).expect("in range"));
        let mut wide = Workspace::<Mpfr>::new(Precision::new(4000).expect("in range"));
        let enclosure = narrow.dt_typed(&typed).expect("σν > 0");
        let exact = wide.dt_typed(&typed).expect("σν > 0");
        let (lo, hi) = enclosure.floats();
        assert!(*lo <= *exact.as_float() && *exact.as_float() <= *hi);
        // The binary64 inputs would have been zero: no limit at all.
        assert_eq!(typed.get(ParamName::Sigma).to_f64(), 0.0);
        assert!(!typed.has_no_limit());
    }
}
