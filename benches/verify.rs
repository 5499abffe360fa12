//! `dtcheck verify` on the note, all layers, as a whole process (what a user
//! waits for), and the library call alone; and each derivation of
//! `derivation/examples/` as a process.
//!
//! Run with `cargo bench --bench verify`. The README quotes the median.

use criterion::{criterion_group, criterion_main, Criterion};
use std::process::Command;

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

criterion_group!(benches, whole_process, examples_process, library_call);
criterion_main!(benches);
