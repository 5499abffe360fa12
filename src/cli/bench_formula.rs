//! `dtcheck bench --derivation FILE`: the general evaluator of a
//! derivation's `result`, timed in every arithmetic on one seeded sample of
//! its symbols' domains, and its error measured against MPFR at the
//! reference precision (through the same compiled formula).
//!
//! The sample draws each input from its declared domain: binary64 numbers
//! with exponents mostly in ±60 and sometimes anywhere in the binary64
//! range (subnormals included), with the sign the domain allows, and small
//! whole numbers for integer symbols. Points whose exact value is not a
//! normal binary64 are left out and counted. For the note's own file the
//! hand kernels of (1.9) are timed beside it, per point, in the same run.

use super::{write_stdout, CliError, Format};
use dtcheck::criterion::{Arithmetic, Decimal, Evaluator, ParamName, Params, Precision, RawParams};
use dtcheck::formula::{Evaluation, Formula, Input};
use dtcheck::syntax::ast::SignClass;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

/// One arithmetic's figures.
#[derive(Debug, serde::Serialize)]
struct Row {
    arith: String,
    ns_per_eval: f64,
    max_ulp: Option<f64>,
    failures: u64,
    points: usize,
    note: String,
}

/// A value from `input`'s declared domain.
fn draw(rng: &mut ChaCha8Rng, input: &Input) -> f64 {
    if input.integer {
        let n = f64::from(rng.random_range(1u8..=4));
        return match input.sign {
            SignClass::Negative | SignClass::Nonpositive => -n,
            _ => n,
        };
    }
    if matches!(
        input.sign,
        SignClass::Nonnegative | SignClass::Nonpositive | SignClass::Real
    ) && rng.random_bool(0.05)
    {
        return 0.0;
    }
    let e: i32 = if rng.random_bool(0.8) {
        rng.random_range(-60..=60)
    } else {
        rng.random_range(-1074..=1023)
    };
    let m: f64 = rng.random_range(1.0..2.0);
    let magnitude = m * 2f64.powi(e.clamp(-1022, 1023)) * 2f64.powi((e + 1022).min(0));
    let negative = match input.sign {
        SignClass::Negative | SignClass::Nonpositive => true,
        SignClass::Nonzero | SignClass::Real => rng.random_bool(0.5),
        _ => false,
    };
    if negative {
        -magnitude
    } else {
        magnitude
    }
}

/// The sample: inputs as exact binary64 decimals, and the reference value
/// of each point (points whose exact value is not a normal binary64 are
/// dropped; how many is returned too).
fn sample(
    formula: &Formula,
    points: usize,
    seed: u64,
    reference: Precision,
) -> (Vec<Vec<Decimal>>, Vec<Evaluation>, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut kept, mut values, mut dropped) = (Vec::new(), Vec::new(), 0);
    while kept.len() < points {
        let point: Vec<Decimal> = formula
            .inputs()
            .iter()
            .map(|i| Decimal::binary64(draw(&mut rng, i)))
            .collect();
        match formula.evaluate(Arithmetic::Mpfr(reference), &point) {
            Ok(v) if v.f64.is_normal() => {
                kept.push(point);
                values.push(v);
            }
            _ => dropped += 1,
        }
        if dropped > 100 * points {
            break;
        }
    }
    (kept, values, dropped)
}

/// The largest error of `results` in ulps of the reference, and how many
/// gave no finite number.
fn score(results: &[Option<f64>], reference: &[Evaluation]) -> (f64, u64) {
    let mut max_ulp: f64 = 0.0;
    let mut failures = 0;
    for (got, want) in results.iter().zip(reference) {
        match got {
            Some(x) if x.is_finite() => {
                max_ulp = max_ulp.max(want.ulps_from(*x).unwrap_or(f64::INFINITY));
            }
            _ => failures += 1,
        }
    }
    (max_ulp, failures)
}

fn measure(
    formula: &Formula,
    arith: Arithmetic,
    points: &[Vec<Decimal>],
    want: &[Evaluation],
) -> Row {
    let start = Instant::now();
    let results: Vec<Option<f64>> = points
        .iter()
        .map(|p| black_box(formula.evaluate(arith, p)).ok().map(|v| v.f64))
        .collect();
    let ns = start.elapsed().as_secs_f64() * 1e9 / points.len().max(1) as f64;
    let (max_ulp, failures) = score(&results, want);
    Row {
        arith: arith.to_string(),
        ns_per_eval: ns,
        max_ulp: Some(max_ulp),
        failures,
        points: points.len(),
        note: "general evaluator, per point".into(),
    }
}

/// The note's hand kernels per point, when the formula is the note's (1.9)
/// (its eight inputs are the note's parameters).
fn hand_rows(formula: &Formula, points: &[Vec<Decimal>], want: &[Evaluation]) -> Vec<Row> {
    let names: Vec<Option<ParamName>> = formula
        .inputs()
        .iter()
        .map(|i| ParamName::from_name(&i.name))
        .collect();
    if names.len() != 8 || names.iter().any(Option::is_none) || formula.source() != "rhs of 1.9" {
        return Vec::new();
    }
    // The hand kernels take only the points they accept (ν ∈ {1, 2}).
    let (params, want): (Vec<Params>, Vec<Evaluation>) = points
        .iter()
        .zip(want)
        .filter_map(|(p, w)| {
            let mut raw = RawParams::default();
            for (name, value) in names.iter().flatten().zip(p) {
                raw.set(*name, value.to_f64());
            }
            Params::new(raw).ok().map(|p| (p, w.clone()))
        })
        .unzip();
    [Arithmetic::F64, Arithmetic::Correct]
        .into_iter()
        .map(|arith| {
            let mut evaluator = Evaluator::new(arith);
            let start = Instant::now();
            let results: Vec<Option<f64>> = params
                .iter()
                .map(|p| black_box(evaluator.dt(p)).map(|v| v.to_f64()))
                .collect();
            let ns = start.elapsed().as_secs_f64() * 1e9 / params.len().max(1) as f64;
            let (max_ulp, failures) = score(&results, &want);
            Row {
                arith: format!("{arith} (hand kernel)"),
                ns_per_eval: ns,
                max_ulp: Some(max_ulp),
                failures,
                points: params.len(),
                note: "the note's (1.9), per point, the same sample's points with ν ∈ {1, 2}"
                    .into(),
            }
        })
        .collect()
}

/// Runs `dtcheck bench --derivation FILE`.
pub fn run(
    formula: &Formula,
    name: &str,
    points: usize,
    seed: u64,
    reference: Precision,
    format: Format,
) -> Result<(), CliError> {
    let (sample, want, dropped) = sample(formula, points, seed, reference);
    if sample.is_empty() {
        return Err(CliError::usage(
            format!("{name}: no point of the declared domains gives a normal binary64 result"),
            None,
        ));
    }
    let mut arithmetics = vec![
        Arithmetic::F64Naive,
        Arithmetic::F64,
        Arithmetic::DoubleDouble,
        Arithmetic::Correct,
    ];
    for bits in [64, 256] {
        arithmetics.push(Arithmetic::Mpfr(
            Precision::new(bits).map_err(|e| CliError::usage(e.to_string(), None))?,
        ));
    }
    let mut rows: Vec<Row> = arithmetics
        .into_iter()
        .map(|a| measure(formula, a, &sample, &want))
        .collect();
    rows.extend(hand_rows(formula, &sample, &want));
    let text = match format {
        Format::Json => {
            let json = serde_json::json!({
                "derivation": name,
                "result": formula.source(),
                "points": sample.len(),
                "dropped": dropped,
                "seed": seed,
                "reference_bits": reference.bits(),
                "rows": rows,
            });
            format!("{json:#}\n")
        }
        Format::Text => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "{name}: {} ({} points of the declared domains, seed {seed}; {dropped} more left \
                 out: their exact value is not a normal binary64; reference MPFR {} bits)",
                formula.source(),
                sample.len(),
                reference.bits()
            );
            let _ = writeln!(
                out,
                "{:<26} {:>12} {:>12} {:>9}  note",
                "arithmetic", "ns/eval", "max ulp", "failures"
            );
            for r in &rows {
                let _ = writeln!(
                    out,
                    "{:<26} {:>12.1} {:>12} {:>9}  {}",
                    r.arith,
                    r.ns_per_eval,
                    r.max_ulp.map_or("–".into(), |u| format!("{u:.3}")),
                    r.failures,
                    r.note
                );
            }
            out
        }
    };
    write_stdout(text.as_bytes())
}
