//! The whole check, all layers, on the note's derivation and on the
//! examples in `derivation/examples/`: what the report must say about them.

use dtcheck::check::{check, FindingKind, Implication, Options, Report, StepReport, Verdict};
use dtcheck::syntax::parse;
use rug::Rational;
use std::sync::OnceLock;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");
const QUADRATIC: &str = include_str!("../derivation/examples/quadratic-formula.deriv");
const CAPILLARY_WAVE: &str = include_str!("../derivation/examples/capillary-wave-period.deriv");
const WRONG_DIVISION: &str = include_str!("../derivation/examples/wrong-division.deriv");

fn run(source: &str) -> Report {
    let derivation = parse(source).unwrap_or_else(|d| panic!("does not parse: {d:?}"));
    check(&derivation, &Options::default())
}

/// The note's report, computed once for all tests of this file.
fn note() -> &'static Report {
    static REPORT: OnceLock<Report> = OnceLock::new();
    REPORT.get_or_init(|| run(NOTE))
}

fn step<'r>(report: &'r Report, id: &str) -> &'r StepReport {
    report
        .steps
        .iter()
        .find(|s| s.id == id)
        .unwrap_or_else(|| panic!("no step {id}"))
}

fn derived(report: &Report) -> impl Iterator<Item = &StepReport> {
    report.steps.iter().filter(|s| s.verdict != Verdict::Given)
}

#[test]
fn the_note_has_every_relation_as_its_own_step() {
    let ids: Vec<&str> = note().steps.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "1.1", "1.2", "1.3", "1.4", "1.5.1", "1.5.2", "1.5.3", "1.5.4", "1.5.5", "1.6", "1.7",
            "1.8.1", "1.8.2", "1.8.3", "1.8.4", "1.8.5", "1.8.6", "1.9", "1.9.root",
        ]
    );
    let given: Vec<&str> = note()
        .steps
        .iter()
        .filter(|s| s.verdict == Verdict::Given)
        .map(|s| s.id.as_str())
        .collect();
    assert_eq!(given, ["1.1", "1.2", "1.3", "1.6"]);
}

#[test]
fn every_derived_step_of_the_note_is_certified() {
    let report = note();
    for s in derived(report) {
        assert_eq!(s.verdict, Verdict::Certified, "{}: {:?}", s.id, s.reason);
        assert!(s.certificate.is_some(), "{}", s.id);
        assert!(s.reason.is_none() && s.counterexample.is_none(), "{}", s.id);
        assert!(s.conditions.iter().all(|c| c.holds), "{}", s.id);
        assert!(s.dimension.consistent, "{}", s.id);
    }
    assert!(report.all_certified());
    assert_eq!(derived(report).count(), 15);
}

#[test]
fn only_the_square_root_step_is_one_way() {
    for s in derived(note()) {
        let expected = if s.id == "1.8.6" {
            Implication::Implies
        } else {
            Implication::Equivalent
        };
        assert_eq!(s.implication, Some(expected), "{}", s.id);
    }
    for s in note().steps.iter().filter(|s| s.verdict == Verdict::Given) {
        assert_eq!(s.implication, None, "{}", s.id);
    }
}

#[test]
fn unstated_conditions_of_the_note() {
    let mut subjects: Vec<&str> = note()
        .findings
        .iter()
        .filter(|f| f.kind == FindingKind::Unstated)
        .map(|f| f.subject.as_str())
        .collect();
    subjects.sort();
    let mut expected = ["D ≠ 0", "Δt > 0", "σ > 0", "ν > 0"];
    expected.sort();
    assert_eq!(subjects, expected);
    let steps_of = |subject: &str| {
        note()
            .findings
            .iter()
            .find(|f| f.subject == subject)
            .map(|f| f.steps.clone())
            .unwrap_or_default()
    };
    // Dividing by |D|; dividing by σν; discarding the negative root needs Δt > 0.
    assert_eq!(steps_of("D ≠ 0"), ["1.8.1"]);
    assert!(steps_of("σ > 0").contains(&"1.8.4".to_string()));
    assert!(steps_of("ν > 0").contains(&"1.8.4".to_string()));
    assert!(steps_of("Δt > 0").contains(&"1.8.6".to_string()));
}

#[test]
fn the_dropped_side_of_the_square_root_holds() {
    let one_way: Vec<_> = note()
        .findings
        .iter()
        .filter(|f| f.kind == FindingKind::OneWay)
        .collect();
    assert_eq!(one_way.len(), 1);
    let f = one_way[0];
    assert_eq!(f.steps, ["1.8.6"]);
    assert!(
        f.message.contains("the dropped side −√y < x holds anyway"),
        "{}",
        f.message
    );
    assert!(f.message.contains("Δt > 0"), "{}", f.message);
    assert!(step(note(), "1.8.6")
        .notes
        .iter()
        .any(|n| n.contains("holds anyway")));
}

#[test]
fn the_numbers_agree_with_every_derived_step() {
    for s in derived(note()) {
        let n = s
            .numeric
            .as_ref()
            .unwrap_or_else(|| panic!("{}: no numeric report", s.id));
        assert!(n.agrees, "{}: {n:?}", s.id);
        assert!(n.points > 0, "{}", s.id);
        assert_eq!(n.precision, 256, "{}", s.id);
    }
    assert!(note()
        .findings
        .iter()
        .all(|f| f.kind != FindingKind::Internal));
}

fn observed_orders(name: &str) -> Vec<f64> {
    let l = note()
        .limits
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no limit {name}"));
    assert!(l.certified, "{name}: {:?}", l.reason);
    assert_eq!(l.convergence.len(), 6, "{name}");
    assert!(l.convergence[0].observed_order.is_none(), "{name}");
    l.convergence[1..]
        .iter()
        .map(|r| r.observed_order.expect("an order against the previous row"))
        .collect()
}

#[test]
fn the_four_limits_are_certified_and_converge_at_their_rates() {
    let names: Vec<&str> = note().limits.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "capillary limit",
            "viscous limit",
            "capillary limit to third order",
            "viscous limit to third order",
        ]
    );
    assert!(note()
        .limits
        .iter()
        .all(|l| l.certified && l.reason.is_none()));
    for o in observed_orders("capillary limit") {
        assert!((o - 1.0).abs() < 0.05, "capillary limit: order {o}");
    }
    for o in observed_orders("capillary limit to third order") {
        assert!((o - 4.0).abs() < 0.05, "third order: order {o}");
    }
    let capillary = &note().limits[0];
    assert_eq!(capillary.approach, "eta → 0");
    assert_eq!(capillary.of, "rhs of 1.9");
    assert_eq!(capillary.error_order, Some(1));
}

#[test]
fn the_quadratic_formula_and_the_capillary_wave_are_certified() {
    for (name, source) in [
        ("quadratic-formula", QUADRATIC),
        ("capillary-wave-period", CAPILLARY_WAVE),
    ] {
        let report = run(source);
        assert!(report.all_certified(), "{name}");
        for s in derived(&report) {
            assert_eq!(
                s.verdict,
                Verdict::Certified,
                "{name} {}: {:?}",
                s.id,
                s.reason
            );
            assert!(
                s.numeric.as_ref().is_some_and(|n| n.agrees),
                "{name} {}",
                s.id
            );
        }
        assert!(derived(&report).count() >= 4, "{name}");
    }
}

/// An exact value as the report writes it: an integer, a finite decimal or
/// `p/q`.
fn exact(text: &str) -> Rational {
    if let Some((int, frac)) = text.split_once('.') {
        let digits = frac.len() as u32;
        let n: rug::Integer = format!("{int}{frac}").parse().expect("decimal");
        Rational::from((n, rug::Integer::from(rug::Integer::u_pow_u(10, digits))))
    } else {
        text.parse().unwrap_or_else(|e| panic!("{text}: {e}"))
    }
}

#[test]
fn the_wrong_division_is_refuted_at_a_point_where_its_premise_holds() {
    let report = run(WRONG_DIVISION);
    assert!(!report.all_certified());
    let refuted: Vec<&StepReport> = report
        .steps
        .iter()
        .filter(|s| s.verdict == Verdict::Refuted)
        .collect();
    assert_eq!(refuted.len(), 1);
    let e3 = refuted[0];
    assert_eq!(e3.id, "e.3");
    assert_eq!(e3.premises, ["e.2"]);
    assert_eq!(step(&report, "e.2").verdict, Verdict::Certified);
    let cx = e3.counterexample.as_ref().expect("a counterexample");
    let value = |name: &str| {
        let (_, v) = cx
            .values
            .iter()
            .find(|(k, _)| k == name)
            .unwrap_or_else(|| panic!("no value of {name}: {:?}", cx.values));
        exact(v)
    };
    let (x, y) = (value("x"), value("y"));
    assert!(x > 0 && y > 0, "outside the domains: x = {x}, y = {y}");
    // The premise e.2, −2x > −y, holds; so does e.1, 2x < y.
    assert!(
        Rational::from(-2 * &x) > Rational::from(-&y),
        "x = {x}, y = {y}"
    );
    assert!(Rational::from(2 * &x) < y, "x = {x}, y = {y}");
    // The step e.3, x > y/2, fails.
    let half_y = Rational::from(&y / 2);
    assert!(x <= half_y, "x = {x}, y = {y}");
    // Both sides as reported.
    let close = |reported: &str, exact: &Rational| {
        let r: f64 = reported.parse().expect("a decimal");
        (r - exact.to_f64()).abs() <= 1e-9 * exact.to_f64().abs()
    };
    assert!(close(&cx.lhs, &x), "lhs {} at x = {x}", cx.lhs);
    assert!(close(&cx.rhs, &half_y), "rhs {} at y = {y}", cx.rhs);
}

/// The counterexample search is seeded by the step id, so the same file
/// should always give the same counterexample. It does not: the symbols
/// are drawn in the iteration order of a `HashMap` (`Setup::vars`), which
/// changes from one map to the next, so x and y trade their random values.
#[test]
fn the_wrong_division_counterexample_is_reproducible() {
    let first = run(WRONG_DIVISION).steps[2].counterexample.clone();
    for _ in 0..16 {
        let again = run(WRONG_DIVISION).steps[2].counterexample.clone();
        assert_eq!(again, first);
    }
}
