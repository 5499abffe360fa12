//! Wrong steps are refuted, not left "unproved", when a premise has its
//! symbols under a square root or is nonlinear in every symbol: the point
//! search solves such premises (isolating the root, the quadratic formula,
//! or a root enclosed by a sign change), and each counterexample is checked
//! here independently of the checker, with MPFR floats. When the search
//! finds nothing, "unproved" says what was searched.

use dtcheck::check::numeric::PointEvaluator;
use dtcheck::check::{check, Options, StepReport, Verdict};
use dtcheck::syntax::parse;
use rug::{Float, Rational};

const HEADER: &str = "symbol x \"x\" sign positive dim 1\n\
                      symbol y \"y\" sign positive dim 1\n";

fn step(source: &str, id: &str) -> StepReport {
    let d = parse(source).unwrap_or_else(|e| panic!("does not parse: {e:?}"));
    let r = check(&d, &Options::default());
    r.steps
        .into_iter()
        .find(|s| s.id == id)
        .unwrap_or_else(|| panic!("no step {id}"))
}

/// A value of a counterexample as a float: exact text (`0.25`, `1/3`) or
/// an enclosure's midpoint (`≈0.968…`).
fn value(text: &str) -> Float {
    let prec = 200;
    match text.strip_prefix('≈') {
        Some(approx) => Float::with_val(prec, Float::parse(approx).expect("a decimal")),
        None => {
            let q: Rational = if text.contains('/') {
                text.parse().expect("a fraction")
            } else {
                let f = Float::with_val(prec, Float::parse(text).expect("a decimal"));
                f.to_rational().expect("finite")
            };
            Float::with_val(prec, q)
        }
    }
}

/// `lhs − rhs` of step `id` of `source` at the counterexample of step
/// `refuted`, and the magnitude of the sides.
fn difference_at(source: &str, id: &str, s: &StepReport) -> (f64, f64) {
    let d = parse(source).expect("parses");
    let relation = &d
        .steps
        .iter()
        .find(|t| t.id.value == id)
        .expect("step")
        .relation;
    let cx = s.counterexample.as_ref().expect("a counterexample");
    let names: Vec<&str> = cx.values.iter().map(|(n, _)| n.as_str()).collect();
    let values: Vec<Float> = cx.values.iter().map(|(_, v)| value(v)).collect();
    let mut ev =
        PointEvaluator::new(&[&relation.lhs, &relation.rhs], &names, 200).expect("compiles");
    let lhs = ev.value(0, &values).expect("lhs defined").to_f64();
    let rhs = ev.value(1, &values).expect("rhs defined").to_f64();
    (lhs - rhs, lhs.abs().max(rhs.abs()).max(1.0))
}

/// The counterexample of step `id` (from premise `premise`) satisfies the
/// premise (to within the enclosures' midpoints) and not the step.
fn assert_refuted_at_a_point_of_the_premise(source: &str, premise: &str, id: &str) {
    let s = step(source, id);
    assert_eq!(s.verdict, Verdict::Refuted, "{id}: {:?}", s.reason);
    let (p, scale) = difference_at(source, premise, &s);
    assert!(p.abs() <= 1e-12 * scale, "premise {premise} fails by {p}");
    let (d, scale) = difference_at(source, id, &s);
    assert!(d.abs() > 1e-6 * scale, "step {id} holds there ({d})");
}

#[test]
fn a_wrong_step_from_a_premise_nonlinear_in_every_symbol_is_refuted() {
    let source = format!(
        "{HEADER}step 1 x^2 + y^2 = 1 given\n\
         step 2 x^2 = 1 + y^2 from 1 by rearrange\n"
    );
    assert_refuted_at_a_point_of_the_premise(&source, "1", "2");
}

#[test]
fn a_wrong_step_from_a_premise_with_its_symbols_under_square_roots_is_refuted() {
    let source = format!(
        "{HEADER}step 1 sqrt(x) + sqrt(y) = 1 given\n\
         step 2 x = 1 - y from 1 by rearrange\n"
    );
    assert_refuted_at_a_point_of_the_premise(&source, "1", "2");
}

/// The sign of the root flipped: `2ax + b = −√(b² − 4ac)` from the `+`
/// root of the quadratic formula.
#[test]
fn a_flipped_root_of_the_quadratic_formula_is_refuted() {
    let source = "symbol a \"a\" sign positive dim 1\n\
                  symbol b \"b\" sign real dim 1\n\
                  symbol c \"c\" sign real dim 1\n\
                  symbol x \"x\" sign real dim 1\n\
                  step 1 x = (-b + sqrt(b^2 - 4*a*c))/(2*a) given\n\
                  step 2 2*a*x + b = -sqrt(b^2 - 4*a*c) from 1 by rearrange\n";
    assert_refuted_at_a_point_of_the_premise(source, "1", "2");
}

/// `solve for v` from a premise with `v` under the root is not a linear
/// solve, and the step is wrong (`γ` where `γ²` belongs): the rule does
/// not apply, and the step is still refuted.
#[test]
fn a_wrong_solve_for_a_symbol_under_a_root_is_refuted() {
    let source = "symbol g \"g\" sign positive dim 1\n\
                  symbol v \"v\" sign positive dim m s^-1\n\
                  symbol c \"c\" sign positive dim m s^-1\n\
                  step 1 sqrt(1 - v^2/c^2) = 1/g given\n\
                  step 2 v = c*sqrt(1 - 1/g) from 1 by solve for v\n";
    let s = step(source, "2");
    assert!(
        s.reason
            .as_deref()
            .is_some_and(|r| r.contains("not an equation linear in v")),
        "{:?}",
        s.reason
    );
    assert_refuted_at_a_point_of_the_premise(source, "1", "2");
}

/// `x³ + x = y³ + 2y` has no solution in closed form that the search uses:
/// the root is enclosed by a sign change, and the explanation says so.
#[test]
fn a_root_known_only_by_an_enclosure_still_refutes_with_a_proof() {
    let source = format!(
        "{HEADER}step 1 x^3 + x = y^3 + 2*y given\n\
         step 2 x = y from 1 by rearrange\n"
    );
    assert_refuted_at_a_point_of_the_premise(&source, "1", "2");
    let s = step(&source, "2");
    let cx = s.counterexample.expect("counterexample");
    assert!(cx.values.iter().any(|(_, v)| v.starts_with('≈')), "{cx:?}");
    assert!(
        cx.explanation.contains("changes sign across it"),
        "{}",
        cx.explanation
    );
}

/// An equation in integers is solved for no symbol (only a linear one is
/// likely to give an integer): the reason says so, and what was drawn.
#[test]
fn an_unproved_step_says_what_was_searched() {
    let source = "symbol n \"n\" sign positive integer dim 1\n\
                  symbol m \"m\" sign positive integer dim 1\n\
                  step 1 n^2 + m^2 = 25 given\n\
                  step 2 n + m = 7 from 1 by rearrange\n";
    let s = step(source, "2");
    assert_eq!(s.verdict, Verdict::Unproved);
    let reason = s.reason.unwrap_or_default();
    assert!(
        reason.contains("none of the 400 points drawn satisfies every premise"),
        "{reason}"
    );
    assert!(
        reason.contains("premise 1 could not be solved for any of its symbols"),
        "{reason}"
    );
}

/// The same search through π: an enclosure of π, an exact solve for the
/// symbol in the denominator, and a refutation.
#[test]
fn a_wrong_step_with_pi_and_its_symbols_in_denominators_is_refuted() {
    let source = "symbol T \"T\" sign positive dim s\n\
                  symbol L \"L\" sign positive dim m\n\
                  symbol g \"g\" sign positive dim m s^-2\n\
                  symbol pi \"pi\" sign positive dim 1 constant pi\n\
                  step 1 1/(g*T^2) = 1/(4*pi^2*L) given\n\
                  step 2 T^2 = 2*pi^2*L/g from 1 by rearrange\n";
    assert_refuted_at_a_point_of_the_premise(source, "1", "2");
}
