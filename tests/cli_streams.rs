//! Standard output and standard error that fail: a reader that goes away
//! (`dtcheck … | head`) ends the program quietly, a full disk is an error
//! with a message and exit 1, and nothing panics.

use std::fs::File;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");

fn full_disk() -> Stdio {
    Stdio::from(
        File::options()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full exists on Linux"),
    )
}

/// Runs `args` with a standard output whose reader is already gone.
fn with_closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(BIN)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("dtcheck starts");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("dtcheck ends");
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_reader_that_goes_away_ends_every_command_quietly() {
    for args in [
        &["verify", "--format", "json"][..],
        &["verify"],
        &["mutate", "--max-mutants", "5"],
        &["limits"],
        &[
            "eval",
            "A=0.5",
            "B=0.5",
            "C=4",
            "H=1e-3",
            "sigma=0.0728",
            "nu=2",
            "eta=1e-3",
            "rho=998.2",
        ],
    ] {
        let (code, err) = with_closed_stdout(args);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?}: {err}");
    }
}

#[test]
fn a_full_disk_on_stdout_is_an_error_with_exit_1() {
    for args in [
        &["verify"][..],
        &["mutate", "--max-mutants", "5"],
        &["limits"],
    ] {
        let o = Command::new(BIN)
            .args(args)
            .stdout(full_disk())
            .stderr(Stdio::piped())
            .output()
            .expect("dtcheck runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("No space left on device"), "{args:?}: {err}");
    }
}

#[test]
fn a_full_disk_on_stderr_changes_nothing_but_the_messages() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .args(["report", "--mutants", "1", "--bench-points", "512", "--out"])
        .arg(&out)
        .stderr(full_disk())
        .output()
        .expect("dtcheck runs");
    assert_eq!(o.status.code(), Some(0));
    assert!(out.join("index.html").is_file());
    // A bad input still exits 2 although its message cannot be written.
    let o = Command::new(BIN)
        .args(["verify", "no-such-file.deriv"])
        .stderr(full_disk())
        .output()
        .expect("dtcheck runs");
    assert_eq!(o.status.code(), Some(2));
}
