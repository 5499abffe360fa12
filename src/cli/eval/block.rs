//! One block of CSV lines evaluated at once: the fast path of the batch
//! mode for the note's (1.9) in `f64`, `f64-naive` and `correct`.
//!
//! A row takes the fast path when its line is plain ASCII without quotes,
//! has the header's number of fields, and each of the eight parameters is
//! written as a plain positive decimal (ν as `0`, `1` or `2`). Such a value
//! is read by the same parser as [`dtcheck::criterion::read_binary64`] (so
//! to the same binary64), passes every check of `Point::read`, and the
//! line is exactly what the CSV writer would write for its fields. Its
//! parameters go into columns, the block is evaluated by the batch kernel
//! ([`dtcheck::timestep::dt_batch`]), and the line is copied to the
//! output byte for byte with the Δt appended.
//!
//! Every other row (quoted fields, spaces around a value, a value that is
//! zero, negative, out of range or not a number, a malformed line) and
//! every fast row whose Δt the arithmetic cannot represent is evaluated
//! exactly as before, by `records` and [`NoteRows`], so its output or its
//! error is the same as the row-by-row path's.

use super::batch::{Cells, NoteRows, Rows};
use super::records::{parse_line, Malformed, MAX_LINE_BYTES};
use dtcheck::timestep::{dt_batch, Arithmetic, Columns};
use std::io::Write;

/// What went wrong with one row of a block.
#[derive(Debug)]
pub(super) enum Problem {
    /// The line is not a well-formed record.
    Malformed(Malformed),
    /// A value (or the Δt) is refused: the column and why.
    Bad {
        line: u64,
        column: String,
        message: String,
    },
}

/// A row that is not written, where it would have been.
#[derive(Debug)]
pub(super) struct Issue {
    /// The offset in [`Evaluated::out`] of the row's place.
    pub(super) at: usize,
    /// The row, from 1 within the block.
    pub(super) row: u64,
    /// Why.
    pub(super) problem: Problem,
}

/// A block's output: the rows written, in order, and those not written.
#[derive(Debug, Default)]
pub(super) struct Evaluated {
    /// The output lines of the good rows.
    pub(super) out: Vec<u8>,
    /// The bad rows, in order.
    pub(super) issues: Vec<Issue>,
    /// The number of rows in the block (non-empty lines).
    pub(super) rows: u64,
}

/// How a row of the block is written, decided in the first pass.
enum Plan {
    /// Fast: the line's range in the block; its Δt is the next one of the
    /// kernel's output.
    Fast { start: usize, end: usize, line: u64 },
    /// Already written to `slow` (its range there).
    Written { start: usize, end: usize },
    /// Not written.
    Issue(Problem),
}

/// Evaluates blocks for one arithmetic, reusing its buffers.
pub(super) struct BlockEvaluator {
    arith: Arithmetic,
    /// For each field of the header, the parameter it holds (or none).
    slot: Vec<Option<usize>>,
    /// The header's field count.
    fields: usize,
    columns: [Vec<f64>; 8],
    dt: Vec<f64>,
    slow_rows: NoteRows,
    /// The header index of each parameter, for the slow path.
    located: Vec<usize>,
    record: csv::StringRecord,
    quoted: String,
}

/// The parameter ν, which is read as a dimension, not as a decimal.
const NU: usize = 5;

/// Whether the fast path serves `arith`.
pub(super) fn has_fast_path(arith: Arithmetic) -> bool {
    matches!(
        arith,
        Arithmetic::F64 | Arithmetic::F64Naive | Arithmetic::Correct
    )
}

impl BlockEvaluator {
    /// For an input whose header has `fields` fields, the parameters at
    /// header positions `located` (in the order of `ParamName::ALL`).
    pub(super) fn new(arith: Arithmetic, fields: usize, located: &[usize]) -> BlockEvaluator {
        let mut slot = vec![None; fields];
        for (param, &field) in located.iter().enumerate() {
            slot[field] = Some(param);
        }
        BlockEvaluator {
            arith,
            slot,
            fields,
            columns: Default::default(),
            dt: Vec::new(),
            slow_rows: NoteRows::new(arith),
            located: located.to_vec(),
            record: csv::StringRecord::new(),
            quoted: String::new(),
        }
    }

    /// Evaluates the lines of `block` (each ended by `\n`, except perhaps
    /// the last at the end of the input), the first of which is line
    /// `first_line` of the input.
    pub(super) fn evaluate(&mut self, block: &[u8], first_line: u64) -> Evaluated {
        for column in &mut self.columns {
            column.clear();
        }
        let mut plans = Vec::new();
        let mut slow = Vec::new();
        let mut line_number = first_line;
        let mut rows = 0;
        let mut start = 0;
        while start < block.len() {
            let end = memchr(b'\n', &block[start..]).map_or(block.len(), |i| start + i);
            let raw = &block[start..end];
            let next = end + 1;
            let too_long = raw.len() > MAX_LINE_BYTES;
            let line = raw.strip_suffix(b"\r").unwrap_or(raw);
            let here = line_number;
            line_number += 1;
            if line.is_empty() && !too_long {
                start = next;
                continue;
            }
            rows += 1;
            let line_start = start;
            start = next;
            if !too_long && self.read_fast(line) {
                plans.push(Plan::Fast {
                    start: line_start,
                    end: line_start + line.len(),
                    line: here,
                });
                continue;
            }
            let from = slow.len();
            plans.push(match self.slow(line, here, too_long, &mut slow) {
                Ok(()) => Plan::Written {
                    start: from,
                    end: slow.len(),
                },
                Err(problem) => Plan::Issue(problem),
            });
        }

        let n = self.columns[0].len();
        self.dt.clear();
        self.dt.resize(n, 0.0);
        let [a, b, c, h, sigma, nu, eta, rho] = &self.columns;
        let columns = Columns {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        };
        let kernel = dt_batch(&columns, self.arith, &mut self.dt);
        debug_assert!(kernel.is_ok(), "fast rows are valid: {kernel:?}");
        let kernel_ok = kernel.is_ok();

        let mut evaluated = Evaluated {
            out: Vec::with_capacity(block.len() + n * 24),
            issues: Vec::new(),
            rows,
        };
        let mut k = 0;
        for (i, plan) in plans.into_iter().enumerate() {
            let row = i as u64 + 1;
            match plan {
                Plan::Fast { start, end, line } => {
                    let dt = self.dt[k];
                    let no_limit = self.columns[4][k] == 0.0 || self.columns[NU][k] == 0.0;
                    k += 1;
                    let line_bytes = &block[start..end];
                    if kernel_ok && (no_limit || (dt.is_finite() && dt > 0.0)) {
                        evaluated.out.extend_from_slice(line_bytes);
                        if no_limit {
                            evaluated.out.extend_from_slice(b",none\n");
                        } else {
                            write_dt(&mut evaluated.out, dt);
                        }
                    } else {
                        // The arithmetic cannot represent this Δt: the row
                        // path says so, with its message.
                        let mut one = Vec::new();
                        match self.slow(line_bytes, line, false, &mut one) {
                            Ok(()) => evaluated.out.extend_from_slice(&one),
                            Err(problem) => evaluated.issues.push(Issue {
                                at: evaluated.out.len(),
                                row,
                                problem,
                            }),
                        }
                    }
                }
                Plan::Written { start, end } => evaluated.out.extend_from_slice(&slow[start..end]),
                Plan::Issue(problem) => evaluated.issues.push(Issue {
                    at: evaluated.out.len(),
                    row,
                    problem,
                }),
            }
        }
        evaluated
    }

    /// Reads a line on the fast path into the columns, or leaves them as
    /// they were and says no.
    fn read_fast(&mut self, line: &[u8]) -> bool {
        if line.iter().any(|&b| b == b'"' || b >= 0x80)
            || line.iter().all(|&b| b == b' ' || b == b'\t')
        {
            return false;
        }
        let mut values = [0.0; 8];
        let mut field = 0;
        let mut start = 0;
        loop {
            if field == self.fields {
                return false;
            }
            let end = memchr(b',', &line[start..]).map_or(line.len(), |i| start + i);
            if let Some(param) = self.slot[field] {
                match read_value(&line[start..end], param) {
                    Some(x) => values[param] = x,
                    None => return false,
                }
            }
            field += 1;
            if end == line.len() {
                break;
            }
            start = end + 1;
        }
        if field != self.fields {
            return false;
        }
        for (column, x) in self.columns.iter_mut().zip(values) {
            column.push(x);
        }
        true
    }

    /// The row path: the line's output (the record as the CSV writer
    /// writes it, with the Δt), or why it has none.
    fn slow(
        &mut self,
        line: &[u8],
        line_number: u64,
        too_long: bool,
        out: &mut Vec<u8>,
    ) -> Result<(), Problem> {
        parse_line(
            line,
            line_number,
            too_long,
            Some(self.fields),
            &mut self.record,
            &mut self.quoted,
        )
        .map_err(Problem::Malformed)?;
        let cell = self
            .slow_rows
            .evaluate(Cells::new(&self.record, &self.located));
        match cell {
            Ok(dt) => {
                self.record.push_field(&dt);
                // The CSV writer quotes what needs quoting; rows on this
                // path are rare, so a writer per row costs nothing.
                let mut writer = csv::WriterBuilder::new().from_writer(Vec::new());
                // Writing to memory cannot fail.
                let _ = writer.write_record(&self.record);
                if let Ok(bytes) = writer.into_inner() {
                    out.extend_from_slice(&bytes);
                }
                Ok(())
            }
            Err((column, message)) => Err(Problem::Bad {
                line: line_number,
                column,
                message,
            }),
        }
    }
}

/// A value on the fast path: a plain decimal (digits, a point, an
/// exponent; no sign but `+`, no spaces) that reads to a positive finite
/// binary64, or ν written as `0`, `1` or `2`.
fn read_value(text: &[u8], param: usize) -> Option<f64> {
    if param == NU {
        return match text {
            b"0" => Some(0.0),
            b"1" => Some(1.0),
            b"2" => Some(2.0),
            _ => None,
        };
    }
    let body = text.strip_prefix(b"+").unwrap_or(text);
    // A digit or a point first: no `inf`, `nan` or sign (those take the
    // row path, which explains them).
    if !matches!(body.first(), Some(b'0'..=b'9' | b'.')) {
        return None;
    }
    // ASCII was checked by the caller.
    let text = std::str::from_utf8(text).ok()?;
    let x: f64 = text.parse().ok()?;
    (x.is_finite() && x > 0.0).then_some(x)
}

/// Appends `,` and Δt as `shortest_f64` prints it, and the line end.
fn write_dt(out: &mut Vec<u8>, x: f64) {
    out.push(b',');
    // Writing to memory cannot fail.
    if (1e-4..1e16).contains(&x) {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
    out.push(b'\n');
}

/// The first position of `byte` in `haystack`.
#[inline]
fn memchr(byte: u8, haystack: &[u8]) -> Option<usize> {
    haystack.iter().position(|&b| b == byte)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dtcheck::criterion::shortest_f64;

    #[test]
    fn the_dt_cell_is_the_shortest_round_trip_of_the_row_path() {
        let mut x = 1e-320_f64;
        while x < 1e300 {
            for y in [x, x * 1.000_000_1, x * 3.7] {
                let mut out = Vec::new();
                write_dt(&mut out, y);
                assert_eq!(out, format!(",{}\n", shortest_f64(y)).into_bytes());
            }
            x *= 7.3;
        }
    }

    #[test]
    fn only_plain_positive_decimals_take_the_fast_path() {
        for good in ["1", "0.5", "1e-3", "1E+3", "+2.5", ".5", "5.", "998.2"] {
            assert!(read_value(good.as_bytes(), 0).is_some(), "{good}");
        }
        for bad in [
            "0", "0.0", "-1", " 1", "1 ", "inf", "nan", "+inf", "1e400", "1e-400", "", "1_0", "0x1",
        ] {
            assert!(read_value(bad.as_bytes(), 0).is_none(), "{bad}");
        }
        assert_eq!(read_value(b"2", NU), Some(2.0));
        assert_eq!(read_value(b"2.0", NU), None);
    }
}
