//! `assume` facts reach every layer: the sign certificate names the fact it
//! rests on, the numeric cross-check draws only points that satisfy the
//! facts, and a counterexample satisfies them too.

use dtcheck::check::{check, FindingKind, Options, Report, Verdict};
use dtcheck::syntax::parse;

fn report(relation: &str, rule: &str) -> Report {
    let source = format!(
        "symbol x \"a number\" sign positive dim 1\n\
         symbol y \"another number\" sign positive dim 1\n\
         assume \"x below one\" x < 1\n\
         step a.1 y < 2 given\n\
         step a.2 {relation} from a.1 by {rule}\n"
    );
    let derivation = parse(&source).expect("the test derivation parses");
    check(&derivation, &Options::default())
}

#[test]
fn a_sign_that_rests_on_an_assumption_is_certified_and_says_so() {
    let r = report("y*(1 - x) < 2*(1 - x)", "multiply by 1 - x");
    let step = r.steps.iter().find(|s| s.id == "a.2").expect("a.2");
    assert_eq!(step.verdict, Verdict::Certified);
    let because = &step
        .certificate
        .as_ref()
        .expect("a certificate")
        .multiplier
        .because;
    assert!(
        because.iter().any(|b| b.contains("x below one")),
        "{because:?}"
    );
    // Points with x > 1 make 1 − x negative: drawn, they would contradict
    // the certificate and be reported as an internal error.
    let numeric = step.numeric.as_ref().expect("a numeric cross-check");
    assert!(numeric.agrees);
    assert!(numeric.points > 0);
    assert!(!r.findings.iter().any(|f| f.kind == FindingKind::Internal));
    assert!(r.all_certified());
}

#[test]
fn a_counterexample_satisfies_the_assumptions() {
    let r = report("y*(x - 1) < 2*(x - 1)", "multiply by x - 1");
    let step = r.steps.iter().find(|s| s.id == "a.2").expect("a.2");
    assert_eq!(step.verdict, Verdict::Refuted);
    let cx = step.counterexample.as_ref().expect("a counterexample");
    let x: f64 = cx
        .values
        .iter()
        .find(|(name, _)| name == "x")
        .and_then(|(_, v)| {
            let v = v.trim();
            match v.split_once('/') {
                Some((n, d)) => Some(n.parse::<f64>().ok()? / d.parse::<f64>().ok()?),
                None => v.parse().ok(),
            }
        })
        .expect("x has a value");
    assert!(x > 0.0 && x < 1.0, "x = {x}");
    assert!(!r.findings.iter().any(|f| f.kind == FindingKind::Internal));
}
