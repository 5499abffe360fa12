//! Unicode relation signs and a leading byte-order mark are accepted; a
//! byte-order mark anywhere else is refused with its place.

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");

fn verify_bytes(bytes: &[u8]) -> Output {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("input.deriv");
    std::fs::write(&path, bytes).expect("write");
    Command::new(BIN)
        .args(["verify", path.to_str().expect("UTF-8 path")])
        .output()
        .expect("the binary runs")
}

const BOM: &str = "\u{feff}";

#[test]
fn a_file_that_starts_with_a_byte_order_mark_verifies() {
    let note = include_str!("../derivation/surface-tension.deriv");
    let out = verify_bytes(format!("{BOM}{note}").as_bytes());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_byte_order_mark_after_the_start_is_an_error_at_its_line_and_column() {
    let text = format!("symbol x \"x{BOM}\" sign real dim 1\nstep 1 x = x given\n");
    let out = verify_bytes(text.as_bytes());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("byte-order-mark"), "{stderr}");
    assert!(stderr.contains("input.deriv:1:12"), "{stderr}");
    assert!(
        stderr.contains("only as the file's first character"),
        "{stderr}"
    );
}

#[test]
fn columns_of_the_first_line_do_not_count_a_byte_order_mark() {
    let out = verify_bytes(format!("{BOM}title \"x\" oops\n").as_bytes());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("input.deriv:1:11"), "{stderr}");
}

#[test]
fn unicode_relation_signs_and_the_middle_dot_are_accepted() {
    let text = "symbol x \"x\" sign positive dim 1\n\
                symbol y \"y\" sign positive dim 1\n\
                step 1 x ≤ y given\n\
                step 2 2·x ≤ 2·y from 1 by multiply by 2\n\
                step 3 y ≥ x from 1 by rearrange\n\
                step 4 x^2 + 1 ≠ 0 by identity\n";
    let out = verify_bytes(text.as_bytes());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("2*x <= 2*y"), "{stdout}");
    assert!(stdout.contains("x^2 + 1 != 0"), "{stdout}");
}
