//! `substitute` through a premise that defines the substituted symbol
//! implicitly (`m_1·d_1/d_2 = m_2` rather than `d_1 = …`): the exact layer
//! solves it exactly, and the numeric cross-check must solve it to the
//! working precision too, or it reports a false internal error on a correct
//! step.

use dtcheck::check::{check, FindingKind, InputsStatus, Options, Verdict};
use dtcheck::syntax::parse;
use proptest::prelude::*;
use serde_json::Value;
use std::process::Command;

const SECANT: &str = "tests/fixtures/wild/secant-tolerance.deriv";

#[test]
fn a_substitution_through_an_implicit_definition_is_certified_with_exit_0() {
    let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["verify", SECANT, "--format", "json"])
        .output()
        .expect("runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let report: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let c = &report["steps"][2];
    assert_eq!(c["id"], "c");
    assert_eq!(c["verdict"], "certified");
    assert_eq!(c["numeric"]["agrees"], true);
    assert_eq!(c["numeric"]["points"], 24);
    // The residual is at the working precision, not half of it (the old
    // secant stopped near 2⁻¹⁴⁴, and the tolerance is 2⁻²¹⁶).
    let residual = c["numeric"]["max_residual"].as_f64().expect("a number");
    assert!(residual < 2f64.powi(-216), "{residual:e}");
    assert!(report["findings"]
        .as_array()
        .expect("findings")
        .iter()
        .all(|f| f["kind"] != "internal" && f["kind"] != "inputs"));
    // The inputs need G solved from `a`, where it is in the denominator.
    assert_eq!(report["inputs"]["status"], "consistent");
}

/// The same file at other precisions: the tolerance follows the precision
/// the defining equation was solved to, whatever that is.
#[test]
fn the_implicit_definition_agrees_at_every_precision() {
    let source = std::fs::read_to_string(format!("{}/{SECANT}", env!("CARGO_MANIFEST_DIR")))
        .expect("fixture");
    let derivation = parse(&source).expect("parses");
    for precision in [53, 64, 113, 256, 1024] {
        let options = Options {
            precision,
            points: 64,
            findings: false,
            ..Options::default()
        };
        let report = check(&derivation, &options);
        let c = &report.steps[2];
        assert_eq!(c.verdict, Verdict::Certified);
        let numeric = c.numeric.as_ref().expect("cross-checked");
        assert!(numeric.agrees, "{precision} bits: {numeric:?}");
        assert!(numeric.points > 0);
    }
}

/// A random expression of the symbols `x`, `y`, `z` (all positive) that is
/// certified positive: sums, products, quotients and squares of positive
/// pieces.
fn positive() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        Just("x".to_string()),
        Just("y".to_string()),
        Just("z".to_string()),
        Just("pi".to_string()),
        (1u32..9).prop_map(|n| n.to_string()),
        (1u32..9, 2u32..9).prop_map(|(p, q)| format!("{p}/{q}")),
    ];
    leaf.prop_recursive(1, 4, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a} + {b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a}*{b}")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a}/({b})")),
            inner.prop_map(|a| format!("({a})^2")),
        ]
    })
}

/// A random expression of `x`, `y`, `z` of any sign (divisions only by
/// positive pieces).
fn any_sign() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        Just("x".to_string()),
        Just("y".to_string()),
        Just("z".to_string()),
        (-5i32..6).prop_map(|n| format!("({n})")),
    ];
    leaf.prop_recursive(1, 4, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a} + {b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a} - {b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a}*{b}")),
            (inner.clone(), positive()).prop_map(|(a, b)| format!("{a}/({b})")),
        ]
    })
}

/// An equation defining `s` implicitly, and the value of `s` it gives.
fn definition() -> impl Strategy<Value = (String, String)> {
    (0usize..4, positive(), positive(), any_sign(), any_sign()).prop_map(|(shape, a, d, e, f)| {
        match shape {
            0 => (
                format!("({a})*s/({d}) + {e} = {f}"),
                format!("({f} - {e})*({d})/({a})"),
            ),
            1 => (
                format!("{f} = {e} - s*({a})/({d})"),
                format!("({e} - {f})*({d})/({a})"),
            ),
            2 => (
                format!("({d})*({e} + ({a})*s) = ({f})*({d})"),
                format!("({f} - {e})/({a})"),
            ),
            _ => (
                format!("(({a})*s + {e})/({d}) = {f}"),
                format!("({f}*({d}) - {e})/({a})"),
            ),
        }
    })
}

/// A premise `u = G(s)` (as a template with `S` for `s`): a polynomial of
/// degree up to 2 in `s` with random coefficients.
fn law() -> impl Strategy<Value = String> {
    (any_sign(), any_sign(), positive(), 0usize..3).prop_map(|(c0, c1, p, shape)| match shape {
        0 => format!("{c0} + {c1}*S"),
        1 => format!("{c0}*S^2 + S*{c1}"),
        _ => format!("(S + {c1})^2/({p}) - {c0}*S"),
    })
}

fn derivation_text((definition, value): &(String, String), law: &str) -> String {
    format!(
        "symbol x \"x\" sign positive dim 1\n\
         symbol y \"y\" sign positive dim 1\n\
         symbol z \"z\" sign positive dim 1\n\
         symbol s \"s\" sign real dim 1\n\
         symbol u \"u\" sign real dim 1\n\
         symbol pi \"pi\" sign positive dim 1 constant pi\n\
         step a u = {} given\n\
         step b {definition} given\n\
         step c u = {} from a, b by substitute s\n",
        law.replace('S', "s"),
        law.replace('S', &format!("({value})")),
    )
}

/// `PROPTEST_CASES` searches longer; the default keeps the suite fast.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(48)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    /// A correct substitution through an implicit definition is certified,
    /// and the numbers agree at every point, ordinary and extreme.
    #[test]
    fn random_correct_substitutions_through_implicit_premises_never_disagree(
        definition in definition(),
        law in law(),
    ) {
        let text = derivation_text(&definition, &law);
        let derivation = parse(&text).unwrap_or_else(|e| panic!("{text}\n{e:?}"));
        let options = Options { findings: false, limits: false, ..Options::default() };
        let report = check(&derivation, &options);
        let c = &report.steps[2];
        prop_assert_eq!(c.verdict, Verdict::Certified, "{}\n{:?}", text, c.reason);
        let numeric = c.numeric.as_ref().expect("cross-checked");
        prop_assert!(numeric.points > 0, "{}", text);
        prop_assert!(
            report.findings.iter().all(|f| f.kind != FindingKind::Internal),
            "{}\n{:?}",
            text,
            report.findings
        );
        prop_assert!(numeric.agrees, "{}\n{:?}", text, numeric);
        // s and u are solved from the two givens.
        prop_assert_eq!(report.inputs.status, InputsStatus::Consistent, "{}", text);
    }
}
