//! The time-step bound (1.9) for a solver: Δt for these parameters in
//! this arithmetic, for one point or for columns of many. This is the
//! crate's stable surface; everything it needs is here.
//!
//! - [`Inputs`]: the eight parameters A, B, C, H, σ, ν, η, ρ of the note
//!   as binary64 numbers (ν = 0, 1 or 2: space dimensions minus one).
//! - [`dt_f64`]: Δt in the default binary64 arithmetic (`f64`, within one
//!   ulp of the exact bound, ½ ulp + 3·10⁻¹⁵ ulp for a normal result);
//!   [`dt_correct`]: the correctly rounded binary64 of the exact bound;
//!   [`dt`]: Δt in any [`Arithmetic`] (MPFR at any precision, intervals,
//!   double-double, …) as a [`Dt`] that keeps every digit.
//! - [`Columns`] and [`dt_batch`]: the same over slices, one per
//!   parameter (a slice of length 1 stands for a constant), with the
//!   vectorised batch kernels for `f64`, `f64-naive` and `correct`;
//!   [`dt_batch_text`] gives every digit of the others.
//! - [`Error`]: a parameter out of its domain (with its index in a batch),
//!   columns of different lengths, or a Δt the arithmetic cannot
//!   represent.
//!
//! There is no limit when σν = 0 (no surface tension, or one space
//! dimension): Δt is then `inf`, not an error.
//!
//! ```
//! use dtcheck::timestep::{dt, dt_batch, dt_correct, Columns, Inputs};
//! use dtcheck::Arithmetic;
//!
//! let water = Inputs { a: 0.5, b: 0.5, c: 4.0, h: 1e-3, sigma: 0.0728, nu: 2.0, eta: 1e-3, rho: 998.2 };
//! assert_eq!(dt_correct(&water)?, 0.0013126147641194415);
//! let precise = dt(&water, "mpfr:128".parse()?)?;
//! assert!(precise.to_string().starts_with("1.3126147641194414523"));
//!
//! // A sweep over H with the other parameters constant.
//! let h: Vec<f64> = (1..=1000).map(|i| i as f64 * 1e-6).collect();
//! let columns = Columns { h: &h, ..Columns::constant(&water) };
//! let mut out = vec![0.0; h.len()];
//! dt_batch(&columns, Arithmetic::F64, &mut out)?;
//! assert!(out.windows(2).all(|w| w[0] < w[1]));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod batch;
mod columns;
mod error;
mod point;

pub use crate::criterion::{Arithmetic, ParamError, ParamName, RangeError};
pub use batch::{dt_batch, dt_batch_text};
pub use columns::Columns;
pub use error::Error;
pub use point::{dt, dt_correct, dt_f64, Dt, Inputs};
