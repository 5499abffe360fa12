//! Seeded parameter samples for benchmarks and tests: realistic scenes and
//! the extremes of binary64.
//!
//! Three strata, in equal shares:
//! - scenes: the fluids of GUIDE §6 at particle spacings from 0.1 µm to
//!   10 cm, with typical A, B, C, inviscid (η = 0) one time in ten;
//! - wide: every parameter with a random binary64 exponent, mostly within
//!   2^±60 and sometimes anywhere in the range, subnormals included;
//! - targeted: σ solved for so that Δt lands on a target exponent drawn
//!   uniformly from the subnormal range to near overflow, in the capillary
//!   (η = 0) or the viscous regime.
//!
//! Candidates whose exact bound would round to zero or overflow are left in;
//! callers that need representable results filter with a reference.

use super::params::{Params, RawParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// (σ, ρ, η) of the fluids of GUIDE §6 at 20 °C (steel at ~1600 °C).
const FLUIDS: [(f64, f64, f64); 6] = [
    (0.07286, 998.2, 1.002e-3),
    (0.4865, 13546.0, 1.55e-3),
    (0.0634, 1261.0, 1.41),
    (0.02239, 789.0, 1.2e-3),
    (0.0201, 935.0, 9.35e-3),
    (1.36, 6950.0, 6.0e-3),
];

/// An endless seeded stream of valid parameter sets with σν > 0.
pub struct Sampler {
    rng: ChaCha8Rng,
    next_stratum: u8,
}

impl Sampler {
    /// A stream determined by `seed`.
    pub fn new(seed: u64) -> Sampler {
        Sampler {
            rng: ChaCha8Rng::seed_from_u64(seed),
            next_stratum: 0,
        }
    }

    fn scene(&mut self) -> RawParams {
        let (sigma, rho, eta) = FLUIDS[self.rng.random_range(0..FLUIDS.len())];
        let inviscid = self.rng.random_bool(0.1);
        RawParams {
            a: self.rng.random_range(0.05..1.0),
            b: self.rng.random_range(0.1..1.0),
            c: self.rng.random_range(2.0..10.0),
            h: 10f64.powf(self.rng.random_range(-7.0..-1.0)),
            sigma,
            nu: f64::from(self.rng.random_range(1u8..=2)),
            eta: if inviscid { 0.0 } else { eta },
            rho,
        }
    }

    /// A positive binary64 with exponent in `lo..=hi`, subnormal below −1022.
    fn with_exponent(&mut self, e: i64) -> f64 {
        let mantissa: u64 = self.rng.random::<u64>() >> 12;
        if e >= -1022 {
            f64::from_bits((((e + 1023) as u64) << 52) | mantissa)
        } else {
            // Subnormal: keep the leading bit at position e + 1074.
            let bits = (e + 1074).max(0) as u32;
            let lead = 1u64 << bits;
            f64::from_bits(lead | (mantissa & (lead - 1)))
        }
    }

    fn wide_exponent(&mut self) -> i64 {
        if self.rng.random_bool(0.7) {
            self.rng.random_range(-60..=60)
        } else {
            self.rng.random_range(-1074..=1023)
        }
    }

    fn wide(&mut self) -> RawParams {
        let mut x = || {
            let e = self.wide_exponent();
            self.with_exponent(e)
        };
        let (a, b, c, h, sigma, rho) = (x(), x(), x(), x(), x(), x());
        let eta = if self.rng.random_bool(0.1) {
            0.0
        } else {
            let e = self.wide_exponent();
            self.with_exponent(e)
        };
        RawParams {
            a,
            b,
            c,
            h,
            sigma,
            nu: f64::from(self.rng.random_range(1u8..=2)),
            eta,
            rho,
        }
    }

    fn targeted(&mut self) -> Option<RawParams> {
        let target: f64 = self.rng.random_range(-1074.0..1022.0);
        let mut moderate = |lo: i64, hi: i64| {
            let e = self.rng.random_range(lo..=hi);
            self.with_exponent(e)
        };
        let (a, b, c) = (moderate(-8, 2), moderate(-8, 2), moderate(0, 4));
        let h = moderate(-400, 300);
        let rho = moderate(-200, 200);
        let eta_raw = moderate(-200, 200);
        let nu = f64::from(self.rng.random_range(1u8..=2));
        let capillary = self.rng.random_bool(0.5);
        let log2 = |x: f64| x.log2();
        // Solve for log₂σ so that √c (η = 0) or b (viscous) equals 2^target.
        let (eta, log2_sigma) = if capillary {
            (
                0.0,
                log2(a) + log2(b) + log2(rho) + 3.0 * log2(h) - log2(nu) - 2.0 * target,
            )
        } else {
            (
                eta_raw,
                log2(a) + log2(b) + log2(c) + log2(eta_raw) + log2(h) - log2(nu) - target,
            )
        };
        if !(-1074.0..1023.0).contains(&log2_sigma) {
            return None;
        }
        let sigma = self.with_exponent(log2_sigma.floor() as i64);
        Some(RawParams {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        })
    }
}

impl Iterator for Sampler {
    type Item = Params;

    fn next(&mut self) -> Option<Params> {
        loop {
            let stratum = self.next_stratum;
            let raw = match stratum {
                0 => Some(self.scene()),
                1 => Some(self.wide()),
                _ => self.targeted(),
            };
            if let Some(params) = raw.and_then(|r| Params::new(r).ok()) {
                self.next_stratum = (stratum + 1) % 3;
                return Some(params);
            }
        }
    }
}
