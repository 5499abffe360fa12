//! A user's report template cannot make `dtcheck report` run without end or
//! eat the machine's memory: a runaway render is stopped with bad input
//! (exit 2) naming the template, and nothing is written.

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// `dtcheck report` with a template directory holding `index` as
/// `index.html` (and the built-in style sheet), into `out`.
fn report_with(index: &str, dir: &Path, out: &Path) -> Output {
    let templates = dir.join("templates");
    std::fs::create_dir_all(&templates).expect("template dir");
    std::fs::write(templates.join("index.html"), index).expect("written");
    std::fs::write(
        templates.join("style.css"),
        dtcheck::report::STYLE_SHEET.as_bytes(),
    )
    .expect("written");
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .arg("report")
        .arg("--templates")
        .arg(&templates)
        .arg("--out")
        .arg(out)
        .args(["--bench-points", "512", "--mutants", "8"])
        .output()
        .expect("dtcheck runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn nested_range_loops_are_stopped_at_the_page_size_cap() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let template = "<html>{% for i in range(end=100000) %}{% for j in range(end=100000) %}\
                    {{ i }} {{ j }} and some text to make the page grow{% endfor %}{% endfor %}";
    let started = Instant::now();
    let o = report_with(template, dir.path(), &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let message = stderr(&o);
    assert!(message.contains("index.html"), "{message}");
    assert!(message.contains("stopped"), "{message}");
    assert!(message.contains("128 MiB"), "{message}");
    assert!(started.elapsed() < Duration::from_secs(120));
    assert!(!out.exists(), "a refused report wrote {}", out.display());
}

#[test]
fn a_global_that_doubles_in_a_loop_is_refused_before_rendering() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let template = "<html>\n{% set_global x = \"ab\" %}\n\
                    {% for i in range(end=64) %}{% set_global x = x ~ x %}{% endfor %}{{ x }}";
    let o = report_with(template, dir.path(), &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let message = stderr(&o);
    assert!(message.contains("index.html, line 2"), "{message}");
    assert!(message.contains("set_global"), "{message}");
    assert!(!out.exists());
}

#[test]
fn a_capturing_set_block_is_refused_with_what_to_write_instead() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let template = "<html>{% set big %}{% for i in range(end=100000) %}{% for j in \
                    range(end=100000) %}x{% endfor %}{% endfor %}{% endset %}{{ big }}";
    let o = report_with(template, dir.path(), &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("{% set NAME = … %}"), "{}", stderr(&o));
}
