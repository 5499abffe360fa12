//! The moves of issue 16, one table per move, in the frame of
//! `tests/check_moves.rs`: instances of a law with renamed symbols,
//! substituting a compound expression, equating two relations that share a
//! side. For each case a premise or two, the step `s`, and what the checker
//! must say about `s`; every case also runs the numeric cross-check, which
//! must never disagree with a certified step.

use dtcheck::check::{check, FindingKind, Implication, Options, Report, StepReport, Verdict};

/// What a case expects of its step `s`.
enum Want {
    /// Certified, with this arrow.
    Certified(Implication),
    /// Refuted by a counterexample; the reason contains the text.
    Refuted(&'static str),
    /// Not certified (refuted or unproved); the reason contains the text.
    NotCertified(&'static str),
}

use Implication::{Equivalent as Iff, Implies};
use Want::{Certified, NotCertified, Refuted};

fn report(symbols: &str, body: &str) -> Report {
    let source = format!("{symbols}\n{body}\n");
    let d = dtcheck::syntax::parse(&source)
        .unwrap_or_else(|e| panic!("does not parse: {e:?}\n{source}"));
    check(&d, &Options::default())
}

fn step<'r>(r: &'r Report, id: &str) -> &'r StepReport {
    r.steps.iter().find(|s| s.id == id).expect("the step")
}

/// Check every case of a table over the same symbols.
fn table(symbols: &str, cases: &[(&str, Want)]) {
    for (body, want) in cases {
        let r = report(symbols, body);
        let s = step(&r, "s");
        let internal: Vec<_> = r
            .findings
            .iter()
            .filter(|f| f.kind == FindingKind::Internal)
            .collect();
        assert!(internal.is_empty(), "{body}: {internal:?}");
        let reason = s.reason.clone().unwrap_or_default();
        match want {
            Certified(arrow) => {
                assert_eq!(s.verdict, Verdict::Certified, "{body}: {reason}");
                assert_eq!(s.implication, Some(*arrow), "{body}");
                let numeric = s.numeric.as_ref().expect("cross-checked");
                assert!(numeric.agrees, "{body}: {numeric:?}");
                // An inequality's certificate is a sign the numbers can test.
                if s.relation.contains(['<', '>']) {
                    assert!(numeric.points > 0, "{body}: {numeric:?}");
                }
            }
            Refuted(why) => {
                assert_eq!(s.verdict, Verdict::Refuted, "{body}: {reason}");
                assert!(s.counterexample.is_some(), "{body}");
                assert!(reason.contains(why), "{body}: `{reason}` lacks `{why}`");
            }
            NotCertified(why) => {
                assert_ne!(s.verdict, Verdict::Certified, "{body}");
                assert!(reason.contains(why), "{body}: `{reason}` lacks `{why}`");
            }
        }
    }
}

const PHYSICS: &str = "symbol F \"force\" sign positive dim kg m s^-2\n\
                       symbol F_1 \"force on body 1\" sign positive dim kg m s^-2\n\
                       symbol m \"mass\" sign positive dim kg\n\
                       symbol m_1 \"mass of body 1\" sign positive dim kg\n\
                       symbol m_2 \"mass of body 2\" sign positive dim kg\n\
                       symbol a \"acceleration\" sign positive dim m s^-2\n\
                       symbol a_1 \"acceleration of body 1\" sign positive dim m s^-2\n\
                       symbol u \"a real speed-like number\" sign real dim kg\n\
                       symbol k \"an integer\" sign positive integer dim 1\n\
                       symbol j \"another integer\" sign positive integer dim 1\n\
                       symbol t \"a positive number\" sign positive dim 1";

#[test]
fn an_instance_of_a_law_renames_its_symbols_within_their_domains() {
    table(
        PHYSICS,
        &[
            (
                "step law F = m*a given\nstep s F_1 = m_1*a_1 instance of law with F -> F_1, m -> m_1, a -> a_1",
                Certified(Implies),
            ),
            // Rearranged, and a compound replacement certified positive.
            (
                "step law F = m*a given\nstep s a_1 = F_1/(m_1 + m_2) instance of law with F -> F_1, m -> m_1 + m_2, a -> a_1",
                Certified(Implies),
            ),
            // The renamings apply at once: exchanging two symbols is fine.
            (
                "step law F = m*a given\nstep s F = m_1*a instance of law with m -> m_1",
                Certified(Implies),
            ),
            // An inequality law keeps its direction under a positive factor.
            (
                "step law m*a < F given\nstep s 2*m_1*a < 2*F instance of law with m -> m_1",
                Certified(Implies),
            ),
            // An integer symbol only by an integer expression.
            (
                "step law k*t > 0 given\nstep s j*t > 0 instance of law with k -> j",
                Certified(Implies),
            ),
            (
                "step law k*t > 0 given\nstep s (j + 1)*t > 0 instance of law with k -> j + 1",
                Certified(Implies),
            ),
            (
                "step law k*t > 0 given\nstep s t/2 > 0 instance of law with k -> 1/2",
                NotCertified("integer"),
            ),
            // The replacement must be certified in the renamed symbol's domain.
            (
                "step law F = m*a given\nstep s F_1 = (m_1 - m_2)*a_1 instance of law with F -> F_1, m -> m_1 - m_2, a -> a_1",
                NotCertified("not certified to be one"),
            ),
            (
                "step law F = m*a given\nstep s F_1 = u*a_1 instance of law with F -> F_1, m -> u, a -> a_1",
                NotCertified("of unknown sign"),
            ),
            // The instance must be what the step says.
            (
                "step law F = m*a given\nstep s F_1 = m*a_1 instance of law with F -> F_1, m -> m_1, a -> a_1",
                Refuted("is not (law) with"),
            ),
            (
                "step law F = m*a given\nstep s F_1 = 2*m_1*a_1 instance of law with F -> F_1, m -> m_1, a -> a_1",
                Refuted("is not (law) with"),
            ),
            // Dimensions must agree.
            (
                "step law F = m*a given\nstep s F = a_1*a instance of law with m -> a_1",
                NotCertified("same dimension"),
            ),
            // Capture: the replacement mentions a symbol the law keeps.
            (
                "step law F = m*a given\nstep s F = (m_1 + 0*a)*a instance of law with m -> m_1 + 0*a",
                NotCertified("capture"),
            ),
            (
                "step law F = m*a given\nstep s F_1 = m*a instance of law with F -> F_1, m -> m",
                Certified(Implies),
            ),
            // Nothing to rename, or renamed twice.
            (
                "step law F = m*a given\nstep s F = m*a instance of law with m_1 -> m_2",
                NotCertified("does not occur"),
            ),
            (
                "step law F = m*a given\nstep s F = m_1*a instance of law with m -> m_1, m -> m_2",
                NotCertified("renamed twice"),
            ),
        ],
    );
}

#[test]
fn an_instance_of_a_premise_that_is_not_certified_is_not_certified() {
    let r = report(
        PHYSICS,
        "step law F = m*a given\n\
         step bad F = 2*m*a from law by rearrange\n\
         step s F_1 = 2*m_1*a instance of bad with F -> F_1, m -> m_1",
    );
    let s = step(&r, "s");
    assert_eq!(s.verdict, Verdict::Unproved, "{:?}", s.reason);
    assert!(
        s.reason
            .as_deref()
            .unwrap_or_default()
            .contains("not a law"),
        "{:?}",
        s.reason
    );
}

#[test]
fn an_instance_says_what_it_certified() {
    let r = report(
        PHYSICS,
        "step law F = m*a given\nstep s F_1 = m_1*a instance of law with F -> F_1, m -> m_1",
    );
    let s = step(&r, "s");
    assert_eq!(s.verdict, Verdict::Certified, "{:?}", s.reason);
    let notes = s.notes.join(" ");
    assert!(
        notes.contains("holds wherever law (law) holds for all F, m"),
        "{notes}"
    );
    assert!(notes.contains("m_1 > 0"), "{notes}");
}

#[test]
fn an_instance_refuses_a_symbol_an_assumption_constrains() {
    let r = report(
        &format!("{PHYSICS}\nassume \"light\" m < m_2"),
        "step law F = m*a given\nstep s F = m_1*a instance of law with m -> m_1",
    );
    let s = step(&r, "s");
    assert_ne!(s.verdict, Verdict::Certified);
    assert!(
        s.reason
            .as_deref()
            .unwrap_or_default()
            .contains("constrains `m`"),
        "{:?}",
        s.reason
    );
}

const SUMS: &str = "symbol d_1 \"first distance\" sign positive dim m\n\
                    symbol d_2 \"second distance\" sign positive dim m\n\
                    symbol r \"their sum\" sign positive dim m\n\
                    symbol T \"a period\" sign positive dim s\n\
                    symbol c \"a constant\" sign positive dim m^3 s^-2";

#[test]
fn a_compound_expression_is_replaced_by_what_an_equation_says_it_equals() {
    table(
        SUMS,
        &[
            (
                "step p T^2*c = (d_1 + d_2)^3 given\nstep q d_1 + d_2 = r given\nstep s T^2*c = r^3 from p, q by substitute d_1 + d_2",
                Certified(Iff),
            ),
            // Either side of the equation, the expression in any order.
            (
                "step p T^2*c = (d_1 + d_2)^3 given\nstep q r = d_2 + d_1 given\nstep s T^2*c = r^3 from p, q by substitute d_1 + d_2",
                Certified(Iff),
            ),
            // Only one occurrence replaced.
            (
                "step p T^2*c = (d_1 + d_2)^2*(d_1 + d_2) given\nstep q d_1 + d_2 = r given\nstep s T^2*c = r^2*(d_1 + d_2) from p, q by substitute d_1 + d_2",
                Certified(Iff),
            ),
            // An inequality, and a strict one made non-strict.
            (
                "step p c < (d_1 + d_2)^3/T^2 given\nstep q d_1 + d_2 = r given\nstep s c <= r^3/T^2 from p, q by substitute d_1 + d_2",
                Certified(Implies),
            ),
            // Wrong replacement.
            (
                "step p T^2*c = (d_1 + d_2)^3 given\nstep q d_1 + d_2 = r given\nstep s T^2*c = r^2 from p, q by substitute d_1 + d_2",
                Refuted("does not give this relation"),
            ),
            (
                "step p T^2*c = (d_1 + d_2)^3 given\nstep q d_1 - d_2 = r given\nstep s T^2*c = r^3 from p, q by substitute d_1 + d_2",
                NotCertified("neither side of (q)"),
            ),
            (
                "step p T^2*c = (d_1 + d_2)^3 given\nstep q d_1 + d_2 < r given\nstep s T^2*c = r^3 from p, q by substitute d_1 + d_2",
                NotCertified("not an equation"),
            ),
            // An equation that determines none of the symbols of the expression.
            (
                "step p T^2*c = (d_1^2 + d_2^2)*r given\nstep q d_1^2 + d_2^2 = r^2 given\nstep s T^2*c = r^3 from p, q by substitute d_1^2 + d_2^2",
                NotCertified("determines none"),
            ),
        ],
    );
}

const REALS: &str = "symbol x \"x\" sign real dim 1\n\
                     symbol y \"y\" sign real dim 1\n\
                     symbol z \"z\" sign real dim 1";

#[test]
fn two_relations_that_share_a_side_are_equated_by_transitivity() {
    table(
        REALS,
        &[
            ("step p1 x = z given\nstep p2 y = z given\nstep s x = y from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 z = x given\nstep p2 z = y given\nstep s x = y from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 x < z given\nstep p2 y = z given\nstep s x < y from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 x = z given\nstep p2 y > z given\nstep s y > x from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 x = z given\nstep p2 y = z given\nstep s x = 2*y from p1, p2 by transitivity", Refuted("is not")),
        ],
    );
}

const ROOTS: &str = "symbol a \"a\" sign nonnegative dim 1\n\
                     symbol b \"b\" sign positive dim 1\n\
                     symbol x \"x\" sign real dim 1\n\
                     symbol y \"y\" sign nonnegative dim 1";

#[test]
fn roots_of_nonnegative_radicands_combine_into_one() {
    table(
        ROOTS,
        &[
            (
                "step s sqrt(a)*sqrt(b) = sqrt(a*b) by combine roots",
                Certified(Iff),
            ),
            (
                "step s 2*sqrt(a)*x*sqrt(b) = 2*x*sqrt(b*a) by combine roots",
                Certified(Iff),
            ),
            (
                "step s sqrt(a)/sqrt(b) = sqrt(a/b) by combine roots",
                Certified(Iff),
            ),
            (
                "step p x < sqrt(a)*sqrt(b) given\nstep s x < sqrt(a*b) from p by combine roots",
                Certified(Iff),
            ),
            // √x·√x is not x for a negative x (both sides undefined there),
            // and √(−1)·√(−1) ≠ √1: the radicands must be certified.
            (
                "step s sqrt(x)*sqrt(y) = sqrt(x*y) by combine roots",
                NotCertified("cannot show that x ≥ 0"),
            ),
            (
                "step s sqrt(a)/sqrt(y) = sqrt(a/y) by combine roots",
                NotCertified("cannot show that y > 0"),
            ),
            (
                "step s sqrt(a)*sqrt(b) = sqrt(2*a*b) by combine roots",
                NotCertified("does not hold identically"),
            ),
            (
                "step s sqrt(a*b) = sqrt(a*b) by combine roots",
                NotCertified("no product or quotient"),
            ),
        ],
    );
}

const EARTH: &str = "symbol g \"gravity at the surface\" sign positive dim m s^-2\n\
                     symbol R \"radius of the Earth\" sign positive dim m\n\
                     symbol G \"gravitational constant\" sign positive dim kg^-1 m^3 s^-2\n\
                     symbol M \"mass of the Earth\" sign positive dim kg\n\
                     symbol pi \"pi\" sign positive dim 1 constant pi\n\
                     step v.g g = 9.81 m s^-2 given\n\
                     step v.R R = 6371 km given\n\
                     step v.G G = 6.674e-11 m^3/(kg s^2) given\n\
                     step f M = g*R^2/G given";

#[test]
fn a_value_is_evaluated_exactly_within_its_declared_tolerance() {
    table(
        EARTH,
        &[
            ("step s M ~= 5.97e24 kg from f, v.g, v.R, v.G by evaluate within 1e-3", Certified(Implies)),
            ("step s M ≈ 5.966e24 kg from f, v.g, v.R, v.G by evaluate within 1e-3", Certified(Implies)),
            // The side itself, when every symbol has a value.
            ("step s g*R^2/G ≈ 5.97e24 kg from v.g, v.R, v.G by evaluate within 1e-3", Certified(Implies)),
            // π and square roots are enclosed rigorously.
            ("step s 2*pi*sqrt(R/g) ≈ 5063 s from v.g, v.R by evaluate within 1e-3", Certified(Implies)),
            ("step s R = 6371000 m from v.R by evaluate", Certified(Implies)),
            // Outside the tolerance: refuted at the premises' values.
            ("step s M ≈ 6.0e24 kg from f, v.g, v.R, v.G by evaluate within 1e-3", Refuted("outside")),
            ("step s R = 6371 m from v.R by evaluate", NotCertified("outside")),
            ("step s M ≈ 5.97e24 kg from f, v.g, v.R by evaluate within 1e-3", NotCertified("no premise gives a value")),
            ("step s M ≈ 5.97e24 kg from f, v.g, v.R, v.G by evaluate", NotCertified("declares its relative tolerance")),
            // An approximation is no premise of another rule.
            (
                "step a M ≈ 5.97e24 kg from f, v.g, v.R, v.G by evaluate within 1e-3\nstep s 2*M ≈ 1.194e25 kg from a by multiply by 2",
                NotCertified("approximate"),
            ),
        ],
    );
}

#[test]
fn a_unit_must_agree_with_the_dimension_of_the_other_side() {
    let r = report(
        EARTH,
        "step s M ≈ 5.97e24 m from f, v.g, v.R, v.G by evaluate within 1e-3",
    );
    let s = step(&r, "s");
    assert!(!s.dimension.consistent, "{:?}", s.dimension);
    assert!(
        r.findings
            .iter()
            .any(|f| f.kind == FindingKind::Dimension && f.message.contains("unit")),
        "{:?}",
        r.findings
    );
    let r = report(
        EARTH,
        "step s M ≈ 5.97e24 kg from f, v.g, v.R, v.G by evaluate within 1e-3",
    );
    assert!(step(&r, "s").dimension.consistent);
    assert!(
        !r.findings.iter().any(|f| f.kind == FindingKind::Dimension),
        "{:?}",
        r.findings
    );
}

#[test]
fn an_equation_gives_its_roots_as_cases() {
    table(
        "symbol x \"x\" sign real dim 1\n\
         symbol y \"y\" sign nonnegative dim 1\n\
         symbol p \"p\" sign positive dim 1",
        &[
            (
                "step p1 x^2 = y given\nstep s x = sqrt(y) or x = -sqrt(y) from p1 by take square roots",
                Certified(Iff),
            ),
            (
                "step p1 x^2 - 3*x + 2 = 0 given\nstep s x = 1 or x = 2 from p1 by solve for x",
                Certified(Iff),
            ),
            (
                "step p1 p*x^2 = p*(3*x - 2) given\nstep s x = 2 or x = 1 from p1 by solve for x",
                Certified(Iff),
            ),
            (
                "step p1 x^2 - 3*x + 2 = 0 given\nstep s x = 1 or x = 3 from p1 by solve for x",
                Refuted("not a multiple"),
            ),
            (
                "step p1 x^2 = y given\nstep s x = sqrt(y) or x = -sqrt(y) from p1 by rearrange",
                NotCertified("several results"),
            ),
            (
                "step p1 x^2 = y given\nstep c x = sqrt(y) or x = -sqrt(y) from p1 by take square roots\nstep s x = sqrt(y) from c by rearrange",
                NotCertified("no rule takes as a premise"),
            ),
        ],
    );
}

#[test]
fn a_datum_is_no_law_to_instantiate() {
    let r = report(
        PHYSICS,
        "step v m = 2 given\nstep s m_1 = 2 instance of v with m -> m_1",
    );
    let s = step(&r, "s");
    assert_ne!(s.verdict, Verdict::Certified);
    assert!(
        s.reason
            .as_deref()
            .unwrap_or_default()
            .contains("datum is no law"),
        "{:?}",
        s.reason
    );
}

#[test]
fn the_new_syntax_refuses_what_it_cannot_mean() {
    let refused = |source: &str, code: &str| {
        let errors = dtcheck::syntax::parse(source).expect_err("refused");
        assert!(
            errors.iter().any(|e| e.code == code),
            "{source}: {errors:?}"
        );
    };
    let x = "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign nonnegative dim 1\n";
    refused(
        &format!("{x}assume \"about\" x ~= 2"),
        "approximate-assumption",
    );
    refused(&format!("{x}step 1 x = 1 or x = 2 given"), "given-cases");
    refused(
        &format!("{x}step 1 x^2 = y given\nstep 2 x = sqrt(y) or x = -sqrt(y) from 1 by take square roots\nresult rhs of 2"),
        "not-one-relation",
    );
    refused(
        &format!("{x}step 1 x = 2 given\nstep 2 x ~= 2 from 1 by evaluate within 2"),
        "tolerance-range",
    );
    // A word after a number that is no unit stays a missing operator.
    refused(&format!("{x}step 1 x = 2 y given"), "unexpected-token");
    refused(&format!("{x}step 1 2 y = x given"), "missing-relation");
}

#[test]
fn a_number_with_a_unit_is_converted_to_si_exactly() {
    let d = dtcheck::syntax::parse(
        "symbol R \"radius\" sign positive dim m\nstep 1 R = 6371 km given\nstep 2 R = 6.371e6 m from 1 by evaluate",
    )
    .expect("parses");
    let r = check(&d, &Options::default());
    assert_eq!(
        step(&r, "2").verdict,
        Verdict::Certified,
        "{:?}",
        step(&r, "2").reason
    );
    assert!(step(&r, "1").dimension.consistent);
}

#[test]
fn the_other_symbol_mutant_of_an_instance_is_caught() {
    use dtcheck::mutate::{mutate, MutateOptions};
    let source = format!(
        "{PHYSICS}\nstep law F = m*a given\nstep s F_1 = m_1*a_1 instance of law with F -> F_1, m -> m_1, a -> a_1\n\
         step t F_1/m_1 = a_1 from s by rearrange"
    );
    let d = dtcheck::syntax::parse(&source).expect("parses");
    let report = mutate(&d, &MutateOptions::default());
    let other = report
        .by_operator
        .iter()
        .find(|t| t.name == "other-symbol")
        .expect("the operator");
    // `m_1 → m` (the rename forgotten), `m_1 → m_2`, `a_1 → a`, …
    assert!(other.mutants >= 4, "{other:?}");
    assert_eq!(other.missed, 0, "{:#?}", report.survivors);
    assert!(other.caught >= 4, "{other:?}");
}

#[test]
fn a_divisor_that_is_zero_in_disguise_is_no_certified_multiple() {
    // `1/|u| − 1/u` has the numerator `u − |u|`, which the algebra's
    // rationalisation turns into u² − u² = 0: dividing by it used to
    // divide by zero (a panic) instead of failing the step.
    let r = report(
        "symbol u \"u\" sign nonzero dim 1\nsymbol U \"U\" sign positive dim 1",
        "step p abs(u) <= u given\nstep s 1/U <= 1/abs(u) from p by raise to power -1",
    );
    assert_ne!(step(&r, "s").verdict, Verdict::Certified);
}
