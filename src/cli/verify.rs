//! `dtcheck verify`: certify a derivation and print the report.

use super::Format;
use clap::Args;
use dtcheck::check::{check, Options};
use dtcheck::render::{render_diagnostics, render_report};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// The note's derivation, built into the binary so `verify` works anywhere.
pub const BUILTIN_NOTE: &str = include_str!("../../derivation/surface-tension.deriv");
/// The name the built-in note is reported under.
pub const BUILTIN_NAME: &str = "derivation/surface-tension.deriv";

/// Exit code for bad input or usage.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code when some step is refuted or unproved.
pub const EXIT_NOT_CERTIFIED: u8 = 1;

/// Arguments of `dtcheck verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    /// Derivation file (default: the note, built in).
    pub file: Option<PathBuf>,
    /// Output format (`json`: schema in docs/verify-json.md).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Precision of the numeric cross-check, in bits (53 to 65536).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(53..=65536))]
    pub precision: u32,
    /// Random points per step in the numeric cross-check (1 to 10000).
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u64).range(1..=10000))]
    pub points: u64,
    /// Seed of the numeric cross-check.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Read a derivation named on the command line, or the built-in note.
pub fn read_source(file: &Option<PathBuf>) -> Result<(String, String), String> {
    match file {
        None => Ok((BUILTIN_NAME.to_string(), BUILTIN_NOTE.to_string())),
        Some(path) => {
            let bytes = std::fs::read(path)
                .map_err(|e| format!("error: cannot read {}: {e}", path.display()))?;
            let name = path.display().to_string();
            String::from_utf8(bytes)
                .map(|text| (name.clone(), text))
                .map_err(|e| not_utf8(&name, e.as_bytes(), e.utf8_error().valid_up_to()))
        }
    }
}

/// The error for a file that is not UTF-8 text, at the first bad byte.
fn not_utf8(name: &str, bytes: &[u8], valid_up_to: usize) -> String {
    let before = &bytes[..valid_up_to];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    // Columns count characters, and everything before the bad byte is valid.
    let column = std::str::from_utf8(&before[line_start..]).map_or(1, |t| t.chars().count() + 1);
    format!(
        "error: {name}:{line}:{column}: the file is not UTF-8 text (byte 0x{:02x} at offset \
         {valid_up_to})\n  hint: a derivation is a plain text file; save it as UTF-8",
        bytes[valid_up_to]
    )
}

/// Read and parse a derivation; on failure, print why (diagnostics with
/// file:line:column) and give the exit code for bad input.
pub fn load(file: &Option<PathBuf>) -> Result<dtcheck::syntax::ast::Derivation, ExitCode> {
    let (name, source) = read_source(file).map_err(|e| {
        eprintln!("{e}");
        ExitCode::from(EXIT_BAD_INPUT)
    })?;
    let derivation = dtcheck::syntax::parse(&source).map_err(|diags| {
        let color = std::io::stderr().is_terminal();
        eprint!("{}", render_diagnostics(&name, &source, &diags, color));
        ExitCode::from(EXIT_BAD_INPUT)
    })?;
    if derivation.steps.is_empty() {
        eprintln!(
            "error: {name} declares no steps, so there is nothing to certify\n  \
             hint: a step reads `step ID \"title\" RELATION from PREMISES by RULE` (see derivation/README.md)"
        );
        return Err(ExitCode::from(EXIT_BAD_INPUT));
    }
    Ok(derivation)
}

/// Run `dtcheck verify`.
pub fn run(args: &VerifyArgs) -> ExitCode {
    let derivation = match load(&args.file) {
        Ok(d) => d,
        Err(code) => return code,
    };
    let options = Options {
        precision: args.precision,
        points: args.points as usize,
        seed: args.seed,
        ..Options::default()
    };
    let report = check(&derivation, &options);
    match args.format {
        Format::Text => print!(
            "{}",
            render_report(&report, std::io::stdout().is_terminal())
        ),
        Format::Json => match serde_json::to_string_pretty(&report) {
            Ok(s) => println!("{s}"),
            Err(e) => {
                eprintln!("error: cannot encode the report: {e}");
                return ExitCode::from(EXIT_BAD_INPUT);
            }
        },
    }
    if report.all_certified() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_NOT_CERTIFIED)
    }
}
