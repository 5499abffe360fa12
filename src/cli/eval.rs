//! `dtcheck eval`: the bound for one parameter set given as `NAME=VALUE`
//! words, or for every row of a CSV file.
//!
//! The batch mode streams: rows are read, evaluated and written one at a
//! time, so memory does not grow with the file. Output goes to a temporary
//! file next to the destination (or in the temporary directory for stdout)
//! that is renamed or copied only once every row has succeeded, so a bad
//! row leaves nothing behind.

use super::{progress, stdout_is_terminal, CliError, Format};
use dtcheck::criterion::{
    Arithmetic, Bound, Evaluator, ParamError, ParamName, Params, RawParams, Regime, Value,
};
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Arguments of `dtcheck eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// The eight parameters as NAME=VALUE: A, B, C, H, sigma, nu, eta, rho.
    #[arg(value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// The arithmetic: f32, f64-naive, f64, dd, correct, mpfr:BITS, interval:BITS.
    #[arg(long, default_value = "f64")]
    pub arith: Arithmetic,
    /// Output format for a single evaluation (the batch mode writes CSV).
    #[arg(long, value_enum, default_value_t = Format::Text, conflicts_with = "input")]
    pub format: Format,
    /// Evaluate every row of this CSV file (header names the columns).
    #[arg(long, conflicts_with = "params")]
    pub input: Option<PathBuf>,
    /// Where to write the CSV result (default: standard output).
    #[arg(long, requires = "input")]
    pub output: Option<PathBuf>,
    /// Write the good rows and list the bad ones on stderr instead of stopping.
    #[arg(long, requires = "input")]
    pub skip_invalid: bool,
}

/// Runs `dtcheck eval`.
pub fn run(args: EvalArgs) -> Result<(), CliError> {
    match &args.input {
        Some(input) => run_batch(input, args.output.as_deref(), args.arith, args.skip_invalid),
        None => run_single(&args),
    }
}

fn parse_words(words: &[String]) -> Result<RawParams, CliError> {
    let mut raw = RawParams::default();
    let mut seen: Vec<ParamName> = Vec::new();
    for word in words {
        let Some((name, value)) = word.split_once('=') else {
            return Err(CliError::usage(
                format!("`{word}` is not of the form NAME=VALUE"),
                Some("write e.g. H=1e-3".to_string()),
            ));
        };
        let name = name.trim();
        let Some(param) = ParamName::from_name(name) else {
            let hint = match ParamName::suggest(name) {
                Some(p) => format!("did you mean `{p}`?"),
                None => "the parameters are A, B, C, H, sigma, nu, eta, rho".to_string(),
            };
            return Err(CliError::usage(
                format!("unknown parameter `{name}`"),
                Some(hint),
            ));
        };
        if seen.contains(&param) {
            return Err(CliError::usage(
                format!("parameter `{param}` is given twice"),
                None,
            ));
        }
        let value: f64 = value.trim().parse().map_err(|_| {
            CliError::usage(
                format!("`{value}` is not a number (parameter `{param}`)"),
                None,
            )
        })?;
        raw.set(param, value);
        seen.push(param);
    }
    let missing: Vec<&str> = ParamName::ALL
        .into_iter()
        .filter(|p| !seen.contains(p))
        .map(ParamName::as_str)
        .collect();
    if !missing.is_empty() {
        return Err(CliError::usage(
            format!("missing parameter(s): {}", missing.join(", ")),
            Some(
                "example: dtcheck eval A=0.5 B=0.5 C=4 H=1e-3 sigma=0.0728 nu=2 eta=1e-3 rho=998.2"
                    .to_string(),
            ),
        ));
    }
    Ok(raw)
}

fn run_single(args: &EvalArgs) -> Result<(), CliError> {
    let params = Params::new(parse_words(&args.params)?)?;
    let mut evaluator = Evaluator::new(args.arith);
    let bound = evaluator.bound(&params);
    let mut out = io::stdout().lock();
    let written = match args.format {
        Format::Json => {
            let json = match &bound {
                Bound::NoLimit => serde_json::json!({
                    "arith": args.arith.to_string(),
                    "limited": false,
                    "dt": "inf",
                    "dt_f64": null,
                }),
                Bound::Limited(limit) => {
                    let z = limit.z.to_f64();
                    serde_json::json!({
                        "arith": args.arith.to_string(),
                        "limited": true,
                        "dt": limit.dt.to_string(),
                        "dt_f64": finite_or_null(limit.dt.to_f64()),
                        "b": limit.b.to_string(),
                        "c": limit.c.to_string(),
                        "z": limit.z.to_string(),
                        "regime": Regime::from_z(z).as_str(),
                    })
                }
            };
            writeln!(out, "{json:#}")
        }
        Format::Text => match &bound {
            Bound::NoLimit if stdout_is_terminal() => {
                writeln!(out, "dt = inf (no surface-tension limit: sigma*nu = 0)")
            }
            Bound::NoLimit => writeln!(out, "inf"),
            Bound::Limited(limit) if stdout_is_terminal() => {
                let z = limit.z.to_f64();
                writeln!(
                    out,
                    "dt     = {}   [{}]\nb      = {}   (viscous time scale ABCηH/(σν), s)\nc      = {}   (capillary scale ABρH³/(σν), s²)\nZ      = {}   (b/(2√c))\nregime = {}",
                    limit.dt,
                    args.arith,
                    limit.b,
                    limit.c,
                    limit.z,
                    Regime::from_z(z).as_str()
                )
            }
            Bound::Limited(limit) => writeln!(out, "{}", limit.dt),
        },
    };
    written.map_err(|source| CliError::Io {
        action: "write",
        path: PathBuf::from("<stdout>"),
        source,
    })
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// A temporary output file that disappears unless [`Staged::commit`] is called.
struct Staged {
    path: PathBuf,
    committed: bool,
}

impl Staged {
    fn create(dir: &Path, stem: &str) -> Result<(Staged, File), CliError> {
        for attempt in 0u32..100 {
            let path = dir.join(format!(".{stem}.{}.{attempt}.tmp", std::process::id()));
            match File::options().write(true).create_new(true).open(&path) {
                Ok(file) => {
                    return Ok((
                        Staged {
                            path,
                            committed: false,
                        },
                        file,
                    ))
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
                Err(source) => {
                    return Err(CliError::Io {
                        action: "create",
                        path,
                        source,
                    })
                }
            }
        }
        Err(CliError::Io {
            action: "create a temporary file in",
            path: dir.to_path_buf(),
            source: io::Error::from(io::ErrorKind::AlreadyExists),
        })
    }

    fn commit(mut self) {
        self.committed = true;
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.path);
        }
    }
}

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

/// Why one row cannot be evaluated: the column and a message.
fn row_params(
    record: &csv::StringRecord,
    columns: &[usize; 8],
) -> Result<Params, (String, String)> {
    let mut raw = RawParams::default();
    for (param, &column) in ParamName::ALL.iter().zip(columns) {
        let text = record.get(column).unwrap_or("").trim();
        let value: f64 = text
            .parse()
            .map_err(|_| (param.to_string(), format!("`{text}` is not a number")))?;
        raw.set(*param, value);
    }
    Params::new(raw).map_err(|e: ParamError| (e.name().to_string(), e.to_string()))
}

fn dt_text(value: Option<Value>) -> String {
    match value {
        None => "inf".to_string(),
        Some(v) => v.to_string(),
    }
}

fn run_batch(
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
        match row_params(&record, &columns) {
            Ok(params) => {
                let dt = dt_text(evaluator.dt(&params));
                record.push_field(&dt);
                writer
                    .write_record(&record)
                    .map_err(csv_error(&staged_name))?;
            }
            Err((column, message)) if skip_invalid => {
                skipped += 1;
                eprintln!("skipped row {row} (line {line}), column `{column}`: {message}");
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
        eprintln!("skipped {skipped} of {row} rows");
    }
    Ok(())
}
