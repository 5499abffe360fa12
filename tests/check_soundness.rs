//! Soundness at the edges: what must never be certified, and inputs that
//! must be refused quickly rather than computed for ever.

use dtcheck::check::{check, Options, Verdict};
use dtcheck::syntax::parse;

fn verdicts(source: &str) -> Vec<Verdict> {
    let d = parse(source).unwrap_or_else(|e| panic!("does not parse: {e:?}"));
    check(&d, &Options::default())
        .steps
        .iter()
        .map(|s| s.verdict)
        .collect()
}

#[test]
fn square_roots_of_negative_numbers_are_never_certified() {
    let v = verdicts("symbol x \"x\" sign real dim 1\nstep 1 sqrt(-1)^2 = -1 by identity\n");
    assert_ne!(v[0], Verdict::Certified);
    let v = verdicts(
        "symbol x \"x\" sign real dim 1\n\
         step 1 x^2 = -1 given\n\
         step 2 x = sqrt(-1) from 1 by take square roots\n",
    );
    assert_ne!(v[1], Verdict::Certified);
    let v = verdicts(
        "symbol x \"x\" sign real dim 1\n\
         step 1 x = 1 given\n\
         step 2 x = 1 + sqrt(-2)^2 + 2 from 1 by rearrange\n",
    );
    assert_ne!(v[1], Verdict::Certified);
}

#[test]
fn nested_powers_are_refused_not_expanded() {
    let v = verdicts(
        "symbol H \"h\" sign positive dim 1\nsymbol k \"k\" sign real dim 1\n\
         step 1 k = 1/(((H^64)^64)^64) given\n\
         step 2 k*(((H^64)^64)^64) = 1 from 1 by multiply by (((H^64)^64)^64)\n",
    );
    // Refused as too large to expand (H^262144 exactly would not finish).
    assert_eq!(v[1], Verdict::Unproved);
}

#[test]
fn a_file_without_steps_is_bad_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("empty.deriv");
    std::fs::write(&file, "# nothing here\n").expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["verify", file.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("declares no steps"));
}
