//! The report shows formulas typeset, never in the derivation's plain-text
//! syntax: no `*`, `^` or `sqrt(` reaches a reader, in a code span or
//! anywhere else on the page, except in the `alttext` and annotations that
//! keep the plain text for copying and for screen readers.

use std::path::Path;
use std::process::Command;

fn report(out: &Path, extra: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["report", "--out"])
        .arg(out)
        .args(["--bench-points", "512", "--mutants", "24"])
        .args(extra)
        .output()
        .expect("the binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out.join("index.html")).expect("index.html")
}

/// `html` without the elements whose content a reader does not see as text
/// (`style`, `annotation`) and without any tag (so without attributes).
fn visible_text(html: &str) -> String {
    let mut rest = html.to_string();
    for element in ["style", "annotation"] {
        let mut kept = String::new();
        let open = format!("<{element}");
        let close = format!("</{element}>");
        let mut s = rest.as_str();
        while let Some(i) = s.find(&open) {
            kept.push_str(&s[..i]);
            let end = s[i..].find(&close).expect("closed") + i + close.len();
            s = &s[end..];
        }
        kept.push_str(s);
        rest = kept;
    }
    let mut text = String::new();
    let mut in_tag = false;
    for c in rest.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => text.push(c),
            _ => {}
        }
    }
    text.replace("&amp;", "&")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
}

/// The contents of every `<code>` element.
fn code_spans(html: &str) -> Vec<String> {
    html.split("<code>")
        .skip(1)
        .map(|s| s.split("</code>").next().unwrap_or_default().to_string())
        .collect()
}

fn plain_syntax(text: &str) -> bool {
    text.contains('*') || text.contains('^') || text.contains("sqrt(")
}

#[test]
fn no_code_span_shows_plain_text_maths() {
    let dir = tempfile::tempdir().expect("temp dir");
    let html = report(&dir.path().join("out"), &[]);
    let spans = code_spans(&html);
    assert!(spans.len() > 10, "the page has code spans: {}", spans.len());
    let bad: Vec<String> = spans
        .iter()
        .map(|s| visible_text(s))
        .filter(|s| plain_syntax(s))
        .collect();
    assert!(bad.is_empty(), "code spans in plain-text syntax: {bad:#?}");
}

#[test]
fn no_text_a_reader_sees_is_in_plain_text_syntax() {
    let dir = tempfile::tempdir().expect("temp dir");
    let html = report(&dir.path().join("out"), &[]);
    let text = visible_text(&html);
    let bad: Vec<&str> = text.lines().filter(|l| plain_syntax(l)).collect();
    assert!(bad.is_empty(), "plain-text maths on the page: {bad:#?}");
    // The plain text is still there for copying: the formulas' alttext.
    assert!(html.contains("alttext=\"dt &lt; 1/2*A*B*C/(sigma*nu)*eta*H + sqrt("));
    assert!(html.contains("<annotation encoding=\"application/x-tex\">"));
}

#[test]
fn the_formulas_of_the_checker_messages_are_typeset_from_trees() {
    let dir = tempfile::tempdir().expect("temp dir");
    let html = report(&dir.path().join("out"), &[]);
    // A finding's "cannot show that sigma*nu ≠ 0" becomes σν ≠ 0.
    assert!(
        html.contains("cannot show that <math alttext=\"sigma*nu ≠ 0\"><mrow><mrow><mi>σ</mi><mo>\u{2062}</mo><mi>ν</mi></mrow><mo>≠</mo><mn>0</mn></mrow></math>"),
        "a finding's condition is a formula"
    );
    // The rule of (1.9) adds ABCηH/(2σν): one fraction, the ½ below the bar.
    let step = html
        .split("id=\"step-1.9\"")
        .nth(1)
        .expect("step 1.9")
        .split("</header>")
        .next()
        .expect("its header");
    assert!(
        step.contains("add <math alttext=\"1/2*A*B*C/(sigma*nu)*eta*H\"><mfrac><mrow><mi>A</mi>"),
        "{step}"
    );
    assert!(
        step.contains("<mrow><mn>2</mn><mo>\u{2062}</mo><mi>σ</mi>"),
        "{step}"
    );
    // Units and numbers.
    assert!(html.contains("kg·m<sup>−1</sup>·s<sup>−1</sup>"));
    assert!(html.contains(" × 10<sup>−"));
}
