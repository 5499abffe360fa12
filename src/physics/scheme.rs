//! The note's discretisation constants A, B, C and the number of space
//! dimensions, bundled so that a fluid and a spacing H make a complete,
//! validated parameter set for the bound (1.9).

use super::fluids::Fluid;
use crate::criterion::{ParamError, Params, RawParams};

/// The numerical constants of the particle method, independent of the fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scheme {
    /// A: fraction of the disturbance a particle may travel in one step.
    pub a: f64,
    /// B: fraction of H over which the pressure drops to zero.
    pub b: f64,
    /// C: central element of the discrete Laplace operator.
    pub c: f64,
    /// Number of space dimensions (1, 2 or 3); ν = dimensions − 1.
    pub dimensions: u8,
}

impl Default for Scheme {
    /// A = B = 0.5, C = 4, three dimensions: the figures' defaults.
    fn default() -> Scheme {
        Scheme {
            a: 0.5,
            b: 0.5,
            c: 4.0,
            dimensions: 3,
        }
    }
}

impl Scheme {
    /// ν = dimensions − 1 (0 for one dimension, where there is no limit).
    pub fn nu(&self) -> f64 {
        f64::from(self.dimensions.saturating_sub(1))
    }

    /// The parameters of (1.9) for `fluid` at spacing `h` (in m).
    pub fn params(&self, fluid: &Fluid, h: f64) -> Result<Params, ParamError> {
        Params::new(RawParams {
            a: self.a,
            b: self.b,
            c: self.c,
            h,
            sigma: fluid.sigma,
            nu: self.nu(),
            eta: fluid.eta,
            rho: fluid.rho,
        })
    }
}
