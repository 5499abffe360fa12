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

macro_rules! golden {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                insta::assert_snapshot!(rendered(stringify!($name)));
            }
        )*
    };
}

golden! {
    unterminated_string,
    unexpected_token_in_expression,
    missing_relation_operator,
    unknown_symbol,
    unknown_unit,
    missing_premise,
    premise_cycle,
    duplicate_step_id,
    too_deep_nesting,
    huge_exponent,
    missing_sign,
    several_errors,
    misspelt_keywords,
    implicit_multiplication,
    unknown_character,
    control_character,
    rule_arity,
}

#[test]
fn every_fixture_has_a_test() {
    let names = common::file_stems("tests/fixtures/parse", ".deriv");
    assert_eq!(names.len(), 17, "{names:?}");
}
