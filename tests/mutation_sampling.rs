//! `dtcheck mutate` on a derivation with far more mutants than it checks:
//! the sample covers the whole file and every operator, it is drawn from
//! the seed, the score says what was sampled, and the mutants are streamed
//! (each is checked against its step's neighbourhood, so a long derivation
//! costs no more per mutant than a short one).

use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output};

/// A derivation of `pairs` × 2 steps: a given inequality and a step derived
/// from it, with every operator applicable to each (`+`, `-`, `^`, `*`, `/`,
/// `<`, a constant, several symbols).
fn long_derivation(pairs: usize) -> tempfile::NamedTempFile {
    let mut text = String::from("title \"long\"\n");
    for v in ["a", "b", "c"] {
        text.push_str(&format!("symbol {v} \"{v}\" sign positive dim 1\n"));
    }
    for i in 0..pairs {
        text.push_str(&format!(
            "step s{} a*b/c^2 - a < 1/2 + b given\n\
             step s{} a*b/c^2 < 1/2 + b + a from s{} by add a\n",
            2 * i,
            2 * i + 1,
            2 * i
        ));
    }
    let mut file = tempfile::NamedTempFile::new().expect("a temporary file");
    file.write_all(text.as_bytes()).expect("written");
    file
}

fn mutate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .arg("mutate")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("dtcheck runs")
}

fn json(out: &Output) -> Value {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// The indices of the steps with at least one mutant checked.
fn sampled_steps(v: &Value) -> Vec<usize> {
    v["by_step"]
        .as_array()
        .expect("by_step[]")
        .iter()
        .enumerate()
        .filter(|(_, t)| t["mutants"].as_u64() > Some(0))
        .map(|(i, _)| i)
        .collect()
}

#[test]
fn a_2000_step_derivation_is_sampled_across_the_whole_file_and_every_operator() {
    let file = long_derivation(1000);
    let path = file.path().to_str().expect("a UTF-8 path");
    let v = json(&mutate(&[path, "--format", "json", "--max-mutants", "400"]));
    assert_eq!(v["mutants"], 400);
    assert_eq!(v["generated"], 64_000);
    let sample = &v["sample"];
    assert_eq!(sample["seed"], 1);
    assert_eq!(sample["complete"], false);
    assert_eq!(sample["steps"], 2000);
    assert_eq!(sample["steps_sampled"], 400);
    // Every operator but `drop-abs` and `swap-function`, which find no
    // `abs` and no function here.
    assert_eq!(sample["operators"], 10);
    assert_eq!(sample["operators_sampled"], 10);

    // Every operator is checked, and no operator takes most of the sample.
    for t in v["by_operator"].as_array().expect("by_operator[]") {
        let n = t["mutants"].as_u64().expect("a count");
        if t["name"] == "drop-abs" || t["name"] == "swap-function" {
            assert_eq!(n, 0, "no `abs` or function to change");
            continue;
        }
        assert!((20..=80).contains(&n), "{}: {n} of 400", t["name"]);
    }
    // 400 steps, one mutant each, spread over the whole file, not its start.
    let steps = sampled_steps(&v);
    assert_eq!(steps.len(), 400);
    assert!(
        steps.iter().filter(|&&i| i >= 1000).count() >= 150,
        "{steps:?}"
    );
    assert!(*steps.last().expect("sampled") >= 1900, "{steps:?}");
}

#[test]
fn the_score_says_what_was_sampled() {
    let file = long_derivation(1000);
    let path = file.path().to_str().expect("a UTF-8 path");
    let out = mutate(&[path, "--max-mutants", "400", "--seed", "7"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(
            "on 400 of 64000 mutants, sampled across 400 of 2000 steps and 10 operators, seed 7"
        ),
        "{text}"
    );
    // The note, with its default sample.
    let out = mutate(&[]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let summary = text.lines().nth(1).expect("a summary line");
    assert!(
        summary.starts_with("score 100.0% (pass at 98%)"),
        "{summary}"
    );
    assert!(
        summary
            .contains("on 400 of 1981 mutants, sampled across 19 steps and 11 operators, seed 1"),
        "{summary}"
    );
    // Everything checked: the seed plays no part, and the line says so.
    let out = mutate(&["tests/fixtures/mutate/small.deriv"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(" on all "), "{text}");
    assert!(!text.contains("seed"), "{text}");
}

#[test]
fn the_seed_draws_the_sample() {
    let file = long_derivation(100);
    let path = file.path().to_str().expect("a UTF-8 path");
    let run = |seed: &str| {
        json(&mutate(&[
            path,
            "--format",
            "json",
            "--max-mutants",
            "50",
            "--seed",
            seed,
        ]))
    };
    let (a, again, b) = (run("1"), run("1"), run("2"));
    assert_eq!(sampled_steps(&a), sampled_steps(&again));
    assert_eq!(a["caught_details"], again["caught_details"]);
    assert_ne!(sampled_steps(&a), sampled_steps(&b));
    assert_eq!(b["sample"]["seed"], 2);
}

#[test]
fn the_progress_bar_stays_off_a_piped_stderr() {
    let file = long_derivation(50);
    let path = file.path().to_str().expect("a UTF-8 path");
    let out = mutate(&[path, "--max-mutants", "100"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_mutant_is_judged_as_in_the_whole_derivation() {
    // Checking every mutant of the note in its step's neighbourhood gives
    // the counts of checking it in the whole note (measured once with whole
    // checks of the 1584 mutants of the first eight operators: 1513 caught,
    // 65 equivalent, 6 unconstrained, 0 missed); the 13 mutants of
    // `strictness` and `drop-abs` add 12 caught and 1 implied, and the 384
    // of `other-symbol` (counted in neighbourhoods only) 380 caught and 4
    // unconstrained.
    let v = json(&mutate(&["--format", "json", "--max-mutants", "2000"]));
    assert_eq!(v["mutants"], 1981);
    assert_eq!(v["sample"]["complete"], true);
    assert_eq!(v["caught"], 1905);
    assert_eq!(v["equivalent"], 65);
    assert_eq!(v["unconstrained"], 10);
    assert_eq!(v["implied"], 1);
    assert_eq!(v["missed"], 0);
}
