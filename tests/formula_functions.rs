//! Results with fractional powers and with sin, cos, exp and log, evaluated
//! in every arithmetic against MPFR at 2048 bits computed here, apart from
//! the evaluator (rug's correctly rounded functions on the exact binary64
//! inputs): `correct` is the nearest binary64 wherever that is a number
//! (subnormals included) and a range error exactly where it is not, `f64`
//! is within one ulp and never fails where the value is a normal binary64,
//! an interval holds the exact value, `dd` and `mpfr` carry the digits
//! they claim, and the batch API gives what the per-point one gives.

use dtcheck::criterion::{Arithmetic, Decimal, Precision};
use dtcheck::formula::{EvaluationError, Formula, Path};
use dtcheck::syntax::parse;
use rug::ops::Pow;
use rug::Float;

const BITS: u32 = 2048;

/// The exact value of a result at `x`, by rug.
type Exact = fn(&Float) -> Float;

/// A result of one symbol `x` (with the given sign), its exact value by
/// rug, and binary64 points to try it at.
struct Case {
    result: &'static str,
    sign: &'static str,
    exact: Exact,
    points: &'static [f64],
    /// Points where the formula as written is ill-conditioned (log(1 + x²)
    /// at small x cancels; cos(x/3) at large x magnifies the rounding of
    /// x/3), so that `f64-naive`, `dd` and `mpfr` lose digits there by
    /// design; `f64` and `correct` must not.
    ill_conditioned: &'static [f64],
}

const CASES: &[Case] = &[
    Case {
        result: "x^(2/3)",
        sign: "positive",
        exact: |x| Float::with_val(BITS, x.cbrt_ref()).square(),
        points: &[5e-324, 1e-310, 1e-300, 0.5, 2.0, 27.0, 1e300, f64::MAX],
        ill_conditioned: &[],
    },
    Case {
        result: "x^(1/7) + x^(-5/2)",
        sign: "positive",
        exact: |x| {
            let root = Float::with_val(BITS, x.root_ref(7));
            let power = Float::with_val(BITS, x.sqrt_ref()).pow(-5i32);
            root + power
        },
        points: &[1e-200, 0.3, 1.0, 7.0, 1e100, 1e300],
        ill_conditioned: &[],
    },
    Case {
        result: "sin(x)",
        sign: "real",
        // 355 is within 3·10⁻⁵ of a multiple of π; 1e22 and 1e300 need a
        // long range reduction.
        exact: |x| Float::with_val(BITS, x.sin_ref()),
        points: &[1e-310, 0.1, -3.0, 355.0, 1e10, 1e22, 1e300, -f64::MAX],
        ill_conditioned: &[],
    },
    Case {
        result: "cos(x)",
        sign: "real",
        exact: |x| Float::with_val(BITS, x.cos_ref()),
        points: &[
            0.0,
            1e-310,
            0.1,
            -3.0,
            std::f64::consts::FRAC_PI_2,
            1e22,
            1e300,
        ],
        ill_conditioned: &[],
    },
    Case {
        result: "exp(x)",
        sign: "real",
        // Subnormal, below the range, near the top, beyond it.
        exact: |x| Float::with_val(BITS, x.exp_ref()),
        points: &[-745.0, -800.0, -1.0, 1e-20, 0.0, 1.0, 709.7, 710.0, 1e300],
        ill_conditioned: &[],
    },
    Case {
        result: "log(x)",
        sign: "positive",
        // log 1 = 0 exactly; log(1 + 2⁻⁵²) is about 2⁻⁵².
        exact: |x| Float::with_val(BITS, x.ln_ref()),
        points: &[5e-324, 1e-300, 0.5, 1.0, 1.0000000000000002, 10.0, f64::MAX],
        ill_conditioned: &[],
    },
    Case {
        result: "x*exp(-x^2/2) + log(1 + x^2)^(1/3) - cos(x/3)",
        sign: "real",
        exact: |x| {
            let x2 = Float::with_val(BITS, x * x);
            let gauss = Float::with_val(BITS, x * (Float::with_val(BITS, -&x2) / 2u32).exp());
            let log = Float::with_val(BITS, Float::with_val(BITS, &x2 + 1u32).ln_ref()).cbrt();
            let third = Float::with_val(BITS, x / 3u32);
            gauss + log - third.cos()
        },
        points: &[-30.0, -2.5, 0.0, 1e-8, 0.7, 3.0, 1e10, 1e150, 1e300],
        ill_conditioned: &[1e-8, 1e10, 1e150, 1e300],
    },
];

fn formula(case: &Case) -> Formula {
    let source = format!(
        "symbol x \"a number\" sign {}  dim 1\nsymbol y \"its image\" sign real  dim 1\n\
         step f.1\n    y = {}\n    given\n\nresult rhs of f.1\n",
        case.sign, case.result
    );
    Formula::from_result(&parse(&source).expect("parses")).expect("compiles")
}

/// The evaluation, or the reason it gives none.
fn eval(f: &Formula, arith: Arithmetic, x: f64) -> Result<dtcheck::formula::Evaluation, String> {
    f.evaluate(arith, &[Decimal::binary64(x)])
        .map_err(|e| e.to_string())
}

fn relative(got: &Float, exact: &Float) -> f64 {
    if exact.is_zero() {
        return got.to_f64().abs();
    }
    Float::with_val(BITS, Float::with_val(BITS, got - exact) / exact)
        .abs()
        .to_f64()
}

fn bits(n: u64) -> Precision {
    Precision::new(n).expect("a precision")
}

#[test]
fn correct_is_the_nearest_binary64_of_the_exact_value_or_a_range_error() {
    let (mut checked, mut beyond) = (0, 0);
    for case in CASES {
        let f = formula(case);
        for &x in case.points {
            let exact = (case.exact)(&Float::with_val(BITS, x));
            let want = exact.to_f64();
            match f.evaluate(Arithmetic::Correct, &[Decimal::binary64(x)]) {
                Ok(got) => {
                    assert_eq!(
                        got.f64.to_bits(),
                        want.to_bits(),
                        "{} at {x}: {} for {want}",
                        case.result,
                        got.f64
                    );
                    checked += 1;
                }
                Err(EvaluationError::Range { what, .. }) => {
                    let wanted = if what == "overflows" {
                        want.is_infinite()
                    } else {
                        want == 0.0 && !exact.is_zero()
                    };
                    assert!(wanted, "{} at {x}: {what}, exact {exact}", case.result);
                    beyond += 1;
                }
                Err(e) => panic!("{} at {x}: {e}", case.result),
            }
        }
    }
    assert!(
        checked >= 45 && beyond >= 3,
        "{checked} checked, {beyond} beyond"
    );
}

#[test]
fn f64_is_within_one_ulp_and_never_fails_where_the_value_is_normal() {
    for case in CASES {
        let f = formula(case);
        for &x in case.points {
            let want = (case.exact)(&Float::with_val(BITS, x)).to_f64();
            if !want.is_normal() {
                continue;
            }
            let got = eval(&f, Arithmetic::F64, x)
                .unwrap_or_else(|e| panic!("{} at {x}: {e}", case.result))
                .f64;
            let ulps = (got.to_bits() as i64 - want.to_bits() as i64).abs();
            assert!(ulps <= 1, "{} at {x}: {got} for {want}", case.result);
        }
    }
}

#[test]
fn an_interval_holds_the_exact_value_and_mpfr_and_dd_carry_their_digits() {
    for case in CASES {
        let f = formula(case);
        for &x in case.points {
            let exact = (case.exact)(&Float::with_val(BITS, x));
            let want = exact.to_f64();
            let interval = eval(&f, Arithmetic::Interval(bits(128)), x)
                .unwrap_or_else(|e| panic!("{} at {x}: {e}", case.result));
            let text = interval.to_string();
            let (lo, hi) = text[1..text.len() - 1].split_once(", ").expect("[lo, hi]");
            let parse = |t: &str| Float::with_val(BITS, Float::parse(t).expect("a decimal"));
            let (lo, hi) = (parse(lo), parse(hi));
            // The decimal bounds are the binary ones to 38 digits.
            let slack = Float::with_val(BITS, exact.abs_ref()) * 1e-36;
            assert!(
                Float::with_val(BITS, &lo - &slack) <= exact
                    && exact <= Float::with_val(BITS, &hi + &slack),
                "{} at {x}: [{lo}, {hi}] misses {exact}",
                case.result
            );
            if !(want.is_normal() || want == 0.0 && exact.is_zero())
                || case.ill_conditioned.contains(&x)
            {
                continue;
            }
            let mpfr = eval(&f, Arithmetic::Mpfr(bits(200)), x)
                .unwrap_or_else(|e| panic!("{} at {x}: {e}", case.result));
            let err = relative(&mpfr.mpfr_value(BITS), &exact);
            assert!(
                err < 2f64.powi(-180),
                "{} at {x}: mpfr:200 {err:e}",
                case.result
            );
            let dd = eval(&f, Arithmetic::DoubleDouble, x)
                .unwrap_or_else(|e| panic!("{} at {x}: {e}", case.result));
            let err = relative(&dd.mpfr_value(BITS), &exact);
            assert!(err < 2f64.powi(-90), "{} at {x}: dd {err:e}", case.result);
        }
    }
}

#[test]
fn f64_naive_is_the_formula_as_written_with_libms_functions() {
    for case in CASES {
        let f = formula(case);
        for &x in case.points {
            let want = (case.exact)(&Float::with_val(BITS, x)).to_f64();
            // Where it gives a number for a normal value, libm's functions
            // are within a few ulps of it at these points.
            let fair = want.is_normal() && !case.ill_conditioned.contains(&x);
            if let (true, Ok(got)) = (fair, eval(&f, Arithmetic::F64Naive, x)) {
                let err = ((got.f64 - want) / want).abs();
                assert!(
                    err < 1e-12,
                    "{} at {x}: {} for {want}",
                    case.result,
                    got.f64
                );
            }
        }
    }
    // f32 likewise, at the points binary32 holds exactly and where the
    // value is a normal binary32.
    for case in CASES {
        let f = formula(case);
        for &x in case.points {
            let want = (case.exact)(&Float::with_val(BITS, x)).to_f64();
            let exact_in_f32 = f64::from(x as f32) == x && x.abs() <= 100.0;
            if !exact_in_f32 || case.ill_conditioned.contains(&x) || want.abs() < 1e-30 {
                continue;
            }
            let got = eval(&f, Arithmetic::F32, x)
                .unwrap_or_else(|e| panic!("f32: {} at {x}: {e}", case.result))
                .f64;
            assert!(
                ((got - want) / want).abs() < 1e-6,
                "f32: {} at {x}: {got} for {want}",
                case.result
            );
        }
    }
    // Where the formula cancels, as written it loses every digit, and the
    // stable f64 none.
    let cancelling = formula(&CASES[6]);
    let exact = (CASES[6].exact)(&Float::with_val(BITS, 1e-8)).to_f64();
    let naive = eval(&cancelling, Arithmetic::F64Naive, 1e-8)
        .expect("a number")
        .f64;
    assert!(((naive - exact) / exact).abs() > 1e-7, "{naive} vs {exact}");
    let stable = eval(&cancelling, Arithmetic::F64, 1e-8)
        .expect("a number")
        .f64;
    assert!(
        ((stable - exact) / exact).abs() <= f64::EPSILON,
        "{stable} vs {exact}"
    );
    // x^(2/3) as written squares the cube root: no overflow at the top.
    let f = formula(&CASES[0]);
    assert!(eval(&f, Arithmetic::F64Naive, f64::MAX).is_ok());
    // exp(710) overflows in every binary64 arithmetic: it is beyond.
    let exp = formula(&CASES[4]);
    for arith in [Arithmetic::F64Naive, Arithmetic::F64, Arithmetic::Correct] {
        let e = eval(&exp, arith, 710.0).expect_err("beyond binary64");
        assert!(e.contains("overflows"), "{arith}: {e}");
    }
}

#[test]
fn the_batch_gives_what_each_point_gives() {
    for case in CASES {
        let f = formula(case);
        let column: Vec<f64> = case.points.to_vec();
        let mut ws = f.workspace();
        let (mut out, mut errors) = (Vec::new(), Vec::new());
        for arith in [Arithmetic::Correct, Arithmetic::F64, Arithmetic::F64Naive] {
            f.evaluate_batch(
                arith,
                &[&column],
                &mut ws,
                Path::General,
                &mut out,
                &mut errors,
            );
            for (&x, got) in column.iter().zip(&out) {
                match eval(&f, arith, x) {
                    Ok(want) => assert_eq!(
                        got.to_bits(),
                        want.f64.to_bits(),
                        "{arith}: {} at {x}",
                        case.result
                    ),
                    Err(_) => assert!(got.is_nan(), "{arith}: {} at {x}", case.result),
                }
            }
            assert_eq!(errors.len(), out.iter().filter(|y| y.is_nan()).count());
        }
    }
}

#[test]
fn undefined_points_say_why() {
    let source =
        "symbol x \"a number\" sign real  dim 1\nsymbol y \"its image\" sign real  dim 1\n\
                  step f.1\n    y = log(x - 1) + (2 - x)^(1/3)\n    given\n\nresult rhs of f.1\n";
    let f = Formula::from_result(&parse(source).expect("parses")).expect("compiles");
    for arith in [
        Arithmetic::F64Naive,
        Arithmetic::F64,
        Arithmetic::Correct,
        Arithmetic::DoubleDouble,
        Arithmetic::Mpfr(bits(64)),
        Arithmetic::Interval(bits(64)),
    ] {
        let log = eval(&f, arith, 0.5).expect_err("log of a negative number");
        assert!(log.contains("logarithm"), "{arith}: {log}");
        let root = eval(&f, arith, 3.0).expect_err("root of a negative number");
        assert!(root.contains("root of a negative"), "{arith}: {root}");
        assert!(eval(&f, arith, 1.5).is_ok(), "{arith}");
    }
}

#[test]
fn intermediates_beyond_binary64_do_not_make_f64_fail() {
    // Each intermediate leaves the binary64 range (x⁶⁴ = 10¹⁹²⁰⁰, e¹⁰⁰⁰),
    // the result does not: as written the formula fails, `f64` (exponents
    // carried apart) and `correct` give the nearest binary64.
    let cases: [(&str, f64, Exact); 4] = [
        ("log(x^64)", 1e300, |x| {
            Float::with_val(BITS, x.pow(64i32)).ln()
        }),
        ("(x^64)^(1/64)", 1e300, |x| {
            Float::with_val(BITS, x.abs_ref())
        }),
        ("(x^64)^(1/64)", 1e-300, |x| {
            Float::with_val(BITS, x.abs_ref())
        }),
        ("exp(x)/exp(x - 1)", 1000.0, |_| {
            Float::with_val(BITS, 1).exp()
        }),
    ];
    for (result, x, exact) in cases {
        let case = Case {
            result,
            sign: "positive",
            exact,
            points: &[],
            ill_conditioned: &[],
        };
        let f = formula(&case);
        let want = exact(&Float::with_val(BITS, x)).to_f64();
        assert!(want.is_normal());
        assert!(
            eval(&f, Arithmetic::F64Naive, x).is_err(),
            "{result} as written"
        );
        for arith in [Arithmetic::F64, Arithmetic::Correct] {
            let got = eval(&f, arith, x)
                .unwrap_or_else(|e| panic!("{result}: {e}"))
                .f64;
            assert_eq!(got.to_bits(), want.to_bits(), "{arith}: {result} at {x}");
        }
    }
}
