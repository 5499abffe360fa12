//! Robustness: `parse` returns (never panics, never overflows the stack,
//! never hangs) on random text, on random mutations of the note's
//! transcription, and on adversarially large inputs.

use dtcheck::render::render_diagnostics;
use dtcheck::syntax::{parse, MAX_SOURCE_LEN};
use proptest::prelude::*;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

/// Parse, and render any errors (rendering must not fail either).
fn check(source: &str) {
    if let Err(diags) = parse(source) {
        assert!(!diags.is_empty());
        let text = render_diagnostics("fuzz.deriv", source, &diags, false);
        assert!(text.contains("error["));
    }
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, what: &'static str },
    DuplicateLine { line: usize },
}

const INSERTS: &[&str] = &[
    "(", ")", "\"", "^", "*", "/", "+", "-", "=", "<=", "->", ",", ":", "\\", "#", "\n", " ",
    "step", "symbol", "from", "by", "given", "limit", "0.5", "1e999", "1.2.3", "^^", "σ", "((((",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), proptest::sample::select(INSERTS))
            .prop_map(|(at, what)| Mutation::Insert { at, what }),
        any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
    ]
}

/// Apply mutations at byte level; the result is made valid UTF-8 lossily,
/// as a file read from disk would be.
fn mutate(source: &str, mutations: &[Mutation]) -> String {
    let mut bytes = source.as_bytes().to_vec();
    for m in mutations {
        match m {
            Mutation::Delete { at, len } => {
                if !bytes.is_empty() {
                    let at = at % bytes.len();
                    let end = (at + len).min(bytes.len());
                    bytes.drain(at..end);
                }
            }
            Mutation::Insert { at, what } => {
                let at = at % (bytes.len() + 1);
                bytes.splice(at..at, what.bytes());
            }
            Mutation::DuplicateLine { line } => {
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let lines: Vec<&str> = text.split_inclusive('\n').collect();
                if !lines.is_empty() {
                    let k = line % lines.len();
                    let mut out = String::new();
                    for (i, l) in lines.iter().enumerate() {
                        out.push_str(l);
                        if i == k {
                            out.push_str(l);
                        }
                    }
                    bytes = out.into_bytes();
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(256)
}

proptest! {
    // 256 cases keep the suite fast; set PROPTEST_CASES to search longer.
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(s in "\\PC{0,300}") {
        check(&s);
    }

    #[test]
    fn random_tokens_never_panic(s in "([a-z0-9.]{1,4}|[-+*/^(),:=<>\"# \n]|step|symbol|by|from|given|sqrt){0,80}") {
        check(&s);
    }

    #[test]
    fn mutated_note_never_panics(mutations in proptest::collection::vec(mutation(), 1..8)) {
        check(&mutate(NOTE, &mutations));
    }
}

#[test]
fn the_note_parses_and_an_unmutated_copy_is_unchanged() {
    assert!(parse(NOTE).is_ok());
    assert_eq!(mutate(NOTE, &[]), NOTE);
}

#[test]
fn ten_thousand_parentheses() {
    let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
    let source = format!("symbol x \"x\" sign real dim 1\nstep 1 {deep} = 0 given\n");
    let errors = parse(&source).expect_err("too deep");
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].code, "too-deep");
    check(&source);
    check(&"(".repeat(10_000));
    check(&format!("step 1 {}", "-".repeat(10_000)));
    check(&format!("step 1 {}", "sqrt(".repeat(10_000)));
}

/// Lines just under the size limit, of the shapes most likely to cost time
/// or stack: long operator chains, unknown names, bad characters, strings.
#[test]
fn one_mebibyte_lines() {
    let prelude = "symbol x \"x\" sign real dim 1\nstep 1 ";
    let fill = |unit: &str| {
        let n = (MAX_SOURCE_LEN - prelude.len() - 16) / unit.len();
        format!("{prelude}{} = 0 given\n", unit.repeat(n))
    };
    for unit in [
        "x+",
        "x*",
        "(x",
        "x^2^",
        "y",
        "§",
        "\"a",
        "1.2.",
        "9",
        " ",
        "step 1 x=x given ",
    ] {
        let source = fill(unit);
        assert!(source.len() <= MAX_SOURCE_LEN);
        check(&source);
    }
    let many_lines = fill("\nz = 0 from 9 by rearrange step 2 ");
    check(&many_lines);
}

#[test]
fn oversized_input_is_refused() {
    let source = "#".repeat(MAX_SOURCE_LEN + 1);
    let errors = parse(&source).expect_err("too large");
    assert_eq!(errors[0].code, "file-too-large");
}
