//! The checker's work limits (derivation/README.md, "Limits on input"):
//! inputs within every documented limit whose exact algebra would explode
//! end with a verdict, the steps beyond the limit unproved "too large to
//! check exactly", never certified, never a panic; and a smaller limit can
//! only ever turn a verdict into that.

#[path = "common/pathological.rs"]
mod pathological;

use dtcheck::check::setup::{Setup, WorkBudget};
use dtcheck::check::step::check_step;
use dtcheck::check::Verdict;
use serde_json::Value;
use std::io::{Read, Write};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `dtcheck verify --format json` on `source`, killed (and the test failed)
/// if it has not ended after `deadline`: an input that does not end is the
/// bug these tests are about.
fn verify_json(source: &str, deadline: Duration) -> (Output, Value) {
    let mut file = tempfile::NamedTempFile::new().expect("a temporary file");
    file.write_all(source.as_bytes()).expect("written");
    let mut child = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["verify", "--format", "json"])
        .arg(file.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("dtcheck runs");
    // Read both pipes while waiting, or a long report would fill them.
    let drain = |pipe: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut pipe) = pipe {
                let _ = pipe.read_to_end(&mut bytes);
            }
            bytes
        })
    };
    let stdout = drain(child.stdout.take().map(|p| Box::new(p) as _));
    let stderr = drain(child.stderr.take().map(|p| Box::new(p) as _));
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("waits") {
            break status;
        }
        if started.elapsed() > deadline {
            let _ = child.kill();
            panic!("verify did not end within {deadline:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = Output {
        status,
        stdout: stdout.join().expect("read"),
        stderr: stderr.join().expect("read"),
    };
    let json = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}); stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out, json)
}

fn steps(v: &Value) -> &Vec<Value> {
    v["steps"].as_array().expect("steps[]")
}

fn reason(step: &Value) -> &str {
    step["reason"].as_str().unwrap_or_default()
}

/// Far more than any case needs in a debug build, far less than a run
/// without the limits (minutes to hours).
const DEADLINE: Duration = Duration::from_secs(120);

#[test]
fn a_sign_search_that_would_not_end_is_unproved_as_too_large_and_the_rest_is_checked() {
    let (_, cases) = &pathological::cases()[0];
    let (out, v) = verify_json(cases, DEADLINE);
    assert_eq!(out.status.code(), Some(1));
    let s = steps(&v);
    assert_eq!(s[0]["verdict"], "unproved");
    assert!(
        reason(&s[0]).starts_with("too large to check exactly"),
        "{}",
        reason(&s[0])
    );
    assert_eq!(s[1]["verdict"], "certified", "{}", reason(&s[1]));
}

#[test]
fn every_pathological_input_ends_with_verdicts_and_never_a_certified_giant() {
    for (name, source) in pathological::cases() {
        assert!(source.len() <= dtcheck::syntax::MAX_SOURCE_LEN, "{name}");
        let (out, v) = verify_json(&source, DEADLINE);
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{name}: exit {:?}, {}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        );
        for step in steps(&v) {
            let verdict = step["verdict"].as_str().expect("a verdict");
            assert!(
                ["certified", "refuted", "unproved", "given"].contains(&verdict),
                "{name}: {verdict}"
            );
        }
        let too_large = steps(&v)
            .iter()
            .filter(|s| reason(s).starts_with("too large to check exactly"))
            .count();
        let limits_too_large = v["limits"]
            .as_array()
            .expect("limits[]")
            .iter()
            .filter(|l| {
                l["reason"]
                    .as_str()
                    .is_some_and(|r| r.starts_with("too large to expand exactly"))
            })
            .count();
        if name.starts_with("simple") || name.starts_with("60 assumptions") {
            assert_eq!(too_large, 0, "{name}");
        } else {
            assert!(
                too_large + limits_too_large > 0,
                "{name}: nothing reached the limit"
            );
        }
    }
}

#[test]
fn once_the_derivation_s_work_is_spent_the_later_steps_say_so() {
    let (name, source) = &pathological::cases()[1];
    let (_, v) = verify_json(source, DEADLINE);
    let s = steps(&v);
    assert!(s.len() > 100, "{name}: {} steps", s.len());
    let spent = |step: &Value| reason(step).contains("spent by the steps before");
    // The first steps each reach their own limit, the last ones find none
    // left.
    assert!(!spent(&s[0]), "{}", reason(&s[0]));
    assert!(s.iter().rev().take(50).all(spent), "{name}");
    assert!(s.iter().all(|step| step["verdict"] != "certified"));
}

fn fixture(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).expect("fixture")
}

#[test]
fn a_smaller_work_limit_never_changes_a_verdict_except_to_unproved_too_large() {
    let files = [
        "derivation/surface-tension.deriv",
        "derivation/examples/quadratic-formula.deriv",
        "derivation/examples/capillary-wave-period.deriv",
        "derivation/examples/wrong-division.deriv",
        "tests/fixtures/check/refuted_step.deriv",
        "tests/fixtures/check/false_identity.deriv",
        "tests/fixtures/check/unprovable_sign.deriv",
        "tests/fixtures/check/wrong_solve.deriv",
    ];
    for path in files {
        let d = dtcheck::syntax::parse(&fixture(path)).expect("parses");
        let mut full_setup = Setup::new(&d);
        let full: Vec<_> = d
            .steps
            .iter()
            .map(|s| check_step(&mut full_setup, s))
            .collect();
        for limit in [0, 30, 300, 3_000, 10_000, 30_000] {
            let mut setup = Setup::new(&d);
            setup.work = WorkBudget::new(limit, u64::MAX);
            for (s, whole) in d.steps.iter().zip(&full) {
                let small = check_step(&mut setup, s);
                if small.verdict == whole.verdict {
                    continue;
                }
                assert_eq!(
                    small.verdict,
                    Verdict::Unproved,
                    "{path} step {} at limit {limit}: {:?} but {:?} with the whole limit",
                    s.id.value,
                    small.verdict,
                    whole.verdict
                );
                assert!(
                    small.too_large,
                    "{path} step {} at limit {limit}: {:?}",
                    s.id.value, small.reason
                );
            }
        }
    }
}
