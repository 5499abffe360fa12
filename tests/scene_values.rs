//! Scene values against references computed independently, and the
//! tolerance logic: what a tolerance changes in the answer.

use dtcheck::scene::{evaluate, parse_scene, EvalOptions, NoteBound, SceneReport};

const UNTIMED: EvalOptions = EvalOptions {
    measure_cost: false,
};

fn report(source: &str) -> SceneReport {
    evaluate(&parse_scene(source).expect("a valid scene"), UNTIMED)
}

fn note(report: &SceneReport) -> &NoteBound {
    report.points[0].note.as_ref().expect("a limit")
}

fn relative(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

/// |got − want|/want with `want` a decimal string read at 256 bits.
fn relative_to(got: f64, want: &str) -> f64 {
    let want = rug::Float::with_val(256, rug::Float::parse(want).unwrap());
    let diff = rug::Float::with_val(256, got - &want).abs();
    (diff / want).to_f64()
}

/// The water droplet at H = 20 µm against python3 `decimal` at 50 digits,
/// from the decimal inputs as written:
///
/// ```text
/// python3 -c "from decimal import Decimal as D, getcontext; getcontext().prec=50
/// A=D('0.5');B=D('0.5');C=D(4);H=D('20e-6');s=D('0.07286');nu=D(2);eta=D('1.002e-3');rho=D('998.2')
/// b=A*B*C*eta*H/(s*nu); c=A*B*rho*H**3/(s*nu); print(b/2+(b*b/4+c).sqrt(), b/(2*c.sqrt()))"
/// 0.0000037707851404145162513565021947710181388860774349112
/// 0.018577375507415051839304160642506755416164302282067
/// ```
///
/// The binary64 inputs differ from the decimals by up to 2⁻⁵³ each, so
/// the comparison allows 1e-15.
#[test]
fn water_droplet_against_a_50_digit_reference() {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivation/scenes/water-droplet-3d.toml"
    ))
    .unwrap();
    let r = report(&source);
    let n = note(&r);
    assert!(
        relative_to(
            n.dt,
            "3.7707851404145162513565021947710181388860774349112e-6"
        ) < 1e-15
    );
    assert!(relative_to(n.z, "0.018577375507415051839304160642506755416164302282067") < 1e-15);
    assert_eq!(n.dt_text, "3.770785e-6");
    assert_eq!(n.regime, "capillary");
    assert_eq!(r.arithmetic.chosen, "f64");
}

/// Water with η = 1 nPa·s at H = 20 µm: Z ≈ 1.85e-8, so the viscous term
/// changes Δt by about 1.85e-8 — below a tolerance of 1e-6, above 1e-12.
fn nearly_inviscid(tolerance: &str) -> SceneReport {
    report(&format!(
        "name = \"nearly inviscid\"\ndimensions = 3\nfluid = \"water\"\neta = \"1 nPa s\"\n\
         spacing = \"20 um\"\ntolerance = {tolerance}\n"
    ))
}

/// The exact Δt at the values of [`nearly_inviscid`] as written (the
/// decimals, which `dd` and MPFR read exactly), python3 `decimal` at 60
/// digits:
///
/// ```text
/// python3 -c "from decimal import Decimal as D, getcontext; getcontext().prec=60
/// A=D('0.5');B=D('0.5');C=D(4);H=D('20e-6');s=D('0.07286');nu=D(2);eta=D('1e-9');rho=D('998.2')
/// b=A*B*C*eta*H/(s*nu); c=A*B*rho*H**3/(s*nu); print(b/2+(b*b/4+c).sqrt())"
/// 0.00000370138454597041009940118096237178883855309649377375261716443
/// ```
///
/// (At their binary64 roundings it is 3.70138454597041078487…e-6: the two
/// differ from the 17th digit on.)
const NEARLY_INVISCID_DT: &str = "3.70138454597041009940118096237178883855309649377375261716443e-6";

#[test]
fn the_viscous_term_is_negligible_at_1e_6_but_not_at_1e_12() {
    let loose = nearly_inviscid("1e-6");
    let tight = nearly_inviscid("1e-12");
    let (l, t) = (note(&loose), note(&tight));
    assert!((1.8e-8..1.9e-8).contains(&l.capillary_only.relative_difference));
    assert!(l.capillary_only.suffices && !t.capillary_only.suffices);
    assert_eq!(l.sufficient_formula, "√c");
    assert_eq!(t.sufficient_formula, "b/2 + √(b²/4 + c)");
    // The answer carries the digits its tolerance justifies.
    assert_eq!(l.dt_text, "3.701385e-6");
    assert_eq!(t.dt_text, "3.701384545970e-6");
    // f64 (error ≤ 4.4e-16) is enough for both.
    assert_eq!(loose.arithmetic.chosen, "f64");
    assert_eq!(tight.arithmetic.chosen, "f64");
}

#[test]
fn tighter_tolerances_choose_more_precise_arithmetic() {
    let exact = rug::Float::with_val(256, rug::Float::parse(NEARLY_INVISCID_DT).unwrap());
    for (tolerance, arithmetic) in [("1e-6", "f64"), ("1e-20", "dd"), ("1e-40", "mpfr:137")] {
        let r = nearly_inviscid(tolerance);
        assert_eq!(r.arithmetic.chosen, arithmetic, "tolerance {tolerance}");
        let n = note(&r);
        let got = rug::Float::with_val(256, rug::Float::parse(&n.dt_text).unwrap());
        let err = (got - &exact).abs() / &exact;
        let t: f64 = tolerance.parse().unwrap();
        // Printed to the digits the tolerance justifies: within the
        // tolerance plus half a unit of the last printed digit.
        assert!(
            err.to_f64() <= 2.0 * t,
            "{tolerance}: {} vs {NEARLY_INVISCID_DT}",
            n.dt_text
        );
    }
}

#[test]
fn one_dimension_and_no_surface_tension_have_no_limit() {
    let one_d = report("name = \"x\"\ndimensions = 1\nfluid = \"water\"\nspacing = \"1 mm\"\n");
    assert!(one_d
        .no_limit
        .as_deref()
        .unwrap()
        .starts_with("no surface-tension limit"));
    assert!(one_d.points[0].note.is_none());
    assert!(one_d.equivalent_gv.is_none());
    let no_sigma =
        report("name = \"x\"\ndimensions = 3\nfluid = \"water\"\nsigma = 0\nspacing = \"1 mm\"\n");
    assert_eq!(
        no_sigma.no_limit.as_deref(),
        Some("no surface-tension limit: σ = 0")
    );
    assert!(no_sigma.points[0].published.iter().all(|p| p.dt.is_none()));
}

#[test]
fn published_ratios_and_equivalent_constants() {
    let r = report("name = \"x\"\ndimensions = 3\nfluid = \"water\"\nspacing = \"1 mm\"\n");
    let gv = r.equivalent_gv.unwrap();
    assert_eq!((gv.c1, gv.c2), (0.125, 0.5));
    let p = &r.points[0];
    let labels: Vec<&str> = p.published.iter().map(|v| v.label).collect();
    assert_eq!(
        labels,
        [
            "Brackbill, Kothe & Zemach 1992",
            "Denner & van Wachem 2015",
            "Galusinski & Vigneaux 2008",
            "Denner, Evrard & van Wachem 2022"
        ]
    );
    // Values checked by hand in the physics module's tests (water, 1 mm).
    let brackbill = p.published[0].dt.unwrap();
    assert!(relative(brackbill, 0.001044141283411886) < 1e-14);
    let ratio = p.published[0].ratio_to_note.unwrap();
    assert!(relative(ratio, brackbill / note(&r).dt) < 1e-15);
}

#[test]
fn a_viscous_scene_says_the_viscous_bound_suffices() {
    // Glycerol at 1 µm in 3-D: Z ≈ 111, 1 − b/Δt ≈ 1/(4Z²) ≈ 2e-5.
    let r = report("name = \"x\"\ndimensions = 3\nfluid = \"glycerol\"\nspacing = \"1 um\"\ntolerance = 1e-4\n");
    let n = note(&r);
    assert_eq!(n.regime, "viscous");
    assert!(n.viscous_only.suffices && !n.capillary_only.suffices);
    assert_eq!(n.sufficient_formula, "b");
    assert!(n.viscous_only.relative_difference <= n.viscous_only.difference_bound);
}
