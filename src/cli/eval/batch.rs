//! The batch mode of `dtcheck eval`: every row of a CSV file.
//!
//! The batch streams: rows are read, evaluated and written one at a
//! time, so memory does not grow with the file. Output goes to a temporary
//! file next to the destination (or in the temporary directory for stdout)
//! that is renamed or copied only once every row has succeeded, so a bad
//! row leaves nothing behind.

use super::staged::Staged;
use crate::cli::{progress, say, CliError};
use dtcheck::criterion::{Arithmetic, EvalError, Evaluator, ParamName, Point, Value};
use std::fs::{self, File};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};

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
    let csv_error = |path: &str| {
        let path = path.to_string();
        move |source| CliError::Csv { path, source }
    };
    let file = File::open(input).map_err(|source| CliError::Io {
        action: "read",
        path: input.to_path_buf(),
        source,
    })?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut reader = csv::ReaderBuilder::new()
        .flexible(false)
        .from_reader(io::BufReader::new(file));
    let headers = reader.headers().map_err(csv_error(&input_name))?.clone();
    let columns = locate_columns(&headers, &input_name)?;

    let (stage_dir, stem) = match output {
        Some(out) => (
            out.parent()
                .filter(|p| !p.as_os_str().is_empty())
                .map(Path::to_path_buf)
                .unwrap_or_else(|| PathBuf::from(".")),
            out.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "dtcheck-output".to_string()),
        ),
        None => (std::env::temp_dir(), "dtcheck-stdout".to_string()),
    };
    let (staged, staged_file) = Staged::create(&stage_dir, &stem)?;
    let staged_name = staged.path.display().to_string();
    let mut writer = csv::Writer::from_writer(BufWriter::new(staged_file));
    let mut out_headers = headers.clone();
    out_headers.push_field("dt");
    writer
        .write_record(&out_headers)
        .map_err(csv_error(&staged_name))?;

    let bar = progress(size, "evaluating");
    let mut evaluator = Evaluator::new(arith);
    let mut record = csv::StringRecord::new();
    let mut row: u64 = 0;
    let mut skipped: u64 = 0;
    while reader
        .read_record(&mut record)
        .map_err(csv_error(&input_name))?
    {
        row += 1;
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        match row_params(&record, &columns, arith)
            .and_then(|point| dt_text(evaluator.dt_at(&point)))
        {
            Ok(dt) => {
                record.push_field(&dt);
                writer
                    .write_record(&record)
                    .map_err(csv_error(&staged_name))?;
            }
            Err((column, message)) if skip_invalid => {
                skipped += 1;
                say!("skipped row {row} (line {line}), column `{column}`: {message}");
            }
            Err((column, message)) => {
                bar.finish_and_clear();
                return Err(CliError::BadRow {
                    path: input_name,
                    row,
                    line,
                    column,
                    message,
                });
            }
        }
        if row.is_multiple_of(4096) {
            bar.set_position(record.position().map(|p| p.byte()).unwrap_or(0));
        }
    }
    bar.finish_and_clear();
    let file = writer
        .into_inner()
        .map_err(|e| CliError::Io {
            action: "write",
            path: staged.path.clone(),
            source: io::Error::other(e.to_string()),
        })?
        .into_inner()
        .map_err(|e| CliError::Io {
            action: "write",
            path: staged.path.clone(),
            source: e.into_error(),
        })?;
    file.sync_all().map_err(|source| CliError::Io {
        action: "write",
        path: staged.path.clone(),
        source,
    })?;
    drop(file);
    match output {
        Some(out) => {
            fs::rename(&staged.path, out).map_err(|source| CliError::Io {
                action: "rename the result to",
                path: out.to_path_buf(),
                source,
            })?;
            staged.commit();
        }
        None => {
            let mut staged_reader = File::open(&staged.path).map_err(|source| CliError::Io {
                action: "read",
                path: staged.path.clone(),
                source,
            })?;
            io::copy(&mut staged_reader, &mut io::stdout().lock()).map_err(|source| {
                CliError::Io {
                    action: "write",
                    path: PathBuf::from("<stdout>"),
                    source,
                }
            })?;
        }
    }
    if skipped > 0 {
        say!("skipped {skipped} of {row} rows");
    }
    Ok(())
}
