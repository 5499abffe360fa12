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

/// Where each parameter sits among the input columns.
fn locate_columns(headers: &csv::StringRecord, path: &str) -> Result<[usize; 8], CliError> {
    let mut columns = [usize::MAX; 8];
    for (i, header) in headers.iter().enumerate() {
        let header = header.trim();
        if header == "dt" {
            return Err(CliError::BadInput {
                path: path.to_string(),
                message: "the input already has a `dt` column, which the output would add"
                    .to_string(),
            });
        }
        if let Some(p) = ParamName::from_name(header) {
            let slot = &mut columns[ParamName::ALL.iter().position(|q| *q == p).expect("listed")];
            if *slot != usize::MAX {
                return Err(CliError::BadInput {
                    path: path.to_string(),
                    message: format!("column `{p}` appears twice in the header"),
                });
            }
            *slot = i;
        }
    }
    let missing: Vec<&str> = ParamName::ALL
        .iter()
        .zip(columns)
        .filter(|(_, c)| *c == usize::MAX)
        .map(|(p, _)| p.as_str())
        .collect();
    if missing.is_empty() {
        Ok(columns)
    } else {
        Err(CliError::BadInput {
            path: path.to_string(),
            message: format!(
                "the header lacks column(s) {} (expected A,B,C,H,sigma,nu,eta,rho in any order)",
                missing.join(", ")
            ),
        })
    }
}

/// The point of one row as `arith` reads it, or why it cannot be read:
/// the column and a message.
fn row_params(
    record: &csv::StringRecord,
    columns: &[usize; 8],
    arith: Arithmetic,
) -> Result<Point, (String, String)> {
    let texts = columns.map(|column| record.get(column).unwrap_or(""));
    Point::read(arith, texts).map_err(|e| (e.name().to_string(), e.to_string()))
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
    arith: Arithmetic,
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
                message: "is empty; its first line must be a header naming the columns \
                          A,B,C,H,sigma,nu,eta,rho"
                    .to_string(),
            })
        }
        Err(Failure::Read(source) | Failure::BeforeWait(source)) => return Err(read_error(source)),
    };
    let columns = locate_columns(&headers, &input_name)?;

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
    headers.push_field("dt");
    writer.write_record(&headers).map_err(csv_write_error)?;

    let bar = progress(input_meta.len(), "evaluating");
    let mut evaluator = Evaluator::new(arith);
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
        match row_params(&record, &columns, arith)
            .and_then(|point| dt_text(evaluator.dt_at(&point)))
        {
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
