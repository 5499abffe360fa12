//! The report's figures: in the page each figure has a numbered caption
//! that carries its title, so the images leave the title out; `--titles`
//! draws it into the SVG and PNG for figures used on their own. Every figure
//! is written as SVG, PNG and PDF, and the page links all three.

use std::path::Path;
use std::process::Command;

fn report(out: &Path, extra: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["report", "--out"])
        .arg(out)
        .args(["--bench-points", "512", "--mutants", "24"])
        .args(extra)
        .output()
        .expect("the binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn read(path: impl AsRef<Path>) -> String {
    std::fs::read_to_string(path.as_ref()).expect("readable")
}

/// Each figure of `report.json`: (SVG path, title).
fn figures(out: &Path) -> Vec<(String, String)> {
    let json: serde_json::Value =
        serde_json::from_str(&read(out.join("report.json"))).expect("json");
    json["figures"]
        .as_array()
        .expect("figures")
        .iter()
        .map(|f| {
            (
                f["svg"].as_str().expect("svg").to_string(),
                f["title"].as_str().expect("title").to_string(),
            )
        })
        .collect()
}

fn svg_text(title: &str) -> String {
    title
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('\'', "&apos;")
}

#[test]
fn figures_in_the_page_are_numbered_and_captioned_and_drawn_without_titles() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    report(&out, &[]);
    let html = read(out.join("index.html"));
    let figures = figures(&out);
    assert!(figures.len() >= 10);
    for (i, (svg, title)) in figures.iter().enumerate() {
        let image = read(out.join(svg));
        assert!(!image.contains(&svg_text(title)), "{svg} draws its title");
        let caption = format!("<strong>Figure {}.</strong></a> <strong>", i + 1);
        assert!(
            html.contains(&caption),
            "figure {} has no numbered caption",
            i + 1
        );
    }
}

#[test]
fn every_figure_is_written_and_linked_as_svg_png_and_pdf() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    report(&out, &[]);
    let html = read(out.join("index.html"));
    let json: serde_json::Value =
        serde_json::from_str(&read(out.join("report.json"))).expect("json");
    let figures = json["figures"].as_array().expect("figures");
    assert!(figures.len() >= 10);
    for f in figures {
        for (format, magic) in [
            ("svg", &b"<svg"[..]),
            ("png", b"\x89PNG"),
            ("pdf", b"%PDF-"),
        ] {
            let path = f[format].as_str().expect("a path");
            assert!(path.ends_with(&format!(".{format}")), "{path}");
            let bytes = std::fs::read(out.join(path)).expect("the file is written");
            assert!(bytes.starts_with(magic), "{path} is not {format}");
            assert!(
                html.contains(&format!("<a href=\"{path}\">{}</a>", format.to_uppercase())),
                "the page does not link {path}"
            );
        }
    }
    // Every figure written, the stability section's included, is linked
    // in all three formats.
    let mut stems = 0;
    for entry in std::fs::read_dir(out.join("figures"))
        .expect("figures")
        .flatten()
    {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".svg") else {
            continue;
        };
        stems += 1;
        for format in ["svg", "png", "pdf"] {
            let path = format!("figures/{stem}.{format}");
            assert!(out.join(&path).is_file(), "{path} is not written");
            assert!(
                html.contains(&format!("<a href=\"{path}\">{}</a>", format.to_uppercase())),
                "the page does not link {path}"
            );
        }
    }
    assert!(
        stems > figures.len(),
        "the stability figures are among them"
    );
}

#[test]
fn titles_puts_the_titles_into_the_images() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    report(&out, &["--titles"]);
    for (svg, title) in figures(&out) {
        assert!(
            read(out.join(&svg)).contains(&svg_text(&title)),
            "{svg} lacks its title"
        );
    }
}

#[test]
fn the_speed_table_and_figure_show_the_spread_of_the_timings() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    report(&out, &[]);
    let json: serde_json::Value =
        serde_json::from_str(&read(out.join("report.json"))).expect("json");
    let html = read(out.join("index.html"));
    for row in json["trade"].as_array().expect("trade rows") {
        let median = row["ns_per_eval"].as_f64().expect("a median");
        let spread = row["ns_spread"].as_array().expect("a spread");
        let (lo, hi) = (spread[0].as_f64().unwrap(), spread[1].as_f64().unwrap());
        assert!(lo <= median && median <= hi, "{row}");
        assert!(
            html.contains(&format!("<span class=\"spread\">{lo:.1}–{hi:.1}</span>")),
            "the table lacks {}'s spread",
            row["arith"]
        );
    }
    let trade = json["figures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["id"] == "speed-accuracy")
        .expect("the trade figure");
    assert!(trade["caption"]
        .as_str()
        .unwrap()
        .contains("fastest to the slowest"));
}
