//! The command line around the library: argument structs for clap, reading
//! and writing files, progress bars and exit codes. The library itself does
//! no I/O; everything that touches a file or a terminal lives here.

pub mod bench;
mod bench_formula;
pub mod eval;
pub mod limits;
pub mod mutate;
pub(crate) mod output;
pub mod report;
pub mod scene;
pub mod verify;

use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

/// Print a line on standard error, like `eprintln!`, but never panic: when
/// stderr is closed or on a full disk there is nowhere left to say so, and
/// the command's outcome (its exit code) must not change because of it.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::cli::write_stderr(format_args!($($arg)*))
    };
}
pub(crate) use say;

/// The body of [`say!`].
pub(crate) fn write_stderr(args: std::fmt::Arguments) {
    let _ = writeln!(std::io::stderr().lock(), "{args}");
}

/// Write `text` to standard output and flush it, so that a full disk is
/// noticed here. A closed pipe comes back as an error for which
/// [`CliError::is_broken_pipe`] holds, which `main` turns into a quiet exit.
pub(crate) fn write_stdout(text: &[u8]) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text)
        .and_then(|()| out.flush())
        .map_err(|source| CliError::Io {
            action: "write",
            path: PathBuf::from("<stdout>"),
            source,
        })
}

/// How results are printed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable text.
    #[default]
    Text,
    /// JSON for programs.
    Json,
}

/// Everything that can make a command fail.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The command line itself is wrong.
    #[error("{message}")]
    Usage {
        /// What is wrong.
        message: String,
        /// How to fix it, when known.
        hint: Option<String>,
    },
    /// A parameter value is out of its domain.
    #[error("invalid parameters")]
    Params(#[from] dtcheck::criterion::ParamError),
    /// A row of a CSV input cannot be evaluated.
    #[error("{path}: row {row} (line {line}), column `{column}`: {message}")]
    BadRow {
        /// The input file.
        path: String,
        /// The data row, counting from 1 after the header.
        row: u64,
        /// The line in the file.
        line: u64,
        /// The column at fault.
        column: String,
        /// What is wrong with its value.
        message: String,
    },
    /// The CSV input is malformed (or its header lacks columns).
    #[error("{path}: {message}")]
    BadInput {
        /// The input file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An input file named on the command line cannot be read.
    #[error("cannot read {path}")]
    Input {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Bad input at a place in a file (`file:line:column`, or the file).
    #[error("{location}: {message}")]
    Located {
        /// Where: `file:line:column`, or the file's name.
        location: String,
        /// What is wrong.
        message: String,
        /// How to fix it, when known.
        hint: Option<String>,
    },
    /// What was asked needs a certified derivation, and this one is not.
    #[error("{message}")]
    NotCertified {
        /// What is not certified.
        message: String,
        /// What to run to see why.
        hint: String,
    },
    /// Diagnostics already rendered (codes, spans, hints), printed as they are.
    #[error("{0}")]
    Rendered(String),
    /// `--skip-invalid` skipped rows (each listed as it was skipped); the
    /// others were written. Not a failure, but a distinct exit status (3).
    #[error("skipped {skipped} of {rows} rows")]
    RowsSkipped {
        /// The rows skipped.
        skipped: u64,
        /// The data rows of the input.
        rows: u64,
    },
    /// Reading or writing a file failed.
    #[error("cannot {action} {path}")]
    Io {
        /// What was being done ("read", "write", …).
        action: &'static str,
        /// The file involved.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl CliError {
    /// 2 for bad input or usage, 3 for skipped rows, 1 for anything else
    /// (I/O failures).
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::RowsSkipped { .. } => 3,
            CliError::Io { .. } | CliError::NotCertified { .. } => 1,
            _ => 2,
        }
    }

    /// Whether the reader of standard output went away (`dtcheck … | head`),
    /// which is not worth an error message.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Io { source, .. } if source.kind() == std::io::ErrorKind::BrokenPipe)
    }

    /// A suggestion to print after the error, if any.
    pub fn hint(&self) -> Option<&str> {
        match self {
            CliError::Usage { hint, .. } | CliError::Located { hint, .. } => hint.as_deref(),
            CliError::NotCertified { hint, .. } => Some(hint),
            _ => None,
        }
    }

    pub(crate) fn usage(message: impl Into<String>, hint: Option<String>) -> CliError {
        CliError::Usage {
            message: message.into(),
            hint,
        }
    }
}

/// `value` as pretty-printed JSON with a final newline.
pub(crate) fn json_text(value: &impl serde::Serialize) -> Result<String, CliError> {
    serde_json::to_string_pretty(value)
        .map(|mut text| {
            text.push('\n');
            text
        })
        .map_err(|e| CliError::Io {
            action: "encode as JSON",
            path: PathBuf::from("<the result>"),
            source: std::io::Error::other(e),
        })
}

/// A progress bar on a terminal, or a hidden one when stderr is piped, so
/// that logs and test output stay clean.
pub(crate) fn progress(len: u64, what: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let style = ProgressStyle::with_template(&format!(
        "{what} {{bar:40}} {{percent:>3}}% {{elapsed_precise}} eta {{eta}}"
    ))
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    ProgressBar::new(len).with_style(style)
}

/// Whether stdout is a terminal (richer text output).
pub(crate) fn stdout_is_terminal() -> bool {
    std::io::stdout().is_terminal()
}
