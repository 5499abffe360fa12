//! The bound at the extremes of binary64, against MPFR at 4096 bits: cases
//! where an intermediate of the note's formula overflows or underflows
//! while Δt itself is representable, subnormal inputs and results, the
//! no-limit cases, and values next to the validation boundaries.

use dtcheck::criterion::{
    encloses, round_to_f64, ulp_error, ulp_error_f64, Arithmetic, Bound, Evaluator, Mpfr, Params,
    Precision, RawParams, Scaled, Value, Workspace,
};

/// The eight parameters in the order of the note.
#[allow(clippy::too_many_arguments)]
fn params(a: f64, b: f64, c: f64, h: f64, sigma: f64, nu: f64, eta: f64, rho: f64) -> Params {
    Params::new(RawParams {
        a,
        b,
        c,
        h,
        sigma,
        nu,
        eta,
        rho,
    })
    .expect("valid test parameters")
}

fn arith(name: &str) -> Arithmetic {
    name.parse().expect("known arithmetic")
}

fn reference(p: &Params) -> Mpfr {
    match Evaluator::new(Arithmetic::Mpfr(Precision::new(4096).unwrap())).dt(p) {
        Some(Value::Mpfr(x)) => x,
        other => panic!("reference should be finite, got {other:?}"),
    }
}

fn dt(name: &str, p: &Params) -> Value {
    Evaluator::new(arith(name)).dt(p).expect("σν > 0")
}

/// Every robust arithmetic is right; returns the naive f64 result for the
/// caller to show what goes wrong without exponent tracking.
fn check_robust(p: &Params) -> f64 {
    let exact = reference(p);
    let rounded = round_to_f64(&exact);
    assert!(
        rounded > 0.0 && rounded.is_finite(),
        "test case must be representable"
    );

    let f64_stable = dt("f64", p).to_f64();
    assert!(
        ulp_error_f64(f64_stable, &exact) <= 1.0,
        "f64 {f64_stable:e} vs exact {exact} ({} ulp)",
        ulp_error_f64(f64_stable, &exact)
    );
    // The generic `Scaled<f64>` (integer mantissa products), which gives
    // `f64` its b, c and Z: b/2 and c are rounded twice each, so its Δt
    // is only within about 2 ulp (slightly more at rare points).
    let portable = Workspace::<Scaled<f64>>::new(()).dt(p).unwrap().0;
    assert!(
        ulp_error_f64(portable, &exact) <= 2.0,
        "Scaled<f64> {portable:e} vs {exact}"
    );
    assert_eq!(
        dt("correct", p).to_f64(),
        rounded,
        "correct vs exact {exact}"
    );
    let dd = dt("dd", p);
    assert!(ulp_error(&dd, &exact) <= 1.0, "dd {dd} vs {exact}");
    for bits in [2, 24, 53, 64, 200] {
        match dt(&format!("interval:{bits}"), p) {
            Value::Interval(iv) => {
                assert!(encloses(&iv, &exact), "interval:{bits} {iv} misses {exact}");
                assert!(iv.lo_f64() <= rounded && rounded <= iv.hi_f64());
            }
            other => panic!("expected an interval, got {other:?}"),
        }
    }
    let mpfr = dt("mpfr:53", p);
    assert!(ulp_error(&mpfr, &exact) <= 4.0, "mpfr:53 {mpfr} vs {exact}");
    dt("f64-naive", p).to_f64()
}

#[test]
fn h_cubed_overflows() {
    // H³ = 1e330 and ρH³ = 1e310 overflow; c = ρH³/σ = 1e300 and
    // Δt = 1e150 do not.
    let p = params(1.0, 1.0, 4.0, 1e110, 1e10, 1.0, 0.0, 1e-20);
    let naive = check_robust(&p);
    assert!(naive.is_infinite() || naive.is_nan());
}

#[test]
fn b_squared_overflows() {
    // b = 4e200, so b²/4 overflows; Δt ≈ b.
    let p = params(1.0, 1.0, 4.0, 1.0, 1.0, 1.0, 1e200, 1.0);
    assert!(check_robust(&p).is_infinite());
}

#[test]
fn b_squared_underflows_and_c_vanishes() {
    // b = 1e-170: b²/4 underflows to 0, and so does c = H³ = 1e-360.
    // The naive formula then returns b/2 instead of b (a factor 2).
    let p = params(1.0, 1.0, 1.0, 1e-120, 1.0, 1.0, 1e-50, 1.0);
    let naive = check_robust(&p);
    let exact = reference(&p).to_f64();
    assert!(
        (naive / exact - 0.5).abs() < 1e-12,
        "naive {naive:e} vs {exact:e}"
    );
}

#[test]
fn subnormal_h_capillary() {
    // H = 1e-310 is subnormal and H³ underflows, yet c = 1e-322·… gives
    // Δt ≈ 1e-161.
    let p = params(1.0, 1.0, 2.0, 1e-310, 1e-300, 1.0, 0.0, 1e308);
    assert_eq!(check_robust(&p), 0.0);
}

#[test]
fn subnormal_h_viscous() {
    let p = params(1.0, 1.0, 4.0, 1e-310, 1.0, 2.0, 1e300, 1.0);
    check_robust(&p);
}

#[test]
fn subnormal_result() {
    // Δt = √(1e-640) = 1e-320, a subnormal binary64.
    let p = params(1.0, 1.0, 4.0, 1e-100, 1e40, 1.0, 0.0, 1e-300);
    check_robust(&p);
    let smallest = params(1.0, 1.0, 4.0, 1e-100, 1e40, 1.0, 0.0, 2.5e-304);
    check_robust(&smallest);
}

#[test]
fn near_overflow() {
    let viscous = params(1.0, 1.0, 10.0, 1e6, 0.1, 1.0, 1e300, 1.0);
    check_robust(&viscous);
    let capillary = params(1.0, 1.0, 10.0, 1e200, 1e-10, 1.0, 0.0, 1e6);
    check_robust(&capillary);
}

#[test]
fn inviscid_is_the_capillary_bound() {
    let p = params(0.5, 0.5, 4.0, 1e-3, 0.0728, 2.0, 0.0, 998.2);
    check_robust(&p);
    let Bound::Limited(limit) = Evaluator::new(arith("mpfr:256")).bound(&p) else {
        panic!("limited")
    };
    assert_eq!(limit.b.to_f64(), 0.0);
    assert_eq!(limit.z.to_f64(), 0.0);
    let sqrt_c = limit.c.to_mpfr(Precision::new(256).unwrap()).square_root();
    assert_eq!(limit.dt.to_mpfr(Precision::new(256).unwrap()), sqrt_c);
}

#[test]
fn realistic_scenes() {
    for (sigma, rho, eta) in [(0.07286, 998.2, 1.002e-3), (0.0634, 1261.0, 1.41)] {
        for h in [1e-7, 1e-5, 1e-3, 1e-1] {
            check_robust(&params(0.5, 0.5, 4.0, h, sigma, 2.0, eta, rho));
        }
    }
}

#[test]
fn no_limit_without_surface_tension_or_in_one_dimension() {
    let names = [
        "f32",
        "f64-naive",
        "f64",
        "dd",
        "correct",
        "mpfr:64",
        "interval:64",
    ];
    for p in [
        params(0.5, 0.5, 4.0, 1e-3, 0.0, 2.0, 1e-3, 998.2),
        params(0.5, 0.5, 4.0, 1e-3, -0.0, 2.0, 1e-3, 998.2),
        params(0.5, 0.5, 4.0, 1e-3, 0.0728, 0.0, 1e-3, 998.2),
    ] {
        for name in names {
            assert_eq!(Evaluator::new(arith(name)).bound(&p), Bound::NoLimit);
        }
    }
}

#[test]
fn next_to_the_validation_boundaries() {
    let tiny = f64::from_bits(1); // the smallest positive subnormal
    let huge = f64::MAX;
    // Smallest admissible A, B with a large ρ; largest C with tiny η.
    check_robust(&params(tiny, tiny, 2.0, 1.0, 1e-300, 1.0, 0.0, 1e300));
    check_robust(&params(1.0, 1.0, huge, 1e-300, 1.0, 1.0, tiny, 1.0));
    check_robust(&params(1.0, 1.0, 4.0, 1.0, huge, 2.0, 0.0, huge));
    check_robust(&params(1.0, 1.0, 4.0, 1.0, tiny, 1.0, tiny, tiny));
    check_robust(&params(
        1.0,
        1.0,
        4.0,
        f64::MIN_POSITIVE,
        1e-300,
        1.0,
        1e300,
        1.0,
    ));
}

#[test]
fn exact_ties_round_to_even() {
    // A = B = (2⁵³ + 1)/3 and ρ = 9 make c = (2⁵³ + 1)², so with η = 0 the
    // exact bound is 2⁵³ + 1, halfway between the binary64 numbers 2⁵³ and
    // 2⁵³ + 2. Raising the precision never settles a tie; the exact test
    // must, choosing the even 2⁵³.
    let third = 3_002_399_751_580_331.0;
    assert_eq!(third * 3.0, 9_007_199_254_740_992.0); // 2⁵³ + 1 rounds to 2⁵³
    let p = params(third, third, 4.0, 1.0, 1.0, 1.0, 0.0, 9.0);
    assert_eq!(dt("correct", &p).to_f64(), 2f64.powi(53));
    // Scaled by 2⁻¹⁰⁵⁰ (H = 2⁻⁷⁰⁰), the tie is still decided exactly.
    let tiny = params(third, third, 4.0, 2f64.powi(-700), 1.0, 1.0, 0.0, 9.0);
    let exact = reference(&tiny);
    assert_eq!(dt("correct", &tiny).to_f64(), round_to_f64(&exact));
}

/// b, c and Z are exposed from their own exponents: here c ≈ 7.45e-9 s² is
/// far below b² ≈ 1.2e316 (so it vanishes in Δt's common scaling), yet it is
/// a representable number and Z = b/(2√c) ≈ 6.36e161 is finite, in every
/// arithmetic that tracks exponents.
#[test]
fn time_scales_survive_a_disparate_scaling() {
    use dtcheck::criterion::{Arithmetic, Bound, Evaluator};
    let params = dtcheck::criterion::Params::new(dtcheck::criterion::RawParams {
        a: 1.0,
        b: 1.0,
        c: 3.794275180128377e81,
        h: 3.637978807091713e-12,
        sigma: 5.147557589468029e-85,
        nu: 1.0,
        eta: 4096.0,
        rho: 7.965459555662261e-59,
    })
    .expect("valid");
    // c = AB·ρH³/(σν), computed independently in binary64 (no overflow here).
    let c_exact = params.a() * params.b() * params.rho() * params.h().powi(3)
        / (params.sigma() * f64::from(params.nu()));
    for name in ["f64", "dd", "correct", "mpfr:128", "interval:128"] {
        let Bound::Limited(l) =
            Evaluator::new(name.parse::<Arithmetic>().expect("name")).bound(&params)
        else {
            panic!("{name}: σν > 0");
        };
        let c = l.c.to_f64();
        assert!(
            (c / c_exact - 1.0).abs() < 1e-12,
            "{name}: c = {c}, expected {c_exact}"
        );
        let z = l.z.to_f64();
        assert!(
            z.is_finite() && (z / 6.362424904190392e161 - 1.0).abs() < 1e-12,
            "{name}: Z = {z}"
        );
    }
}
