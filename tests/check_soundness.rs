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
