//! The C header from C: compiles tests/c/*.c with the system C compiler
//! against include/dtcheck.h and the shared library cargo built beside
//! this test, runs each program and expects exit status 0. `cargo test`
//! does not build the shared library: `make capi-test` builds it first.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The directory of the library's artifacts (target/debug or
/// target/release): the parent of the `deps` directory this test runs in.
fn artifacts() -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows its path");
    exe.parent()
        .and_then(Path::parent)
        .expect("tests run from target/PROFILE/deps")
        .to_path_buf()
}

#[test]
fn the_c_programs_compile_against_the_header_and_pass() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib_dir = artifacts();
    let shared = lib_dir.join(format!(
        "{}dtcheck_c{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    assert!(
        shared.exists(),
        "{} was not built: `cargo build -p dtcheck-capi` first (as `make capi-test` does)",
        shared.display()
    );
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let out_dir = tempfile_dir();
    let mut programs = 0;
    for entry in std::fs::read_dir(crate_dir.join("tests/c")).expect("tests/c exists") {
        let source = entry.expect("readable").path();
        if source.extension().is_none_or(|e| e != "c") {
            continue;
        }
        programs += 1;
        let exe = out_dir.join(source.file_stem().expect("a name"));
        let compiled = Command::new(&cc)
            .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
            .arg("-I")
            .arg(crate_dir.join("include"))
            .arg(&source)
            .arg("-o")
            .arg(&exe)
            .arg("-L")
            .arg(&lib_dir)
            .arg("-ldtcheck_c")
            .arg("-lm")
            .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
            .output()
            .expect("a C compiler runs (set CC)");
        assert!(
            compiled.status.success(),
            "{} does not compile:\n{}",
            source.display(),
            String::from_utf8_lossy(&compiled.stderr)
        );
        let ran = Command::new(&exe).output().expect("the program runs");
        assert!(
            ran.status.success(),
            "{} failed:\n{}{}",
            source.display(),
            String::from_utf8_lossy(&ran.stdout),
            String::from_utf8_lossy(&ran.stderr)
        );
    }
    assert!(programs > 0, "no C program in tests/c");
}

/// A fresh directory for the compiled programs under the target directory.
fn tempfile_dir() -> PathBuf {
    let dir = artifacts().join(format!("c-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("the target directory is writable");
    dir
}
