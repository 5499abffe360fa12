//! "No limit" and "a bound the arithmetic cannot represent" are told
//! apart in every output: no limit is `none` (text, CSV) or
//! `"status": "no_limit"` (JSON); a Δt that overflows or underflows is an
//! error for one point and a bad row in CSV, never `inf` or `0`; the scene
//! shows what the chosen arithmetic computed and marks published criteria
//! that leave the binary64 range.

use std::process::{Command, Output};

fn dtcheck(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Inviscid, Δt = √(ABρH³/(σν)) = √(H³/σ) with A = B = ρ = ν = 1.
fn capillary(h: &str, sigma: &str) -> Vec<String> {
    ["A=1", "B=1", "C=1", "nu=1", "eta=0", "rho=1"]
        .iter()
        .map(|s| s.to_string())
        .chain([format!("H={h}"), format!("sigma={sigma}")])
        .collect()
}

fn eval(extra: &[&str], words: &[String]) -> Output {
    let mut args = vec!["eval"];
    args.extend(extra);
    args.extend(words.iter().map(String::as_str));
    dtcheck(&args)
}

/// Δt = 1e300 · √1e100 = 1e350: beyond binary64.
fn overflowing() -> Vec<String> {
    capillary("1e200", "1e-100")
}

/// Δt = √(1e-600 / 1e100) = 1e-350: below binary64.
fn underflowing() -> Vec<String> {
    capillary("1e-200", "1e100")
}

#[test]
fn no_limit_is_none_in_text_csv_and_json() {
    let words = capillary("1e-3", "0");
    let out = eval(&[], &words);
    assert!(out.status.success());
    assert_eq!(stdout(&out), "none\n");
    let out = eval(&["--format", "json", "--arith", "mpfr:64"], &words);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(json["status"], "no_limit");
    assert_eq!(json["limited"], false);
    assert!(json["dt"].is_null() && json["dt_f64"].is_null());

    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "A,B,C,H,sigma,nu,eta,rho\n1,1,1,1e-3,0,1,0,1\n1,1,1,1e-3,1,0,0,1\n",
    )
    .unwrap();
    for arith in ["f64", "correct", "interval:64"] {
        let out = dtcheck(&["eval", "--input", input.to_str().unwrap(), "--arith", arith]);
        assert!(out.status.success(), "{arith}: {}", stderr(&out));
        let text = stdout(&out);
        let cells: Vec<&str> = text
            .lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap())
            .collect();
        assert_eq!(cells, ["none", "none"], "{arith}");
    }
}

#[test]
fn an_overflowing_bound_is_an_error_not_inf() {
    // Δt = √(1e75 / 1e-30) ≈ 3e52 from inputs binary32 can hold.
    let f32_overflowing = capillary("1e25", "1e-30");
    for arith in ["f64", "f64-naive", "correct", "dd", "f32"] {
        let words = if arith == "f32" {
            &f32_overflowing
        } else {
            &overflowing()
        };
        for format in ["text", "json"] {
            let out = eval(&["--arith", arith, "--format", format], words);
            assert_eq!(
                out.status.code(),
                Some(2),
                "{arith} {format}: {}",
                stdout(&out)
            );
            assert!(out.stdout.is_empty(), "{arith} {format}");
            let message = stderr(&out);
            assert!(
                message.contains("overflows") && message.contains("mpfr:BITS"),
                "{arith}: {message}"
            );
        }
    }
    // MPFR has the range for it.
    let out = eval(&["--arith", "mpfr:64"], &overflowing());
    assert!(out.status.success(), "{}", stderr(&out));
    let dt: f64 = stdout(&out).trim().replace("e350", "").parse().unwrap();
    assert!((dt - 1.0).abs() < 1e-15, "{}", stdout(&out));
}

#[test]
fn an_underflowing_bound_is_an_error_not_zero() {
    for arith in ["f64", "correct", "dd"] {
        let out = eval(&["--arith", arith], &underflowing());
        assert_eq!(out.status.code(), Some(2), "{arith}: {}", stdout(&out));
        assert!(out.stdout.is_empty(), "{arith}");
        assert!(
            stderr(&out).contains("underflows"),
            "{arith}: {}",
            stderr(&out)
        );
    }
    // In MPFR: the value, and no binary64 rounding to pass for it.
    let out = eval(&["--arith", "mpfr:64", "--format", "json"], &underflowing());
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(json["status"], "limited");
    assert!(json["dt"].as_str().unwrap().ends_with("e-350"), "{json}");
    assert!(json["dt_f64"].is_null(), "{json}");
}

#[test]
fn a_bound_out_of_range_is_a_bad_row_in_csv() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "A,B,C,H,sigma,nu,eta,rho\n1,1,1,1e200,1e-100,1,0,1\n1,1,1,1e-200,1e100,1,0,1\n1,1,1,1,1,1,0,1\n",
    )
    .unwrap();
    let input = input.to_str().unwrap();
    let out = dtcheck(&["eval", "--input", input]);
    assert_eq!(out.status.code(), Some(2));
    // Standard output is streamed: the header, and no row.
    assert_eq!(stdout(&out), "A,B,C,H,sigma,nu,eta,rho,dt\n");
    let message = stderr(&out);
    assert!(
        message.contains("row 1")
            && message.contains("column `dt`")
            && message.contains("overflows"),
        "{message}"
    );
    let out = dtcheck(&["eval", "--input", input, "--skip-invalid"]);
    assert_eq!(out.status.code(), Some(3), "rows were skipped");
    let message = stderr(&out);
    assert!(
        message.contains("skipped row 1") && message.contains("skipped row 2"),
        "{message}"
    );
    assert!(message.contains("underflows"), "{message}");
    let text = stdout(&out);
    assert_eq!(text, "A,B,C,H,sigma,nu,eta,rho,dt\n1,1,1,1,1,1,0,1,1\n");
    assert!(!text.contains("inf") && !text.contains(",0\n"));
}

#[test]
fn the_scene_marks_what_leaves_the_binary64_range() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.toml");
    // H = 1e100 m: the note's Δt ≈ 8e150 s is representable, the published
    // criteria (evaluated in binary64 as published) overflow in H³.
    std::fs::write(
        &path,
        "name = \"huge\"\ndimensions = 3\nfluid = \"water\"\nspacing = \"1e110 m\"\n",
    )
    .unwrap();
    let file = path.to_str().unwrap();
    let out = dtcheck(&["scene", "--no-timing", "--format", "json", file]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let point = &json["scenes"][0]["points"][0];
    assert!(point["note"]["dt"].as_f64().unwrap() > 1e160, "{point}");
    for published in point["published"].as_array().unwrap() {
        assert_eq!(published["status"], "overflow", "{published}");
        assert!(published["dt"].is_null());
    }
    let out = dtcheck(&["scene", "--no-timing", file]);
    let text = stdout(&out);
    assert!(
        text.contains("overflow") && !text.contains("no limit"),
        "{text}"
    );

    // A spacing whose Δt = √c ≈ 1e-373 is below binary64: MPFR gives it,
    // and the JSON has no binary64 to pass for it.
    std::fs::write(
        &path,
        "name = \"tiny\"\ndimensions = 3\nfluid = \"water\"\neta = 0\nspacing = \"1e-250 m\"\n",
    )
    .unwrap();
    let out = dtcheck(&["scene", "--no-timing", "--format", "json", file]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let scene = &json["scenes"][0];
    assert!(scene["arithmetic"]["chosen"]
        .as_str()
        .unwrap()
        .starts_with("mpfr:"));
    let note = &scene["points"][0]["note"];
    assert!(note["dt"].is_null(), "{note}");
    let text = note["dt_text"].as_str().unwrap();
    let exponent: i32 = text.rsplit('e').next().unwrap().parse().unwrap();
    assert!(exponent < -323, "{text}");
}
