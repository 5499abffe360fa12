//! The `dtcheck eval` command line, run as a built binary: single
//! evaluations, error messages and exit codes, and the CSV batch mode.

use std::fs;
use std::path::Path;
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

const WATER: [&str; 8] = [
    "A=0.5",
    "B=0.5",
    "C=4",
    "H=1e-3",
    "sigma=0.0728",
    "nu=2",
    "eta=1e-3",
    "rho=998.2",
];

#[test]
fn single_evaluation_prints_the_bound() {
    let out = dtcheck(&[&["eval"], &WATER[..]].concat());
    assert!(out.status.success(), "{}", stderr(&out));
    let dt: f64 = stdout(&out).trim().parse().expect("a number when piped");
    assert!((dt - 1.3126147641194415e-3).abs() < 1e-15);
}

#[test]
fn json_output_has_the_time_scales() {
    let out = dtcheck(
        &[
            &["eval", "--format", "json", "--arith", "correct"],
            &WATER[..],
        ]
        .concat(),
    );
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(json["arith"], "correct");
    assert_eq!(json["limited"], true);
    assert_eq!(json["regime"], "capillary");
    assert!(json["b"].is_string() && json["c"].is_string() && json["z"].is_string());
}

#[test]
fn no_limit_prints_none() {
    let mut args = vec!["eval"];
    args.extend(
        WATER
            .iter()
            .map(|w| if w.starts_with("nu=") { "nu=0" } else { w }),
    );
    let out = dtcheck(&args);
    assert!(out.status.success());
    assert_eq!(stdout(&out).trim(), "none");
}

#[test]
fn bad_command_lines_exit_with_2_and_explain() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["eval", "A=0.5"],
            "missing parameter(s): H, sigma, nu, eta, rho",
        ),
        (&["eval", "a=1"], "did you mean `A`?"),
        (&["eval", "A=1", "A=2"], "given twice"),
        (&["eval", "A=x"], "not a number"),
        (
            &["eval", "--arith", "mpfr:1000001", "A=1"],
            "outside the supported range",
        ),
        (&["eval", "--arith", "quad", "A=1"], "unknown arithmetic"),
        (
            &["eval", "--input", "rows.csv", "--format", "json"],
            "cannot be used with",
        ),
    ];
    for (args, message) in cases {
        let out = dtcheck(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(message), "{args:?}: {}", stderr(&out));
    }
    let mut negative: Vec<&str> = vec!["eval"];
    negative.extend(
        WATER
            .iter()
            .map(|w| if w.starts_with("H=") { "H=-1" } else { w }),
    );
    let out = dtcheck(&negative);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("H = -1 must be greater than zero"),
        "{}",
        stderr(&out)
    );
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path.display().to_string()
}

const GOOD: &str = "\
id,rho,eta,nu,sigma,H,C,B,A,comment
1,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,water
2,998.2,0,2,0.0728,1e-3,4,0.5,0.5,\"inviscid, quoted\"
3,998.2,1e-3,0,0.0728,1e-3,4,0.5,0.5,one dimension
";

#[test]
fn batch_round_trip_passes_extra_columns_through() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", GOOD);
    let output = dir.path().join("out.csv").display().to_string();
    for arith in ["f64", "correct", "mpfr:100", "interval:64"] {
        let out = dtcheck(&[
            "eval", "--input", &input, "--output", &output, "--arith", arith,
        ]);
        assert!(out.status.success(), "{arith}: {}", stderr(&out));
        let mut reader = csv::Reader::from_path(&output).unwrap();
        let headers = reader.headers().unwrap().clone();
        assert_eq!(
            headers.iter().collect::<Vec<_>>(),
            ["id", "rho", "eta", "nu", "sigma", "H", "C", "B", "A", "comment", "dt"]
        );
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 3);
        assert_eq!(&rows[1][9], "inviscid, quoted");
        assert_eq!(&rows[2][10], "none");
        match arith {
            "f64" | "correct" => {
                let dt: f64 = rows[0][10].parse().unwrap();
                assert_eq!(dt, 1.3126147641194415e-3, "shortest round-trip");
            }
            "interval:64" => assert!(rows[0][10].starts_with('[') && rows[0][10].contains(", ")),
            _ => assert!(rows[0][10].len() > 25, "enough digits: {}", &rows[0][10]),
        }
    }
    // Without --output the result goes to stdout.
    let out = dtcheck(&["eval", "--input", &input]);
    assert!(out.status.success());
    assert_eq!(stdout(&out).lines().count(), 4);
}

#[test]
fn bad_row_stops_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{GOOD}4,998.2,1e-3,2,-0.5,1e-3,4,0.5,0.5,negative sigma\n");
    let input = write(dir.path(), "in.csv", &text);
    let output = dir.path().join("out.csv");
    let out = dtcheck(&[
        "eval",
        "--input",
        &input,
        "--output",
        output.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert!(
        message.contains("row 4") && message.contains("`sigma`") && message.contains("-0.5"),
        "{message}"
    );
    assert!(!output.exists());
    // Not even a temporary file is left behind.
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    // On stdout, which is streamed, the rows before the bad one came out.
    let out = dtcheck(&["eval", "--input", &input]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(stdout(&out).lines().count(), 4);
}

#[test]
fn skip_invalid_writes_the_good_rows() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{GOOD}4,998.2,1e-3,2,-0.5,1e-3,4,0.5,0.5,bad\n5,998.2,1e-3,2,0.0728,abc,4,0.5,0.5,bad\n"
    );
    let input = write(dir.path(), "in.csv", &text);
    let output = dir.path().join("out.csv");
    let out = dtcheck(&[
        "eval",
        "--input",
        &input,
        "--output",
        output.to_str().unwrap(),
        "--skip-invalid",
    ]);
    // A distinct status says that rows were skipped.
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(
        message.contains("skipped row 4") && message.contains("`sigma`"),
        "{message}"
    );
    assert!(
        message.contains("skipped row 5") && message.contains("`H`"),
        "{message}"
    );
    assert!(message.contains("skipped 2 of 5 rows"), "{message}");
    let written = fs::read_to_string(&output).unwrap();
    assert_eq!(written.lines().count(), 4);
}

#[test]
fn missing_columns_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "in.csv", "A,B,C,H,sigma,nu\n1,1,1,1,1,1\n");
    let out = dtcheck(&["eval", "--input", &input]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("eta, rho"), "{}", stderr(&out));
}
