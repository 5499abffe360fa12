//! `dtcheck mutate`: the mutation self-test of the checker on a derivation.
//!
//! Exit code 0 when the derivation itself is certified and the score (caught
//! over the mutants that could be caught) reaches 98%, 1 otherwise, 2 for
//! bad input. A progress bar counts the mutants on a terminal.

use super::{progress, write_stdout, CliError};
use clap::{Args, ValueEnum};
use dtcheck::mutate::{mutate_with, text, MutateOptions};
use indicatif::ProgressBar;
use std::path::PathBuf;

/// Output format.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    /// Summary, tables and survivors for people.
    Text,
    /// One JSON document (fields in derivation/README.md).
    Json,
}

/// Arguments of `dtcheck mutate`.
#[derive(Args, Debug)]
pub struct MutateArgs {
    /// Derivation file (default: the note, built in).
    pub file: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Largest number of mutants to check (1 to 100000); when more are
    /// generated, a sample stratified over steps and operators.
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub max_mutants: u64,
    /// Seed of the sample of mutants (any integer from 0 to 2^64 - 1).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Run `dtcheck mutate`; returns whether the derivation is certified and
/// the score reaches its threshold.
pub fn run(args: &MutateArgs) -> Result<bool, CliError> {
    let (_, derivation) = super::verify::load(&args.file)?;
    let options = MutateOptions {
        max_mutants: args.max_mutants as usize,
        seed: args.seed,
        ..MutateOptions::default()
    };
    // The bar is made once the run knows how many mutants it will check.
    let mut bar: Option<ProgressBar> = None;
    let report = mutate_with(&derivation, &options, |p| {
        bar.get_or_insert_with(|| progress(p.total as u64, "mutants"))
            .set_position(p.checked as u64);
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let text = match args.format {
        Format::Text => text::render(&report),
        Format::Json => super::json_text(&report)?,
    };
    write_stdout(text.as_bytes())?;
    Ok(report.passed())
}
