//! The report's "Stability of the scheme" section: its data and its two
//! figures, from the stability analysis of a derivation's schemes
//! ([`crate::model`]).
//!
//! [`figures`] samples the analysed schemes (the exact `G`, bounds and
//! result, evaluated in MPFR) into the spectral-radius and bound-ratio
//! figures; [`view`] turns the analysis into what the template shows, its
//! formulas typeset. Only derivations with `scheme` statements get the
//! section.

use super::FigureRef;
use crate::figures::{
    bound_ratio_against_z, log_space, spectral_radius_against_step, Captioned, RadiusCurve,
    RatioCurve,
};
use crate::model::{Conclusion, Sampler, StabilityReport};
use crate::render::prose::Prose;
use serde::Serialize;

/// The fluids of the example scenes drawn in the spectral-radius figure.
pub const FLUIDS: [&str; 3] = ["water", "glycerol", "mercury"];

/// The symbols a fluid's data replace at a scheme's point: surface
/// tension, density and viscosity.
const FLUID_SYMBOLS: [&str; 3] = ["sigma", "rho", "eta"];

/// The section as the template shows it.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityView {
    /// One per scheme.
    pub schemes: Vec<SchemeView>,
    /// The accuracy requirement against the first scheme's limit.
    pub accuracy: Option<String>,
    /// The stability findings, typeset.
    pub findings: Vec<String>,
    /// The two figures.
    pub figures: Vec<FigureRef>,
    /// Their captions, typeset.
    pub captions: Vec<String>,
}

/// One scheme.
#[derive(Clone, Debug, Serialize)]
pub struct SchemeView {
    /// Its name.
    pub name: String,
    /// The conclusion in words, typeset.
    pub conclusion: String,
    /// Whether it is certified.
    pub certified: bool,
    /// Per limit of the result: approach, ratio and where it is 1, typeset.
    pub limits: Vec<[String; 4]>,
    /// The MPFR evidence in one line.
    pub evidence: Option<String>,
}

/// A scheme's name as a reader sees it: its update formula's products with
/// a centred dot rather than the file's `*`.
fn shown_name(name: &str) -> String {
    name.replace('*', "·")
}

/// `text` with every scheme's name shown as [`shown_name`] does.
fn shown_scheme_names(report: &StabilityReport, text: &str) -> String {
    report.schemes.iter().fold(text.to_string(), |t, s| {
        t.replace(
            &format!("\"{}\"", s.name),
            &format!("“{}”", shown_name(&s.name)),
        )
    })
}

/// The result's name as the figures print it: `(1.9)` for `rhs of 1.9`.
fn result_name(report: &StabilityReport) -> String {
    report
        .schemes
        .iter()
        .find_map(|s| s.comparison.as_ref())
        .map_or_else(
            || "the result".to_string(),
            |c| format!("({})", c.result.rsplit(' ').next().unwrap_or(&c.result)),
        )
}

/// The fluids' σ, ρ, η at the first scheme's point, one curve each, when
/// the scheme's point gives those symbols values; otherwise the point
/// itself.
fn parameter_sets(sampler: &Sampler) -> Vec<(String, Vec<(&'static str, f64)>)> {
    if FLUID_SYMBOLS.iter().all(|s| sampler.has_value(s)) {
        FLUIDS
            .iter()
            .filter_map(|name| crate::physics::fluid(name))
            .map(|f| {
                (
                    f.label.to_string(),
                    vec![("sigma", f.sigma), ("rho", f.rho), ("eta", f.eta)],
                )
            })
            .collect()
    } else {
        vec![("the scheme's point".to_string(), Vec::new())]
    }
}

/// The spectral radius of the first bounded scheme's `G` against the step
/// over the result, for each parameter set.
pub fn radius_curves(report: &StabilityReport) -> Option<(String, Vec<RadiusCurve>)> {
    let scheme = report
        .schemes
        .iter()
        .find(|s| s.conclusion == Conclusion::Bounded && s.certified)?;
    let sampler = scheme.sampler.as_ref()?;
    let mut curves = Vec::new();
    for (label, overrides) in parameter_sets(sampler) {
        let Some(sample) = sampler.sample(&overrides) else {
            continue;
        };
        let Some(result) = sample.result.filter(|r| *r > 0.0 && r.is_finite()) else {
            continue;
        };
        let bound_ratio = sample.bound / result;
        if !bound_ratio.is_finite() {
            continue;
        }
        let high = (bound_ratio * 2.0).clamp(4.0, 1e3);
        let points = log_space(0.1, high, 241)
            .into_iter()
            .filter_map(|x| Some((x, sampler.spectral_radius(&overrides, x * result)?)))
            .collect();
        curves.push(RadiusCurve {
            label,
            points,
            bound_ratio,
        });
    }
    (!curves.is_empty()).then(|| (shown_name(&scheme.name), curves))
}

/// The ratio of each bounded scheme's limit to the result against `Z`,
/// the first limit variable of the comparison swept over ten decades
/// around the scheme's point.
pub fn ratio_curves(report: &StabilityReport) -> Vec<RatioCurve> {
    let mut out = Vec::new();
    for s in &report.schemes {
        let (Some(sampler), Some(c)) = (&s.sampler, &s.comparison) else {
            continue;
        };
        if !s.certified {
            continue;
        }
        let Some(variable) = c.limits.first().and_then(|l| l.approach.split(' ').next()) else {
            continue;
        };
        let base = sampler
            .value(variable)
            .filter(|v| *v > 0.0 && v.is_finite())
            .unwrap_or(1.0);
        let points: Vec<(f64, f64)> = log_space(base * 1e-5, base * 1e5, 201)
            .into_iter()
            .filter_map(|v| {
                let sample = sampler.sample(&[(variable, v)])?;
                Some((sample.z?, sample.bound / sample.result?))
            })
            .collect();
        if !points.is_empty() {
            out.push(RatioCurve {
                scheme: shown_name(&s.name),
                points,
            });
        }
    }
    out
}

/// The section's figures, `(id, figure)`, to be rendered beside the page.
pub fn figures(report: &StabilityReport) -> Vec<(String, Captioned)> {
    let result = result_name(report);
    let mut out = Vec::new();
    if let Some((scheme, curves)) = radius_curves(report) {
        out.push((
            "stability-spectral-radius".to_string(),
            spectral_radius_against_step(&scheme, &result, &curves),
        ));
    }
    let ratios = ratio_curves(report);
    if !ratios.is_empty() {
        out.push((
            "stability-ratio-vs-z".to_string(),
            bound_ratio_against_z(&result, &ratios),
        ));
    }
    out
}

/// The section's data, its formulas typeset by `prose`.
pub fn view(report: &StabilityReport, figures: &[FigureRef], prose: &Prose<'_>) -> StabilityView {
    let schemes = report
        .schemes
        .iter()
        .map(|s| {
            let conclusion = match (s.conclusion, &s.bound) {
                (Conclusion::Bounded, Some(b)) => format!(
                    "stable (every root of the characteristic polynomial in the closed unit \
                     disc) exactly when {}",
                    prose.formula(b)
                ),
                (Conclusion::StableForAll, _) => "stable for every step".to_string(),
                (Conclusion::UnstableForAll, _) => "unstable for every step".to_string(),
                _ => format!(
                    "unproved: {}",
                    prose.html(s.reason.as_deref().unwrap_or("no reduction was certified"))
                ),
            };
            let limits = s
                .comparison
                .iter()
                .flat_map(|c| &c.limits)
                .map(|l| {
                    [
                        prose.html(&l.approach),
                        match l.ratio.as_str() {
                            "0" => "0".to_string(),
                            "inf" => "∞".to_string(),
                            r => prose.formula(r),
                        },
                        l.result_over_scheme
                            .as_deref()
                            .map_or("–".to_string(), |w| prose.formula(w)),
                        l.coincide_when
                            .as_deref()
                            .map_or("–".to_string(), |w| prose.formula(w)),
                    ]
                })
                .collect();
            let evidence = s.evidence.as_ref().map(|e| {
                let behaviour: Vec<String> = e
                    .iterations
                    .iter()
                    .map(|i| format!("{} at ({}) × the bound", i.behaviour, i.factor))
                    .collect();
                format!(
                    "{}-bit MPFR at the scheme’s point: spectral radius {} at the bound; the \
                     recurrence {}",
                    e.precision,
                    if e.radius_is_one {
                        "1 to the working precision"
                    } else {
                        "not 1"
                    },
                    behaviour.join(", ")
                )
            });
            SchemeView {
                name: shown_name(&s.name),
                conclusion,
                certified: s.certified,
                limits,
                evidence: evidence.map(|e| prose.html(&e)),
            }
        })
        .collect();
    StabilityView {
        schemes,
        accuracy: report
            .accuracy
            .as_deref()
            .map(|a| prose.html(&shown_scheme_names(report, a))),
        findings: report
            .findings
            .iter()
            .map(|f| {
                prose.html(&shown_scheme_names(
                    report,
                    &format!("{}: {}", f.subject, f.message),
                ))
            })
            .collect(),
        figures: figures.to_vec(),
        captions: figures.iter().map(|f| prose.html(&f.caption)).collect(),
    }
}
