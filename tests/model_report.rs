//! What the report and `verify` say about the note's schemes beyond the
//! analysis itself: the accuracy requirement (1.6) against the stability
//! limit in one sentence, the sampled spectral radius and bound ratios the
//! stability figures draw, and the report's "Stability of the scheme"
//! section, only for a derivation that declares schemes.

use dtcheck::check::Options;
use dtcheck::model::{analyse, StabilityReport};
use dtcheck::report::stability::{figures, radius_curves, ratio_curves};
use std::process::Command;

const NOTE: &str = include_str!("../derivation/surface-tension.deriv");

fn analysed(text: &str) -> StabilityReport {
    let d = dtcheck::syntax::parse(text).unwrap_or_else(|e| panic!("parses: {e:?}"));
    analyse(&d, &Options::default()).expect("the file declares schemes")
}

#[test]
fn the_accuracy_sentence_inverts_the_certified_limit_ratios() {
    let r = analysed(NOTE);
    let sentence = r.accuracy.as_deref().expect("a sentence");
    // (1.9)/(symplectic limit) → √A/2 as η → 0 and A/2 as η → ∞: the
    // inverses of the certified 2/√A and 2/A, at A = 1/2 0.354 and 0.250.
    let first = &r.schemes[0].comparison.as_ref().expect("compared").limits;
    assert_eq!(first[0].ratio, "2*sqrt(A)/A");
    assert_eq!(first[0].result_over_scheme.as_deref(), Some("1/2*sqrt(A)"));
    assert_eq!(first[1].result_over_scheme.as_deref(), Some("1/2*A"));
    assert!(
        sentence.starts_with(
            "With the accuracy requirement (1.6), abs(V) < A*abs(D)/dt, (1.9) is 1/2*sqrt(A) times"
        ),
        "{sentence}"
    );
    assert!(
        sentence.contains("as eta → 0 and 1/2*A times it as eta → ∞"),
        "{sentence}"
    );
    assert!(
        sentence.contains("(0.354 and 0.250 at the scheme's point)"),
        "{sentence}"
    );
    assert!(
        sentence.contains("coincide only at A = 4 (eta → 0) and A = 2 (eta → ∞)"),
        "{sentence}"
    );
}

#[test]
fn the_accuracy_sentence_follows_a_changed_scheme() {
    // With the explicit update first, the capillary limit has no finite
    // ratio: (1.9) is above it without bound.
    let explicit_first = NOTE.replace("        D1 = D + dt*V1\n", "        D1 = D + dt*V\n");
    let r = analysed(&explicit_first);
    let sentence = r.accuracy.as_deref().expect("a sentence");
    assert!(
        sentence.contains("above the certified stability limit of scheme"),
        "{sentence}"
    );
    assert!(
        sentence.contains("by a factor without bound as eta → 0"),
        "{sentence}"
    );
    assert!(sentence.contains("and A times it as eta → ∞"), "{sentence}");
}

#[test]
fn the_spectral_radius_is_one_at_each_fluids_bound_and_above_beyond() {
    let r = analysed(NOTE);
    let sampler = r.schemes[0].sampler.as_ref().expect("a bounded scheme");
    for fluid in ["water", "glycerol", "mercury"] {
        let f = dtcheck::physics::fluid(fluid).expect("known");
        let at = [("sigma", f.sigma), ("rho", f.rho), ("eta", f.eta)];
        let s = sampler.sample(&at).expect("defined");
        let radius = |factor: f64| sampler.spectral_radius(&at, factor * s.bound).expect("ρ");
        assert!((radius(1.0) - 1.0).abs() < 1e-9, "{fluid}: {}", radius(1.0));
        assert!(radius(0.99) <= 1.0 + 1e-12, "{fluid}: {}", radius(0.99));
        assert!(radius(1.01) > 1.0, "{fluid}: {}", radius(1.01));
    }
}

#[test]
fn the_figures_draw_the_sampled_bounds() {
    let r = analysed(NOTE);
    let (scheme, curves) = radius_curves(&r).expect("curves");
    assert!(scheme.starts_with("symplectic Euler"), "{scheme}");
    let labels: Vec<&str> = curves.iter().map(|c| c.label.as_str()).collect();
    assert_eq!(labels, ["water", "glycerol", "mercury"]);
    // Water at H = 1 mm is capillary: the margin is close to 2/√A = 2.83;
    // glycerol is viscous: close to 2/A = 4.
    assert!((curves[0].bound_ratio - 2.0 * 2f64.sqrt()).abs() < 0.01);
    assert!(
        (curves[1].bound_ratio - 4.0).abs() < 0.1,
        "{}",
        curves[1].bound_ratio
    );
    for c in &curves {
        // Every drawn point below the bound has ρ ≤ 1, every one beyond > 1.
        for &(x, rho) in &c.points {
            if x < c.bound_ratio * 0.999 {
                assert!(rho <= 1.0 + 1e-12, "{}: ρ({x}) = {rho}", c.label);
            } else if x > c.bound_ratio * 1.001 {
                assert!(rho > 1.0, "{}: ρ({x}) = {rho}", c.label);
            }
        }
    }
    let ratios = ratio_curves(&r);
    assert_eq!(ratios.len(), 3);
    let ends = |k: usize| {
        let p = &ratios[k].points;
        (p.first().expect("points").1, p.last().expect("points").1)
    };
    // The limits of the exact ratios at A = 1/2: 2/√A and 2/A; 0 and 1/A;
    // 0 and 2/A.
    let (small, large) = ends(0);
    assert!((small - 2.0 * 2f64.sqrt()).abs() < 1e-3 && (large - 4.0).abs() < 1e-3);
    let (small, large) = ends(1);
    assert!(
        small < 1e-6 && (large - 2.0).abs() < 1e-3,
        "{small} {large}"
    );
    let (small, large) = ends(2);
    assert!(
        small < 1e-6 && (large - 4.0).abs() < 1e-3,
        "{small} {large}"
    );
    let ids: Vec<String> = figures(&r).into_iter().map(|(id, _)| id).collect();
    assert_eq!(ids, ["stability-spectral-radius", "stability-ratio-vs-z"]);
}

fn report(out: &std::path::Path, extra: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["report", "--out"])
        .arg(out)
        .args(["--bench-points", "512", "--mutants", "8"])
        .args(extra)
        .output()
        .expect("the binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out.join("index.html")).expect("index.html")
}

#[test]
fn the_report_has_a_stability_section_only_for_schemes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("note");
    let html = report(&out, &[]);
    let section = html
        .split("id=\"stability-section\"")
        .nth(1)
        .expect("the section")
        .split("</section>")
        .next()
        .expect("its end");
    // After the findings, before the limits.
    let at = |s: &str| html.find(s).expect(s);
    assert!(
        at("id=\"findings\"") < at("id=\"stability\"")
            && at("id=\"stability\"") < at("id=\"limits\"")
    );
    for id in ["stability-spectral-radius", "stability-ratio-vs-z"] {
        assert!(
            section.contains(&format!("src=\"figures/{id}.svg\"")),
            "{id}"
        );
        for ext in ["svg", "png"] {
            let f = out.join("figures").join(format!("{id}.{ext}"));
            assert!(
                std::fs::metadata(&f).expect("written").len() > 1000,
                "{f:?}"
            );
        }
    }
    assert!(section.contains("With the accuracy requirement"));
    assert!(section.contains("symplectic Euler, D+ = D + dt·V+"));
    assert!(section.contains("<math"), "formulas are MathML");
    let plain = dir.path().join("plain");
    let html = report(
        &plain,
        &[
            "--derivation",
            "derivation/examples/quadratic-formula.deriv",
        ],
    );
    assert!(!html.contains("id=\"stability-section\""));
    assert!(!plain.join("figures/stability-ratio-vs-z.svg").exists());
}
