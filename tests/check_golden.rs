//! Golden tests of the checker: one fixture per failure mode, its rendered
//! report snapshotted.
//!
//! Each `tests/fixtures/check/NAME.deriv` parses but is not fully certified;
//! the plain-text rendering of its report (all layers, default options, so
//! the numeric cross-check runs with its fixed seed) is compared with
//! `snapshots/`. The fixtures declare at most one symbol that the
//! counterexample search draws at random, so the counterexamples shown are
//! the same on every run.
//!
//! A missing premise is a resolve error, not a checker verdict: it is the
//! parse golden `tests/fixtures/parse/missing_premise.deriv`
//! (`snapshots/parse_errors__missing_premise.snap`); the test at the end of
//! this file only makes sure that fixture still exercises it.

mod common;

use dtcheck::check::{check, Options, Report, Verdict};
use dtcheck::render::render_report;
use dtcheck::syntax::parse;

fn fixture(name: &str) -> String {
    let path = format!(
        "{}/tests/fixtures/check/{name}.deriv",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn report(name: &str) -> Report {
    let source = fixture(name);
    let derivation = match parse(&source) {
        Ok(d) => d,
        Err(diags) => panic!("{name}.deriv does not parse: {diags:?}"),
    };
    check(&derivation, &Options::default())
}

fn rendered(name: &str) -> String {
    let report = report(name);
    assert!(
        !report.all_certified(),
        "{name}.deriv is certified, but every fixture is a failure"
    );
    render_report(&report, false)
}

/// Every fixture in the folder, snapshotted under its own name
/// (`snapshots/check_golden__NAME.snap`).
fn fixtures() -> Vec<String> {
    common::file_stems("tests/fixtures/check", ".deriv")
}

#[test]
fn every_fixture_renders_its_snapshot() {
    let names = fixtures();
    assert!(names.len() >= 7, "{names:?}");
    for name in names {
        insta::assert_snapshot!(name.clone(), rendered(&name));
    }
}

/// The snapshots are only meaningful if the report does not change from run
/// to run.
#[test]
fn reports_are_reproducible() {
    for name in fixtures() {
        let first = rendered(&name);
        for _ in 0..3 {
            assert_eq!(rendered(&name), first, "{name}.deriv");
        }
    }
}

/// The verdicts behind the snapshots, so that a snapshot accepted by mistake
/// cannot hide a wrong verdict.
#[test]
fn verdicts_of_the_failing_steps() {
    let verdict = |name: &str, id: &str| {
        let r = report(name);
        let s = r
            .steps
            .iter()
            .find(|s| s.id == id)
            .unwrap_or_else(|| panic!("{name}: no step {id}"))
            .clone();
        (s.verdict, s.counterexample.is_some(), s.reason.clone())
    };
    let refuted = |name: &str, id: &str| {
        let (v, cx, _) = verdict(name, id);
        assert_eq!(v, Verdict::Refuted, "{name} {id}");
        assert!(cx, "{name} {id}: a refuted step needs its counterexample");
    };
    let unproved = |name: &str, id: &str, why: &str| {
        let (v, cx, reason) = verdict(name, id);
        assert_eq!(v, Verdict::Unproved, "{name} {id}");
        assert!(!cx, "{name} {id}: an unproved step has no counterexample");
        let reason = reason.unwrap_or_default();
        assert!(reason.contains(why), "{name} {id}: {reason}");
    };
    refuted("refuted_step", "r.2");
    refuted("wrong_solve", "w.2");
    refuted("false_identity", "i.1");
    unproved(
        "unprovable_sign",
        "s.2",
        "cannot certify the sign of the multiplier u",
    );
    unproved("uncertified_divisor", "u.2", "cannot show that q ≠ 0");
    // Both square-root steps are false: the premise is not of the form
    // c·(x² − y) < 0 with c > 0, and a counterexample shows it.
    refuted("square_root_of_wrong_form", "t.2");
    refuted("square_root_of_wrong_form", "t.4");

    let r = report("dimension_mismatch");
    let d2 = r.steps.iter().find(|s| s.id == "d.2").expect("d.2");
    assert_eq!(
        d2.verdict,
        Verdict::Certified,
        "the algebra of d.2 is right"
    );
    assert!(!d2.dimension.consistent);
    let mismatch = d2.dimension.mismatch.as_deref().unwrap_or_default();
    assert!(mismatch.contains("m s^-1"), "{mismatch}");
    assert!(r
        .findings
        .iter()
        .any(|f| f.kind == dtcheck::check::FindingKind::Dimension && f.steps == ["d.2"]));
}

/// `take square roots` from a premise that is not a positive multiple of
/// `x^2 - y < 0` is searched for a counterexample like every other rule:
/// the false steps t.2 (from `x < 4`) and t.4 (from `x^2 > 4`) are refuted.
#[test]
fn false_square_roots_are_refuted() {
    let r = report("square_root_of_wrong_form");
    for id in ["t.2", "t.4"] {
        let s = r.steps.iter().find(|s| s.id == id).expect("step");
        assert_eq!(s.verdict, Verdict::Refuted, "{id}");
        assert!(s.counterexample.is_some(), "{id}");
    }
}

#[test]
fn missing_premise_is_the_parse_golden() {
    let path = format!(
        "{}/tests/fixtures/parse/missing_premise.deriv",
        env!("CARGO_MANIFEST_DIR")
    );
    let source = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let diags = parse(&source).expect_err("a missing premise is refused before checking");
    assert!(
        diags.iter().any(|d| d.code == "missing-premise"),
        "{diags:?}"
    );
}

// Defects found while writing these tests, now fixed: each test states the
// expected behaviour.

fn report_of(source: &str) -> Report {
    let derivation = parse(source).unwrap_or_else(|d| panic!("does not parse: {d:?}"));
    check(&derivation, &Options::default())
}

/// `identity` of an inequality is certified exactly, but the numeric layer
/// evaluates it as if `lhs − rhs` had to vanish, so a true inequality gives
/// an internal-error finding and exit code 1.
#[test]
fn an_inequality_identity_is_certified_without_internal_error() {
    let r = report_of(
        "symbol x \"a ratio\" sign real dim 1\n\
         step 1 x^2 + 1 > 0 by identity\n\
         step 2 x^2 >= 0 by identity\n",
    );
    for s in &r.steps {
        assert_eq!(s.verdict, Verdict::Certified, "{}", s.id);
        assert!(s.numeric.as_ref().is_some_and(|n| n.agrees), "{}", s.id);
    }
    assert!(r.all_certified(), "{:?}", r.findings);
}

/// The certificate of `x^2 + 1 > 0 by identity` reads "multiplier lhs − rhs
/// < 0": the sign shown is that of rhs − lhs (the normal form of `>`), so
/// the certificate states something false.
#[test]
fn the_certificate_of_an_inequality_identity_has_the_right_sign() {
    let r = report_of(
        "symbol x \"a ratio\" sign real dim 1\n\
         step 1 x^2 + 1 > 0 by identity\n",
    );
    let m = &r.steps[0]
        .certificate
        .as_ref()
        .expect("certificate")
        .multiplier;
    assert_eq!(
        (m.expression.as_str(), m.sign.as_str()),
        ("lhs − rhs", "> 0")
    );
}

/// `take square roots` of an equation to a strict bound, or to `x = √y`
/// for an x of unknown sign, is rightly not certified; but the numeric
/// layer then flags an internal error (the premise is exactly x² − y, so
/// the numbers "confirm" the rejected shape), and the steps, which are
/// false (x = y = 1, resp. x = −1, y = 1), are not refuted.
#[test]
fn false_square_roots_of_an_equation_are_refuted_without_internal_error() {
    let r = report_of(
        "symbol x \"a ratio\" sign real dim 1\n\
         symbol y \"a ratio\" sign positive dim 1\n\
         step 1 x^2 = y given\n\
         step 2 x < sqrt(y) from 1 by take square roots\n\
         step 3 x = sqrt(y) from 1 by take square roots\n",
    );
    assert!(
        r.findings
            .iter()
            .all(|f| f.kind != dtcheck::check::FindingKind::Internal),
        "{:?}",
        r.findings
    );
    for id in ["2", "3"] {
        let s = r.steps.iter().find(|s| s.id == id).expect("step");
        assert_eq!(s.verdict, Verdict::Refuted, "{id}");
    }
}
