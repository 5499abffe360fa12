//! Every numeric option has a documented range, and a value beyond it is a
//! usage error (exit 2) before any work starts: no allocation abort, no
//! silent adjustment, no run that cannot finish.

use std::process::{Command, Output};

fn dtcheck(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("dtcheck runs")
}

fn refused(args: &[&str]) -> String {
    let out = dtcheck(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    stderr
}

fn help(command: &str) -> String {
    let out = dtcheck(&[command, "--help"]);
    assert_eq!(out.status.code(), Some(0));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn bench_points_beyond_their_range_are_refused_not_raised_or_aborted() {
    for bad in ["0", "511", "1000001", "100000000000", "-5"] {
        let message = refused(&["bench", &format!("--points={bad}")]);
        assert!(message.contains("--points"), "{message}");
    }
    let text = help("bench");
    assert!(text.contains("512") && text.contains("1000000"), "{text}");
}

#[test]
fn bench_reference_bits_are_bounded_alone_and_with_the_points() {
    for bad in ["2047", "16385", "1000000"] {
        refused(&["bench", "--reference-bits", bad]);
    }
    let message = refused(&["bench", "--points", "1000000", "--reference-bits", "4096"]);
    assert!(message.contains("256 MB"), "{message}");
    assert!(message.contains("at most 500000 points"), "{message}");
    let text = help("bench");
    assert!(
        text.contains("16384") && text.contains("2048000000"),
        "{text}"
    );
}

#[test]
fn verify_precision_and_points_are_bounded_and_documented() {
    for (flag, bad) in [
        ("--precision", "52"),
        ("--precision", "8193"),
        ("--precision", "65536"),
        ("--points", "0"),
        ("--points", "10001"),
    ] {
        refused(&["verify", flag, bad]);
    }
    let text = help("verify");
    assert!(text.contains("53 to 8192"), "{text}");
    assert!(text.contains("1 to 10000"), "{text}");
}

#[test]
fn mutate_max_mutants_and_seed_are_bounded_and_documented() {
    for (flag, bad) in [
        ("--max-mutants", "0"),
        ("--max-mutants", "100001"),
        ("--seed", "-1"),
        ("--seed", "18446744073709551616"),
    ] {
        refused(&["mutate", flag, bad]);
    }
    let text = help("mutate");
    assert!(text.contains("1 to 100000"), "{text}");
}

#[test]
fn report_sample_and_mutant_counts_are_bounded() {
    let out = tempfile::tempdir().expect("a temporary directory");
    let dir = out.path().join("report");
    let dir = dir.to_str().expect("a UTF-8 path");
    for (flag, bad) in [
        ("--bench-points", "511"),
        ("--bench-points", "1000001"),
        ("--mutants", "0"),
        ("--mutants", "100001"),
    ] {
        refused(&["report", "--out", dir, flag, bad]);
    }
    assert!(!out.path().join("report").exists());
}
