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
use super::columns::OutputColumns;
use super::inputs::{Layout, Sources};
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
    /// For each field of the header, the parameter it holds (or none),
    /// with the decimal shift of its unit and whether it holds dimensions.
    slot: Vec<Option<(usize, i32, bool)>>,
    /// The parameters that are the same in every row, read once; `None`
    /// in `all_slow` when one cannot take the fast path.
    constants: [Option<f64>; 8],
    /// Every row takes the row path (a constant the fast path cannot read).
    all_slow: bool,
    /// A reused buffer for a value with its exponent shifted.
    shifted: String,
    /// The header's field count.
    fields: usize,
    columns: [Vec<f64>; 8],
    dt: Vec<f64>,
    slow_rows: NoteRows,
    /// Where each parameter comes from, for the slow path.
    sources: Sources,
    cells: Vec<String>,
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
    /// For an input whose header has `fields` fields, the parameters
    /// found by `sources` (in the order of `ParamName::ALL`).
    pub(super) fn new(arith: Arithmetic, fields: usize, sources: &Sources) -> BlockEvaluator {
        let mut slot = vec![None; fields];
        let mut constants = [None; 8];
        let mut all_slow = false;
        for (param, layout) in sources.layout().into_iter().enumerate() {
            match layout {
                Layout::Column {
                    index,
                    shift,
                    dimensions,
                } => slot[index] = Some((param, shift, dimensions)),
                Layout::Constant(text) => {
                    constants[param] = read_value(text, param);
                    all_slow |= constants[param].is_none();
                }
            }
        }
        BlockEvaluator {
            arith,
            slot,
            constants,
            all_slow,
            shifted: String::new(),
            fields,
            columns: Default::default(),
            dt: Vec::new(),
            slow_rows: NoteRows::new(arith, OutputColumns::default(), None),
            sources: sources.clone(),
            cells: Vec::with_capacity(1),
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
        // A block of plain ASCII without quotes (the usual sweep) is text
        // as a whole; otherwise each line is checked on its own.
        let plain = (block.is_ascii() && memchr(b'"', block).is_none())
            .then(|| std::str::from_utf8(block).ok())
            .flatten();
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
            let text = match plain {
                Some(text) => Some(&text[line_start..line_start + line.len()]),
                None if line.is_ascii() && memchr(b'"', line).is_none() => {
                    std::str::from_utf8(line).ok()
                }
                None => None,
            };
            if let Some(text) = text.filter(|_| !too_long) {
                if self.read_fast(text) {
                    plans.push(Plan::Fast {
                        start: line_start,
                        end: line_start + line.len(),
                        line: here,
                    });
                    continue;
                }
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

    /// Reads a line (ASCII, without quotes) on the fast path into the
    /// columns, or leaves them as they were and says no.
    fn read_fast(&mut self, line: &str) -> bool {
        let bytes = line.as_bytes();
        if self.all_slow || bytes.iter().all(|&b| b == b' ' || b == b'\t') {
            return false;
        }
        let mut values = self.constants.map(|c| c.unwrap_or(0.0));
        let mut field = 0;
        let mut start = 0;
        let mut commas = memchr::memchr_iter(b',', bytes);
        loop {
            if field == self.fields {
                return false;
            }
            let end = commas.next().unwrap_or(bytes.len());
            if let Some((param, shift, dimensions)) = self.slot[field] {
                let text = &line[start..end];
                let value = if dimensions {
                    match text {
                        "1" => Some(0.0),
                        "2" => Some(1.0),
                        "3" => Some(2.0),
                        _ => None,
                    }
                } else if shift == 0 {
                    read_value(text, param)
                } else if shift_into(&mut self.shifted, text, shift) {
                    // Exactly the typed decimal in SI, read once.
                    read_value(&self.shifted, param)
                } else {
                    None
                };
                match value {
                    Some(x) => values[param] = x,
                    None => return false,
                }
            }
            field += 1;
            if end == bytes.len() {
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
        self.cells.clear();
        let cell = self
            .slow_rows
            .evaluate(Cells::new(&self.record, &self.sources), &mut self.cells);
        match cell {
            Ok(()) => {
                for dt in &self.cells {
                    self.record.push_field(dt);
                }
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
fn read_value(text: &str, param: usize) -> Option<f64> {
    if param == NU {
        return match text {
            "0" => Some(0.0),
            "1" => Some(1.0),
            "2" => Some(2.0),
            _ => None,
        };
    }
    let body = text.strip_prefix('+').unwrap_or(text);
    // A digit or a point first: no `inf`, `nan` or sign (those take the
    // row path, which explains them).
    if !matches!(body.as_bytes().first(), Some(b'0'..=b'9' | b'.')) {
        return None;
    }
    let x: f64 = text.parse().ok()?;
    (x.is_finite() && x > 0.0).then_some(x)
}

/// Writes `text` · 10^`shift` into `buffer` as `dtcheck::scene::shifted`
/// does (the mantissa as written, the exponent moved), or says no when the
/// exponent is not a plain integer.
fn shift_into(buffer: &mut String, text: &str, shift: i32) -> bool {
    use std::fmt::Write as _;
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i64>()),
        None => (text, Ok(0)),
    };
    let Ok(exponent) = exponent else {
        return false;
    };
    buffer.clear();
    buffer.push_str(mantissa);
    write!(buffer, "e{}", exponent.saturating_add(i64::from(shift))).is_ok()
}

/// Appends `,` and Δt as `shortest_f64` prints it (the same shortest
/// digits, from ryu when it finds at most sixteen, in the same layout:
/// plain from 10⁻⁴ to below 10¹⁶, `d.ddde±k` otherwise), and the line
/// end. `x` is positive and finite.
fn write_dt(out: &mut Vec<u8>, x: f64) {
    out.push(b',');
    let mut buffer = ryu::Buffer::new();
    let text = buffer.format_finite(x).as_bytes();
    // Ryu writes `123.0`, `0.00123` or `1.23e-7`: take its digits and the
    // decimal exponent k of the first one.
    let (mantissa, exponent) = match memchr(b'e', text) {
        Some(i) => (&text[..i], parse_exponent(&text[i + 1..])),
        None => (text, 0),
    };
    let point = memchr(b'.', mantissa).unwrap_or(mantissa.len());
    let mut digits = [0u8; 24];
    let mut n = 0;
    let mut leading = 0;
    for &d in mantissa.iter().filter(|&&d| d != b'.') {
        if n == 0 && d == b'0' {
            leading += 1;
        } else {
            digits[n] = d;
            n += 1;
        }
    }
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if !no_decimal_ties(x) {
        // x has a short exact decimal expansion, so two candidates of the
        // shortest length may be equally near: ryu then takes the even
        // one, the standard library's Grisu not always. The standard
        // library decides, as in the row path.
        if (1e-4..1e16).contains(&x) {
            let _ = writeln!(out, "{x}");
        } else {
            let _ = writeln!(out, "{x:e}");
        }
        return;
    }
    let digits = &digits[..n];
    let k = point as i32 - 1 - leading + exponent;
    if (1e-4..1e16).contains(&x) {
        if k >= 0 {
            let whole = k as usize + 1;
            if n <= whole {
                out.extend_from_slice(digits);
                out.resize(out.len() + whole - n, b'0');
            } else {
                out.extend_from_slice(&digits[..whole]);
                out.push(b'.');
                out.extend_from_slice(&digits[whole..]);
            }
        } else {
            out.extend_from_slice(b"0.");
            out.resize(out.len() + (-k - 1) as usize, b'0');
            out.extend_from_slice(digits);
        }
    } else {
        out.push(digits[0]);
        if n > 1 {
            out.push(b'.');
            out.extend_from_slice(&digits[1..]);
        }
        // Writing to memory cannot fail.
        let _ = write!(out, "e{k}");
    }
    out.push(b'\n');
}

/// Whether the exact decimal expansion of the positive finite `x` has more
/// than 18 significant digits, so that no two decimals of 17 digits or
/// fewer are equally near it. With x = M·2^q, M odd: for q ≤ −27 the
/// expansion M·5^(−q)·10^q has at least 0.69·27 > 18 digits.
fn no_decimal_ties(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = (bits >> 52) as i64;
    let fraction = bits & ((1 << 52) - 1);
    let (significand, q) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    q + i64::from(significand.trailing_zeros()) <= -27
}

/// The exponent ryu writes after `e` (`-7`, `20`).
fn parse_exponent(text: &[u8]) -> i32 {
    let (negative, digits) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        _ => (false, text),
    };
    let value = digits
        .iter()
        .fold(0i32, |v, &d| v * 10 + i32::from(d - b'0'));
    if negative {
        -value
    } else {
        value
    }
}

/// The first position of `byte` in `haystack`.
#[inline]
fn memchr(byte: u8, haystack: &[u8]) -> Option<usize> {
    memchr::memchr(byte, haystack)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dtcheck::criterion::shortest_f64;

    #[test]
    fn the_dt_cell_is_the_shortest_round_trip_of_the_row_path() {
        let check = |y: f64| {
            let mut out = Vec::new();
            write_dt(&mut out, y);
            assert_eq!(
                String::from_utf8(out).unwrap(),
                format!(",{}\n", shortest_f64(y)),
                "{y:e}"
            );
        };
        let mut x = 1e-320_f64;
        while x < 1e300 {
            for y in [x, x * 1.000_000_1, x * 3.7] {
                check(y);
            }
            x *= 7.3;
        }
        // Random bit patterns over the whole positive range, the limits
        // of the plain layout and powers of ten.
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let y = f64::from_bits(state >> 1);
            if y.is_finite() && y > 0.0 {
                check(y);
            }
        }
        for y in [
            1e-4,
            1e16,
            1.0,
            10.0,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            123.0,
            1e15,
            1e22,
            0.1,
            0.3,
        ] {
            check(y);
        }
        // Just below the limits of the plain layout.
        check(f64::from_bits(1e16f64.to_bits() - 1));
        check(f64::from_bits(1e-4f64.to_bits() - 1));
        for k in -323..308 {
            // (powi underflows to 0 at the bottom)
            let y = format!("1e{k}").parse::<f64>().unwrap();
            check(y);
        }
    }

    /// The row-by-row path: each row's output line (as the CSV writer
    /// writes it) or its problem, as `batch::run_batch` computes them.
    fn row_by_row(arith: Arithmetic, lines: &[&str]) -> Vec<Result<Vec<u8>, (u64, String)>> {
        let mut eval = BlockEvaluator::new(arith, 10, &located());
        lines
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.is_empty())
            .map(|(i, line)| {
                let mut out = Vec::new();
                let line_number = i as u64 + 2;
                let too_long = line.len() > MAX_LINE_BYTES;
                eval.slow(line.as_bytes(), line_number, too_long, &mut out)
                    .map(|()| out)
                    .map_err(|p| match p {
                        Problem::Malformed(m) => (m.line, m.message),
                        Problem::Bad { line, column, .. } => (line, column),
                    })
            })
            .collect()
    }

    /// The header `id,A,B,C,H,sigma,nu,eta,rho,note`, located.
    fn located() -> Sources {
        let header = csv::StringRecord::from(vec![
            "id", "A", "B", "C", "H", "sigma", "nu", "eta", "rho", "note",
        ]);
        Sources::resolve(
            &header,
            &NoteRows::note_wanted(),
            &[],
            &["dt".into()],
            "in.csv",
        )
        .expect("every parameter is a column")
    }

    #[test]
    fn a_block_writes_what_the_row_path_writes_row_for_row() {
        let water = "0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2";
        let mut lines = vec![
            format!("1,{water},plain"),
            format!("2,{water},  spaces kept  "),
            format!("3,{water},\"quoted, with comma\""),
            "4,0.5,0.5,4, 1e-3 ,0.0728,2,1e-3,998.2,spaces around a value".to_string(),
            "5,0.5,0.5,4,1e-3,0,2,1e-3,998.2,no surface tension".to_string(),
            "6,0.5,0.5,4,1e-3,0.0728,0,1e-3,998.2,one dimension".to_string(),
            "7,0.5,0.5,4,1e-3,0.0728,2,0,998.2,inviscid".to_string(),
            "8,0.5,0.5,4,1e-3,0.0728,2.0,1e-3,998.2,nu as 2.0".to_string(),
            "9,-0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2,negative".to_string(),
            "10,0.5,0.5,4,1e-400,0.0728,2,1e-3,998.2,underflowing input".to_string(),
            "11,0.5,0.5,4,1e300,1e-300,2,1e300,1e300,overflowing dt".to_string(),
            "12,0.5,0.5,4,1e-300,1e300,2,0,1e-300,underflowing dt".to_string(),
            "13,0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2".to_string(),
            "14,0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2,x,y".to_string(),
            "15,0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2,\"open".to_string(),
            String::new(),
            " \t ".to_string(),
            "16,.5,+0.5,4.,1E-3,7.28e-2,1,1e-3,998.2,other spellings\r".to_string(),
            "17,nan,0.5,4,1e-3,0.0728,2,1e-3,998.2,nan".to_string(),
            "18,0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2,é".to_string(),
            "19,4.9e-324,1e-300,4,1e-3,1.7976931348623157e308,2,1e-3,998.2,extremes".to_string(),
        ];
        for i in 0..3000 {
            let h = 1e-7 * (1.0 + i as f64 * 0.37);
            lines.push(format!(
                "{i},0.5,0.5,4,{h},0.0728,{},{},998.2,sweep",
                1 + i % 2,
                h * 10.0
            ));
        }
        let lines: Vec<&str> = lines.iter().map(|l| l.trim_end_matches('\r')).collect();
        let mut block = Vec::new();
        for (i, line) in lines.iter().enumerate() {
            block.extend_from_slice(line.as_bytes());
            // One CRLF and no line end at the end of the block.
            if i == 17 {
                block.push(b'\r');
            }
            if i + 1 < lines.len() {
                block.push(b'\n');
            }
        }
        for arith in [Arithmetic::F64, Arithmetic::F64Naive, Arithmetic::Correct] {
            let want = row_by_row(arith, &lines);
            let got = BlockEvaluator::new(arith, 10, &located()).evaluate(&block, 2);
            assert_eq!(got.rows, want.len() as u64);
            let mut at = 0;
            let mut issues = got.issues.iter().peekable();
            for (row, want) in want.iter().enumerate() {
                let row = row as u64 + 1;
                match want {
                    Ok(line) => {
                        assert!(
                            issues.peek().is_none_or(|i| i.row != row),
                            "{arith} row {row}"
                        );
                        let written = &got.out[at..at + line.len()];
                        assert_eq!(
                            String::from_utf8_lossy(written),
                            String::from_utf8_lossy(line),
                            "{arith} row {row}"
                        );
                        at += line.len();
                    }
                    Err((line, what)) => {
                        let issue = issues.next().expect("an issue");
                        assert_eq!((issue.row, issue.at), (row, at), "{arith} row {row}");
                        let (got_line, got_what) = match &issue.problem {
                            Problem::Malformed(m) => (m.line, m.message.clone()),
                            Problem::Bad { line, column, .. } => (*line, column.clone()),
                        };
                        assert_eq!((got_line, &got_what), (*line, what), "{arith} row {row}");
                    }
                }
            }
            assert_eq!(at, got.out.len());
            assert!(issues.next().is_none());
        }
    }

    #[test]
    fn only_plain_positive_decimals_take_the_fast_path() {
        for good in ["1", "0.5", "1e-3", "1E+3", "+2.5", ".5", "5.", "998.2"] {
            assert!(read_value(good, 0).is_some(), "{good}");
        }
        for bad in [
            "0", "0.0", "-1", " 1", "1 ", "inf", "nan", "+inf", "1e400", "1e-400", "", "1_0", "0x1",
        ] {
            assert!(read_value(bad, 0).is_none(), "{bad}");
        }
        assert_eq!(read_value("2", NU), Some(2.0));
        assert_eq!(read_value("2.0", NU), None);
    }
}
