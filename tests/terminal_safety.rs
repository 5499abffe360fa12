//! Text from files and from the command line reaches the terminal only with
//! its control characters replaced: an escape sequence in a derivation, a
//! scene, a file name or a CSV cell is shown, never obeyed.

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");
const ESC: char = '\u{1b}';

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("dtcheck runs")
}

fn assert_no_escape(o: &Output, what: &str) {
    for (stream, bytes) in [("stdout", &o.stdout), ("stderr", &o.stderr)] {
        let text = String::from_utf8_lossy(bytes);
        assert!(
            !text.contains(ESC),
            "{what}: raw escape on {stream}: {text:?}"
        );
    }
}

#[test]
fn a_derivation_with_an_escape_sequence_is_refused_and_shown_safely() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = dir.path().join("evil.deriv");
    std::fs::write(
        &file,
        "title \"\u{1b}]0;owned\u{7}\u{1b}[31mred\"\nsymbol x \"x\" sign positive dim 1\n\
         step 1 \"a\" x = x given\n",
    )
    .expect("write");
    let o = run(&["verify", file.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert_no_escape(&o, "verify");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("control-character"), "{err}");
    assert!(err.contains("?]0;owned??[31mred"), "{err}");
}

#[test]
fn a_scene_name_with_an_escape_is_printed_safely() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = dir.path().join("evil.toml");
    std::fs::write(
        &file,
        "name = \"evil \\u001b[31mred\"\ndimensions = 3\nfluid = \"water\"\nspacing = \"20 um\"\n",
    )
    .expect("write");
    let o = run(&["scene", "--no-timing", file.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_no_escape(&o, "scene");
    assert!(String::from_utf8_lossy(&o.stdout).contains("Scene: evil ?[31mred"));
}

#[test]
fn file_names_and_csv_cells_in_messages_are_printed_safely() {
    let o = run(&["verify", "no-such-\u{1b}[31m.deriv"]);
    assert_eq!(o.status.code(), Some(2));
    assert_no_escape(&o, "file name");
    let dir = tempfile::tempdir().expect("a temporary directory");
    let csv = dir.path().join("in.csv");
    std::fs::write(
        &csv,
        "A,B,C,H,sigma,nu,eta,rho\n0.5,0.5,4,\u{1b}[31m,0.07,2,1e-3,998\n",
    )
    .expect("write");
    let o = run(&["eval", "--input", csv.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert_no_escape(&o, "csv cell");
}
