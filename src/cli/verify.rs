//! `dtcheck verify`: certify a derivation and print the report.

use super::{write_stdout, CliError, Format};
use clap::Args;
use dtcheck::check::{check, Options};
use dtcheck::render::{render_diagnostics, render_report, render_stability};
use std::io::IsTerminal;
use std::path::PathBuf;

/// The note's derivation, built into the binary so `verify` works anywhere.
pub const BUILTIN_NOTE: &str = include_str!("../../derivation/surface-tension.deriv");
/// The name the built-in note is reported under.
pub const BUILTIN_NAME: &str = "derivation/surface-tension.deriv";

/// Arguments of `dtcheck verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    /// Derivation file (default: the note, built in).
    pub file: Option<PathBuf>,
    /// Output format (`json`: schema in docs/verify-json.md).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Precision of the numeric cross-check, in bits (53 to 8192; the note
    /// takes about 6 s with 10000 points at 8192 bits).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(53..=8192))]
    pub precision: u32,
    /// Random points per step in the numeric cross-check (1 to 10000).
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u64).range(1..=10000))]
    pub points: u64,
    /// Seed of the numeric cross-check.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Read a derivation named on the command line, or the built-in note:
/// its display name and its text.
pub fn read_source(file: &Option<PathBuf>) -> Result<(String, String), CliError> {
    match file {
        None => Ok((BUILTIN_NAME.to_string(), BUILTIN_NOTE.to_string())),
        Some(path) => {
            let bytes = std::fs::read(path).map_err(|source| CliError::Input {
                path: path.clone(),
                source,
            })?;
            let name = path.display().to_string();
            // A byte-order mark is not part of the text: dropped here, the
            // columns of line 1 count from the first real character.
            String::from_utf8(bytes)
                .map(|text| match text.strip_prefix('\u{feff}') {
                    Some(rest) => (name.clone(), rest.to_string()),
                    None => (name.clone(), text),
                })
                .map_err(|e| not_utf8(&name, e.as_bytes(), e.utf8_error().valid_up_to()))
        }
    }
}

/// The error for a file that is not UTF-8 text, at the first bad byte.
pub(crate) fn not_utf8(name: &str, bytes: &[u8], valid_up_to: usize) -> CliError {
    let before = &bytes[..valid_up_to];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    // Columns count characters, and everything before the bad byte is valid.
    let column = std::str::from_utf8(&before[line_start..]).map_or(1, |t| t.chars().count() + 1);
    CliError::Located {
        location: format!("{name}:{line}:{column}"),
        message: format!(
            "the file is not UTF-8 text (byte 0x{:02x} at offset {valid_up_to})",
            bytes[valid_up_to]
        ),
        hint: Some("save the file as UTF-8 plain text".to_string()),
    }
}

/// Read and parse a derivation that has at least one step; on failure, the
/// error says why (diagnostics with file:line:column) and is bad input.
pub fn load(
    file: &Option<PathBuf>,
) -> Result<(String, dtcheck::syntax::ast::Derivation), CliError> {
    load_with_source(file).map(|(name, _, derivation)| (name, derivation))
}

/// [`load`], also returning the text the derivation was parsed from.
pub fn load_with_source(
    file: &Option<PathBuf>,
) -> Result<(String, String, dtcheck::syntax::ast::Derivation), CliError> {
    let (name, source) = read_source(file)?;
    let derivation = dtcheck::syntax::parse(&source).map_err(|diags| {
        let color = std::io::stderr().is_terminal();
        CliError::Rendered(render_diagnostics(&name, &source, &diags, color))
    })?;
    if derivation.steps.is_empty() {
        return Err(CliError::Located {
            location: name,
            message: "the derivation declares no steps, so there is nothing to certify".to_string(),
            hint: Some(
                "a step reads `step ID \"title\" RELATION from PREMISES by RULE` (see \
                 derivation/README.md)"
                    .to_string(),
            ),
        });
    }
    Ok((name, source, derivation))
}

/// Run `dtcheck verify`; returns whether every step and limit is certified.
pub fn run(args: &VerifyArgs) -> Result<bool, CliError> {
    let (_, derivation) = load(&args.file)?;
    let options = Options {
        precision: args.precision,
        points: args.points as usize,
        seed: args.seed,
        ..Options::default()
    };
    // The schemes' stability chains are a derivation of their own: checked
    // beside the note's, on the other core.
    let (mut report, stability) = std::thread::scope(|scope| {
        let model = scope.spawn(|| dtcheck::model::analyse(&derivation, &options));
        let report = check(&derivation, &options);
        (report, model.join().ok().flatten())
    });
    let mut stability = stability;
    if let Some(s) = &mut stability {
        report.findings.append(&mut s.findings);
    }
    let certified = report.all_certified() && stability.as_ref().is_none_or(|s| s.all_certified());
    let text = match args.format {
        Format::Text => {
            let color = std::io::stdout().is_terminal();
            let mut text = render_report(&report, color);
            if let Some(s) = &stability {
                text.push_str(&render_stability(s, color));
            }
            text
        }
        Format::Json => super::json_text(&VerifyOutput {
            report: &report,
            stability: stability.as_ref(),
        })?,
    };
    write_stdout(text.as_bytes())?;
    Ok(certified)
}

/// The JSON document of `verify`: the checker's report, and the stability
/// analysis of the derivation's schemes (`null` when it declares none).
#[derive(serde::Serialize)]
struct VerifyOutput<'a> {
    #[serde(flatten)]
    report: &'a dtcheck::check::Report,
    stability: Option<&'a dtcheck::model::StabilityReport>,
}
