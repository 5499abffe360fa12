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

use super::columns::{OutputColumn, OutputColumns};
use super::inputs::{Setting, Sources, Wanted};
use super::records::{Failure, Malformed, Next, Records};
use crate::cli::output::{Output, Plan};
use crate::cli::{progress, say, CliError};
use dtcheck::criterion::{
    shortest_f64, Arithmetic, Bound, Evaluator, ParamName, Point, Regime, Value,
};
use dtcheck::physics::Scheme;
use dtcheck::scene::Dimension;
use std::borrow::Cow;
use std::fs::File;
use std::io;
use std::path::Path;

/// What a batch evaluates in each row: the values it reads, the columns
/// it adds, and their cells from the row's values (or the column at fault
/// and why).
pub(super) trait Rows {
    /// The values read, in the order `evaluate` takes them.
    fn wanted(&self) -> Vec<Wanted>;
    /// The names of the columns added.
    fn outputs(&self) -> Vec<String>;
    /// Appends the added cells of one row to `out`.
    fn evaluate(&mut self, cells: Cells<'_>, out: &mut Vec<String>)
        -> Result<(), (String, String)>;
}

/// The values of one row that a [`Rows`] reads, in the order it wants them.
pub(super) struct Cells<'r> {
    record: &'r csv::StringRecord,
    sources: &'r Sources,
}

impl<'r> Cells<'r> {
    /// The values of `record` as `sources` finds them.
    pub(super) fn new(record: &'r csv::StringRecord, sources: &'r Sources) -> Cells<'r> {
        Cells { record, sources }
    }

    /// The `i`-th value in SI (empty if the row is short), or the column at
    /// fault and why.
    pub(super) fn get(&self, i: usize) -> Result<Cow<'r, str>, (String, String)> {
        self.sources.get(self.record, i)
    }
}

/// The note's (1.9) through its hand kernels.
pub(super) struct NoteRows {
    arith: Arithmetic,
    evaluator: Evaluator,
    columns: OutputColumns,
    digits: Option<usize>,
}

impl NoteRows {
    /// Rows adding `columns`, printed with at most `digits` significant
    /// digits when given.
    pub(super) fn new(
        arith: Arithmetic,
        columns: OutputColumns,
        digits: Option<usize>,
    ) -> NoteRows {
        NoteRows {
            arith,
            evaluator: Evaluator::new(arith),
            columns,
            digits,
        }
    }

    /// The note's values: the eight parameters, A, B and C with the
    /// scenes' defaults, ν also as `dimensions`.
    pub(super) fn note_wanted() -> Vec<Wanted> {
        let defaults = Scheme::default();
        ParamName::ALL
            .into_iter()
            .map(|p| Wanted {
                name: p.as_str().to_string(),
                dimension: Some(match p {
                    ParamName::H => Dimension::LENGTH,
                    ParamName::Sigma => Dimension::SURFACE_TENSION,
                    ParamName::Eta => Dimension::VISCOSITY,
                    ParamName::Rho => Dimension::DENSITY,
                    ParamName::A | ParamName::B | ParamName::C | ParamName::Nu => Dimension::NONE,
                }),
                default: match p {
                    ParamName::A => Some(defaults.a),
                    ParamName::B => Some(defaults.b),
                    ParamName::C => Some(defaults.c),
                    _ => None,
                }
                .map(shortest_f64),
                dimensions_alias: p == ParamName::Nu,
            })
            .collect()
    }

    fn text(&self, value: &Value) -> String {
        match self.digits {
            Some(digits) => value.to_string_digits(digits),
            None => value.to_string(),
        }
    }
}

impl Rows for NoteRows {
    fn wanted(&self) -> Vec<Wanted> {
        NoteRows::note_wanted()
    }

    fn outputs(&self) -> Vec<String> {
        self.columns
            .0
            .iter()
            .map(|c| c.as_str().to_string())
            .collect()
    }

    fn evaluate(
        &mut self,
        cells: Cells<'_>,
        out: &mut Vec<String>,
    ) -> Result<(), (String, String)> {
        let texts: [Cow<'_, str>; 8] = {
            let mut texts: [Cow<'_, str>; 8] = Default::default();
            for (i, text) in texts.iter_mut().enumerate() {
                *text = cells.get(i)?;
            }
            texts
        };
        let point = Point::read(self.arith, texts.each_ref().map(|t| t.as_ref()))
            .map_err(|e| (e.name().to_string(), e.to_string()))?;
        if self.columns.is_dt_only() {
            let dt = self
                .evaluator
                .dt_at(&point)
                .map_err(|e| (e.column().to_string(), e.to_string()))?;
            out.push(dt.map_or_else(|| "none".to_string(), |v| self.text(&v)));
            return Ok(());
        }
        let bound = self
            .evaluator
            .bound_at(&point)
            .map_err(|e| (e.column().to_string(), e.to_string()))?;
        let inviscid = point.is_inviscid();
        for column in &self.columns.0 {
            let cell = match &bound {
                Bound::NoLimit => "none".to_string(),
                Bound::Limited(limit) => {
                    let scale = |value: &Value, name: &str, may_be_zero: bool| {
                        super::scale(value, may_be_zero)
                            .map(|_| self.text(value))
                            .map_err(|why| {
                                (
                                    name.to_string(),
                                    format!(
                                        "{name} = {value} is an {why} in {}; use --arith mpfr:BITS",
                                        self.arith
                                    ),
                                )
                            })
                    };
                    match column {
                        OutputColumn::Dt => self.text(&limit.dt),
                        OutputColumn::B => scale(&limit.b, "b", inviscid)?,
                        OutputColumn::C => scale(&limit.c, "c", false)?,
                        OutputColumn::Z => scale(&limit.z, "Z", inviscid)?,
                        OutputColumn::Regime => {
                            Regime::from_z(limit.z.to_f64()).as_str().to_string()
                        }
                    }
                }
            };
            out.push(cell);
        }
        Ok(())
    }
}

pub(super) fn run_batch(
    input: &Path,
    output: Option<&Path>,
    evaluator: &mut dyn Rows,
    settings: &[Setting],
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
    let output_columns = evaluator.outputs();
    let (mut headers, sources) = read_header(
        &mut records,
        input,
        &evaluator.wanted(),
        settings,
        &output_columns,
    )?;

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
    for column in &output_columns {
        headers.push_field(column);
    }
    writer.write_record(&headers).map_err(csv_write_error)?;
    let mut cells = Vec::with_capacity(output_columns.len());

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
        cells.clear();
        let evaluated = evaluator.evaluate(Cells::new(&record, &sources), &mut cells);
        match evaluated {
            Ok(()) => {
                for cell in &cells {
                    record.push_field(cell);
                }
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

/// Reads the header of `input` and finds in it (or in `settings`, or the
/// defaults) every wanted value; says which defaults stand in, once.
pub(super) fn read_header<R: io::Read>(
    records: &mut Records<R>,
    input: &Path,
    wanted: &[Wanted],
    settings: &[Setting],
    outputs: &[String],
) -> Result<(csv::StringRecord, Sources), CliError> {
    let input_name = input.display().to_string();
    let mut headers = csv::StringRecord::new();
    match records.next(&mut headers, &mut || Ok(())) {
        Ok(Next::Record { .. }) => {}
        Ok(Next::Malformed(bad)) => {
            return Err(CliError::Located {
                location: format!("{input_name}:{}:{}", bad.line, bad.column),
                message: bad.message,
                hint: None,
            })
        }
        Ok(Next::End) => {
            return Err(CliError::BadInput {
                path: input_name,
                message: format!(
                    "is empty; its first line must be a header naming the columns {}",
                    names(wanted)
                ),
            })
        }
        Err(Failure::Read(source) | Failure::BeforeWait(source)) => {
            return Err(CliError::Io {
                action: "read",
                path: input.to_path_buf(),
                source,
            })
        }
    }
    let sources = Sources::resolve(&headers, wanted, settings, outputs, &input_name)?;
    say_defaults(&sources);
    Ok((headers, sources))
}

/// The wanted names as a header would list them.
pub(super) fn names(wanted: &[Wanted]) -> String {
    wanted
        .iter()
        .map(|w| w.name.as_str())
        .collect::<Vec<_>>()
        .join(",")
}

/// Says on stderr which defaults stand in for absent columns, once.
fn say_defaults(sources: &Sources) {
    let used = sources.defaults_used();
    if !used.is_empty() {
        let names: Vec<&str> = used.iter().filter_map(|d| d.split(" = ").next()).collect();
        say!(
            "{} not in the input: using {} for every row (the defaults, as in scenes)",
            names.join(", "),
            used.join(", ")
        );
    }
}
