//! Scenes for derivations other than the note: a scene file names its
//! derivation, binds the result's symbols to a fluid (by their declared
//! dimensions) and to values with units or a range, and gets each point's
//! result, the distance of each declared limit (the simpler models) and the
//! cheapest arithmetic that meets the tolerance.

use std::process::Command;

fn dtcheck(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = dtcheck(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("json")
}

#[test]
fn a_galusinski_vigneaux_scene_binds_the_fluid_and_finds_the_viscous_regime() {
    let v = json(&[
        "scene",
        "derivation/scenes/derivations/glycerol-galusinski-vigneaux.toml",
        "--format",
        "json",
    ]);
    let scene = &v["scenes"][0];
    assert_eq!(scene["result"], "rhs of g.4");
    let bound: Vec<(&str, &str)> = scene["bindings"]
        .as_array()
        .expect("bindings")
        .iter()
        .map(|b| (b["symbol"].as_str().unwrap(), b["source"].as_str().unwrap()))
        .collect();
    assert!(bound.contains(&("mu", "fluid glycerol (η)")), "{bound:?}");
    assert!(
        bound.contains(&("sigma", "fluid glycerol (σ)")),
        "{bound:?}"
    );
    let points = scene["points"].as_array().expect("points");
    assert_eq!(points.len(), 9);
    // Glycerol is viscous at these spacings: the viscous limit is the
    // simpler model, the capillary one is far off.
    for p in points {
        assert_eq!(p["simpler_model_meeting_tolerance"], "viscous limit", "{p}");
        assert_eq!(p["arithmetic"], "f64");
    }
    // At h = 1 mm: Δt = c₂μh/(2σ) + √((c₂μh/(2σ))² + c₁ρh³/σ) ≈ 0.2224 s.
    let dt = points[6]["result"]["Ok"].as_f64().expect("a value");
    assert!((dt - 0.222_398_370_663_338_8).abs() < 1e-15, "{dt}");
}

#[test]
fn the_viscous_limit_takes_the_kinematic_viscosity_from_the_fluid() {
    let v = json(&[
        "scene",
        "derivation/scenes/derivations/water-explicit-viscous.toml",
        "--format",
        "json",
    ]);
    let scene = &v["scenes"][0];
    let nu = scene["bindings"]
        .as_array()
        .expect("bindings")
        .iter()
        .find(|b| b["symbol"] == "nu_k")
        .expect("nu_k bound");
    assert_eq!(nu["source"], "fluid water (ν_k = η/ρ)");
    // Δt = 2H²/(C ν_k) at H = 1 mm, C = 4, ν_k = 1.002e-3/998.2.
    let last = &scene["points"][6];
    let want = 2.0 * 1e-6 / (4.0 * (1.002e-3 / 998.2));
    let dt = last["result"]["Ok"].as_f64().expect("a value");
    assert!((dt / want - 1.0).abs() < 1e-15, "{dt} vs {want}");
}

#[test]
fn a_tolerance_below_binary64_asks_for_a_measured_interval() {
    let dir = std::env::temp_dir().join(format!("dtcheck-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("tight.toml");
    let deriv = format!(
        "{}/derivation/examples/capillary-time-step.deriv",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::write(
        &file,
        format!(
            "name = \"tight\"\nderivation = \"{deriv}\"\nfluid = \"water\"\ntolerance = 1e-30\n\
             [values]\nrho_bar = \"500 kg/m^3\"\nH = \"20 um\"\n"
        ),
    )
    .expect("written");
    let v = json(&["scene", file.to_str().unwrap(), "--format", "json"]);
    let arith = v["scenes"][0]["points"][0]["arithmetic"]
        .as_str()
        .expect("an arithmetic");
    assert!(arith.starts_with("interval:"), "{arith}");
}

#[test]
fn a_value_with_the_wrong_dimension_or_an_unbound_symbol_is_refused() {
    let dir = std::env::temp_dir().join(format!("dtcheck-scene-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let deriv = format!(
        "{}/derivation/examples/capillary-time-step.deriv",
        env!("CARGO_MANIFEST_DIR")
    );
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        format!("name = \"bad\"\nderivation = \"{deriv}\"\n[values]\nrho_bar = \"1 Pa\"\n"),
    )
    .expect("written");
    let o = dtcheck(&["scene", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("wrong dimension"), "{err}");
    assert!(err.contains("`H` has no value"), "{err}");
}
