//! Kernel benchmarks of the bound (1.9): each arithmetic over a fixed batch
//! of the seeded sample (scenes and binary64 extremes), per evaluation;
//! `f64`, `f64-naive` and `correct` also as batch kernels over columns.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dtcheck::criterion::{
    dt_batch_f64, dt_batch_naive_f64, Arith, CorrectWorkspace, DoubleDouble, Interval, Mpfr, Naive,
    ParamColumns, ParamSlice, Params, Precision, Sampler, Scaled, Workspace,
};
use std::hint::black_box;

const BATCH: usize = 4096;

fn batch<T: Arith>(c: &mut Criterion, name: &str, precision: T::Precision, points: &[Params]) {
    let mut group = c.benchmark_group("bound");
    group.throughput(Throughput::Elements(points.len() as u64));
    let mut ws = Workspace::<T>::new(precision);
    let mut out: Vec<T> = (0..points.len()).map(|_| T::zero(precision)).collect();
    group.bench_function(BenchmarkId::from_parameter(name), |bencher| {
        bencher.iter(|| {
            for (p, o) in points.iter().zip(out.iter_mut()) {
                ws.dt_into(black_box(p), o);
            }
        })
    });
    group.finish();
}

fn kernels(c: &mut Criterion) {
    let points: Vec<Params> = Sampler::new(7).take(BATCH).collect();
    batch::<Naive<f32>>(c, "f32", (), &points);
    batch::<Naive<f64>>(c, "f64-naive", (), &points);
    batch::<Scaled<f64>>(c, "f64", (), &points);
    batch::<DoubleDouble>(c, "dd", (), &points);
    let columns = ParamColumns::new(&points);
    for (name, kernel) in [
        (
            "f64-naive-batch",
            dt_batch_naive_f64 as fn(ParamSlice<'_>, &mut [f64]),
        ),
        ("f64-batch", dt_batch_f64),
    ] {
        let mut group = c.benchmark_group("bound");
        group.throughput(Throughput::Elements(points.len() as u64));
        let mut out = vec![0.0; points.len()];
        group.bench_function(BenchmarkId::from_parameter(name), |bencher| {
            bencher.iter(|| kernel(black_box(columns.all()), &mut out))
        });
        group.finish();
    }
    let mut ws = CorrectWorkspace::new();
    let mut group = c.benchmark_group("bound");
    group.throughput(Throughput::Elements(points.len() as u64));
    group.bench_function(BenchmarkId::from_parameter("correct"), |bencher| {
        bencher.iter(|| {
            for p in &points {
                black_box(ws.dt(black_box(p)));
            }
        })
    });
    let mut out = vec![0.0; points.len()];
    group.bench_function(BenchmarkId::from_parameter("correct-batch"), |bencher| {
        bencher.iter(|| ws.dt_batch(black_box(columns.all()), &mut out))
    });
    group.finish();
    let small: Vec<Params> = points[..512].to_vec();
    for bits in [53, 64, 128, 256, 1024, 4096] {
        let p = Precision::new(bits).expect("in range");
        batch::<Mpfr>(c, &format!("mpfr:{bits}"), p, &small);
    }
    batch::<Interval>(
        c,
        "interval:128",
        Precision::new(128).expect("in range"),
        &small,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2));
    targets = kernels
}
criterion_main!(benches);
