//! Where `dtcheck eval --input … --output FILE` writes, run as a built
//! binary against real files, hard links, symlinks, FIFOs and devices in a
//! temporary directory: it never replaces what is not a regular file, never
//! writes over its own input, keeps the target's mode, streams to stdout,
//! and leaves no temporary file behind after a signal or a kill.

use std::fs;
use std::io::{BufRead, BufReader, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn dtcheck(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const HEADER: &str = "id,rho,eta,nu,sigma,H,C,B,A,comment\n";

/// A data row with id `i`; `H` varies with `i` so that rows differ.
fn row(i: usize) -> String {
    format!(
        "{i},998.2,1e-3,2,0.0728,{}e-4,4,0.5,0.5,\"row, {i}\"\n",
        1 + i % 90
    )
}

fn csv_text(rows: usize) -> String {
    let mut text = HEADER.to_string();
    for i in 1..=rows {
        text.push_str(&row(i));
    }
    text
}

fn s(path: &Path) -> &str {
    path.to_str().expect("a UTF-8 temporary path")
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(status.success());
}

fn kill(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Waits until a file other than `known` appears in `dir`, and returns it.
fn wait_for_new_file(dir: &Path, known: &[&str]) -> String {
    let start = Instant::now();
    loop {
        if let Some(name) = names(dir)
            .into_iter()
            .find(|n| !known.contains(&n.as_str()))
        {
            return name;
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no temporary file appeared in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// The CSV result of the rows of `csv_text(rows)`, as a reference.
fn expected_output(dir: &Path, rows: usize) -> String {
    let input = dir.join("reference-in.csv");
    fs::write(&input, csv_text(rows)).unwrap();
    let out = dtcheck(&["eval", "--input", s(&input)]);
    assert!(out.status.success(), "{}", stderr(&out));
    fs::remove_file(&input).unwrap();
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn output_equal_to_the_input_is_refused_by_name_hard_link_and_symlink() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    // A bad row: with --skip-invalid the old code shrank the input for good.
    let text = format!(
        "{}{}",
        csv_text(3),
        "4,998.2,1e-3,2,-1,1e-3,4,0.5,0.5,bad\n"
    );
    fs::write(&input, &text).unwrap();
    let hard = dir.path().join("hard.csv");
    fs::hard_link(&input, &hard).unwrap();
    let soft = dir.path().join("soft.csv");
    std::os::unix::fs::symlink("in.csv", &soft).unwrap();
    let chain = dir.path().join("chain.csv");
    std::os::unix::fs::symlink(&soft, &chain).unwrap();
    for output in [&input, &hard, &soft, &chain] {
        let out = dtcheck(&[
            "eval",
            "--input",
            s(&input),
            "--output",
            s(output),
            "--skip-invalid",
        ]);
        assert_eq!(out.status.code(), Some(2), "{}", output.display());
        let message = stderr(&out);
        assert!(
            message.contains(s(output)) && message.contains("is the input"),
            "{message}"
        );
        assert_eq!(fs::read_to_string(&input).unwrap(), text);
        assert!(fs::symlink_metadata(&soft)
            .unwrap()
            .file_type()
            .is_symlink());
    }
    assert_eq!(
        names(dir.path()),
        ["chain.csv", "hard.csv", "in.csv", "soft.csv"]
    );
}

#[test]
fn standard_output_appending_to_the_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let text = csv_text(3);
    fs::write(&input, &text).unwrap();
    // `dtcheck eval --input in.csv >> in.csv` would read its own output.
    let appending = fs::OpenOptions::new().append(true).open(&input).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["eval", "--input", s(&input)])
        .stdout(appending)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("is the input"), "{}", stderr(&out));
    assert_eq!(fs::read_to_string(&input).unwrap(), text);
}

#[test]
fn output_to_a_fifo_is_written_through_and_the_fifo_stays() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(3)).unwrap();
    let expected = expected_output(dir.path(), 3);
    let fifo = dir.path().join("out.fifo");
    mkfifo(&fifo);
    let (sender, received) = mpsc::channel();
    let reader_path = fifo.clone();
    std::thread::spawn(move || {
        let text = fs::read_to_string(reader_path).unwrap();
        let _ = sender.send(text);
    });
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&fifo)]);
    assert!(out.status.success(), "{}", stderr(&out));
    let file_type = fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(file_type.is_fifo(), "the FIFO was replaced: {file_type:?}");
    let text = received
        .recv_timeout(Duration::from_secs(20))
        .expect("the result came through the FIFO");
    assert_eq!(text, expected);
    assert_eq!(names(dir.path()), ["in.csv", "out.fifo"]);
}

/// A device node like `/dev/null` (1,3) or `/dev/full` (1,7) inside `dir`,
/// so that a broken build that replaced it would not harm the real one;
/// `None` where device nodes cannot be made (not root).
fn device(dir: &Path, name: &str, minor: u32) -> Option<PathBuf> {
    let path = dir.join(name);
    let made = Command::new("mknod")
        .arg(&path)
        .args(["c", "1", &minor.to_string()])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|status| status.success());
    made.then_some(path)
}

#[test]
fn output_to_a_character_device_is_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(3)).unwrap();
    let (Some(null), Some(full)) = (device(dir.path(), "null", 3), device(dir.path(), "full", 7))
    else {
        eprintln!("not run: device nodes cannot be made here (mknod needs root)");
        return;
    };
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&null)]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(fs::symlink_metadata(&null)
        .unwrap()
        .file_type()
        .is_char_device());
    // A full device fails the write, names the device and exits 1.
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&full)]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(
        message.contains(&format!("cannot write {}", s(&full))),
        "{message}"
    );
    assert!(message.contains("No space left on device"), "{message}");
    assert!(fs::symlink_metadata(&full)
        .unwrap()
        .file_type()
        .is_char_device());
    assert_eq!(names(dir.path()), ["full", "in.csv", "null"]);
}

#[test]
fn output_to_dev_stdout_goes_to_standard_output_and_appends_where_it_appends() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(3)).unwrap();
    let expected = expected_output(dir.path(), 3);
    // What /dev/stdout and /dev/fd are on Linux, made here so that a broken
    // build could replace only these.
    let stdout_link = dir.path().join("stdout");
    std::os::unix::fs::symlink("/proc/self/fd/1", &stdout_link).unwrap();
    let fd_link = dir.path().join("fd");
    std::os::unix::fs::symlink("/proc/self/fd", &fd_link).unwrap();
    let fd_one = fd_link.join("1");
    for output in [&stdout_link, &fd_one] {
        // Standard output a pipe.
        let out = dtcheck(&["eval", "--input", s(&input), "--output", s(output)]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(String::from_utf8(out.stdout).unwrap(), expected);
        // Standard output a file opened for appending (`>> log.csv`): what
        // it held is kept and the result follows it.
        let log = dir.path().join("log.csv");
        fs::write(&log, "kept\n").unwrap();
        let appending = fs::OpenOptions::new().append(true).open(&log).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
            .args(["eval", "--input", s(&input), "--output", s(output)])
            .stdout(appending)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(
            fs::read_to_string(&log).unwrap(),
            format!("kept\n{expected}")
        );
        fs::remove_file(&log).unwrap();
    }
    assert!(fs::symlink_metadata(&stdout_link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(names(dir.path()), ["fd", "in.csv", "stdout"]);
}

#[test]
fn output_through_a_symlink_replaces_the_target_and_keeps_the_link() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(3)).unwrap();
    let expected = expected_output(dir.path(), 3);
    fs::create_dir(dir.path().join("results")).unwrap();
    fs::create_dir(dir.path().join("links")).unwrap();
    let target = dir.path().join("results/dt.csv");
    fs::write(&target, "old\n").unwrap();
    // A relative link in another directory, through a second link.
    let link = dir.path().join("links/dt.csv");
    std::os::unix::fs::symlink("../results/dt.csv", &link).unwrap();
    let outer = dir.path().join("outer.csv");
    std::os::unix::fs::symlink("links/dt.csv", &outer).unwrap();
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&outer)]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        fs::read_link(&outer).unwrap(),
        PathBuf::from("links/dt.csv")
    );
    assert_eq!(
        fs::read_link(&link).unwrap(),
        PathBuf::from("../results/dt.csv")
    );
    assert_eq!(fs::read_to_string(&target).unwrap(), expected);
    assert_eq!(names(&dir.path().join("results")), ["dt.csv"]);
    assert_eq!(names(&dir.path().join("links")), ["dt.csv"]);
    // A dangling link: the file it names is created, the link kept.
    let dangling = dir.path().join("dangling.csv");
    std::os::unix::fs::symlink("results/new.csv", &dangling).unwrap();
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&dangling)]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        fs::read_to_string(dir.path().join("results/new.csv")).unwrap(),
        expected
    );
}

#[test]
fn replacing_a_file_keeps_its_permission_mode() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(3)).unwrap();
    let expected = expected_output(dir.path(), 3);
    for mode in [0o600, 0o640, 0o664] {
        let output = dir.path().join(format!("out-{mode:o}.csv"));
        fs::write(&output, "old\n").unwrap();
        fs::set_permissions(&output, fs::Permissions::from_mode(mode)).unwrap();
        let inode_before = fs::metadata(&output).unwrap().ino();
        let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&output)]);
        assert!(out.status.success(), "{}", stderr(&out));
        let meta = fs::metadata(&output).unwrap();
        assert_eq!(meta.permissions().mode() & 0o7777, mode, "{mode:o}");
        assert_eq!(fs::read_to_string(&output).unwrap(), expected);
        // Replaced (a new inode, by rename), not rewritten in place.
        assert_ne!(meta.ino(), inode_before);
    }
}

#[test]
fn an_output_that_is_a_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(1)).unwrap();
    let sub = dir.path().join("sub");
    fs::create_dir(&sub).unwrap();
    fs::write(sub.join("keep.txt"), "mine").unwrap();
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&sub)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("is a directory"), "{}", stderr(&out));
    assert_eq!(names(&sub), ["keep.txt"]);
}

#[test]
fn errors_name_the_requested_file_never_the_temporary_one() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(1)).unwrap();
    let not_a_dir = dir.path().join("plain.txt");
    fs::write(&not_a_dir, "x").unwrap();
    for output in [
        dir.path().join("missing/out.csv"),
        not_a_dir.join("out.csv"),
    ] {
        let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&output)]);
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        let message = stderr(&out);
        assert!(message.contains(s(&output)), "{message}");
        assert!(!message.contains("dtcheck-tmp"), "{message}");
        assert!(!message.contains(".out.csv."), "{message}");
    }
    assert_eq!(names(dir.path()), ["in.csv", "plain.txt"]);
}

#[test]
fn standard_output_streams_rows_before_the_input_is_complete() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("in.fifo");
    mkfifo(&fifo);
    let mut child = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["eval", "--input", s(&fifo)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let (sender, lines) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            if sender.send(line.unwrap()).is_err() {
                break;
            }
        }
    });
    let mut writer = fs::OpenOptions::new().write(true).open(&fifo).unwrap();
    writer.write_all(HEADER.as_bytes()).unwrap();
    writer.write_all(row(1).as_bytes()).unwrap();
    writer.flush().unwrap();
    let wait = Duration::from_secs(20);
    let header = lines.recv_timeout(wait).expect("the header streams out");
    assert!(header.ends_with(",comment,dt"), "{header}");
    let first = lines.recv_timeout(wait).expect("the first row streams out");
    assert!(first.starts_with("1,998.2,"), "{first}");
    // The rest only now.
    for i in 2..=1000 {
        writer.write_all(row(i).as_bytes()).unwrap();
    }
    drop(writer);
    let status = child.wait().unwrap();
    assert!(status.success());
    let rest: Vec<String> = lines.iter().collect();
    assert_eq!(rest.len(), 999);
    assert!(rest[998].starts_with("1000,"));
}

#[test]
fn standard_output_needs_no_temporary_directory() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(3)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["eval", "--input", s(&input)])
        .env("TMPDIR", dir.path().join("no-such-directory"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(out.stdout, expected_output(dir.path(), 3).into_bytes());
}

#[test]
fn a_bad_row_stops_the_stream_on_stdout_and_leaves_an_output_file_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let text = format!(
        "{}{}",
        csv_text(2),
        "3,998.2,1e-3,2,0.0728,abc,4,0.5,0.5,bad\n"
    );
    fs::write(&input, text).unwrap();
    let out = dtcheck(&["eval", "--input", s(&input)]);
    assert_eq!(out.status.code(), Some(2));
    // Streamed: the rows before the bad one were written.
    assert_eq!(
        String::from_utf8(out.stdout).unwrap(),
        expected_output(dir.path(), 2)
    );
    let output = dir.path().join("out.csv");
    fs::write(&output, "previous\n").unwrap();
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&output)]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(fs::read_to_string(&output).unwrap(), "previous\n");
    assert_eq!(names(dir.path()), ["in.csv", "out.csv"]);
}

/// Starts `dtcheck eval --input FIFO --output dir/out.csv`, feeds it a header
/// and a row, and returns once its temporary file exists, with the child,
/// the still-open FIFO writer (closing it would end the run) and the
/// temporary file's name.
fn start_a_run_that_waits_for_input(dir: &Path) -> (Child, fs::File, String) {
    let fifo = dir.join("in.fifo");
    mkfifo(&fifo);
    let output = dir.join("out.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["eval", "--input", s(&fifo), "--output", s(&output)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut writer = fs::OpenOptions::new().write(true).open(&fifo).unwrap();
    writer.write_all(HEADER.as_bytes()).unwrap();
    writer.write_all(row(1).as_bytes()).unwrap();
    writer.flush().unwrap();
    let temporary = wait_for_new_file(dir, &["in.fifo", "out.csv"]);
    (child, writer, temporary)
}

/// Whether this process ignores `signal` (its children then do too, and
/// dtcheck keeps an ignored signal ignored), from /proc/self/status.
fn ignored_here(signal: u32) -> bool {
    let status = fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|line| line.strip_prefix("SigIgn:"))
        .and_then(|mask| u64::from_str_radix(mask.trim(), 16).ok())
        .is_some_and(|mask| mask & (1 << (signal - 1)) != 0)
}

/// Waits for `child` to end, killing it (and failing) after 20 s.
fn wait_bounded(child: &mut Child) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if start.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("the run did not end");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn an_interrupted_run_removes_its_temporary_file_and_keeps_the_old_output() {
    use std::os::unix::process::ExitStatusExt;
    for (signal, number) in [("-TERM", 15), ("-INT", 2), ("-HUP", 1)] {
        if ignored_here(number as u32) {
            eprintln!("{signal} not tried: this test runs with it ignored");
            continue;
        }
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("out.csv"), "previous\n").unwrap();
        let (mut child, writer, temporary) = start_a_run_that_waits_for_input(dir.path());
        assert!(temporary.contains("dtcheck-tmp"), "{temporary}");
        kill(&child, signal);
        let status = wait_bounded(&mut child);
        drop(writer);
        assert_eq!(status.signal(), Some(number), "{signal}: {status:?}");
        assert_eq!(names(dir.path()), ["in.fifo", "out.csv"], "{signal}");
        assert_eq!(
            fs::read_to_string(dir.path().join("out.csv")).unwrap(),
            "previous\n"
        );
    }
}

#[test]
fn a_killed_runs_temporary_file_is_reclaimed_by_the_next_run() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let (mut child, writer, temporary) = start_a_run_that_waits_for_input(dir.path());
    kill(&child, "-KILL");
    let status = wait_bounded(&mut child);
    drop(writer);
    assert_eq!(status.signal(), Some(9));
    // SIGKILL cannot be caught: the file stays until the next run.
    assert!(dir.path().join(&temporary).exists());
    // A temporary file of a process that is still alive (this test) is
    // another run's work in progress, and is left alone.
    let alive = format!(".out.csv.dtcheck-tmp-{}", std::process::id());
    fs::write(dir.path().join(&alive), "in progress").unwrap();
    let input = dir.path().join("in.csv");
    fs::write(&input, csv_text(2)).unwrap();
    let output = dir.path().join("out.csv");
    let out = dtcheck(&["eval", "--input", s(&input), "--output", s(&output)]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut expected = vec![alive, "in.csv".to_string(), "in.fifo".to_string()];
    expected.push("out.csv".to_string());
    expected.sort();
    assert_eq!(names(dir.path()), expected);
}
