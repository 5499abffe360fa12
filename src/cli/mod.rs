//! Subcommands of the `dtcheck` binary. Each lives in its own file with its
//! clap arguments; this file only dispatches and maps errors to exit codes.

mod mutate;
mod verify;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Certify the derivation of a surface-tension time-step limiter with exact
/// arithmetic, and evaluate the criterion at any precision.
#[derive(Parser, Debug)]
#[command(name = "dtcheck", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Certify every step of a derivation (default: the built-in note).
    Verify(verify::VerifyArgs),
    /// Mutate the derivation and report how many mutants the checker catches.
    Mutate(mutate::MutateArgs),
}

/// Exit code for bad input or usage.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code when some step is refuted or unproved.
pub const EXIT_NOT_CERTIFIED: u8 = 1;

/// Run the parsed command line.
pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Verify(args) => verify::run(&args),
        Command::Mutate(args) => mutate::run(&args),
    }
}
