//! The time-step bound (1.9) of the note, evaluated in any arithmetic.
//!
//! [`Params`] validates the eight physical inputs; [`Workspace`] holds the
//! single generic implementation of the bound over the [`Arith`] trait and
//! returns a [`Bound`]: either a finite [`Limit`] with the time scales b, c
//! and the regime number Z, or [`Bound::NoLimit`] when σν = 0. The
//! arithmetics are the naive reference points (`f32`, `f64-naive`), the
//! stable binary64 default (`f64`), double-double, MPFR at any precision,
//! MPFR intervals, and the correctly rounded binary64 (`correct`).
//! [`Arithmetic`] names them and [`Evaluator`] dispatches by name.
//!
//! Values as typed are [`Decimal`]s; [`Point::read`] reads eight of them
//! as an arithmetic does: exactly ([`TypedParams`]) for `dd`, MPFR and
//! intervals, as binary64 [`Params`] for the others, which refuse a value
//! that would become 0 or infinity ([`InputError`]).
//! [`Evaluator::bound_at`] refuses a Δt its arithmetic cannot represent
//! ([`RangeError`]) rather than return ∞ or 0. For many
//! points, [`ParamColumns`] stores them column by column for the vectorised
//! batch kernels [`dt_batch_f64`], [`dt_batch_naive_f64`] and
//! [`CorrectWorkspace::dt_batch`]. No I/O happens here.
//!
//! ```
//! use dtcheck::criterion::{Bound, Params, RawParams, Scaled, Workspace};
//! let water = Params::new(RawParams {
//!     a: 0.5, b: 0.5, c: 4.0, h: 1e-3, sigma: 0.0728, nu: 2.0, eta: 1e-3, rho: 998.2,
//! })?;
//! let mut ws = Workspace::<Scaled<f64>>::new(());
//! let Bound::Limited(limit) = ws.bound(&water) else { unreachable!() };
//! assert!((limit.dt.0 - 1.3126e-3).abs() < 1e-6);
//! # Ok::<(), dtcheck::criterion::ParamError>(())
//! ```

mod accuracy;
mod arith;
mod arithmetic;
mod batch;
mod bound;
mod columns;
mod correct;
mod correct_fast;
mod dd;
mod decimal;
mod dispatch;
mod mpfr;
mod native;
mod params;
mod point;
mod range;
mod sample;
mod typed;

pub use accuracy::{encloses, relative_error, round_to_f64, ulp_error, ulp_error_f64};
pub use arith::{scale_f64, split_f64, Arith};
pub use arithmetic::{
    dd_right_digits, shortest_f64, Arithmetic, ArithmeticError, Evaluator, Value,
};
pub use batch::{dt_batch_f64, dt_batch_naive_f64};
pub use bound::{bound, Bound, Limit, Regime, Workspace};
pub use columns::{ParamColumns, ParamSlice};
pub use correct::{correct_dt, CorrectWorkspace, ZivStats};
pub use correct_fast::FAST_PATH_ERROR;
pub use dd::{DoubleDouble, DD_OP_BOUNDS};
pub use decimal::{
    read_binary64, Binary64Reading, Decimal, DecimalProblem, MAX_DECIMAL_EXPONENT, MAX_DIGITS,
};
pub use mpfr::{Interval, Mpfr, Precision, PrecisionError, MAX_PRECISION, MIN_PRECISION};
pub use native::{Naive, Scaled};
pub use params::{ParamError, ParamName, Params, RawParams};
pub use point::{Format, InputError, InputProblem, Point};
pub use range::{EvalError, RangeError, RangeKind};
pub use sample::Sampler;
pub use typed::{Mantissa, TypedParams};
