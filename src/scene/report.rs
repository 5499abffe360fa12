//! Evaluating a [`Scene`]: for each spacing H, Δt in the cheapest
//! sufficient arithmetic, the regime, which terms matter at the tolerance,
//! and the published criteria beside the note's bound. The result is plain
//! serializable data ([`SceneReport`]) for the terminal, JSON and the HTML
//! report alike.

use super::cost::ns_per_eval;
use super::file::Scene;
use super::precision::{binary64_safe, candidates, choose, Candidate};
use super::stability::StabilityAt;
use super::terms::{term_checks, TermCheck};
use crate::criterion::{
    dd_right_digits, Arithmetic, Bound, Evaluator, Point, Precision, Regime, TypedParams, Value,
};
use crate::physics::{note_as_galusinski_vigneaux, Criterion};
use serde::Serialize;

/// The published criteria a scene is compared with.
pub const COMPARED: [Criterion; 4] = [
    Criterion::Brackbill,
    Criterion::DennerVanWachem2015,
    Criterion::GalusinskiVigneaux,
    Criterion::DennerEvrardVanWachem2022,
];

/// The Z thresholds of the regimes (those of [`Regime::from_z`]).
pub const REGIME_THRESHOLDS: &str = "capillary Z < 0.1, mixed 0.1 ≤ Z ≤ 10, viscous Z > 10";

/// How to evaluate a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EvalOptions {
    /// Time every candidate arithmetic on the scene's points (a few
    /// milliseconds); off gives reproducible output.
    pub measure_cost: bool,
}

impl Default for EvalOptions {
    fn default() -> EvalOptions {
        EvalOptions { measure_cost: true }
    }
}

/// Everything a scene reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneReport {
    /// The validated scene.
    pub scene: Scene,
    /// ν = dimensions − 1.
    pub nu: u8,
    /// Why there is no limit at all (ν = 0 or σ = 0), if so.
    pub no_limit: Option<String>,
    /// The note's A, B, C as Galusinski–Vigneaux constants (c₁, c₂) =
    /// (AB/ν, ABC/ν); absent for ν = 0.
    pub equivalent_gv: Option<GvPair>,
    /// The arithmetic chosen and the alternatives.
    pub arithmetic: ArithmeticChoice,
    /// The regime thresholds used.
    pub regime_thresholds: &'static str,
    /// One entry per spacing.
    pub points: Vec<PointReport>,
}

/// (c₁, c₂) of the Galusinski–Vigneaux form.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GvPair {
    /// c₁ = AB/ν.
    pub c1: f64,
    /// c₂ = ABC/ν.
    pub c2: f64,
}

/// The arithmetic a scene was evaluated in and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ArithmeticChoice {
    /// The chosen arithmetic's name.
    pub chosen: String,
    /// Why it was chosen.
    pub reason: String,
    /// Every candidate in order of cost, with its bound.
    pub candidates: Vec<CandidateCost>,
}

/// A candidate with its measured cost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CandidateCost {
    /// The candidate.
    #[serde(flatten)]
    pub candidate: Candidate,
    /// Whether it is the chosen one.
    pub chosen: bool,
    /// Median ns per evaluation on the scene's points, when measured.
    pub ns_per_eval: Option<f64>,
}

/// The results for one spacing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointReport {
    /// H, m.
    pub h: f64,
    /// The note's bound, absent when there is no limit.
    pub note: Option<NoteBound>,
    /// The published criteria at this H.
    pub published: Vec<PublishedValue>,
    /// The stability limit of the scene's position update, and the
    /// recommended step (absent without a limit).
    pub stability: Option<StabilityAt>,
}

/// The note's bound (1.9) at one spacing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NoteBound {
    /// Δt, s, rounded to binary64 (0 or ∞ when Δt lies outside the
    /// binary64 range: `null` in JSON, where `dt_text` has the value).
    #[serde(serialize_with = "binary64_or_null")]
    pub dt: f64,
    /// Δt in the chosen arithmetic, with the digits the tolerance justifies.
    pub dt_text: String,
    /// b, s.
    pub b: f64,
    /// c, s².
    pub c: f64,
    /// Z = b/(2√c).
    pub z: f64,
    /// `capillary`, `mixed` or `viscous`.
    pub regime: &'static str,
    /// The capillary-only bound √c against Δt.
    pub capillary_only: TermCheck,
    /// The viscous-only bound b against Δt.
    pub viscous_only: TermCheck,
    /// The simplest formula within the tolerance of Δt.
    pub sufficient_formula: &'static str,
}

/// A published criterion at one spacing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PublishedValue {
    /// Short name.
    pub label: &'static str,
    /// Formula, as published.
    pub formula: &'static str,
    /// Publication.
    pub source: &'static str,
    /// `limited`, `no_limit` (σ = 0), or `overflow` / `underflow` when its
    /// binary64 evaluation leaves the binary64 range.
    pub status: &'static str,
    /// Its Δt, s (absent unless the status is `limited`).
    pub dt: Option<f64>,
    /// Its Δt over the note's (absent when either is unbounded).
    pub ratio_to_note: Option<f64>,
}

/// The full formula (1.9).
pub const FULL_FORMULA: &str = "b/2 + √(b²/4 + c)";

fn binary64_or_null<S: serde::Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() && *x != 0.0 {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// A published Δt, computed in binary64: its status and value.
fn published_dt(dt: f64, no_limit: bool) -> (&'static str, Option<f64>) {
    if no_limit {
        ("no_limit", None)
    } else if dt.is_nan() || dt.is_infinite() {
        ("overflow", None)
    } else if dt == 0.0 {
        ("underflow", None)
    } else {
        ("limited", Some(dt))
    }
}

/// Significant digits the tolerance justifies, capped by what the
/// arithmetic carries.
fn digits(tolerance: f64, arithmetic: Arithmetic) -> usize {
    let wanted = (-tolerance.log10()).ceil().max(1.0) as usize + 1;
    let carried = match arithmetic {
        // The right digits of a normal double-double (the scene chooses dd
        // only for Δt well inside the binary64 range).
        Arithmetic::DoubleDouble => dd_right_digits(1.0),
        Arithmetic::Mpfr(p) | Arithmetic::Interval(p) => p.decimal_digits() - 1,
        _ => 17,
    };
    wanted.min(carried)
}

fn decimal(value: &Value, digits: usize) -> String {
    let precision = Precision::new(256.max(digits as u64 * 4)).expect("in range");
    value
        .to_mpfr(precision)
        .as_float()
        .to_string_radix(10, Some(digits))
}

/// Evaluates a scene.
pub fn evaluate(scene: &Scene, options: EvalOptions) -> SceneReport {
    let nu = scene.scheme.dimensions - 1;
    let no_limit = if nu == 0 {
        Some(
            "no surface-tension limit: one space dimension (ν = 0), a free surface is a \
             point with no curvature"
                .to_string(),
        )
    } else if scene.fluid.sigma == 0.0 {
        Some("no surface-tension limit: σ = 0".to_string())
    } else {
        None
    };
    let hs = scene.spacing.values();
    let typed = scene.typed_points();
    // The points as `arithmetic` reads them: a validated scene's values
    // all lie within the binary64 range.
    let points = |arithmetic: Arithmetic| -> Vec<Point> {
        typed
            .iter()
            .map(|t| {
                Point::from_typed(arithmetic, t.clone())
                    .expect("a validated scene's values lie within the binary64 range")
            })
            .collect()
    };

    // Δt in binary64 first, to know whether the binary64-based bounds hold.
    let mut f64_eval = Evaluator::new(Arithmetic::F64);
    let binary64_ok = points(Arithmetic::F64).iter().all(|p| {
        f64_eval
            .dt_at(p)
            .is_ok_and(|v| v.is_none_or(|v| binary64_safe(v.to_f64())))
    });
    let inputs_binary64 = typed.iter().all(TypedParams::all_binary64);
    let list = candidates(scene.tolerance, binary64_ok, inputs_binary64);
    let index = choose(&list);
    let chosen = list[index].arithmetic;
    let cheaper: Vec<String> = list[..index]
        .iter()
        .map(|c| format!("{} ({:.1e})", c.arithmetic, c.error_bound))
        .collect();
    let reason = if no_limit.is_some() {
        "nothing to evaluate: there is no limit".to_string()
    } else {
        let mut reason = format!(
            "the cheapest arithmetic whose error bound {:.1e} meets the tolerance {:e}",
            list[index].error_bound, scene.tolerance
        );
        if !cheaper.is_empty() {
            reason += &format!("; cheaper but insufficient: {}", cheaper.join(", "));
        }
        if !binary64_ok {
            reason += "; Δt lies outside 2⁻⁹⁶⁰ … 2¹⁰⁰⁰, where the binary64 bounds do not hold";
        }
        reason
    };
    let measure = options.measure_cost && no_limit.is_none();
    let candidates = list
        .into_iter()
        .enumerate()
        .map(|(i, candidate)| CandidateCost {
            ns_per_eval: if measure {
                ns_per_eval(candidate.arithmetic, &points(candidate.arithmetic))
            } else {
                None
            },
            candidate,
            chosen: i == index,
        })
        .collect();

    let fluid = scene.fluid.as_fluid();
    let mut evaluator = Evaluator::new(chosen);
    let digits = digits(scene.tolerance, chosen);
    let points = hs
        .iter()
        .zip(points(chosen))
        .map(|(&h, p)| {
            let bound = evaluator.bound_at(&p).expect(
                "the chosen arithmetic represents Δt: a binary64 one only within 2⁻⁹⁶⁰ … 2¹⁰⁰⁰",
            );
            let note = match (&no_limit, bound) {
                (None, Bound::Limited(limit)) => {
                    let z = limit.z.to_f64();
                    let b = limit.b.to_f64();
                    let sqrt_c = limit
                        .c
                        .to_mpfr(Precision::new(128).expect("in range"))
                        .square_root()
                        .to_f64();
                    let (capillary_only, viscous_only) = term_checks(z, b, sqrt_c, scene.tolerance);
                    let sufficient_formula = if capillary_only.suffices {
                        "√c"
                    } else if viscous_only.suffices {
                        "b"
                    } else {
                        FULL_FORMULA
                    };
                    Some(NoteBound {
                        dt: limit.dt.to_f64(),
                        dt_text: decimal(&limit.dt, digits),
                        b,
                        c: limit.c.to_f64(),
                        z,
                        regime: Regime::from_z(z).as_str(),
                        capillary_only,
                        viscous_only,
                        sufficient_formula,
                    })
                }
                _ => None,
            };
            let published = COMPARED
                .iter()
                .map(|&criterion| {
                    let (status, dt) =
                        published_dt(criterion.dt(h, &fluid, None), scene.fluid.sigma == 0.0);
                    PublishedValue {
                        label: criterion.label(),
                        formula: criterion.formula(),
                        source: criterion.source(),
                        status,
                        dt,
                        ratio_to_note: dt.zip(note.as_ref()).map(|(d, n)| d / n.dt),
                    }
                })
                .collect();
            let stability = note
                .as_ref()
                .and_then(|n| super::stability::stability_at(scene, h, n.dt));
            PointReport {
                h,
                note,
                published,
                stability,
            }
        })
        .collect();
    SceneReport {
        equivalent_gv: (nu > 0).then(|| {
            let k = note_as_galusinski_vigneaux(&scene.scheme);
            GvPair { c1: k.c1, c2: k.c2 }
        }),
        scene: scene.clone(),
        nu,
        no_limit,
        arithmetic: ArithmeticChoice {
            chosen: chosen.to_string(),
            reason,
            candidates,
        },
        regime_thresholds: REGIME_THRESHOLDS,
        points,
    }
}
