//! A property test of the CSV path of `dtcheck eval --input`: random files
//! of good rows, quoted fields, bad numbers, short and long rows, blank,
//! non-UTF-8 and badly quoted rows, with LF or CRLF line ends and an
//! optional byte-order mark. Whatever the file, the binary does not panic,
//! every row is either written or skipped (rows out + rows skipped = rows
//! in), exactly the good rows come out, in order, and without
//! `--skip-invalid` the first bad row stops the run at its line.

use proptest::prelude::*;
use std::process::Command;

/// One line of the generated file.
#[derive(Clone, Debug)]
enum Line {
    /// A row that must come out; the text is its comment.
    Good(String),
    /// A good row whose comment and `H` are quoted, with `""` inside.
    GoodQuoted(String),
    /// `H` or `sigma` is not a valid value.
    BadNumber(&'static str),
    /// Only the first `n` of the 10 fields.
    Short(usize),
    /// One field more than the header.
    Long,
    /// Only spaces and tabs.
    Blank(String),
    /// A quote that is never closed.
    Unterminated,
    /// Text after a closing quote, `"ab"c`.
    QuoteThenText,
    /// A quote inside an unquoted field, `ab"c`.
    QuoteInside,
    /// A byte that is not UTF-8.
    NotUtf8,
    /// An empty line, which is no row.
    Empty,
}

fn line() -> impl Strategy<Value = Line> {
    prop_oneof![
        6 => "[a-z ]{0,8}".prop_map(Line::Good),
        3 => "[a-z ,]{0,8}".prop_map(Line::GoodQuoted),
        1 => prop_oneof![
            Just("H=abc"),
            Just("H="),
            Just("H=1.2.3"),
            Just("sigma=-0.5")
        ]
        .prop_map(Line::BadNumber),
        1 => (1usize..10).prop_map(Line::Short),
        1 => Just(Line::Long),
        1 => "[ \t]{1,4}".prop_map(Line::Blank),
        1 => Just(Line::Unterminated),
        1 => Just(Line::QuoteThenText),
        1 => Just(Line::QuoteInside),
        1 => Just(Line::NotUtf8),
        1 => Just(Line::Empty),
    ]
}

const HEADER: &str = "id,rho,eta,nu,sigma,H,C,B,A,comment";

/// The bytes of a row with this id (without its line end).
fn row_bytes(id: usize, line: &Line) -> Vec<u8> {
    let fields = |h: &str, sigma: &str, comment: &str| {
        format!("{id},998.2,1e-3,2,{sigma},{h},4,0.5,0.5,{comment}")
    };
    match line {
        Line::Good(comment) => fields("1e-3", "0.0728", comment).into_bytes(),
        Line::GoodQuoted(comment) => {
            fields("\"2e-3\"", "0.0728", &format!("\"{comment} \"\"q\"\"\"")).into_bytes()
        }
        Line::BadNumber(bad) => match bad.split_once('=') {
            Some(("H", value)) => fields(value, "0.0728", "bad").into_bytes(),
            Some((_, value)) => fields("1e-3", value, "bad").into_bytes(),
            None => unreachable!(),
        },
        Line::Short(n) => {
            let all = fields("1e-3", "0.0728", "short");
            all.split(',')
                .take(*n)
                .collect::<Vec<_>>()
                .join(",")
                .into_bytes()
        }
        Line::Long => fields("1e-3", "0.0728", "long,extra").into_bytes(),
        Line::Blank(spaces) => spaces.clone().into_bytes(),
        Line::Unterminated => fields("1e-3", "0.0728", "\"never closed").into_bytes(),
        Line::QuoteThenText => fields("1e-3", "0.0728", "\"ab\"c").into_bytes(),
        Line::QuoteInside => fields("1e-3", "0.0728", "ab\"c").into_bytes(),
        Line::NotUtf8 => {
            let mut bytes = fields("1e-3", "0.0728", "caf").into_bytes();
            bytes.push(0xe9);
            bytes
        }
        Line::Empty => Vec::new(),
    }
}

/// A generated file and what a person counting its rows would expect.
struct Case {
    bytes: Vec<u8>,
    rows_in: usize,
    good_ids: Vec<String>,
    /// The line (from 1, the header being line 1) of the first bad row.
    first_bad_line: Option<usize>,
}

fn build(lines: &[Line], crlf: &[bool], bom: bool, final_newline: bool) -> Case {
    let mut bytes = Vec::new();
    if bom {
        bytes.extend("\u{feff}".as_bytes());
    }
    bytes.extend(HEADER.as_bytes());
    bytes.extend(b"\n");
    let mut case = Case {
        bytes,
        rows_in: 0,
        good_ids: Vec::new(),
        first_bad_line: None,
    };
    for (i, line) in lines.iter().enumerate() {
        let id = i + 1;
        case.bytes.extend(row_bytes(id, line));
        let last = i + 1 == lines.len();
        if !last || final_newline {
            case.bytes
                .extend(if crlf[i] { &b"\r\n"[..] } else { b"\n" });
        }
        match line {
            Line::Empty => {}
            Line::Good(_) | Line::GoodQuoted(_) => {
                case.rows_in += 1;
                case.good_ids.push(id.to_string());
            }
            _ => {
                case.rows_in += 1;
                case.first_bad_line.get_or_insert(i + 2);
            }
        }
    }
    case
}

fn case() -> impl Strategy<Value = (Vec<Line>, Vec<bool>, bool, bool, bool)> {
    proptest::collection::vec(line(), 0..30).prop_flat_map(|lines| {
        let n = lines.len();
        (
            Just(lines),
            proptest::collection::vec(any::<bool>(), n),
            any::<bool>(),
            any::<bool>(),
            any::<bool>(),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn every_row_is_written_or_skipped_and_only_good_rows_are_written(
        (lines, crlf, bom, final_newline, to_file) in case()
    ) {
        let case = build(&lines, &crlf, bom, final_newline);
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        std::fs::write(&input, &case.bytes).unwrap();
        let input = input.to_str().unwrap();
        let output = dir.path().join("out.csv");
        let mut args = vec!["eval", "--input", input, "--skip-invalid"];
        if to_file {
            args.extend(["--output", output.to_str().unwrap()]);
        }
        let out = Command::new(env!("CARGO_BIN_EXE_dtcheck")).args(&args).output().unwrap();
        let message = String::from_utf8_lossy(&out.stderr).into_owned();
        prop_assert!(!message.contains("panicked"), "{}", message);
        let skipped = case.rows_in - case.good_ids.len();
        let expected_code = if skipped == 0 { 0 } else { 3 };
        prop_assert_eq!(out.status.code(), Some(expected_code), "{}", message);
        let written = if to_file { std::fs::read(&output).unwrap() } else { out.stdout.clone() };
        let mut reader = csv::Reader::from_reader(&written[..]);
        let header = reader.headers().unwrap().clone();
        prop_assert_eq!(header.iter().collect::<Vec<_>>().join(","), format!("{HEADER},dt"));
        let ids: Vec<String> = reader.records().map(|r| r.unwrap()[0].to_string()).collect();
        prop_assert_eq!(&ids, &case.good_ids);
        let listed = message.lines().filter(|l| l.starts_with("skipped row ")).count();
        prop_assert_eq!(listed, skipped, "{}", message);
        if skipped > 0 {
            // The summary states the invariant: rows out + skipped = rows in.
            let summary = format!("skipped {skipped} of {} rows", case.rows_in);
            prop_assert!(message.contains(&summary), "{}\n{}", summary, message);
        }
        prop_assert_eq!(ids.len() + skipped, case.rows_in);

        // Without --skip-invalid the first bad row stops the run.
        let out = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
            .args(["eval", "--input", input])
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&out.stderr).into_owned();
        prop_assert!(!message.contains("panicked"), "{}", message);
        match case.first_bad_line {
            None => prop_assert_eq!(out.status.code(), Some(0), "{}", message),
            Some(line) => {
                prop_assert_eq!(out.status.code(), Some(2), "{}", message);
                let at_line = format!("{input}:{line}:");
                let as_row = format!("(line {line})");
                prop_assert!(
                    message.contains(&at_line) || message.contains(&as_row),
                    "line {}: {}", line, message
                );
            }
        }
    }
}
