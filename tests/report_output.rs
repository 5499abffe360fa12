//! Where `dtcheck report` may write, and that it never loses what a user
//! owns: directories with other files, files, the templates, symbolic
//! links; the swap of an old report for a new one is atomic even when the
//! process is killed in the middle of it, and concurrent runs take turns.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_dtcheck");

fn report_command(out: &Path, extra: &[&str]) -> Command {
    let mut command = Command::new(BIN);
    command
        .args(["report", "--mutants", "1", "--bench-points", "512", "--out"])
        .arg(out)
        .args(extra)
        .env_remove("DTCHECK_TEST_PAUSE_MS")
        .env_remove("DTCHECK_TEST_NO_EXCHANGE")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    command
}

fn report(out: &Path, extra: &[&str]) -> Output {
    report_command(out, extra).output().expect("dtcheck runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The files a report's marker lists, after checking that each is there
/// (and that the page is whole): the directory is one complete report.
fn assert_complete_report(dir: &Path) -> Vec<String> {
    let marker = std::fs::read_to_string(dir.join(".dtcheck-report"))
        .unwrap_or_else(|e| panic!("{}: no marker: {e}", dir.display()));
    let listed: Vec<String> = marker
        .lines()
        .skip(1)
        .filter(|l| !l.starts_with('#'))
        .map(str::to_string)
        .collect();
    assert!(listed.len() > 10, "{marker}");
    for rel in &listed {
        assert!(dir.join(rel).is_file(), "{} lacks {rel}", dir.display());
    }
    let html = std::fs::read_to_string(dir.join("index.html")).expect("index.html");
    assert!(html.trim_end().ends_with("</html>"), "index.html is whole");
    listed
}

/// The seed the report in `dir` was made with.
fn seed_of(dir: &Path) -> u64 {
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("report.json")).expect("report.json"),
    )
    .expect("report.json parses");
    json["settings"]["check_seed"].as_u64().expect("a seed")
}

/// Hidden siblings a run of the report leaves while it works.
fn debris(parent: &Path) -> Vec<String> {
    std::fs::read_dir(parent)
        .expect("the parent is readable")
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".new-") || n.contains(".old-"))
        .collect()
}

#[test]
fn a_directory_holding_other_files_is_refused_and_left_as_it_was() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let docs = dir.path().join("mydocs");
    std::fs::create_dir_all(docs.join("chapter")).expect("mkdir");
    std::fs::write(docs.join("thesis.tex"), "my thesis").expect("write");
    std::fs::write(docs.join("chapter/one.tex"), "one").expect("write");
    let o = report(&docs, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("holds no dtcheck report"), "{err}");
    assert!(err.contains("hint:"), "{err}");
    assert_eq!(
        std::fs::read_to_string(docs.join("thesis.tex")).expect("kept"),
        "my thesis"
    );
    assert_eq!(
        std::fs::read_to_string(docs.join("chapter/one.tex")).expect("kept"),
        "one"
    );
    assert!(!docs.join("index.html").exists());
    assert!(debris(dir.path()).is_empty());
}

#[test]
fn a_file_is_not_turned_into_a_directory() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let notes = dir.path().join("notes.txt");
    std::fs::write(&notes, "notes").expect("write");
    let o = report(&notes, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is not a directory"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&notes).expect("a file"), "notes");
}

#[test]
fn the_templates_directory_and_its_inside_are_refused() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let templates = dir.path().join("templates");
    std::fs::create_dir(&templates).expect("mkdir");
    for name in ["index.html", "style.css"] {
        std::fs::copy(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("reports/templates")
                .join(name),
            templates.join(name),
        )
        .expect("copy a template");
    }
    let t = templates.to_str().expect("utf-8");
    for out in [
        templates.clone(),
        templates.join("out"),
        templates.join("."),
    ] {
        let o = report(&out, &["--templates", t]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}: {}",
            out.display(),
            stderr(&o)
        );
        assert!(stderr(&o).contains("templates directory"), "{}", stderr(&o));
    }
    let mut names: Vec<String> = std::fs::read_dir(&templates)
        .expect("kept")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["index.html", "style.css"]);
}

#[test]
fn a_previous_report_and_an_empty_directory_are_replaced() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("out");
    std::fs::create_dir(&out).expect("an empty directory");
    assert!(report(&out, &[]).status.success());
    let first = assert_complete_report(&out);
    let o = report(&out, &["--seed", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(assert_complete_report(&out), first);
    assert!(debris(dir.path()).is_empty(), "{:?}", debris(dir.path()));
}

#[test]
fn a_report_from_before_the_marker_is_recognised_and_replaced() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("out");
    assert!(report(&out, &[]).status.success());
    std::fs::remove_file(out.join(".dtcheck-report")).expect("an older report");
    let o = report(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_report(&out);
    assert!(debris(dir.path()).is_empty(), "{:?}", debris(dir.path()));
    // Not when it holds anything else, or its page is not dtcheck's.
    std::fs::remove_file(out.join(".dtcheck-report")).expect("an older report");
    std::fs::write(out.join("todo.txt"), "mine").expect("write");
    assert_eq!(report(&out, &[]).status.code(), Some(2));
    std::fs::remove_file(out.join("todo.txt")).expect("remove");
    std::fs::write(out.join("index.html"), "<html>my page</html>").expect("write");
    assert_eq!(report(&out, &[]).status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(out.join("index.html")).expect("kept"),
        "<html>my page</html>"
    );
}

#[test]
fn a_previous_report_with_a_file_added_by_the_user_is_refused() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("out");
    assert!(report(&out, &[]).status.success());
    std::fs::write(out.join("figures/my-notes.txt"), "mine").expect("write");
    let o = report(&out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("figures/my-notes.txt"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("figures/my-notes.txt")).expect("kept"),
        "mine"
    );
    assert_complete_report(&out);
}

#[test]
fn a_symbolic_link_to_a_directory_is_followed_and_kept() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let real = dir.path().join("real");
    std::fs::create_dir(&real).expect("mkdir");
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&real, &link).expect("symlink");
    for _ in 0..2 {
        let o = report(&link, &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(std::fs::symlink_metadata(&link)
            .expect("the link")
            .file_type()
            .is_symlink());
        assert_complete_report(&real);
    }
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).expect("symlink");
    let o = report(&dangling, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    assert!(!dir.path().join("nowhere").exists());
}

#[test]
fn a_derivation_without_steps_is_refused_as_verify_refuses_it() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = dir.path().join("empty.deriv");
    std::fs::write(
        &file,
        "title \"nothing\"\nsymbol x \"x\" sign positive dim 1\n",
    )
    .expect("write");
    let out = dir.path().join("out");
    let o = report(&out, &["--derivation", file.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("declares no steps"), "{}", stderr(&o));
    assert!(!out.exists(), "nothing written");
    let verify = Command::new(BIN)
        .arg("verify")
        .arg(&file)
        .output()
        .expect("runs");
    assert_eq!(verify.status.code(), Some(2));
}

#[test]
fn a_derivation_that_is_not_utf8_is_reported_once() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = dir.path().join("latin1.deriv");
    std::fs::write(&file, b"title \"caf\xe9\"\n").expect("write");
    let o = report(
        &dir.path().join("out"),
        &["--derivation", file.to_str().expect("utf-8")],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.matches("error").count(), 1, "{err}");
    assert!(err.contains("latin1.deriv:1:11"), "{err}");
}

#[test]
fn a_missing_template_is_bad_input() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let templates = dir.path().join("templates");
    std::fs::create_dir(&templates).expect("mkdir");
    let o = report(
        &dir.path().join("out"),
        &["--templates", templates.to_str().expect("utf-8")],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("index.html"), "{}", stderr(&o));
}

/// Start a run that pauses at every step of the swap, wait until it has
/// begun writing its new report, then kill it `delay` later.
fn kill_during_the_swap(out: &Path, seed: u64, delay: Duration, fallback: bool) {
    let parent = out.parent().expect("a parent");
    let seed = seed.to_string();
    let mut command = report_command(out, &["--seed", &seed]);
    command.env("DTCHECK_TEST_PAUSE_MS", "150");
    if fallback {
        command.env("DTCHECK_TEST_NO_EXCHANGE", "1");
    }
    let mut child: Child = command.spawn().expect("dtcheck starts");
    let started = Instant::now();
    // Earlier killed runs leave their own debris: wait for this run's.
    let staging = parent.join(format!(".out.new-{}", child.id()));
    while !staging.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the run never began writing"
        );
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    std::thread::sleep(delay);
    let _ = child.kill();
    child.wait().expect("the child ends");
}

#[test]
fn a_run_killed_at_the_swap_leaves_the_old_or_the_new_report_never_neither() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("out");
    assert!(report(&out, &[]).status.success());
    let files = assert_complete_report(&out);
    // The swap pauses 150 ms before and after the exchange: kills spread
    // over 0–400 ms after the new report appears land while it is written,
    // before the exchange, just after it, and while the old one is removed.
    let mut outcomes = [0; 2];
    for attempt in 0..24u64 {
        let before = seed_of(&out);
        let seed = 100 + attempt;
        kill_during_the_swap(&out, seed, Duration::from_millis(attempt * 17), false);
        assert_eq!(assert_complete_report(&out), files, "attempt {attempt}");
        let after = seed_of(&out);
        assert!(
            after == before || after == seed,
            "attempt {attempt}: {after}"
        );
        outcomes[usize::from(after == seed)] += 1;
    }
    // Both sides of the swap were hit: some kills left the old report,
    // some the new one.
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "{outcomes:?}");
    // The next run clears what the killed ones left behind.
    let o = report(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_complete_report(&out);
    assert!(debris(dir.path()).is_empty(), "{:?}", debris(dir.path()));
}

#[test]
fn without_the_exchange_a_run_killed_between_the_renames_is_repaired_by_the_next() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("out");
    assert!(report(&out, &[]).status.success());
    let mut restored = 0;
    for attempt in 0..20u64 {
        kill_during_the_swap(
            &out,
            100 + attempt,
            Duration::from_millis(attempt * 25),
            true,
        );
        let missing = !out.exists();
        let o = report(&out, &[]);
        assert!(o.status.success(), "attempt {attempt}: {}", stderr(&o));
        if missing {
            assert!(
                stderr(&o).contains("restored the previous report"),
                "{}",
                stderr(&o)
            );
            restored += 1;
        }
        assert_complete_report(&out);
        assert!(debris(dir.path()).is_empty(), "{:?}", debris(dir.path()));
    }
    assert!(restored > 0, "no kill landed between the two renames");
}

#[test]
fn concurrent_runs_on_one_directory_take_turns() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out: PathBuf = dir.path().join("out");
    let children: Vec<Child> = (0..3)
        .map(|_| report_command(&out, &[]).spawn().expect("starts"))
        .collect();
    for child in children {
        let o = child.wait_with_output().expect("ends");
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_complete_report(&out);
    assert!(debris(dir.path()).is_empty(), "{:?}", debris(dir.path()));
}
