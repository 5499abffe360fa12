//! The derivations in `derivation/examples/`, run as a user runs them: each
//! right derivation verifies (exit 0); each wrong one (`wrong` in its name)
//! is refuted, exit 1 with a counterexample; each of the derivations
//! written for the new moves has its wrong twin `NAME-wrong.deriv`.

mod common;

use serde_json::Value;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");
const DIR: &str = "derivation/examples";

/// The derivations written for the moves, each with a wrong twin.
const WITH_TWINS: [&str; 9] = [
    "explicit-viscous-limit",
    "cfl-advection",
    "weaker-bound-corollary",
    "capillary-time-step",
    "ftcs-diffusion",
    "earth-mass",
    "kepler-two-bodies",
    "muon-time-dilation",
    "geostationary-orbit",
];

fn verify_json(stem: &str) -> (Option<i32>, Value) {
    let path = format!("{}/{DIR}/{stem}.deriv", env!("CARGO_MANIFEST_DIR"));
    let out = Command::new(BIN)
        .args(["verify", &path, "--format", "json"])
        .output()
        .expect("the binary runs");
    let json = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{stem}: stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code(), json)
}

fn verdicts(json: &Value) -> Vec<(String, String)> {
    json["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .map(|s| {
            (
                s["id"].as_str().unwrap_or_default().to_string(),
                s["verdict"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect()
}

#[test]
fn every_example_verifies_and_every_wrong_one_is_refuted_with_a_counterexample() {
    let stems = common::file_stems(DIR, ".deriv");
    assert!(stems.len() >= 17, "{stems:?}");
    for stem in stems {
        let (code, json) = verify_json(&stem);
        let steps = json["steps"].as_array().expect("steps");
        if stem.contains("wrong") {
            assert_eq!(code, Some(1), "{stem}");
            let refuted: Vec<&Value> = steps.iter().filter(|s| s["verdict"] == "refuted").collect();
            assert!(!refuted.is_empty(), "{stem}: {:?}", verdicts(&json));
            for s in refuted {
                let point = &s["counterexample"];
                assert!(
                    point["values"].as_array().is_some_and(|v| !v.is_empty()),
                    "{stem} {}: no counterexample",
                    s["id"]
                );
            }
        } else {
            assert_eq!(code, Some(0), "{stem}: {:?}", verdicts(&json));
            assert!(
                steps
                    .iter()
                    .all(|s| s["verdict"] == "certified" || s["verdict"] == "given"),
                "{stem}"
            );
        }
        // No example, right or wrong, makes the layers disagree.
        let findings = json["findings"].as_array().expect("findings");
        assert!(
            findings.iter().all(|f| f["kind"] != "internal"),
            "{stem}: {findings:?}"
        );
    }
}

#[test]
fn each_derivation_of_the_moves_has_a_wrong_twin_refuted_where_it_differs() {
    for stem in WITH_TWINS {
        let (right_code, right) = verify_json(stem);
        let (wrong_code, wrong) = verify_json(&format!("{stem}-wrong"));
        assert_eq!((right_code, wrong_code), (Some(0), Some(1)), "{stem}");
        let right = verdicts(&right);
        let wrong = verdicts(&wrong);
        // The first refuted step of the twin is certified, or absent, in
        // the right file: the twin is wrong exactly there.
        let (id, _) = wrong
            .iter()
            .find(|(_, v)| v == "refuted")
            .expect("a refuted step");
        assert!(
            right
                .iter()
                .all(|(i, v)| i != id || v == "certified" || v == "given"),
            "{stem}: {id}"
        );
    }
}

#[test]
fn each_derivation_of_the_moves_uses_a_new_move() {
    let new_rules = [
        "split abs",
        "square both sides",
        "raise to power",
        "take square roots",
        "transitivity",
        "weaken",
        "instance",
        "evaluate",
        "combine roots",
        "substitute m_1 + m_2",
    ];
    for stem in WITH_TWINS {
        let (_, json) = verify_json(stem);
        let rules: Vec<&str> = json["steps"]
            .as_array()
            .expect("steps")
            .iter()
            .filter_map(|s| s["rule"].as_str())
            .collect();
        assert!(
            rules
                .iter()
                .any(|r| new_rules.iter().any(|n| r.starts_with(n))),
            "{stem}: {rules:?}"
        );
    }
}

#[test]
fn the_derivations_of_issue_16_use_its_moves() {
    let uses = |stem: &str, rule: &str| {
        let (_, json) = verify_json(stem);
        json["steps"].as_array().expect("steps").iter().any(|s| {
            s["rule"].as_str().is_some_and(|r| r.starts_with(rule)) && s["verdict"] == "certified"
        })
    };
    assert!(uses("earth-mass", "instance with d → R"));
    assert!(uses("earth-mass", "evaluate within"));
    assert!(uses("kepler-two-bodies", "instance with m → m_1, s → r_1"));
    assert!(uses("kepler-two-bodies", "substitute m_1 + m_2"));
    assert!(uses("kepler-two-bodies", "combine roots"));
    assert!(uses("muon-time-dilation", "evaluate within"));
    assert!(uses("muon-time-dilation", "transitivity"));
    assert!(uses("geostationary-orbit", "instance with d → r"));
    assert!(uses("geostationary-orbit", "raise to power 1/3"));
    assert!(uses("geostationary-orbit", "evaluate within"));
}
