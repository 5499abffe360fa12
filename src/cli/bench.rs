//! `dtcheck bench`: every arithmetic on one seeded sample, timed and
//! compared with an MPFR reference.
//!
//! Timing runs each arithmetic's allocation-free kernel over chunks of the
//! sample and reports the median time per evaluation over chunks (robust to
//! interruptions on a shared machine). Accuracy is measured afterwards,
//! outside the timed region, on every point the arithmetic was run on. Slow
//! arithmetics run on a prefix of the sample sized to a time budget; the
//! output says how many points each one saw. `f64-naive`, `f64` and
//! `correct` are timed as batch kernels over the sample in columns (the
//! same harness for all three; the accuracy is that of the batch output),
//! and their notes give the per-point cost.

use super::{progress, CliError, Format};
use dtcheck::criterion::{
    dt_batch_f64, dt_batch_naive_f64, relative_error, round_to_f64, ulp_error, Arith, Arithmetic,
    CorrectWorkspace, DoubleDouble, Evaluator, Interval, Mpfr, Naive, ParamColumns, ParamSlice,
    Params, Precision, Sampler, Scaled, Value, Workspace,
};
use indicatif::ProgressBar;
use std::hint::black_box;
use std::io::Write;
use std::ops::Range;
use std::time::Instant;

/// Arguments of `dtcheck bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Number of sample points, each with a representable exact bound: 512
    /// (one timing chunk) to 1000000 (about 40 s and 1 GB of memory).
    #[arg(long, default_value_t = 100_000, value_parser = clap::value_parser!(u64).range(MIN_POINTS..=MAX_POINTS))]
    pub points: u64,
    /// Seed of the sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Precision of the reference, in bits: 2048 to 16384, and at most
    /// 2048000000 / --points (the reference then holds 256 MB).
    #[arg(long, default_value_t = 2048, value_parser = clap::value_parser!(u64).range(2048..=16384))]
    pub reference_bits: u64,
    /// Time the general evaluator of this derivation's `result` instead of
    /// the note's hand kernels (for the note's own file, both).
    #[arg(long, value_name = "FILE")]
    pub derivation: Option<std::path::PathBuf>,
}

/// Fewest sample points: one timing chunk.
const MIN_POINTS: u64 = CHUNK as u64;
/// Most sample points: about 40 s and 1 GB on a 2-core machine.
const MAX_POINTS: u64 = 1_000_000;
/// Most reference bits over the whole sample (`--points` × `--reference-bits`),
/// so that the reference values take at most 256 MB.
const MAX_REFERENCE_BITS_TOTAL: u64 = 2_048_000_000;

/// One line of the result.
#[derive(Debug, serde::Serialize)]
pub(crate) struct Row {
    pub(crate) arith: String,
    pub(crate) ns_per_eval: f64,
    /// The fastest and slowest of the timed chunks, ns per evaluation.
    pub(crate) ns_min: f64,
    pub(crate) ns_max: f64,
    pub(crate) max_ulp: Option<f64>,
    pub(crate) mean_ulp: Option<f64>,
    pub(crate) failures: u64,
    pub(crate) mismatches: u64,
    pub(crate) points: usize,
    pub(crate) note: String,
}

const CHUNK: usize = 512;
/// Wall-clock budget per arithmetic, in nanoseconds: slower ones see fewer points.
const BUDGET_NS: f64 = 2.5e9;

/// Runs `dtcheck bench`.
pub fn run(args: BenchArgs) -> Result<(), CliError> {
    if args.points.saturating_mul(args.reference_bits) > MAX_REFERENCE_BITS_TOTAL {
        return Err(CliError::usage(
            format!(
                "--points {} with --reference-bits {} would hold {} MB of reference values; at \
                 most {} MB are allowed",
                args.points,
                args.reference_bits,
                args.points * args.reference_bits / 8_000_000,
                MAX_REFERENCE_BITS_TOTAL / 8_000_000
            ),
            Some(format!(
                "keep --points × --reference-bits at most {MAX_REFERENCE_BITS_TOTAL}: at {} bits, \
                 at most {} points",
                args.reference_bits,
                MAX_REFERENCE_BITS_TOTAL / args.reference_bits
            )),
        ));
    }
    let reference_precision =
        Precision::new(args.reference_bits).map_err(|e| CliError::usage(e.to_string(), None))?;
    if let Some(file) = &args.derivation {
        let (name, derivation) = super::verify::load(&Some(file.clone()))?;
        let formula =
            dtcheck::formula::Formula::from_result(&derivation).map_err(|e| CliError::Located {
                location: name.clone(),
                message: e.to_string(),
                hint: Some("add a line `result rhs of STEP` (see derivation/README.md)".into()),
            })?;
        // The general evaluator is slower than the hand kernels: a smaller
        // default sample.
        let points = (args.points as usize).min(20_000);
        let reference = Precision::new(1024).map_err(|e| CliError::usage(e.to_string(), None))?;
        return super::bench_formula::run(
            &formula,
            &name,
            points,
            args.seed,
            reference,
            args.format,
        );
    }
    // Both bounds were checked by clap, so the count fits any usize.
    let n = args.points as usize;
    let (rows, sample, reference) = measure_all(n, args.seed, reference_precision, true);

    let mut out = std::io::stdout().lock();
    let written = match args.format {
        Format::Json => writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&rows).expect("rows serialize")
        ),
        Format::Text => write_table(&mut out, &rows, n, args.seed, args.reference_bits)
            .and_then(|()| write_coverage(&mut out, &sample, &reference)),
    };
    written.map_err(|source| CliError::Io {
        action: "write",
        path: "<stdout>".into(),
        source,
    })
}

/// Every arithmetic on one seeded sample of `n` points against a reference
/// at `reference_precision`: the rows, the sample and its reference. Shared
/// by `dtcheck bench` and the report (which runs a shorter sample).
pub(crate) fn measure_all(
    n: usize,
    seed: u64,
    reference_precision: Precision,
    show_progress: bool,
) -> (Vec<Row>, Vec<Params>, Vec<Mpfr>) {
    let bar = if show_progress {
        progress(n as u64, "sampling")
    } else {
        ProgressBar::hidden()
    };
    let (sample, reference) = build_sample(n, seed, reference_precision, &bar);
    bar.finish_and_clear();

    let p = |bits| Precision::new(bits).expect("fixed precisions are in range");
    let arithmetics = [
        Arithmetic::F32,
        Arithmetic::F64Naive,
        Arithmetic::F64,
        Arithmetic::DoubleDouble,
        Arithmetic::Correct,
        Arithmetic::Mpfr(p(53)),
        Arithmetic::Mpfr(p(64)),
        Arithmetic::Mpfr(p(128)),
        Arithmetic::Mpfr(p(256)),
        Arithmetic::Mpfr(p(1024)),
        Arithmetic::Mpfr(p(4096)),
        Arithmetic::Interval(p(53)),
        Arithmetic::Interval(p(128)),
    ];
    let bar = if show_progress {
        progress(arithmetics.len() as u64 + 1, "benchmarking")
    } else {
        ProgressBar::hidden()
    };
    let columns = ParamColumns::new(&sample);
    let mut rows = Vec::new();
    for arithmetic in arithmetics {
        rows.push(measure(arithmetic, &sample, &columns, &reference));
        bar.inc(1);
    }
    rows.push(measure_straightforward_rug(&sample, &reference));
    bar.finish_and_clear();
    (rows, sample, reference)
}

/// What the sample spans: how many results are subnormal, inviscid, and
/// the smallest and largest exact bounds.
fn write_coverage(
    out: &mut impl Write,
    sample: &[Params],
    reference: &[Mpfr],
) -> std::io::Result<()> {
    let rounded: Vec<f64> = reference.iter().map(round_to_f64).collect();
    let subnormal = rounded.iter().filter(|x| **x < f64::MIN_POSITIVE).count();
    let inviscid = sample.iter().filter(|p| p.eta() == 0.0).count();
    let (lo, hi) = rounded
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    writeln!(
        out,
        "sample: {subnormal} subnormal results, {inviscid} with eta = 0, exact dt from {lo:e} to {hi:e}"
    )
}

/// Draws points until `n` have an exact bound that is a positive, finite
/// binary64 when rounded, and computes that reference once for all.
fn build_sample(
    n: usize,
    seed: u64,
    precision: Precision,
    bar: &ProgressBar,
) -> (Vec<Params>, Vec<Mpfr>) {
    let mut ws = Workspace::<Mpfr>::new(precision);
    let mut sample = Vec::with_capacity(n);
    let mut reference = Vec::with_capacity(n);
    for params in Sampler::new(seed) {
        if sample.len() == n {
            break;
        }
        let exact = ws.dt(&params).expect("the sampler draws σν > 0");
        let rounded = round_to_f64(&exact);
        if rounded > 0.0 && rounded.is_finite() {
            sample.push(params);
            reference.push(exact);
            if sample.len() % 4096 == 0 {
                bar.set_position(sample.len() as u64);
            }
        }
    }
    (sample, reference)
}

/// ns per evaluation over the timed chunks of one arithmetic: their median
/// (the figure reported) and the fastest and slowest chunk (its spread).
#[derive(Clone, Copy, Debug)]
struct Spread {
    median: f64,
    min: f64,
    max: f64,
}

/// Times `kernel` over consecutive chunks of `0..n`, stopping when the
/// budget is spent; returns (ns per evaluation over the chunks, number of
/// points run).
fn time_chunks(n: usize, mut kernel: impl FnMut(Range<usize>)) -> (Spread, usize) {
    let mut per_eval = Vec::new();
    let mut spent = 0.0;
    let mut done = 0;
    while done < n {
        let chunk = done..(done + CHUNK).min(n);
        let len = chunk.len();
        let start = Instant::now();
        kernel(chunk);
        let ns = start.elapsed().as_nanos() as f64;
        per_eval.push(ns / len as f64);
        spent += ns;
        done += len;
        if spent > BUDGET_NS {
            break;
        }
    }
    per_eval.sort_by(f64::total_cmp);
    let spread = Spread {
        median: per_eval[per_eval.len() / 2],
        min: per_eval[0],
        max: per_eval[per_eval.len() - 1],
    };
    (spread, done)
}

/// Median ns per call of `evaluate` on each point of the sample, one point
/// at a time (the cost `dtcheck eval` pays), beside a batch kernel's.
fn per_point_ns(sample: &[Params], mut evaluate: impl FnMut(&Params)) -> f64 {
    time_chunks(sample.len(), |chunk| {
        for p in &sample[chunk] {
            evaluate(black_box(p));
        }
    })
    .0
    .median
}

/// An output buffer whose pages are already mapped: `vec![0.0; n]` would
/// get lazily zeroed pages from the allocator, and the first write to each
/// would charge a page fault (several ns a point) to the kernel timed.
fn prefaulted(n: usize) -> Vec<f64> {
    vec![f64::NAN; n]
}

/// Times a batch kernel over the sample in columns, chunk by chunk like
/// the per-point kernels, after one untimed warm-up chunk.
fn batch_kernel(
    columns: &ParamColumns,
    kernel: fn(ParamSlice<'_>, &mut [f64]),
) -> (Spread, Vec<f64>) {
    let mut out = prefaulted(columns.len());
    let warm = CHUNK.min(columns.len());
    kernel(columns.range(0..warm), &mut out[..warm]);
    let (ns, done) = time_chunks(columns.len(), |chunk| {
        kernel(black_box(columns.range(chunk.clone())), &mut out[chunk]);
    });
    out.truncate(done);
    (ns, out)
}

fn generic_kernel<T: Arith>(precision: T::Precision, points: &[Params]) -> (Spread, usize, Vec<T>) {
    let mut ws = Workspace::<T>::new(precision);
    let mut out: Vec<T> = (0..points.len()).map(|_| T::zero(precision)).collect();
    // One untimed pass warms caches and branch predictors.
    for (p, o) in points.iter().take(CHUNK).zip(out.iter_mut()) {
        ws.dt_into(p, o);
    }
    let (ns, done) = time_chunks(points.len(), |chunk| {
        for (p, o) in points[chunk.clone()].iter().zip(&mut out[chunk]) {
            ws.dt_into(black_box(p), o);
        }
    });
    out.truncate(done);
    (ns, done, out)
}

fn measure(
    arithmetic: Arithmetic,
    sample: &[Params],
    columns: &ParamColumns,
    reference: &[Mpfr],
) -> Row {
    let (ns, values, note): (Spread, Vec<Value>, String) = match arithmetic {
        Arithmetic::F32 => {
            let (ns, _, out) = generic_kernel::<Naive<f32>>((), sample);
            (
                ns,
                out.into_iter().map(|x| Value::F32(x.0)).collect(),
                String::new(),
            )
        }
        Arithmetic::F64Naive => {
            let (ns, out) = batch_kernel(columns, dt_batch_naive_f64);
            let (scalar_ns, _, _) = generic_kernel::<Naive<f64>>((), sample);
            let scalar_ns = scalar_ns.median;
            let note = format!(
                "batch kernel dt_batch_naive_f64; the per-point Naive<f64> path: {scalar_ns:.1} ns"
            );
            (ns, out.into_iter().map(Value::F64).collect(), note)
        }
        Arithmetic::F64 => {
            let (ns, out) = batch_kernel(columns, dt_batch_f64);
            // The same arithmetic one point at a time (as `dtcheck eval`
            // computes it), and the generic `Scaled<f64>` that gives `f64`
            // its b, c and Z.
            let mut point = Evaluator::new(Arithmetic::F64);
            let point_ns = per_point_ns(sample, |p| {
                black_box(point.dt(p));
            });
            let (scalar_ns, _, scalar) = generic_kernel::<Scaled<f64>>((), sample);
            let scalar_ns = scalar_ns.median;
            let worst = scalar
                .iter()
                .zip(reference)
                .map(|(x, exact)| ulp_error(&Value::F64(x.0), exact))
                .fold(0.0, f64::max);
            let note = format!(
                "batch kernel dt_batch_f64; per point: {point_ns:.1} ns; the generic Scaled<f64> path: {scalar_ns:.1} ns, max {worst:.3} ulp"
            );
            (ns, out.into_iter().map(Value::F64).collect(), note)
        }
        Arithmetic::DoubleDouble => {
            let (ns, _, out) = generic_kernel::<DoubleDouble>((), sample);
            (
                ns,
                out.into_iter().map(Value::DoubleDouble).collect(),
                String::new(),
            )
        }
        Arithmetic::Mpfr(p) => {
            let (ns, _, out) = generic_kernel::<Mpfr>(p, sample);
            (
                ns,
                out.into_iter().map(Value::Mpfr).collect(),
                String::new(),
            )
        }
        Arithmetic::Interval(p) => {
            let (ns, _, out) = generic_kernel::<Interval>(p, sample);
            (
                ns,
                out.into_iter().map(Value::Interval).collect(),
                String::new(),
            )
        }
        Arithmetic::Correct => {
            let mut ws = CorrectWorkspace::new();
            let mut out = prefaulted(sample.len());
            let (ns, done) = time_chunks(sample.len(), |chunk| {
                ws.dt_batch(black_box(columns.range(chunk.clone())), &mut out[chunk]);
            });
            out.truncate(done);
            let stats = ws.stats();
            let mut point = CorrectWorkspace::new();
            let point_ns = per_point_ns(sample, |p| {
                black_box(point.dt(p));
            });
            let note = format!(
                "batch kernel CorrectWorkspace::dt_batch, decided by double-double {}, MPFR interval {}, exact midpoint test {}; per point: {point_ns:.1} ns",
                stats.fast, stats.interval, stats.exact
            );
            (ns, out.into_iter().map(Value::F64).collect(), note)
        }
    };
    score(arithmetic.to_string(), ns, &values, reference, note)
}

/// The baseline the issue compares `correct` with: the note's formula as
/// a straightforward rug loop at 53 bits, a fresh `Float` per intermediate.
/// It is a measuring stick only, not one of the arithmetics.
fn measure_straightforward_rug(sample: &[Params], reference: &[Mpfr]) -> Row {
    use rug::Float;
    let mut out = Vec::with_capacity(sample.len());
    let (ns, done) = time_chunks(sample.len(), |chunk| {
        for p in &sample[chunk] {
            let p = black_box(p);
            let f = |x: f64| Float::with_val(53, x);
            let sigma_nu = f(p.sigma()) * f64::from(p.nu());
            let k = f(p.a()) * f(p.b()) / sigma_nu;
            let half_b = Float::with_val(53, &k * p.c()) * p.eta() * p.h() / 2u32;
            let h = f(p.h());
            let c = Float::with_val(53, &k * p.rho()) * &h * &h * &h;
            let root = (Float::with_val(53, half_b.square_ref()) + c).sqrt();
            out.push((half_b + root).to_f64());
        }
    });
    out.truncate(done);
    let values: Vec<Value> = out.into_iter().map(Value::F64).collect();
    score(
        "rug-plain:53".to_string(),
        ns,
        &values,
        reference,
        "baseline: straightforward rug loop, fresh Floats, to_f64 at the end".to_string(),
    )
}

fn score(arith: String, ns: Spread, values: &[Value], reference: &[Mpfr], note: String) -> Row {
    let mut max_ulp: f64 = 0.0;
    let mut sum_ulp = 0.0;
    let mut counted = 0u64;
    let mut failures = 0u64;
    let mut mismatches = 0u64;
    for (value, exact) in values.iter().zip(reference) {
        let failed = match value {
            Value::Interval(iv) => !dtcheck::criterion::encloses(iv, exact),
            other => {
                let x = other.to_f64();
                // Subnormal results have few significant bits, so a large
                // relative error only counts when it is also beyond an ulp.
                !x.is_finite()
                    || x == 0.0
                    || (relative_error(other, exact) > 0.01 && ulp_error(other, exact) > 1.0)
            }
        };
        if failed {
            failures += 1;
        }
        if value.to_f64() != round_to_f64(exact) {
            mismatches += 1;
        }
        let err = ulp_error(value, exact);
        if err.is_finite() {
            max_ulp = max_ulp.max(err);
            sum_ulp += err;
            counted += 1;
        }
    }
    let mut note = note;
    if values.len() < reference.len() {
        if !note.is_empty() {
            note.push_str("; ");
        }
        note.push_str(&format!(
            "time budget: first {} of {} points",
            values.len(),
            reference.len()
        ));
    }
    Row {
        arith,
        ns_per_eval: ns.median,
        ns_min: ns.min,
        ns_max: ns.max,
        max_ulp: (counted > 0).then_some(max_ulp),
        mean_ulp: (counted > 0).then(|| sum_ulp / counted as f64),
        failures,
        mismatches,
        points: values.len(),
        note,
    }
}

fn write_table(
    out: &mut impl Write,
    rows: &[Row],
    n: usize,
    seed: u64,
    reference_bits: u64,
) -> std::io::Result<()> {
    writeln!(
        out,
        "{n} points, seed {seed}, reference MPFR at {reference_bits} bits; errors in binary64 ulps of the exact bound"
    )?;
    writeln!(
        out,
        "failures: non-finite, zero, or >1 % and >1 ulp off (intervals: not enclosing); mismatches: nearest binary64 differs from the correctly rounded one"
    )?;
    writeln!(
        out,
        "{:<14} {:>10} {:>12} {:>12} {:>9} {:>10} {:>8}  note",
        "arith", "ns/eval", "max ulp", "mean ulp", "failures", "mismatches", "points"
    )?;
    let show = |x: Option<f64>| match x {
        Some(x) if x >= 1e6 => format!("{x:.3e}"),
        Some(x) => format!("{x:.3}"),
        None => "-".to_string(),
    };
    for row in rows {
        writeln!(
            out,
            "{:<14} {:>10.1} {:>12} {:>12} {:>9} {:>10} {:>8}  {}",
            row.arith,
            row.ns_per_eval,
            show(row.max_ulp),
            show(row.mean_ulp),
            row.failures,
            row.mismatches,
            row.points,
            row.note
        )?;
    }
    Ok(())
}
