//! Every figure builder renders to SVG and PNG with its labels, and the
//! numbers drawn are the ones the formulas give.
//!
//! Set `DTCHECK_FIGURE_DIR` to a directory to also write each figure there
//! as `NAME.svg` and `NAME.png`, for looking at them.

use dtcheck::criterion::Params;
use dtcheck::figures::{
    approach_at_precisions, correction_precision, scenes_against_spacing, CorrectionPoint,
    ScenePoints,
};
use dtcheck::figures::{
    binary64_extremes, binary64_sweep, dt_against_spacing, dt_against_viscosity, log_space,
    published_comparison, render_pdf, render_pdf_with, render_png, render_png_with, render_svg,
    render_svg_with, speed_accuracy, text_layout, universal_curve, universal_ratio, Axis,
    Captioned, Figure, FigureError, Options, Style, TextRole, TradePoint, PALETTE, TRADE_RANGE,
};
use dtcheck::physics::{fluid, Criterion, Fluid, Scheme};

fn fluids(names: &[&str]) -> Vec<&'static Fluid> {
    names.iter().map(|n| fluid(n).unwrap()).collect()
}

fn trade_points() -> Vec<TradePoint> {
    // A `dtcheck bench --points 4096` run on a busy 2-core machine
    // (arith, ns per evaluation, max ulp, mean ulp).
    [
        ("f32", 14.85, 8.995782383920483e15, 1.7774907823767578e15),
        (
            "f64-naive",
            11.67,
            8.98308798330699e15,
            4.9852007801183694e14,
        ),
        ("f64", 29.42, 1.7439771604028487, 0.3528264294844245),
        ("dd", 81.43, 0.45378889949630935, 0.00047036565057221875),
        ("correct", 87.15, 0.4997569536095557, 0.25119655642113325),
        ("mpfr:53", 386.25, 2.6973865159587516, 0.4658879580286476),
        (
            "mpfr:64",
            459.95,
            0.0011442572688239862,
            0.00021921894399942873,
        ),
        (
            "mpfr:128",
            589.80,
            6.320587395005965e-23,
            1.1498488687546147e-23,
        ),
        (
            "mpfr:256",
            740.76,
            1.5338012683466883e-61,
            2.8547904712159653e-62,
        ),
        (
            "mpfr:1024",
            1325.02,
            6.703402485762261e-293,
            1.763166712495457e-293,
        ),
        ("mpfr:4096", 4358.63, 0.0, 0.0),
        ("interval:53", 555.81, 7.032133031422586, 3.348023600240929),
        (
            "interval:128",
            961.95,
            1.7252201403611101e-22,
            7.715177585253005e-23,
        ),
        (
            "rug-plain:53",
            389.17,
            2.363576171642282,
            0.4648624088735544,
        ),
    ]
    .into_iter()
    .map(|(a, ns, max, mean)| TradePoint {
        arith: a.to_string(),
        ns_per_eval: ns,
        // Chunks a fifth faster and half slower than the median.
        ns_spread: Some((ns * 0.8, ns * 1.5)),
        max_ulp: max,
        mean_ulp: mean,
    })
    .collect()
}

fn sweep_base() -> Params {
    let glycerol = fluid("glycerol").unwrap();
    Scheme::default().params(glycerol, 1e-2).unwrap()
}

/// Points shaped like the report's water-like approach to a limit: the
/// correction `corr(η)` of Δt = `dt(η)`, as arithmetics with unit
/// round-offs 2⁻⁵³, 2⁻⁵³, 2⁻¹⁰⁶, 2⁻¹²⁸ and 2⁻²⁵⁶ resolve it.
fn approach_points(
    etas: &[f64],
    dt: impl Fn(f64) -> f64,
    corr: impl Fn(f64) -> f64,
) -> Vec<CorrectionPoint> {
    let units = [
        ("f64-naive", 2f64.powi(-53)),
        ("f64", 2f64.powi(-53)),
        ("dd", 2f64.powi(-106)),
        ("mpfr:128", 2f64.powi(-128)),
        ("mpfr:256", 2f64.powi(-256)),
    ];
    etas.iter()
        .map(|&eta| {
            let noise = |u: f64| u * dt(eta);
            CorrectionPoint {
                eta,
                errors: units
                    .iter()
                    .map(|(a, u)| (a.to_string(), noise(*u) / corr(eta)))
                    .collect(),
                exact: corr(eta),
                computed: units
                    .iter()
                    .map(|(a, u)| (a.to_string(), corr(eta).max(noise(*u))))
                    .collect(),
            }
        })
        .collect()
}

/// The report's figures of the approaches to η → 0 and η → ∞.
fn approach_figures() -> Vec<(&'static str, Captioned)> {
    let small: Vec<f64> = (0..=12).map(|k| 10f64.powi(-2 - 4 * k)).collect();
    let large: Vec<f64> = (0..=8).map(|k| 10f64.powi(2 + 4 * k)).collect();
    let (b, root_c) = (6.9e-3, 1.3e-3);
    let zero = approach_points(&small, |_| root_c, |eta| b * eta / 2.0);
    let infinity = approach_points(&large, |eta| b * eta, |eta| root_c * root_c / (b * eta));
    vec![
        (
            "approach-eta-to-zero",
            approach_at_precisions(&zero, "η → 0", "Δt − √c"),
        ),
        (
            "approach-eta-to-infinity",
            approach_at_precisions(&infinity, "η → ∞", "Δt − b"),
        ),
        (
            "limit-eta-to-zero",
            correction_precision(&zero, "η → 0", "Δt − √c"),
        ),
        (
            "limit-eta-to-infinity",
            correction_precision(&infinity, "η → ∞", "Δt − b"),
        ),
    ]
}

/// The scenes figure for the example scenes' spacings.
fn scenes_figure() -> Captioned {
    // Capillary-regime steps, Δt ∝ H^{3/2}, a factor apart per scene.
    let scenes: Vec<ScenePoints> = [
        ("water droplet", 1.0),
        ("glycerol film", 3.0),
        ("mercury", 0.5),
    ]
    .iter()
    .map(|(name, k)| ScenePoints {
        name: name.to_string(),
        points: log_space(1e-6, 1e-2, 5)
            .into_iter()
            .map(|h| (h, k * 1e-3 * (h / 1e-3f64).powf(1.5)))
            .collect(),
    })
    .collect();
    scenes_against_spacing(&scenes)
}

/// Every figure of the report, with data shaped like the report's.
fn report_figures() -> Vec<(&'static str, Captioned)> {
    let mut all = all_figures();
    all.extend(approach_figures());
    all.push(("scenes", scenes_figure()));
    all.extend(stability_figures());
    all
}

/// The two figures of the stability section, from the note's schemes.
fn stability_figures() -> Vec<(&'static str, Captioned)> {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivation/surface-tension.deriv"
    ))
    .unwrap();
    let derivation = dtcheck::syntax::parse(&source).unwrap();
    let report = dtcheck::model::analyse(&derivation, &dtcheck::check::Options::default())
        .expect("the note declares schemes");
    let figures = dtcheck::report::stability::figures(&report);
    assert_eq!(figures.len(), 2);
    figures
        .into_iter()
        .map(|(name, c)| (&*Box::leak(name.into_boxed_str()), c))
        .collect()
}

/// Every builder with the report's defaults, by file name.
fn all_figures() -> Vec<(&'static str, Captioned)> {
    let scheme = Scheme::default();
    let four = fluids(&["water", "glycerol", "mercury", "liquid-steel"]);
    let sweep = binary64_sweep(&sweep_base(), 1e-300, 1e300, 121);
    vec![
        ("universal", universal_curve(&four, &scheme, (1e-9, 1e-1))),
        (
            "dt-vs-spacing",
            dt_against_spacing(&four, &scheme, (1e-9, 1e-1)),
        ),
        (
            "dt-vs-viscosity",
            dt_against_viscosity(fluid("water").unwrap(), &scheme, 1e-4, (1e-6, 1e3)),
        ),
        (
            "speed-accuracy",
            speed_accuracy(&trade_points(), Some(4096)),
        ),
        ("binary64-extremes", binary64_extremes(&sweep)),
        (
            "published",
            published_comparison(&fluids(&["water", "glycerol"]), &scheme, (1e-6, 1e-2)),
        ),
    ]
}

fn axis_and_legend_strings(fig: &Figure) -> Vec<String> {
    let mut s = vec![fig.x.label.clone(), fig.y.label.clone(), fig.title.clone()];
    s.extend(
        fig.series
            .iter()
            .filter(|s| !s.label.is_empty())
            .map(|s| s.label.clone()),
    );
    s
}

/// What the SVG backend writes for a text: XML-escaped.
fn escaped(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

#[test]
fn every_figure_renders_to_svg_with_its_labels() {
    for (name, c) in all_figures() {
        let svg = render_svg(&c.figure).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        for label in axis_and_legend_strings(&c.figure) {
            assert!(svg.contains(&escaped(&label)), "{name}: {label:?} missing");
        }
        assert!(!c.caption.is_empty(), "{name}");
        if let Ok(dir) = std::env::var("DTCHECK_FIGURE_DIR") {
            std::fs::write(format!("{dir}/{name}.svg"), &svg).unwrap();
            std::fs::write(format!("{dir}/{name}.txt"), &c.caption).unwrap();
        }
    }
}

/// The numbers of every `points="…"` list of an SVG.
fn polyline_coordinates(svg: &str) -> Vec<f64> {
    svg.split("points=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .flat_map(|p| p.split([' ', ',']).filter_map(|n| n.parse::<f64>().ok()))
        .collect()
}

#[test]
fn svg_coordinates_have_sub_pixel_resolution() {
    for (name, c) in all_figures() {
        let svg = render_svg(&c.figure).unwrap();
        // Shown at 800 × 500, drawn in tenths of a pixel.
        assert!(
            svg.starts_with("<svg width=\"800\" height=\"500\" viewBox=\"0 0 8000 5000\""),
            "{name}: {}",
            &svg[..80]
        );
        let coordinates = polyline_coordinates(&svg);
        assert!(coordinates.len() > 100, "{name}");
        // A curve's vertices fall between whole pixels (multiples of 10).
        let between = coordinates.iter().filter(|v| *v % 10.0 != 0.0).count();
        assert!(
            between * 2 > coordinates.len(),
            "{name}: only {between} of {} coordinates are off the pixel grid",
            coordinates.len()
        );
    }
}

#[test]
fn svg_text_names_the_font_png_text_is_drawn_with() {
    for (name, c) in all_figures() {
        let svg = render_svg(&c.figure).unwrap();
        let families: std::collections::BTreeSet<&str> = svg
            .split("font-family=\"")
            .skip(1)
            .filter_map(|s| s.split('"').next())
            .collect();
        assert_eq!(
            families.into_iter().collect::<Vec<_>>(),
            ["DejaVu Sans, sans-serif"],
            "{name}"
        );
    }
}

#[test]
fn a_figure_for_a_page_leaves_its_title_to_the_caption() {
    for (name, c) in all_figures() {
        let untitled = Options { title: false };
        let svg = render_svg_with(&c.figure, untitled).unwrap();
        assert!(
            !svg.contains(&escaped(&c.figure.title)),
            "{name}: the title is drawn"
        );
        for label in axis_and_legend_strings(&c.figure)
            .iter()
            .filter(|l| **l != c.figure.title)
        {
            assert!(svg.contains(&escaped(label)), "{name}: {label:?} missing");
        }
        let titled = render_svg(&c.figure).unwrap();
        assert!(titled.contains(&escaped(&c.figure.title)), "{name}");
        // The PNG without a title differs from the one with it.
        assert_ne!(
            render_png_with(&c.figure, untitled).unwrap(),
            render_png(&c.figure).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn every_figure_renders_to_a_png_of_slide_size() {
    for (name, c) in all_figures() {
        let png = render_png(&c.figure).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        assert!(png.len() > 20_000, "{name}: only {} bytes", png.len());
        // IHDR: width and height follow the signature and chunk header.
        let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
        assert_eq!((w, h), (1600, 1000), "{name}");
        if let Ok(dir) = std::env::var("DTCHECK_FIGURE_DIR") {
            std::fs::write(format!("{dir}/{name}.png"), &png).unwrap();
        }
    }
}

/// The values of every `/Key [a b c d]` array of a PDF's object headers
/// (which svg2pdf writes uncompressed).
fn pdf_arrays(pdf: &[u8], key: &str) -> Vec<Vec<f64>> {
    let text = String::from_utf8_lossy(pdf);
    text.split(&format!("/{key} ["))
        .skip(1)
        .filter_map(|s| s.split(']').next())
        .map(|a| {
            a.split_whitespace()
                .filter_map(|n| n.parse().ok())
                .collect()
        })
        .collect()
}

fn count(pdf: &[u8], needle: &str) -> usize {
    String::from_utf8_lossy(pdf).matches(needle).count()
}

#[test]
fn every_figure_renders_to_a_one_page_vector_pdf_with_its_font_embedded() {
    for (name, c) in all_figures() {
        for pdf in [
            render_pdf(&c.figure).unwrap(),
            render_pdf_with(&c.figure, Options { title: false }).unwrap(),
        ] {
            assert!(pdf.starts_with(b"%PDF-"), "{name}");
            assert!(
                pdf.ends_with(b"%%EOF") || pdf.ends_with(b"%%EOF\n"),
                "{name}"
            );
            assert_eq!(count(&pdf, "/Type /Page\n"), 1, "{name}: one page");
            // 800 × 500 CSS pixels at 96 per inch.
            assert_eq!(
                pdf_arrays(&pdf, "MediaBox"),
                [vec![0.0, 0.0, 600.0, 375.0]],
                "{name}"
            );
            // Text stays text, in DejaVu Sans, with the font's glyphs in the
            // file; nothing is rasterised.
            assert!(count(&pdf, "/FontFile2") >= 1, "{name}: no embedded font");
            assert!(count(&pdf, "DejaVuSans") >= 1, "{name}: not DejaVu Sans");
            assert_eq!(count(&pdf, "/Subtype /Image"), 0, "{name}: raster image");
        }
        if let Ok(dir) = std::env::var("DTCHECK_FIGURE_DIR") {
            std::fs::write(format!("{dir}/{name}.pdf"), render_pdf(&c.figure).unwrap()).unwrap();
        }
    }
}

fn overlap(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn inside(a: &[f64; 4], r: &[f64; 4]) -> bool {
    a[0] >= r[0] && a[2] <= r[2] && a[1] >= r[1] && a[3] <= r[3]
}

#[test]
fn no_two_texts_of_a_figure_overlap_and_labels_on_the_data_stay_in_the_plot() {
    for (name, c) in report_figures() {
        for title in [false, true] {
            let layout = text_layout(&c.figure, Options { title }).unwrap();
            let canvas = [0.0, 0.0, layout.canvas[0], layout.canvas[1]];
            let texts: Vec<_> = layout.texts.iter().filter(|t| !t.text.is_empty()).collect();
            assert!(texts.len() > 10, "{name}: only {} texts", texts.len());
            for (i, a) in texts.iter().enumerate() {
                assert!(
                    inside(&a.bounds, &canvas),
                    "{name}: {:?} {:?} leaves the canvas",
                    a.text,
                    a.bounds
                );
                if matches!(a.role, TextRole::Annotation | TextRole::Legend) {
                    assert!(
                        inside(&a.bounds, &layout.plot) || a.role == TextRole::Legend,
                        "{name}: label {:?} {:?} is outside the plot {:?}",
                        a.text,
                        a.bounds,
                        layout.plot
                    );
                }
                for b in &texts[i + 1..] {
                    assert!(
                        !overlap(&a.bounds, &b.bounds),
                        "{name} (title {title}): {:?} {:?} overlaps {:?} {:?}",
                        a.text,
                        a.bounds,
                        b.text,
                        b.bounds
                    );
                }
            }
        }
    }
}

/// WCAG 2.1 relative luminance of an sRGB colour.
fn luminance((r, g, b): (u8, u8, u8)) -> f64 {
    let linear = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b)
}

fn contrast(a: (u8, u8, u8), b: (u8, u8, u8)) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

fn hex(text: &str) -> (u8, u8, u8) {
    let byte = |i: usize| u8::from_str_radix(&text[i..i + 2], 16).expect("a hex colour");
    (byte(1), byte(3), byte(5))
}

#[test]
fn every_series_colour_has_a_contrast_of_three_to_one_against_the_figure_paper() {
    // The paper each figure is drawn on: its SVG's first, full-size fill.
    let svg = render_svg(&all_figures()[0].1.figure).unwrap();
    let paper = svg
        .split("<rect x=\"0\" y=\"0\" width=\"8000\" height=\"5000\" opacity=\"1\" fill=\"")
        .nth(1)
        .map(|s| hex(&s[..7]))
        .expect("a full-size background");
    // The page's dark mode keeps that paper behind every figure.
    let css = dtcheck::report::STYLE_SHEET;
    let dark = css
        .split("@media (prefers-color-scheme: dark)")
        .nth(1)
        .expect("a dark mode");
    let dark_paper = dark
        .split("figure img { background: ")
        .nth(1)
        .map(|s| hex(&s[..7]))
        .expect("the dark mode gives figures a background");
    for background in [paper, dark_paper] {
        for (i, c) in PALETTE.iter().enumerate() {
            let ratio = contrast((c.0, c.1, c.2), background);
            assert!(
                ratio >= 3.0,
                "palette colour {i} {c:?} has contrast {ratio:.2} against {background:?}"
            );
        }
        let grey = dtcheck::figures::GREY;
        assert!(contrast((grey.0, grey.1, grey.2), background) >= 3.0);
    }
    // And every colour a series is drawn in is a palette colour or grey.
    for (name, c) in report_figures() {
        for s in &c.figure.series {
            assert!(
                PALETTE.contains(&s.style.color) || s.style.color == dtcheck::figures::GREY,
                "{name}: {:?} draws in {:?}",
                s.label,
                s.style.color
            );
        }
    }
}

#[test]
fn every_axis_label_has_a_unit() {
    for (name, c) in all_figures() {
        for label in [&c.figure.x.label, &c.figure.y.label] {
            assert!(
                label.ends_with(')') && label.contains(" ("),
                "{name}: {label}"
            );
        }
    }
}

#[test]
fn universal_curve_points_satisfy_the_formula() {
    let c = universal_curve(
        &fluids(&["water", "glycerol"]),
        &Scheme::default(),
        (1e-9, 1e-1),
    );
    let curve = &c.figure.series[0];
    assert!(curve.points.len() > 100);
    let (z0, z1) = (curve.points[0].0, curve.points.last().unwrap().0);
    assert!((z0 / 1e-3 - 1.0).abs() < 1e-12 && (z1 / 1e3 - 1.0).abs() < 1e-12);
    for s in &c.figure.series {
        if s.label.contains("asymptote") {
            continue;
        }
        for &(z, r) in &s.points {
            let want = z + (z * z + 1.0).sqrt();
            assert!((r / want - 1.0).abs() < 1e-14, "{}: Z = {z}", s.label);
            assert!((universal_ratio(z) / want - 1.0).abs() < 1e-15);
        }
    }
    assert_eq!(universal_ratio(0.0), 1.0);
    assert!((universal_ratio(1e300) / 2e300 - 1.0).abs() < 1e-15);
}

#[test]
fn spacing_figure_shows_both_slopes() {
    let scheme = Scheme::default();
    let c = dt_against_spacing(&fluids(&["water", "glycerol"]), &scheme, (1e-9, 1e-1));
    let slope = |label: &str, a: usize, b: usize| {
        let p = &c.figure.series_named(label).unwrap().points;
        (p[b].1 / p[a].1).log10() / (p[b].0 / p[a].0).log10()
    };
    // Water is capillary at millimetres; glycerol viscous at micrometres.
    assert!((slope("water", 140, 160) - 1.5).abs() < 0.01);
    assert!((slope("glycerol", 0, 20) - 1.0).abs() < 0.01);
    assert!(c.caption.contains("glycerol 0.0124 m"), "{}", c.caption);
}

#[test]
fn viscosity_figure_asymptotes_are_b_and_root_c() {
    let water = fluid("water").unwrap();
    let c = dt_against_viscosity(water, &Scheme::default(), 1e-4, (1e-6, 1e3));
    let dt = &c.figure.series[0].points;
    let root_c = &c.figure.series[1].points;
    let b = &c.figure.series[2].points;
    // python3: math.sqrt(0.125*998.2e-12/0.07286) = 4.138273651103702e-05 s.
    assert!((root_c[0].1 / 4.138273651103702e-05 - 1.0).abs() < 1e-14);
    assert!((dt[0].1 / root_c[0].1 - 1.0).abs() < 1e-3);
    let (eta, dt_hi) = *dt.last().unwrap();
    let b_hi = b.last().unwrap().1;
    assert_eq!(b.last().unwrap().0, eta);
    assert!((dt_hi / b_hi - 1.0).abs() < 1e-6);
    // b = ABCηH/(σν) = 0.5·η·1e-4/0.07286.
    assert!((b_hi / (0.5 * eta * 1e-4 / 0.07286) - 1.0).abs() < 1e-14);
}

#[test]
fn published_figure_values_match_the_hand_checked_ones() {
    let c = published_comparison(
        &fluids(&["water", "glycerol"]),
        &Scheme::default(),
        (1e-6, 1e-2),
    );
    let at = |label: &str, h: f64| {
        let s = c.figure.series_named(label).unwrap();
        s.points
            .iter()
            .find(|p| (p.0 / h - 1.0).abs() < 1e-12)
            .unwrap()
            .1
    };
    // python3: math.sqrt(998.2*1e-3**3/(4*math.pi*0.07286)) = 0.001044141283411886
    let bkz = at(Criterion::Brackbill.label(), 1e-3);
    assert!((bkz / 0.001044141283411886 - 1.0).abs() < 1e-14);
    // python3: 0.25*math.sqrt(998.2*1e-9/(2*math.pi*0.07286)) = 0.0003691596910086846
    let morris = at(Criterion::Morris2000.label(), 1e-3);
    assert!((morris / 0.0003691596910086846 - 1.0).abs() < 1e-14);
    assert!(c.caption.contains("c₁ = AB/ν") && c.caption.contains("c₂ = ABC/ν"));
    assert!(c.caption.contains("c₁ = 0.125, c₂ = 0.5"), "{}", c.caption);
    for crit in Criterion::ALL {
        assert!(c.caption.contains(crit.source()));
    }
}

#[test]
fn trade_figure_shows_the_errors_that_matter_and_puts_the_rest_on_its_edges() {
    let c = speed_accuracy(&trade_points(), Some(4096));
    let (lo, hi) = TRADE_RANGE;
    // The competing errors are drawn at their own height, in a range of a
    // few decades where 0.45 and 0.5 ulp are apart.
    let max = c.figure.series_named("largest error").unwrap();
    for (ns, ulp) in [
        (81.43, 0.45378889949630935),
        (87.15, 0.4997569536095557),
        (386.25, 2.6973865159587516),
        (555.81, 7.032133031422586),
    ] {
        assert!(max.points.contains(&(ns, ulp)), "{ns} ns, {ulp} ulp");
    }
    let range = c.figure.y.range.expect("a fixed error range");
    assert!(range.0 < lo && range.1 > hi && (range.1 / range.0).log10() < 4.0);
    // f32 and f64-naive are far above; mpfr:128 and beyond far below.
    let above = c
        .figure
        .series
        .iter()
        .find(|s| s.label.contains("drawn at the top"))
        .unwrap();
    assert_eq!(
        above.points,
        vec![(14.85, hi), (14.85, hi), (11.67, hi), (11.67, hi)]
    );
    let below = c
        .figure
        .series
        .iter()
        .find(|s| s.label.contains("drawn at the bottom"))
        .unwrap();
    assert!(below.points.contains(&(4358.63, lo)) && below.points.contains(&(740.76, lo)));
    assert!(below.points.iter().all(|p| p.1 == lo));
    assert!(c.caption.contains("4096 sample points"));
    assert!(c.caption.contains("f32 (largest 9.00e15"), "{}", c.caption);
    assert!(
        c.caption.contains("mpfr:4096 (largest 0, mean 0)"),
        "{}",
        c.caption
    );
    // Each timing spread is drawn: a bar from the fastest to the slowest.
    for p in trade_points() {
        let (fast, slow) = p.ns_spread.unwrap();
        assert!(
            c.figure.series.iter().any(|s| s.points.len() == 2
                && s.points[0].0 == fast
                && s.points[1].0 == slow
                && s.points[0].1 == s.points[1].1),
            "{}: no spread bar",
            p.arith
        );
    }
    assert!(c.caption.contains("fastest to the slowest"));
    let mut untimed = trade_points();
    for p in &mut untimed {
        p.ns_spread = None;
    }
    assert!(!speed_accuracy(&untimed, None)
        .caption
        .contains("fastest to the slowest"));
}

#[test]
fn the_naive_formula_fails_at_the_extremes_and_the_stable_one_does_not() {
    let sweep = binary64_sweep(&sweep_base(), 1e-300, 1e300, 121);
    assert!(sweep.len() > 110, "{}", sweep.len());
    for p in &sweep {
        assert!(
            p.stable_ulp <= 2.0,
            "f64 at Δt = {:e}: {} ulp",
            p.x,
            p.stable_ulp
        );
        if (1e-140..1e140).contains(&p.x) {
            assert!(
                p.naive_ulp <= 8.0,
                "naive at Δt = {:e}: {} ulp",
                p.x,
                p.naive_ulp
            );
        }
    }
    assert!(sweep
        .iter()
        .any(|p| p.x > 1e160 && p.naive_ulp.is_infinite()));
    assert!(sweep.iter().any(|p| p.x < 1e-170 && p.naive_ulp > 1e6));
    let c = binary64_extremes(&sweep);
    let failed = c
        .figure
        .series
        .iter()
        .find(|s| s.label.contains("∞ or NaN"))
        .unwrap();
    assert!(!failed.points.is_empty());
}

#[test]
fn an_axis_with_nothing_to_draw_is_an_error() {
    let mut fig = Figure::new("empty", Axis::log("x (m)"), Axis::log("y (s)"));
    fig.push(
        "nothing positive",
        vec![(0.0, -1.0)],
        Style::solid(PALETTE[0]),
    );
    assert!(matches!(
        render_svg(&fig),
        Err(FigureError::EmptyAxis { .. })
    ));
    assert_eq!(log_space(1.0, 100.0, 3), vec![1.0, 10.0, 100.0]);
}

/// The note's b² and c marks belong to the note's figure only: the same
/// figure for another derivation's result has none, over the same sweep.
#[test]
fn the_extremes_figure_of_another_result_has_no_marks_of_the_note() {
    let sweep: Vec<dtcheck::figures::SweepPoint> = log_space(1e-300, 1e300, 61)
        .into_iter()
        .map(|x| dtcheck::figures::SweepPoint {
            x,
            naive_ulp: 0.5,
            stable_ulp: 0.25,
        })
        .collect();
    let texts = |c: &Captioned| -> Vec<String> {
        text_layout(&c.figure, Options { title: false })
            .unwrap()
            .texts
            .into_iter()
            .map(|t| t.text)
            .collect()
    };
    let note = texts(&binary64_extremes(&sweep));
    assert!(
        note.iter().any(|t| t.contains("b², c overflow")),
        "{note:?}"
    );
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivation/examples/geostationary-orbit.deriv"
    ))
    .unwrap();
    let derivation = dtcheck::syntax::parse(&source).unwrap();
    let other = texts(&dtcheck::figures::formula_binary64_extremes(
        &derivation,
        &sweep,
    ));
    assert!(
        !other.iter().any(|t| t.contains("b²") || t.contains("note")),
        "{other:?}"
    );
}

/// "correction lost" names the dotted line at error 1: it sits above the
/// line, not struck through by it.
#[test]
fn the_correction_lost_label_clears_its_line() {
    for (name, c) in approach_figures()
        .into_iter()
        .filter(|(n, _)| n.starts_with("limit-"))
    {
        let layout = text_layout(&c.figure, Options { title: false }).unwrap();
        let label = layout
            .texts
            .iter()
            .find(|t| t.text == "correction lost")
            .unwrap_or_else(|| panic!("{name}: no label"));
        let (lo, hi) = c.figure.y.range.expect("a fixed error range");
        let [_, top, _, bottom] = layout.plot;
        // Pixel y of error 1 on the log axis (y grows downwards).
        let y_line = bottom - (0.0 - lo.log10()) / (hi.log10() - lo.log10()) * (bottom - top);
        let [_, label_top, _, label_bottom] = label.bounds;
        assert!(
            label_bottom < y_line,
            "{name}: the label {label_top}..{label_bottom} reaches the line at {y_line}"
        );
    }
}
