//! `--arith dd` prints the digits that are right: 28 while both words of
//! the double-double are normal, fewer near the bottom of the binary64
//! range, where the low word is subnormal and the value carries fewer bits.

use rug::ops::Pow;
use rug::Float;
use std::process::Command;

const BITS: u32 = 4000;

/// Δt at an inviscid point with A = B = ρ = ν = 1: √(H³/σ), and the
/// printed text of `arith`.
fn capillary(h: &str, sigma: &str, arith: &str) -> (String, Float) {
    let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args([
            "eval", "--arith", arith, "A=1", "B=1", "C=1", "nu=1", "eta=0", "rho=1",
        ])
        .arg(format!("H={h}"))
        .arg(format!("sigma={sigma}"))
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap().trim().to_string();
    let parse = |t: &str| Float::with_val(BITS, Float::parse(t).unwrap());
    let h = parse(h);
    let exact = (Float::with_val(BITS, &h * &h) * &h / parse(sigma)).sqrt();
    (text, exact)
}

/// The number of significant digits of a decimal like `1.2340e-5`.
fn significant_digits(text: &str) -> usize {
    let mantissa = text.split(['e', 'E']).next().unwrap();
    mantissa
        .chars()
        .filter(char::is_ascii_digit)
        .skip_while(|&c| c == '0')
        .count()
}

/// |printed − exact| in units of the last printed digit.
fn error_in_last_digit(text: &str, exact: &Float) -> f64 {
    let digits = significant_digits(text) as i32;
    let got = Float::with_val(BITS, Float::parse(text).unwrap());
    let magnitude = exact.clone().log10().floor().to_f64() as i32;
    let unit = Float::with_val(BITS, 10).pow(magnitude - digits + 1);
    (Float::with_val(BITS, got - exact).abs() / unit).to_f64()
}

#[test]
fn dd_prints_only_the_digits_that_are_right_near_the_bottom_of_the_range() {
    // Δt from about 2^-850 (both words normal) down to 2^-1060.
    let mut fewer = 0;
    for (h, sigma) in [
        ("1e-170", "3"),
        ("1e-190", "3"),
        ("1e-200", "3"),
        ("1e-205", "7"),
        ("1e-210", "3"),
        ("1e-213", "3"),
    ] {
        let (text, exact) = capillary(h, sigma, "dd");
        let digits = significant_digits(&text);
        let err = error_in_last_digit(&text, &exact);
        assert!(
            err <= 1.0,
            "H = {h}: {text} is {err} units of its last digit off"
        );
        assert!((1..=28).contains(&digits), "H = {h}: {text}");
        fewer += usize::from(digits < 28);
    }
    assert!(fewer >= 3, "the precision shrinks near the bottom");
    // At 5.77e-301 (2^-998) about 22 digits are right, not 34.
    let (text, _) = capillary("1e-200", "3", "dd");
    assert_eq!(significant_digits(&text), 22, "{text}");
}

#[test]
fn dd_prints_28_right_digits_in_the_normal_range() {
    for (h, sigma) in [("1e-3", "0.0728"), ("0.1", "3"), ("1e100", "7")] {
        let (text, exact) = capillary(h, sigma, "dd");
        assert_eq!(significant_digits(&text), 28, "{text}");
        let err = error_in_last_digit(&text, &exact);
        assert!(err <= 1.0, "{text} is {err} units of its last digit off");
    }
}
