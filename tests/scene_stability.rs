//! Scenes choose the scheme: `position_update` names how the position is
//! advanced, the scene reports that scheme's exact stability limit beside
//! the note's Δt, and `safety` sets the recommended step, run as a built
//! binary on scene files.

use std::process::{Command, Output};

fn scene(toml: &str) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, toml).unwrap();
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["scene", "--format", "json"])
        .arg(&path)
        .output()
        .expect("the binary runs")
}

fn points(toml: &str) -> Vec<serde_json::Value> {
    let out = scene(toml);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    json["scenes"][0]["points"].as_array().unwrap().clone()
}

const INVISCID: &str = r#"
name = "inviscid"
dimensions = 3
sigma = "72.86 mN/m"
rho = "998.2 kg/m^3"
eta = 0
spacing = { from = "1 um", to = "1 mm", count = 4 }
"#;

const GLYCEROL: &str = r#"
name = "glycerol, small spacings"
dimensions = 3
fluid = "glycerol"
spacing = { from = "1 um", to = "10 um", count = 3 }
"#;

#[test]
fn the_default_scheme_is_the_notes_reading_with_its_closed_form_limit() {
    // Without viscosity symplectic Euler is stable up to Δt = 2/ω with
    // ω² = σν/(ρBH³): the closed form, against the certified bound
    // evaluated at the scene.
    let (sigma, rho, nu, b, a): (f64, f64, f64, f64, f64) = (0.07286, 998.2, 2.0, 0.5, 0.5);
    for p in points(INVISCID) {
        let h = p["h"].as_f64().unwrap();
        let st = &p["stability"];
        assert!(st["scheme"]
            .as_str()
            .unwrap()
            .starts_with("symplectic Euler"));
        let stable = st["dt_stable"].as_f64().unwrap();
        let closed = 2.0 * (rho * b * h.powi(3) / (sigma * nu)).sqrt();
        assert!(
            ((stable - closed) / closed).abs() < 1e-12,
            "{stable} vs {closed}"
        );
        // (1.9) is √A/2 of it, so it sets the recommended step.
        let ratio = st["note_over_stable"].as_f64().unwrap();
        assert!((ratio - a.sqrt() / 2.0).abs() < 1e-12, "{ratio}");
        assert_eq!(st["limited_by"], "(1.9)");
        assert_eq!(st["recommended"], p["note"]["dt"]);
    }
}

#[test]
fn a_viscous_scene_approaches_the_viscous_limit_ratio() {
    // As η → ∞ the note's Δt is A/2 of the symplectic limit.
    for p in points(GLYCEROL) {
        let ratio = p["stability"]["note_over_stable"].as_f64().unwrap();
        assert!((ratio - 0.25).abs() < 1e-3, "{ratio}");
    }
}

#[test]
fn explicit_euler_can_be_stricter_than_the_note_and_sets_the_step() {
    let water = r#"
name = "water, explicit Euler"
dimensions = 3
fluid = "water"
spacing = "20 um"
position_update = "explicit"
safety = 0.8
"#;
    let p = &points(water)[0];
    let st = &p["stability"];
    assert!(st["scheme"].as_str().unwrap().starts_with("explicit Euler"));
    let stable = st["dt_stable"].as_f64().unwrap();
    let note = p["note"]["dt"].as_f64().unwrap();
    assert!(
        note > 10.0 * stable,
        "(1.9) {note} against the stable {stable}"
    );
    assert_eq!(st["limited_by"], "stability");
    let recommended = st["recommended"].as_f64().unwrap();
    assert!((recommended - 0.8 * stable).abs() <= 1e-15 * stable);
}

#[test]
fn explicit_euler_without_viscosity_has_no_stable_step_and_says_so() {
    let toml = format!("{INVISCID}position_update = \"explicit\"\n");
    for p in points(&toml) {
        let st = &p["stability"];
        assert!(
            st["dt_stable"].is_null() && st["recommended"].is_null(),
            "{st}"
        );
        assert_eq!(st["limited_by"], "unstable");
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, &toml).unwrap();
    let text = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .arg("scene")
        .arg(&path)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("unstable for every Δt > 0"), "{text}");
}

#[test]
fn bad_choices_are_errors_with_their_place_and_a_hint() {
    for (line, message) in [
        (
            "position_update = \"leapfrog\"",
            "unknown `position_update`",
        ),
        ("safety = 1.5", "must lie in (0, 1]"),
        ("safety = 0", "must be greater than zero"),
    ] {
        let out = scene(&format!("{INVISCID}{line}\n"));
        assert_eq!(out.status.code(), Some(2), "{line}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains(message), "{line}: {e}");
        assert!(e.contains(":8:"), "{line}: the error names its line: {e}");
    }
}
