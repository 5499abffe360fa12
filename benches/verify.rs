//! `dtcheck verify` on the note, all layers, as a whole process (what a user
//! waits for), and the library call alone; each derivation of
//! `derivation/examples/` as a process; and the worst inputs within the
//! documented limits (`tests/common/pathological.rs`), each of which must
//! be checked in under 1 s and 200 MB.
//!
//! Run with `cargo bench --bench verify`. The README quotes the median.

#[path = "../tests/common/pathological.rs"]
mod pathological;

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;
use std::time::{Duration, Instant};

fn whole_process(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_dtcheck");
    c.bench_function("dtcheck verify (process, all layers)", |b| {
        b.iter(|| {
            let out = Command::new(exe)
                .arg("verify")
                .output()
                .expect("the binary runs");
            assert!(out.status.success());
        })
    });
}

fn examples_process(c: &mut Criterion) {
    let exe = env!("CARGO_BIN_EXE_dtcheck");
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/derivation/examples");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("the examples")
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "deriv"))
        .collect();
    files.sort();
    for file in files {
        let name = file.file_stem().map(|s| s.to_string_lossy().into_owned());
        c.bench_function(
            &format!("dtcheck verify {} (process)", name.unwrap_or_default()),
            |b| {
                b.iter(|| {
                    // Wrong examples exit 1; only a crash or bad input fails.
                    let out = Command::new(exe)
                        .arg("verify")
                        .arg(&file)
                        .output()
                        .expect("the binary runs");
                    assert!(matches!(out.status.code(), Some(0 | 1)));
                })
            },
        );
    }
}

fn library_call(c: &mut Criterion) {
    let source = include_str!("../derivation/surface-tension.deriv");
    let derivation = dtcheck::syntax::parse(source).expect("the note parses");
    let options = dtcheck::check::Options::default();
    c.bench_function("check (library, all layers)", |b| {
        b.iter(|| dtcheck::check::check(&derivation, &options))
    });
    let exact = dtcheck::check::Options {
        numeric: false,
        findings: false,
        limits: false,
        ..Default::default()
    };
    c.bench_function("check (library, exact verdicts only)", |b| {
        b.iter(|| dtcheck::check::check(&derivation, &exact))
    });
}

/// The process's peak resident memory since the last [`reset_peak`], in
/// bytes, where Linux tells it.
fn peak_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
}

/// Start measuring the peak afresh (Linux: writing 5 to `clear_refs`;
/// where that is not allowed the peak is the whole run's, an upper bound).
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The CPU time of the process so far (user and system, all threads),
/// where Linux tells it (in ticks of 1/100 s).
fn cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks: u64 = rest.get(11)?.parse::<u64>().ok()? + rest.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

fn worst_inputs(c: &mut Criterion) {
    let options = dtcheck::check::Options::default();
    let mut group = c.benchmark_group("worst inputs within the documented limits");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    for (name, source) in pathological::cases() {
        // One measured run first: the bounds the README promises. The time
        // is the smaller of wall-clock and CPU time, so that neither other
        // jobs on the machine nor the checker's own threads count twice.
        reset_peak();
        let (start, cpu_start) = (Instant::now(), cpu_time());
        let derivation = dtcheck::syntax::parse(&source).expect("within the limits, it parses");
        let report = dtcheck::check::check(&derivation, &options);
        let wall = start.elapsed();
        let cpu = cpu_time().zip(cpu_start).map(|(end, start)| end - start);
        let elapsed = cpu.map_or(wall, |cpu| cpu.min(wall));
        let peak = peak_bytes();
        println!(
            "{name}: {} bytes, {} steps, {wall:.2?} wall, {} CPU, peak {} MB",
            source.len(),
            report.steps.len(),
            cpu.map_or("?".into(), |c| format!("{c:.2?}")),
            peak.map_or("?".into(), |p| format!("{:.0}", p as f64 / 1e6))
        );
        assert!(elapsed < Duration::from_secs(1), "{name}: {elapsed:?}");
        if let Some(peak) = peak {
            assert!(peak < 200_000_000, "{name}: peak {peak} bytes");
        }
        group.bench_function(name, |b| {
            b.iter(|| {
                let d = dtcheck::syntax::parse(&source).expect("parses");
                dtcheck::check::check(&d, &options)
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    whole_process,
    examples_process,
    library_call,
    worst_inputs
);
criterion_main!(benches);
