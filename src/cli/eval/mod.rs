//! `dtcheck eval`: the bound for one parameter set given as `NAME=VALUE`
//! words (this file), or for every row of a CSV file (`batch`, which reads
//! it with `records`; for the note in `f64`, `f64-naive` and `correct`,
//! `pipeline`, which evaluates blocks of rows with the batch kernels in
//! `block` on two threads).

mod batch;
mod block;
mod columns;
pub(crate) mod formula;
mod inputs;
mod pipeline;
mod records;

use super::{stdout_is_terminal, CliError, Format};
use dtcheck::criterion::{
    read_binary64, Arithmetic, Bound, Evaluator, ParamName, Point, Regime, Value,
};
use std::io::{self, Write};
use std::path::PathBuf;

/// Arguments of `dtcheck eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// The parameters as NAME=VALUE: A, B, C, H, sigma, nu, eta, rho.
    #[arg(
        value_name = "NAME=VALUE",
        long_help = "The parameters as NAME=VALUE: A, B, C, H, sigma, nu, eta, rho.\n\
        A value may carry a unit (H=1mm, sigma=72.8mN/m, eta=1mPa*s, rho=998.2kg/m^3; quote it \
        when it has a space: \"eta=1 mPa s\"); a bare number is in SI units. nu may be given as \
        dimensions=1, 2 or 3 (nu = dimensions - 1). A, B and C default to 0.5, 0.5 and 4, as in \
        scenes: A is the fraction of the disturbance D a particle may travel in one step, B the \
        fraction of H over which the pressure drops to zero, C the central coefficient of the \
        discrete Laplacian in units of 1/H^2 (2 for the 1-D three-point stencil, 4 for the 2-D \
        five-point one, 6 for the 3-D seven-point one)."
    )]
    pub params: Vec<String>,
    /// The arithmetic: f32, f64-naive, f64, dd, correct, mpfr:BITS, interval:BITS.
    #[arg(
        long,
        default_value = "f64",
        long_help = "The arithmetic: f32, f64-naive, f64, dd, correct, mpfr:BITS, interval:BITS.\n\
        dd, mpfr:BITS and interval:BITS read every value as typed, exactly (0.1 is one tenth; \
        an interval encloses it). f64-naive, f64 and correct read the nearest binary64 (correct \
        is the correctly rounded bound at those binary64 inputs); f32 reads the binary64 and \
        rounds it to binary32. These refuse (exit 2, or a bad row in CSV) a value that would \
        become 0 or infinity, such as sigma=1e-400."
    )]
    pub arith: Arithmetic,
    /// Output format for a single evaluation (the batch mode writes CSV).
    #[arg(
        long,
        value_enum,
        default_value_t = Format::Text,
        conflicts_with = "input",
        long_help = "Output format for a single evaluation (the batch mode writes CSV).\n\
        text: Δt alone when piped, with b, c, Z and the regime on a terminal; `none` when \
        there is no surface-tension limit (sigma*nu = 0).\n\
        json: {\"status\": \"limited\" or \"no_limit\", \"limited\": bool, \"dt\": decimal \
        string or null, \"dt_f64\": number or null (null also when Δt lies outside the binary64 \
        range), \"b\", \"c\", \"z\": decimal strings, null when outside the arithmetic's \
        range, \"regime\", \"unit\": \"s\", \"defaults\": the defaults used, e.g. \
        [\"A = 0.5\"]}.\n\
        A Δt that overflows or underflows in the chosen arithmetic is never printed as a \
        number: it is an error (exit 2) that suggests --arith mpfr:BITS. In CSV the dt column \
        holds `none` when there is no limit, and such a Δt makes the row bad (column `dt`)."
    )]
    pub format: Format,
    /// Evaluate every row of this CSV file (header names the columns).
    #[arg(long, conflicts_with = "params")]
    pub input: Option<PathBuf>,
    /// Evaluate the `result` this derivation file declares instead of the
    /// note's (1.9): NAME=VALUE words (or CSV columns) name its symbols. The
    /// derivation must be certified (exit 1 otherwise).
    #[arg(long, value_name = "FILE")]
    pub derivation: Option<PathBuf>,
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
    /// A value for every row of the input, as NAME=VALUE with an optional
    /// unit (`--set A=0.5 --set "H=1 mm" --set dimensions=3`); repeatable.
    /// A value the input also has as a column is an error.
    #[arg(long = "set", value_name = "NAME=VALUE", requires = "input")]
    pub set: Vec<inputs::Setting>,
    /// The columns added to each row, in order, from dt, b, c, Z, regime
    /// (`--columns dt,Z,regime`; default: dt). Only dt alone takes the
    /// two-thread fast path of f64, f64-naive and correct.
    #[arg(
        long,
        value_name = "LIST",
        requires = "input",
        conflicts_with = "derivation"
    )]
    pub columns: Option<columns::OutputColumns>,
    /// Print at most N significant digits of each number (rounded to
    /// nearest; an interval's ends outward, so it still encloses the
    /// result). For mpfr:BITS, interval:BITS and dd, which otherwise print
    /// every digit their precision holds; 1 to 100000.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub digits: Option<u32>,
}

/// Runs `dtcheck eval`.
pub fn run(args: EvalArgs) -> Result<(), CliError> {
    let certified = args.derivation.as_deref().map(formula::load).transpose()?;
    let digits = args.digits.map(|d| d as usize);
    if certified.is_some() && digits.is_some() {
        return Err(CliError::usage(
            "--digits applies to the note's (1.9), not yet to a derivation's result",
            Some(
                "drop --digits; a derivation's result prints every digit its arithmetic holds"
                    .into(),
            ),
        ));
    }
    let columns = args.columns.clone().unwrap_or_default();
    match (&args.input, &certified) {
        (Some(input), Some(certified)) => batch::run_batch(
            input,
            args.output.as_deref(),
            &mut formula::FormulaRows::new(certified, args.arith),
            &args.set,
            args.skip_invalid,
        ),
        (Some(input), None)
            if block::has_fast_path(args.arith) && columns.is_dt_only() && digits.is_none() =>
        {
            pipeline::run(
                input,
                args.output.as_deref(),
                args.arith,
                &args.set,
                args.skip_invalid,
            )
        }
        (Some(input), None) => batch::run_batch(
            input,
            args.output.as_deref(),
            &mut batch::NoteRows::new(args.arith, columns, digits),
            &args.set,
            args.skip_invalid,
        ),
        (None, Some(certified)) => {
            formula::run_single(certified, &args.params, args.arith, args.format)
        }
        (None, None) => run_single(&args),
    }
}

/// The eight values as typed (in SI, a unit converted exactly), in the
/// order of [`ParamName::ALL`], and the defaults used for A, B and C.
fn parse_words(words: &[String]) -> Result<([String; 8], Vec<String>), CliError> {
    let wanted = batch::NoteRows::note_wanted();
    let mut texts: [Option<String>; 8] = Default::default();
    for word in words {
        let Some((name, value)) = word.split_once('=') else {
            return Err(CliError::usage(
                format!("`{word}` is not of the form NAME=VALUE"),
                Some("write e.g. H=1e-3".to_string()),
            ));
        };
        let name = name.trim();
        let dimensions = name == inputs::DIMENSIONS;
        let param = if dimensions {
            ParamName::Nu
        } else {
            let Some(param) = ParamName::from_name(name) else {
                let hint = match ParamName::suggest(name) {
                    Some(p) => format!("did you mean `{p}`?"),
                    None => "the parameters are A, B, C, H, sigma, nu (or dimensions), eta, rho"
                        .to_string(),
                };
                return Err(CliError::usage(
                    format!("unknown parameter `{name}`"),
                    Some(hint),
                ));
            };
            param
        };
        let k = ParamName::ALL
            .iter()
            .position(|&p| p == param)
            .expect("every name is listed");
        if texts[k].is_some() {
            return Err(CliError::usage(
                if param == ParamName::Nu {
                    "nu is given twice (nu and dimensions are the same value; keep one)".to_string()
                } else {
                    format!("parameter `{param}` is given twice")
                },
                None,
            ));
        }
        let value = value.trim();
        let text = if dimensions {
            inputs::nu_from_dimensions(value)
                .map_err(|m| CliError::usage(m, None))?
                .to_string()
        } else {
            if read_binary64(value).is_ok() {
                value.to_string()
            } else if !value.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) {
                // A word that is no number is named before any missing one.
                return Err(CliError::usage(
                    format!("`{value}` is not a number (parameter `{param}`)"),
                    None,
                ));
            } else {
                inputs::constant_text(&wanted[k], value).map_err(|m| CliError::usage(m, None))?
            }
        };
        texts[k] = Some(text);
    }
    let mut defaults = Vec::new();
    for (text, w) in texts.iter_mut().zip(&wanted) {
        if text.is_none() {
            if let Some(default) = &w.default {
                *text = Some(default.clone());
                defaults.push(format!("{} = {default}", w.name));
            }
        }
    }
    let missing: Vec<&str> = ParamName::ALL
        .into_iter()
        .zip(&texts)
        .filter(|(_, t)| t.is_none())
        .map(|(p, _)| p.as_str())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::usage(
            format!("missing parameter(s): {}", missing.join(", ")),
            Some(
                "example: dtcheck eval H=1mm sigma=72.8mN/m dimensions=3 eta=1mPa*s rho=998.2 \
                 (A, B and C default to 0.5, 0.5 and 4)"
                    .to_string(),
            ),
        ));
    }
    Ok((texts.map(|t| t.expect("none is missing")), defaults))
}

/// b, c or Z as printed, or why there is no number to print: `overflow`
/// or `underflow` in the arithmetic (a scale is zero only without
/// viscosity, when `may_be_zero`).
fn scale(value: &Value, may_be_zero: bool) -> Result<String, &'static str> {
    if value.is_nan() || !value.is_finite() {
        Err("overflow")
    } else if value.is_zero() && !may_be_zero {
        Err("underflow")
    } else {
        Ok(value.to_string())
    }
}

fn run_single(args: &EvalArgs) -> Result<(), CliError> {
    let (texts, defaults) = parse_words(&args.params)?;
    let digits = args.digits.map(|d| d as usize);
    let print = |v: &Value| match digits {
        Some(d) => v.to_string_digits(d),
        None => v.to_string(),
    };
    let refused = |e: &dyn std::fmt::Display| CliError::usage(e.to_string(), None);
    let point =
        Point::read(args.arith, texts.each_ref().map(String::as_str)).map_err(|e| refused(&e))?;
    let inviscid = point.is_inviscid();
    let mut evaluator = Evaluator::new(args.arith);
    let bound = evaluator.bound_at(&point).map_err(|e| refused(&e))?;
    let mut out = io::stdout().lock();
    let written = match args.format {
        Format::Json => {
            let json = match &bound {
                Bound::NoLimit => serde_json::json!({
                    "arith": args.arith.to_string(),
                    "status": "no_limit",
                    "limited": false,
                    "dt": null,
                    "dt_f64": null,
                    "defaults": defaults,
                }),
                Bound::Limited(limit) => {
                    let z = limit.z.to_f64();
                    let json_scale = |v: &Value, may_be_zero| match scale(v, may_be_zero) {
                        Ok(_) => serde_json::json!(print(v)),
                        Err(_) => serde_json::Value::Null,
                    };
                    serde_json::json!({
                        "arith": args.arith.to_string(),
                        "status": "limited",
                        "limited": true,
                        "dt": print(&limit.dt),
                        "unit": "s",
                        "dt_f64": binary64_or_null(limit.dt.to_f64()),
                        "b": json_scale(&limit.b, inviscid),
                        "c": json_scale(&limit.c, false),
                        "z": json_scale(&limit.z, inviscid),
                        "regime": Regime::from_z(z).as_str(),
                        "defaults": defaults,
                    })
                }
            };
            writeln!(out, "{json:#}")
        }
        Format::Text => match &bound {
            Bound::NoLimit if stdout_is_terminal() => {
                writeln!(out, "dt = none (no surface-tension limit: sigma*nu = 0)")
            }
            Bound::NoLimit => writeln!(out, "none"),
            Bound::Limited(limit) if stdout_is_terminal() => {
                let z = limit.z.to_f64();
                let text_scale = |v: &Value, may_be_zero| {
                    scale(v, may_be_zero)
                        .map(|_| print(v))
                        .unwrap_or_else(|why| {
                            format!(
                                "{why} (outside the range of {}; use --arith mpfr:BITS)",
                                args.arith
                            )
                        })
                };
                let defaults_line = if defaults.is_empty() {
                    String::new()
                } else {
                    format!("\n(defaults: {}, as in scenes)", defaults.join(", "))
                };
                writeln!(
                    out,
                    "dt     = {} s   [{}]\nb      = {}   (viscous time scale ABCηH/(σν), s)\nc      = {}   (capillary scale ABρH³/(σν), s²)\nZ      = {}   (b/(2√c))\nregime = {}{defaults_line}",
                    print(&limit.dt),
                    args.arith,
                    text_scale(&limit.b, inviscid),
                    text_scale(&limit.c, false),
                    text_scale(&limit.z, inviscid),
                    Regime::from_z(z).as_str()
                )
            }
            Bound::Limited(limit) => writeln!(out, "{}", print(&limit.dt)),
        },
    };
    written.map_err(|source| CliError::Io {
        action: "write",
        path: PathBuf::from("<stdout>"),
        source,
    })
}

/// A number when `x` is a positive finite binary64, `null` otherwise (a
/// Δt of MPFR beyond the binary64 range has no binary64 to give).
fn binary64_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() && x != 0.0 {
        serde_json::json!(x)
    } else {
        serde_json::Value::Null
    }
}
