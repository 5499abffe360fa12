//! The approach of a derivation's result to its declared limits, in
//! numbers: what `dtcheck limits --derivation FILE` prints and the report's
//! approach figure draws.
//!
//! Each `limit "…" rhs of STEP as x -> 0 (or inf): EXPECTED` of the
//! derivation whose side is the declared result is evaluated along
//! x = x₀·10^∓(2 + 4k), the other inputs held at a base point: the side and
//! the expected expression in MPFR at 1024 bits (the exact values to far
//! more digits than shown), their relative difference, the order at which
//! it falls per decade of x, and, for each arithmetic, how well the
//! correction side − expected survives in it (the relative error of the
//! correction its side implies, ≥ 1 when the correction is lost). Nothing
//! here certifies a limit: the checker does that exactly; these are its
//! numbers.

use super::{Formula, FormulaError};
use crate::criterion::{Arithmetic, Decimal, Precision};
use crate::syntax::ast::{Derivation, LimitPoint};
use rug::Float;

/// One point of the approach.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ApproachPoint {
    /// The value of the limit's variable.
    pub x: f64,
    /// The result there (MPFR, rounded to binary64 for display).
    pub side: f64,
    /// The expected expression there.
    pub expected: f64,
    /// side − expected, exactly (MPFR), rounded to binary64.
    pub correction: f64,
    /// |side − expected| / |expected|.
    pub relative_difference: f64,
    /// The decay order of the relative difference per decade of x from the
    /// previous point (None at the first).
    pub observed_order: Option<f64>,
    /// Per arithmetic: the relative error of the correction side − expected
    /// as that arithmetic's side implies it (None where it gives no number).
    pub correction_error: Vec<(String, Option<f64>)>,
    /// Per arithmetic: |side − expected| with that arithmetic's side and
    /// the exact expected value.
    pub implied: Vec<(String, Option<f64>)>,
}

/// The approach to one declared limit.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Approach {
    /// The limit's name.
    pub name: String,
    /// The variable.
    pub variable: String,
    /// `0` or `inf`.
    pub point: &'static str,
    /// The expected expression, as text.
    pub expected: String,
    /// The points, in order of approach.
    pub points: Vec<ApproachPoint>,
}

/// The arithmetics the approach is shown in.
pub fn approach_arithmetics() -> Vec<Arithmetic> {
    ["f64-naive", "f64", "dd", "mpfr:128", "mpfr:256"]
        .iter()
        .filter_map(|name| name.parse().ok())
        .collect()
}

/// The approach of `formula` (the derivation's compiled result) to each of
/// the derivation's limits of its result, from `base` (one value per input
/// of the formula, in order; the limit's variable is scaled from its base
/// value).
pub fn approaches(
    derivation: &Derivation,
    formula: &Formula,
    base: &[Decimal],
) -> Result<Vec<Approach>, FormulaError> {
    let Some(result) = derivation.result.as_ref() else {
        return Err(FormulaError::NoResult);
    };
    let reference = Precision::new(1024).expect("in range");
    let arithmetics = approach_arithmetics();
    let mut out = Vec::new();
    for limit in &derivation.limits {
        if limit.step.value != result.step.value || limit.side.value != result.side.value {
            continue;
        }
        let Some(var) = formula
            .inputs()
            .iter()
            .position(|i| i.name == limit.variable.value)
        else {
            continue;
        };
        let expected = Formula::compile(derivation, &limit.expected)?;
        let (point, exponents): (&'static str, Vec<i32>) = match limit.point.value {
            LimitPoint::Zero => ("0", (0..=12).map(|k| -2 - 4 * k).collect()),
            LimitPoint::Infinity => ("inf", (0..=8).map(|k| 2 + 4 * k).collect()),
        };
        let mut points: Vec<ApproachPoint> = Vec::new();
        for e in exponents {
            let mut values = base.to_vec();
            let x = base[var].to_f64() * 10f64.powi(e);
            values[var] = Decimal::shortest(x);
            let exact = |f: &Formula| -> Option<Float> {
                let inputs: Vec<Decimal> = f
                    .inputs()
                    .iter()
                    .map(|i| {
                        let k = formula.inputs().iter().position(|j| j.name == i.name)?;
                        Some(values[k].clone())
                    })
                    .collect::<Option<_>>()?;
                f.evaluate(Arithmetic::Mpfr(reference), &inputs)
                    .ok()
                    .and_then(|v| v.mpfr().cloned())
            };
            let (Some(side), Some(want)) = (exact(formula), exact(&expected)) else {
                continue;
            };
            let correction = Float::with_val(reference.bits(), &side - &want);
            let relative = Float::with_val(reference.bits(), &correction / &want)
                .abs()
                .to_f64();
            let observed_order = points.last().map(|p| {
                let decades = f64::from(4);
                (p.relative_difference / relative).log10() / decades
            });
            let mut implied_all = Vec::new();
            let correction_error = arithmetics
                .iter()
                .map(|&arith| {
                    let implied = formula
                        .evaluate(arith, &values)
                        .ok()
                        .map(|v| v.mpfr_value(reference.bits()) - &want);
                    implied_all.push((
                        arith.to_string(),
                        implied.as_ref().map(|i| i.to_f64().abs()),
                    ));
                    let got = implied.map(|implied| {
                        let err =
                            Float::with_val(reference.bits(), &implied - &correction) / &correction;
                        err.abs().to_f64()
                    });
                    (arith.to_string(), got)
                })
                .collect();
            points.push(ApproachPoint {
                x,
                side: side.to_f64(),
                expected: want.to_f64(),
                correction: correction.to_f64(),
                relative_difference: relative,
                observed_order,
                correction_error,
                implied: implied_all,
            });
        }
        out.push(Approach {
            name: limit.name.value.clone(),
            variable: limit.variable.value.clone(),
            point,
            expected: limit.expected.to_string(),
            points,
        });
    }
    Ok(out)
}
