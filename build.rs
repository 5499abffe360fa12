//! Records at build time what the report's provenance names but the
//! program cannot learn when it runs: the commit it was built from and the
//! compiler that built it. Outside a git checkout (a crate from a
//! registry, a source archive) or without git, the commit reads `unknown`.

use std::process::Command;

fn output(program: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(program).args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?;
    let text = text.trim();
    (!text.is_empty()).then(|| text.to_string())
}

fn main() {
    let commit = output("git", &["rev-parse", "--short=12", "HEAD"]).map(|c| {
        // Uncommitted changes to tracked files: the commit alone does not
        // say what was built.
        let dirty = output("git", &["status", "--porcelain", "--untracked-files=no"]).is_some();
        if dirty {
            format!("{c} (with uncommitted changes)")
        } else {
            c
        }
    });
    println!(
        "cargo:rustc-env=DTCHECK_COMMIT={}",
        commit.as_deref().unwrap_or("unknown")
    );
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    println!(
        "cargo:rustc-env=DTCHECK_RUSTC={}",
        output(&rustc, &["--version"])
            .as_deref()
            .unwrap_or("unknown")
    );
    // A new commit (or checkout) moves HEAD or its log; rebuild then.
    for path in ["HEAD", "logs/HEAD", "index"] {
        if let Some(p) = output("git", &["rev-parse", "--git-path", path]) {
            println!("cargo:rerun-if-changed={p}");
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
