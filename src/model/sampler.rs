//! Numbers of one analysed scheme away from its `at` point: the spectral
//! radius of `G`, the certified bound, the derivation's result and
//! `Z = b/(2√c)` at other parameter values (other fluids, other
//! viscosities), for the report's stability figures.
//!
//! The exact objects are the analysis's own (`G`, the bound `β` and the
//! result lowered into one context); only their evaluation is numeric, in
//! MPFR at [`SAMPLE_PRECISION`] bits, and nothing here decides a verdict.

use super::numeric::{NumMatrix, Point};
use crate::algebra::context::{Context, RatFun};
use crate::algebra::poly::Var;
use crate::model::matrix::Matrix;
use rug::{Float, Rational};
use std::collections::HashMap;

/// Working precision of the samples, in bits.
pub const SAMPLE_PRECISION: u32 = 128;

/// A scheme's exact `G`, bound and result, ready to be evaluated.
#[derive(Clone)]
pub struct Sampler {
    cx: Context,
    vars: HashMap<String, Var>,
    g: Matrix,
    bound_var: Var,
    bound: RatFun,
    result: Option<RatFun>,
    /// `(α, r)` with `Z = α/√r` when the result reads `α + √(α² + r)`.
    z: Option<(RatFun, RatFun)>,
    /// The `at` point, exact (with a stencil's binding mode value).
    base: Vec<(Var, Rational)>,
}

impl std::fmt::Debug for Sampler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sampler")
            .field("symbols", &self.base.len())
            .finish_non_exhaustive()
    }
}

/// The numbers at one parameter point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The certified stability bound there.
    pub bound: f64,
    /// The derivation's result there, when it has one.
    pub result: Option<f64>,
    /// `Z` there, when the result has the shape `α + √(α² + r)`.
    pub z: Option<f64>,
}

impl Sampler {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        cx: Context,
        vars: HashMap<String, Var>,
        g: Matrix,
        bound_var: Var,
        bound: RatFun,
        result: Option<RatFun>,
        z: Option<(RatFun, RatFun)>,
        base: Vec<(Var, Rational)>,
    ) -> Sampler {
        Sampler {
            cx,
            vars,
            g,
            bound_var,
            bound,
            result,
            z,
            base,
        }
    }

    /// Whether the scheme's `at` point gives `name` a value.
    pub fn has_value(&self, name: &str) -> bool {
        self.vars
            .get(name)
            .is_some_and(|v| self.base.iter().any(|(w, _)| w == v))
    }

    /// The `at` point's value of `name`.
    pub fn value(&self, name: &str) -> Option<f64> {
        let v = self.vars.get(name)?;
        self.base
            .iter()
            .find(|(w, _)| w == v)
            .map(|(_, q)| q.to_f64())
    }

    /// The `at` point with `overrides` (symbol name → finite value); `None`
    /// when a name is no symbol of the scheme or a value is not finite.
    fn point(&self, overrides: &[(&str, f64)]) -> Option<Point> {
        let mut p = Point::new(SAMPLE_PRECISION, &self.base);
        for (name, value) in overrides {
            let v = *self.vars.get(*name)?;
            let q = Rational::from_f64(*value)?;
            p.values.insert(v, Float::with_val(SAMPLE_PRECISION, &q));
        }
        Some(p)
    }

    /// Bound, result and `Z` at the `at` point changed by `overrides`.
    pub fn sample(&self, overrides: &[(&str, f64)]) -> Option<Sample> {
        let p = self.point(overrides)?;
        let bound = p.ratfun(&self.cx, &self.bound)?.to_f64();
        let result = self
            .result
            .as_ref()
            .and_then(|r| p.ratfun(&self.cx, r))
            .map(|f| f.to_f64());
        let z = self.z.as_ref().and_then(|(a, r)| {
            let a = p.ratfun(&self.cx, a)?;
            let r = p.ratfun(&self.cx, r)?;
            (r > 0).then(|| (a / r.sqrt()).to_f64())
        });
        Some(Sample { bound, result, z })
    }

    /// The spectral radius of `G` at the changed point with the bounded
    /// variable at `step`.
    pub fn spectral_radius(&self, overrides: &[(&str, f64)], step: f64) -> Option<f64> {
        let mut p = self.point(overrides)?;
        let q = Rational::from_f64(step)?;
        p.values
            .insert(self.bound_var, Float::with_val(SAMPLE_PRECISION, &q));
        NumMatrix::eval(&self.cx, &self.g, &p)?
            .spectral_radius()
            .map(|f| f.to_f64())
    }
}
