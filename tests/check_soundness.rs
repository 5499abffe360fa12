//! Soundness at the edges: what must never be certified, and inputs that
//! must be refused quickly rather than computed for ever.

use dtcheck::check::{check, Options, Verdict};
use dtcheck::syntax::parse;

fn verdicts(source: &str) -> Vec<Verdict> {
    let d = parse(source).unwrap_or_else(|e| panic!("does not parse: {e:?}"));
    check(&d, &Options::default())
        .steps
        .iter()
        .map(|s| s.verdict)
        .collect()
}

#[test]
fn square_roots_of_negative_numbers_are_never_certified() {
    let v = verdicts("symbol x \"x\" sign real dim 1\nstep 1 sqrt(-1)^2 = -1 by identity\n");
    assert_ne!(v[0], Verdict::Certified);
    let v = verdicts(
        "symbol x \"x\" sign real dim 1\n\
         step 1 x^2 = -1 given\n\
         step 2 x = sqrt(-1) from 1 by take square roots\n",
    );
    assert_ne!(v[1], Verdict::Certified);
    let v = verdicts(
        "symbol x \"x\" sign real dim 1\n\
         step 1 x = 1 given\n\
         step 2 x = 1 + sqrt(-2)^2 + 2 from 1 by rearrange\n",
    );
    assert_ne!(v[1], Verdict::Certified);
}

#[test]
fn nested_powers_are_refused_not_expanded() {
    let v = verdicts(
        "symbol H \"h\" sign positive dim 1\nsymbol k \"k\" sign real dim 1\n\
         step 1 k = 1/(((H^64)^64)^64) given\n\
         step 2 k*(((H^64)^64)^64) = 1 from 1 by multiply by (((H^64)^64)^64)\n",
    );
    // Refused as too large to expand (H^262144 exactly would not finish).
    assert_eq!(v[1], Verdict::Unproved);
}

#[test]
fn a_file_without_steps_is_bad_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("empty.deriv");
    std::fs::write(&file, "# nothing here\n").expect("write");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["verify", file.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("declares no steps"));
}

mod counterexamples {
    use dtcheck::check::{check, Options, Verdict};
    use dtcheck::syntax::parse;

    fn step_report(source: &str, id: &str) -> dtcheck::check::StepReport {
        let derivation = parse(source).expect("parses");
        let options = Options {
            numeric: false,
            findings: false,
            limits: false,
            ..Options::default()
        };
        check(&derivation, &options)
            .steps
            .into_iter()
            .find(|s| s.id == id)
            .expect("the step")
    }

    #[test]
    fn a_premise_undefined_everywhere_gives_no_counterexample() {
        // 1/(x − x) is undefined at every point: no point satisfies the
        // premise, so none can be printed as one where "every premise holds".
        let s = step_report(
            "title \"t\"\nsymbol x \"x\" sign positive dim 1\nsymbol y \"y\" sign positive dim 1\n\
             step 1 \"p\" y = 1/(x - x) given\nstep 2 \"c\" y = 3 from 1 by rearrange\n",
            "2",
        );
        assert_ne!(s.verdict, Verdict::Refuted);
        assert!(s.counterexample.is_none(), "{:?}", s.counterexample);
    }

    #[test]
    fn a_premise_defined_only_off_a_cancelled_divisor_is_not_used_there() {
        // y = (x − 1)/(x − 1) cancels to y = 1, but not at x = 1.
        let s = step_report(
            "title \"t\"\nsymbol x \"x\" sign positive integer dim 1\nsymbol y \"y\" sign positive dim 1\n\
             step 1 \"p\" y = (x - 1)/(x - 1) given\nstep 2 \"c\" y = 2 from 1 by rearrange\n",
            "2",
        );
        let c = s.counterexample.expect("refuted at a point where x ≠ 1");
        assert!(c.values.iter().any(|(n, v)| n == "x" && v != "1"), "{c:?}");
    }

    #[test]
    fn pi_in_an_equation_premise_does_not_stop_the_search() {
        let s = step_report(
            "title \"t\"\nsymbol T \"T\" sign positive dim s\nsymbol L \"L\" sign positive dim s\n\
             symbol rho \"rho\" sign positive dim 1\n\
             symbol pi \"pi\" sign positive dim 1 constant pi\n\
             step a \"p\" T = 2*pi*L*sqrt(rho) given\n\
             step b \"c\" T/pi = 3*L*sqrt(rho) from a by divide by pi\n",
            "b",
        );
        assert_eq!(s.verdict, Verdict::Refuted, "{:?}", s.reason);
        let c = s.counterexample.expect("a counterexample");
        let names: Vec<&str> = c.values.iter().map(|(n, _)| n.as_str()).collect();
        // Every symbol of the step, ρ (only under the root) included.
        assert_eq!(names, ["L", "T", "pi", "rho"], "{c:?}");
    }
}

mod inputs {
    use dtcheck::check::{check, FindingKind, InputsStatus, Options, Report};
    use dtcheck::syntax::parse;

    fn report(source: &str) -> Report {
        let options = Options {
            numeric: false,
            findings: false,
            limits: false,
            ..Options::default()
        };
        check(&parse(source).expect("parses"), &options)
    }

    const HEAD: &str = "title \"t\"\nsymbol lambda \"rate\" sign positive dim s^-1\n\
                        symbol tau \"time\" sign positive dim s\nsymbol h \"step\" sign positive dim s\n";

    #[test]
    fn givens_that_contradict_the_declared_signs_are_a_finding_not_a_certificate() {
        // λ > 0 and λ = −1/τ with τ > 0 cannot both hold; the derived
        // h ≤ −2τ is then "certified" from nothing.
        let r = report(&format!(
            "{HEAD}step 1.3 \"rate\" lambda = -1/tau given\n\
             step 2 \"bound\" h*lambda <= 2 given\n\
             step 3 \"h\" h <= 2/lambda from 2 by divide by lambda\n"
        ));
        assert_eq!(r.inputs.status, InputsStatus::Inconsistent);
        assert!(
            r.inputs.explanation.contains("1.3"),
            "{}",
            r.inputs.explanation
        );
        assert!(
            r.inputs.explanation.contains("lambda > 0"),
            "{}",
            r.inputs.explanation
        );
        assert!(r.findings.iter().any(|f| f.kind == FindingKind::Inputs));
        assert!(!r.all_certified());
    }

    #[test]
    fn an_assumption_that_contradicts_a_sign_is_found() {
        let r = report(&format!(
            "{HEAD}assume \"negative time\" tau < 0\nstep 1 \"s\" h = 2*tau given\n\
             step 2 \"t\" h/2 = tau from 1 by divide by 2\n"
        ));
        assert_eq!(
            r.inputs.status,
            InputsStatus::Inconsistent,
            "{:?}",
            r.inputs
        );
        assert!(r.inputs.explanation.contains("negative time"));
        assert!(!r.all_certified());
    }

    #[test]
    fn a_given_undefined_everywhere_is_inconsistent() {
        let r = report(&format!(
            "{HEAD}step 1 \"s\" h = 1/(tau - tau) given\nstep 2 \"t\" 2*h = 2/(tau - tau) from 1 by multiply by 2\n"
        ));
        assert_eq!(
            r.inputs.status,
            InputsStatus::Inconsistent,
            "{:?}",
            r.inputs
        );
        assert!(r.inputs.explanation.contains("undefined"));
    }

    #[test]
    fn consistent_inputs_come_with_a_witness_that_satisfies_them() {
        let r = report(&format!(
            "{HEAD}step 1 \"rate\" lambda = 1/tau given\nstep 2 \"bound\" h*lambda <= 2 given\n\
             step 3 \"h\" h <= 2/lambda from 2 by divide by lambda\n"
        ));
        assert_eq!(r.inputs.status, InputsStatus::Consistent);
        let value = |name: &str| -> f64 {
            let text = &r
                .inputs
                .witness
                .iter()
                .find(|(n, _)| n == name)
                .expect(name)
                .1;
            match text.split_once('/') {
                Some((p, q)) => p.parse::<f64>().expect("p") / q.parse::<f64>().expect("q"),
                None => text.parse().expect("a number"),
            }
        };
        let (lambda, tau, h) = (value("lambda"), value("tau"), value("h"));
        assert!(lambda > 0.0 && tau > 0.0 && h > 0.0);
        assert!((lambda * tau - 1.0).abs() < 1e-12 && h * lambda <= 2.0);
        assert!(r.all_certified());
    }

    #[test]
    fn inputs_neither_satisfied_nor_refuted_are_said_to_be_not_shown_consistent() {
        // n² = 2 for an integer n holds nowhere, but no point search finds
        // an integer root and no sign argument refutes it. That is said, not
        // passed over.
        let r = report(
            "title \"t\"\nsymbol n \"n\" sign positive integer dim 1\n\
             step 1 \"s\" n^2 = 2 given\nstep 2 \"t\" 2*n^2 = 4 from 1 by multiply by 2\n",
        );
        assert_eq!(r.inputs.status, InputsStatus::NotShown, "{:?}", r.inputs);
        // It says what was searched.
        assert!(
            r.inputs
                .explanation
                .contains("(400 points drawn; step 1 could not be solved for any of its symbols)"),
            "{}",
            r.inputs.explanation
        );
        assert!(r.findings.iter().any(|f| f.kind == FindingKind::Inputs));
        assert!(!r.all_certified());
    }

    /// x² = 2 holds only at an irrational x: the witness is √2, enclosed
    /// by the quadratic formula evaluated with rational intervals.
    #[test]
    fn an_irrational_witness_is_found_by_its_enclosure() {
        let r = report(
            "title \"t\"\nsymbol x \"x\" sign positive dim 1\n\
             step 1 \"s\" x^2 = 2 given\nstep 2 \"t\" 2*x^2 = 4 from 1 by multiply by 2\n",
        );
        assert_eq!(r.inputs.status, InputsStatus::Consistent, "{:?}", r.inputs);
        assert_eq!(
            r.inputs.witness,
            [("x".to_string(), "≈1.414213562373095".to_string())]
        );
        assert!(r.all_certified(), "{:?}", r.findings);
    }

    #[test]
    fn the_notes_inputs_are_consistent() {
        let r = report(include_str!("../derivation/surface-tension.deriv"));
        assert_eq!(r.inputs.status, InputsStatus::Consistent, "{:?}", r.inputs);
        assert_eq!(r.inputs.inputs, ["1.1", "1.2", "1.3", "1.6"]);
    }
}

#[test]
fn a_strict_inequality_identity_is_not_contradicted_by_rounding() {
    // a + b rounds to a when b lies 600 decades below a; the cross-check
    // must not read that as a + b > a failing.
    for relation in ["a + b > a", "a < a + b", "a + b >= a"] {
        let source = format!(
            "title \"t\"\nsymbol a \"a\" sign positive dim 1\nsymbol b \"b\" sign positive dim 1\n\
             step s {relation} by identity\n"
        );
        let report = dtcheck::check::check(
            &dtcheck::syntax::parse(&source).expect("parses"),
            &dtcheck::check::Options::default(),
        );
        assert!(report.all_certified(), "{relation}: {:?}", report.findings);
        let numeric = report.steps[0].numeric.as_ref().expect("cross-checked");
        assert!(
            numeric.agrees && numeric.points > 0,
            "{relation}: {numeric:?}"
        );
    }
}
