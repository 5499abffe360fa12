//! Black-box tests of `dtcheck verify`: the binary as a user runs it, its
//! exit codes (0 certified, 1 not certified, 2 bad input or usage), its
//! text and JSON output.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");

fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Run the binary in `dir` (the package root when `None`).
fn dtcheck_in(dir: Option<&Path>, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir.unwrap_or(manifest_dir()))
        .output()
        .expect("the binary runs")
}

fn dtcheck(args: &[&str]) -> Output {
    dtcheck_in(None, args)
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("UTF-8 on stdout")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("UTF-8 on stderr")
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}):\n{}", stdout(o)))
}

#[test]
fn verify_certifies_the_built_in_note() {
    let o = dtcheck(&["verify"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("every derived step is certified"), "{out}");
    assert!(out.contains("Time step criterion for surface tension applications"));
    assert!(out.contains("19 steps: 15 certified, 0 refuted, 0 unproved, 4 given"));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    // Piped output is plain text: no colour codes.
    assert!(!out.contains('\x1b'));
}

#[test]
fn verify_works_from_any_directory() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let o = dtcheck_in(Some(dir.path()), &["verify"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("every derived step is certified"));
    // The same report as from the package root.
    assert_eq!(stdout(&o), stdout(&dtcheck(&["verify"])));
}

#[test]
fn verify_names_a_file_relative_to_the_current_directory() {
    let o = dtcheck_in(
        Some(&manifest_dir().join("derivation")),
        &["verify", "examples/quadratic-formula.deriv"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("The quadratic formula"));
    assert!(stdout(&o).contains("every derived step is certified"));
}

#[test]
fn json_report_of_the_note() {
    let o = dtcheck(&["verify", "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(
        v["title"],
        "Time step criterion for surface tension applications"
    );
    let steps = v["steps"].as_array().expect("steps[]");
    assert_eq!(steps.len(), 19);
    for s in steps {
        let id = s["id"].as_str().expect("steps[].id");
        let verdict = s["verdict"].as_str().expect("steps[].verdict");
        assert!(
            s["conditions"].is_array(),
            "{id}: steps[].conditions is an array"
        );
        if verdict == "given" {
            assert!(s["implication"].is_null(), "{id}");
        } else {
            assert_eq!(verdict, "certified", "{id}");
            let implication = s["implication"].as_str().expect("steps[].implication");
            let expected = if id == "1.8.6" {
                "implies"
            } else {
                "equivalent"
            };
            assert_eq!(implication, expected, "{id}");
        }
        for c in s["conditions"].as_array().into_iter().flatten() {
            assert!(c["requirement"].is_string() && c["expression"].is_string());
            assert_eq!(c["holds"], true, "{id}: {c}");
            assert!(c["because"].is_array());
        }
    }
    let step = |id: &str| {
        steps
            .iter()
            .find(|s| s["id"] == id)
            .unwrap_or_else(|| panic!("no step {id}"))
    };
    assert_eq!(step("1.1")["verdict"], "given");
    assert_eq!(step("1.8.1")["premises"], serde_json::json!(["1.7"]));
    assert_eq!(step("1.8.1")["numeric"]["agrees"], true);
    assert_eq!(step("1.8.1")["numeric"]["precision"], 256);
    assert_eq!(step("1.8.1")["dimension"]["dimension"], "s^-1");

    let findings = v["findings"].as_array().expect("findings[]");
    let kinds: Vec<&str> = findings
        .iter()
        .map(|f| f["kind"].as_str().expect("findings[].kind"))
        .collect();
    assert!(
        kinds.contains(&"unstated") && kinds.contains(&"oneway"),
        "{kinds:?}"
    );
    for f in findings {
        assert!(f["subject"].is_string() && f["message"].is_string());
        assert!(f["steps"].is_array());
    }
    assert!(findings
        .iter()
        .any(|f| f["kind"] == "unstated" && f["subject"] == "Δt > 0"));

    let limits = v["limits"].as_array().expect("limits[]");
    assert_eq!(limits.len(), 4);
    for l in limits {
        assert_eq!(l["certified"], true, "{}", l["name"]);
        assert!(l["convergence"].is_array() && l["expansion"].is_array());
    }
    assert_eq!(v["symbols"].as_array().map(Vec::len), Some(14));
}

#[test]
fn precision_and_points_reach_the_report() {
    let o = dtcheck(&[
        "verify",
        "derivation/examples/quadratic-formula.deriv",
        "--format",
        "json",
        "--precision",
        "53",
        "--points",
        "3",
        "--seed",
        "7",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    for s in v["steps"].as_array().expect("steps[]") {
        if s["verdict"] != "given" {
            assert_eq!(s["numeric"]["precision"], 53, "{}", s["id"]);
            assert!(s["numeric"]["points"].as_u64().unwrap_or(99) <= 3);
        }
    }
}

#[test]
fn the_wrong_division_exits_1() {
    let o = dtcheck(&["verify", "derivation/examples/wrong-division.deriv"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("REFUTED"), "{out}");
    assert!(out.contains("counterexample: x = "), "{out}");
    assert!(out.contains("some steps are not certified"), "{out}");

    let o = dtcheck(&[
        "verify",
        "derivation/examples/wrong-division.deriv",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    let verdicts: Vec<&str> = v["steps"]
        .as_array()
        .expect("steps[]")
        .iter()
        .map(|s| s["verdict"].as_str().expect("a verdict"))
        .collect();
    assert_eq!(verdicts, ["given", "certified", "refuted"]);
    let e3 = &v["steps"][2];
    assert!(e3["implication"].is_null());
    assert!(e3["reason"]
        .as_str()
        .is_some_and(|r| r.contains("reversed")));
    let cx = &e3["counterexample"];
    let names: Vec<&str> = cx["values"]
        .as_array()
        .expect("counterexample.values")
        .iter()
        .map(|pair| pair[0].as_str().expect("a name"))
        .collect();
    assert_eq!(names, ["x", "y"]);
    assert!(cx["lhs"].is_string() && cx["rhs"].is_string());
}

#[test]
fn a_parse_error_exits_2_with_its_location_and_a_hint() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::write(
        dir.path().join("bad.deriv"),
        "symbol x \"a length\" sign positive dim m\n\
         step 1 x > 0 given\n\
         step 2 2*x > 0 from 1 by multiply by 2*y\n",
    )
    .expect("write");
    for format in ["text", "json"] {
        let o = dtcheck_in(
            Some(dir.path()),
            &["verify", "bad.deriv", "--format", format],
        );
        assert_eq!(o.status.code(), Some(2), "{format}");
        let err = stderr(&o);
        assert!(err.contains("bad.deriv:3:40"), "{format}: {err}");
        assert!(err.contains("error[unknown-symbol]"), "{format}: {err}");
        assert!(err.contains("help"), "{format}: {err}");
        assert!(!err.contains('\x1b'), "{format}: no colour when piped");
        assert!(stdout(&o).is_empty(), "{format}: nothing on stdout");
    }
}

#[test]
fn a_missing_file_exits_2_with_a_clear_message() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let o = dtcheck_in(Some(dir.path()), &["verify", "no-such-file.deriv"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.starts_with("error: cannot read no-such-file.deriv\n")
            && err.contains("caused by: No such file"),
        "{err}"
    );
    assert!(stdout(&o).is_empty());

    let o = dtcheck_in(Some(dir.path()), &["verify", "."]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("error: cannot read ."),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_file_that_is_not_utf8_is_located_at_its_first_bad_byte() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::write(
        dir.path().join("binary.deriv"),
        b"title \"x\"\nsymbol x \"\xc3\xa9\" sign positive dim 1\nstep a \xff\xfe x = 1 given\n",
    )
    .expect("written");
    let o = dtcheck_in(Some(dir.path()), &["verify", "binary.deriv"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.starts_with("error: binary.deriv:3:8: "), "{err}");
    assert!(err.contains("not UTF-8") && err.contains("hint:"), "{err}");
    assert!(stdout(&o).is_empty());
}

#[test]
fn out_of_range_options_exit_2() {
    for args in [
        &["verify", "--precision", "10"][..],
        &["verify", "--precision", "65537"],
        &["verify", "--points", "0"],
        &["verify", "--format", "yaml"],
        &["verify", "--no-such-option"],
        &["no-such-command"],
        &[],
    ] {
        let o = dtcheck(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stdout(&o).is_empty(), "{args:?}: {}", stdout(&o));
        assert!(!stderr(&o).is_empty(), "{args:?}");
    }
    let err = stderr(&dtcheck(&["verify", "--precision", "10"]));
    assert!(err.contains("--precision") && err.contains("53"), "{err}");
}

#[test]
fn help_lists_verify() {
    let o = dtcheck(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(out.contains("Usage: dtcheck"), "{out}");
    assert!(out.contains("verify"), "{out}");

    let o = dtcheck(&["verify", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    for option in ["--format", "--precision", "--points", "--seed", "[FILE]"] {
        assert!(out.contains(option), "{option}: {out}");
    }
}

#[test]
fn a_dimension_mismatch_exits_1_although_the_algebra_is_certified() {
    let o = dtcheck(&[
        "verify",
        "tests/fixtures/check/dimension_mismatch.deriv",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["steps"][1]["verdict"], "certified");
    assert_eq!(v["steps"][1]["dimension"]["consistent"], false);
    assert_eq!(v["findings"][0]["kind"], "dimension");
    assert_eq!(v["findings"][0]["steps"], serde_json::json!(["d.2"]));
}

#[test]
fn a_false_limit_is_reported_as_not_certified() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::write(
        dir.path().join("limit.deriv"),
        "symbol x \"a ratio\" sign positive dim 1\n\
         symbol y \"a ratio\" sign positive dim 1\n\
         step 1 y = x + 1 given\n\
         limit \"wrong limit\" rhs of 1 as x -> 0: 2\n\
         limit \"right limit\" rhs of 1 as x -> inf: x\n",
    )
    .expect("write");
    let o = dtcheck_in(
        Some(dir.path()),
        &["verify", "limit.deriv", "--format", "json"],
    );
    // A declared limit that is not certified fails the run like a step.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v = json(&o);
    let limits = v["limits"].as_array().expect("limits[]");
    assert_eq!(limits.len(), 2);
    assert_eq!(limits[0]["certified"], false);
    assert!(limits[0]["reason"].is_string());
    assert_eq!(limits[0]["error_order"], 0);
    assert_eq!(limits[1]["certified"], true);
    assert_eq!(limits[1]["error_order"], 1);
    let out = stdout(&dtcheck_in(Some(dir.path()), &["verify", "limit.deriv"]));
    assert!(
        out.contains("wrong limit (rhs of 1, x → 0): not certified")
            && out.contains("a declared limit is not"),
        "{out}"
    );
}

#[test]
fn the_report_of_the_note_is_reproducible() {
    let args = ["verify", "--format", "json"];
    let first = dtcheck(&args);
    let second = dtcheck(&args);
    assert_eq!(first.status.code(), Some(0));
    assert_eq!(stdout(&first), stdout(&second));
    // Another seed draws other points: the verdicts stay.
    let other = json(&dtcheck(&["verify", "--format", "json", "--seed", "2"]));
    let verdicts = |v: &Value| -> Vec<String> {
        v["steps"]
            .as_array()
            .expect("steps[]")
            .iter()
            .map(|s| s["verdict"].to_string())
            .collect()
    };
    assert_eq!(verdicts(&other), verdicts(&json(&first)));
}
