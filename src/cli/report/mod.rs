//! `dtcheck report`: certify the note, run the mutation self-test and a short
//! speed/accuracy sample, draw the figures, and write `index.html`,
//! `report.json` and `figures/` into one directory.
//!
//! Where the report may be written, and how it replaces the previous one
//! atomically, is `directory`'s business. A run that fails at any point
//! leaves the previous report as it was and says why.

mod directory;

use super::bench::measure_all;
use super::verify::load_with_source;
use super::{progress, CliError};
use directory::{Destination, OutputFile};
use dtcheck::check::{check, Options};
use dtcheck::criterion::Precision;
use dtcheck::mutate::{mutate, MutateOptions};
use dtcheck::report::{render, FigureRef, Page, Settings, Templates, Timing, TradeRow};
use dtcheck::scene::{
    evaluate, parse_scene, render_errors, EvalOptions, Scene, SceneReport, EXAMPLES,
};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `dtcheck report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// Directory to write `index.html`, `report.json` and `figures/` into
    /// (replaced as a whole when the run succeeds).
    #[arg(long, default_value = "reports/out")]
    pub out: PathBuf,
    /// Use the templates `index.html` and `style.css` from this directory
    /// instead of the built-in ones (copy `reports/templates/` to start).
    #[arg(long, value_name = "DIR")]
    pub templates: Option<PathBuf>,
    /// Derivation file (default: the note, built in).
    #[arg(long, value_name = "FILE")]
    pub derivation: Option<PathBuf>,
    /// Points of the speed/accuracy sample (`dtcheck bench` uses 100000).
    #[arg(long, default_value_t = 4096, value_parser = clap::value_parser!(u64).range(512..=1_000_000))]
    pub bench_points: u64,
    /// Mutants of the self-test.
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub mutants: u64,
    /// A scene file to evaluate and show (repeat for several; default: the
    /// example scenes of derivation/scenes/, built in).
    #[arg(long = "scene", value_name = "FILE")]
    pub scenes: Vec<PathBuf>,
    /// Seed of the numeric cross-check and of the speed/accuracy sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Draw each figure's title into its SVG and PNG, for figures used on
    /// their own (the page shows titles in its numbered captions).
    #[arg(long)]
    pub titles: bool,
}

/// What the run produced, before anything is written.
struct Output {
    files: Vec<OutputFile>,
    certified: bool,
}

/// Runs `dtcheck report`. Returns whether everything was certified.
pub fn run(args: ReportArgs) -> Result<bool, CliError> {
    // Refuse an unsuitable --out before spending a second on the report.
    let destination = Destination::check(&args.out, args.templates.as_deref())?;
    let output = build(&args)?;
    destination.replace(&output.files)?;
    if std::io::stderr().is_terminal() || std::env::var_os("CI").is_none() {
        super::say!(
            "dtcheck: wrote {} ({} files)",
            args.out.join("index.html").display(),
            output.files.len()
        );
    }
    Ok(output.certified)
}

fn timed<T>(timings: &mut Vec<Timing>, part: &str, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let value = f();
    timings.push(Timing {
        part: part.to_string(),
        ms: start.elapsed().as_secs_f64() * 1e3,
    });
    value
}

fn read_templates(dir: &Option<PathBuf>) -> Result<Templates, CliError> {
    let Some(dir) = dir else {
        return Ok(Templates::default());
    };
    let read = |name: &str| {
        let path = dir.join(name);
        std::fs::read_to_string(&path).map_err(|source| CliError::Input { path, source })
    };
    Ok(Templates {
        index: read("index.html")?,
        style: read("style.css")?,
    })
}

/// The scenes named on the command line, or the built-in examples.
fn read_scenes(files: &[PathBuf]) -> Result<Vec<Scene>, CliError> {
    let sources: Vec<(String, String)> = if files.is_empty() {
        EXAMPLES
            .iter()
            .map(|(name, text)| (format!("derivation/scenes/{name}"), text.to_string()))
            .collect()
    } else {
        files
            .iter()
            .map(|path| {
                super::scene::read_scene(path).map(|text| (path.display().to_string(), text))
            })
            .collect::<Result<_, _>>()?
    };
    sources
        .iter()
        .map(|(name, text)| {
            parse_scene(text).map_err(|errors| CliError::BadInput {
                path: name.clone(),
                message: format!(
                    "the scene is invalid:\n{}",
                    render_errors(name, text, &errors)
                ),
            })
        })
        .collect()
}

fn build(args: &ReportArgs) -> Result<Output, CliError> {
    let started = Instant::now();
    let mut timings = Vec::new();
    let templates = read_templates(&args.templates)?;
    // The same reading as `verify`: a derivation it refuses is refused here.
    let (name, source, derivation) = load_with_source(&args.derivation)?;
    let scenes = read_scenes(&args.scenes)?;
    let bar = progress(4, "report");
    let options = Options {
        seed: args.seed,
        ..Options::default()
    };
    let mutate_options = MutateOptions {
        max_mutants: args.mutants as usize,
        ..MutateOptions::default()
    };
    // The note's report (its hand kernels, figures and scenes), or one about
    // another derivation, computed from that derivation's own result.
    let formula = dtcheck::formula::Formula::from_result(&derivation).ok();
    let about_the_note =
        args.derivation.is_none() || formula.as_ref().is_some_and(|f| f.is_the_notes_bound());
    // The mutation self-test is the slowest part; it runs beside the rest,
    // figures included.
    let (verify, mutation, trade, mutation_ms, scenes, drawn) = std::thread::scope(|scope| {
        let mutation = scope.spawn(|| {
            let start = Instant::now();
            let m = mutate(&derivation, &mutate_options);
            (m, start.elapsed().as_secs_f64() * 1e3)
        });
        let verify = timed(&mut timings, "verify (all layers)", || {
            check(&derivation, &options)
        });
        bar.inc(1);
        if !about_the_note {
            // Only a certified result is evaluated, as `eval` does.
            let certified =
                verify.all_certified() && verify.result.as_ref().is_some_and(|r| r.certified);
            let formula = formula.as_ref().filter(|_| certified);
            let trade = timed(&mut timings, "speed/accuracy sample", || {
                formula.map_or_else(Vec::new, |f| {
                    super::bench_formula::trade(
                        f,
                        (args.bench_points as usize).min(20_000),
                        args.seed,
                    )
                })
            });
            bar.inc(1);
            let drawn = timed(&mut timings, "figures (SVG, PNG and PDF)", || {
                derivation_figures(&derivation, formula, &trade, args.titles)
            });
            bar.inc(1);
            // The note's scenes only when asked for by name.
            let scenes: Vec<SceneReport> = if args.scenes.is_empty() {
                Vec::new()
            } else {
                scenes
                    .iter()
                    .map(|s| evaluate(s, EvalOptions::default()))
                    .collect()
            };
            let (m, ms) = mutation.join().expect("the mutation self-test panicked");
            return (verify, m, trade, ms, scenes, drawn);
        }
        let reference = Precision::new(2048).expect("2048 bits is in range");
        let (rows, _, _) = timed(&mut timings, "speed/accuracy sample", || {
            measure_all(args.bench_points as usize, args.seed, reference, false)
        });
        bar.inc(1);
        let trade: Vec<TradeRow> = rows
            .into_iter()
            .map(|r| TradeRow {
                arith: r.arith,
                ns_per_eval: r.ns_per_eval,
                ns_spread: Some([r.ns_min, r.ns_max]),
                max_ulp: r.max_ulp,
                mean_ulp: r.mean_ulp,
                failures: r.failures,
                points: r.points,
                note: r.note,
            })
            .collect();
        let scenes: Vec<SceneReport> = timed(&mut timings, "scenes", || {
            scenes
                .iter()
                .map(|s| evaluate(s, EvalOptions::default()))
                .collect()
        });
        let drawn = timed(&mut timings, "figures (SVG, PNG and PDF)", || {
            figures(&trade, args.bench_points as usize, &scenes, args.titles)
        });
        bar.inc(1);
        let (m, ms) = mutation.join().expect("the mutation self-test panicked");
        (verify, m, trade, ms, scenes, drawn)
    });
    let (figures, mut files_figures) = drawn?;
    // The schemes' stability section and its two figures.
    let stability = match dtcheck::model::analyse(&derivation, &options) {
        Some(s) => {
            let (refs, files) =
                render_figures(&dtcheck::report::stability::figures(&s), args.titles)?;
            files_figures.extend(files);
            Some((s, refs))
        }
        None => None,
    };
    timings.push(Timing {
        part: format!(
            "mutation self-test ({} mutants, beside the above)",
            mutation.mutants
        ),
        ms: mutation_ms,
    });
    bar.inc(1);
    let certified = verify.all_certified();
    // The page shows tallies and survivors; where each caught mutant was
    // caught is `dtcheck mutate --format json`'s business.
    let mut mutation = mutation;
    mutation.caught_details.clear();
    let mut page = Page {
        verify,
        mutation: Some(mutation),
        trade,
        figures,
        scenes,
        provenance: dtcheck::report::provenance::Provenance::new(
            &source,
            &derivation,
            dtcheck::report::provenance::Run {
                unix_seconds: std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(0, |d| d.as_secs()),
                cpu: &cpu_name(),
                args: &std::env::args().collect::<Vec<_>>(),
            },
        ),
        settings: Settings {
            version: env!("CARGO_PKG_VERSION").to_string(),
            derivation: name,
            check_precision: options.precision,
            check_points: options.points,
            check_seed: options.seed,
            mutants: args.mutants as usize,
            bench_points: args.bench_points as usize,
            bench_seed: args.seed,
            reference_bits: 2048,
            limits: format!(
                "convergence tables: MPFR at {} bits with every other symbol at 1; figures: \
                 f64-naive, f64, dd, mpfr:128 and mpfr:256 against MPFR at 1024 bits, water-like \
                 scene with η from 1e-50 to 1e34 Pa·s",
                options.precision
            ),
        },
        timings,
        about_the_note,
        stability,
    };
    if !about_the_note {
        page.settings.limits = "limits and figures: MPFR at 1024 bits (approach) and 128 bits \
                                (curves), every input of the result at 1 unless swept"
            .into();
    }
    page.timings.push(Timing {
        part: "total before rendering".into(),
        ms: started.elapsed().as_secs_f64() * 1e3,
    });
    let html = render(&page, &derivation, &templates).map_err(|e| CliError::BadInput {
        path: args.templates.as_ref().map_or_else(
            || "<built-in templates>".into(),
            |p| p.display().to_string(),
        ),
        message: e.to_string(),
    })?;
    let json = serde_json::to_vec_pretty(&page).expect("the page serializes");
    bar.finish_and_clear();
    let mut files = vec![
        (PathBuf::from("index.html"), html.into_bytes()),
        (PathBuf::from("report.json"), json),
    ];
    files.extend(files_figures);
    Ok(Output { files, certified })
}

/// The processor's name as Linux gives it, or the architecture elsewhere.
fn cpu_name() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find_map(|l| l.strip_prefix("model name")?.split_once(':'))
                .map(|(_, name)| name.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

/// The report's figures, built from this run's numbers and rendered to
/// SVG, PNG and PDF (in parallel: PNG rasterisation is the slow part).
fn figures(
    trade: &[TradeRow],
    bench_points: usize,
    scenes: &[SceneReport],
    titles: bool,
) -> Result<(Vec<FigureRef>, Vec<OutputFile>), CliError> {
    use dtcheck::figures as f;
    use dtcheck::physics::{fluid, Scheme};
    let known = |name: &str| fluid(name).expect("a built-in fluid");
    let scheme = Scheme::default();
    let four = [
        known("water"),
        known("glycerol"),
        known("mercury"),
        known("liquid-steel"),
    ];
    let points = trade_points(trade);
    let sweep_base = scheme
        .params(known("glycerol"), 1e-2)
        .expect("the glycerol scene is valid");
    let (lines, _) = super::limits::correction_lines();
    let correction = |limit: &str| -> Vec<f::CorrectionPoint> {
        lines
            .iter()
            .filter(|l| l.limit == limit)
            .map(|l| f::CorrectionPoint {
                eta: l.eta,
                errors: l.relative_error.clone(),
                exact: l.exact_correction.abs(),
                computed: l.implied.clone(),
            })
            .collect()
    };
    let built: Vec<(&str, f::Captioned)> = vec![
        (
            "universal-curve",
            f::universal_curve(&four, &scheme, (1e-9, 1e-1)),
        ),
        (
            "dt-vs-spacing",
            f::dt_against_spacing(&four, &scheme, (1e-9, 1e-1)),
        ),
        (
            "dt-vs-viscosity",
            f::dt_against_viscosity(known("water"), &scheme, 1e-4, (1e-6, 1e3)),
        ),
        (
            "approach-eta-to-zero",
            f::approach_at_precisions(&correction("eta->0"), "η → 0", "Δt − √c"),
        ),
        (
            "approach-eta-to-infinity",
            f::approach_at_precisions(&correction("eta->inf"), "η → ∞", "Δt − b"),
        ),
        (
            "limit-eta-to-zero",
            f::correction_precision(&correction("eta->0"), "η → 0", "Δt − √c"),
        ),
        (
            "limit-eta-to-infinity",
            f::correction_precision(&correction("eta->inf"), "η → ∞", "Δt − b"),
        ),
        (
            "speed-accuracy",
            f::speed_accuracy(&points, Some(bench_points)),
        ),
        (
            "binary64-extremes",
            f::binary64_extremes(&f::binary64_sweep(&sweep_base, 1e-300, 1e300, 121)),
        ),
        (
            "published-criteria",
            f::published_comparison(&[known("water"), known("glycerol")], &scheme, (1e-6, 1e-2)),
        ),
        (
            "scenes",
            f::scenes_against_spacing(
                &scenes
                    .iter()
                    .map(|s| f::ScenePoints {
                        name: s.scene.name.clone(),
                        points: s
                            .points
                            .iter()
                            // A Δt outside the binary64 range (0 or ∞ there)
                            // cannot be placed on a logarithmic axis.
                            .filter_map(|p| Some((p.h, p.note.as_ref()?.dt)))
                            .filter(|(_, dt)| dt.is_normal())
                            .collect(),
                    })
                    .collect::<Vec<_>>(),
            ),
        ),
    ];
    render_figures(&built, titles)
}

/// Figures rendered to SVG, PNG and PDF in parallel (PNG rasterisation is
/// the slow part), with their references for the page.
fn render_figures(
    built: &[(impl AsRef<str> + Sync, dtcheck::figures::Captioned)],
    titles: bool,
) -> Result<(Vec<FigureRef>, Vec<OutputFile>), CliError> {
    use dtcheck::figures as f;
    type Rendered = (String, Vec<u8>, Vec<u8>);
    let rendered: Vec<Result<Rendered, f::FigureError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = built
            .iter()
            .map(|(_, c)| {
                let options = f::Options { title: titles };
                scope.spawn(move || {
                    let svg = f::render_svg_with(&c.figure, options)?;
                    let png = f::render_png_with(&c.figure, options)?;
                    let pdf = f::render_pdf_with(&c.figure, options)?;
                    Ok((svg, png, pdf))
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("rendering a figure panicked"))
            .collect()
    });
    let mut refs = Vec::new();
    let mut files = Vec::new();
    for ((id, captioned), result) in built.iter().zip(rendered) {
        let id = id.as_ref();
        let (svg, png, pdf) = result.map_err(|e| CliError::BadInput {
            path: format!("figure {id}"),
            message: e.to_string(),
        })?;
        let svg_path = format!("figures/{id}.svg");
        let png_path = format!("figures/{id}.png");
        let pdf_path = format!("figures/{id}.pdf");
        files.push((PathBuf::from(&svg_path), svg.into_bytes()));
        files.push((PathBuf::from(&png_path), png));
        files.push((PathBuf::from(&pdf_path), pdf));
        refs.push(FigureRef {
            id: id.to_string(),
            title: captioned.figure.title.clone(),
            caption: captioned.caption.clone(),
            svg: svg_path,
            png: png_path,
            pdf: pdf_path,
        });
    }
    Ok((refs, files))
}

/// The figures of a derivation other than the note, from its certified
/// result (`None`: no figures): the result against each input with the
/// asymptotes of its limits, the approach to each limit, the binary64
/// sweep and the speed/accuracy trade. No figure of the note's.
fn derivation_figures(
    derivation: &dtcheck::syntax::ast::Derivation,
    formula: Option<&dtcheck::formula::Formula>,
    trade: &[TradeRow],
    titles: bool,
) -> Result<(Vec<FigureRef>, Vec<OutputFile>), CliError> {
    use dtcheck::figures as f;
    let Some(formula) = formula else {
        return Ok((Vec::new(), Vec::new()));
    };
    let one = dtcheck::criterion::Decimal::parse("1").expect("a number");
    let base: Vec<dtcheck::criterion::Decimal> = vec![one; formula.inputs().len()];
    let mut built: Vec<(String, f::Captioned)> = Vec::new();
    for (k, input) in formula.inputs().iter().enumerate() {
        if let Some(c) = f::result_against_input(derivation, formula, &base, k) {
            built.push((format!("result-vs-{}", input.name.replace('_', "-")), c));
        }
    }
    if let Ok(approaches) = dtcheck::formula::approaches(derivation, formula, &base) {
        for (n, a) in approaches.iter().enumerate() {
            built.push((
                format!("approach-{}", n + 1),
                f::approach_figure(derivation, a),
            ));
        }
    }
    let ones = vec![1.0; formula.inputs().len()];
    let sweep = f::formula_binary64_sweep(formula, &ones, 121);
    if !sweep.is_empty() {
        built.push((
            "binary64-extremes".into(),
            f::formula_binary64_extremes(derivation, &sweep),
        ));
    }
    let points = trade_points(trade);
    if !points.is_empty() {
        let n = trade.first().map(|r| r.points);
        let mut c = f::speed_accuracy(&points, n);
        c.caption = format!(
            "Time per evaluation of the result {} against the error in binary64 ulps of the exact \
             value (MPFR at 1024 bits), for every arithmetic of the general evaluator on a seeded \
             sample of the declared domains. Filled circles: largest error; open squares: mean \
             error.",
            formula.source()
        );
        c.figure.y.label = "error (binary64 ulp of the exact result)".into();
        built.push(("speed-accuracy".into(), c));
    }
    render_figures(&built, titles)
}

/// The speed/accuracy rows that have an error, as the trade figure draws them.
fn trade_points(trade: &[TradeRow]) -> Vec<dtcheck::figures::TradePoint> {
    trade
        .iter()
        .filter_map(|r| {
            Some(dtcheck::figures::TradePoint {
                arith: r.arith.clone(),
                ns_per_eval: r.ns_per_eval,
                ns_spread: r.ns_spread.map(|[lo, hi]| (lo, hi)),
                max_ulp: r.max_ulp?,
                mean_ulp: r.mean_ulp?,
            })
        })
        .collect()
}
