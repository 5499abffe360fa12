//! The documented limits on derivation input (derivation/README.md, "Limits
//! on input") hold at their boundaries, and what they refuse is bad input
//! (exit 2) with a diagnostic that says which limit and how to stay within it.

use std::io::Write;
use std::process::{Command, Output};

const PRELUDE: &str = "symbol a \"a\" sign positive dim 1\n";

/// `dtcheck verify` on a derivation written to a temporary file.
fn verify(source: &str) -> Output {
    let mut file = tempfile::NamedTempFile::new().expect("a temporary file");
    file.write_all(source.as_bytes()).expect("written");
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .arg("verify")
        .arg(file.path())
        .output()
        .expect("dtcheck runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `a + a + … + a` with `n` terms, certified equal to `n*a`.
fn sum_step(n: usize) -> String {
    format!(
        "{PRELUDE}step 1 {} = {n}*a by identity\n",
        vec!["a"; n].join(" + ")
    )
}

#[test]
fn a_sum_of_256_terms_is_accepted_and_one_of_257_is_refused() {
    let ok = verify(&sum_step(256));
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));

    let refused = verify(&sum_step(257));
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    let message = stderr(&refused);
    assert!(message.contains("expression too large"), "{message}");
    assert!(message.contains("256"), "{message}");
    assert!(message.contains(":2:"), "no line in: {message}");
}

#[test]
fn a_product_of_257_factors_is_refused_like_a_sum() {
    let ok = verify(&format!(
        "{PRELUDE}step 1 {} > 0 by identity\n",
        vec!["a"; 256].join("*")
    ));
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let refused = verify(&format!(
        "{PRELUDE}step 1 {} > 0 by identity\n",
        vec!["a"; 257].join("*")
    ));
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(stderr(&refused).contains("expression too large"));
}

#[test]
fn a_file_over_256_kib_is_refused_with_its_size() {
    let mut source = sum_step(2);
    source.push_str(&"#".repeat((256 << 10) - source.len()));
    let ok = verify(&source);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    source.push('#');
    let refused = verify(&source);
    assert_eq!(refused.status.code(), Some(2));
    let message = stderr(&refused);
    assert!(message.contains("262145 bytes"), "{message}");
    assert!(message.contains("262144"), "{message}");
}
