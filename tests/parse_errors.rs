//! Golden tests: one fixture per failure mode, its rendered diagnostics
//! snapshotted.
//!
//! Each `tests/fixtures/parse/NAME.deriv` must fail to parse; the plain-text
//! rendering of all its diagnostics is compared with `snapshots/`.

mod common;

use dtcheck::render::render_diagnostics;
use dtcheck::syntax::parse;

fn rendered(name: &str) -> String {
    let path = format!(
        "{}/tests/fixtures/parse/{name}.deriv",
        env!("CARGO_MANIFEST_DIR")
    );
    let source = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let diags = match parse(&source) {
        Ok(_) => panic!("{name}.deriv parsed without errors"),
        Err(diags) => diags,
    };
    render_diagnostics(&format!("{name}.deriv"), &source, &diags, false)
}

/// Every fixture in the folder, each snapshotted under its own name
/// (`snapshots/parse_errors__NAME.snap`): a new fixture is tested, and
/// needs its snapshot, as soon as it is added.
#[test]
fn every_fixture_renders_its_snapshot() {
    let names = common::file_stems("tests/fixtures/parse", ".deriv");
    assert!(names.len() >= 21, "{names:?}");
    for name in names {
        insta::assert_snapshot!(name.clone(), rendered(&name));
    }
}

/// Every diagnostic code the parser and the resolver can emit is reached
/// by some fixture.
#[test]
fn every_diagnostic_code_has_a_fixture() {
    let mut reached = std::collections::BTreeSet::new();
    for name in common::file_stems("tests/fixtures/parse", ".deriv") {
        let path = format!(
            "{}/tests/fixtures/parse/{name}.deriv",
            env!("CARGO_MANIFEST_DIR")
        );
        let source = std::fs::read_to_string(&path).unwrap();
        if let Err(diags) = parse(&source) {
            reached.extend(diags.iter().map(|d| d.code));
        }
    }
    let mut emitted = std::collections::BTreeSet::new();
    for file in [
        "lexer.rs",
        "parser.rs",
        "resolve.rs",
        "quantifier.rs",
        "scheme.rs",
    ] {
        let path = format!("{}/src/syntax/{file}", env!("CARGO_MANIFEST_DIR"));
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        // Codes are written as `Diagnostic::error(` then the code string
        // on the next non-blank text.
        for piece in text.split("Diagnostic::error(").skip(1) {
            let code = piece
                .trim_start()
                .strip_prefix('"')
                .and_then(|rest| rest.split('"').next());
            if let Some(code) = code {
                emitted.insert(code.to_string());
            }
        }
    }
    let missing: Vec<&String> = emitted
        .iter()
        .filter(|c| !reached.contains(c.as_str()))
        .collect();
    assert!(emitted.len() > 20, "{emitted:?}");
    assert!(
        missing.is_empty(),
        "codes no fixture reaches: {missing:?} (add tests/fixtures/parse/NAME.deriv)"
    );
}
