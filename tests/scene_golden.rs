//! Golden tests of `dtcheck scene`: the example scenes under
//! `derivation/scenes/` rendered as text (timings off) and the water scene
//! as JSON (timings measured, then redacted); every error fixture under
//! `tests/fixtures/scenes/` rendered with its file:line:column and hint.

mod common;

use dtcheck::scene::{evaluate, parse_scene, render_errors, render_text, EvalOptions, SceneReport};

const UNTIMED: EvalOptions = EvalOptions {
    measure_cost: false,
};

fn read(path: &str) -> String {
    let path = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn example(name: &str, options: EvalOptions) -> SceneReport {
    let source = read(&format!("derivation/scenes/{name}.toml"));
    let scene = parse_scene(&source).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    evaluate(&scene, options)
}

macro_rules! golden_scene {
    ($($test:ident => $file:literal),* $(,)?) => {
        $(
            #[test]
            fn $test() {
                insta::assert_snapshot!(render_text(&[example($file, UNTIMED)]));
            }
        )*
        const EXAMPLES: &[&str] = &[$($file),*];
    };
}

golden_scene! {
    water_droplet_3d => "water-droplet-3d",
    glycerol_film_3d => "glycerol-film-3d",
    mercury_2d => "mercury-2d",
    liquid_steel_3d => "liquid-steel-3d",
    water_1d => "water-1d",
    inviscid_3d => "inviscid-3d",
}

#[test]
fn every_example_scene_has_a_golden_test() {
    let names = common::file_stems("derivation/scenes", ".toml");
    let mut listed: Vec<String> = EXAMPLES.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(names, listed);
    // And the compiled-in copies the report uses are the same files.
    let mut built_in: Vec<String> = dtcheck::scene::EXAMPLES
        .iter()
        .map(|(file, _)| file.trim_end_matches(".toml").to_string())
        .collect();
    built_in.sort();
    assert_eq!(names, built_in);
}

/// Replaces every measured time by a marker, leaving the rest intact.
fn redact_timings(value: &mut serde_json::Value) -> usize {
    match value {
        serde_json::Value::Object(map) => {
            let mut n = 0;
            for (key, v) in map.iter_mut() {
                if key == "ns_per_eval" {
                    assert!(
                        v.as_f64().is_some_and(|ns| ns > 0.0),
                        "a measured time: {v}"
                    );
                    *v = serde_json::json!("[ns]");
                    n += 1;
                } else {
                    n += redact_timings(v);
                }
            }
            n
        }
        serde_json::Value::Array(items) => items.iter_mut().map(redact_timings).sum(),
        _ => 0,
    }
}

#[test]
fn water_droplet_json_with_timings_redacted() {
    let report = example("water-droplet-3d", EvalOptions::default());
    let mut json = serde_json::to_value(&report).unwrap();
    assert_eq!(redact_timings(&mut json), 4, "every candidate is timed");
    insta::assert_json_snapshot!(json);
}

#[test]
fn timings_appear_in_text_only_when_measured() {
    let timed = render_text(&[example("water-droplet-3d", EvalOptions::default())]);
    assert!(timed.contains("ns/eval"));
    let untimed = render_text(&[example("water-droplet-3d", UNTIMED)]);
    assert!(!untimed.contains("ns/eval"));
}

fn rendered_error(name: &str) -> String {
    let source = read(&format!("tests/fixtures/scenes/{name}.toml"));
    match parse_scene(&source) {
        Ok(_) => panic!("{name}.toml was accepted"),
        Err(errors) => render_errors(&format!("{name}.toml"), &source, &errors),
    }
}

macro_rules! golden_error {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                insta::assert_snapshot!(rendered_error(stringify!($name)));
            }
        )*
        const FIXTURES: &[&str] = &[$(stringify!($name)),*];
    };
}

mod errors {
    use super::*;

    golden_error! {
        unknown_key,
        unknown_key_in_range,
        missing_key,
        wrong_dimension,
        missing_value,
        negative_value,
        zero_spacing,
        nan_value,
        infinite_value,
        unknown_fluid,
        unknown_fluid_far,
        unknown_unit,
        malformed_unit,
        no_number,
        bad_dimensions,
        bad_count,
        single_point_range,
        bad_tolerance,
        dimensionful_constant,
        toml_syntax,
        wrong_type,
        several_errors,
    }

    #[test]
    fn every_fixture_has_a_test() {
        let names = common::file_stems("tests/fixtures/scenes", ".toml");
        let mut listed: Vec<String> = FIXTURES.iter().map(|s| s.to_string()).collect();
        listed.sort();
        assert_eq!(names, listed);
    }
}
