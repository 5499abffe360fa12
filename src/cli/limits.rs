//! `dtcheck limits`: the two asymptotic regimes of (1.9) as numbers; with
//! `--derivation FILE`, the approach of that derivation's result to each of
//! its declared limits (see [`dtcheck::formula::approaches`]), from a base
//! point given as `NAME=VALUE` words (every symbol not named is 1).
//!
//! For η → 0 the bound tends to √c and the correction Δt − √c ≈ b/2 is what
//! viscosity contributes; once b/2 falls below half an ulp of √c, a binary64
//! Δt equals √c and the correction is lost, while MPFR at higher precision
//! still resolves it. For η → ∞ the bound tends to b and the correction
//! Δt − b ≈ c/b. Each row shows the exact correction (MPFR at 1024 bits),
//! its first asymptotic term, and the relative error of the correction as
//! each arithmetic's Δt implies it (Δt_arith minus the exact √c or b).

use super::{CliError, Format};
use dtcheck::criterion::{
    relative_error, Arithmetic, Bound, Evaluator, Params, Precision, RawParams, Value,
};
use std::io::Write;

/// Arguments of `dtcheck limits`.
#[derive(Debug, clap::Args)]
pub struct LimitsArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// The approach of this certified derivation's `result` to its
    /// declared limits, instead of the note's.
    #[arg(long, value_name = "FILE")]
    pub derivation: Option<std::path::PathBuf>,
    /// With --derivation: the base point as NAME=VALUE (symbols not named
    /// are 1; the limit's variable is scaled from its value).
    #[arg(value_name = "NAME=VALUE", requires = "derivation")]
    pub values: Vec<String>,
}

#[derive(Debug, serde::Serialize)]
pub(crate) struct Line {
    pub(crate) limit: &'static str,
    pub(crate) eta: f64,
    pub(crate) exact_correction: f64,
    pub(crate) first_term: f64,
    pub(crate) relative_error: Vec<(String, f64)>,
    /// |Δt − leading term| as each arithmetic's Δt gives it.
    #[serde(skip)]
    pub(crate) implied: Vec<(String, f64)>,
}

/// The approach to both limits: one line per η, with the relative error of
/// the correction as each arithmetic implies it. Shared with the report.
pub(crate) fn correction_lines() -> (Vec<Line>, Vec<Arithmetic>) {
    let reference = Precision::new(1024).expect("in range");
    let arithmetics: Vec<Arithmetic> = ["f64-naive", "f64", "dd", "mpfr:128", "mpfr:256"]
        .iter()
        .map(|name| name.parse().expect("known names"))
        .collect();
    let water = |eta: f64| {
        Params::new(RawParams {
            a: 0.5,
            b: 0.5,
            c: 4.0,
            h: 1e-3,
            sigma: 0.0728,
            nu: 2.0,
            eta,
            rho: 998.2,
        })
        .expect("valid scene")
    };
    let mut lines = Vec::new();
    let small: Vec<f64> = (0..=12).map(|k| 10f64.powi(-2 - 4 * k)).collect();
    let large: Vec<f64> = (0..=8).map(|k| 10f64.powi(2 + 4 * k)).collect();
    for (limit, etas) in [("eta->0", small), ("eta->inf", large)] {
        for eta in etas {
            let params = water(eta);
            let mut exact = Evaluator::new(Arithmetic::Mpfr(reference));
            let Bound::Limited(l) = exact.bound(&params) else {
                unreachable!("σν > 0")
            };
            let dt = l.dt.to_mpfr(reference);
            let b = l.b.to_mpfr(reference);
            let c = l.c.to_mpfr(reference);
            // The leading term the correction is measured from.
            let leading = if limit == "eta->0" {
                c.square_root()
            } else {
                b.clone()
            };
            let correction = dt.minus(&leading);
            let first_term = if limit == "eta->0" {
                b.to_f64() / 2.0
            } else {
                c.divided_by(&b).to_f64()
            };
            let mut implied_all = Vec::new();
            let relative = arithmetics
                .iter()
                .map(|&arith| {
                    let dt = Evaluator::new(arith)
                        .dt(&params)
                        .expect("σν > 0")
                        .to_mpfr(reference);
                    let implied = dt.minus(&leading);
                    implied_all.push((arith.to_string(), implied.to_f64().abs()));
                    (
                        arith.to_string(),
                        relative_error(&Value::Mpfr(implied), &correction),
                    )
                })
                .collect();
            lines.push(Line {
                limit,
                eta,
                exact_correction: correction.to_f64(),
                first_term,
                relative_error: relative,
                implied: implied_all,
            });
        }
    }
    (lines, arithmetics)
}

/// Runs `dtcheck limits`.
pub fn run(args: LimitsArgs) -> Result<(), CliError> {
    if let Some(file) = &args.derivation {
        return run_derivation(file, &args.values, args.format);
    }
    let (lines, arithmetics) = correction_lines();
    let mut out = std::io::stdout().lock();
    let written = match args.format {
        Format::Json => {
            let json: Vec<_> = lines
                .iter()
                .map(|l| {
                    serde_json::json!({
                        "limit": l.limit,
                        "eta": l.eta,
                        "exact_correction": l.exact_correction,
                        "first_term": l.first_term,
                        "relative_error": l.relative_error.iter()
                            .map(|(k, v)| (k.clone(), serde_json::json!(v)))
                            .collect::<serde_json::Map<_, _>>(),
                    })
                })
                .collect();
            writeln!(
                out,
                "{}",
                serde_json::to_string_pretty(&json).expect("serializes")
            )
        }
        Format::Text => write_text(&mut out, &lines, &arithmetics),
    };
    written.map_err(|source| CliError::Io {
        action: "write",
        path: "<stdout>".into(),
        source,
    })
}

fn write_text(
    out: &mut impl Write,
    lines: &[Line],
    arithmetics: &[Arithmetic],
) -> std::io::Result<()> {
    writeln!(
        out,
        "water-like scene A=0.5 B=0.5 C=4 H=1e-3 sigma=0.0728 nu=2 rho=998.2, varying eta"
    )?;
    writeln!(
        out,
        "correction = dt - sqrt(c) for eta->0 (first term b/2), dt - b for eta->inf (first term c/b)"
    )?;
    writeln!(
        out,
        "columns per arithmetic: relative error of the correction its dt implies (>= 1: lost)"
    )?;
    let mut header = format!(
        "{:<9} {:>9} {:>13} {:>13}",
        "limit", "eta", "correction", "first term"
    );
    for a in arithmetics {
        header.push_str(&format!(" {:>10}", a.to_string()));
    }
    writeln!(out, "{header}")?;
    for l in lines {
        let mut row = format!(
            "{:<9} {:>9.0e} {:>13.6e} {:>13.6e}",
            l.limit, l.eta, l.exact_correction, l.first_term
        );
        for (_, e) in &l.relative_error {
            row.push_str(&format!(" {:>10.1e}", e));
        }
        writeln!(out, "{row}")?;
    }
    Ok(())
}

/// `dtcheck limits --derivation FILE [NAME=VALUE…]`.
fn run_derivation(
    file: &std::path::Path,
    words: &[String],
    format: Format,
) -> Result<(), CliError> {
    use super::eval::formula::{load, parse_words_or};
    let certified = load(file)?;
    let formula = certified.formula();
    let one = dtcheck::criterion::Decimal::parse("1").expect("a number");
    let base = parse_words_or(formula, words, Some(&one))?;
    let approaches = dtcheck::formula::approaches(certified.derivation(), formula, &base)
        .map_err(|e| CliError::usage(e.to_string(), None))?;
    let text = match format {
        Format::Json => {
            let json = serde_json::json!({
                "derivation": certified.name(),
                "result": formula.source(),
                "base": formula.inputs().iter().zip(&base)
                    .map(|(i, v)| (i.name.clone(), serde_json::json!(v.text())))
                    .collect::<serde_json::Map<_, _>>(),
                "limits": approaches,
            });
            format!("{json:#}\n")
        }
        Format::Text => {
            let mut out = String::new();
            let base_text: Vec<String> = formula
                .inputs()
                .iter()
                .zip(&base)
                .map(|(i, v)| format!("{}={}", i.name, v.text()))
                .collect();
            out.push_str(&format!(
                "{}: {} at {}\n",
                certified.name(),
                formula.source(),
                base_text.join(" ")
            ));
            if approaches.is_empty() {
                out.push_str(
                    "no limit of the result is declared (see `limit` in derivation/README.md)\n",
                );
            }
            for a in &approaches {
                out.push_str(&format!(
                    "\n{}: {} -> {}, expected {}\n",
                    a.name, a.variable, a.point, a.expected
                ));
                out.push_str("columns per arithmetic: relative error of the correction (result - expected) its result implies (>= 1: lost)\n");
                let mut header = format!(
                    "{:>10} {:>13} {:>13} {:>7}",
                    a.variable, "result", "rel. diff.", "order"
                );
                for arith in dtcheck::formula::approach_arithmetics() {
                    header.push_str(&format!(" {:>10}", arith.to_string()));
                }
                out.push_str(&header);
                out.push('\n');
                for p in &a.points {
                    let mut row = format!(
                        "{:>10.0e} {:>13.6e} {:>13.3e} {:>7}",
                        p.x,
                        p.side,
                        p.relative_difference,
                        p.observed_order
                            .map_or("".to_string(), |o| format!("{o:.2}"))
                    );
                    for (_, e) in &p.correction_error {
                        row.push_str(&format!(
                            " {:>10}",
                            e.map_or("–".to_string(), |e| format!("{e:.1e}"))
                        ));
                    }
                    out.push_str(&row);
                    out.push('\n');
                }
            }
            out
        }
    };
    super::write_stdout(text.as_bytes())
}
