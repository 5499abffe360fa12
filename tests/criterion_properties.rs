//! Properties of the bound over random valid inputs: monotonicity, an exact
//! scaling law, enclosure, robustness, and typed validation errors.

use dtcheck::criterion::{
    Arithmetic, Bound, CorrectWorkspace, Evaluator, ParamError, ParamName, Params, Precision,
    RawParams, Value,
};
use proptest::prelude::*;

/// A positive binary64 with exponent mostly moderate and sometimes extreme,
/// so that results span the range while staying mostly representable.
fn positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (1.0f64..2.0, -40i32..40).prop_map(|(m, e)| m * 2f64.powi(e)),
        1 => (1.0f64..2.0, -300i32..300).prop_map(|(m, e)| m * 2f64.powi(e)),
    ]
}

fn raw_params() -> impl Strategy<Value = RawParams> {
    (
        (positive(), positive(), positive(), positive()),
        (
            positive(),
            1u8..=2,
            prop_oneof![1 => Just(0.0), 4 => positive()],
            positive(),
        ),
    )
        .prop_map(|((a, b, c, h), (sigma, nu, eta, rho))| RawParams {
            a,
            b,
            c,
            h,
            sigma,
            nu: f64::from(nu),
            eta,
            rho,
        })
}

fn correct(raw: RawParams) -> f64 {
    CorrectWorkspace::new()
        .dt(&Params::new(raw).expect("valid"))
        .expect("σν > 0")
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Δt grows with A, B, ρ, η and H and shrinks with σ and ν. The
    /// correctly rounded result of a monotone function is monotone, so the
    /// comparison is exact.
    #[test]
    fn monotone(raw in raw_params(), factor in 1.0f64..4.0) {
        let base = correct(raw);
        let scaled = |set: fn(&mut RawParams, f64), value: f64| {
            let mut r = raw;
            set(&mut r, value);
            correct(r)
        };
        prop_assert!(scaled(|r, x| r.a = x, raw.a * factor) >= base);
        prop_assert!(scaled(|r, x| r.b = x, raw.b * factor) >= base);
        prop_assert!(scaled(|r, x| r.rho = x, raw.rho * factor) >= base);
        prop_assert!(scaled(|r, x| r.eta = x, raw.eta * factor) >= base);
        prop_assert!(scaled(|r, x| r.h = x, raw.h * factor) >= base);
        prop_assert!(scaled(|r, x| r.sigma = x, raw.sigma * factor) <= base);
        prop_assert!(scaled(|r, x| r.nu = x, 2.0) <= scaled(|r, x| r.nu = x, 1.0));
    }

    /// Without viscosity Δt = √c ∝ H^{3/2}: (Δt(λH)/Δt(H))² = λ³ to the
    /// working precision of MPFR.
    #[test]
    fn capillary_scaling_law(raw in raw_params(), lambda in 0.01f64..100.0) {
        let precision = Precision::new(300).unwrap();
        let mut evaluator = Evaluator::new(Arithmetic::Mpfr(precision));
        let base = RawParams { eta: 0.0, ..raw };
        let stretched = RawParams { eta: 0.0, h: raw.h * lambda, ..raw };
        let dt = |r: RawParams, e: &mut Evaluator| {
            e.dt(&Params::new(r).unwrap()).unwrap().to_mpfr(precision)
        };
        let ratio = dt(stretched, &mut evaluator).divided_by(&dt(base, &mut evaluator));
        // The λ actually applied is fl(λH)/H, exactly.
        let h = Value::F64(raw.h).to_mpfr(precision);
        let lambda = Value::F64(stretched.h).to_mpfr(precision).divided_by(&h);
        let lhs = ratio.times(&ratio);
        let rhs = lambda.times(&lambda).times(&lambda);
        let relative = lhs.minus(&rhs).divided_by(&rhs).to_f64().abs();
        prop_assert!(relative < 1e-85, "relative deviation {relative:e}");
    }

    /// An interval, rounded outward to binary64, contains the correctly
    /// rounded value.
    #[test]
    fn interval_encloses_correct(raw in raw_params(), bits in 2u64..300) {
        let params = Params::new(raw).unwrap();
        let exact = correct(raw);
        let mut evaluator = Evaluator::new(Arithmetic::Interval(Precision::new(bits).unwrap()));
        match evaluator.dt(&params) {
            Some(Value::Interval(iv)) => {
                prop_assert!(iv.lo_f64() <= exact && exact <= iv.hi_f64(),
                    "{iv} does not contain {exact:e}");
            }
            other => prop_assert!(false, "expected an interval, got {other:?}"),
        }
    }

    /// No arithmetic beyond the naive reference points panics or returns
    /// NaN, for any valid input (σ and ν include the no-limit cases).
    #[test]
    fn no_nan_for_valid_input(raw in raw_params(), sigma_zero in any::<bool>(), nu in 0u8..=2) {
        let raw = RawParams {
            sigma: if sigma_zero { 0.0 } else { raw.sigma },
            nu: f64::from(nu),
            ..raw
        };
        let params = Params::new(raw).unwrap();
        for name in ["f64", "dd", "correct", "mpfr:2", "mpfr:64", "interval:53"] {
            let mut evaluator = Evaluator::new(name.parse().unwrap());
            match evaluator.bound(&params) {
                Bound::NoLimit => prop_assert!(params.has_no_limit()),
                Bound::Limited(limit) => {
                    let dt = limit.dt.to_f64();
                    prop_assert!(!dt.is_nan() && dt >= 0.0, "{name}: {dt}");
                    prop_assert!(!limit.z.to_f64().is_nan(), "{name}: Z is NaN");
                }
            }
        }
    }

    /// Every way of leaving the domain gives its typed error, naming the
    /// parameter and carrying the value.
    #[test]
    fn invalid_input_gives_its_error(raw in raw_params(), which in 0usize..8, kind in 0usize..4) {
        let name = ParamName::ALL[which];
        let bad = match (name, kind) {
            (_, 0) => f64::NAN,
            (_, 1) => f64::INFINITY,
            (ParamName::Nu, 2) => 1.5,
            (ParamName::Nu, _) => 3.0,
            (_, 2) => -1.0,
            (ParamName::Sigma | ParamName::Eta, _) => -f64::MIN_POSITIVE,
            (_, _) => 0.0,
        };
        let mut broken = raw;
        broken.set(name, bad);
        let error = Params::new(broken).unwrap_err();
        prop_assert_eq!(error.name(), name);
        let expected_variant = match (&error, name, kind) {
            (ParamError::NotFinite { value, .. }, _, 0 | 1) => value.is_nan() == bad.is_nan(),
            (ParamError::BadDimension { value }, ParamName::Nu, _) => *value == bad,
            (ParamError::Negative { value, .. }, ParamName::Sigma | ParamName::Eta, _) => *value == bad,
            (ParamError::NotPositive { value, .. }, _, _) => *value == bad,
            _ => false,
        };
        prop_assert!(expected_variant, "{error:?} for {name} = {bad}");
        prop_assert!(error.to_string().contains(name.as_str()));
    }
}
