//! Parameters in columns, one slice per parameter, as a solver stores its
//! particles; a slice of length 1 is a constant. The batch is cut into
//! blocks small enough to stay in cache: each block is validated and then
//! evaluated while its data are still there.

use super::error::Error;
use super::point::Inputs;
use crate::criterion::{ParamName, ParamSlice, Params, RawParams};

/// One slice per parameter of the bound (1.9), each of the batch's length
/// or of length 1 (the same value for every point). Build it field by
/// field, or from constants with [`Columns::constant`] and replace the
/// columns that vary:
///
/// ```
/// use dtcheck::timestep::{Columns, Inputs};
/// let base = Inputs { a: 0.5, b: 0.5, c: 4.0, h: 1e-3, sigma: 0.0728, nu: 2.0, eta: 1e-3, rho: 998.2 };
/// let h = [1e-4, 1e-3, 1e-2];
/// let columns = Columns { h: &h, ..Columns::constant(&base) };
/// assert_eq!(columns.len()?, 3);
/// # Ok::<(), dtcheck::timestep::Error>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Columns<'a> {
    /// A > 0.
    pub a: &'a [f64],
    /// B > 0.
    pub b: &'a [f64],
    /// C > 0.
    pub c: &'a [f64],
    /// H > 0.
    pub h: &'a [f64],
    /// σ ≥ 0.
    pub sigma: &'a [f64],
    /// ν ∈ {0, 1, 2}.
    pub nu: &'a [f64],
    /// η ≥ 0.
    pub eta: &'a [f64],
    /// ρ > 0.
    pub rho: &'a [f64],
}

impl<'a> Columns<'a> {
    /// Every column of length 1, holding the values of `inputs`.
    pub fn constant(inputs: &'a Inputs) -> Columns<'a> {
        Columns {
            a: std::slice::from_ref(&inputs.a),
            b: std::slice::from_ref(&inputs.b),
            c: std::slice::from_ref(&inputs.c),
            h: std::slice::from_ref(&inputs.h),
            sigma: std::slice::from_ref(&inputs.sigma),
            nu: std::slice::from_ref(&inputs.nu),
            eta: std::slice::from_ref(&inputs.eta),
            rho: std::slice::from_ref(&inputs.rho),
        }
    }

    /// The columns in the order of [`ParamName::ALL`].
    fn all(&self) -> [&'a [f64]; 8] {
        [
            self.a, self.b, self.c, self.h, self.sigma, self.nu, self.eta, self.rho,
        ]
    }

    /// The number of points: the longest column's length.
    ///
    /// # Errors
    /// [`Error::ColumnLength`] when a column is neither that long nor of
    /// length 1.
    pub fn len(&self) -> Result<usize, Error> {
        let columns = self.all();
        let n = columns.iter().map(|c| c.len()).max().unwrap_or(0);
        for (name, column) in ParamName::ALL.into_iter().zip(columns) {
            if column.len() != n && column.len() != 1 {
                return Err(Error::ColumnLength {
                    column: name,
                    len: column.len(),
                    expected: n,
                });
            }
        }
        Ok(n)
    }

    /// Whether there are no points at all.
    ///
    /// # Errors
    /// As [`Columns::len`].
    pub fn is_empty(&self) -> Result<bool, Error> {
        self.len().map(|n| n == 0)
    }

    /// Checks every point, without evaluating: the number of points, or
    /// the first point outside the domain.
    ///
    /// # Errors
    /// As [`Columns::len`], and [`Error::ParameterAt`] for the first point
    /// outside the domain.
    pub fn validate(&self) -> Result<usize, Error> {
        let n = self.len()?;
        Blocks::new(self, n)?.for_each(|_, _| {})?;
        Ok(n)
    }

    /// Point `i` (a constant column gives its one value).
    pub(super) fn raw(&self, i: usize) -> RawParams {
        let [a, b, c, h, sigma, nu, eta, rho] = self.all().map(|col| pick(col, i));
        RawParams {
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

fn pick(column: &[f64], i: usize) -> f64 {
    if column.len() == 1 {
        column[0]
    } else {
        column[i]
    }
}

/// Points per block: 8 columns of 1024 binary64 are 64 KiB, within the
/// second-level cache of any current CPU.
pub(super) const BLOCK: usize = 1024;

/// Walks a batch block by block, handing out each block as a validated
/// [`ParamSlice`]; constant columns are repeated into a block-long buffer
/// once.
pub(super) struct Blocks<'a> {
    columns: Columns<'a>,
    n: usize,
    constants: Vec<[f64; BLOCK]>,
}

impl<'a> Blocks<'a> {
    /// The blocks of `columns`; also checks the output's length.
    pub(super) fn new(columns: &Columns<'a>, out_len: usize) -> Result<Blocks<'a>, Error> {
        let n = columns.len()?;
        if out_len < n {
            return Err(Error::OutputLength {
                len: out_len,
                expected: n,
            });
        }
        let mut constants = Vec::new();
        for column in columns.all() {
            if column.len() == 1 && n != 1 {
                constants.push([column[0]; BLOCK]);
            }
        }
        Ok(Blocks {
            columns: *columns,
            n,
            constants,
        })
    }

    /// The number of points.
    pub(super) fn len(&self) -> usize {
        self.n
    }

    /// Runs `f` on every block in order, with the offset of its first
    /// point; stops at the first block holding an invalid point, and
    /// reports the first such point.
    pub(super) fn for_each(&self, mut f: impl FnMut(usize, ParamSlice<'_>)) -> Result<(), Error> {
        let mut start = 0;
        while start < self.n {
            let end = (start + BLOCK).min(self.n);
            let mut constants = self.constants.iter();
            let block: [&[f64]; 8] = self.columns.all().map(|column| {
                if column.len() == self.n {
                    &column[start..end]
                } else {
                    &constants.next().expect("one buffer per constant column")[..end - start]
                }
            });
            if !block_is_valid(&block) {
                return Err(self.first_invalid(start..end));
            }
            f(start, ParamSlice::from_validated(block));
            start = end;
        }
        Ok(())
    }

    #[cold]
    fn first_invalid(&self, range: std::ops::Range<usize>) -> Error {
        for index in range {
            if let Err(error) = Params::new(self.columns.raw(index)) {
                return Error::ParameterAt { index, error };
            }
        }
        unreachable!("the block was found invalid")
    }
}

/// Whether every point of the block would pass [`Params::new`]; without
/// early exits, so that the loops vectorise.
fn block_is_valid(block: &[&[f64]; 8]) -> bool {
    let positive = |col: &[f64]| {
        col.iter()
            .fold(true, |ok, &x| ok & (x > 0.0) & (x <= f64::MAX))
    };
    let nonnegative = |col: &[f64]| {
        col.iter()
            .fold(true, |ok, &x| ok & (0.0..=f64::MAX).contains(&x))
    };
    let dimension = |col: &[f64]| {
        col.iter()
            .fold(true, |ok, &x| ok & ((x == 0.0) | (x == 1.0) | (x == 2.0)))
    };
    let [a, b, c, h, sigma, nu, eta, rho] = *block;
    positive(a)
        & positive(b)
        & positive(c)
        & positive(h)
        & nonnegative(sigma)
        & dimension(nu)
        & nonnegative(eta)
        & positive(rho)
}
