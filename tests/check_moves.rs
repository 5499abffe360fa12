//! The moves real derivations make, one table per rule: for each case a
//! premise or two, the step `s`, and what the checker must say about `s` —
//! certified with ⇔ or ⇒, or not certified (refuted with a point where the
//! premises hold, or unproved) with a reason naming what failed. Every case
//! also runs the numeric cross-check, which must never disagree with a
//! certified step (an internal-error finding).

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

const REALS: &str = "symbol x \"x\" sign real dim 1\n\
                     symbol y \"y\" sign real dim 1\n\
                     symbol z \"z\" sign real dim 1\n\
                     symbol a \"a\" sign nonnegative dim 1\n\
                     symbol p \"p\" sign positive dim 1\n\
                     symbol q \"q\" sign positive dim 1\n\
                     symbol n \"n\" sign negative dim 1\n\
                     symbol w \"w\" sign nonzero dim 1";

#[test]
fn split_abs_gives_either_side_of_a_bounded_absolute_value() {
    table(
        REALS,
        &[
            (
                "step p1 abs(x) < y given\nstep s x < y from p1 by split abs",
                Certified(Implies),
            ),
            (
                "step p1 abs(x) < y given\nstep s -y < x from p1 by split abs",
                Certified(Implies),
            ),
            // Any rearrangement of a side, up to a positive factor.
            (
                "step p1 abs(x) < y given\nstep s x + y > 0 from p1 by split abs",
                Certified(Implies),
            ),
            (
                "step p1 abs(x) <= y given\nstep s 2*x <= 2*y from p1 by split abs",
                Certified(Implies),
            ),
            (
                "step p1 y >= abs(x - 1) given\nstep s x - 1 <= y from p1 by split abs",
                Certified(Implies),
            ),
            // A non-strict bound gives only non-strict sides.
            (
                "step p1 abs(x) <= y given\nstep s x < y from p1 by split abs",
                NotCertified("non-strict"),
            ),
            (
                "step p1 abs(x) < y given\nstep s y < x from p1 by split abs",
                Refuted("neither side"),
            ),
            // |x| > y and |x| = y are two cases each.
            (
                "step p1 abs(x) > y given\nstep s x > y from p1 by split abs",
                NotCertified("two cases"),
            ),
            (
                "step p1 abs(x) = y given\nstep s x <= y from p1 by split abs",
                NotCertified("two cases"),
            ),
            (
                "step p1 x < y given\nstep s x < y from p1 by split abs",
                NotCertified("abs(x) < y"),
            ),
        ],
    );
}

#[test]
fn raising_both_sides_to_a_power_needs_certified_signs() {
    table(
        REALS,
        &[
            (
                "step p1 a < p given\nstep s a^2 < p^2 from p1 by square both sides",
                Certified(Iff),
            ),
            (
                "step p1 a < p given\nstep s a^2 <= p^2 from p1 by square both sides",
                Certified(Implies),
            ),
            (
                "step p1 a <= p given\nstep s p^2 >= a^2 from p1 by raise to power 2",
                Certified(Iff),
            ),
            // The smaller side ≥ 0 is enough; the way back is lost.
            (
                "step p1 1 < x given\nstep s 1 < x^2 from p1 by square both sides",
                Certified(Implies),
            ),
            // Both sides ≤ 0: squaring reverses the relation.
            (
                "step p1 x < n given\nstep s x^2 > n^2 from p1 by square both sides",
                Certified(Implies),
            ),
            (
                "step p1 x < n given\nstep s x^2 < n^2 from p1 by square both sides",
                Refuted("reverses"),
            ),
            (
                "step p1 x < p given\nstep s x^2 < p^2 from p1 by square both sides",
                Refuted("cannot certify"),
            ),
            // Odd powers are monotone everywhere.
            (
                "step p1 x < y given\nstep s x^3 < y^3 from p1 by raise to power 3",
                Certified(Iff),
            ),
            // Reciprocals of one sign reverse the relation.
            (
                "step p1 q < p given\nstep s 1/p < 1/q from p1 by raise to power -1",
                Certified(Iff),
            ),
            (
                "step p1 n < x given\nstep s 1/n > 1/x from p1 by raise to power (-1)",
                NotCertified("cannot certify how x^-1"),
            ),
            (
                "step p1 q < p given\nstep s 1/q < 1/p from p1 by raise to power -1",
                Refuted("reverses"),
            ),
            (
                "step p1 n < q given\nstep s 1/n < 1/q from p1 by raise to power -1",
                Certified(Iff),
            ),
            // Equations: always a consequence, reversible when one-to-one.
            (
                "step p1 x = p given\nstep s x^2 = p^2 from p1 by square both sides",
                Certified(Implies),
            ),
            (
                "step p1 q = p given\nstep s q^2 = p^2 from p1 by square both sides",
                Certified(Iff),
            ),
            (
                "step p1 x < p given\nstep s x^2 = p^2 from p1 by square both sides",
                NotCertified("equation"),
            ),
            (
                "step p1 a < p given\nstep s a^2 < p^3 from p1 by square both sides",
                NotCertified("raised to the power 2"),
            ),
        ],
    );
    assert!(
        dtcheck::syntax::parse("symbol x \"x\" sign real dim 1\nstep 1 x = 1 given\nstep 2 1 = 1 from 1 by raise to power 0\n").is_err(),
        "power 0 is refused"
    );
}

#[test]
fn square_roots_are_taken_against_any_certified_nonnegative_bound() {
    table(
        REALS,
        &[
            (
                "step p1 x^2 <= 1 given\nstep s abs(x) <= 1 from p1 by take square roots",
                Certified(Iff),
            ),
            (
                "step p1 x^2 < 4*p^2 given\nstep s abs(x) < 2*p from p1 by take square roots",
                Certified(Iff),
            ),
            (
                "step p1 x^2 <= p given\nstep s abs(x) <= sqrt(p) from p1 by take square roots",
                Certified(Iff),
            ),
            (
                "step p1 x^2 < p^2 given\nstep s x < p from p1 by take square roots",
                Certified(Implies),
            ),
            (
                "step p1 x^2 < p^2 given\nstep s abs(x) <= p from p1 by take square roots",
                Certified(Implies),
            ),
            (
                "step p1 a^2 = p^2 given\nstep s a = p from p1 by take square roots",
                Certified(Iff),
            ),
            (
                "step p1 x^2 = p^2 given\nstep s abs(x) = p from p1 by take square roots",
                Certified(Iff),
            ),
            (
                "step p1 x^2 = p^2 given\nstep s x = p from p1 by take square roots",
                NotCertified("may be negative"),
            ),
            (
                "step p1 x^2 <= p^2 given\nstep s abs(x) < p from p1 by take square roots",
                NotCertified("non-strict"),
            ),
            (
                "step p1 x^2 < y^2 given\nstep s abs(x) < y from p1 by take square roots",
                NotCertified("cannot certify that y ≥ 0"),
            ),
            (
                "step p1 x^2 < p^2 given\nstep s abs(x) < 2*p from p1 by take square roots",
                NotCertified("not a positive multiple"),
            ),
        ],
    );
}

#[test]
fn transitivity_chains_through_a_middle_term_that_matches_exactly() {
    table(
        REALS,
        &[
            ("step p1 x < y given\nstep p2 y <= z given\nstep s x < z from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 x <= y given\nstep p2 y < z given\nstep s x <= z from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 x = y given\nstep p2 y = z given\nstep s x = z from p1, p2 by transitivity", Certified(Implies)),
            // Equations are read either way round; premises in any order.
            ("step p1 y = x given\nstep p2 y = z given\nstep s x = z from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 y <= z given\nstep p2 x < y given\nstep s x < z from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 z > y given\nstep p2 y > x given\nstep s z > x from p1, p2 by transitivity", Certified(Implies)),
            // The middle term matches after normalisation, the step up to a positive factor.
            ("step p1 x < y + y given\nstep p2 2*y <= z given\nstep s 2*x < 2*z from p1, p2 by transitivity", Certified(Implies)),
            ("step p1 x <= y given\nstep p2 y <= z given\nstep s x < z from p1, p2 by transitivity", NotCertified("neither premise is strict")),
            ("step p1 x < 2*y given\nstep p2 y < z given\nstep s x < z from p1, p2 by transitivity", NotCertified("share no middle term")),
            ("step p1 x < y given\nstep p2 y < z given\nstep s z < x from p1, p2 by transitivity", Refuted("")),
            ("step p1 x = y given\nstep p2 y < z given\nstep s x = z from p1, p2 by transitivity", NotCertified("not an equation")),
        ],
    );
}

#[test]
fn weaken_certifies_a_looser_bound_as_a_consequence() {
    table(
        REALS,
        &[
            (
                "step p1 x < p given\nstep s x < p + q from p1 by weaken",
                Certified(Implies),
            ),
            (
                "step p1 x < p given\nstep s x <= p + a from p1 by weaken",
                Certified(Implies),
            ),
            (
                "step p1 x <= p given\nstep s x < p + q from p1 by weaken",
                Certified(Implies),
            ),
            (
                "step p1 x = p given\nstep s x <= p + a from p1 by weaken",
                Certified(Implies),
            ),
            (
                "step p1 q < x given\nstep s n < x from p1 by weaken",
                Certified(Implies),
            ),
            // The kept side may be scaled by a constant.
            (
                "step p1 2*x < p given\nstep s x < p from p1 by weaken",
                Certified(Implies),
            ),
            // A strict step from a non-strict premise needs a positive slack.
            (
                "step p1 x <= p given\nstep s x < p + a from p1 by weaken",
                Refuted("certified > 0"),
            ),
            (
                "step p1 x < p + q given\nstep s x < p from p1 by weaken",
                Refuted("not a certified weakening"),
            ),
            (
                "step p1 x < p given\nstep s x < p + y from p1 by weaken",
                NotCertified("of unknown sign"),
            ),
            (
                "step p1 x < p given\nstep s x = p from p1 by weaken",
                NotCertified("weaker inequality"),
            ),
        ],
    );
}

#[test]
fn rearrange_cancels_a_certified_common_factor() {
    table(
        REALS,
        &[
            (
                "step p1 x = y given\nstep s 2*x = 2*y from p1 by rearrange",
                Certified(Iff),
            ),
            (
                "step p1 x = y given\nstep s w*x = w*y from p1 by rearrange",
                Certified(Iff),
            ),
            (
                "step p1 x < y given\nstep s p*x < p*y from p1 by rearrange",
                Certified(Iff),
            ),
            (
                "step p1 x < y given\nstep s -2*x > -2*y from p1 by rearrange",
                Certified(Iff),
            ),
            (
                "step p1 x*(z^2 + 1) = y*(z^2 + 1) given\nstep s x = y from p1 by rearrange",
                Certified(Iff),
            ),
            (
                "step p1 x < y given\nstep s -2*x < -2*y from p1 by rearrange",
                Refuted(""),
            ),
            (
                "step p1 x = y given\nstep s z*x = z*y from p1 by rearrange",
                NotCertified(""),
            ),
            (
                "step p1 x*z = y*z given\nstep s x = y from p1 by rearrange",
                NotCertified(""),
            ),
        ],
    );
}

#[test]
fn substitute_takes_a_symbol_of_certified_sign_from_its_square() {
    table(
        REALS,
        &[
            ("step p1 y = p given\nstep p2 p^2 = q + 1 given\nstep s y = sqrt(q + 1) from p1, p2 by substitute p", Certified(Iff)),
            ("step p1 y = n given\nstep p2 n^2 = q given\nstep s y = -sqrt(q) from p1, p2 by substitute n", Certified(Iff)),
            ("step p1 y < 1/p given\nstep p2 4*p^2 = q given\nstep s y < 2/sqrt(q) from p1, p2 by substitute p", Certified(Iff)),
            ("step p1 y = n given\nstep p2 n^2 = q given\nstep s y = sqrt(q) from p1, p2 by substitute n", Refuted("")),
            ("step p1 y = x given\nstep p2 x^2 = q given\nstep s y = sqrt(q) from p1, p2 by substitute x", NotCertified("solved for `x`")),
        ],
    );
}

#[test]
fn identity_certifies_inequalities_by_signs_or_sums_of_squares() {
    table(
        REALS,
        &[
            ("step s x^2 + 1 > 0 by identity", Certified(Iff)),
            ("step s x^2 - 2*x*y + y^2 >= 0 by identity", Certified(Iff)),
            ("step s 2*x*y <= x^2 + y^2 by identity", Certified(Iff)),
            ("step s x^2 + x*y + y^2 + 1 > 0 by identity", Certified(Iff)),
            ("step s (x - y)^2 + p > 0 by identity", Certified(Iff)),
            ("step s (x^2 + 1)/p > 0 by identity", Certified(Iff)),
            ("step s x^2 - 2*x + 2 != 0 by identity", Certified(Iff)),
            (
                "step s x^2 - 3*x*y + y^2 >= 0 by identity",
                Refuted("no sum of squares"),
            ),
            (
                "step s x^2 - 3*x*y + y^2 >= 0 by identity",
                Refuted("the sign rules give lhs − rhs of unknown sign"),
            ),
            ("step s x^2 + y^2 > 0 by identity", NotCertified("only ≥ 0")),
        ],
    );
}

#[test]
fn unequal_relations_survive_nonzero_multipliers_only() {
    table(
        REALS,
        &[
            (
                "step p1 x != y given\nstep s 2*x != 2*y from p1 by multiply by 2",
                Certified(Iff),
            ),
            (
                "step p1 x ≠ y given\nstep s -x ≠ -y from p1 by multiply by -1",
                Certified(Iff),
            ),
            (
                "step p1 x != y given\nstep s w*x != w*y from p1 by multiply by w",
                Certified(Iff),
            ),
            (
                "step p1 x != y given\nstep s x - y != 0 from p1 by rearrange",
                Certified(Iff),
            ),
            (
                "step p1 x != y given\nstep s z*x != z*y from p1 by multiply by z",
                NotCertified("nonzero"),
            ),
            (
                "step p1 x != y given\nstep s x < y from p1 by rearrange",
                NotCertified("`≠`"),
            ),
            (
                "step p1 x != y given\nstep s x != y + p from p1 by weaken",
                NotCertified("does not apply to `≠`"),
            ),
        ],
    );
    // An assumption with ≠ certifies a divisor.
    let r = report(
        REALS,
        "assume \"x is not 1\" x != 1\nstep s (x - 1)/(x - 1) = 1 by identity",
    );
    assert_eq!(step(&r, "s").verdict, Verdict::Certified);
}

#[test]
fn unicode_relations_and_the_middle_dot_read_as_their_ascii_forms() {
    let ascii = report(
        REALS,
        "step p1 x <= y given\nstep p2 y >= 2*z given\nstep s x != 2*z + p by identity",
    );
    let unicode = report(
        REALS,
        "step p1 x ≤ y given\nstep p2 y ≥ 2·z given\nstep s x ≠ 2·z + p by identity",
    );
    let relations = |r: &Report| {
        r.steps
            .iter()
            .map(|s| s.relation.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(relations(&ascii), relations(&unicode));
    assert_eq!(relations(&unicode)[1], "y >= 2*z");
}

const ANGLES: &str = "symbol pi \"π\" sign positive dim 1 constant pi\n\
                      symbol r \"r\" sign positive dim 1\n\
                      symbol t \"t\" sign real dim 1\n\
                      symbol theta \"θ\" sign real dim 1\n\
                      symbol x \"x\" sign positive dim 1\n\
                      symbol y \"y\" sign positive dim 1";

#[test]
fn fractional_powers_raise_both_sides_with_their_signs() {
    table(
        ANGLES,
        &[
            (
                "step p1 y = x^(3/2) given\nstep s y^(2/3) = x from p1 by raise to power (2/3)",
                Certified(Iff),
            ),
            (
                "step p1 y = x^(3/2) given\nstep s x^(-1/2) = y^(-1/3) from p1 by raise to power (-1/3)",
                Certified(Iff),
            ),
            (
                "step p1 y^2 < x^3 given\nstep s y < x^(3/2) from p1 by raise to power (1/2)",
                Certified(Iff),
            ),
            // A negative power reverses the relation.
            (
                "step p1 y < x given\nstep s x^(-1/3) < y^(-1/3) from p1 by raise to power (-1/3)",
                Certified(Iff),
            ),
            (
                "step p1 y < x given\nstep s y^(-1/3) < x^(-1/3) from p1 by raise to power (-1/3)",
                Refuted("decreasing"),
            ),
            // Both sides must be certified nonnegative.
            (
                "step p1 t < x given\nstep s t^(1/3) < x^(1/3) from p1 by raise to power (1/3)",
                NotCertified("not certified ≥ 0"),
            ),
            (
                "step p1 y = x^(3/2) given\nstep s y^(2/3) = 2*x from p1 by raise to power (2/3)",
                Refuted("not those of (p1) raised"),
            ),
            (
                "step s (8*x^3)^(1/3) = 2*x by identity",
                Certified(Iff),
            ),
            (
                "step s x^(1/3)*x^(2/3) = x by identity",
                Certified(Iff),
            ),
        ],
    );
}

#[test]
fn sines_and_cosines_have_their_identities_values_and_signs() {
    table(
        ANGLES,
        &[
            ("step s sin(t)^2 + cos(t)^2 = 1 by identity", Certified(Iff)),
            ("step s sin(pi/6) = 1/2 by identity", Certified(Iff)),
            ("step s cos(pi) = -1 by identity", Certified(Iff)),
            ("step s sin(-t) = -sin(t) by identity", Certified(Iff)),
            ("step s exp(t) > 0 by identity", Certified(Iff)),
            ("step s cos(t)^2 <= 1 by identity", Certified(Iff)),
            ("step s sin(t) = cos(t) by identity", Refuted("")),
            ("step s sin(t) >= 0 by identity", Refuted("")),
        ],
    );
}

#[test]
fn a_quantified_step_is_checked_pointwise_in_its_range() {
    let von_neumann = "step p1 for all theta in [0, pi]: abs(1 - 4*r*sin(theta/2)^2) <= 1 given\n\
                       step p2 for all theta in [0, pi]: -1 <= 1 - 4*r*sin(theta/2)^2 from p1 by split abs\n\
                       step p3 for all theta in [0, pi]: r*sin(theta/2)^2 <= 1/2 from p2 by rearrange\n";
    table(
        ANGLES,
        &[
            // The sign of sin(θ/2) comes from the range.
            (
                "step s for all theta in [0, pi]: sin(theta/2) >= 0 by identity",
                Certified(Iff),
            ),
            (
                "step s for all theta in [0, pi]: sin(theta) >= 1/2 by identity",
                Refuted(""),
            ),
            // θ = π is the worst mode: ⇔.
            (
                &format!("{von_neumann}step s r <= 1/2 from p3 by worst case theta = pi"),
                Certified(Iff),
            ),
            // θ = π/2 is a mode, not the worst: ⇒ only.
            (
                &format!("{von_neumann}step s r <= 1 from p3 by worst case theta = pi/2"),
                Certified(Implies),
            ),
            (
                &format!("{von_neumann}step s r <= 1/2 from p3 by worst case theta = 2*pi"),
                NotCertified("not certified to lie in the range"),
            ),
            (
                "step p1 for all theta in [0, pi]: -1 <= 1 - 4*r*sin(theta/2)^2 given\n\
                 step s for all theta in [0, pi]: r*sin(theta/2)^2 <= 1/4 from p1 by rearrange",
                Refuted(""),
            ),
        ],
    );
}

#[test]
fn a_bound_variable_only_occurs_under_its_quantifier() {
    let errors = |body: &str| -> Vec<String> {
        let source = format!("{ANGLES}\n{body}\n");
        match dtcheck::syntax::parse(&source) {
            Ok(_) => Vec::new(),
            Err(es) => es.iter().map(|e| e.code.to_string()).collect(),
        }
    };
    let given = "step p1 for all theta in [0, pi]: sin(theta) >= 0 given\n";
    assert!(errors(&format!(
        "{given}step s sin(theta) >= 0 from p1 by rearrange"
    ))
    .contains(&"unbound-variable".to_string()));
    assert!(errors(&format!(
        "{given}step s for all theta in [0, pi/2]: sin(theta) >= 0 from p1 by rearrange"
    ))
    .contains(&"quantifier-mismatch".to_string()));
    assert!(
        errors(&format!("{given}step s r >= 0 from p1 by rearrange"))
            .contains(&"quantifier-mismatch".to_string())
    );
    assert!(
        errors("step s for all theta in [0, theta]: sin(theta) >= 0 by identity")
            .contains(&"range-mentions-variable".to_string())
    );
    assert!(errors(&format!(
        "{given}step s 0 >= 0 from p1 by worst case theta = pi/2"
    ))
    .is_empty());
}

#[test]
fn coefficients_of_an_identity_over_a_range_are_compared() {
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol A \"A\" sign real dim 1\nsymbol B \"B\" sign real dim 1",
        "step p1 for all x in [0, 1]: A*x + B = 2*x + 3 given\n\
         step a A = 2 from p1 by compare coefficients of x\n\
         step b B - 3 = 0 from p1 by compare coefficients of x\n\
         step c B = 2 from p1 by compare coefficients of x\n\
         step d for all x in [0, 1]: A*x = 2*x given\n\
         step e for all x in [1, 1]: B*x = 3*x given\n\
         step f B = 3 from e by compare coefficients of x",
    );
    assert_eq!(step(&r, "a").verdict, Verdict::Certified);
    assert_eq!(step(&r, "a").implication, Some(Implies));
    assert_eq!(step(&r, "b").verdict, Verdict::Certified);
    let c = step(&r, "c");
    assert_ne!(c.verdict, Verdict::Certified);
    assert!(c
        .reason
        .as_deref()
        .unwrap_or_default()
        .contains("x^0: B - 3 = 0"));
    // A range of one point says nothing about the coefficients.
    let f = step(&r, "f");
    assert_ne!(f.verdict, Verdict::Certified);
    assert!(f
        .reason
        .as_deref()
        .unwrap_or_default()
        .contains("more than one point"));
}

#[test]
fn linear_inputs_that_contradict_each_other_are_found_exactly() {
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign positive dim 1",
        "step p1 x >= 1 given\nstep p2 x + y <= 0 given\nstep s y <= -x from p2 by rearrange",
    );
    assert!(
        r.findings
            .iter()
            .any(|f| f.kind == FindingKind::Inputs && f.message.contains("Fourier–Motzkin")),
        "{:?}",
        r.findings
    );
    // Without the sign of y the same inputs are consistent.
    let r = report(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1",
        "step p1 x >= 1 given\nstep p2 x + y <= 0 given\nstep s y <= -x from p2 by rearrange",
    );
    assert!(!r.findings.iter().any(|f| f.kind == FindingKind::Inputs));
}

#[test]
fn a_quantified_given_is_consistent_only_over_its_whole_range() {
    let r = report(
        ANGLES,
        "step p1 for all theta in [0, pi]: abs(1 - 4*r*sin(theta/2)^2) <= 1 given\n\
         step s for all theta in [0, pi]: -1 <= 1 - 4*r*sin(theta/2)^2 from p1 by split abs",
    );
    assert!(
        !r.findings.iter().any(|f| f.kind == FindingKind::Inputs),
        "{:?}",
        r.findings
    );
    // sin θ ≥ 1/2 fails at θ = 0 whatever the other symbols: never shown.
    let r = report(
        ANGLES,
        "step p1 for all theta in [0, pi]: sin(theta) >= 1/2 given\n\
         step s for all theta in [0, pi]: 2*sin(theta) >= 1 from p1 by rearrange",
    );
    assert!(
        r.findings
            .iter()
            .any(|f| f.kind == FindingKind::Inputs && f.message.contains("over the whole range")),
        "{:?}",
        r.findings
    );
}
