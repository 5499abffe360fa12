//! Values are read as they were typed: the arithmetics with more precision
//! than binary64 read the decimals exactly, the binary ones refuse a value
//! they would read as 0 or infinity, on the command line, in CSV cells and
//! in scene files alike. References are computed here, independently of
//! the library, in MPFR at 4000 bits from the decimal texts.

use rug::Float;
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

const REFERENCE_BITS: u32 = 4000;

fn decimal(text: &str) -> Float {
    Float::with_val(REFERENCE_BITS, Float::parse(text).expect("a decimal"))
}

/// Δt = b/2 + √(b²/4 + c) at the decimals, in the order A, B, C, H,
/// sigma, nu, eta, rho; within 2⁻³⁹⁹⁰ of the exact value.
fn exact_dt(values: [&str; 8]) -> Float {
    let [a, b, c, h, sigma, nu, eta, rho] = values.map(decimal);
    let k = Float::with_val(REFERENCE_BITS, &a * &b) / (sigma * nu);
    let time = Float::with_val(REFERENCE_BITS, &k * &c) * &eta * &h / 2u32;
    let h3 = Float::with_val(REFERENCE_BITS, &h * &h) * &h;
    let cap = k * rho * h3;
    let root = (Float::with_val(REFERENCE_BITS, &time * &time) + cap).sqrt();
    time + root
}

/// The same at the binary64 roundings of the decimals.
fn binary64_dt(values: [&str; 8]) -> Float {
    let rounded: Vec<String> = values
        .iter()
        .map(|v| {
            let x: f64 = v.parse().unwrap();
            format!("{}", Float::with_val(REFERENCE_BITS, x))
        })
        .collect();
    exact_dt(std::array::from_fn(|i| rounded[i].as_str()))
}

fn relative(got: &Float, want: &Float) -> f64 {
    let diff = Float::with_val(REFERENCE_BITS, got - want).abs();
    (diff / want).to_f64()
}

fn printed(text: &str) -> Float {
    decimal(text.trim())
}

fn words(values: [&str; 8]) -> Vec<String> {
    ["A", "B", "C", "H", "sigma", "nu", "eta", "rho"]
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n}={v}"))
        .collect()
}

fn eval(arith: &str, values: [&str; 8]) -> Output {
    let words = words(values);
    let mut args = vec!["eval", "--arith", arith];
    args.extend(words.iter().map(String::as_str));
    dtcheck(&args)
}

const WATER: [&str; 8] = ["0.5", "0.5", "4", "1e-3", "0.0728", "2", "1e-3", "998.2"];

/// Water with a surface tension far below the binary64 range (Δt ≈ 5e393).
const TINY_SIGMA: [&str; 8] = ["0.5", "0.5", "4", "1e-3", "1e-400", "2", "1e-3", "998.2"];

/// The same with a spacing that brings Δt back into the binary64 range
/// (inviscid: Δt = √c ≈ 1.1e-24).
const TINY_SIGMA_AND_H: [&str; 8] = ["0.5", "0.5", "4", "1e-150", "1e-400", "2", "0", "998.2"];

#[test]
fn a_surface_tension_below_binary64_gives_the_exact_finite_bound_in_mpfr() {
    for (values, ariths) in [
        (TINY_SIGMA, &["mpfr:128", "mpfr:64"][..]),
        (TINY_SIGMA_AND_H, &["mpfr:128", "mpfr:64", "dd"][..]),
    ] {
        let want = exact_dt(values);
        for &arith in ariths {
            let tolerance = match arith {
                "mpfr:128" => 2f64.powi(4 - 128),
                "mpfr:64" => 2f64.powi(4 - 64),
                // Printed to its 28 right digits.
                _ => 1e-27,
            };
            let out = eval(arith, values);
            assert!(out.status.success(), "{arith}: {}", stderr(&out));
            let text = stdout(&out);
            assert_ne!(text.trim(), "inf", "{arith}");
            assert_ne!(text.trim(), "none", "{arith}");
            let err = relative(&printed(&text), &want);
            assert!(err < tolerance, "{arith}: {text} is {err:e} off");
        }
    }
}

#[test]
fn binary_arithmetics_refuse_a_value_below_their_range_quoting_it() {
    for arith in ["f64", "f64-naive", "correct", "f32"] {
        let out = eval(arith, TINY_SIGMA);
        assert_eq!(out.status.code(), Some(2), "{arith}: {}", stdout(&out));
        assert!(out.stdout.is_empty(), "{arith}");
        let message = stderr(&out);
        assert!(
            message.contains("1e-400 is below the smallest positive")
                && message.contains("mpfr:BITS"),
            "{arith}: {message}"
        );
    }
    // Above the range too, and f32 refuses what becomes 0 in binary32.
    let mut huge = WATER;
    huge[7] = "1e400";
    let out = eval("f64", huge);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("1e400 is above the largest binary64 value"),
        "{}",
        stderr(&out)
    );
    let mut small = WATER;
    small[4] = "1e-50";
    let out = eval("f32", small);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("1e-50 is below the smallest positive binary32 value"),
        "{}",
        stderr(&out)
    );
    assert!(eval("f64", small).status.success());
}

/// Every input 0.1 or so: none of them is a binary64 number.
const TENTHS: [&str; 8] = ["0.1", "0.3", "0.7", "0.1", "0.1", "2", "0.1", "0.9"];

#[test]
fn decimal_inputs_at_mpfr_200_agree_with_exact_rationals_to_60_digits() {
    let want = exact_dt(TENTHS);
    // The binary64 roundings of the inputs already move Δt from the 17th
    // digit on: what the arithmetic read before.
    assert!(relative(&binary64_dt(TENTHS), &want) > 1e-18);
    let out = eval("mpfr:200", TENTHS);
    assert!(out.status.success(), "{}", stderr(&out));
    let err = relative(&printed(&stdout(&out)), &want);
    assert!(err < 1e-59, "{} is {err:e} off", stdout(&out));
    // Double-double: to its 28 right digits.
    let out = eval("dd", TENTHS);
    let err = relative(&printed(&stdout(&out)), &want);
    assert!(err < 1e-27, "{} is {err:e} off", stdout(&out));
}

#[test]
fn an_interval_encloses_the_typed_decimal() {
    let want = exact_dt(TENTHS);
    let out = eval("interval:200", TENTHS);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let (lo, hi) = text
        .trim()
        .trim_start_matches('[')
        .trim_end_matches(']')
        .split_once(", ")
        .expect("[lo, hi]");
    let (lo, hi) = (printed(lo), printed(hi));
    assert!(lo <= want && want <= hi, "{text}");
    assert!(relative(&hi, &lo) < 1e-55, "{text}: too wide");
}

#[test]
fn binary64_arithmetics_read_the_nearest_binary64() {
    // `correct` is the correctly rounded bound at the binary64 inputs.
    let out = eval("correct", TENTHS);
    assert!(out.status.success(), "{}", stderr(&out));
    let got: f64 = stdout(&out).trim().parse().unwrap();
    assert_eq!(got, binary64_dt(TENTHS).to_f64());
}

#[test]
fn csv_cells_are_read_as_the_arithmetic_reads_them() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "A,B,C,H,sigma,nu,eta,rho\n0.5,0.5,4,1e-3,1e-400,2,1e-3,998.2\n0.1,0.3,0.7,0.1,0.1,2,0.1,0.9\n",
    )
    .unwrap();
    let input = input.to_str().unwrap();
    let out = dtcheck(&["eval", "--input", input, "--arith", "mpfr:200"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let rows: Vec<&str> = text.lines().collect();
    let cell = |row: &str| row.rsplit(',').next().unwrap().to_string();
    assert!(relative(&printed(&cell(rows[1])), &exact_dt(TINY_SIGMA)) < 1e-59);
    assert!(relative(&printed(&cell(rows[2])), &exact_dt(TENTHS)) < 1e-59);
    // In f64 the first row is refused, with its column and what was typed.
    let out = dtcheck(&["eval", "--input", input]);
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert!(
        message.contains("row 1") && message.contains("`sigma`") && message.contains("1e-400"),
        "{message}"
    );
}

fn scene(text: &str) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    dtcheck(&["scene", "--no-timing", path.to_str().unwrap()])
}

#[test]
fn scene_values_beyond_binary64_are_refused_quoting_them() {
    let base = "name = \"x\"\ndimensions = 3\nfluid = \"water\"\nspacing = \"20 um\"\n";
    for (line, quoted) in [
        (
            "sigma = \"1e-400 N/m\"",
            "`sigma` = 1e-400 is below the smallest positive binary64",
        ),
        (
            "rho = \"1e400 kg/m^3\"",
            "`rho` = 1e400 is above the largest binary64",
        ),
        (
            "eta = 1e-999",
            "`eta` = 1e-999 is below the smallest positive binary64",
        ),
        (
            "tolerance = 1e-1000",
            "`tolerance` = 1e-1000 is below the smallest positive binary64",
        ),
    ] {
        let out = scene(&format!("{base}{line}\n"));
        assert_eq!(out.status.code(), Some(2), "{line}: {}", stdout(&out));
        let message = stderr(&out);
        assert!(message.contains(quoted), "{line}: {message}");
        assert!(!message.contains("no surface-tension limit"), "{line}");
        assert!(!message.contains("= 0 "), "{line}: {message}");
    }
    // At the bottom of the binary64 range a tolerance is still one.
    let out = scene(&format!("{base}tolerance = 1e-310\n"));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("mpfr:1034"), "{}", stdout(&out));
}
