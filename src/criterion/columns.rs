//! Parameter sets stored column by column (structure of arrays), the layout
//! the batch kernels vectorise over, and the split of one point into the
//! mantissas and exponents those kernels compute with.
//!
//! [`split_lane`] is branch-free bit manipulation that the compiler turns
//! into vector instructions; it is exact, and tested against the scalar
//! split of the generic algorithm.

#[cfg(test)]
use super::arith::split_f64;
use super::params::{Params, RawParams};
use std::ops::Range;

/// Many parameter sets, one vector per parameter (ν as a binary64).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamColumns {
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    h: Vec<f64>,
    sigma: Vec<f64>,
    nu: Vec<f64>,
    eta: Vec<f64>,
    rho: Vec<f64>,
}

impl ParamColumns {
    /// The columns of `params`, in order.
    pub fn new(params: &[Params]) -> ParamColumns {
        let column = |f: fn(&Params) -> f64| params.iter().map(f).collect();
        ParamColumns {
            a: column(Params::a),
            b: column(Params::b),
            c: column(Params::c),
            h: column(Params::h),
            sigma: column(Params::sigma),
            nu: column(|p| f64::from(p.nu())),
            eta: column(Params::eta),
            rho: column(Params::rho),
        }
    }

    /// Columns copied as they are, `[A, B, C, H, σ, ν, η, ρ]`, all of one
    /// length, when every row is a valid parameter set with a limit
    /// (σν > 0): what [`Params::new`] accepts, checked column by column.
    /// `None` otherwise (then build the rows one by one).
    // `&` rather than `&&` or `contains`: no short cut, so the loops vectorise.
    #[allow(clippy::manual_range_contains)]
    pub fn from_columns(columns: [&[f64]; 8]) -> Option<ParamColumns> {
        let n = columns[0].len();
        if columns.iter().any(|c| c.len() != n) {
            return None;
        }
        // Folds without short cuts, so that the loops vectorise.
        let positive = |c: &[f64]| {
            c.iter()
                .fold(true, |ok, &x| ok & (x > 0.0) & (x <= f64::MAX))
        };
        let nonnegative = |c: &[f64]| {
            c.iter()
                .fold(true, |ok, &x| ok & (x >= 0.0) & (x <= f64::MAX))
        };
        let [a, b, c, h, sigma, nu, eta, rho] = columns;
        let ok = positive(a)
            && positive(b)
            && positive(c)
            && positive(h)
            && positive(sigma)
            && nu
                .iter()
                .fold(true, |ok, &x| ok & ((x == 1.0) | (x == 2.0)))
            && nonnegative(eta)
            && positive(rho);
        ok.then(|| ParamColumns {
            a: a.to_vec(),
            b: b.to_vec(),
            c: c.to_vec(),
            h: h.to_vec(),
            sigma: sigma.to_vec(),
            nu: nu.to_vec(),
            eta: eta.to_vec(),
            rho: rho.to_vec(),
        })
    }

    /// The number of parameter sets.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    /// All of them, as the slice the kernels take.
    pub fn all(&self) -> ParamSlice<'_> {
        self.range(0..self.len())
    }

    /// The points in `range`.
    ///
    /// # Panics
    /// If `range` is out of bounds.
    pub fn range(&self, range: Range<usize>) -> ParamSlice<'_> {
        ParamSlice {
            a: &self.a[range.clone()],
            b: &self.b[range.clone()],
            c: &self.c[range.clone()],
            h: &self.h[range.clone()],
            sigma: &self.sigma[range.clone()],
            nu: &self.nu[range.clone()],
            eta: &self.eta[range.clone()],
            rho: &self.rho[range],
        }
    }
}

/// A borrowed run of parameter sets in columns, all of one length. Only
/// [`ParamColumns`] (and, for one point, the crate) creates them, so every
/// entry is a validated parameter.
#[derive(Clone, Copy, Debug)]
pub struct ParamSlice<'a> {
    pub(crate) a: &'a [f64],
    pub(crate) b: &'a [f64],
    pub(crate) c: &'a [f64],
    pub(crate) h: &'a [f64],
    pub(crate) sigma: &'a [f64],
    pub(crate) nu: &'a [f64],
    pub(crate) eta: &'a [f64],
    pub(crate) rho: &'a [f64],
}

impl<'a> ParamSlice<'a> {
    /// Columns the caller has validated (every entry would pass
    /// [`Params::new`]), all of one length, in the order of
    /// [`ParamName::ALL`](super::ParamName::ALL).
    pub(crate) fn from_validated(columns: [&'a [f64]; 8]) -> ParamSlice<'a> {
        let [a, b, c, h, sigma, nu, eta, rho] = columns;
        debug_assert!(columns.iter().all(|col| col.len() == a.len()));
        ParamSlice {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        }
    }

    /// The first `n` points, every column cut to exactly `n` so that the
    /// compiler can drop the bounds checks of a loop over `0..n`.
    #[inline(always)]
    pub(crate) fn truncated(&self, n: usize) -> ParamSlice<'a> {
        ParamSlice {
            a: &self.a[..n],
            b: &self.b[..n],
            c: &self.c[..n],
            h: &self.h[..n],
            sigma: &self.sigma[..n],
            nu: &self.nu[..n],
            eta: &self.eta[..n],
            rho: &self.rho[..n],
        }
    }

    /// The number of parameter sets.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    /// The `i`-th parameter set.
    ///
    /// # Panics
    /// If `i` is out of bounds.
    pub fn get(&self, i: usize) -> Params {
        Params::new(RawParams {
            a: self.a[i],
            b: self.b[i],
            c: self.c[i],
            h: self.h[i],
            sigma: self.sigma[i],
            nu: self.nu[i],
            eta: self.eta[i],
            rho: self.rho[i],
        })
        .expect("columns hold validated parameters only")
    }
}

/// One point as columns of length one, on the stack: the per-point entry
/// into the batch kernels, so that one point and a batch are computed by
/// the same code.
pub(crate) struct OnePoint([[f64; 1]; 8]);

impl OnePoint {
    pub(crate) fn new(p: &Params) -> OnePoint {
        OnePoint([
            [p.a()],
            [p.b()],
            [p.c()],
            [p.h()],
            [p.sigma()],
            [f64::from(p.nu())],
            [p.eta()],
            [p.rho()],
        ])
    }

    pub(crate) fn slice(&self) -> ParamSlice<'_> {
        let [a, b, c, h, sigma, nu, eta, rho] = &self.0;
        ParamSlice {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        }
    }
}

/// One point split for the scaled kernels: the mantissas in [1, 2) of the
/// factors (η's is 0 when η = 0; ν's is always 1 and left out), and the
/// exponents of b/2 = (A·B·C·η·H / σ)·2^`e_half_b` and
/// c = (A·B·ρ·H³ / σ)·2^`e_c` in terms of those mantissas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Split {
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) c: f64,
    pub(crate) h: f64,
    pub(crate) sigma: f64,
    pub(crate) eta: f64,
    pub(crate) rho: f64,
    pub(crate) e_half_b: i64,
    pub(crate) e_c: i64,
}

/// Without viscosity b is zero and its exponent must not steer the common
/// scale: it is put this far below that of √c.
const INVISCID_OFFSET: i64 = 1000;

/// The exponents of b/2 and c from the unbiased exponents of the inputs.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn exponents(
    ea: i64,
    eb: i64,
    ec: i64,
    eh: i64,
    es: i64,
    en: i64,
    ee: i64,
    er: i64,
    inviscid: bool,
) -> (i64, i64) {
    // b and c share the factor AB/(σν).
    let shared = ea + eb - es - en;
    let e_c = shared + er + 3 * eh;
    let e_half_b = if inviscid {
        (e_c >> 1) - INVISCID_OFFSET
    } else {
        shared + ec + ee + eh - 1
    };
    (e_half_b, e_c)
}

/// The split of a point with σν > 0 as the generic algorithm makes it:
/// the reference [`split_lane`] is tested against.
#[cfg(test)]
pub(crate) fn split_params(p: &Params) -> Split {
    debug_assert!(!p.has_no_limit());
    let (a, ea) = split_f64(p.a());
    let (b, eb) = split_f64(p.b());
    let (c, ec) = split_f64(p.c());
    let (h, eh) = split_f64(p.h());
    let (sigma, es) = split_f64(p.sigma());
    let (eta, ee) = split_f64(p.eta());
    let (rho, er) = split_f64(p.rho());
    let en = i64::from(p.nu() == 2);
    let (e_half_b, e_c) = exponents(ea, eb, ec, eh, es, en, ee, er, p.eta() == 0.0);
    Split {
        a,
        b,
        c,
        h,
        sigma,
        eta,
        rho,
        e_half_b,
        e_c,
    }
}

const MANTISSA: u64 = (1 << 52) - 1;
const ONE: u64 = 1023 << 52;

/// The mantissa in [1, 2) and the biased exponent of a positive binary64
/// (normal or subnormal), by masking: no branch, so it vectorises. A
/// subnormal x = m·2⁻¹⁰⁷⁴ is first replaced by its integer significand m,
/// converted exactly by the usual 2⁵² trick, which involves no arithmetic
/// on a subnormal (on many x86 CPUs that costs a microcode assist of about
/// a hundred cycles).
#[inline(always)]
fn mantissa_exponent(x: f64) -> (f64, i64) {
    let bits = x.to_bits();
    let subnormal = bits < 1 << 52;
    let integer = f64::from_bits(bits | TWO_52.to_bits()) - TWO_52;
    let normalised = if subnormal { integer } else { x }.to_bits();
    let e = (normalised >> 52) as i64 - if subnormal { 1074 } else { 0 };
    (f64::from_bits((normalised & MANTISSA) | ONE), e)
}

const TWO_52: f64 = 4_503_599_627_370_496.0;

/// The branch-free split of lane `i` of `p`, and whether there is a limit
/// (σν > 0; the split is meaningless otherwise).
#[inline(always)]
pub(crate) fn split_lane(p: &ParamSlice<'_>, i: usize) -> (Split, bool) {
    let (a, ea) = mantissa_exponent(p.a[i]);
    let (b, eb) = mantissa_exponent(p.b[i]);
    let (c, ec) = mantissa_exponent(p.c[i]);
    let (h, eh) = mantissa_exponent(p.h[i]);
    let (sigma, es) = mantissa_exponent(p.sigma[i]);
    let (_, en) = mantissa_exponent(p.nu[i]);
    let eta_in = p.eta[i];
    let (eta, ee) = mantissa_exponent(eta_in);
    let (rho, er) = mantissa_exponent(p.rho[i]);
    let inviscid = eta_in == 0.0;
    // The biases cancel in the differences; what is left is subtracted once.
    let (e_half_b, e_c) = exponents(ea, eb, ec, eh, es, en, ee, er, false);
    let e_c = e_c - 4 * 1023;
    let e_half_b = if inviscid {
        (e_c >> 1) - INVISCID_OFFSET
    } else {
        e_half_b - 3 * 1023
    };
    let split = Split {
        a,
        b,
        c,
        h,
        sigma,
        eta: if inviscid { 0.0 } else { eta },
        rho,
        e_half_b,
        e_c,
    };
    (split, p.sigma[i] > 0.0 && p.nu[i] > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::Sampler;

    #[test]
    fn both_splits_agree() {
        let points: Vec<Params> = Sampler::new(3).take(3000).collect();
        let columns = ParamColumns::new(&points);
        let all = columns.all();
        let mut subnormal = 0;
        for (i, p) in points.iter().enumerate() {
            assert_eq!(all.get(i), *p);
            let (split, limited) = split_lane(&all, i);
            assert!(limited);
            assert_eq!(split, split_params(p), "{p:?}");
            let inputs = [p.a(), p.b(), p.c(), p.h(), p.sigma(), p.eta(), p.rho()];
            subnormal += usize::from(inputs.iter().any(|x| *x > 0.0 && *x < f64::MIN_POSITIVE));
        }
        // The sample has subnormal inputs, so both branches were compared.
        assert!(subnormal > 10, "{subnormal}");
    }
}
