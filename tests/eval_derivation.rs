//! `dtcheck eval --derivation FILE`: the result a derivation declares,
//! evaluated from the command line and from CSV, for the note and for
//! another derivation; refused where the derivation is not certified.

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");
const NOTE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/derivation/surface-tension.deriv"
);
const WAVE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/derivation/examples/capillary-wave-period.deriv"
);

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("dtcheck runs")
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
fn the_notes_file_gives_what_the_built_in_criterion_gives() {
    for arith in ["f64", "correct", "mpfr:100"] {
        let mut built_in = vec!["eval", "--arith", arith];
        built_in.extend(WATER);
        let mut from_file = built_in.clone();
        from_file.extend(["--derivation", NOTE]);
        let (a, b) = (run(&built_in), run(&from_file));
        assert!(b.status.success(), "{arith}: {}", stderr(&b));
        if arith == "mpfr:100" {
            // Same digits up to the last one or two (different operation order).
            assert_eq!(stdout(&a)[..25], stdout(&b)[..25], "{arith}");
        } else {
            assert_eq!(stdout(&a), stdout(&b), "{arith}");
        }
    }
}

#[test]
fn another_derivations_result_is_evaluated_with_its_own_symbols() {
    let o = run(&[
        "eval",
        "--derivation",
        WAVE,
        "rho=998.2",
        "lambda=1e-3",
        "sigma=0.0728",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(json["result"], "rhs of w.7");
    assert_eq!(json["bounds"], "T");
    let t = json["value_f64"].as_f64().expect("a number");
    assert!((t - 1.4772471436927837e-3).abs() < 1e-18, "{t}");
}

#[test]
fn wrong_or_missing_symbols_are_usage_errors_that_name_the_results_symbols() {
    let o = run(&["eval", "--derivation", WAVE, "rho=998.2", "lambda=1e-3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("missing value(s) for sigma"),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "eval",
        "--derivation",
        WAVE,
        "rho=998.2",
        "lambda=1e-3",
        "sigma=0.07",
        "H=1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("rho, lambda, sigma"), "{}", stderr(&o));
    let o = run(&[
        "eval",
        "--derivation",
        WAVE,
        "rho=-1",
        "lambda=1e-3",
        "sigma=0.07",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("declared domain"), "{}", stderr(&o));
}

#[test]
fn a_result_that_is_not_certified_is_not_evaluated() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = dir.path().join("wrong.deriv");
    std::fs::write(
        &file,
        "title \"wrong\"\nsymbol x \"x\" sign positive dim 1\nsymbol y \"y\" sign positive dim 1\n\
         step 1 \"p\" y = 2*x given\nstep 2 \"c\" y/2 = 3*x from 1 by divide by 2\nresult lhs of 2\n",
    )
    .expect("write");
    let o = run(&["eval", "--derivation", file.to_str().expect("utf-8"), "y=1"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not evaluated"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
}

#[test]
fn a_csv_names_the_results_symbols_and_gets_a_column_named_after_what_it_bounds() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let csv = dir.path().join("in.csv");
    std::fs::write(
        &csv,
        "sigma,lambda,rho\n0.0728,1e-3,998.2\n0.0728,2e-3,998.2\n",
    )
    .expect("write");
    let o = run(&[
        "eval",
        "--derivation",
        WAVE,
        "--input",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("sigma,lambda,rho,T"));
    let first: f64 = lines
        .next()
        .and_then(|l| l.rsplit(',').next())
        .and_then(|t| t.parse().ok())
        .expect("a value");
    assert!((first - 1.4772471436927837e-3).abs() < 1e-18);
    std::fs::write(&csv, "sigma,rho\n0.0728,998.2\n").expect("write");
    let o = run(&[
        "eval",
        "--derivation",
        WAVE,
        "--input",
        csv.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("lambda"), "{}", stderr(&o));
}

#[test]
fn bench_times_any_derivations_result_and_measures_its_error() {
    let o = run(&[
        "bench",
        "--derivation",
        WAVE,
        "--points",
        "600",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(json["result"], "rhs of w.7");
    let rows = json["rows"].as_array().expect("rows");
    let row = |name: &str| {
        rows.iter()
            .find(|r| r["arith"] == name)
            .unwrap_or_else(|| panic!("no {name}"))
    };
    for name in ["f64", "correct"] {
        assert_eq!(row(name)["failures"], 0, "{name}");
        assert!(row(name)["max_ulp"].as_f64().expect("ulp") <= 1.0, "{name}");
    }
    // Correctly rounded: within half an ulp of the exact value.
    assert!(row("correct")["max_ulp"].as_f64().expect("ulp") <= 0.5);
    // The formula as written fails somewhere across the binary64 range.
    assert!(row("f64-naive")["failures"].as_u64().expect("a count") > 0);
}

#[test]
fn the_textbook_examples_results_are_evaluated_from_their_files() {
    let file = |name: &str| {
        format!(
            "{}/derivation/examples/{name}.deriv",
            env!("CARGO_MANIFEST_DIR")
        )
    };
    // Δt ≤ 2H²/(C·ν_k) = 2·10⁻⁶/(4·10⁻⁶).
    let viscous = file("explicit-viscous-limit");
    let o = run(&[
        "eval",
        "--derivation",
        &viscous,
        "H=1e-3",
        "C=4",
        "nu_k=1e-6",
        "--arith",
        "correct",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), "0.5\n");
    // Δt < √(ρ̄H³/(2πσ)).
    let bkz = file("capillary-time-step");
    let o = run(&[
        "eval",
        "--derivation",
        &bkz,
        "H=1e-3",
        "rho_bar=500",
        "sigma=0.07",
        "--arith",
        "correct",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dt: f64 = stdout(&o).trim().parse().expect("a number");
    let want = (500e-9f64 / (2.0 * std::f64::consts::PI * 0.07)).sqrt();
    assert!((dt / want - 1.0).abs() < 4e-16, "{dt} vs {want}");
}

#[test]
fn the_geostationary_radius_a_fractional_power_is_evaluated_from_its_file() {
    let file = format!(
        "{}/derivation/examples/geostationary-orbit.deriv",
        env!("CARGO_MANIFEST_DIR")
    );
    // r = (G·M·T²/(4π²))^(1/3) for the Earth and one sidereal day:
    // 42 163 111.825 458 721 821 343 28… m (mpmath, 50 digits).
    let eval = |arith: &str| {
        let o = run(&[
            "eval",
            "--derivation",
            &file,
            "G=6.674e-11",
            "M=5.972e24",
            "T=86164",
            "--arith",
            arith,
        ]);
        assert!(o.status.success(), "{arith}: {}", stderr(&o));
        stdout(&o).trim().to_string()
    };
    assert_eq!(eval("correct"), "42163111.82545872");
    assert_eq!(eval("f64"), "42163111.82545872");
    assert!(
        eval("mpfr:200").starts_with("42163111.825458721821343282361695025229130265"),
        "{}",
        eval("mpfr:200")
    );
    let interval = eval("interval:128");
    assert!(
        interval.starts_with("[42163111.82545872182134328"),
        "{interval}"
    );
}
