//! The report about a derivation other than the note shows that
//! derivation: its steps, findings and limits, and figures computed from its
//! own result. Nothing of the note leaks into it (checked on the
//! Brackbill–Kothe–Zemach example), and the note's own report keeps its
//! figures.

use std::path::Path;
use std::process::Command;

fn report(derivation: Option<&str>, out: &Path) -> String {
    let mut args = vec!["report", "--out", out.to_str().expect("utf-8")];
    if let Some(d) = derivation {
        args.extend(["--derivation", d]);
    }
    let o = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(&args)
        .args(["--mutants", "40", "--bench-points", "2000"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out.join("index.html")).expect("a page")
}

fn figures(out: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(out.join("figures"))
        .expect("figures")
        .filter_map(|e| {
            e.ok()?
                .file_name()
                .to_str()?
                .strip_suffix(".svg")
                .map(String::from)
        })
        .collect();
    names.sort();
    names
}

#[test]
fn nothing_of_the_note_leaks_into_the_brackbill_kothe_zemach_report() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("bkz");
    let page = report(Some("derivation/examples/capillary-time-step.deriv"), &out);
    // Its own steps and its own figures.
    assert!(page.contains("step-b.14"), "the derivation's steps");
    assert_eq!(
        figures(&out),
        [
            "binary64-extremes",
            "result-vs-H",
            "result-vs-rho-bar",
            "result-vs-sigma",
            "speed-accuracy"
        ]
    );
    // None of the note's: no figure, scene, symbol, formula or wording.
    for leak in [
        "universal-curve",
        "published-criteria",
        "dt-vs-viscosity",
        "approach-eta",
        "figure-scenes",
        "The note, step by step",
        "the note’s legend",
        "(1.9)",
        "η → 0",
        "Water-like",
        "water-like",
        "√c",
        "Galusinski",
        "id=\"scenes\"",
    ] {
        assert!(!page.contains(leak), "the BKZ report contains {leak:?}");
    }
    for svg in figures(&out) {
        let text = std::fs::read_to_string(out.join(format!("figures/{svg}.svg"))).expect("an SVG");
        for leak in ["(1.9)", "η", "√c", "ABC", "note"] {
            assert!(!text.contains(leak), "{svg}.svg contains {leak:?}");
        }
    }
}

#[test]
fn the_galusinski_vigneaux_report_draws_its_limits_and_their_approach() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("gv");
    let page = report(Some("derivation/examples/galusinski-vigneaux.deriv"), &out);
    let names = figures(&out);
    for want in [
        "approach-1",
        "approach-2",
        "result-vs-mu",
        "result-vs-h",
        "speed-accuracy",
    ] {
        assert!(names.iter().any(|n| n == want), "{names:?}");
    }
    let mu = std::fs::read_to_string(out.join("figures/result-vs-mu.svg")).expect("an SVG");
    assert!(mu.contains("capillary limit") && mu.contains("viscous limit"));
    assert!(page.contains("The derivation, step by step"));
}

#[test]
fn the_notes_report_keeps_its_own_figures() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("note");
    let page = report(None, &out);
    let names = figures(&out);
    for want in [
        "universal-curve",
        "published-criteria",
        "scenes",
        "binary64-extremes",
    ] {
        assert!(names.iter().any(|n| n == want), "{names:?}");
    }
    assert!(page.contains("The note, step by step"));
}
