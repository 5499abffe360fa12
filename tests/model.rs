//! The stability analysis of the note's schemes: the certified bounds, the
//! comparison with (1.9) in both limits, the recurrence at ±10⁻³ of the
//! bound for three fluids and every position update, a wrong scheme, and
//! the syntax of `scheme`.

use dtcheck::check::Options;
use dtcheck::model::{analyse, Conclusion, SchemeReport, StabilityReport};

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

/// The evidence point of the note's schemes.
const WATER_AT: &str = "sigma = 0.07286, rho = 998.2, eta = 1.002e-3";

fn analysed(text: &str) -> StabilityReport {
    let d = dtcheck::syntax::parse(text).unwrap_or_else(|e| panic!("parses: {e:?}"));
    analyse(&d, &Options::default()).expect("the file declares schemes")
}

fn scheme<'r>(r: &'r StabilityReport, prefix: &str) -> &'r SchemeReport {
    r.schemes
        .iter()
        .find(|s| s.name.starts_with(prefix))
        .unwrap_or_else(|| panic!("no scheme {prefix}"))
}

#[test]
fn the_three_position_updates_have_certified_bounds() {
    let r = analysed(NOTE);
    assert_eq!(r.schemes.len(), 3);
    let expected = [
        (
            "symplectic",
            "dt <= (B*C*H*eta + H*sqrt(B^2*C^2*eta^2 + 4*B*H*sigma*nu*rho))/(sigma*nu)",
        ),
        ("explicit", "dt <= B*C*H*eta/(sigma*nu)"),
        ("trapezoidal", "dt <= 2*B*C*H*eta/(sigma*nu)"),
    ];
    for (name, bound) in expected {
        let s = scheme(&r, name);
        assert!(s.certified, "{name}: {:?}", s.reason);
        assert!(s.cayley_hamilton, "{name}");
        assert_eq!(s.conclusion, Conclusion::Bounded, "{name}");
        assert_eq!(s.bound.as_deref(), Some(bound), "{name}");
        // Every step of every chain is certified (or the condition itself).
        for step in &s.steps {
            assert!(
                matches!(
                    step.verdict,
                    dtcheck::check::Verdict::Certified | dtcheck::check::Verdict::Given
                ),
                "{name}: step {} is {}",
                step.id,
                step.verdict
            );
            assert!(step.dimension.consistent, "{name}: {}", step.id);
        }
        // Exactly one condition binds; the others hold for every Δt.
        let bounds = s.conditions.iter().filter(|c| c.outcome == "bound").count();
        assert_eq!(bounds, 1, "{name}");
        assert!(s.conditions.iter().all(|c| c.certified), "{name}");
    }
}

#[test]
fn the_symplectic_chain_keeps_both_sides_of_the_square_root() {
    let r = analysed(NOTE);
    let s = scheme(&r, "symplectic");
    let roots = s
        .steps
        .iter()
        .find(|st| st.rule == "take square roots")
        .expect("a square-root step");
    assert_eq!(roots.verdict, dtcheck::check::Verdict::Certified);
    // The dropped side is a step of its own, certified by identity.
    let dropped = s
        .steps
        .iter()
        .find(|st| st.rule == "identity" && st.relation.contains("+ sqrt("))
        .expect("the dropped side as an identity");
    assert_eq!(dropped.verdict, dtcheck::check::Verdict::Certified);
}

#[test]
fn the_limits_compare_with_one_nine_exactly() {
    let r = analysed(NOTE);
    let limit = |name: &str, approach: &str| {
        scheme(&r, name)
            .comparison
            .as_ref()
            .expect("a comparison")
            .limits
            .iter()
            .find(|l| l.approach == approach)
            .cloned()
            .unwrap_or_else(|| panic!("{name}: no limit {approach}"))
    };
    let cases = [
        ("symplectic", "eta → 0", "2*sqrt(A)/A", Some("A = 4")),
        ("symplectic", "eta → ∞", "2/A", Some("A = 2")),
        ("explicit", "eta → 0", "0", None),
        ("explicit", "eta → ∞", "1/A", Some("A = 1")),
        ("trapezoidal", "eta → 0", "0", None),
        ("trapezoidal", "eta → ∞", "2/A", Some("A = 2")),
    ];
    for (name, approach, ratio, coincide) in cases {
        let l = limit(name, approach);
        assert!(l.certified, "{name} {approach}: {:?}", l.checked);
        assert_eq!(l.checked.len(), 2, "{name} {approach}");
        assert_eq!(l.ratio, ratio, "{name} {approach}");
        assert_eq!(l.coincide_when.as_deref(), coincide, "{name} {approach}");
    }
    // At A = 1/2 (the point): (1.9) is stricter than the symplectic limit
    // by 2/√A = 2√2 at η → 0 and 2/A = 4 at η → ∞.
    let l = limit("symplectic", "eta → 0");
    assert!((l.ratio_at_point.unwrap() - 8f64.sqrt()).abs() < 1e-12);
    assert_eq!(l.result_is.as_deref(), Some("stricter"));
    let l = limit("symplectic", "eta → ∞");
    assert!((l.ratio_at_point.unwrap() - 4.0).abs() < 1e-12);
    // The explicit scheme is unstable below any Δt as η → 0: (1.9) looser.
    assert_eq!(
        limit("explicit", "eta → 0").result_is.as_deref(),
        Some("looser")
    );
    // One finding per scheme says so.
    assert_eq!(r.findings.len(), 3);
    assert!(r.findings[0].message.contains("stricter by a factor 2.828"));
    assert!(r.findings[1].message.contains("admits unstable steps"));
}

#[test]
fn the_ratio_table_spans_both_regimes() {
    let r = analysed(NOTE);
    let c = scheme(&r, "symplectic").comparison.clone().unwrap();
    let first = c.table.first().unwrap();
    let last = c.table.last().unwrap();
    assert!(first.z.unwrap() < 1e-4 && last.z.unwrap() > 1e3);
    assert!((first.ratio - 8f64.sqrt()).abs() < 1e-3, "{}", first.ratio);
    assert!((last.ratio - 4.0).abs() < 1e-3, "{}", last.ratio);
}

/// The note with every scheme's `at` point replaced by `fluid`'s values.
fn note_at(fluid: &str) -> String {
    NOTE.replace(WATER_AT, fluid)
}

#[test]
fn the_recurrence_decays_below_and_grows_above_the_bound() {
    let fluids = [
        ("water", WATER_AT),
        ("glycerol", "sigma = 0.0634, rho = 1261, eta = 1.41"),
        ("mercury", "sigma = 0.4865, rho = 13546, eta = 1.55e-3"),
    ];
    for (fluid, values) in fluids {
        let text = note_at(values);
        assert!(fluid == "water" || text != NOTE);
        let r = analysed(&text);
        for s in &r.schemes {
            let e = s
                .evidence
                .as_ref()
                .unwrap_or_else(|| panic!("{fluid} {}", s.name));
            assert!(
                e.radius_is_one,
                "{fluid} {}: |ρ − 1| = {}",
                s.name, e.deviation
            );
            let below = &e.iterations[0];
            let above = &e.iterations[1];
            assert_eq!(below.factor, "1 - 1e-3");
            assert_eq!(below.behaviour, "decays", "{fluid} {}: {below:?}", s.name);
            assert_eq!(above.factor, "1 + 1e-3");
            assert_eq!(above.behaviour, "grows", "{fluid} {}: {above:?}", s.name);
            let growth = |g: &str| g.parse::<f64>().unwrap();
            assert!(growth(&below.growth) < 1e-6 && growth(&above.growth) > 1e6);
        }
    }
}

#[test]
fn a_flipped_sign_in_the_update_gives_another_certified_result() {
    // Surface tension pushing the particle away: no Δt > 0 is stable.
    let wrong = NOTE.replace(
        "(V1 - V)/dt = -sigma*kappa/(rho*B*H)",
        "(V1 - V)/dt = sigma*kappa/(rho*B*H)",
    );
    assert_ne!(wrong, NOTE);
    let r = analysed(&wrong);
    for s in &r.schemes {
        assert!(s.certified, "{}: {:?}", s.name, s.reason);
        assert_eq!(s.conclusion, Conclusion::UnstableForAll, "{}", s.name);
        assert!(s.comparison.is_none());
    }
    // Without surface tension nothing drives the particle: every position
    // update is stable for every Δt (eigenvalues 1 and 1/(1 + Δt·ηC/(ρH²))).
    let free = NOTE.replace(
        "(V1 - V)/dt = -sigma*kappa/(rho*B*H)",
        "(V1 - V)/dt = 0*kappa",
    );
    assert_ne!(free, NOTE);
    let r = analysed(&free);
    for s in &r.schemes {
        assert!(s.certified, "{}: {:?}", s.name, s.reason);
        assert_eq!(s.conclusion, Conclusion::StableForAll, "{}", s.name);
    }
}

#[test]
fn ftcs_diffusion_is_stable_for_r_up_to_one_half() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivation/examples/ftcs-diffusion-scheme.deriv"
    ))
    .expect("the example exists");
    let r = analysed(&text);
    let s = &r.schemes[0];
    assert!(s.certified, "{:?}", s.reason);
    assert_eq!(s.conclusion, Conclusion::Bounded);
    assert_eq!(s.bound.as_deref(), Some("r <= 1/2"));
    let e = s.evidence.as_ref().expect("evidence");
    assert!(e.radius_is_one);
    assert_eq!(e.iterations[0].behaviour, "decays");
    assert_eq!(e.iterations[1].behaviour, "grows");
}

#[test]
fn scheme_mutants_are_caught_and_no_certificate_is_wrong() {
    let d = dtcheck::syntax::parse(NOTE).expect("parses");
    let r = dtcheck::mutate::scheme::mutate_schemes(&d).expect("schemes");
    assert!(r.mutants >= 200, "{}", r.mutants);
    assert_eq!(r.wrong_certificates, 0, "{:#?}", r.survivors);
    assert_eq!(r.missed, 0, "{:#?}", r.survivors);
    assert!(r.score >= 0.98, "{}", r.score);
    // What survives is confirmed: B and C swapped where the bound is
    // symmetric in them, and a trapezoid whose new eigenvalue 1 keeps the
    // other root's limit.
    assert!(
        r.survivors.iter().all(|s| s.class == "same limit"),
        "{:#?}",
        r.survivors
    );
    // The sign flip of the issue is among the caught ones: it is analysed
    // as unstable for every Δt (see the test above), not as the original.
    assert!(r.caught > 250);
}

#[test]
fn ftcs_scheme_mutants_are_scored_by_mutate() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivation/examples/ftcs-diffusion-scheme.deriv"
    ))
    .unwrap();
    let d = dtcheck::syntax::parse(&text).unwrap();
    let report = dtcheck::mutate::mutate(&d, &dtcheck::mutate::MutateOptions::default());
    let s = report
        .schemes
        .as_ref()
        .expect("the scheme's mutants are in the report");
    assert!(s.mutants >= 20);
    assert_eq!(s.wrong_certificates, 0);
    assert!(report.passed());
}

/// The note's symbols with one scheme appended.
fn with_scheme(scheme: &str) -> Result<dtcheck::syntax::ast::Derivation, Vec<String>> {
    let base = NOTE.split("\nscheme ").next().unwrap();
    dtcheck::syntax::parse(&format!("{base}\n{scheme}\n")).map_err(|ds| {
        ds.iter()
            .map(|d| format!("{}: {}", d.code, d.message))
            .collect()
    })
}

#[test]
fn scheme_statements_are_read_and_their_names_checked() {
    let d = with_scheme(
        "scheme \"s\" bound dt\n    state D -> D1, V -> V1\n    update (V1 - V)/dt = -sigma*kappa/(rho*B*H) with 1.1\n    update D1 = D + dt*V1\n    at A = 0.5, eta = -0",
    )
    .expect("parses");
    let s = &d.schemes[0];
    assert_eq!(s.state.len(), 2);
    assert_eq!(s.updates[0].with[0].value, "1.1");
    assert_eq!(s.at.len(), 2);
    let errors = |text: &str| with_scheme(text).expect_err("refused");
    let e = errors("scheme \"s\" bound dt\n    state D -> D1\n    update D1 = D + dt*W");
    assert!(e.iter().any(|m| m.contains("unknown symbol `W`")), "{e:?}");
    let e = errors("scheme \"s\" bound dt\n    state D -> V\n    update V = D");
    assert!(
        e.iter().any(|m| m.starts_with("scheme-name-is-symbol")),
        "{e:?}"
    );
    let e = errors("scheme \"s\" bound dt\n    state D -> D1, V -> V1\n    update D1 = D");
    assert!(e.iter().any(|m| m.starts_with("scheme-arity")), "{e:?}");
    let e = errors("scheme \"s\" bound dt\n    state D -> D1\n    update D1 = D with 9.9");
    assert!(e.iter().any(|m| m.contains("no step `9.9`")), "{e:?}");
    let e = errors("scheme \"s\" bound dt\n    state D D1\n    update D1 = D");
    assert!(e.iter().any(|m| m.contains("`->`")), "{e:?}");
}

#[test]
fn a_nonlinear_update_is_refused_with_the_reason() {
    let d = with_scheme("scheme \"s\" bound dt\n    state D -> D1\n    update D1 = D + dt*D^2/H")
        .expect("parses");
    let r = analyse(&d, &Options::default()).unwrap();
    let s = &r.schemes[0];
    assert!(!s.certified);
    assert_eq!(s.conclusion, Conclusion::Unproved);
    assert!(
        s.reason.as_deref().unwrap().contains("not linear"),
        "{:?}",
        s.reason
    );
}
