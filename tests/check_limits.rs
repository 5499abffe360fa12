//! A limit with `error N` certifies its correction terms, not only the
//! leading behaviour: a wrong coefficient or sign in a correction term of
//! the expected expression leaves the limit uncertified.

use dtcheck::check::{check, Options, Report};
use dtcheck::syntax::parse;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

fn limits(source: &str) -> Report {
    let derivation = parse(source).expect("the note parses");
    let options = Options {
        numeric: false,
        findings: false,
        ..Options::default()
    };
    check(&derivation, &options)
}

fn limit<'r>(r: &'r Report, name: &str) -> &'r dtcheck::check::LimitReport {
    r.limits
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no limit {name}"))
}

#[test]
fn the_notes_correction_terms_are_certified_to_the_order_declared() {
    let r = limits(NOTE);
    for (name, required) in [
        ("capillary limit to third order", 4),
        ("viscous limit to third order", 6),
    ] {
        let l = limit(&r, name);
        assert!(l.certified, "{name}: {:?}", l.reason);
        assert_eq!(l.error_required, Some(required));
        assert!(l.error_order.is_some_and(|e| e >= required), "{name}");
    }
}

#[test]
fn a_wrong_correction_coefficient_is_not_certified() {
    let wrong = NOTE.replacen("^2/(8*sqrt(A*B", "^2/(7*sqrt(A*B", 1);
    assert_ne!(wrong, NOTE);
    let r = limits(&wrong);
    let l = limit(&r, "capillary limit to third order");
    assert!(!l.certified);
    assert_eq!(l.error_order, Some(2));
    let reason = l.reason.as_deref().unwrap_or_default();
    assert!(reason.contains("error 4"), "{reason}");
    // The leading behaviour still holds and is still said.
    assert!(l.statement.contains("O(eta^2)"), "{}", l.statement);
    assert!(!r.all_certified());
}

#[test]
fn a_wrong_correction_sign_is_not_certified() {
    let wrong = NOTE.replacen("      - (A*B*rho*H^3", "      + (A*B*rho*H^3", 1);
    assert_ne!(wrong, NOTE);
    let r = limits(&wrong);
    let l = limit(&r, "viscous limit to third order");
    assert!(!l.certified);
    assert_eq!(l.error_order, Some(4));
}

#[test]
fn without_error_only_the_leading_behaviour_is_asked_for() {
    let lenient = NOTE
        .replacen("^2/(8*sqrt(A*B", "^2/(7*sqrt(A*B", 1)
        .replacen("order 4 error 4", "order 4", 1);
    let r = limits(&lenient);
    let l = limit(&r, "capillary limit to third order");
    assert!(l.certified);
    assert_eq!(l.error_required, None);
    assert_eq!(l.error_order, Some(2));
}

/// A one-step derivation `y = SIDE` with the limits given, all in `e`.
fn with_limits(side: &str, limits_text: &str) -> Report {
    limits(&format!(
        "title \"limits\"\nsymbol e \"e\" sign positive dim s\nsymbol y \"y\" sign positive dim s\n\
         step 1 \"side\" y = {side} given\n{limits_text}"
    ))
}

#[test]
fn a_divergent_limit_is_certified_as_a_ratio_and_says_so() {
    // 1/e + 1 and 1/e - 1000 differ by 1001 everywhere, but their ratio
    // tends to 1: that, and nothing more, is what is certified.
    let r = with_limits("1/e + 1", "limit \"ratio\" rhs of 1 as e -> 0: 1/e - 1000");
    let l = limit(&r, "ratio");
    assert!(l.certified, "{:?}", l.reason);
    assert!(l.statement.contains("· (1 + O(e))"), "{}", l.statement);
    assert_eq!(l.error_measure, "|side/expected − 1|");
    // The numbers shown are the certified measure, shrinking.
    let last = l.convergence.last().expect("a convergence table");
    assert!(
        last.error.parse::<f64>().expect("a number") < 1e-2,
        "{last:?}"
    );
}

#[test]
fn a_finite_limit_must_be_approached_not_only_matched_in_order() {
    // e + 1 tends to 1, not to 2 (nor to 1 + 2e at first order).
    let r = with_limits(
        "e + 1",
        "limit \"wrong value\" rhs of 1 as e -> 0: 2\n\
         limit \"right value\" rhs of 1 as e -> 0: 1\n\
         limit \"wrong slope\" rhs of 1 as e -> 0: 1 + 2*e error 2",
    );
    assert!(!limit(&r, "wrong value").certified);
    let reason = limit(&r, "wrong value").reason.clone().unwrap_or_default();
    assert!(reason.contains("does not tend to 0"), "{reason}");
    let right = limit(&r, "right value");
    assert!(right.certified, "{:?}", right.reason);
    assert!(
        right.statement.ends_with("= 1 + O(e)"),
        "{}",
        right.statement
    );
    assert!(!limit(&r, "wrong slope").certified);
}

#[test]
fn limits_and_assumptions_are_checked_for_dimensions() {
    let source = "title \"dims\"\nsymbol e \"e\" sign positive dim s\n\
                  symbol y \"y\" sign positive dim s\n\
                  assume \"mixed fact\" e + e^2 > 0\n\
                  step 1 \"side\" y = e + e^2/e given\n\
                  limit \"mixed\" rhs of 1 as e -> 0: e + e^2\n";
    let r = limits(source);
    let subjects: Vec<&str> = r
        .findings
        .iter()
        .filter(|f| f.kind == dtcheck::check::FindingKind::Dimension)
        .map(|f| f.subject.as_str())
        .collect();
    assert_eq!(
        subjects,
        ["assumption \"mixed fact\"", "limit \"mixed\""],
        "{:?}",
        r.findings
    );
    assert!(!r.all_certified());
}
