//! The interface of `dtcheck eval` a user expects, run as a built binary:
//! units in values and CSV headers (converted exactly, checked against
//! the parameter's dimension), `--set` constants for every row,
//! `dimensions=N` for ν, the scenes' defaults for A, B and C, `--columns`
//! for b, c, Z and the regime, `--digits` for long MPFR numbers.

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

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Column `name` of a CSV result.
fn column(csv_text: &str, name: &str) -> Vec<String> {
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let k = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {csv_text}"));
    reader
        .records()
        .map(|r| r.unwrap()[k].to_string())
        .collect()
}

const WATER_SI: [&str; 8] = [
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
fn values_with_units_dimensions_and_defaults_give_the_si_result_bit_for_bit() {
    for arith in ["f64", "correct", "mpfr:200", "interval:100", "dd"] {
        let si = dtcheck(&[&["eval", "--arith", arith][..], &WATER_SI[..]].concat());
        let units = dtcheck(&[
            "eval",
            "--arith",
            arith,
            "H=1mm",
            "sigma=72.8mN/m",
            "dimensions=3",
            "eta=1mPa*s",
            "rho=0.9982g/cm^3",
        ]);
        assert!(
            si.status.success() && units.status.success(),
            "{}",
            stderr(&units)
        );
        assert_eq!(stdout(&si), stdout(&units), "{arith}");
    }
}

#[test]
fn a_unit_of_the_wrong_dimension_is_refused_naming_both() {
    let out = dtcheck(&[
        "eval",
        "H=72.8mN/m",
        "sigma=0.0728",
        "nu=2",
        "eta=0",
        "rho=1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("surface tension") && e.contains("length"), "{e}");
    let out = dtcheck(&["eval", "dimensions=4", "H=1", "sigma=1", "eta=0", "rho=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("1, 2 or 3"), "{}", stderr(&out));
    let out = dtcheck(&[
        "eval",
        "nu=2",
        "dimensions=3",
        "H=1",
        "sigma=1",
        "eta=0",
        "rho=1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("given twice"), "{}", stderr(&out));
}

#[test]
fn json_names_the_unit_and_the_defaults_used() {
    let out = dtcheck(&[
        "eval",
        "--format",
        "json",
        "H=1e-3",
        "sigma=0.0728",
        "nu=2",
        "eta=1e-3",
        "rho=998.2",
        "C=6",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["unit"], "s");
    assert_eq!(json["defaults"], serde_json::json!(["A = 0.5", "B = 0.5"]));
}

#[test]
fn csv_headers_with_units_and_set_constants_equal_the_plain_si_file() {
    let dir = tempfile::tempdir().unwrap();
    let plain = write(
        dir.path(),
        "plain.csv",
        "A,B,C,H,sigma,nu,eta,rho,id\n\
         0.5,0.5,4,1e-3,0.0728,2,1e-3,998.2,a\n\
         0.5,0.5,4,2.5e-5,0.0728,1,1.5e-3,998.2,b\n\
         0.5,0.5,4,3e-2,0.0728,2,0,998.2,c\n",
    );
    let units = write(
        dir.path(),
        "units.csv",
        "id,H [mm],eta [mPa s],dimensions\n\
         a,1,1,3\n\
         b,25e-3,1.5,2\n\
         c,30,0,3\n",
    );
    // f64 and correct take the two-thread block path, mpfr the row path.
    for arith in ["f64", "f64-naive", "correct", "mpfr:150", "interval:80"] {
        let expected = dtcheck(&["eval", "--arith", arith, "--input", &plain]);
        assert!(expected.status.success(), "{}", stderr(&expected));
        let got = dtcheck(&[
            "eval",
            "--arith",
            arith,
            "--input",
            &units,
            "--set",
            "sigma=72.8 mN/m",
            "--set",
            "rho=998.2 kg/m^3",
        ]);
        assert!(got.status.success(), "{arith}: {}", stderr(&got));
        assert_eq!(
            column(&stdout(&got), "dt"),
            column(&stdout(&expected), "dt"),
            "{arith}"
        );
        // The defaults are said once, on stderr.
        assert_eq!(
            stderr(&got).matches("defaults").count(),
            1,
            "{}",
            stderr(&got)
        );
        // Extra columns and the header are kept as written.
        assert!(stdout(&got).starts_with("id,H [mm],eta [mPa s],dimensions,dt\n"));
    }
}

#[test]
fn bad_units_dimensions_and_clashing_sets_are_errors_not_rows_lost() {
    let dir = tempfile::tempdir().unwrap();
    let wrong_unit = write(dir.path(), "w.csv", "H [kg],sigma,nu,eta,rho\n1,1,1,1,1\n");
    let out = dtcheck(&["eval", "--input", &wrong_unit]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("a mass"), "{}", stderr(&out));

    let unknown_unit = write(
        dir.path(),
        "u.csv",
        "H [furlong],sigma,nu,eta,rho\n1,1,1,1,1\n",
    );
    let out = dtcheck(&["eval", "--input", &unknown_unit]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("furlong"), "{}", stderr(&out));

    let both = write(
        dir.path(),
        "b.csv",
        "H,sigma,nu,dimensions,eta,rho\n1,1,1,2,1,1\n",
    );
    let out = dtcheck(&["eval", "--input", &both]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("keep one"), "{}", stderr(&out));

    let plain = write(
        dir.path(),
        "p.csv",
        "H,sigma,dimensions,eta,rho\n1,1,3,1,1\n1,1,5,1,1\n",
    );
    let out = dtcheck(&["eval", "--input", &plain, "--set", "H=2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("already gives"), "{}", stderr(&out));
    let out = dtcheck(&["eval", "--input", &plain, "--set", "zeta=2"]);
    assert_eq!(out.status.code(), Some(2));
    // A bad dimensions cell is a bad row at its column: skipped and
    // counted with --skip-invalid, never silently dropped.
    for arith in ["f64", "mpfr:64"] {
        let out = dtcheck(&[
            "eval",
            "--arith",
            arith,
            "--input",
            &plain,
            "--skip-invalid",
        ]);
        assert_eq!(out.status.code(), Some(3), "{arith}");
        assert!(
            stderr(&out).contains("column `dimensions`"),
            "{}",
            stderr(&out)
        );
        assert!(
            stderr(&out).contains("skipped 1 of 2 rows"),
            "{}",
            stderr(&out)
        );
        assert_eq!(column(&stdout(&out), "dt").len(), 1);
    }
}

#[test]
fn columns_add_the_time_scales_and_digits_limit_long_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "in.csv",
        "H,sigma,nu,eta,rho\n1e-3,0.0728,2,1e-3,998.2\n1e-3,0,2,1e-3,998.2\n",
    );
    let out = dtcheck(&[
        "eval",
        "--input",
        &input,
        "--columns",
        "dt,b,c,Z,regime",
        "--arith",
        "mpfr:3000",
        "--digits",
        "12",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.starts_with("H,sigma,nu,eta,rho,dt,b,c,Z,regime\n"),
        "{text}"
    );
    let dt = column(&text, "dt");
    // 12 significant digits, and the same digits as f64 rounded to 12.
    let mantissa: String = dt[0].split('e').next().unwrap().replace('.', "");
    assert_eq!(mantissa.trim_start_matches('0').len(), 12, "{}", dt[0]);
    let reference: f64 = stdout(&dtcheck(&[&["eval"][..], &WATER_SI[..]].concat()))
        .trim()
        .parse()
        .unwrap();
    let printed: f64 = dt[0].parse().unwrap();
    assert!(
        ((printed - reference) / reference).abs() < 1e-11,
        "{printed} vs {reference}"
    );
    assert_eq!(column(&text, "regime"), ["capillary", "none"]);
    assert_eq!(column(&text, "b")[1], "none");
    // b, c and Z agree with the single evaluation's JSON.
    let json = dtcheck(
        &[
            &[
                "eval",
                "--format",
                "json",
                "--arith",
                "mpfr:3000",
                "--digits",
                "12",
            ][..],
            &WATER_SI[..],
        ]
        .concat(),
    );
    let json: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(json["b"], column(&text, "b")[0].as_str());
    assert_eq!(json["z"], column(&text, "Z")[0].as_str());

    // An interval keeps enclosing: its ends are rounded outward.
    let out = dtcheck(
        &[
            &["eval", "--arith", "interval:200", "--digits", "5"][..],
            &WATER_SI[..],
        ]
        .concat(),
    );
    let interval = stdout(&out);
    let inner = interval
        .trim()
        .trim_start_matches('[')
        .trim_end_matches(']');
    let (lo, hi) = inner.split_once(", ").unwrap();
    let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
    assert!(lo < reference && reference < hi, "{interval}");

    // Without a derivation's support, --digits says so instead of ignoring it.
    let out = dtcheck(&[
        "eval",
        "--derivation",
        "derivation/examples/explicit-viscous-limit.deriv",
        "--digits",
        "5",
        "nu_k=1",
        "C=4",
        "H=1",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let out = dtcheck(&["eval", "--columns", "dt,zeta", "--input", &input]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("dt, b, c, Z, regime"),
        "{}",
        stderr(&out)
    );
}
