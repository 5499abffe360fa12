//! The batch mode of `dtcheck eval`: every row of a CSV file.
//!
//! The batch streams: rows are read, evaluated and written one at a time,
//! so memory does not grow with the file. Where they go is decided by
//! [`crate::cli::output`]: standard output, a FIFO or a device receive each
//! row as it is evaluated (a bad row then stops the stream part-way), a
//! file is replaced only once every row has been written (all-or-nothing).
//! How the input is read, and so how its rows are counted, is `records`.
//!
//! Every data row is either written or skipped: rows out + rows skipped =
//! rows in, the non-empty lines after the header.

use super::records::{Failure, Malformed, Next, Records};
use crate::cli::output::{Output, Plan};
use crate::cli::{progress, say, CliError};
use dtcheck::criterion::{Arithmetic, EvalError, Evaluator, ParamName, Point, Value};
use std::fs::File;
use std::io;
use std::path::Path;

/// What a batch evaluates in each row: the columns it reads, the column it
/// adds, and the cell it computes from the cells it reads (or the column at
/// fault and why).
pub(super) trait Rows {
    /// The names of the columns read, in the order `evaluate` takes them.
    fn columns(&self) -> Vec<String>;
    /// The name of the column added.
    fn output(&self) -> String;
    /// The added cell from the row's cells.
    fn evaluate(&mut self, cells: Cells<'_>) -> Result<String, (String, String)>;
}

/// The cells of one row that a [`Rows`] reads, in the order of its columns.
pub(super) struct Cells<'r> {
    record: &'r csv::StringRecord,
    columns: &'r [usize],
}

impl<'r> Cells<'r> {
    /// The cells of `record` at the header positions `columns`.
    pub(super) fn new(record: &'r csv::StringRecord, columns: &'r [usize]) -> Cells<'r> {
        Cells { record, columns }
    }

    /// The `i`-th column's cell (empty if the row is short).
    pub(super) fn get(&self, i: usize) -> &str {
        self.record.get(self.columns[i]).unwrap_or("")
    }
}

/// The note's (1.9) through its hand kernels.
pub(super) struct NoteRows {
    arith: Arithmetic,
    evaluator: Evaluator,
}

impl NoteRows {
    pub(super) fn new(arith: Arithmetic) -> NoteRows {
        NoteRows {
            arith,
            evaluator: Evaluator::new(arith),
        }
    }
}

impl Rows for NoteRows {
    fn columns(&self) -> Vec<String> {
        ParamName::ALL
            .iter()
            .map(|p| p.as_str().to_string())
            .collect()
    }

    fn output(&self) -> String {
        "dt".to_string()
    }

    fn evaluate(&mut self, cells: Cells<'_>) -> Result<String, (String, String)> {
        let texts: [&str; 8] = std::array::from_fn(|i| cells.get(i));
        let point =
            Point::read(self.arith, texts).map_err(|e| (e.name().to_string(), e.to_string()))?;
        dt_text(self.evaluator.dt_at(&point))
    }
}

/// Where each column `rows` reads sits in the header.
pub(super) fn locate_columns(
    headers: &csv::StringRecord,
    wanted: &[String],
    output: &str,
    path: &str,
) -> Result<Vec<usize>, CliError> {
    let mut columns = vec![usize::MAX; wanted.len()];
    for (i, header) in headers.iter().enumerate() {
        let header = header.trim();
        if header == output {
            return Err(CliError::BadInput {
                path: path.to_string(),
                message: format!(
                    "the input already has a `{output}` column, which the output would add"
                ),
            });
        }
        if let Some(k) = wanted.iter().position(|w| w == header) {
            if columns[k] != usize::MAX {
                return Err(CliError::BadInput {
                    path: path.to_string(),
                    message: format!("column `{header}` appears twice in the header"),
                });
            }
            columns[k] = i;
        }
    }
    let missing: Vec<&str> = wanted
        .iter()
        .zip(&columns)
        .filter(|(_, c)| **c == usize::MAX)
        .map(|(w, _)| w.as_str())
        .collect();
    if missing.is_empty() {
        Ok(columns)
    } else {
        Err(CliError::BadInput {
            path: path.to_string(),
            message: format!(
                "the header lacks column(s) {} (expected {} in any order)",
                missing.join(", "),
                wanted.join(",")
            ),
        })
    }
}

/// The `dt` cell: the value, `none` without a surface-tension limit; a Δt
/// the arithmetic cannot represent (or an input it cannot read) is an
/// error of the row, with its column.
fn dt_text(dt: Result<Option<Value>, EvalError>) -> Result<String, (String, String)> {
    match dt {
        Ok(None) => Ok("none".to_string()),
        Ok(Some(v)) => Ok(v.to_string()),
        Err(e) => Err((e.column().to_string(), e.to_string())),
    }
}

pub(super) fn run_batch(
    input: &Path,
    output: Option<&Path>,
    evaluator: &mut dyn Rows,
    skip_invalid: bool,
) -> Result<(), CliError> {
    let input_name = input.display().to_string();
    let read_error = |source| CliError::Io {
        action: "read",
        path: input.to_path_buf(),
        source,
    };
    let file = File::open(input).map_err(read_error)?;
    let input_meta = file.metadata().map_err(read_error)?;
    let plan = Plan::new(output, &[(input, &input_meta)])?;
    let located = |bad: Malformed| CliError::Located {
        location: format!("{input_name}:{}:{}", bad.line, bad.column),
        message: bad.message,
        hint: None,
    };

    let mut records = Records::new(file);
    let mut record = csv::StringRecord::new();
    let mut headers = match records.next(&mut record, &mut || Ok(())) {
        Ok(Next::Record { .. }) => record.clone(),
        Ok(Next::Malformed(bad)) => return Err(located(bad)),
        Ok(Next::End) => {
            return Err(CliError::BadInput {
                path: input_name,
                message: format!(
                    "is empty; its first line must be a header naming the columns {}",
                    evaluator.columns().join(",")
                ),
            })
        }
        Err(Failure::Read(source) | Failure::BeforeWait(source)) => return Err(read_error(source)),
    };
    let output_column = evaluator.output();
    let columns = locate_columns(&headers, &evaluator.columns(), &output_column, &input_name)?;

    let output = plan.open()?;
    let output_name = output.name().to_path_buf();
    let streamed = output.is_streamed();
    let write_error = |source| CliError::Io {
        action: "write",
        path: output_name.clone(),
        source,
    };
    let csv_write_error = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(source) => write_error(source),
        other => write_error(io::Error::other(format!("{other:?}"))),
    };
    let mut writer = csv::WriterBuilder::new()
        .buffer_capacity(1 << 16)
        .from_writer(output);
    headers.push_field(&output_column);
    writer.write_record(&headers).map_err(csv_write_error)?;

    let bar = progress(input_meta.len(), "evaluating");
    let mut rows: u64 = 0;
    let mut skipped: u64 = 0;
    loop {
        // A streamed output shows every row evaluated so far before the
        // batch waits for more input.
        let mut flush = || if streamed { writer.flush() } else { Ok(()) };
        let next = match records.next(&mut record, &mut flush) {
            Ok(next) => next,
            Err(Failure::Read(source)) => return Err(read_error(source)),
            Err(Failure::BeforeWait(source)) => return Err(write_error(source)),
        };
        let line = match next {
            Next::End => break,
            Next::Record { line } => line,
            Next::Malformed(bad) => {
                rows += 1;
                if !skip_invalid {
                    bar.finish_and_clear();
                    return Err(located(bad));
                }
                skipped += 1;
                say!(
                    "skipped row {rows} (line {}, column {}): {}",
                    bad.line,
                    bad.column,
                    bad.message
                );
                continue;
            }
        };
        rows += 1;
        let cell = evaluator.evaluate(Cells {
            record: &record,
            columns: &columns,
        });
        match cell {
            Ok(dt) => {
                record.push_field(&dt);
                writer.write_record(&record).map_err(csv_write_error)?;
            }
            Err((column, message)) if skip_invalid => {
                skipped += 1;
                say!("skipped row {rows} (line {line}), column `{column}`: {message}");
            }
            Err((column, message)) => {
                bar.finish_and_clear();
                return Err(CliError::BadRow {
                    path: input_name,
                    row: rows,
                    line,
                    column,
                    message,
                });
            }
        }
        if rows.is_multiple_of(4096) {
            bar.set_position(records.bytes_read());
        }
    }
    bar.finish_and_clear();
    let output: Output = writer
        .into_inner()
        .map_err(|e| write_error(e.into_error()))?;
    output.finish()?;
    if skipped > 0 {
        return Err(CliError::RowsSkipped { skipped, rows });
    }
    Ok(())
}
