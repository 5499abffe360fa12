//! Scenes for any derivation: a scene file that names a derivation binds
//! the symbols of that derivation's certified `result` to a fluid of the
//! table, to values with units, or to one range, and gets, for each point,
//! the result, how far each of the derivation's declared limits (its
//! simpler models) is from it, which of them already meets the tolerance,
//! and the cheapest arithmetic whose error bound meets it.
//!
//! ```toml
//! name = "Water, explicit viscous limit"
//! derivation = "../examples/explicit-viscous-limit.deriv"  # relative to this file
//! fluid = "water"        # binds σ, ρ, η and ν_k = η/ρ by their dimensions
//! tolerance = 1e-6       # relative accuracy required; default 1e-6
//!
//! [values]               # every other symbol of the result
//! C = 4
//! H = { from = "1 um", to = "1 mm", count = 7 }
//! ```
//!
//! A fluid binds each input of the result whose declared `dim` is that of
//! a surface tension (kg s⁻²), a density (kg m⁻³), a dynamic viscosity
//! (kg m⁻¹ s⁻¹) or a kinematic viscosity (m² s⁻¹, bound to η/ρ), when
//! exactly one input has that dimension; `[values]` binds the rest, and
//! overrides the fluid. A value with a unit must have its symbol's declared
//! dimension. The file is read here; the derivation is read, certified and
//! compiled by the caller, which passes its [`Formula`].

use crate::algebra::dimension::Dimension;
use crate::criterion::{Arithmetic, Decimal, Precision};
use crate::formula::{Evaluation, Formula};
use crate::physics::fluid;
use crate::syntax::ast::{Derivation, UnitFactor};
use crate::syntax::span::Span;
use crate::units::{parse_quantity, Dimension as UnitDimension};
use rug::Float;
use serde::Serialize;

/// Most points of a range.
const MAX_POINTS: u32 = 200;

/// A scene for a derivation, as read from its file.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedScene {
    /// The scene's name.
    pub name: String,
    /// The derivation's path as written (relative to the scene file).
    pub derivation: String,
    /// The fluid named, if any.
    pub fluid: Option<String>,
    /// The relative accuracy required.
    pub tolerance: f64,
    /// `[values]`: symbol, and its value(s) as written.
    pub values: Vec<(String, SceneValue)>,
}

/// One value of `[values]`.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneValue {
    /// A number, or a number with a unit.
    One(String),
    /// `count` log-spaced values from `from` to `to`.
    Range {
        /// The first, as written.
        from: String,
        /// The last, as written.
        to: String,
        /// How many.
        count: u32,
    },
}

/// Whether a scene file names a derivation (and is read by
/// [`parse_derived_scene`] rather than [`super::parse_scene`]).
pub fn names_a_derivation(source: &str) -> bool {
    source
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("derivation"))
}

/// Reads a scene that names a derivation; every problem is listed.
pub fn parse_derived_scene(source: &str) -> Result<DerivedScene, Vec<String>> {
    let table: toml::Table = source
        .parse()
        .map_err(|e: toml::de::Error| vec![e.to_string()])?;
    let mut errors = Vec::new();
    let text = |key: &str, errors: &mut Vec<String>| match table.get(key) {
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(_) => {
            errors.push(format!("`{key}` must be a string"));
            None
        }
        None => None,
    };
    let name = text("name", &mut errors).unwrap_or_else(|| {
        errors.push("`name` is required".into());
        String::new()
    });
    let derivation = text("derivation", &mut errors).unwrap_or_default();
    let fluid_name = text("fluid", &mut errors);
    if let Some(f) = &fluid_name {
        if fluid(f).is_none() {
            errors.push(format!(
                "unknown fluid `{f}` (see derivation/scenes/README.md)"
            ));
        }
    }
    let tolerance = match table.get("tolerance") {
        None => super::DEFAULT_TOLERANCE,
        Some(toml::Value::Float(x)) if *x > 0.0 && *x < 1.0 => *x,
        Some(toml::Value::Integer(_)) | Some(toml::Value::Float(_)) => {
            errors.push("`tolerance` must lie strictly between 0 and 1".into());
            super::DEFAULT_TOLERANCE
        }
        Some(_) => {
            errors.push("`tolerance` must be a number".into());
            super::DEFAULT_TOLERANCE
        }
    };
    for key in table.keys() {
        if !["name", "derivation", "fluid", "tolerance", "values"].contains(&key.as_str()) {
            errors.push(format!(
                "unknown key `{key}` in a derivation's scene (keys: name, derivation, fluid, \
                 tolerance, [values])"
            ));
        }
    }
    let mut values = Vec::new();
    match table.get("values") {
        None => {}
        Some(toml::Value::Table(t)) => {
            for (symbol, v) in t {
                match scene_value(v) {
                    Ok(v) => values.push((symbol.clone(), v)),
                    Err(e) => errors.push(format!("values.{symbol}: {e}")),
                }
            }
        }
        Some(_) => errors.push("`values` must be a table of symbol = value".into()),
    }
    if values
        .iter()
        .filter(|(_, v)| matches!(v, SceneValue::Range { .. }))
        .count()
        > 1
    {
        errors.push("at most one symbol may be given a range".into());
    }
    if errors.is_empty() {
        Ok(DerivedScene {
            name,
            derivation,
            fluid: fluid_name,
            tolerance,
            values,
        })
    } else {
        Err(errors)
    }
}

fn scene_value(v: &toml::Value) -> Result<SceneValue, String> {
    match v {
        toml::Value::Integer(n) => Ok(SceneValue::One(n.to_string())),
        // A TOML float is written as its shortest round trip (binary64 reads
        // the same number).
        toml::Value::Float(x) => Ok(SceneValue::One(format!("{x:e}"))),
        toml::Value::String(s) => Ok(SceneValue::One(s.clone())),
        toml::Value::Table(t) => {
            let field = |k: &str| match t.get(k) {
                Some(toml::Value::String(s)) => Ok(s.clone()),
                Some(toml::Value::Integer(n)) => Ok(n.to_string()),
                Some(toml::Value::Float(x)) => Ok(format!("{x:e}")),
                _ => Err(format!("a range needs `{k}`")),
            };
            let count = match t.get("count") {
                Some(toml::Value::Integer(n)) if (1..=i64::from(MAX_POINTS)).contains(n) => {
                    *n as u32
                }
                _ => return Err(format!("a range needs `count`, 1 to {MAX_POINTS}")),
            };
            Ok(SceneValue::Range {
                from: field("from")?,
                to: field("to")?,
                count,
            })
        }
        _ => Err("a value is a number, a string such as \"20 um\", or { from, to, count }".into()),
    }
}

/// Where a bound value comes from.
#[derive(Clone, Debug, Serialize)]
pub struct Binding {
    /// The symbol.
    pub symbol: String,
    /// Its value(s), in SI.
    pub value: String,
    /// `scene` or `fluid water (σ)`.
    pub source: String,
}

/// One simpler model (a declared limit) at one point.
#[derive(Clone, Debug, Serialize)]
pub struct SimplerModel {
    /// The limit's name.
    pub name: String,
    /// Its expression.
    pub expression: String,
    /// Its value.
    pub value: Option<f64>,
    /// |result − model| / |result|, from MPFR at 256 bits.
    pub relative_difference: Option<f64>,
    /// Whether that is within the tolerance.
    pub meets_tolerance: bool,
}

/// One point of a derivation's scene.
#[derive(Clone, Debug, Serialize)]
pub struct DerivedPoint {
    /// The inputs, in the result's order.
    pub inputs: Vec<(String, f64)>,
    /// The correctly rounded result, or why there is none.
    pub result: Result<f64, String>,
    /// Every declared limit of the result at this point.
    pub simpler_models: Vec<SimplerModel>,
    /// The first simpler model that meets the tolerance.
    pub simpler_model_meeting_tolerance: Option<String>,
    /// The cheapest arithmetic whose error bound meets the tolerance.
    pub arithmetic: String,
    /// Why that one.
    pub arithmetic_reason: String,
}

/// A derivation's scene, evaluated.
#[derive(Clone, Debug, Serialize)]
pub struct DerivedSceneReport {
    /// The scene's name.
    pub name: String,
    /// The derivation (display name) and its result (`rhs of v.8`).
    pub derivation: String,
    /// See above.
    pub result: String,
    /// The relative accuracy required.
    pub tolerance: f64,
    /// Where every input's value comes from.
    pub bindings: Vec<Binding>,
    /// The symbol given a range, if any.
    pub swept: Option<String>,
    /// The points.
    pub points: Vec<DerivedPoint>,
}

fn dim(kg: i32, m: i32, s: i32) -> Dimension {
    let f = |unit: &str, exponent: i32| UnitFactor {
        unit: unit.into(),
        exponent,
        span: Span::new(0, 0),
    };
    Dimension::from_units(&[f("kg", kg), f("m", m), f("s", s)]).unwrap_or_default()
}

fn unit_dim(d: UnitDimension) -> Dimension {
    dim(d.kg, d.m, d.s)
}

/// The values of one `[values]` entry, checked against the dimension.
fn read_values(
    symbol: &str,
    v: &SceneValue,
    want: Option<Dimension>,
) -> Result<Vec<Decimal>, String> {
    let one = |text: &str| -> Result<Decimal, String> {
        let q = parse_quantity(text).map_err(|e| format!("{symbol} = \"{text}\": {e}"))?;
        if let Some(want) = want {
            // A bare number is taken in SI.
            if q.dimension != UnitDimension::NONE && unit_dim(q.dimension) != want {
                return Err(format!(
                    "{symbol} = \"{text}\" has the wrong dimension for the symbol's declared `dim`"
                ));
            }
        }
        Decimal::parse(&q.si).map_err(|e| format!("{symbol} = \"{text}\": {e}"))
    };
    match v {
        SceneValue::One(t) => Ok(vec![one(t)?]),
        SceneValue::Range { from, to, count } => {
            let (a, b) = (one(from)?, one(to)?);
            let (x0, x1) = (a.to_f64(), b.to_f64());
            if !(x0 > 0.0 && x1 > 0.0) {
                return Err(format!(
                    "{symbol}: a range is log-spaced and needs positive ends"
                ));
            }
            let n = *count;
            Ok((0..n)
                .map(|i| match i {
                    0 => a.clone(),
                    i if i == n - 1 => b.clone(),
                    i => Decimal::shortest(x0 * (x1 / x0).powf(f64::from(i) / f64::from(n - 1))),
                })
                .collect())
        }
    }
}

/// Evaluates `scene` for `derivation`'s certified result `formula`
/// (`name`: the derivation's display name).
pub fn evaluate_derived(
    scene: &DerivedScene,
    name: &str,
    derivation: &Derivation,
    formula: &Formula,
) -> Result<DerivedSceneReport, Vec<String>> {
    let mut errors = Vec::new();
    let declared = |symbol: &str| {
        derivation
            .symbols
            .iter()
            .find(|s| s.name.value == symbol)
            .and_then(|s| Dimension::from_units(&s.dimension))
    };
    for (symbol, _) in &scene.values {
        if !formula.inputs().iter().any(|i| i.name == *symbol) {
            let names: Vec<&str> = formula.inputs().iter().map(|i| i.name.as_str()).collect();
            errors.push(format!(
                "`{symbol}` is not a symbol of the result (its symbols: {})",
                names.join(", ")
            ));
        }
    }
    let table = scene.fluid.as_deref().and_then(fluid);
    let properties: Vec<(Dimension, &str, Option<f64>)> = match table {
        Some(f) => vec![
            (dim(1, 0, -2), "σ", Some(f.sigma)),
            (dim(1, -3, 0), "ρ", Some(f.rho)),
            (dim(1, -1, -1), "η", Some(f.eta)),
            (dim(0, 2, -1), "ν_k = η/ρ", Some(f.eta / f.rho)),
        ],
        None => Vec::new(),
    };
    let mut bindings = Vec::new();
    let mut columns: Vec<Vec<Decimal>> = Vec::new();
    let mut swept = None;
    for input in formula.inputs() {
        let want = declared(&input.name);
        if let Some((_, v)) = scene.values.iter().find(|(s, _)| *s == input.name) {
            match read_values(&input.name, v, want) {
                Ok(values) => {
                    if values.len() > 1 || matches!(v, SceneValue::Range { .. }) {
                        swept = Some(input.name.clone());
                    }
                    bindings.push(Binding {
                        symbol: input.name.clone(),
                        value: match v {
                            SceneValue::One(t) => t.clone(),
                            SceneValue::Range { from, to, count } => {
                                format!("{count} values from {from} to {to}")
                            }
                        },
                        source: "scene".into(),
                    });
                    columns.push(values);
                }
                Err(e) => errors.push(e),
            }
            continue;
        }
        // By dimension, from the fluid, when exactly one input has it.
        let bound = properties.iter().find(|(d, _, _)| Some(*d) == want);
        let unique = want.is_some_and(|w| {
            formula
                .inputs()
                .iter()
                .filter(|i| declared(&i.name) == Some(w))
                .count()
                == 1
        });
        match (bound, unique, table) {
            (Some((_, what, Some(x))), true, Some(f)) => {
                bindings.push(Binding {
                    symbol: input.name.clone(),
                    value: crate::criterion::shortest_f64(*x),
                    source: format!("fluid {} ({what})", f.name),
                });
                columns.push(vec![Decimal::shortest(*x)]);
            }
            (Some(_), false, Some(_)) => errors.push(format!(
                "`{}` has a fluid property's dimension, but so has another symbol of the result: \
                 give it in [values]",
                input.name
            )),
            _ => errors.push(format!(
                "`{}` has no value: give it in [values]{}",
                input.name,
                if table.is_none() {
                    " (or name a fluid for σ, ρ, η, ν_k)"
                } else {
                    ""
                }
            )),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let count = columns.iter().map(Vec::len).max().unwrap_or(1);
    let reference = Precision::new(256).expect("in range");
    let limits: Vec<_> = derivation
        .limits
        .iter()
        .filter(|l| {
            derivation
                .result
                .as_ref()
                .is_some_and(|r| r.step.value == l.step.value && r.side.value == l.side.value)
        })
        .filter_map(|l| {
            Formula::compile(derivation, &l.expected)
                .ok()
                .map(|f| (l.name.value.clone(), l.expected.to_string(), f))
        })
        .collect();
    let mut points = Vec::new();
    for k in 0..count {
        let values: Vec<Decimal> = columns
            .iter()
            .map(|c| c[k.min(c.len() - 1)].clone())
            .collect();
        let exact = formula.evaluate(Arithmetic::Mpfr(reference), &values);
        let result = formula
            .evaluate(Arithmetic::Correct, &values)
            .map(|v| v.f64)
            .map_err(|e| e.to_string());
        let simpler_models: Vec<SimplerModel> = limits
            .iter()
            .map(|(name, expression, f)| {
                let at: Option<Vec<Decimal>> = f
                    .inputs()
                    .iter()
                    .map(|i| {
                        let j = formula.inputs().iter().position(|x| x.name == i.name)?;
                        Some(values[j].clone())
                    })
                    .collect();
                let model = at.and_then(|at| f.evaluate(Arithmetic::Mpfr(reference), &at).ok());
                let difference = match (&exact, &model) {
                    (Ok(e), Some(m)) => relative_difference(e, m, reference.bits()),
                    _ => None,
                };
                SimplerModel {
                    name: name.clone(),
                    expression: expression.clone(),
                    value: model.map(|m| m.f64),
                    relative_difference: difference,
                    meets_tolerance: difference.is_some_and(|d| d <= scene.tolerance),
                }
            })
            .collect();
        let simpler = simpler_models
            .iter()
            .find(|m| m.meets_tolerance)
            .map(|m| m.name.clone());
        let (arithmetic, arithmetic_reason) = cheapest(formula, &values, scene.tolerance, &result);
        points.push(DerivedPoint {
            inputs: formula
                .inputs()
                .iter()
                .zip(&values)
                .map(|(i, v)| (i.name.clone(), v.to_f64()))
                .collect(),
            result,
            simpler_models,
            simpler_model_meeting_tolerance: simpler,
            arithmetic,
            arithmetic_reason,
        });
    }
    Ok(DerivedSceneReport {
        name: scene.name.clone(),
        derivation: name.to_string(),
        result: formula.source().to_string(),
        tolerance: scene.tolerance,
        bindings,
        swept,
        points,
    })
}

fn relative_difference(exact: &Evaluation, model: &Evaluation, bits: u32) -> Option<f64> {
    let (e, m) = (exact.mpfr_value(bits), model.mpfr_value(bits));
    if e.is_zero() {
        return None;
    }
    let d = Float::with_val(bits, &e - &m) / &e;
    Some(d.abs().to_f64())
}

/// The cheapest arithmetic whose error bound meets `tolerance` at `values`:
/// `f64` (proved within ½ + 2⁻⁸ ulp, so 2⁻⁵²·(1 + 2⁻⁷) relative) where the
/// result is a normal binary64, else the first `interval:BITS` (64, 128, …)
/// whose enclosure is narrower than the tolerance, measured.
fn cheapest(
    formula: &Formula,
    values: &[Decimal],
    tolerance: f64,
    correct: &Result<f64, String>,
) -> (String, String) {
    let f64_bound = f64::EPSILON * (1.0 + 1.0 / 128.0);
    if tolerance >= f64_bound && correct.as_ref().is_ok_and(|x| x.is_normal()) {
        return (
            "f64".into(),
            format!("proved within ½ + 2⁻⁸ ulp, {f64_bound:.2e} relative"),
        );
    }
    let mut bits = 64;
    while bits <= 65_536 {
        if let Ok(p) = Precision::new(bits) {
            if let Ok(v) = formula.evaluate(Arithmetic::Interval(p), values) {
                if let Some(width) = v.relative_width() {
                    if width <= tolerance {
                        return (
                            format!("interval:{bits}"),
                            format!("enclosure measured {width:.2e} wide, relative"),
                        );
                    }
                }
            }
        }
        bits *= 2;
    }
    (
        "none".into(),
        "no interval up to 65536 bits is narrow enough".into(),
    )
}

/// The report as text for people.
pub fn render_derived_text(report: &DerivedSceneReport) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "{}\n  derivation {}: {}, tolerance {:e}\n",
        report.name, report.derivation, report.result, report.tolerance
    ));
    for b in &report.bindings {
        out.push_str(&format!("  {} = {}   ({})\n", b.symbol, b.value, b.source));
    }
    let models: Vec<&str> = report
        .points
        .first()
        .map(|p| p.simpler_models.iter().map(|m| m.name.as_str()).collect())
        .unwrap_or_default();
    let mut header = format!(
        "  {:>12} {:>24}",
        report.swept.as_deref().unwrap_or("point"),
        "result (correct)"
    );
    for m in &models {
        header.push_str(&format!(" {:>22}", format!("|Δ| {m}")));
    }
    header.push_str("  simpler model within tolerance  arithmetic");
    out.push_str(&header);
    out.push('\n');
    for (k, p) in report.points.iter().enumerate() {
        let x = match &report.swept {
            Some(s) => p
                .inputs
                .iter()
                .find(|(n, _)| n == s)
                .map_or(String::new(), |(_, v)| format!("{v:.4e}")),
            None => format!("{}", k + 1),
        };
        let result = match &p.result {
            Ok(v) => crate::criterion::shortest_f64(*v),
            Err(e) => e.clone(),
        };
        let mut row = format!("  {x:>12} {result:>24}");
        for m in &p.simpler_models {
            let d = m
                .relative_difference
                .map_or("–".to_string(), |d| format!("{d:.3e}"));
            row.push_str(&format!(" {d:>22}"));
        }
        row.push_str(&format!(
            "  {:<30}  {} ({})",
            p.simpler_model_meeting_tolerance
                .as_deref()
                .unwrap_or("none"),
            p.arithmetic,
            p.arithmetic_reason
        ));
        out.push_str(&row);
        out.push('\n');
    }
    if models.is_empty() {
        out.push_str(
            "  (the derivation declares no limit of its result: no simpler model to compare)\n",
        );
    }
    out
}
