//! Robustness of the checker: random mutations of the note's transcription
//! (characters and lines deleted, inserted, duplicated) are parsed, and
//! every mutant that still parses is checked and its report rendered. None
//! may panic.
//!
//! Most mutants run with the cheap layers only (exact verdicts, dimensions,
//! limits); a few run with every layer.

use dtcheck::check::{check, Options};
use dtcheck::render::render_report;
use dtcheck::syntax::parse;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

#[derive(Clone, Debug)]
enum Mutation {
    DeleteChars {
        at: usize,
        len: usize,
    },
    Insert {
        at: usize,
        what: &'static str,
    },
    DuplicateChars {
        at: usize,
        len: usize,
    },
    DeleteLine {
        line: usize,
    },
    DuplicateLine {
        line: usize,
    },
    /// Replace the `nth` occurrence (cyclically) of one operator by another.
    Replace {
        nth: usize,
        from: &'static str,
        to: &'static str,
    },
}

/// Mostly text that keeps a relation well formed, so that many mutants
/// still parse and reach the checker.
const INSERTS: &[&str] = &[
    "2*", "+1", "-", "*dt", "/H", "^2", "sigma*", "+eta", "abs(D)*", " ", "\n", "1", "0", "<", ">",
    "=", "(", ")", "1.8.5, ", "sqrt(2)*",
];

/// Operator swaps: each keeps the file parseable and usually breaks a step.
const REPLACEMENTS: &[(&str, &str)] = &[
    (" < ", " > "),
    (" + ", " - "),
    (" - ", " + "),
    ("*", "/"),
    ("^2", "^3"),
    ("1/2", "1/3"),
    ("dt", "H"),
    ("sigma", "rho"),
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..6).prop_map(|(at, len)| Mutation::DeleteChars { at, len }),
        (any::<usize>(), proptest::sample::select(INSERTS))
            .prop_map(|(at, what)| Mutation::Insert { at, what }),
        (any::<usize>(), 1usize..6).prop_map(|(at, len)| Mutation::DuplicateChars { at, len }),
        any::<usize>().prop_map(|line| Mutation::DeleteLine { line }),
        any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
        (any::<usize>(), proptest::sample::select(REPLACEMENTS))
            .prop_map(|(nth, (from, to))| Mutation::Replace { nth, from, to }),
    ]
}

fn mutations() -> impl Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(mutation(), 1..4)
}

/// The nearest character boundary at or below `at`.
fn boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn mutate(source: &str, mutations: &[Mutation]) -> String {
    let mut text = source.to_string();
    for m in mutations {
        match *m {
            Mutation::DeleteChars { at, len } | Mutation::DuplicateChars { at, len } => {
                if text.is_empty() {
                    continue;
                }
                let start = boundary(&text, at % text.len());
                let end = boundary(&text, start + len);
                let piece = text[start..end].to_string();
                if matches!(m, Mutation::DeleteChars { .. }) {
                    text.replace_range(start..end, "");
                } else {
                    text.insert_str(end, &piece);
                }
            }
            Mutation::Insert { at, what } => {
                let at = boundary(&text, at % (text.len() + 1));
                text.insert_str(at, what);
            }
            Mutation::DeleteLine { line } | Mutation::DuplicateLine { line } => {
                let lines: Vec<&str> = text.split_inclusive('\n').collect();
                if lines.is_empty() {
                    continue;
                }
                let k = line % lines.len();
                let mut out = String::new();
                for (i, l) in lines.iter().enumerate() {
                    if i != k || matches!(m, Mutation::DuplicateLine { .. }) {
                        out.push_str(l);
                    }
                    if i == k && matches!(m, Mutation::DuplicateLine { .. }) {
                        out.push_str(l);
                    }
                }
                text = out;
            }
            Mutation::Replace { nth, from, to } => {
                let places: Vec<usize> = text.match_indices(from).map(|(i, _)| i).collect();
                if let Some(&at) = places.get(nth % places.len().max(1)) {
                    text.replace_range(at..at + from.len(), to);
                }
            }
        }
    }
    text
}

fn cheap() -> Options {
    Options {
        numeric: false,
        findings: false,
        ..Options::default()
    }
}

/// Check `source` if it parses; whether it did.
fn check_if_it_parses(source: &str, options: &Options) -> bool {
    let Ok(derivation) = parse(source) else {
        return false;
    };
    let report = check(&derivation, options);
    assert_eq!(report.steps.len(), derivation.steps.len());
    let text = render_report(&report, false);
    assert!(text.contains(" steps: "));
    serde_json::to_string(&report).expect("the report encodes as JSON");
    true
}

/// `PROPTEST_CASES` searches longer; the defaults keep the suite fast.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(default)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), ..ProptestConfig::default() })]

    #[test]
    fn mutated_note_never_panics_the_checker(mutations in mutations()) {
        check_if_it_parses(&mutate(NOTE, &mutations), &cheap());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64) / 10 + 1, ..ProptestConfig::default() })]

    #[test]
    fn mutated_note_never_panics_any_layer(mutations in mutations()) {
        check_if_it_parses(&mutate(NOTE, &mutations), &Options::default());
    }
}

/// The property is not vacuous: a good share of the mutants parse and so
/// reach the checker, and some of those are no longer certified.
#[test]
fn many_mutants_reach_the_checker() {
    let mut runner = TestRunner::deterministic();
    let strategy = mutations();
    let (mut parsed, mut not_certified) = (0, 0);
    for _ in 0..128 {
        let m = strategy
            .new_tree(&mut runner)
            .expect("a mutation")
            .current();
        let source = mutate(NOTE, &m);
        if let Ok(d) = parse(&source) {
            parsed += 1;
            if !check(&d, &cheap()).all_certified() {
                not_certified += 1;
            }
        }
    }
    // 28 of these 128 parse today, and 13 of those fail.
    assert!(parsed >= 20, "only {parsed} of 128 mutants parse");
    assert!(
        not_certified >= 6,
        "only {not_certified} parsed mutants fail"
    );
}

#[test]
fn an_unmutated_copy_is_the_note() {
    assert_eq!(mutate(NOTE, &[]), NOTE);
    assert!(check_if_it_parses(NOTE, &cheap()));
    let text = "ab\ncd\n";
    assert_eq!(mutate(text, &[Mutation::DeleteLine { line: 1 }]), "ab\n");
    assert_eq!(
        mutate(text, &[Mutation::DuplicateLine { line: 0 }]),
        "ab\nab\ncd\n"
    );
    assert_eq!(
        mutate(text, &[Mutation::DuplicateChars { at: 0, len: 2 }]),
        "abab\ncd\n"
    );
    assert_eq!(
        mutate(text, &[Mutation::DeleteChars { at: 3, len: 9 }]),
        "ab\n"
    );
}
