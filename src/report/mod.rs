//! The HTML report: the page model and its rendering with tera.
//!
//! [`Page`] gathers everything the report shows, already computed: the
//! checker's [`Report`], the mutation self-test, the speed/accuracy table,
//! the figures and how the run was made. [`render`] turns it into one
//! self-contained `index.html` from tera templates (the built-in ones under
//! `reports/templates/`, or a user's copy). Equations are MathML made from
//! the checked syntax trees ([`crate::render::mathml`]); all other text goes
//! through tera's autoescaping, so whatever a user wrote in a derivation or a
//! scene file reaches the page escaped. Rendering is bounded in time, page
//! size and memory, and a template may use only the tags whose effect ends
//! with a loop iteration ([`guard`]). The module does no I/O (but for
//! reading the process's own memory use while rendering): the command line
//! reads templates and writes files.

pub mod guard;

mod math_font;
pub mod provenance;
pub mod stability;
pub mod views;

use crate::check::Report;
use crate::mutate::MutationReport;
use crate::render::quantity::{number_html, numbers_in_text_html, scientific_html};
use crate::syntax::ast::Derivation;
use serde::Serialize;
use std::collections::HashMap;

/// The built-in page template.
pub const INDEX_TEMPLATE: &str = include_str!("../../reports/templates/index.html");
/// The built-in style sheet, embedded into the page.
pub const STYLE_SHEET: &str = include_str!("../../reports/templates/style.css");

/// One row of the speed/accuracy trade.
#[derive(Clone, Debug, Serialize)]
pub struct TradeRow {
    /// Arithmetic name as `--arith` takes it.
    pub arith: String,
    /// Median nanoseconds per evaluation.
    pub ns_per_eval: f64,
    /// The fastest and slowest of the repeated timings (ns per
    /// evaluation), when the arithmetic was timed more than once.
    pub ns_spread: Option<[f64; 2]>,
    /// Largest error in ulp (`None` for intervals, measured by width).
    pub max_ulp: Option<f64>,
    /// Mean error in ulp.
    pub mean_ulp: Option<f64>,
    /// Failures (non-finite, zero or wrong by a factor).
    pub failures: u64,
    /// Points this arithmetic was run on.
    pub points: usize,
    /// Remarks.
    pub note: String,
}

/// A figure written beside the page.
#[derive(Clone, Debug, Serialize)]
pub struct FigureRef {
    /// Stable identifier, also the file stem.
    pub id: String,
    /// Title.
    pub title: String,
    /// Caption.
    pub caption: String,
    /// Path of the SVG relative to the page.
    pub svg: String,
    /// Path of the PNG relative to the page.
    pub png: String,
    /// Path of the vector PDF (fonts embedded) relative to the page.
    pub pdf: String,
}

/// How long one part of the run took.
#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    /// The part.
    pub part: String,
    /// Milliseconds.
    pub ms: f64,
}

/// The settings of the run, shown at the end of the page.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// dtcheck's version.
    pub version: String,
    /// The derivation file, as named on the command line.
    pub derivation: String,
    /// Precision of the numeric cross-check, bits.
    pub check_precision: u32,
    /// Points per step of the numeric cross-check.
    pub check_points: usize,
    /// Seed of the numeric cross-check.
    pub check_seed: u64,
    /// Mutants checked.
    pub mutants: usize,
    /// Points of the speed/accuracy sample.
    pub bench_points: usize,
    /// Seed of that sample.
    pub bench_seed: u64,
    /// Precision of its reference, bits.
    pub reference_bits: u64,
    /// How the limits' numbers and figures were computed.
    pub limits: String,
}

/// Everything the page shows.
#[derive(Clone, Debug, Serialize)]
pub struct Page {
    /// The checker's report.
    pub verify: Report,
    /// The mutation self-test, when run.
    pub mutation: Option<MutationReport>,
    /// The speed/accuracy table.
    pub trade: Vec<TradeRow>,
    /// Figures beside the page.
    pub figures: Vec<FigureRef>,
    /// The physical scenes evaluated.
    pub scenes: Vec<crate::scene::SceneReport>,
    /// Settings.
    pub settings: Settings,
    /// When, with what and from what the report was made.
    pub provenance: provenance::Provenance,
    /// Time per part.
    pub timings: Vec<Timing>,
    /// Whether the page is about the note (its own figures, scenes and
    /// wording) rather than another derivation.
    #[serde(skip)]
    pub about_the_note: bool,
    /// The stability analysis of the derivation's schemes, with its
    /// figures (the "Stability of the scheme" section; `None` without
    /// schemes).
    #[serde(skip)]
    pub stability: Option<(crate::model::StabilityReport, Vec<FigureRef>)>,
}

/// The templates to render with.
pub struct Templates {
    /// The page (tera syntax; autoescaped).
    pub index: String,
    /// The style sheet embedded into the page.
    pub style: String,
}

impl Default for Templates {
    fn default() -> Self {
        Templates {
            index: INDEX_TEMPLATE.to_string(),
            style: STYLE_SHEET.to_string(),
        }
    }
}

/// Why the page could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The template does not parse or fails while rendering.
    #[error("the report template is invalid: {0}")]
    Template(String),
    /// The template uses a construct that could make rendering unbounded.
    #[error("the report template {template}, line {line}: {message}")]
    Refused {
        /// The template's name (`index.html`).
        template: String,
        /// The line of the refused tag.
        line: usize,
        /// What is refused and what to write instead.
        message: String,
    },
    /// Rendering went beyond one of the [`guard::Limits`] and was stopped.
    #[error(
        "the report template {template} was stopped: {what}; a template's loops must stay \
         within the size of the report's data"
    )]
    Exhausted {
        /// The template's name (`index.html`).
        template: String,
        /// Which limit, in words.
        what: String,
    },
}

/// Render the page.
pub fn render(
    page: &Page,
    derivation: &Derivation,
    templates: &Templates,
) -> Result<String, RenderError> {
    let typeset = views::typeset(page, derivation);
    let (certified, refuted, unproved, given) = crate::render::verdict_counts(&page.verify);
    let mut context = tera::Context::new();
    context.insert("page", page);
    // `views`, `limit_math` and `expansions` as templates before
    // `typeset` knew them.
    context.insert("views", &typeset.steps);
    let limit_math: Vec<&str> = typeset.limits.iter().map(|l| l.expected.as_str()).collect();
    context.insert("limit_math", &limit_math);
    let expansions: Vec<String> = page
        .verify
        .limits
        .iter()
        .map(|l| {
            let terms: Vec<&str> = l.expansion.iter().map(|t| t.term.as_str()).collect();
            format!("{} + …", terms.join(" + ")).replace("+ -", "− ")
        })
        .collect();
    context.insert("expansions", &expansions);
    context.insert("typeset", &typeset);
    context.insert("math_font", &math_font::font_face());
    context.insert(
        "counts",
        &HashMap::from([
            ("certified", certified),
            ("refuted", refuted),
            ("unproved", unproved),
            ("given", given),
        ]),
    );
    context.insert("all_certified", &page.verify.all_certified());
    context.insert("is_note", &page.about_the_note);
    context.insert("trade_rows", &trade_rows(&page.trade));
    context.insert("scene_views", &scene_views(&page.scenes));
    if let Some(m) = &page.mutation {
        context.insert("mutation_score", &format!("{:.1} %", 100.0 * m.score));
    }
    context.insert(
        "stability",
        &page
            .stability
            .as_ref()
            .map(|(s, figures)| views::stability(s, figures, derivation)),
    );
    context.insert("style", &templates.style);
    guard::screen("index.html", &templates.index)?;
    let mut tera = tera::Tera::new();
    tera.add_raw_template("index.html", &templates.index)
        .map_err(|e| RenderError::Template(error_chain(&e)))?;
    guard::render(tera, "index.html", context, guard::Limits::default())
}

/// The scenes with numbers formatted for people.
fn scene_views(scenes: &[crate::scene::SceneReport]) -> Vec<serde_json::Value> {
    let sci = |x: f64| scientific_html(x, 3);
    scenes
        .iter()
        .map(|r| {
            let candidates: Vec<serde_json::Value> = r
                .arithmetic
                .candidates
                .iter()
                .map(|c| {
                    serde_json::json!({
                        "name": c.candidate.arithmetic.to_string(),
                        "bound": scientific_html(c.candidate.error_bound, 1),
                        "sufficient": c.candidate.sufficient,
                        "chosen": c.chosen,
                        "ns": c.ns_per_eval.map_or("–".to_string(), |n| format!("{n:.1}")),
                    })
                })
                .collect();
            let rows: Vec<serde_json::Value> = r
                .points
                .iter()
                .filter_map(|p| {
                    let n = p.note.as_ref()?;
                    let published: Vec<String> = p
                        .published
                        .iter()
                        .map(|q| {
                            format!(
                                "{}: {}",
                                q.label,
                                q.ratio_to_note.map_or("–".into(), |x| format!("×{x:.3}"))
                            )
                        })
                        .collect();
                    Some(serde_json::json!({
                        "h": sci(p.h),
                        "dt": number_html(&n.dt_text),
                        "z": sci(n.z),
                        "regime": n.regime,
                        "capillary": sci(n.capillary_only.relative_difference),
                        "viscous": sci(n.viscous_only.relative_difference),
                        "sufficient": n.sufficient_formula,
                        "published": published,
                    }))
                })
                .collect();
            serde_json::json!({
                "name": r.scene.name,
                "fluid": r.scene.fluid.label,
                "source": views::doi_links(&crate::render::mathml::escape(&r.scene.fluid.source)),
                "dimensions": r.nu + 1,
                "tolerance": scientific_html(r.scene.tolerance, 1),
                "no_limit": r.no_limit.as_deref().map(numbers_in_text_html),
                "chosen": r.arithmetic.chosen,
                "reason": numbers_in_text_html(&r.arithmetic.reason),
                "candidates": candidates,
                "gv": r.equivalent_gv.map(|g| format!("c₁ = {:.4}, c₂ = {:.4}", g.c1, g.c2)),
                "rows": rows,
            })
        })
        .collect()
}

/// The trade table with numbers formatted for people.
fn trade_rows(rows: &[TradeRow]) -> Vec<HashMap<&'static str, String>> {
    let ulp = |x: Option<f64>| match x {
        None => "–".to_string(),
        Some(0.0) => "0".to_string(),
        Some(v) if v >= 1e4 => scientific_html(v, 2),
        Some(v) => format!("{v:.3}"),
    };
    rows.iter()
        .map(|r| {
            HashMap::from([
                ("arith", r.arith.clone()),
                ("ns", format!("{:.1}", r.ns_per_eval)),
                (
                    "ns_spread",
                    r.ns_spread
                        .map_or(String::new(), |[lo, hi]| format!("{lo:.1}–{hi:.1}")),
                ),
                ("max_ulp", ulp(r.max_ulp)),
                ("mean_ulp", ulp(r.mean_ulp)),
                ("failures", r.failures.to_string()),
                ("points", r.points.to_string()),
                ("note", r.note.clone()),
            ])
        })
        .collect()
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}
