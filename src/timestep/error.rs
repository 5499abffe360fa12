//! Why [`super`] could not give a Δt.

use crate::criterion::{ParamError, ParamName, RangeError};

/// Why a Δt could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its domain (A, B, C, H, ρ > 0; σ, η ≥ 0;
    /// ν ∈ {0, 1, 2}; all finite).
    #[error(transparent)]
    Parameter(#[from] ParamError),
    /// A parameter of point `index` of a batch is outside its domain.
    #[error("point {index}: {error}")]
    ParameterAt {
        /// The index of the point, from 0.
        index: usize,
        /// What is wrong with it.
        error: ParamError,
    },
    /// A column whose length is neither the batch's nor 1.
    #[error("column {column} has {len} values, the batch {expected} (or give 1 for a constant)")]
    ColumnLength {
        /// The column.
        column: ParamName,
        /// Its length.
        len: usize,
        /// The length of the batch (the longest column).
        expected: usize,
    },
    /// The output slice is shorter than the batch.
    #[error("the output has room for {len} values, the batch has {expected}")]
    OutputLength {
        /// The output's length.
        len: usize,
        /// The length of the batch.
        expected: usize,
    },
    /// Δt overflows or underflows in the arithmetic asked for (a wider one,
    /// such as `mpfr:64`, represents it).
    #[error(transparent)]
    Range(#[from] RangeError),
}
