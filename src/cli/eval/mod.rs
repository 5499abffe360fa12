//! `dtcheck eval`: the bound for one parameter set given as `NAME=VALUE`
//! words (this file), or for every row of a CSV file (`batch`, which reads
//! it with `records`).

mod batch;
mod records;

use super::{stdout_is_terminal, CliError, Format};
use dtcheck::criterion::{Arithmetic, Bound, Evaluator, ParamName, Params, RawParams, Regime};
use std::io::{self, Write};
use std::path::PathBuf;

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
    /// Where to write the CSV result (default: standard output, streamed row
    /// by row). A file is replaced only once every row is written; a FIFO or
    /// a device is written through; a symlink is followed; the input is refused.
    #[arg(long, requires = "input")]
    pub output: Option<PathBuf>,
    /// Write the good rows and list the bad ones (bad values, malformed
    /// quoting, short, long, blank and non-UTF-8 rows) on stderr instead of
    /// stopping; exit status 3 if any row was skipped.
    #[arg(long, requires = "input")]
    pub skip_invalid: bool,
}

/// Runs `dtcheck eval`.
pub fn run(args: EvalArgs) -> Result<(), CliError> {
    match &args.input {
        Some(input) => {
            batch::run_batch(input, args.output.as_deref(), args.arith, args.skip_invalid)
        }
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
