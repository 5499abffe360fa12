//! How `dtcheck eval --input` reads a CSV file, run as a built binary:
//! malformed quoting is an error at its line and column, `--skip-invalid`
//! skips every kind of bad row (counted, listed, exit 3), and CRLF line
//! ends and a byte-order mark are read as a spreadsheet writes them.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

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

fn good(i: usize) -> String {
    format!("{i},998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,fine\n")
}

fn write(dir: &Path, bytes: &[u8]) -> String {
    let path = dir.join("in.csv");
    fs::write(&path, bytes).unwrap();
    path.display().to_string()
}

/// The `id` column of a CSV result.
fn ids(csv_text: &[u8]) -> Vec<String> {
    let mut reader = csv::Reader::from_reader(csv_text);
    reader
        .records()
        .map(|r| r.unwrap()[0].to_string())
        .collect()
}

#[test]
fn an_unterminated_quote_is_an_error_with_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{HEADER}{}2,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,\"never closed\n{}{}",
        good(1),
        good(3),
        good(4)
    );
    let input = write(dir.path(), text.as_bytes());
    let out = dtcheck(&["eval", "--input", &input]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    // Line 3, and the column of the opening quote.
    assert!(
        stderr(&out).contains(&format!("{input}:3:38: ")),
        "{}",
        stderr(&out)
    );
    assert!(stderr(&out).contains("not closed"), "{}", stderr(&out));
}

#[test]
fn text_after_a_closing_quote_is_an_error_with_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{HEADER}{}2,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,\"ab\"c\n",
        good(1)
    );
    let input = write(dir.path(), text.as_bytes());
    let out = dtcheck(&["eval", "--input", &input]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(&format!("{input}:3:42: ")),
        "{}",
        stderr(&out)
    );
    // A quote inside an unquoted field is no better.
    let text = format!("{HEADER}1,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,ab\"c\n");
    let input = write(dir.path(), text.as_bytes());
    let out = dtcheck(&["eval", "--input", &input]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(&format!("{input}:2:40: ")),
        "{}",
        stderr(&out)
    );
}

#[test]
fn skip_invalid_skips_an_unterminated_quote_as_one_row() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{HEADER}{}2,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,\"never closed\n{}{}",
        good(1),
        good(3),
        good(4)
    );
    let input = write(dir.path(), text.as_bytes());
    let out = dtcheck(&["eval", "--input", &input, "--skip-invalid"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert_eq!(ids(&out.stdout), ["1", "3", "4"]);
    let message = stderr(&out);
    assert!(
        message.contains("skipped row 2 (line 3, column 38)"),
        "{message}"
    );
    assert!(message.contains("skipped 1 of 4 rows"), "{message}");
}

#[test]
fn skip_invalid_skips_short_long_blank_and_non_utf8_rows_and_lists_each() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = HEADER.as_bytes().to_vec();
    bytes.extend(good(1).as_bytes());
    bytes.extend(b"2,998.2,1e-3,2\n"); // short
    bytes.extend(b"   \t \n"); // blank
    bytes.extend(b"4,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,caf\xe9\n"); // Latin-1
    bytes.extend(b"5,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,one,too many\n"); // long
    bytes.extend(b"\n"); // an empty line is no row at all
    bytes.extend(good(6).as_bytes());
    bytes.extend(b"7,998.2,1e-3,2,0.0728,1e-3,4,0.5,-0.5,negative A\n"); // bad value
    let input = write(dir.path(), &bytes);
    let output = dir.path().join("out.csv");
    let out = dtcheck(&[
        "eval",
        "--input",
        &input,
        "--output",
        output.to_str().unwrap(),
        "--skip-invalid",
    ]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert_eq!(ids(&fs::read(&output).unwrap()), ["1", "6"]);
    let message = stderr(&out);
    for expected in [
        "skipped row 2 (line 3, column 15): the row has 4 fields, the header has 10",
        "skipped row 3 (line 4, column 1): the row is blank",
        "skipped row 4 (line 5, column 41): the row is not valid UTF-8",
        "skipped row 5 (line 6, column 42): the row has more fields than the header's 10",
        "skipped row 7 (line 9), column `A`",
        "skipped 5 of 7 rows",
    ] {
        assert!(message.contains(expected), "{expected}\n{message}");
    }
}

#[test]
fn skip_invalid_exits_with_0_when_nothing_was_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{HEADER}{}{}", good(1), good(2));
    let input = write(dir.path(), text.as_bytes());
    let out = dtcheck(&["eval", "--input", &input, "--skip-invalid"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(ids(&out.stdout), ["1", "2"]);
    assert!(!stderr(&out).contains("skipped"), "{}", stderr(&out));
}

#[test]
fn without_skip_invalid_a_short_or_non_utf8_row_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    for (bad, column, what) in [
        (
            &b"2,998.2\n"[..],
            8,
            "the row has 2 fields, the header has 10",
        ),
        (
            &b"2,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,\xff\n"[..],
            38,
            "not valid UTF-8",
        ),
    ] {
        let mut bytes = format!("{HEADER}{}", good(1)).into_bytes();
        bytes.extend(bad);
        let input = write(dir.path(), &bytes);
        let out = dtcheck(&["eval", "--input", &input]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        let location = format!("{input}:3:{column}: ");
        assert!(
            stderr(&out).contains(&location) && stderr(&out).contains(what),
            "{location} {what}\n{}",
            stderr(&out)
        );
    }
}

#[test]
fn crlf_line_ends_and_a_byte_order_mark_are_read_as_plain_csv() {
    let dir = tempfile::tempdir().unwrap();
    let lf = format!(
        "{HEADER}{}2,998.2,1e-3,2,0.0728,1e-3,4,0.5,0.5,\"quoted, with \"\"quotes\"\"\"\n",
        good(1)
    );
    let crlf = format!("\u{feff}{}", lf.replace('\n', "\r\n"));
    let input = write(dir.path(), lf.as_bytes());
    let plain = dtcheck(&["eval", "--input", &input]);
    assert!(plain.status.success(), "{}", stderr(&plain));
    let input = write(dir.path(), crlf.as_bytes());
    let windows = dtcheck(&["eval", "--input", &input]);
    assert!(windows.status.success(), "{}", stderr(&windows));
    assert_eq!(
        String::from_utf8(windows.stdout).unwrap(),
        String::from_utf8(plain.stdout.clone()).unwrap()
    );
    let text = String::from_utf8(plain.stdout).unwrap();
    assert!(text.starts_with("id,rho,"), "{text}");
    assert!(text.contains(",\"quoted, with \"\"quotes\"\"\","), "{text}");
    // A quoted field may sit between spaces, which are dropped.
    let spaced = format!("{HEADER}1, 998.2 ,1e-3,2,0.0728,1e-3,4,0.5,0.5, \"a, b\" \n");
    let input = write(dir.path(), spaced.as_bytes());
    let out = dtcheck(&["eval", "--input", &input]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains(",\"a, b\","));
}

#[test]
fn a_bad_header_is_an_error_even_with_skip_invalid() {
    let dir = tempfile::tempdir().unwrap();
    for (text, message) in [
        ("", "is empty"),
        ("\n\n", "is empty"),
        ("id,\"rho,eta,nu,sigma,H,C,B,A\n", "not closed"),
    ] {
        let input = write(dir.path(), text.as_bytes());
        let out = dtcheck(&["eval", "--input", &input, "--skip-invalid"]);
        assert_eq!(out.status.code(), Some(2), "{text:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(message), "{text:?}: {}", stderr(&out));
    }
}
