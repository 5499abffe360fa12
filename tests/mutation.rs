//! The mutation self-test as a test: the checker must catch at least 98% of
//! the catchable mutants of the note, and the machinery that says so must
//! be able to say otherwise.

use dtcheck::check::check;
use dtcheck::check::setup::Setup;
use dtcheck::mutate::classify::{catches, equivalence};
use dtcheck::mutate::operator::generate;
use dtcheck::mutate::{mutate, MutateOptions, Operator, SurvivorClass, PASS_SCORE};
use dtcheck::syntax::ast::Derivation;
use std::process::Command;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

fn parse(text: &str) -> Derivation {
    dtcheck::syntax::parse(text).expect("the fixture parses")
}

fn fixture(name: &str) -> Derivation {
    let path = format!(
        "{}/tests/fixtures/mutate/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    parse(&std::fs::read_to_string(path).expect("the fixture exists"))
}

#[test]
fn the_note_passes_its_mutation_self_test() {
    let report = mutate(&parse(NOTE), &MutateOptions::default());
    assert!(report.baseline_certified);
    assert!(report.mutants >= 50, "only {} mutants", report.mutants);
    assert!(
        report.score >= PASS_SCORE,
        "score {:.3}; survivors: {:#?}",
        report.score,
        report.survivors
    );
    assert!(report.passed());
    assert_eq!(
        report.caught + report.equivalent + report.unconstrained + report.implied + report.missed,
        report.mutants
    );
    assert_eq!(report.survivors.len(), report.mutants - report.caught);
    for s in &report.survivors {
        assert!(!s.why.trim().is_empty(), "no reason for {s:?}");
        assert!(!s.mutated.is_empty());
    }
    // Every operator and every step is exercised, but `swap-function`: the
    // note has no sin, cos, exp, log or fractional power.
    assert!(report
        .by_operator
        .iter()
        .all(|t| t.mutants > 0 || t.name == "swap-function"));
    assert_eq!(report.by_step.len(), 19);
    assert!(report.by_step.iter().all(|t| t.counts.mutants > 0));
    // A caught mutant names where it was caught.
    assert!(report
        .caught_details
        .iter()
        .all(|c| !c.caught_at.is_empty()));
}

#[test]
fn mutants_are_deterministic() {
    let d = parse(NOTE);
    let a: Vec<String> = generate(&d)
        .iter()
        .map(|m| m.relation.to_string())
        .collect();
    let b: Vec<String> = generate(&d)
        .iter()
        .map(|m| m.relation.to_string())
        .collect();
    assert_eq!(a, b);
}

#[test]
fn operators_change_one_place() {
    let d = parse(
        "symbol a \"a\" sign positive dim 1\n\
         symbol b \"b\" sign positive dim 1\n\
         symbol c \"c\" sign positive dim 1\n\
         step 1 a*b/c^2 - a < 1/2 + b given\n",
    );
    let mutants = generate(&d);
    let has = |op: Operator, text: &str| {
        mutants
            .iter()
            .any(|m| m.operator == op && m.relation.to_string() == text)
    };
    let cases = [
        (Operator::FlipSign, "a*b/c^2 + a < 1/2 + b"),
        (Operator::FlipSign, "a*b/c^2 - a < 1/2 - b"),
        (Operator::Exponent, "a*b/c^3 - a < 1/2 + b"),
        (Operator::Exponent, "a*b/c^1 - a < 1/2 + b"),
        (Operator::DropFactor, "a/c^2 - a < 1/2 + b"),
        (Operator::DropFactor, "b/c^2 - a < 1/2 + b"),
        (Operator::DropFactor, "a*b - a < 1/2 + b"),
        (Operator::SwapQuotient, "c^2/(a*b) - a < 1/2 + b"),
        (Operator::SwapQuotient, "a*b/c^2 - a < 2/1 + b"),
        (Operator::ReverseInequality, "a*b/c^2 - a > 1/2 + b"),
        (Operator::Constant, "a*b/c^2 - a < 1/3 + b"),
        (Operator::Constant, "a*b/c^2 - a < 2/2 + b"),
        (Operator::SwapSymbols, "b*a/c^2 - b < 1/2 + a"),
        (Operator::SwapSymbols, "a*c/b^2 - a < 1/2 + c"),
        (Operator::PlusOne, "a*b/(c + 1)^2 - a < 1/2 + b"),
        (Operator::PlusOne, "a*b/c^2 - (a + 1) < 1/2 + b"),
        (Operator::Strictness, "a*b/c^2 - a <= 1/2 + b"),
    ];
    for (op, text) in cases {
        assert!(has(op, text), "{op:?} should give `{text}`");
    }
    // An exponent never becomes 0, and a constant never stays the same.
    assert!(!mutants
        .iter()
        .any(|m| m.relation.to_string().contains("^0")));
    let original = d.steps[0].relation.to_string();
    assert!(mutants.iter().all(|m| m.relation.to_string() != original));
}

#[test]
fn a_wrong_step_is_caught_where_it_is_wrong() {
    let options = MutateOptions::default().check;
    let good = check(&fixture("small.deriv"), &options);
    let bad = check(&fixture("wrong_step.deriv"), &options);
    assert!(good.all_certified());
    let found = catches(&good, &bad);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].step, "2");
    // Against itself nothing is flagged.
    assert!(catches(&good, &good).is_empty());
}

#[test]
fn swapping_factors_is_equivalent_and_dropping_one_is_not() {
    let d = fixture("small.deriv");
    let swapped = parse(
        "symbol x \"\" sign positive dim m\nsymbol y \"\" sign positive dim m\n\
         symbol k \"\" sign positive dim 1\nstep 1 x = y*k given\n",
    );
    let dropped = parse(
        "symbol x \"\" sign positive dim m\nsymbol y \"\" sign positive dim m\n\
         symbol k \"\" sign positive dim 1\nstep 1 x = y given\n",
    );
    let flipped = parse(
        "symbol x \"\" sign positive dim m\nsymbol y \"\" sign positive dim m\n\
         symbol k \"\" sign positive dim 1\nstep 1 k*y = x given\n",
    );
    let mut setup = Setup::new(&d);
    let original = &d.steps[0].relation;
    assert!(equivalence(&mut setup, original, &swapped.steps[0].relation).is_some());
    assert!(equivalence(&mut setup, original, &flipped.steps[0].relation).is_some());
    assert!(equivalence(&mut setup, original, &dropped.steps[0].relation).is_none());
    // An inequality scaled by a positive factor says the same; reversed it
    // does not.
    let step3 = &d.steps[2].relation;
    let scaled = parse(
        "symbol x \"\" sign positive dim m\nsymbol y \"\" sign positive dim m\n\
         symbol k \"\" sign positive dim 1\nstep 1 k*(x + k*y) = k*(2*k*y) given\n",
    );
    assert!(equivalence(&mut setup, step3, &scaled.steps[0].relation).is_some());
}

#[test]
fn the_small_fixture_is_fully_caught() {
    let report = mutate(&fixture("small.deriv"), &MutateOptions::default());
    assert!(report.passed());
    assert_eq!(report.missed, 0, "{:#?}", report.survivors);
    assert!(report
        .survivors
        .iter()
        .all(|s| s.class == SurvivorClass::Equivalent));
}

#[test]
fn a_blind_spot_lowers_the_score_below_the_pass_mark() {
    // Step 2 is already rejected, so changing it cannot make it fail: the
    // self-test must count those mutants as missed and fail.
    let report = mutate(&fixture("blind.deriv"), &MutateOptions::default());
    assert!(!report.baseline_certified);
    assert!(report.missed > 0);
    assert!(report.score < PASS_SCORE);
    assert!(!report.passed());
    let missed: Vec<_> = report
        .survivors
        .iter()
        .filter(|s| s.class == SurvivorClass::Missed)
        .collect();
    // Step 1's `other-symbol` mutants (`y = y`) are missed too: the only
    // step that uses it is the blind one.
    assert!(missed.iter().any(|s| s.step == "2"));
    assert!(missed
        .iter()
        .all(|s| (s.step == "2" || s.operator == Operator::OtherSymbol) && !s.why.is_empty()));
}

#[test]
fn the_cap_spreads_over_steps_and_operators() {
    let options = MutateOptions {
        max_mutants: 60,
        ..MutateOptions::default()
    };
    let report = mutate(&parse(NOTE), &options);
    assert_eq!(report.mutants, 60);
    assert!(report.generated > 60);
    assert_eq!(report.by_step.len(), 19);
    assert!(report.by_step.iter().all(|t| t.counts.mutants >= 3));
}

fn dtcheck(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("dtcheck runs")
}

#[test]
fn cli_json_has_the_documented_fields() {
    let out = dtcheck(&["mutate", "--format", "json", "--max-mutants", "120"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let count = |k: &str| v[k].as_u64().unwrap_or_else(|| panic!("`{k}` is a count"));
    assert_eq!(count("mutants"), 120);
    assert_eq!(
        count("caught")
            + count("equivalent")
            + count("unconstrained")
            + count("implied")
            + count("missed"),
        120
    );
    assert!(v["score"].as_f64().expect("score") >= PASS_SCORE);
    assert!(v["by_operator"].as_array().expect("by_operator").len() == Operator::ALL.len());
    let survivors = v["survivors"].as_array().expect("survivors[]");
    assert_eq!(survivors.len() as u64, 120 - count("caught"));
    for s in survivors {
        for k in ["step", "operator", "mutated", "class", "why"] {
            assert!(s[k].as_str().is_some_and(|t| !t.is_empty()), "{k} in {s}");
        }
    }
    let caught = v["caught_details"].as_array().expect("caught_details[]");
    assert_eq!(caught.len() as u64, count("caught"));
    assert!(caught
        .iter()
        .all(|c| c["step"].is_string() && !c["caught_at"].as_array().unwrap().is_empty()));
}

#[test]
fn cli_exit_codes() {
    let blind = dtcheck(&["mutate", "tests/fixtures/mutate/blind.deriv"]);
    assert_eq!(blind.status.code(), Some(1));
    let text = String::from_utf8_lossy(&blind.stdout);
    assert!(text.contains("Survivors: missed"), "{text}");
    let missing = dtcheck(&["mutate", "tests/fixtures/mutate/no-such-file.deriv"]);
    assert_eq!(missing.status.code(), Some(2));
}

/// The examples that certify (not the wrong twins), each with the score it
/// must reach; run with `cargo test --test mutation -- --nocapture` to see
/// the scores.
#[test]
fn every_certified_example_passes_its_mutation_self_test() {
    let dir = format!("{}/derivation/examples", env!("CARGO_MANIFEST_DIR"));
    let mut stems: Vec<String> = std::fs::read_dir(&dir)
        .expect("the examples")
        .filter_map(|e| {
            e.ok()?
                .file_name()
                .to_str()?
                .strip_suffix(".deriv")
                .map(str::to_string)
        })
        .filter(|s| !s.contains("wrong"))
        .collect();
    stems.sort();
    assert!(stems.len() >= 6, "{stems:?}");
    for stem in stems {
        let text = std::fs::read_to_string(format!("{dir}/{stem}.deriv")).expect("readable");
        let report = mutate(&parse(&text), &MutateOptions::default());
        println!(
            "{stem}: {}/{} caught, {} equivalent, {} unconstrained, {} implied, {} missed: \
             score {:.1}%",
            report.caught,
            report.mutants,
            report.equivalent,
            report.unconstrained,
            report.implied,
            report.missed,
            report.score * 100.0
        );
        assert!(report.baseline_certified, "{stem}");
        assert!(
            report.mutants >= 50,
            "{stem}: only {} mutants",
            report.mutants
        );
        assert!(
            report.passed(),
            "{stem}: score {:.3}; missed: {:#?}",
            report.score,
            report
                .survivors
                .iter()
                .filter(|s| s.class == SurvivorClass::Missed)
                .collect::<Vec<_>>()
        );
    }
}

#[test]
fn the_new_operators_change_strictness_and_drop_an_absolute_value() {
    let d = parse(
        "symbol x \"x\" sign real dim 1\n\
         symbol y \"y\" sign positive dim 1\n\
         step 1 abs(x) < y given\n\
         step 2 x > -y from 1 by split abs\n",
    );
    let mutants: Vec<(Operator, String)> = generate(&d)
        .iter()
        .map(|m| (m.operator, m.relation.to_string()))
        .collect();
    for (op, text) in [
        (Operator::Strictness, "abs(x) <= y"),
        (Operator::Strictness, "x >= -y"),
        (Operator::DropAbs, "x < y"),
    ] {
        assert!(
            mutants.contains(&(op, text.to_string())),
            "{op:?} `{text}`: {mutants:?}"
        );
    }
    let report = mutate(&d, &MutateOptions::default());
    let caught = |mutated: &str| report.caught_details.iter().any(|c| c.mutated == mutated);
    // A non-strict premise cannot give the strict side.
    assert!(caught("abs(x) <= y"));
    // Without the absolute value the premise is no `split abs` premise.
    assert!(caught("x < y"));
    // The side made non-strict says less, and still follows.
    let class = report
        .survivors
        .iter()
        .find(|s| s.mutated == "x >= -y")
        .map(|s| s.class);
    assert_eq!(class, Some(SurvivorClass::Implied));
}

#[test]
fn a_weaker_consequence_or_a_stronger_given_is_implied_not_missed() {
    let d = parse(
        "symbol x \"x\" sign real dim 1\n\
         symbol y \"y\" sign positive dim 1\n\
         step 1 x < y given\n\
         step 2 x < 2*y from 1 by weaken\n",
    );
    let report = mutate(&d, &MutateOptions::default());
    let class = |mutated: &str| {
        report
            .survivors
            .iter()
            .find(|s| s.mutated == mutated)
            .map(|s| s.class)
    };
    // Step 2 made non-strict, or looser, says less and still follows.
    assert_eq!(class("x <= 2*y"), Some(SurvivorClass::Implied));
    assert_eq!(class("x < 3*y"), Some(SurvivorClass::Implied));
    // Step 1 made stronger: step 2 still follows from it.
    assert_eq!(class("x + 1 < y"), Some(SurvivorClass::Implied));
    // A stronger consequence that happens to hold is not recognised: it
    // counts as missed, so the score errs on the low side.
    assert_eq!(class("x < y"), Some(SurvivorClass::Missed));
}
