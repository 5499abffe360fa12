//! Where a report came from: when it was made, by which build of dtcheck
//! (version, commit, compiler, GMP and MPFR), on which processor, with
//! which command line, from which derivation file (its SHA-256 and the
//! line of each step), and the note it checks.
//!
//! What only the build knows (commit, compiler) is recorded by `build.rs`;
//! what only the run knows (the time, the processor, the command line, the
//! file's bytes) is handed in by the command line, which does the I/O.

use crate::syntax::ast::Derivation;
use serde::Serialize;
use sha2::{Digest, Sha256};

/// The provenance of one report.
#[derive(Clone, Debug, Serialize)]
pub struct Provenance {
    /// When the report was made, UTC, `2026-12-20 12:24:42 UTC`.
    pub date: String,
    /// dtcheck's version.
    pub version: String,
    /// The commit dtcheck was built from (`unknown` outside a checkout).
    pub commit: String,
    /// The compiler that built it.
    pub rustc: String,
    /// The GMP version linked in.
    pub gmp: String,
    /// The MPFR version linked in.
    pub mpfr: String,
    /// The processor, as the operating system names it.
    pub cpu: String,
    /// The command line, its arguments quoted where needed.
    pub command_line: String,
    /// The derivation file's SHA-256, hexadecimal.
    pub derivation_sha256: String,
    /// Each step's id and the line of the derivation file it starts on.
    pub step_lines: Vec<(String, usize)>,
}

/// What the run knows of itself.
pub struct Run<'a> {
    /// Seconds since 1970-01-01 00:00 UTC.
    pub unix_seconds: u64,
    /// The processor's name.
    pub cpu: &'a str,
    /// The program's arguments, the program first.
    pub args: &'a [String],
}

impl Provenance {
    /// The provenance of a report on `derivation`, parsed from `source`.
    pub fn new(source: &str, derivation: &Derivation, run: Run<'_>) -> Provenance {
        Provenance {
            date: utc_date(run.unix_seconds),
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: env!("DTCHECK_COMMIT").to_string(),
            rustc: env!("DTCHECK_RUSTC").to_string(),
            gmp: format!(
                "{}.{}.{}",
                gmp_mpfr_sys::gmp::VERSION,
                gmp_mpfr_sys::gmp::VERSION_MINOR,
                gmp_mpfr_sys::gmp::VERSION_PATCHLEVEL
            ),
            mpfr: format!(
                "{}.{}.{}",
                gmp_mpfr_sys::mpfr::VERSION_MAJOR,
                gmp_mpfr_sys::mpfr::VERSION_MINOR,
                gmp_mpfr_sys::mpfr::VERSION_PATCHLEVEL
            ),
            cpu: run.cpu.to_string(),
            command_line: command_line(run.args),
            derivation_sha256: sha256_hex(source.as_bytes()),
            step_lines: derivation
                .steps
                .iter()
                .map(|s| (s.id.value.clone(), line_of(source, s.span.start)))
                .collect(),
        }
    }

    /// The line of the derivation file step `id` starts on.
    pub fn line_of_step(&self, id: &str) -> Option<usize> {
        self.step_lines
            .iter()
            .find(|(step, _)| step == id)
            .map(|(_, line)| *line)
    }
}

/// The SHA-256 of `bytes`, in lower-case hexadecimal.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The 1-based line of byte offset `at` in `source`.
fn line_of(source: &str, at: usize) -> usize {
    let at = at.min(source.len());
    source.as_bytes()[..at]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// `args` as one line a shell would read back: an argument with a space,
/// a quote or another shell character is single-quoted.
fn command_line(args: &[String]) -> String {
    let plain = |a: &str| {
        !a.is_empty()
            && a.chars()
                .all(|c| c.is_alphanumeric() || "-_./:=,+@%".contains(c))
    };
    args.iter()
        .map(|a| {
            if plain(a) {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `unix_seconds` as a UTC date and time (the proleptic Gregorian
/// calendar; Howard Hinnant's days-to-civil algorithm).
fn utc_date(unix_seconds: u64) -> String {
    let days = (unix_seconds / 86_400) as i64;
    let secs = unix_seconds % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_the_calendars() {
        assert_eq!(utc_date(0), "1970-01-01 00:00:00 UTC");
        // 2000-02-29, a leap day of a century divisible by 400.
        assert_eq!(utc_date(951_782_400 + 3_723), "2000-02-29 01:02:03 UTC");
        assert_eq!(utc_date(1_798_720_000), "2026-12-31 12:26:40 UTC");
    }

    #[test]
    fn sha256_is_the_standard_one() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn command_lines_quote_what_a_shell_would_split() {
        let args: Vec<String> = ["dtcheck", "report", "--out", "my dir", "it's"]
            .map(String::from)
            .to_vec();
        assert_eq!(
            command_line(&args),
            r"dtcheck report --out 'my dir' 'it'\''s'"
        );
    }
}
