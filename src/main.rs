//! The `dtcheck` command line: argument parsing and exit codes only; the
//! commands live in `cli`. Exit codes: 0 success, 1 a step is not certified
//! (or an I/O failure), 2 bad input or usage.

use clap::{Parser, Subcommand};
use dtcheck::render::printable;
use std::process::ExitCode;

mod cli;

#[derive(Parser)]
#[command(name = "dtcheck", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Certify every step of a derivation (default: the note, built in).
    #[command(
        after_help = "Exit status: 0 every step and limit certified, 1 something is \
        not (refuted, unproved, dimensions), 2 bad input or usage."
    )]
    Verify(cli::verify::VerifyArgs),
    /// Write the HTML report: the certified note, its limits, the
    /// speed/accuracy trade and the figures (default: reports/out/).
    #[command(
        after_help = "Exit status: 0 written and everything certified, 1 written but \
        not everything certified (or an output error; the previous report is then kept), 2 bad \
        input or usage."
    )]
    Report(cli::report::ReportArgs),
    /// Mutate the derivation and report how many mutants the checker catches.
    #[command(
        after_help = "Exit status: 0 the derivation is certified and the score (caught \
        over mutants that can be caught; equivalent mutants and mutants of given steps nothing \
        uses are excluded) reaches 98%, 1 otherwise, 2 bad input or usage."
    )]
    Mutate(cli::mutate::MutateArgs),
    /// Evaluate the time-step bound (1.9) for one parameter set or a CSV file.
    #[command(
        after_help = "Exit status: 0 every row written, 1 an I/O failure (reading the input or \
        writing the output), 2 bad input or usage (a bad row without --skip-invalid, an output \
        that is the input), 3 with --skip-invalid: rows were skipped (each listed on stderr with \
        its line, then \"skipped N of M rows\") and all the others written.\n\n\
        CSV input: one row per line (LF or CRLF; a byte-order mark is dropped; empty lines are \
        not rows). A field may be quoted, with \"\" for a quote inside, but cannot span lines; \
        any other quote is an error at its line and column.\n\n\
        Output: standard output, a FIFO or a device (--output /dev/stdout, a named pipe) is \
        streamed row by row, so an error stops it part-way. --output FILE is all-or-nothing: \
        the rows go to .FILE.dtcheck-tmp-PID beside FILE, which is renamed over FILE (keeping \
        its mode) only when every row is written, and is removed on an error, SIGINT, SIGTERM \
        or SIGHUP (after a SIGKILL, by the next run writing FILE). A symlink is followed and \
        kept; a directory, or the input itself through any link, is refused."
    )]
    Eval(cli::eval::EvalArgs),
    /// Time every arithmetic and measure its error against MPFR.
    #[command(
        after_help = "Exit status: 0 measured, 1 an output error, 2 usage (an option \
        outside its range)."
    )]
    Bench(cli::bench::BenchArgs),
    /// Show the approach to eta -> 0 and eta -> inf at several precisions.
    Limits(cli::limits::LimitsArgs),
    /// Evaluate scene files: Δt per spacing, regime, precision, published criteria.
    Scene(cli::scene::SceneArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            // clap uses 0 for --help/--version and 2 for usage errors.
            return ExitCode::from(e.exit_code() as u8);
        }
    };
    // Each command returns whether everything it checks holds (the commands
    // that check nothing return `()`, which counts as yes).
    let result = match cli.command {
        Command::Verify(args) => cli::verify::run(&args),
        Command::Mutate(args) => cli::mutate::run(&args),
        Command::Report(args) => cli::report::run(args).inspect(|&certified| {
            if !certified {
                cli::say!("dtcheck: the report was written, but not everything is certified");
            }
        }),
        Command::Eval(args) => cli::eval::run(args).map(|()| true),
        Command::Bench(args) => cli::bench::run(args).map(|()| true),
        Command::Limits(args) => cli::limits::run(args).map(|()| true),
        Command::Scene(args) => cli::scene::run(args).map(|()| true),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        // The reader of standard output went away (`dtcheck … | head`): as
        // ripgrep does, end quietly.
        Err(error) if error.is_broken_pipe() => ExitCode::SUCCESS,
        // Not a failure: the skipped rows were listed and the others written.
        Err(skipped @ cli::CliError::RowsSkipped { .. }) => {
            cli::say!("{skipped}");
            ExitCode::from(skipped.exit_code() as u8)
        }
        Err(cli::CliError::Rendered(diagnostics)) => {
            cli::write_stderr(format_args!("{}", diagnostics.trim_end()));
            ExitCode::from(2)
        }
        Err(error) => {
            // Messages quote file names and file contents: print them safely.
            let safe = |text: String| printable(&text).into_owned();
            cli::say!("error: {}", safe(error.to_string()));
            let mut cause = std::error::Error::source(&error);
            while let Some(e) = cause {
                cli::say!("  caused by: {}", safe(e.to_string()));
                cause = e.source();
            }
            if let Some(hint) = error.hint() {
                cli::say!("  hint: {}", safe(hint.to_string()));
            }
            ExitCode::from(error.exit_code() as u8)
        }
    }
}
