//! Δt for columns of parameters: the vectorised kernels of `f64`,
//! `f64-naive` and `correct` block by block, and every other arithmetic
//! point by point.

use super::columns::{Blocks, Columns};
use super::error::Error;
use crate::criterion::{
    dt_batch_f64, dt_batch_naive_f64, Arithmetic, CorrectWorkspace, Evaluator, Params,
};

/// Δt in `arithmetic` for every point of `columns`, into `out[..n]` (n
/// points). `inf` where there is no limit (σν = 0).
///
/// `f64` (within 1 ulp, see [`super::dt_f64`]), `f64-naive` and
/// `correct` (correctly rounded) run vectorised batch kernels; the others
/// are evaluated point by point and rounded to the nearest binary64 (an
/// interval: its midpoint) — [`dt_batch_text`] keeps their digits.
/// Unlike [`super::dt`], a Δt beyond the range of binary64 is not an
/// error here: it is `inf` (overflow) or `0` (underflow).
///
/// # Errors
/// [`Error::ColumnLength`], [`Error::OutputLength`], or
/// [`Error::ParameterAt`] for the first point outside the domain (`out`
/// is then partly written).
///
/// ```
/// use dtcheck::timestep::{dt_batch, dt_correct, Columns, Inputs};
/// use dtcheck::Arithmetic;
/// let base = Inputs { a: 0.5, b: 0.5, c: 4.0, h: 1e-3, sigma: 0.0728, nu: 2.0, eta: 1e-3, rho: 998.2 };
/// let eta = [0.0, 1e-3, 1.0, 1e3];
/// let mut out = [0.0; 4];
/// dt_batch(&Columns { eta: &eta, ..Columns::constant(&base) }, Arithmetic::Correct, &mut out)?;
/// assert_eq!(out[1], dt_correct(&base)?);
/// # Ok::<(), dtcheck::timestep::Error>(())
/// ```
pub fn dt_batch(
    columns: &Columns<'_>,
    arithmetic: Arithmetic,
    out: &mut [f64],
) -> Result<(), Error> {
    let blocks = Blocks::new(columns, out.len())?;
    match arithmetic {
        Arithmetic::F64 => blocks.for_each(|start, p| {
            let n = p.len();
            dt_batch_f64(p, &mut out[start..start + n]);
        }),
        Arithmetic::F64Naive => blocks.for_each(|start, p| {
            let n = p.len();
            dt_batch_naive_f64(p, &mut out[start..start + n]);
        }),
        Arithmetic::Correct => {
            let mut ws = CorrectWorkspace::new();
            blocks.for_each(|start, p| {
                let n = p.len();
                ws.dt_batch(p, &mut out[start..start + n]);
            })
        }
        _ => {
            let mut evaluator = Evaluator::new(arithmetic);
            let n = blocks.len();
            for (i, o) in out[..n].iter_mut().enumerate() {
                let params = valid(columns, i)?;
                *o = evaluator
                    .dt(&params)
                    .map_or(f64::INFINITY, |value| value.to_f64());
            }
            Ok(())
        }
    }
}

/// Δt in `arithmetic` for every point of `columns`, with every digit the
/// arithmetic gives, as [`super::Dt`] prints them (`inf` without a limit):
/// what `mpfr:BITS`, `interval:BITS` and `dd` are for.
///
/// # Errors
/// [`Error::ColumnLength`], or [`Error::ParameterAt`] for the first point
/// outside the domain.
///
/// ```
/// use dtcheck::timestep::{dt_batch_text, Columns, Inputs};
/// let base = Inputs { a: 0.5, b: 0.5, c: 4.0, h: 1e-3, sigma: 0.0728, nu: 2.0, eta: 1e-3, rho: 998.2 };
/// let sigma = [0.0728, 0.0];
/// let texts = dt_batch_text(&Columns { sigma: &sigma, ..Columns::constant(&base) }, "mpfr:256".parse()?)?;
/// assert_eq!(texts[1], "inf");
/// assert!(texts[0].len() > 70);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn dt_batch_text(columns: &Columns<'_>, arithmetic: Arithmetic) -> Result<Vec<String>, Error> {
    let n = columns.len()?;
    let mut evaluator = Evaluator::new(arithmetic);
    (0..n)
        .map(|i| {
            let params = valid(columns, i)?;
            Ok(evaluator
                .dt(&params)
                .map_or_else(|| "inf".to_string(), |value| value.to_string()))
        })
        .collect()
}

fn valid(columns: &Columns<'_>, index: usize) -> Result<Params, Error> {
    Params::new(columns.raw(index)).map_err(|error| Error::ParameterAt { index, error })
}
