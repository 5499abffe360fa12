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
