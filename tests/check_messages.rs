//! Messages that explain: a step that is not certified says what is wrong
//! with it after the rule (the residual, and the term that differs), whether
//! the evidence suggests it is true (and then which rule proves it) or
//! false, what actually happened to a reversed relation, what `identity`
//! tried, and, for a wrong step's consequences, that they rest on it.

use dtcheck::check::{check, Options, Report, StepReport, Verdict};
use dtcheck::render::render_report;
use dtcheck::syntax::parse;
use serde_json::Value;
use std::process::Command;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

fn report(source: &str) -> Report {
    let d = parse(source).unwrap_or_else(|e| panic!("does not parse: {e:?}"));
    check(&d, &Options::default())
}

fn step<'r>(r: &'r Report, id: &str) -> &'r StepReport {
    r.steps
        .iter()
        .find(|s| s.id == id)
        .unwrap_or_else(|| panic!("no step {id}"))
}

fn reason(s: &StepReport) -> &str {
    s.reason.as_deref().unwrap_or_default()
}

/// The note with the sign of the linear term of (1.8.3) flipped.
fn note_with_a_wrong_sign_in_1_8_3() -> String {
    let right = "    dt^2*sigma*nu - dt*A*B*C*eta*H - A*B*rho*H^3 < 0";
    let wrong = "    dt^2*sigma*nu + dt*A*B*C*eta*H - A*B*rho*H^3 < 0";
    assert!(NOTE.contains(right));
    NOTE.replace(right, wrong)
}

#[test]
fn a_wrong_term_is_named_with_the_residual_after_the_rule() {
    let r = report(&note_with_a_wrong_sign_in_1_8_3());
    let s = step(&r, "1.8.3");
    assert_eq!(s.verdict, Verdict::Refuted);
    let why = reason(s);
    assert!(
        why.contains("differs from what the premise gives by 2·A·B·C·H·η·Δt"),
        "{why}"
    );
    assert!(
        why.contains("(1.8.3) has +A·B·C·H·η·Δt where the premise gives −A·B·C·H·η·Δt"),
        "{why}"
    );
}

#[test]
fn a_true_step_the_rule_does_not_prove_says_so_and_which_rule_would() {
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\n\
         step 1 x = y given\n\
         step 2 3*x = 3*y from 1 by add 1\n\
         step 3 (x + 1)^2 = x^2 + 2*x + 1 from 1 by rearrange\n",
    );
    // True, but `add 1` gives x + 1 = y + 1, not this.
    let tripled = step(&r, "2");
    assert_eq!(tripled.verdict, Verdict::Unproved);
    let why = reason(tripled);
    assert!(
        why.contains("the step holds too (numeric evidence"),
        "{why}"
    );
    assert!(why.contains("use `"), "{why}");
    let own = step(&r, "3");
    assert_eq!(own.verdict, Verdict::Unproved);
    assert!(reason(own).contains("use `identity`"), "{}", reason(own));
}

#[test]
fn a_false_step_and_a_true_unprovable_step_get_different_messages() {
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\n\
         step 1 x = y given\n\
         step 2 3*x = 3*y from 1 by add 1\n\
         step 3 2*x = 3*y from 1 by rearrange\n",
    );
    let (true_step, false_step) = (step(&r, "2"), step(&r, "3"));
    assert_eq!(false_step.verdict, Verdict::Refuted);
    assert!(false_step.counterexample.is_some());
    assert!(
        reason(false_step).contains("differs from what the premise gives by x − 2·y"),
        "{}",
        reason(false_step)
    );
    assert_eq!(true_step.verdict, Verdict::Unproved);
    assert!(reason(true_step).contains("evidence"));
    assert!(!reason(false_step).contains("evidence"));
}

#[test]
fn a_relation_reversed_under_a_positive_multiplier_says_what_happened() {
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\n\
         symbol h \"h\" sign positive dim 1\n\
         step 1 x < y given\n\
         step 2 h*x > h*y from 1 by multiply by h\n\
         step 3 y < x from 1 by rearrange\n\
         step 4 -x > -y from 1 by multiply by -1\n",
    );
    let s = step(&r, "2");
    assert_eq!(s.verdict, Verdict::Refuted);
    let why = reason(s);
    assert!(
        why.contains("the step reverses the relation of the premise"),
        "{why}"
    );
    assert!(
        why.contains("the multiplier h is > 0 because h > 0"),
        "{why}"
    );
    assert!(!why.contains("must be reversed"), "{why}");
    let why = reason(step(&r, "3"));
    assert!(why.contains("this rule never reverses a relation"), "{why}");
    // Reversed under a negative multiplier, as it must be: certified.
    assert_eq!(step(&r, "4").verdict, Verdict::Certified);
    // Not reversed under a negative one: that message is unchanged.
    let r = report(include_str!("../derivation/examples/wrong-division.deriv"));
    let why = reason(step(&r, "e.3"));
    assert!(
        why.contains("is < 0 here: the relation must be reversed"),
        "{why}"
    );
}

#[test]
fn identity_on_an_inequality_says_what_it_tried() {
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\n\
         step 1 x^2 - 2*x*y + y^2 > 0 by identity\n\
         step 2 x^2 + 1 = x*(x + 1) by identity\n",
    );
    let why = reason(step(&r, "1"));
    // What was needed, what the sign rules gave, and the sum-of-squares
    // search that was tried.
    assert!(why.contains("needed: > 0"), "{why}");
    assert!(why.contains("is only ≥ 0"), "{why}");
    assert!(why.contains("no sum of squares was found"), "{why}");
    let why = reason(step(&r, "2"));
    assert!(why.contains("it reduces to −x + 1"), "{why}");
}

const CHAIN: &str = "symbol x \"x\" sign positive dim 1\n\
                     step 1 x < 2 given\n\
                     step 2 2*x < 2 from 1 by multiply by 2\n\
                     step 3 4*x < 4 from 2 by multiply by 2\n\
                     step 4 8*x < 8 from 3 by multiply by 2\n";

#[test]
fn a_wrong_steps_consequences_are_marked_premise_not_certified() {
    let r = report(CHAIN);
    assert_eq!(step(&r, "2").verdict, Verdict::Refuted);
    for id in ["3", "4"] {
        let s = step(&r, id);
        // The inference itself is right: the verdict says so.
        assert_eq!(s.verdict, Verdict::Certified, "{id}");
        assert_eq!(s.uncertified_premises.len(), 1, "{id}");
        assert_eq!(s.uncertified_premises[0].id, "2");
        assert_eq!(s.uncertified_premises[0].verdict, Verdict::Refuted);
    }
    assert!(step(&r, "2").uncertified_premises.is_empty());
    let text = render_report(&r, false);
    assert!(
        text.contains("premise not certified: 2 (refuted); this step follows from it, but holds only if 2 does"),
        "{text}"
    );
    // Where a consequence is itself not certified, it says to fix the
    // premise first.
    let r = report(&note_with_a_wrong_sign_in_1_8_3());
    let s = step(&r, "1.8.4");
    assert_ne!(s.verdict, Verdict::Certified);
    assert_eq!(s.uncertified_premises[0].id, "1.8.3");
    assert!(render_report(&r, false).contains(
        "premise not certified: 1.8.3 (refuted); this step was judged against 1.8.3 as written: fix 1.8.3 first"
    ));
}

#[test]
fn the_json_report_lists_the_uncertified_premises() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("chain.deriv");
    std::fs::write(&file, CHAIN).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["verify", file.to_str().expect("utf-8"), "--format", "json"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let json: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let steps = json["steps"].as_array().expect("steps");
    assert_eq!(steps[0]["uncertified_premises"], serde_json::json!([]));
    assert_eq!(steps[1]["uncertified_premises"], serde_json::json!([]));
    for s in &steps[2..] {
        assert_eq!(s["verdict"], "certified");
        assert_eq!(
            s["uncertified_premises"],
            serde_json::json!([{ "id": "2", "verdict": "refuted" }])
        );
    }
}
