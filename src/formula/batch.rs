//! Many binary64 points at once: [`Formula::evaluate_batch`].
//!
//! The rows are taken in chunks of [`CHUNK`]; each operation of the
//! compiled program runs over a whole chunk before the next, so the
//! dispatch on the operation is paid once per chunk rather than once per
//! row, and the inner loops are plain loops over registers that hold one
//! value per row. The double-double loops are compiled twice, as written
//! and with FMA (chosen at run time, as the note's kernels are): both keep
//! the proven error bound, and `correct` gives the same bits in both.
//!
//! The declared domains are checked column by column first (one pass per
//! input), and only a chunk with a value outside them is checked row by
//! row. For the note's (1.9) the rows the hand kernels take go through
//! their vectorised batch kernels.

use super::bounded::{Bounded, Decision};
use super::{
    correct, EvaluationError, Formula, Op, Path, Workspace, DIVISION_BY_ZERO, LOG_OF_NON_POSITIVE,
    NEGATIVE_POWER_OF_ZERO, ROOT_OF_NEGATIVE, SQRT_OF_NEGATIVE,
};
use crate::criterion::{Arithmetic, ParamColumns};
use crate::syntax::ast::SignClass;

/// Rows per chunk.
pub(super) const CHUNK: usize = 64;

/// Why a row has no number, as the chunk loop records it.
type RowError = Option<&'static str>;

impl Formula {
    /// Evaluate every row of `columns` (one column per input, in order,
    /// all of one length) like [`Formula::evaluate_binary64`]: the values
    /// into `out` (cleared first; NaN for a row without a number) and the
    /// rows without one, with why, into `errors` (cleared first, in row
    /// order).
    pub fn evaluate_batch(
        &self,
        arith: Arithmetic,
        columns: &[&[f64]],
        ws: &mut Workspace,
        path: Path,
        out: &mut Vec<f64>,
        errors: &mut Vec<(usize, EvaluationError)>,
    ) {
        out.clear();
        errors.clear();
        let rows = columns.first().map_or(0, |c| c.len());
        if columns.len() != self.inputs.len() || columns.iter().any(|c| c.len() != rows) {
            out.resize(rows, f64::NAN);
            for i in 0..rows {
                errors.push((
                    i,
                    EvaluationError::Count {
                        expected: self.inputs.len(),
                        got: columns.len(),
                    },
                ));
            }
            return;
        }
        out.resize(rows, f64::NAN);
        let hand = matches!(
            (&self.note, path, arith),
            (
                Some(_),
                Path::Fastest,
                Arithmetic::F64 | Arithmetic::Correct
            )
        );
        if hand && self.hand_batch(arith, columns, ws, out, errors) {
            return;
        }
        let mut xs = vec![0.0; columns.len()];
        let mut start = 0;
        while start < rows {
            let len = CHUNK.min(rows - start);
            let in_domain = self.chunk_in_domain(columns, start, len);
            if !in_domain {
                // Row by row: the rows outside the domains are refused, the
                // others evaluated one at a time.
                for i in start..start + len {
                    for (x, c) in xs.iter_mut().zip(columns) {
                        *x = c[i];
                    }
                    match self.evaluate_binary64(arith, &xs, ws, path) {
                        Ok(y) => out[i] = y,
                        Err(e) => errors.push((i, e)),
                    }
                }
            } else {
                self.chunk(arith, columns, start, len, ws, &mut xs, out, errors);
            }
            start += len;
        }
    }

    /// Whether every row of the chunk lies in the declared domains.
    // `&` rather than `contains`: no short cut, so the loops vectorise.
    #[allow(clippy::manual_range_contains)]
    fn chunk_in_domain(&self, columns: &[&[f64]], start: usize, len: usize) -> bool {
        // Folds without short cuts, so that the loops vectorise.
        let all = |c: &[f64], f: fn(f64) -> bool| c.iter().fold(true, |ok, &x| ok & f(x));
        self.inputs.iter().zip(columns).all(|(input, c)| {
            let c = &c[start..start + len];
            let sign_ok = match input.sign {
                SignClass::Positive => all(c, |x| (x > 0.0) & (x <= f64::MAX)),
                SignClass::Nonnegative => all(c, |x| (x >= 0.0) & (x <= f64::MAX)),
                SignClass::Negative => all(c, |x| (x < 0.0) & (x >= f64::MIN)),
                SignClass::Nonpositive => all(c, |x| (x <= 0.0) & (x >= f64::MIN)),
                SignClass::Nonzero => all(c, |x| (x != 0.0) & x.is_finite()),
                SignClass::Real => all(c, f64::is_finite),
            };
            // |x| < 2⁵² and a whole number, or beyond 2⁵² (every binary64
            // there is whole).
            sign_ok
                && (!input.integer
                    || all(c, |x| {
                        let big = x.abs() >= 4_503_599_627_370_496.0;
                        big | ((x + 6_755_399_441_055_744.0) - 6_755_399_441_055_744.0 == x)
                    }))
        })
    }

    /// One chunk whose rows are all in the domains.
    #[allow(clippy::too_many_arguments)]
    fn chunk(
        &self,
        arith: Arithmetic,
        columns: &[&[f64]],
        start: usize,
        len: usize,
        ws: &mut Workspace,
        xs: &mut [f64],
        out: &mut [f64],
        errors: &mut Vec<(usize, EvaluationError)>,
    ) {
        let mut undefined: [RowError; CHUNK] = [None; CHUNK];
        let range = |what: &'static str| EvaluationError::Range {
            what,
            arith: arith.to_string(),
        };
        match arith {
            Arithmetic::F64Naive => {
                self.chunk_naive(columns, start, len, &mut ws.naive, &mut undefined);
                // The results, apart from the registers the rare rows below
                // evaluate in again.
                let last = (self.program.len() - 1) * CHUNK;
                let mut results = [0.0; CHUNK];
                results[..len].copy_from_slice(&ws.naive[last..last + len]);
                for j in 0..len {
                    let i = start + j;
                    let y = results[j];
                    if let Some(why) = undefined[j] {
                        errors.push((i, EvaluationError::Undefined(why)));
                    } else if y.is_nan() || y.is_infinite() || y == 0.0 {
                        // The rare cases, with their exact diagnosis.
                        for (x, c) in xs.iter_mut().zip(columns) {
                            *x = c[i];
                        }
                        match self.evaluate_checked(arith, xs, ws, Path::General) {
                            Ok(y) => out[i] = y,
                            Err(e) => errors.push((i, e)),
                        }
                    } else {
                        out[i] = y;
                    }
                }
            }
            Arithmetic::F64 | Arithmetic::Correct => {
                self.chunk_bounded_widest(columns, start, len, &mut ws.bounded, &mut undefined);
                let last = (self.program.len() - 1) * CHUNK;
                let mut results = [Bounded::default(); CHUNK];
                results[..len].copy_from_slice(&ws.bounded[last..last + len]);
                for j in 0..len {
                    let i = start + j;
                    if let Some(why) = undefined[j] {
                        errors.push((i, EvaluationError::Undefined(why)));
                        continue;
                    }
                    let decided = match (results[j].decide(), arith) {
                        (Decision::Correct(y), _) => Some(y),
                        (Decision::WithinOneUlp(y), Arithmetic::F64) => Some(y),
                        _ => None,
                    };
                    let y = match decided {
                        Some(y) => Ok(y),
                        None => {
                            for (x, c) in xs.iter_mut().zip(columns) {
                                *x = c[i];
                            }
                            correct::correctly_rounded(self, xs, 128)
                        }
                    };
                    match y {
                        Ok(y) if y.is_infinite() => errors.push((i, range("overflows"))),
                        Ok(y) => out[i] = y,
                        Err(e) => errors.push((i, e)),
                    }
                }
            }
            _ => {
                for i in start..start + len {
                    for (x, c) in xs.iter_mut().zip(columns) {
                        *x = c[i];
                    }
                    match self.evaluate_checked(arith, xs, ws, Path::General) {
                        Ok(y) => out[i] = y,
                        Err(e) => errors.push((i, e)),
                    }
                }
            }
        }
    }

    /// The note's hand kernels over the whole batch, when every row is one
    /// they take and lies in the formula's domains; `false` (nothing
    /// written) otherwise.
    fn hand_batch(
        &self,
        arith: Arithmetic,
        columns: &[&[f64]],
        ws: &mut Workspace,
        out: &mut [f64],
        errors: &mut Vec<(usize, EvaluationError)>,
    ) -> bool {
        let Some(map) = &self.note else {
            return false;
        };
        let Some(params) = map.columns(columns) else {
            return false;
        };
        if !map.hand_within_domains() && !self.chunk_in_domain(columns, 0, out.len()) {
            return false;
        }
        if arith == Arithmetic::Correct {
            ws.hand_correct.dt_batch(params.all(), out);
        } else {
            crate::criterion::dt_batch_f64(params.all(), out);
        }
        for (i, y) in out.iter_mut().enumerate() {
            if y.is_infinite() || *y == 0.0 {
                let what = if y.is_infinite() {
                    "overflows"
                } else {
                    "underflows"
                };
                errors.push((
                    i,
                    EvaluationError::Range {
                        what,
                        arith: arith.to_string(),
                    },
                ));
                *y = f64::NAN;
            }
        }
        true
    }

    /// The program over one chunk in binary64 as written.
    fn chunk_naive(
        &self,
        columns: &[&[f64]],
        start: usize,
        len: usize,
        regs: &mut Vec<f64>,
        undefined: &mut [RowError; CHUNK],
    ) {
        regs.clear();
        regs.resize(self.program.len() * CHUNK, 0.0);
        for (k, op) in self.program.ops().iter().enumerate() {
            let (done, rest) = regs.split_at_mut(k * CHUNK);
            let dst = &mut rest[..len];
            let reg = |r: usize| &done[r * CHUNK..r * CHUNK + len];
            match op {
                Op::Constant(c) => dst.fill(self.constants[*c].dd.hi),
                Op::Input(i) => dst.copy_from_slice(&columns[*i][start..start + len]),
                Op::Pi => dst.fill(std::f64::consts::PI),
                Op::Neg(a) => dst.iter_mut().zip(reg(*a)).for_each(|(d, x)| *d = -x),
                Op::Add(a, b) => zip2(dst, reg(*a), reg(*b), |x, y| x + y),
                Op::Sub(a, b) => zip2(dst, reg(*a), reg(*b), |x, y| x - y),
                Op::Mul(a, b) => zip2(dst, reg(*a), reg(*b), |x, y| x * y),
                Op::Div(a, b) => {
                    zip2(dst, reg(*a), reg(*b), |x, y| x / y);
                    for (j, y) in reg(*b).iter().enumerate() {
                        if *y == 0.0 {
                            undefined[j].get_or_insert(DIVISION_BY_ZERO);
                        }
                    }
                }
                Op::Pow(a, n) => {
                    let n = *n;
                    for (j, (d, x)) in dst.iter_mut().zip(reg(*a)).enumerate() {
                        if n < 0 && *x == 0.0 {
                            undefined[j].get_or_insert(NEGATIVE_POWER_OF_ZERO);
                        }
                        *d = x.powi(n);
                    }
                }
                Op::Abs(a) => dst.iter_mut().zip(reg(*a)).for_each(|(d, x)| *d = x.abs()),
                Op::Sqrt(a) => {
                    for (j, (d, x)) in dst.iter_mut().zip(reg(*a)).enumerate() {
                        if *x < 0.0 {
                            undefined[j].get_or_insert(SQRT_OF_NEGATIVE);
                        }
                        *d = x.sqrt();
                    }
                }
                // The functions, one row at a time as the per-point loop
                // does them (the operand is this row's register).
                Op::Root(..) | Op::Sin(_) | Op::Cos(_) | Op::Exp(_) | Op::Log(_) => {
                    for (j, d) in dst.iter_mut().enumerate() {
                        let row = |r: usize| done[r * CHUNK + j];
                        *d = super::naive_op(*op, row, |_| f64::NAN, |_| f64::NAN).unwrap_or_else(
                            |why| {
                                undefined[j].get_or_insert(why);
                                f64::NAN
                            },
                        );
                    }
                }
            }
        }
    }

    /// [`Formula::chunk_bounded`] in the widest build the CPU runs.
    fn chunk_bounded_widest(
        &self,
        columns: &[&[f64]],
        start: usize,
        len: usize,
        regs: &mut Vec<Bounded>,
        undefined: &mut [RowError; CHUNK],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                // SAFETY: the CPU has just been checked for AVX2 and FMA.
                unsafe { self.chunk_bounded_fma(columns, start, len, regs, undefined) };
                return;
            }
        }
        self.chunk_bounded::<false>(columns, start, len, regs, undefined);
    }

    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn chunk_bounded_fma(
        &self,
        columns: &[&[f64]],
        start: usize,
        len: usize,
        regs: &mut Vec<Bounded>,
        undefined: &mut [RowError; CHUNK],
    ) {
        self.chunk_bounded::<true>(columns, start, len, regs, undefined);
    }

    /// The program over one chunk in bounded double-double.
    #[inline(always)]
    fn chunk_bounded<const F: bool>(
        &self,
        columns: &[&[f64]],
        start: usize,
        len: usize,
        regs: &mut Vec<Bounded>,
        undefined: &mut [RowError; CHUNK],
    ) {
        regs.clear();
        regs.resize(self.program.len() * CHUNK, Bounded::default());
        for (k, op) in self.program.ops().iter().enumerate() {
            let (done, rest) = regs.split_at_mut(k * CHUNK);
            let dst = &mut rest[..len];
            let reg = |r: usize| &done[r * CHUNK..r * CHUNK + len];
            let each = |dst: &mut [Bounded],
                        undefined: &mut [RowError; CHUNK],
                        a: usize,
                        why: &'static str,
                        f: &dyn Fn(Bounded) -> Option<Bounded>| {
                for (j, (d, x)) in dst.iter_mut().zip(reg(a)).enumerate() {
                    *d = f(*x).unwrap_or_else(|| {
                        undefined[j].get_or_insert(why);
                        Bounded::default()
                    });
                }
            };
            match op {
                Op::Constant(c) => dst.fill(self.constants[*c].bounded),
                Op::Input(i) => {
                    for (d, x) in dst.iter_mut().zip(&columns[*i][start..start + len]) {
                        *d = Bounded::binary64(*x);
                    }
                }
                Op::Pi => dst.fill(Bounded::pi()),
                Op::Neg(a) => dst.iter_mut().zip(reg(*a)).for_each(|(d, x)| *d = x.neg()),
                Op::Add(a, b) => zip2(dst, reg(*a), reg(*b), |x, y| x.add::<F>(y)),
                Op::Sub(a, b) => zip2(dst, reg(*a), reg(*b), |x, y| x.sub::<F>(y)),
                Op::Mul(a, b) => zip2(dst, reg(*a), reg(*b), |x, y| x.mul::<F>(y)),
                Op::Div(a, b) => {
                    for (j, ((d, x), y)) in dst.iter_mut().zip(reg(*a)).zip(reg(*b)).enumerate() {
                        *d = x.div::<F>(*y).unwrap_or_else(|| {
                            undefined[j].get_or_insert(DIVISION_BY_ZERO);
                            Bounded::default()
                        });
                    }
                }
                Op::Pow(a, n) => {
                    for (j, (d, x)) in dst.iter_mut().zip(reg(*a)).enumerate() {
                        *d = x.powi::<F>(*n).unwrap_or_else(|| {
                            undefined[j].get_or_insert(NEGATIVE_POWER_OF_ZERO);
                            Bounded::default()
                        });
                    }
                }
                Op::Abs(a) => dst.iter_mut().zip(reg(*a)).for_each(|(d, x)| *d = x.abs()),
                Op::Sqrt(a) => {
                    for (j, (d, x)) in dst.iter_mut().zip(reg(*a)).enumerate() {
                        *d = x.sqrt::<F>().unwrap_or_else(|| {
                            undefined[j].get_or_insert(SQRT_OF_NEGATIVE);
                            Bounded::default()
                        });
                    }
                }
                Op::Root(a, n) => each(dst, undefined, *a, ROOT_OF_NEGATIVE, &|x| x.root::<F>(*n)),
                Op::Sin(a) => each(dst, undefined, *a, "", &|x| Some(x.sin())),
                Op::Cos(a) => each(dst, undefined, *a, "", &|x| Some(x.cos())),
                Op::Exp(a) => each(dst, undefined, *a, "", &|x| Some(x.exp())),
                Op::Log(a) => each(dst, undefined, *a, LOG_OF_NON_POSITIVE, &|x| x.ln()),
            }
        }
    }
}

#[inline(always)]
fn zip2<T: Copy>(dst: &mut [T], a: &[T], b: &[T], f: impl Fn(T, T) -> T) {
    for ((d, x), y) in dst.iter_mut().zip(a).zip(b) {
        *d = f(*x, *y);
    }
}

impl super::note::NoteMap {
    /// The columns in the hand kernels' layout, when every row is one they
    /// take.
    pub(crate) fn columns(&self, columns: &[&[f64]]) -> Option<ParamColumns> {
        ParamColumns::from_columns(self.raw_columns(columns))
    }
}
