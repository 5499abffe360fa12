//! The capillary-wave period of derivation/examples/capillary-wave-period.deriv,
//! evaluated from its own file against 50-digit values computed outside the
//! project (mpmath: scripts/reference/capillary_wave.py), on 1,200 points
//! spread over the whole binary64 range: `correct` is the nearest binary64
//! of the reference at every point where that is a binary64 number (0
//! mismatches), `f64` never gives ∞, 0 or NaN where the exact value is a
//! normal binary64, and neither prints a number where the value leaves the
//! range.

use dtcheck::criterion::{Arithmetic, Decimal};
use dtcheck::formula::{EvaluationError, Formula};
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
