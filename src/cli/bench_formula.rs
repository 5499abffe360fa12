//! `dtcheck bench --derivation FILE`: the general evaluator of a
//! derivation's `result`, timed in every arithmetic on one seeded sample of
//! its symbols' domains, and its error measured against MPFR at the
//! reference precision (through the same compiled formula).
//!
//! The sample draws each input from its declared domain: binary64 numbers
//! with exponents mostly in ±60 and sometimes anywhere in the binary64
//! range (subnormals included), with the sign the domain allows, and small
//! whole numbers for integer symbols. Points whose exact value is not a
//! normal binary64 are left out and counted. `f64-naive`, `f64` and
//! `correct` are timed per point (one reused workspace) and as a batch
//! over columns ([`Formula::evaluate_batch`]), the general program alone.
//! For the note's own file, on the sample's points the hand kernels take,
//! the same API with the hand kernels as its fast path is timed beside the
//! general program alone and the hand kernels themselves (per point and as
//! batch kernels), in the same run, and the ratios are printed.

use super::{write_stdout, CliError, Format};
use dtcheck::criterion::{
    dt_batch_f64, Arithmetic, CorrectWorkspace, Decimal, Evaluator, ParamColumns, ParamName,
    Params, Precision, RawParams,
};
use dtcheck::formula::{Evaluation, Formula, Input, Path};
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
    /// `general` (the compiled program), `general, hand fast path` (the
    /// same API where the note's kernels apply) or `hand kernel`.
    path: String,
    /// `per point` or `batch`.
    mode: &'static str,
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
    let (max, _, failures) = score_with_mean(results, reference);
    (max, failures)
}

/// The largest and the mean error in ulps, and the failures.
fn score_with_mean(results: &[Option<f64>], reference: &[Evaluation]) -> (f64, f64, u64) {
    let mut max_ulp: f64 = 0.0;
    let (mut sum, mut n) = (0.0, 0usize);
    let mut failures = 0;
    for (got, want) in results.iter().zip(reference) {
        match got {
            Some(x) if x.is_finite() => {
                let e = want.ulps_from(*x).unwrap_or(f64::INFINITY);
                max_ulp = max_ulp.max(e);
                sum += e;
                n += 1;
            }
            _ => failures += 1,
        }
    }
    (max_ulp, sum / n.max(1) as f64, failures)
}

/// Repetitions of a batch so that each timing covers about 10⁵ evaluations.
fn repetitions(points: usize) -> usize {
    (100_000 / points.max(1)).clamp(1, 100)
}

/// The sample's points as columns, one per input.
fn columns(points: &[Vec<Decimal>], inputs: usize) -> Vec<Vec<f64>> {
    (0..inputs)
        .map(|k| points.iter().map(|p| p[k].to_f64()).collect())
        .collect()
}

/// The general evaluator per point, in the arithmetics with decimal inputs.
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
        path: "general".into(),
        mode: "per point",
        ns_per_eval: ns,
        max_ulp: Some(max_ulp),
        failures,
        points: points.len(),
        note: "general evaluator, per point, decimal inputs".into(),
    }
}

/// The general evaluator at binary64 inputs, per point with a reused
/// workspace, and as a batch over columns.
fn measure_binary64(
    formula: &Formula,
    arith: Arithmetic,
    path: Path,
    columns: &[Vec<f64>],
    want: &[Evaluation],
    label: &str,
) -> [Row; 2] {
    let n = want.len();
    let mut ws = formula.workspace();
    let mut xs = vec![0.0; columns.len()];
    let start = Instant::now();
    let mut point_results = Vec::with_capacity(n);
    for i in 0..n {
        for (x, c) in xs.iter_mut().zip(columns) {
            *x = c[i];
        }
        point_results.push(black_box(formula.evaluate_binary64(arith, &xs, &mut ws, path)).ok());
    }
    let per_point = start.elapsed().as_secs_f64() * 1e9 / n.max(1) as f64;
    let (max_ulp, failures) = score(&point_results, want);
    let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let (mut out, mut errors) = (Vec::with_capacity(n), Vec::new());
    let reps = repetitions(n);
    let mut best = f64::INFINITY;
    for _ in 0..reps.min(5) {
        let start = Instant::now();
        for _ in 0..reps {
            formula.evaluate_batch(arith, &slices, &mut ws, path, &mut out, &mut errors);
            black_box(&out);
        }
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / (reps * n.max(1)) as f64);
    }
    let batch_results: Vec<Option<f64>> = out.iter().map(|&y| (!y.is_nan()).then_some(y)).collect();
    let (batch_ulp, batch_failures) = score(&batch_results, want);
    [
        Row {
            arith: arith.to_string(),
            path: label.to_string(),
            mode: "per point",
            ns_per_eval: per_point,
            max_ulp: Some(max_ulp),
            failures,
            points: n,
            note: "binary64 inputs, one reused workspace".into(),
        },
        Row {
            arith: arith.to_string(),
            path: label.to_string(),
            mode: "batch",
            ns_per_eval: best,
            max_ulp: Some(batch_ulp),
            failures: batch_failures,
            points: n,
            note: format!(
                "Formula::evaluate_batch over columns, best of {} timings",
                reps.min(5)
            ),
        },
    ]
}

/// The note's hand kernels, per point and as batch kernels, when the
/// formula is the note's (1.9), on `params` (the sample's points they take).
fn hand_rows(params: &[Params], want: &[Evaluation]) -> Vec<Row> {
    let n = params.len();
    let mut rows = Vec::new();
    let columns = ParamColumns::new(params);
    let reps = repetitions(n);
    for arith in [Arithmetic::F64, Arithmetic::Correct] {
        let mut evaluator = Evaluator::new(arith);
        let start = Instant::now();
        let results: Vec<Option<f64>> = params
            .iter()
            .map(|p| black_box(evaluator.dt(p)).map(|v| v.to_f64()))
            .collect();
        let ns = start.elapsed().as_secs_f64() * 1e9 / n.max(1) as f64;
        let (max_ulp, failures) = score(&results, want);
        rows.push(Row {
            arith: arith.to_string(),
            path: "hand kernel".into(),
            mode: "per point",
            ns_per_eval: ns,
            max_ulp: Some(max_ulp),
            failures,
            points: n,
            note: "the note's (1.9), criterion::Evaluator".into(),
        });
        let mut out = vec![0.0; n];
        let mut correct = CorrectWorkspace::new();
        let mut best = f64::INFINITY;
        for _ in 0..reps.min(5) {
            let start = Instant::now();
            for _ in 0..reps {
                if arith == Arithmetic::Correct {
                    correct.dt_batch(columns.all(), &mut out);
                } else {
                    dt_batch_f64(columns.all(), &mut out);
                }
                black_box(&out);
            }
            best = best.min(start.elapsed().as_secs_f64() * 1e9 / (reps * n.max(1)) as f64);
        }
        let results: Vec<Option<f64>> = out.iter().map(|&x| Some(x)).collect();
        let (max_ulp, failures) = score(&results, want);
        rows.push(Row {
            arith: arith.to_string(),
            path: "hand kernel".into(),
            mode: "batch",
            ns_per_eval: best,
            max_ulp: Some(max_ulp),
            failures,
            points: n,
            note: format!("the note's batch kernel, best of {} timings", reps.min(5)),
        });
    }
    rows
}

/// The sample's points the note's hand kernels take, with their references.
fn hand_subset(
    formula: &Formula,
    points: &[Vec<Decimal>],
    want: &[Evaluation],
) -> (Vec<Vec<Decimal>>, Vec<Params>, Vec<Evaluation>) {
    let names: Vec<Option<ParamName>> = formula
        .inputs()
        .iter()
        .map(|i| ParamName::from_name(&i.name))
        .collect();
    let mut kept = (Vec::new(), Vec::new(), Vec::new());
    for (p, w) in points.iter().zip(want) {
        let mut raw = RawParams::default();
        for (name, value) in names.iter().flatten().zip(p) {
            raw.set(*name, value.to_f64());
        }
        if let Ok(params) = Params::new(raw) {
            kept.0.push(p.clone());
            kept.1.push(params);
            kept.2.push(w.clone());
        }
    }
    kept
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
    let inputs = formula.inputs().len();
    let cols = columns(&sample, inputs);
    let mut rows = Vec::new();
    for arith in [Arithmetic::F64Naive, Arithmetic::F64, Arithmetic::Correct] {
        rows.extend(measure_binary64(
            formula,
            arith,
            Path::General,
            &cols,
            &want,
            "general",
        ));
    }
    rows.push(measure(formula, Arithmetic::DoubleDouble, &sample, &want));
    for bits in [64, 256] {
        let arith = Arithmetic::Mpfr(
            Precision::new(bits).map_err(|e| CliError::usage(e.to_string(), None))?,
        );
        rows.push(measure(formula, arith, &sample, &want));
    }
    // For the note's (1.9): the general API with its fast path, beside the
    // hand kernels, on the points those take.
    let mut ratios = Vec::new();
    if formula.is_the_notes_bound() {
        let (subset, params, subset_want) = hand_subset(formula, &sample, &want);
        let subset_cols = columns(&subset, inputs);
        let hand = hand_rows(&params, &subset_want);
        for arith in [Arithmetic::F64, Arithmetic::Correct] {
            let general = measure_binary64(
                formula,
                arith,
                Path::Fastest,
                &subset_cols,
                &subset_want,
                "general, hand fast path",
            );
            let plain = measure_binary64(
                formula,
                arith,
                Path::General,
                &subset_cols,
                &subset_want,
                "general only, same points",
            );
            let hand_ns = |mode: &str| {
                hand.iter()
                    .find(|r| r.arith == arith.to_string() && r.mode == mode)
                    .map_or(f64::NAN, |r| r.ns_per_eval)
            };
            let (hand_batch, hand_point) = (hand_ns("batch"), hand_ns("per point"));
            ratios.push(serde_json::json!({
                "arith": arith.to_string(),
                "general_batch_over_hand_batch": general[1].ns_per_eval / hand_batch,
                "general_point_over_hand_point": general[0].ns_per_eval / hand_point,
                "general_only_batch_over_hand_batch": plain[1].ns_per_eval / hand_batch,
            }));
            rows.extend(general);
            rows.extend(plain);
        }
        rows.extend(hand);
    }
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
                "ratios": ratios,
            });
            format!("{json:#}\n")
        }
        Format::Text => text_table(
            name,
            formula,
            sample.len(),
            dropped,
            seed,
            reference,
            &rows,
            &ratios,
        ),
    };
    write_stdout(text.as_bytes())
}

/// The text form of `bench --derivation`: a heading, one line per row,
/// one line per ratio to the hand kernels.
#[allow(clippy::too_many_arguments)]
fn text_table(
    name: &str,
    formula: &Formula,
    points: usize,
    dropped: usize,
    seed: u64,
    reference: Precision,
    rows: &[Row],
    ratios: &[serde_json::Value],
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{name}: {} ({} points of the declared domains, seed {seed}; {dropped} more left \
         out: their exact value is not a normal binary64; reference MPFR {} bits)",
        formula.source(),
        points,
        reference.bits()
    );
    let _ = writeln!(
        out,
        "{:<10} {:<28} {:<9} {:>9} {:>9} {:>8}  note",
        "arithmetic", "path", "mode", "ns/eval", "max ulp", "failures"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{:<10} {:<28} {:<9} {:>9.1} {:>9} {:>8}  {}",
            r.arith,
            r.path,
            r.mode,
            r.ns_per_eval,
            r.max_ulp.map_or("–".into(), |u| if u < 1e6 {
                format!("{u:.3}")
            } else {
                format!("{u:.2e}")
            }),
            r.failures,
            r.note
        );
    }
    for r in ratios {
        let _ = writeln!(
            out,
            "{}: general (with fast path) / hand = {:.2}× as batch, {:.2}× per point; \
             general program alone / hand batch = {:.1}×",
            r["arith"].as_str().unwrap_or(""),
            r["general_batch_over_hand_batch"]
                .as_f64()
                .unwrap_or(f64::NAN),
            r["general_point_over_hand_point"]
                .as_f64()
                .unwrap_or(f64::NAN),
            r["general_only_batch_over_hand_batch"]
                .as_f64()
                .unwrap_or(f64::NAN),
        );
    }
    out
}

/// The speed/accuracy trade of a derivation's result for its report: the
/// general evaluator in every arithmetic (the binary64 ones as batches) on
/// `points` points of the declared domains, with the largest and mean
/// error in ulps of MPFR at 1024 bits.
pub(crate) fn trade(formula: &Formula, points: usize, seed: u64) -> Vec<dtcheck::report::TradeRow> {
    let reference = Precision::new(1024).expect("in range");
    let (sample, want, _) = sample(formula, points, seed, reference);
    if sample.is_empty() {
        return Vec::new();
    }
    let cols = columns(&sample, formula.inputs().len());
    let slices: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    let mut ws = formula.workspace();
    let mut rows = Vec::new();
    let n = sample.len();
    for arith in [Arithmetic::F64Naive, Arithmetic::F64, Arithmetic::Correct] {
        let (mut out, mut errors) = (Vec::with_capacity(n), Vec::new());
        let start = Instant::now();
        formula.evaluate_batch(
            arith,
            &slices,
            &mut ws,
            Path::Fastest,
            &mut out,
            &mut errors,
        );
        let ns = start.elapsed().as_secs_f64() * 1e9 / n as f64;
        let got: Vec<Option<f64>> = out.iter().map(|&y| (!y.is_nan()).then_some(y)).collect();
        let (max, mean, failures) = score_with_mean(&got, &want);
        rows.push(dtcheck::report::TradeRow {
            arith: arith.to_string(),
            ns_per_eval: ns,
            ns_spread: None,
            max_ulp: Some(max),
            mean_ulp: Some(mean),
            failures,
            points: n,
            note: "general evaluator, batch over columns".into(),
        });
    }
    let mut arithmetics = vec![Arithmetic::DoubleDouble];
    for bits in [64, 256, 1024] {
        if let Ok(p) = Precision::new(bits) {
            arithmetics.push(Arithmetic::Mpfr(p));
        }
    }
    for arith in arithmetics {
        // The slow ones on a prefix.
        let m = n.min(2000);
        let start = Instant::now();
        let got: Vec<Option<f64>> = sample[..m]
            .iter()
            .map(|p| black_box(formula.evaluate(arith, p)).ok().map(|v| v.f64))
            .collect();
        let ns = start.elapsed().as_secs_f64() * 1e9 / m as f64;
        let (max, mean, failures) = score_with_mean(&got, &want[..m]);
        rows.push(dtcheck::report::TradeRow {
            arith: arith.to_string(),
            ns_per_eval: ns,
            ns_spread: None,
            max_ulp: Some(max),
            mean_ulp: Some(mean),
            failures,
            points: m,
            note: "general evaluator, per point".into(),
        });
    }
    rows
}
