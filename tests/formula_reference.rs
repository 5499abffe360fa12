//! The capillary-wave period of derivation/examples/capillary-wave-period.deriv,
//! evaluated from its own file against 50-digit values computed outside the
//! project (mpmath: scripts/reference/capillary_wave.py), on 1,200 points
//! spread over the whole binary64 range: `correct` is the nearest binary64
//! of the reference at every point where that is a binary64 number (0
//! mismatches), `f64` never gives ∞, 0 or NaN where the exact value is a
//! normal binary64, and neither prints a number where the value leaves the
//! range.

use dtcheck::criterion::{Arithmetic, Decimal};
use dtcheck::formula::{EvaluationError, Formula, Path};
use dtcheck::syntax::parse;

const REFERENCE: &str = include_str!("data/capillary-wave-reference.csv");

struct Row {
    values: Vec<Decimal>,
    /// The reference, as a decimal of 50 digits.
    exact: String,
}

fn formula() -> Formula {
    let source = include_str!("../derivation/examples/capillary-wave-period.deriv");
    Formula::from_result(&parse(source).expect("parses")).expect("a result")
}

fn rows() -> Vec<Row> {
    REFERENCE
        .lines()
        .skip(1)
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            // The file's columns are rho, lambda, sigma: the formula's order.
            Row {
                values: cells[..3]
                    .iter()
                    .map(|c| Decimal::parse(c).expect("a number"))
                    .collect(),
                exact: cells[3].to_string(),
            }
        })
        .collect()
}

/// The reference's magnitude class as binary64.
fn nearest(exact: &str) -> f64 {
    // Rust's parser rounds the 50-digit decimal correctly; a 50-digit
    // reference is far closer than any rounding boundary it could straddle.
    exact.parse().expect("a decimal")
}

#[test]
fn the_inputs_are_the_files_order() {
    let names: Vec<String> = formula().inputs().iter().map(|i| i.name.clone()).collect();
    assert_eq!(names, ["rho", "lambda", "sigma"]);
}

#[test]
fn correct_matches_the_independent_reference_at_every_point() {
    let f = formula();
    let (mut checked, mut beyond) = (0, 0);
    for row in rows() {
        let want = nearest(&row.exact);
        match f.evaluate(Arithmetic::Correct, &row.values) {
            Ok(got) => {
                assert_eq!(got.f64.to_bits(), want.to_bits(), "{}", row.exact);
                checked += 1;
            }
            Err(EvaluationError::Range { what, .. }) => {
                // Only where the reference itself is beyond the range.
                match what {
                    "overflows" => assert!(want.is_infinite(), "{}", row.exact),
                    _ => assert_eq!(want, 0.0, "{}", row.exact),
                }
                beyond += 1;
            }
            Err(e) => panic!("{}: {e}", row.exact),
        }
    }
    assert!(
        checked >= 1000,
        "{checked} checked, {beyond} beyond the range"
    );
    assert!(beyond > 0, "the sample reaches beyond the range");
}

#[test]
fn f64_never_fails_where_the_exact_value_is_a_normal_binary64() {
    let f = formula();
    let mut worst: i64 = 0;
    for row in rows() {
        let want = nearest(&row.exact);
        if !want.is_normal() {
            continue;
        }
        let got = f
            .evaluate(Arithmetic::F64, &row.values)
            .unwrap_or_else(|e| panic!("{}: {e}", row.exact))
            .f64;
        assert!(got.is_normal(), "{}: {got}", row.exact);
        worst = worst.max((got.to_bits() as i64 - want.to_bits() as i64).abs());
    }
    // Double-double through the formula, rounded once: within an ulp.
    assert!(worst <= 1, "{worst} ulp");
}

#[test]
fn f64_naive_fails_somewhere_in_the_same_sample() {
    // The formula as written overflows or underflows in its intermediates
    // (λ³, ρλ³) where the result is representable: the point of `f64`.
    let f = formula();
    let failures = rows()
        .iter()
        .filter(|row| nearest(&row.exact).is_normal())
        .filter(|row| f.evaluate(Arithmetic::F64Naive, &row.values).is_err())
        .count();
    assert!(failures > 0);
}

/// A derivation's result against its 50-digit reference file (made by
/// scripts/reference/results.py, whose header names the columns).
struct Reference {
    formula: Formula,
    /// Inputs in the formula's order, and the reference.
    rows: Vec<Row>,
}

fn reference(deriv: &str, csv: &str) -> Reference {
    let formula = Formula::from_result(&parse(deriv).expect("parses")).expect("a result");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    // The reference's columns by the formula's input names.
    let order: Vec<usize> = formula
        .inputs()
        .iter()
        .map(|i| {
            header
                .iter()
                .position(|h| *h == i.name)
                .unwrap_or_else(|| panic!("no column {}", i.name))
        })
        .collect();
    let rows = lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            Row {
                values: order
                    .iter()
                    .map(|&k| Decimal::parse(cells[k]).expect("a number"))
                    .collect(),
                exact: cells[header.len() - 1].to_string(),
            }
        })
        .collect();
    Reference { formula, rows }
}

/// `correct` gives the nearest binary64 of the reference wherever that is
/// a number (subnormals included), and a range error exactly where it is
/// not; `f64` is within one ulp and never fails where the reference is a
/// normal binary64. Both per point and through the batch API.
fn check_against_reference(r: &Reference) {
    let (mut checked, mut beyond, mut worst) = (0, 0, 0i64);
    for row in &r.rows {
        let want = nearest(&row.exact);
        match r.formula.evaluate(Arithmetic::Correct, &row.values) {
            Ok(got) => {
                assert_eq!(got.f64.to_bits(), want.to_bits(), "{}", row.exact);
                checked += 1;
            }
            Err(EvaluationError::Range { what, .. }) => {
                match what {
                    "overflows" => assert!(want.is_infinite(), "{}", row.exact),
                    _ => assert_eq!(want, 0.0, "{}", row.exact),
                }
                beyond += 1;
            }
            Err(e) => panic!("{}: {e}", row.exact),
        }
        if want.is_normal() {
            let got = r
                .formula
                .evaluate(Arithmetic::F64, &row.values)
                .unwrap_or_else(|e| panic!("{}: {e}", row.exact))
                .f64;
            assert!(got.is_normal(), "{}: {got}", row.exact);
            worst = worst.max((got.to_bits() as i64 - want.to_bits() as i64).abs());
        }
    }
    assert!(
        checked >= 1000,
        "{checked} checked, {beyond} beyond the range"
    );
    assert!(beyond > 0, "the sample reaches beyond the range");
    assert!(worst <= 1, "f64: {worst} ulp");

    // The batch API gives the same numbers.
    let columns: Vec<Vec<f64>> = (0..r.formula.inputs().len())
        .map(|k| r.rows.iter().map(|row| row.values[k].to_f64()).collect())
        .collect();
    let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let mut ws = r.formula.workspace();
    let (mut out, mut errors) = (Vec::new(), Vec::new());
    for arith in [Arithmetic::Correct, Arithmetic::F64] {
        r.formula.evaluate_batch(
            arith,
            &slices,
            &mut ws,
            Path::Fastest,
            &mut out,
            &mut errors,
        );
        for (row, got) in r.rows.iter().zip(&out) {
            let want = nearest(&row.exact);
            if got.is_nan() {
                assert!(want == 0.0 || want.is_infinite(), "{arith}: {}", row.exact);
            } else if arith == Arithmetic::Correct || want.is_normal() {
                let ulps = (got.to_bits() as i64 - want.to_bits() as i64).abs();
                let allowed = if arith == Arithmetic::Correct { 0 } else { 1 };
                assert!(ulps <= allowed, "{arith}: {got} for {}", row.exact);
            }
        }
        assert_eq!(
            errors.len(),
            out.iter().filter(|y| y.is_nan()).count(),
            "every row without a number says why"
        );
    }
}

#[test]
fn galusinski_vigneaux_matches_its_independent_reference() {
    check_against_reference(&reference(
        include_str!("../derivation/examples/galusinski-vigneaux.deriv"),
        include_str!("data/galusinski-vigneaux-reference.csv"),
    ));
}

#[test]
fn the_explicit_viscous_limit_matches_its_independent_reference() {
    check_against_reference(&reference(
        include_str!("../derivation/examples/explicit-viscous-limit.deriv"),
        include_str!("data/explicit-viscous-limit-reference.csv"),
    ));
}

#[test]
fn the_capillary_time_step_matches_its_independent_reference() {
    check_against_reference(&reference(
        include_str!("../derivation/examples/capillary-time-step.deriv"),
        include_str!("data/capillary-time-step-reference.csv"),
    ));
}

#[test]
fn the_geostationary_radius_matches_its_independent_reference() {
    // A fractional power: r = (G·M·T²/(4π²))^(1/3).
    check_against_reference(&reference(
        include_str!("../derivation/examples/geostationary-orbit.deriv"),
        include_str!("data/geostationary-orbit-reference.csv"),
    ));
}
