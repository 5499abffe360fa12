//! The report as a reader sees it: rendered by a real headless Chromium at
//! a desktop width (1366 px) and a phone width (360 px), and printed to
//! PDF on A4. The test asserts what a person would check by eye:
//!
//! - the page never scrolls sideways on the phone;
//! - every image loaded, and the formulas are drawn with the embedded maths
//!   font;
//! - the radical of (1.9) stretches over its radicand (measured in the
//!   pixels of a screenshot, not in the layout boxes);
//! - every display formula fits the A4 text column when printed, and the
//!   PDF has bookmarks.
//!
//! Screenshots and the PDF go to `reports/checks/` for a person to look at.
//! Chromium is the Debian package `chromium`; `scripts/ensure-build-deps`
//! installs it (`make test` runs that first). When it is missing and cannot
//! be installed (not root and no sudo, or no apt-get) the test says so and
//! skips; in every other case a missing browser is a failure.

#[path = "common/chromium.rs"]
mod chromium;

use chromium::Browser;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The exit status of `scripts/ensure-build-deps --browser` when the
/// browser cannot be installed on this machine.
const CANNOT_INSTALL: i32 = 3;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The browser, installed first if need be; `None` (with the reason
/// printed) only when it cannot be installed here.
fn browser_binary() -> Option<PathBuf> {
    if let Some(b) = chromium::find() {
        return Some(b);
    }
    let script = root().join("scripts/ensure-build-deps");
    let status = Command::new(&script)
        .arg("--browser")
        .status()
        .unwrap_or_else(|e| panic!("{}: {e}", script.display()));
    if status.code() == Some(CANNOT_INSTALL) {
        eprintln!(
            "SKIPPED the browser test: Chromium is not installed and cannot be installed here \
             (see the message above); install the Debian package `chromium` to run it"
        );
        return None;
    }
    assert!(
        status.success(),
        "scripts/ensure-build-deps --browser failed: {status}"
    );
    Some(chromium::find().expect("chromium is on the PATH after installing it"))
}

fn checks_dir() -> PathBuf {
    let dir = root().join("reports/checks");
    std::fs::create_dir_all(&dir).expect("reports/checks can be created");
    dir
}

/// The vertical extent, in pixels, of the dark pixels of a PNG.
fn ink_height(png_bytes: &[u8]) -> usize {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut pixels).expect("a frame");
    let channels = info.color_type.samples();
    let (width, height) = (info.width as usize, info.height as usize);
    let dark_row = |y: usize| {
        (0..width).any(|x| {
            let p = &pixels[(y * width + x) * channels..][..3];
            (u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) < 3 * 110
        })
    };
    let rows: Vec<usize> = (0..height).filter(|&y| dark_row(y)).collect();
    match (rows.first(), rows.last()) {
        (Some(a), Some(b)) => b - a + 1,
        _ => 0,
    }
}

/// Screenshots of the whole page, 2400 px at a time, as `NAME-01.png`, ….
fn save_pages(b: &mut Browser, dir: &Path, name: &str, width: f64, height: f64) {
    const SLICE: f64 = 2400.0;
    for old in std::fs::read_dir(dir).expect("checks dir").flatten() {
        let file = old.file_name().to_string_lossy().to_string();
        if file.starts_with(&format!("{name}-")) && file.ends_with(".png") {
            let _ = std::fs::remove_file(old.path());
        }
    }
    let mut y = 0.0;
    let mut n = 1;
    while y < height {
        let shot = b
            .screenshot((0.0, y, width, SLICE.min(height - y)))
            .expect("a screenshot");
        std::fs::write(dir.join(format!("{name}-{n:02}.png")), shot).expect("write");
        y += SLICE;
        n += 1;
    }
}

fn make_report(out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_dtcheck"))
        .args(["report", "--out"])
        .arg(out)
        .args(["--bench-points", "512", "--mutants", "24"])
        .output()
        .expect("the binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Elements that stick out of the page to the right, outside any box that
/// scrolls: what makes a page scroll sideways.
const OVERFLOWING: &str = r#"(() => {
  const width = document.documentElement.clientWidth;
  const scrolls = e => { for (let p = e.parentElement; p; p = p.parentElement) {
    const s = getComputedStyle(p).overflowX; if (s === 'auto' || s === 'scroll' || s === 'hidden') return true; }
    return false; };
  const out = [];
  for (const e of document.querySelectorAll('body *')) {
    const r = e.getBoundingClientRect();
    if (r.width > 0 && r.right > width + 0.5 && !scrolls(e))
      out.push(e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') + (e.className && e.className.baseVal === undefined ? '.' + e.className : '') + ' right=' + Math.round(r.right));
  }
  return { scrollWidth: document.documentElement.scrollWidth, width, out: out.slice(0, 12) };
})()"#;

/// Display formulas wider than the page's text column, when printed (the
/// viewport is that column).
const TOO_WIDE: &str = r#"(() => {
  const column = { left: 0, right: document.documentElement.clientWidth, width: document.documentElement.clientWidth };
  const out = [];
  if (document.documentElement.scrollWidth > column.width + 0.5) {
    // The innermost elements that stick out: those with no child that does.
    const out_of = e => e.getBoundingClientRect().right > column.right + 0.5;
    const wide = Array.from(document.querySelectorAll('main *'))
      .filter(e => out_of(e) && !Array.from(e.children).some(out_of))
      .map(e => e.tagName.toLowerCase() + '.' + e.className + ' in #' + (e.closest('[id]') || {}).id + ' ' + Math.round(e.getBoundingClientRect().right));
    out.push('the page is ' + document.documentElement.scrollWidth + ' px wide: ' + wide.slice(0, 8).join(', '));
  }
  for (const m of document.querySelectorAll('math[display="block"]')) {
    const r = m.getBoundingClientRect();
    const inner = Math.max(r.width, m.scrollWidth);
    if (r.left < column.left - 0.5 || r.left + inner > column.right + 0.5) {
      const owner = m.closest('[id]');
      out.push((owner ? owner.id : '?') + ': ' + Math.round(inner) + ' px in ' + Math.round(column.width));
    }
  }
  return { column: column.width, count: document.querySelectorAll('math[display="block"]').length, out };
})()"#;

#[test]
fn the_report_reads_in_a_real_browser_on_a_desktop_a_phone_and_paper() {
    let Some(binary) = browser_binary() else {
        return;
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("report");
    make_report(&out);
    let url = format!("file://{}", out.join("index.html").display());
    let checks = checks_dir();
    let mut b = Browser::launch(&binary).expect("chromium starts");

    // Desktop.
    b.viewport(1366, 900, false).expect("viewport");
    b.open(&url).expect("the page loads");
    let images = b
        .evaluate(
            "Array.from(document.images).map(i => ({ src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 }))",
        )
        .expect("images");
    let images = images.as_array().expect("a list");
    assert!(
        images.len() >= 10,
        "the figures are on the page: {images:?}"
    );
    let broken: Vec<_> = images.iter().filter(|i| i["ok"] != true).collect();
    assert!(broken.is_empty(), "images that did not load: {broken:?}");
    let objects = b
        .evaluate("Array.from(document.querySelectorAll('object')).filter(o => !o.contentDocument && !o.getSVGDocument?.()).length")
        .expect("objects");
    assert_eq!(objects, json!(0), "every <object> loaded");

    // The formulas are drawn with the embedded font, not a fallback.
    let font = b
        .evaluate(
            "Array.from(document.fonts).filter(f => f.family.replace(/\"/g, '') === 'Latin Modern Math').map(f => f.status)",
        )
        .expect("fonts");
    assert_eq!(font, json!(["loaded"]), "the embedded maths font loads");
    b.call("DOM.enable", json!({})).expect("DOM");
    b.call("CSS.enable", json!({})).expect("CSS");
    let document = b
        .call("DOM.getDocument", json!({ "depth": 0 }))
        .expect("document");
    let mi = b
        .call(
            "DOM.querySelector",
            json!({ "nodeId": document["root"]["nodeId"], "selector": "#step-1\\.9 math mi" }),
        )
        .expect("an identifier of (1.9)");
    let fonts = b
        .call(
            "CSS.getPlatformFontsForNode",
            json!({ "nodeId": mi["nodeId"] }),
        )
        .expect("platform fonts");
    let families: Vec<&str> = fonts["fonts"]
        .as_array()
        .expect("fonts")
        .iter()
        .filter_map(|f| f["familyName"].as_str())
        .collect();
    assert_eq!(
        families,
        ["Latin Modern Math"],
        "the glyphs of (1.9) come from the embedded font"
    );

    // The radical of (1.9): its glyph (left of the radicand) is as tall as
    // the radicand, several times the height of a letter.
    let geometry = b
        .evaluate(
            r#"(() => {
      const root = document.querySelector('#step-1\\.9 math msqrt');
      root.scrollIntoView({ block: 'center' });
      const r = root.getBoundingClientRect();
      const radicand = root.firstElementChild.getBoundingClientRect();
      const letter = root.querySelector('mi').getBoundingClientRect();
      return { x: r.left + window.scrollX, y: r.top + window.scrollY, glyph: radicand.left - r.left,
               height: r.height, letter: letter.height, width: r.width };
    })()"#,
        )
        .expect("the root's geometry");
    let g = |k: &str| {
        geometry[k]
            .as_f64()
            .unwrap_or_else(|| panic!("{k} in {geometry}"))
    };
    assert!(
        g("glyph") > 2.0,
        "the radical sits left of its radicand: {geometry}"
    );
    let strip = b
        .screenshot((g("x"), g("y") - 4.0, g("glyph"), g("height") + 8.0))
        .expect("a screenshot of the radical");
    std::fs::write(checks.join("radical-1.9.png"), &strip).expect("write");
    let whole = b
        .screenshot((
            g("x") - 200.0,
            g("y") - 40.0,
            g("width") + 400.0,
            g("height") + 80.0,
        ))
        .expect("a screenshot of (1.9)");
    std::fs::write(checks.join("equation-1.9.png"), &whole).expect("write");
    let ink = ink_height(&strip) as f64;
    assert!(
        ink > 2.0 * g("letter"),
        "the √ of (1.9) is {ink} px tall, its radicand's letters {} px: it does not stretch",
        g("letter")
    );

    let height = b
        .evaluate("document.documentElement.scrollHeight")
        .expect("height")
        .as_f64()
        .expect("a number");
    save_pages(&mut b, &checks, "desktop-1366", 1366.0, height);
    // What a reader sees on opening (1.9), the contents beside it.
    b.evaluate("document.getElementById('step-1.9').scrollIntoView({ block: 'center' })")
        .expect("scroll");
    let seen = b.viewport_screenshot().expect("viewport screenshot");
    std::fs::write(checks.join("desktop-1366-at-1.9.png"), seen).expect("write");

    // Dark mode, for a person to look at.
    b.call(
        "Emulation.setEmulatedMedia",
        json!({ "features": [{ "name": "prefers-color-scheme", "value": "dark" }] }),
    )
    .expect("dark mode");
    let dark = b
        .screenshot((0.0, 0.0, 1366.0, 1600.0))
        .expect("dark screenshot");
    std::fs::write(checks.join("dark-1366.png"), dark).expect("write");
    b.call(
        "Emulation.setEmulatedMedia",
        json!({ "features": [{ "name": "prefers-color-scheme", "value": "light" }] }),
    )
    .expect("light mode");

    // Phone: nothing sticks out; wide formulas and tables scroll in place.
    b.viewport(360, 740, true).expect("viewport");
    b.open(&url).expect("the page loads");
    let overflow = b.evaluate(OVERFLOWING).expect("overflow");
    assert_eq!(
        overflow["scrollWidth"], overflow["width"],
        "the page scrolls sideways at 360 px: {overflow}"
    );
    assert_eq!(
        overflow["out"],
        json!([]),
        "elements stick out at 360 px: {overflow}"
    );
    let height = b
        .evaluate("document.documentElement.scrollHeight")
        .expect("height")
        .as_f64()
        .expect("a number");
    save_pages(&mut b, &checks, "phone-360", 360.0, height);

    // Paper: laid out at the width of the A4 text column, every display
    // formula fits it; the PDF has bookmarks.
    b.call("Emulation.setEmulatedMedia", json!({ "media": "print" }))
        .expect("print media");
    // A4 is 210 mm wide; the page's @page margins leave 178 mm, at 96 px per inch.
    let column = (178.0 / 25.4 * 96.0_f64).floor() as u32;
    b.viewport(column, 1000, false).expect("viewport");
    b.open(&url).expect("the page loads");
    let wide = b.evaluate(TOO_WIDE).expect("formula widths");
    assert!(
        wide["count"].as_u64().unwrap_or(0) > 20,
        "display formulas found: {wide}"
    );
    assert_eq!(
        wide["out"],
        json!([]),
        "display formulas wider than the A4 column: {wide}"
    );
    b.call("Emulation.setEmulatedMedia", json!({ "media": "" }))
        .expect("screen media");
    b.viewport(1366, 900, false).expect("viewport");
    b.open(&url).expect("the page loads");
    let pdf = b.pdf().expect("print to PDF");
    std::fs::write(checks.join("report.pdf"), &pdf).expect("write");
    assert!(pdf.starts_with(b"%PDF-"), "a PDF");
    let text = String::from_utf8_lossy(&pdf);
    let outline = text
        .split("/Type /Outlines")
        .nth(1)
        .expect("the PDF has bookmarks (an outline)");
    let entries: usize = outline
        .split("/Count ")
        .nth(1)
        .and_then(|c| c.split(|ch: char| !ch.is_ascii_digit()).next())
        .and_then(|c| c.parse().ok())
        .expect("the outline counts its entries");
    assert!(
        entries >= 8 + 25,
        "the bookmarks list the sections and the steps: {entries} entries"
    );
    assert!(
        text.matches("/Type /Page").count() + text.matches("/Type/Page").count() > 5,
        "the PDF has pages"
    );
}
