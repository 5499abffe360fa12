//! Black-box tests of `dtcheck report`: what it writes, that the page is
//! well-formed and self-contained, that user text is escaped, and that a
//! failed run leaves the previous report alone.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dtcheck(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// A quick report into `out` (small sample and few mutants, so the suite
/// stays fast; the defaults are exercised by `make report`).
fn quick_report(out: &Path, extra: &[&str]) -> Output {
    let out = out.to_str().expect("utf-8 path");
    let mut args = vec![
        "report",
        "--out",
        out,
        "--bench-points",
        "512",
        "--mutants",
        "24",
    ];
    args.extend_from_slice(extra);
    dtcheck(&args)
}

fn read(path: impl AsRef<Path>) -> String {
    std::fs::read_to_string(path.as_ref())
        .unwrap_or_else(|e| panic!("{}: {e}", path.as_ref().display()))
}

/// Every `src="…"` and `href="…"` that is not a fragment.
fn references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').expect("closed attribute");
            let target = &rest[..end];
            // In-page anchors, and links a reader may follow to a DOI.
            if !target.starts_with('#') && !target.starts_with("https://doi.org/") {
                out.push(target.to_string());
            }
            rest = &rest[end..];
        }
    }
    out
}

#[test]
fn the_report_is_complete_and_self_contained() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let o = quick_report(&out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = read(out.join("index.html"));
    // Self-contained: CSS embedded, no scripts, no network.
    assert!(html.contains("<style>"));
    assert!(!html.contains("<script"));
    // The only addresses on the network are DOI links, which load nothing.
    assert!(!html.contains("http://"));
    assert_eq!(
        html.matches("https://").count(),
        html.matches("<a href=\"https://doi.org/10.").count(),
        "a network address other than a DOI link"
    );
    assert!(!html.contains("<link rel=\"stylesheet\""));
    // Equations are MathML, one per step at least.
    let steps = read(out.join("report.json"));
    let json: serde_json::Value = serde_json::from_str(&steps).expect("report.json parses");
    let n_steps = json["verify"]["steps"].as_array().expect("steps").len();
    assert!(html.matches("<math display=\"block\"").count() >= n_steps);
    // Every reference resolves to a file beside the page.
    for target in references(&html) {
        let path: PathBuf = out.join(&target);
        assert!(path.is_file(), "broken reference {target}");
        assert!(
            std::fs::metadata(&path).expect("metadata").len() > 0,
            "{target} is empty"
        );
    }
    // Every figure listed exists as SVG (with axis labels) and PNG.
    for fig in json["figures"].as_array().expect("figures") {
        let svg = read(out.join(fig["svg"].as_str().expect("svg path")));
        assert!(svg.contains("<svg"), "{}", fig["id"]);
        assert!(svg.contains("<text"), "{}: no axis labels", fig["id"]);
        let png = std::fs::read(out.join(fig["png"].as_str().expect("png path"))).expect("png");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{}", fig["id"]);
    }
    // The page says how it was made.
    assert!(html.contains("How this report was made"));
    assert!(json["settings"]["bench_points"].as_u64() == Some(512));
}

#[test]
fn the_page_parses_as_html() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    assert!(quick_report(&out, &[]).status.success());
    let html = read(out.join("index.html"));
    // A small well-formedness check: every element opened is closed, in
    // order (void elements excepted).
    let void = ["meta", "img", "br", "hr", "link", "input"];
    let mut stack: Vec<String> = Vec::new();
    let mut rest = html.as_str();
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let end = rest.find('>').expect("tag closes");
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().unwrap_or_default();
            assert_eq!(open, name.trim(), "mismatched </{name}>");
            continue;
        }
        if tag.ends_with('/') {
            continue;
        }
        let name = tag
            .split_whitespace()
            .next()
            .unwrap_or_default()
            .to_string();
        if name == "style" {
            let close = rest.find("</style>").expect("style closes");
            rest = &rest[close + "</style>".len()..];
            continue;
        }
        if !void.contains(&name.as_str()) {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
}

#[test]
fn user_text_reaches_the_page_escaped() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("evil.deriv");
    std::fs::write(
        &file,
        "title \"<script>alert('title')</script>\"\n\
         symbol x \"<script>alert(1)</script> a length\" display \"<b>x</b>\" sign positive dim m\n\
         step 1 \"<img src=x onerror=alert(2)>\" x = x given\n",
    )
    .expect("write");
    let scene = dir.path().join("evil.toml");
    std::fs::write(
        &scene,
        "name = \"<script>alert('scene')</script> droplet\"\n\
         dimensions = 3\nfluid = \"water\"\nspacing = \"20 um\"\n",
    )
    .expect("write");
    let out = dir.path().join("out");
    let o = quick_report(
        &out,
        &[
            "--derivation",
            file.to_str().expect("utf-8"),
            "--scene",
            scene.to_str().expect("utf-8"),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = read(out.join("index.html"));
    assert!(!html.contains("<script"), "a script reached the page");
    assert!(
        html.contains("&lt;script&gt;alert(&#39;scene&#39;)&lt;/script&gt; droplet")
            || html.contains("&lt;script&gt;alert(&#x27;scene&#x27;)&lt;/script&gt; droplet"),
        "the scene name is not on the page, escaped"
    );
    assert!(!html.contains("<img src=x"), "markup reached the page");
    assert!(
        !html.contains("<b>x</b>"),
        "a display name reached the page as markup"
    );
    assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt; a length"));
    assert!(html.contains("&lt;b&gt;x&lt;/b&gt;"));
}

#[test]
fn a_failed_run_leaves_the_previous_report_alone() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    assert!(quick_report(&out, &[]).status.success());
    let before = read(out.join("index.html"));

    // A template that does not parse: the run fails before anything is
    // written, with a clear error and exit 2.
    let templates = dir.path().join("templates");
    std::fs::create_dir(&templates).expect("dir");
    std::fs::write(templates.join("index.html"), "{% for x in %}").expect("template");
    std::fs::write(templates.join("style.css"), "").expect("style");
    let o = quick_report(&out, &["--templates", templates.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("template"), "{err}");

    // An output whose parent is a file cannot be created.
    let blocked = dir.path().join("a-file");
    std::fs::write(&blocked, "not a directory").expect("file");
    let o = quick_report(&blocked.join("out"), &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot"));

    assert_eq!(read(out.join("index.html")), before);
    // No staging directories are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("read dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn user_templates_are_used() {
    let dir = tempfile::tempdir().expect("temp dir");
    let templates = dir.path().join("templates");
    std::fs::create_dir(&templates).expect("dir");
    std::fs::write(
        templates.join("index.html"),
        "<!DOCTYPE html><html><head><style>{{ style | safe }}</style></head><body>\
         <p>{{ counts.certified }} certified of {{ page.verify.steps | length }}</p></body></html>",
    )
    .expect("template");
    std::fs::write(templates.join("style.css"), "p { color: teal; }").expect("style");
    let out = dir.path().join("out");
    let o = quick_report(&out, &["--templates", templates.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let html = read(out.join("index.html"));
    assert!(html.contains("15 certified of 19"), "{html}");
    assert!(html.contains("color: teal"));
}

#[test]
fn report_json_matches_its_snapshot() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    assert!(quick_report(&out, &[]).status.success());
    let json: serde_json::Value =
        serde_json::from_str(&read(out.join("report.json"))).expect("parses");
    insta::assert_json_snapshot!(json, {
        ".timings[].ms" => "[ms]",
        ".trade[].ns_per_eval" => "[ns]",
        ".trade[].ns_spread" => "[ns]",
        // Where, when and by what build the run was made.
        ".provenance.date" => "[date]",
        ".provenance.commit" => "[commit]",
        ".provenance.rustc" => "[rustc]",
        ".provenance.cpu" => "[cpu]",
        ".provenance.command_line" => "[command line]",
        // Its own test checks the hash; here it would change with every
        // edit of the derivation file.
        ".provenance.derivation_sha256" => "[sha256]",
        ".scenes[].arithmetic.candidates[].ns_per_eval" => "[ns]",
        // The trade figure's caption quotes a measured time.
        ".figures[].caption" => insta::dynamic_redaction(|value, _| {
            let text = value.as_str().unwrap_or_default().to_string();
            if text.contains(" ns.") { "[caption with timings]".into() } else { value }
        }),
        // Notes quote timings of alternative paths.
        ".trade[].note" => insta::dynamic_redaction(|value, _| {
            let text = value.as_str().unwrap_or_default().to_string();
            if text.contains(" ns") { "[note with timings]".into() } else { value }
        }),
    });
}

#[test]
fn the_page_says_when_with_what_and_from_which_file_it_was_made() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    assert!(quick_report(&out, &[]).status.success());
    let html = read(out.join("index.html"));
    let json: serde_json::Value =
        serde_json::from_str(&read(out.join("report.json"))).expect("parses");
    let p = &json["provenance"];
    // The built-in note is the repository's derivation file.
    let note = read(Path::new(env!("CARGO_MANIFEST_DIR")).join("derivation/surface-tension.deriv"));
    let hash = dtcheck::report::provenance::sha256_hex(note.as_bytes());
    assert_eq!(p["derivation_sha256"], hash.as_str());
    assert!(html.contains(&hash), "the page lacks the file's hash");
    for key in [
        "date",
        "commit",
        "rustc",
        "gmp",
        "mpfr",
        "cpu",
        "command_line",
    ] {
        let value = p[key].as_str().unwrap_or_default();
        assert!(!value.is_empty(), "{key} is empty");
        let shown = value.replace('\'', "&#x27;");
        assert!(html.contains(&shown), "the page lacks {key} {value:?}");
    }
    assert!(p["date"].as_str().unwrap().ends_with(" UTC"));
    assert!(p["rustc"].as_str().unwrap().starts_with("rustc "));
    assert!(p["command_line"].as_str().unwrap().contains("report --out"));
    let dotted = |v: &serde_json::Value| {
        v.as_str()
            .unwrap()
            .split('.')
            .all(|n| n.parse::<u32>().is_ok())
    };
    assert!(dotted(&p["gmp"]) && dotted(&p["mpfr"]));
    // Each step names its line, and that line of the file declares it.
    let lines: Vec<&str> = note.lines().collect();
    let steps = p["step_lines"].as_array().expect("step lines");
    assert_eq!(
        steps.len(),
        json["verify"]["steps"].as_array().unwrap().len()
    );
    for s in steps {
        let (id, line) = (s[0].as_str().unwrap(), s[1].as_u64().unwrap() as usize);
        assert!(
            lines[line - 1].split_whitespace().take(2).eq(["step", id]),
            "line {line} is {:?}, not step {id}",
            lines[line - 1]
        );
        assert!(html.contains(&format!("<dt>source</dt><dd>line {line} of <code>")));
    }
    // The note is cited.
    assert!(html.contains("<cite>Time step criterion for surface tension applications</cite>"));
}

/// The text a reader sees: tags, and the copyable `annotation`s of
/// formulas, left out.
fn visible_text(html: &str) -> String {
    let body = &html[html.find("<body").unwrap_or(0)..];
    let mut out = String::new();
    let mut rest = body;
    while let Some(i) = rest.find('<') {
        out.push_str(&rest[..i]);
        rest = &rest[i..];
        if rest.starts_with("<annotation") {
            let end = rest.find("</annotation>").expect("closed annotation");
            rest = &rest[end + "</annotation>".len()..];
        } else {
            let end = rest.find('>').expect("closed tag");
            rest = &rest[end + 1..];
        }
    }
    out.push_str(rest);
    out.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

#[test]
fn the_page_speaks_to_a_teacher() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    assert!(quick_report(&out, &[]).status.success());
    let html = read(out.join("index.html"));
    let text = visible_text(&html);
    // A glossary of the words and signs the page uses.
    let glossary = &html[html.find("<dl class=\"glossary\">").expect("a glossary")..];
    let glossary = &glossary[..glossary.find("</dl>").expect("closed")];
    for word in [
        "⋈",
        "one-way",
        "unconstrained",
        "certificate",
        "ulp",
        "given",
    ] {
        assert!(glossary.contains(word), "the glossary lacks {word}");
        assert!(text.contains(word), "{word} is explained but not used");
    }
    // No internal names of the program.
    for name in [
        "::",
        "<f64>",
        "<f32>",
        "dt_batch",
        "Workspace",
        "Naive",
        "Scaled",
    ] {
        assert!(!text.contains(name), "the page shows {name}");
    }
    // A finding says each reason once.
    for finding in html.split("<div class=\"finding ").skip(1) {
        let finding = visible_text(&finding[..finding.find("</div>\n").unwrap_or(finding.len())]);
        let reasons: Vec<&str> = finding.split("; ").collect();
        for (i, r) in reasons.iter().enumerate() {
            let r = r.trim_start_matches(|c: char| c == '(' || c.is_ascii_digit() || c == '.');
            assert!(
                r.len() < 20 || !reasons[i + 1..].iter().any(|s| s.ends_with(r)),
                "a finding repeats {r:?}"
            );
        }
        assert!(
            finding.matches("cannot show that").count() <= 2,
            "{finding}"
        );
    }
    // DOIs are links to themselves.
    let dois = html.matches("doi <a href=\"https://doi.org/10.").count();
    assert!(dois >= 2, "{dois} DOI links");
    assert!(!text.contains("doi 10.") || html.matches("doi 10.").count() == 0);
    // A sketch of the set-up, with its quantities named.
    let sketch = &html[html.find("<figure class=\"sketch\"").expect("a sketch")..];
    let sketch = &sketch[..sketch.find("</figure>").expect("closed")];
    assert!(sketch.contains("<svg"));
    for label in [
        ">D<",
        ">H<",
        "·<tspan font-style=\"italic\">H<",
        "flat free surface",
    ] {
        assert!(sketch.contains(label), "the sketch lacks {label}");
    }
}
