//! Any derivation's declared result, compiled and evaluated in every
//! arithmetic: for the note's (1.9), the general evaluator agrees with the
//! hand kernels (bit for bit for `correct`), the stable `f64` never
//! overflows or underflows where the exact value is a normal binary64, and
//! an interval encloses the exact value.

use dtcheck::criterion::{
    Arithmetic, Decimal, Evaluator, ParamName, Params, Precision, Sampler, Value,
};
use dtcheck::formula::{EvaluationError, Formula, Path};
use dtcheck::syntax::parse;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

fn note() -> Formula {
    Formula::from_result(&parse(NOTE).expect("the note parses")).expect("the note has a result")
}

/// The note's parameters in the formula's input order, as exact binary64.
fn inputs(formula: &Formula, p: &Params) -> Vec<Decimal> {
    formula
        .inputs()
        .iter()
        .map(|i| {
            let name = ParamName::from_name(&i.name).expect("a note parameter");
            Decimal::binary64(p.get(name))
        })
        .collect()
}

fn hand_correct(p: &Params) -> Option<f64> {
    match Evaluator::new(Arithmetic::Correct).dt(p) {
        Some(Value::F64(x)) => Some(x),
        Some(other) => panic!("correct gave {other:?}"),
        None => None,
    }
}

#[test]
fn the_notes_result_has_the_eight_parameters_as_inputs() {
    let f = note();
    let mut names: Vec<&str> = f.inputs().iter().map(|i| i.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["A", "B", "C", "H", "eta", "nu", "rho", "sigma"]);
    assert_eq!(f.source(), "rhs of 1.9");
}

/// The sample's points in the formula's input order, as binary64.
fn binary64_inputs(formula: &Formula, p: &Params) -> Vec<f64> {
    inputs(formula, p).iter().map(Decimal::to_f64).collect()
}

#[test]
fn the_notes_bound_is_recognised_so_the_hand_kernels_are_its_fast_path() {
    assert!(note().is_the_notes_bound());
    let other = include_str!("../derivation/examples/galusinski-vigneaux.deriv");
    let other = Formula::from_result(&parse(other).expect("parses")).expect("a result");
    assert!(!other.is_the_notes_bound());
}

#[test]
fn general_correct_is_bit_identical_to_the_hand_kernel_on_the_oracle_sample() {
    // The general program alone (no hand kernel), point by point and as a
    // batch, against the hand kernel's `correct`.
    let f = note();
    let mut ws = f.workspace();
    let (mut rows, mut want) = (Vec::new(), Vec::new());
    for p in Sampler::new(7).take(3000) {
        let Some(w) = hand_correct(&p) else {
            continue;
        };
        let xs = binary64_inputs(&f, &p);
        let general = f.evaluate_binary64(Arithmetic::Correct, &xs, &mut ws, Path::General);
        if w == 0.0 || w.is_infinite() {
            // Beyond the range both say so.
            assert!(
                matches!(general, Err(EvaluationError::Range { .. })),
                "{p:?}: {general:?}"
            );
            continue;
        }
        let got = general.unwrap_or_else(|e| panic!("{p:?}: {e}"));
        assert_eq!(got.to_bits(), w.to_bits(), "{p:?}");
        // And through the default path (the hand kernel) and the decimal API.
        let fast = f
            .evaluate(Arithmetic::Correct, &inputs(&f, &p))
            .unwrap_or_else(|e| panic!("{p:?}: {e}"));
        assert_eq!(fast.f64.to_bits(), w.to_bits(), "{p:?}");
        rows.push(xs);
        want.push(w);
    }
    assert!(want.len() > 2000, "{}", want.len());
    let columns: Vec<Vec<f64>> = (0..f.inputs().len())
        .map(|k| rows.iter().map(|r| r[k]).collect())
        .collect();
    let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let (mut out, mut errors) = (Vec::new(), Vec::new());
    for path in [Path::General, Path::Fastest] {
        f.evaluate_batch(
            Arithmetic::Correct,
            &slices,
            &mut ws,
            path,
            &mut out,
            &mut errors,
        );
        assert!(errors.is_empty(), "{path:?}: {errors:?}");
        for (got, w) in out.iter().zip(&want) {
            assert_eq!(got.to_bits(), w.to_bits(), "{path:?}");
        }
    }
}

#[test]
fn general_f64_is_within_its_documented_bound_and_never_out_of_range() {
    // Documented: within ½ ulp + 2⁻⁸ ulp of the exact value (so within one
    // ulp of `correct`), where the exact value is a normal binary64.
    let f = note();
    let mut ws = f.workspace();
    let reference = Precision::new(256).expect("256 bits");
    for p in Sampler::new(11).take(2000) {
        let Some(want) = hand_correct(&p) else {
            continue;
        };
        if !want.is_normal() {
            continue;
        }
        let xs = binary64_inputs(&f, &p);
        for path in [Path::General, Path::Fastest] {
            let got = f
                .evaluate_binary64(Arithmetic::F64, &xs, &mut ws, path)
                .unwrap_or_else(|e| panic!("{p:?}: {e}"));
            let ulps = (got.to_bits() as i64 - want.to_bits() as i64).abs();
            assert!(ulps <= 1, "{p:?}: {got:e} vs {want:e}");
            if path == Path::General {
                let exact = f
                    .evaluate(Arithmetic::Mpfr(reference), &inputs(&f, &p))
                    .expect("in range");
                let err = exact.ulps_from(got).expect("an MPFR value");
                assert!(err <= 0.5 + 1.0 / 256.0, "{p:?}: {err} ulp");
            }
        }
    }
}

#[test]
fn an_interval_encloses_the_correctly_rounded_value() {
    let f = note();
    let p = Precision::new(80).expect("80 bits");
    for params in Sampler::new(3).take(100) {
        let Some(want) = hand_correct(&params) else {
            continue;
        };
        if !want.is_normal() {
            continue;
        }
        let got = f
            .evaluate(Arithmetic::Interval(p), &inputs(&f, &params))
            .expect("an enclosure");
        let text = got.to_string();
        let (lo, hi) = text[1..text.len() - 1].split_once(", ").expect("[lo, hi]");
        let (lo, hi): (f64, f64) = (lo.parse().expect("lo"), hi.parse().expect("hi"));
        // The enclosure of the exact value holds the binary64 nearest to it
        // within the rounding of its own decimal bounds.
        assert!(
            lo <= want * (1.0 + 1e-15) && want <= hi * (1.0 + 1e-15),
            "{lo} {want} {hi}"
        );
    }
}

#[test]
fn values_outside_the_declared_domains_are_refused() {
    let f = note();
    let mut values: Vec<Decimal> = f
        .inputs()
        .iter()
        .map(|_| Decimal::parse("1").expect("1"))
        .collect();
    let sigma = f
        .inputs()
        .iter()
        .position(|i| i.name == "sigma")
        .expect("sigma");
    values[sigma] = Decimal::parse("-0.07").expect("a number");
    let e = f.evaluate(Arithmetic::F64, &values).expect_err("σ < 0");
    assert!(matches!(e, EvaluationError::Domain { .. }), "{e}");
    assert!(e.to_string().contains("sigma = -0.07"), "{e}");
    values[sigma] = Decimal::parse("1e-400").expect("a number");
    let e = f
        .evaluate(Arithmetic::F64, &values)
        .expect_err("below binary64");
    assert!(e.to_string().contains("below the binary64 range"), "{e}");
    // MPFR reads the typed decimal itself, so 1e-400 is a value there.
    let bits = Precision::new(128).expect("128 bits");
    let y = f
        .evaluate(Arithmetic::Mpfr(bits), &values)
        .expect("a value");
    assert!(y.to_string().ends_with("e400"), "a huge bound: {y}");
}

#[test]
fn the_capillary_wave_period_is_evaluated_from_its_own_file() {
    let source = include_str!("../derivation/examples/capillary-wave-period.deriv");
    let f = Formula::from_result(&parse(source).expect("parses")).expect("a result");
    let names: Vec<&str> = f.inputs().iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names, ["rho", "lambda", "sigma"]);
    let at = |text: &str| Decimal::parse(text).expect("a number");
    // T = √(ρλ³/(2πσ)) for water, λ = 1 mm.
    let values = [at("998.2"), at("1e-3"), at("0.0728")];
    let t = f
        .evaluate(Arithmetic::Correct, &values)
        .expect("a value")
        .f64;
    let want = (998.2f64 * 1e-9 / (2.0 * std::f64::consts::PI * 0.0728)).sqrt();
    assert!((t / want - 1.0).abs() < 1e-15, "{t} vs {want}");
}
