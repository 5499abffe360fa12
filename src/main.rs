//! The `dtcheck` command line: reads files, calls the library, renders the
//! results and sets the exit code (0 success, 1 a step is not certified,
//! 2 bad input or usage).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    cli::run(args)
}
