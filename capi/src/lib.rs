//! The C interface of dtcheck (`include/dtcheck.h`): Δt of the bound (1.9)
//! for n points given as eight columns of doubles, in the default `f64`
//! arithmetic or correctly rounded. Stateless and thread-safe; nothing
//! panics across the boundary.

use dtcheck::timestep::{dt_batch, Arithmetic, Columns, Error};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Every point was evaluated.
pub const DTCHECK_OK: i32 = 0;
/// A point is outside the domain (A, B, C, H, rho > 0; sigma, eta >= 0;
/// nu in {0, 1, 2}; all finite): `dtcheck_first_invalid` says which; `out`
/// is then only partly written.
pub const DTCHECK_INVALID: i32 = 1;
/// A null pointer where n > 0 needs an array.
pub const DTCHECK_NULL: i32 = 2;
/// An internal error (a bug: please report it).
pub const DTCHECK_INTERNAL: i32 = 3;

/// The eight columns as slices of `n`, or `None` for a null pointer.
///
/// # Safety
/// `cols` must point to 8 pointers, each to `n` readable doubles.
unsafe fn columns<'a>(cols: *const *const f64, n: usize) -> Option<Columns<'a>> {
    if cols.is_null() {
        return None;
    }
    let mut slices: [&[f64]; 8] = [&[]; 8];
    for (i, slot) in slices.iter_mut().enumerate() {
        // SAFETY: the caller passes 8 column pointers.
        let p = unsafe { *cols.add(i) };
        if n > 0 {
            if p.is_null() {
                return None;
            }
            // SAFETY: the caller passes n doubles in each column.
            *slot = unsafe { std::slice::from_raw_parts(p, n) };
        }
    }
    let [a, b, c, h, sigma, nu, eta, rho] = slices;
    Some(Columns {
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

/// # Safety
/// As for the exported functions.
unsafe fn run(cols: *const *const f64, out: *mut f64, n: usize, arithmetic: Arithmetic) -> i32 {
    // SAFETY: forwarded from the caller.
    let Some(columns) = (unsafe { columns(cols, n) }) else {
        return DTCHECK_NULL;
    };
    if n > 0 && out.is_null() {
        return DTCHECK_NULL;
    }
    let out: &mut [f64] = if n == 0 {
        &mut []
    } else {
        // SAFETY: the caller passes room for n doubles at `out`.
        unsafe { std::slice::from_raw_parts_mut(out, n) }
    };
    match catch_unwind(AssertUnwindSafe(|| dt_batch(&columns, arithmetic, out))) {
        Ok(Ok(())) => DTCHECK_OK,
        Ok(Err(Error::ParameterAt { .. })) => DTCHECK_INVALID,
        Ok(Err(_)) | Err(_) => DTCHECK_INTERNAL,
    }
}

/// Δt in the default binary64 arithmetic (within 1 ulp of the exact bound;
/// within 0.5 ulp + 3e-15 ulp for a normal result) for `n` points:
/// `cols[0..8]` are the columns A, B, C, H, sigma, nu, eta, rho, each of
/// `n` doubles; `out` receives `n` doubles. Δt is `INFINITY` where there
/// is no limit (sigma*nu = 0), and also where it exceeds the largest
/// double. Returns `DTCHECK_OK`, `DTCHECK_INVALID` or `DTCHECK_NULL`.
///
/// # Safety
/// `cols` points to 8 pointers, each to `n` readable doubles, and `out` to
/// room for `n` doubles (any of them may be null when `n` is 0).
#[no_mangle]
pub unsafe extern "C" fn dtcheck_dt_f64(cols: *const *const f64, out: *mut f64, n: usize) -> i32 {
    // SAFETY: forwarded from the caller.
    unsafe { run(cols, out, n, Arithmetic::F64) }
}

/// Δt correctly rounded to the nearest double (ties to even) from the
/// exact bound at these inputs; otherwise as `dtcheck_dt_f64`.
///
/// # Safety
/// As for `dtcheck_dt_f64`.
#[no_mangle]
pub unsafe extern "C" fn dtcheck_dt_correct(
    cols: *const *const f64,
    out: *mut f64,
    n: usize,
) -> i32 {
    // SAFETY: forwarded from the caller.
    unsafe { run(cols, out, n, Arithmetic::Correct) }
}

/// The index of the first of the `n` points outside the domain, or `n`
/// when all are valid (or when `cols` is null).
///
/// # Safety
/// As for `dtcheck_dt_f64`.
#[no_mangle]
pub unsafe extern "C" fn dtcheck_first_invalid(cols: *const *const f64, n: usize) -> usize {
    // SAFETY: forwarded from the caller.
    let Some(columns) = (unsafe { columns(cols, n) }) else {
        return n;
    };
    match catch_unwind(AssertUnwindSafe(|| columns.validate())) {
        Ok(Err(Error::ParameterAt { index, .. })) => index,
        _ => n,
    }
}
