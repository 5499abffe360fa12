//! `dtcheck scene` end to end: exit codes, several files, JSON.

use std::process::Command;

fn dtcheck(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn several_scenes_as_one_json_document() {
    let (code, stdout, stderr) = dtcheck(&[
        "scene",
        "--format",
        "json",
        "derivation/scenes/water-droplet-3d.toml",
        "derivation/scenes/water-1d.toml",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let scenes = json["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 2);
    assert_eq!(scenes[0]["arithmetic"]["chosen"], "f64");
    assert!(scenes[0]["arithmetic"]["candidates"][0]["ns_per_eval"]
        .as_f64()
        .is_some());
    assert!(scenes[1]["no_limit"]
        .as_str()
        .unwrap()
        .contains("no surface-tension limit"));
}

#[test]
fn text_for_people() {
    let (code, stdout, _) = dtcheck(&[
        "scene",
        "--no-timing",
        "derivation/scenes/glycerol-film-3d.toml",
    ]);
    assert_eq!(code, 0);
    assert!(stdout.contains("Scene: Glycerol film, 3-D"));
    assert!(!stdout.contains("ns/eval"));
}

#[test]
fn a_bad_file_exits_2_with_file_line_column_and_nothing_on_stdout() {
    let (code, stdout, stderr) = dtcheck(&[
        "scene",
        "derivation/scenes/water-droplet-3d.toml",
        "tests/fixtures/scenes/wrong_dimension.toml",
    ]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("tests/fixtures/scenes/wrong_dimension.toml:4:9: `sigma` has dimension")
    );
    assert!(stderr.contains("hint:"));
}

#[test]
fn a_missing_file_exits_1() {
    let (code, _, stderr) = dtcheck(&["scene", "no/such/scene.toml"]);
    assert_eq!(code, 1, "{stderr}");
}

#[test]
fn no_file_is_a_usage_error() {
    assert_eq!(dtcheck(&["scene"]).0, 2);
}

#[test]
fn a_non_utf8_scene_is_refused_with_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("latin1.toml");
    // `é` in Latin-1 on line 3, after the 12 characters `fluid = "caf`.
    std::fs::write(
        &path,
        b"name = \"x\"\ndimensions = 3\nfluid = \"caf\xe9\"\nspacing = \"20 um\"\n",
    )
    .unwrap();
    let file = path.to_str().unwrap();
    let located = format!("{file}:3:13: the file is not UTF-8 text (byte 0xe9");
    let (code, stdout, stderr) = dtcheck(&["scene", file]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty());
    assert!(stderr.contains(&located), "{stderr}");
    // The report reads scenes the same way, before it writes anything.
    let out = dir.path().join("report");
    let (code, _, stderr) = dtcheck(&["report", "--scene", file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains(&located), "{stderr}");
    assert!(!out.exists());
}
