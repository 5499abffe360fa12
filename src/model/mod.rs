//! Checking the model, not only the algebra: the exact stability limit of
//! the discrete scheme a derivation declares (`scheme` statements).
//!
//! [`analyse`] takes a parsed derivation and, for each scheme, forms the
//! amplification matrix `G` of the linear update `x⁺ = G·x` exactly
//! ([`linear`], [`matrix`]), its characteristic polynomial (checked by
//! Cayley–Hamilton), and the Schur–Cohn / Jury conditions for every root
//! to lie in the closed unit disc ([`jury`]). Each condition is reduced
//! under the declared signs to "always", "never" or a bound on the step
//! ([`reduce`]); the reductions are written out as a derivation and
//! certified by the same checker as the note ([`chain`]), so a bound is
//! reported certified only when every step of its chain is. The bound is
//! compared with the derivation's `result` in each limit the derivation
//! declares for it, with the exact ratio of the leading terms and where it
//! is 1, and numerically across the limit variable; MPFR evidence
//! ([`numeric`]) shows the spectral radius 1 at the bound and the
//! recurrence decaying and growing at `1 ∓ 10⁻³` of it. The result is a
//! [`StabilityReport`] ([`report`]).

pub mod analysis;
pub mod cancel;
pub mod chain;
pub mod jury;
pub mod linear;
pub mod matrix;
pub mod numeric;
pub mod reduce;
pub mod report;
pub mod sampler;

#[cfg(test)]
mod reference_tests;

pub use analysis::analyse;
pub use report::*;
pub use sampler::{Sample, Sampler};
