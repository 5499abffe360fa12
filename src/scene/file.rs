//! The scene file format: TOML read with serde, every value kept with its
//! byte span, then validated into a [`Scene`] with every problem reported
//! (not only the first).
//!
//! ```toml
//! name = "Water droplet, 1 mm, 50 particles across"
//! dimensions = 3            # 1, 2 or 3; ν = dimensions − 1
//! fluid = "water"           # from the built-in table, or give sigma, rho, eta
//! spacing = "20 um"         # or { from = "1 um", to = "1 mm", count = 13 }
//! A = 0.5                   # default 0.5
//! B = 0.5                   # default 0.5
//! C = 4                     # default 4
//! tolerance = 1e-6          # relative accuracy required of Δt; default 1e-6
//! position_update = "symplectic"  # or "explicit", "trapezoidal"; default symplectic
//! safety = 0.8              # recommended Δt = safety × min(Δt, stable Δt); default 1
//! ```
//!
//! Every value is kept as written (a decimal, in SI: TOML floats are read
//! again from the source, so `1e-1000` is not 0) for the arithmetics that
//! read decimals exactly, and must lie within the binary64 range, in which
//! the scene is also evaluated: a value binary64 would read as 0 or as
//! infinity is an error that quotes it.
//!
//! Required: `name`, `dimensions`, `spacing`, and either `fluid` or all of
//! `sigma`, `rho`, `eta`. A value written beside `fluid` overrides the
//! table's (an explicit number is a deliberate choice, e.g. a different
//! temperature); the report lists every override with the table value it
//! replaced. Unknown keys are errors.

use super::error::{nearest, SceneError, SceneErrorKind};
use super::schema::{DEFAULT_TOLERANCE, MAX_COUNT};
use super::stability::PositionUpdate;
use crate::criterion::{Decimal, TypedParams};
use crate::physics::{fluid, Fluid, Scheme, FLUIDS};
use crate::units::{parse_quantity, Dimension};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;
use toml::Spanned;

/// A validated scene: everything needed to evaluate the bound.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scene {
    /// The scene's name.
    pub name: String,
    /// The fluid: σ, ρ, η and where they come from.
    pub fluid: SceneFluid,
    /// A, B, C and the number of dimensions.
    #[serde(serialize_with = "serialize_scheme")]
    pub scheme: Scheme,
    /// How the spacings were given.
    pub spacing: Spacing,
    /// The relative accuracy required of Δt.
    pub tolerance: f64,
    /// How the scheme advances the position (its stability limit is
    /// reported beside the note's Δt).
    pub position_update: PositionUpdate,
    /// The factor in (0, 1] of the recommended step.
    pub safety: f64,
    /// The values as written, which the arithmetics with more precision
    /// than binary64 read exactly.
    #[serde(skip)]
    pub(crate) typed: TypedScene,
}

/// The values of a scene as written (SI decimals; a table value as the
/// decimal the table writes).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TypedScene {
    pub(crate) a: Decimal,
    pub(crate) b: Decimal,
    pub(crate) c: Decimal,
    pub(crate) sigma: Decimal,
    pub(crate) rho: Decimal,
    pub(crate) eta: Decimal,
    /// The spacing, or the first of a range.
    pub(crate) from: Decimal,
    /// The last spacing of a range.
    pub(crate) to: Option<Decimal>,
}

/// The fluid of a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneFluid {
    /// The table entry's key, when the scene names one.
    pub table_name: Option<&'static str>,
    /// A name for people (`water`, or `fluid given in the scene`).
    pub label: String,
    /// Where the numbers come from.
    pub source: String,
    /// Surface tension σ, N/m.
    pub sigma: f64,
    /// Density ρ, kg/m³.
    pub rho: f64,
    /// Dynamic viscosity η, Pa·s.
    pub eta: f64,
    /// Values given in the scene that replace the table's.
    pub overrides: Vec<Override>,
}

/// A scene value that replaces a table value.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Override {
    /// `sigma`, `rho` or `eta`.
    pub key: &'static str,
    /// The table's value, SI.
    pub table: f64,
    /// The scene's value, SI.
    pub given: f64,
}

impl SceneFluid {
    /// The fluid as the published criteria take it.
    pub fn as_fluid(&self) -> Fluid {
        let base = self.table_name.and_then(fluid).copied().unwrap_or(Fluid {
            name: "custom",
            label: "fluid given in the scene",
            aliases: &[],
            sigma: 0.0,
            rho: 0.0,
            eta: 0.0,
            temperature_celsius: f64::NAN,
            sigma_range: None,
            rho_range: None,
            eta_range: None,
            source: "values given in the scene",
        });
        Fluid {
            sigma: self.sigma,
            rho: self.rho,
            eta: self.eta,
            ..base
        }
    }
}

/// The spacings H of a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Spacing {
    /// One spacing, m.
    Single {
        /// H, m.
        h: f64,
    },
    /// `count` log-spaced values from `from` to `to`, both included.
    Range {
        /// First H, m.
        from: f64,
        /// Last H, m.
        to: f64,
        /// How many.
        count: u32,
    },
}

impl Spacing {
    /// Every H, in m, in order.
    pub fn values(&self) -> Vec<f64> {
        match *self {
            Spacing::Single { h } => vec![h],
            Spacing::Range { from, count: 1, .. } => vec![from],
            Spacing::Range { from, to, count } => {
                let (l0, l1) = (from.ln(), to.ln());
                let n = f64::from(count - 1);
                (0..count)
                    .map(|i| match i {
                        // The ends exactly as written.
                        0 => from,
                        i if i == count - 1 => to,
                        i => (l0 + (l1 - l0) * f64::from(i) / n).exp(),
                    })
                    .collect()
            }
        }
    }
}

/// `typed` when it is what the binary64 `x` stands for, else `x` exactly
/// (a caller changed the public field).
fn agreeing(typed: &Decimal, x: f64) -> Decimal {
    if typed.to_f64().to_bits() == x.to_bits() {
        typed.clone()
    } else {
        Decimal::binary64(x)
    }
}

impl Scene {
    /// The parameters at every spacing as written: the values of the file
    /// exactly, the ends of a range as written and the points between
    /// them as computed (in binary64).
    pub fn typed_points(&self) -> Vec<TypedParams> {
        let t = &self.typed;
        let hs = self.spacing.values();
        let last = hs.len().saturating_sub(1);
        let nu = Decimal::parse(&self.scheme.nu().to_string()).expect("a small integer");
        hs.iter()
            .enumerate()
            .map(|(i, &h)| {
                let written = match (&t.to, i) {
                    (_, 0) => Some(&t.from),
                    (Some(to), i) if i == last => Some(to),
                    _ => None,
                };
                let h = written.map_or_else(|| Decimal::binary64(h), |d| agreeing(d, h));
                TypedParams::new([
                    agreeing(&t.a, self.scheme.a),
                    agreeing(&t.b, self.scheme.b),
                    agreeing(&t.c, self.scheme.c),
                    h,
                    agreeing(&t.sigma, self.fluid.sigma),
                    nu.clone(),
                    agreeing(&t.eta, self.fluid.eta),
                    agreeing(&t.rho, self.fluid.rho),
                ])
                .expect("a validated scene gives valid parameters")
            })
            .collect()
    }
}

fn serialize_scheme<S: serde::Serializer>(scheme: &Scheme, s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct View {
        a: f64,
        b: f64,
        c: f64,
        dimensions: u8,
        nu: f64,
    }
    View {
        a: scheme.a,
        b: scheme.b,
        c: scheme.c,
        dimensions: scheme.dimensions,
        nu: scheme.nu(),
    }
    .serialize(s)
}

/// A number, or a string holding a number and a unit. A TOML float is
/// read again from the source text, which is what was typed (`1e-1000`
/// is not 0).
#[derive(Clone, Debug, PartialEq)]
enum RawQuantity {
    Float(f64),
    Integer(i128),
    Text(String),
}

impl<'de> Deserialize<'de> for RawQuantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(QuantityVisitor)
    }
}

struct QuantityVisitor;

impl<'de> Visitor<'de> for QuantityVisitor {
    type Value = RawQuantity;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number or a string with a number and a unit, e.g. \"20 um\"")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawQuantity, E> {
        Ok(RawQuantity::Float(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawQuantity, E> {
        Ok(RawQuantity::Integer(i128::from(v)))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawQuantity, E> {
        Ok(RawQuantity::Integer(i128::from(v)))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<RawQuantity, E> {
        Ok(RawQuantity::Text(v.to_string()))
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: Spanned<RawQuantity>,
    to: Spanned<RawQuantity>,
    count: Spanned<i64>,
}

#[derive(Debug)]
enum RawSpacing {
    Single(RawQuantity),
    Range(RawRange),
}

impl<'de> Deserialize<'de> for RawSpacing {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct SpacingVisitor;
        impl<'de> Visitor<'de> for SpacingVisitor {
            type Value = RawSpacing;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a length such as \"20 um\" or a table { from, to, count }")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawSpacing, E> {
                QuantityVisitor.visit_f64(v).map(RawSpacing::Single)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawSpacing, E> {
                QuantityVisitor.visit_i64(v).map(RawSpacing::Single)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawSpacing, E> {
                QuantityVisitor.visit_u64(v).map(RawSpacing::Single)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawSpacing, E> {
                QuantityVisitor.visit_str(v).map(RawSpacing::Single)
            }
            fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<RawSpacing, M::Error> {
                RawRange::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawSpacing::Range)
            }
        }
        d.deserialize_any(SpacingVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: Spanned<String>,
    dimensions: Spanned<i64>,
    fluid: Option<Spanned<String>>,
    sigma: Option<Spanned<RawQuantity>>,
    rho: Option<Spanned<RawQuantity>>,
    eta: Option<Spanned<RawQuantity>>,
    spacing: Spanned<RawSpacing>,
    #[serde(rename = "A")]
    a: Option<Spanned<RawQuantity>>,
    #[serde(rename = "B")]
    b: Option<Spanned<RawQuantity>>,
    #[serde(rename = "C")]
    c: Option<Spanned<RawQuantity>>,
    tolerance: Option<Spanned<RawQuantity>>,
    position_update: Option<Spanned<String>>,
    safety: Option<Spanned<RawQuantity>>,
}

/// What a quantity may be: its dimension and whether zero is allowed.
#[derive(Clone, Copy)]
struct Rule {
    key: &'static str,
    dimension: Dimension,
    zero_allowed: bool,
}

/// A value for messages: the binary64 when it stands for the decimal (as
/// before), the SI decimal itself when rounding changed its kind.
fn shown(d: &Decimal) -> String {
    let x = d.to_f64();
    if (x != 0.0 && x.is_finite()) || d.is_zero() || !d.is_finite() {
        x.to_string()
    } else {
        d.text().to_string()
    }
}

/// The decimal a TOML float was written as: its source text without the
/// underscores TOML allows (`inf`, `nan` and their signs read as Rust
/// reads them), or the float itself when the text is not a number.
fn float_decimal(value: f64, source: &str, span: &Range<usize>) -> Decimal {
    let written: String = source
        .get(span.clone())
        .unwrap_or("")
        .chars()
        .filter(|&c| c != '_')
        .collect();
    match Decimal::parse(&written) {
        Ok(d) if d.to_f64().to_bits() == value.to_bits() || (value.is_nan() && !d.is_finite()) => d,
        _ => Decimal::binary64(value),
    }
}

fn quantity(
    raw: &RawQuantity,
    span: Range<usize>,
    rule: Rule,
    source: &str,
    errors: &mut Vec<SceneError>,
) -> Option<Decimal> {
    let at = |kind| SceneError::at(kind, span.clone());
    let (decimal, dimension) = match raw {
        RawQuantity::Float(v) => (Ok(float_decimal(*v, source, &span)), rule.dimension),
        RawQuantity::Integer(i) => (Decimal::parse(&i.to_string()), rule.dimension),
        RawQuantity::Text(text) => match parse_quantity(text) {
            Ok(q) if q.dimension == Dimension::NONE && rule.dimension != Dimension::NONE => {
                // A bare number in a string, "0.0728", is SI like a bare TOML number.
                (Decimal::parse(&q.si), rule.dimension)
            }
            Ok(q) => (Decimal::parse(&q.si), q.dimension),
            Err(error) => {
                errors.push(at(SceneErrorKind::Unit {
                    key: rule.key,
                    error,
                }));
                return None;
            }
        },
    };
    let decimal = match decimal {
        Ok(d) => d,
        Err(problem) => {
            errors.push(at(SceneErrorKind::Unreadable {
                key: rule.key,
                problem,
            }));
            return None;
        }
    };
    let value = shown(&decimal);
    let key = rule.key;
    let x = decimal.to_f64();
    let kind = if dimension != rule.dimension {
        SceneErrorKind::WrongDimension {
            key,
            found: dimension,
            expected: rule.dimension,
        }
    } else if !decimal.is_finite() {
        SceneErrorKind::NotFinite { key, value }
    } else if decimal.is_negative() && rule.zero_allowed {
        SceneErrorKind::Negative { key, value }
    } else if (decimal.is_negative() || decimal.is_zero()) && !rule.zero_allowed {
        SceneErrorKind::NotPositive { key, value }
    } else if x == 0.0 && !decimal.is_zero() {
        SceneErrorKind::BelowBinary64 { key, value }
    } else if x.is_infinite() {
        SceneErrorKind::AboveBinary64 { key, value }
    } else {
        return Some(decimal);
    };
    errors.push(at(kind));
    None
}

fn toml_error(e: toml::de::Error) -> SceneError {
    let message = e.message().trim().to_string();
    let span = e.span();
    let backticked = |prefix: &str| -> Option<String> {
        let rest = message.strip_prefix(prefix)?;
        Some(rest.split('`').next()?.to_string())
    };
    let kind = if let Some(key) = backticked("unknown field `") {
        // serde lists the fields of the table the key was written in.
        let expected: Vec<String> = message
            .split_once("expected")
            .map(|(_, list)| {
                list.split('`')
                    .skip(1)
                    .step_by(2)
                    .map(str::to_string)
                    .collect()
            })
            .unwrap_or_default();
        SceneErrorKind::UnknownKey {
            nearest: nearest(&key, expected.iter().map(String::as_str)).map(str::to_string),
            key,
            expected,
        }
    } else if let Some(key) = backticked("missing field `") {
        SceneErrorKind::MissingKey(key)
    } else {
        SceneErrorKind::Toml(message)
    };
    SceneError { kind, span }
}

/// Reads and validates a scene from its TOML source. All errors found are
/// returned, each with the span it points at.
pub fn parse_scene(source: &str) -> Result<Scene, Vec<SceneError>> {
    let raw: RawScene = toml::from_str(source).map_err(|e| vec![toml_error(e)])?;
    let mut errors = Vec::new();

    let dimensions = {
        let d = *raw.dimensions.get_ref();
        if (1..=3).contains(&d) {
            Some(d as u8)
        } else {
            errors.push(SceneError::at(
                SceneErrorKind::BadDimensions(d),
                raw.dimensions.span(),
            ));
            None
        }
    };

    let table = match &raw.fluid {
        None => None,
        Some(name) => match fluid(name.get_ref()) {
            Some(f) => Some(f),
            None => {
                let names = FLUIDS
                    .iter()
                    .flat_map(|f| std::iter::once(f.name).chain(f.aliases.iter().copied()));
                errors.push(SceneError::at(
                    SceneErrorKind::UnknownFluid {
                        name: name.get_ref().clone(),
                        nearest: nearest(name.get_ref(), names)
                            .and_then(fluid)
                            .map(|f| f.name),
                    },
                    name.span(),
                ));
                // The fluid is unknown: do not also complain that σ, ρ, η are missing.
                Some(&FLUIDS[0])
            }
        },
    };

    let mut overrides = Vec::new();
    let mut property = |given: &Option<Spanned<RawQuantity>>,
                        rule: Rule,
                        table_value: Option<f64>,
                        errors: &mut Vec<SceneError>|
     -> Option<Decimal> {
        match (given, table_value) {
            (Some(q), table_value) => {
                let v = quantity(q.get_ref(), q.span(), rule, source, errors)?;
                if let Some(t) = table_value {
                    overrides.push(Override {
                        key: rule.key,
                        table: t,
                        given: v.to_f64(),
                    });
                }
                Some(v)
            }
            // A table value is the decimal its source writes.
            (None, Some(t)) => Some(Decimal::shortest(t)),
            (None, None) => {
                errors.push(SceneError {
                    kind: SceneErrorKind::MissingValue(rule.key),
                    span: None,
                });
                None
            }
        }
    };
    let rule = |key, dimension, zero_allowed| Rule {
        key,
        dimension,
        zero_allowed,
    };
    let sigma = property(
        &raw.sigma,
        rule("sigma", Dimension::SURFACE_TENSION, true),
        table.map(|f| f.sigma),
        &mut errors,
    );
    let rho = property(
        &raw.rho,
        rule("rho", Dimension::DENSITY, false),
        table.map(|f| f.rho),
        &mut errors,
    );
    let eta = property(
        &raw.eta,
        rule("eta", Dimension::VISCOSITY, true),
        table.map(|f| f.eta),
        &mut errors,
    );

    let mut constant = |given: &Option<Spanned<RawQuantity>>, key, default: f64| match given {
        None => Some(Decimal::shortest(default)),
        Some(q) => quantity(
            q.get_ref(),
            q.span(),
            rule(key, Dimension::NONE, false),
            source,
            &mut errors,
        ),
    };
    let defaults = Scheme::default();
    let a = constant(&raw.a, "A", defaults.a);
    let b = constant(&raw.b, "B", defaults.b);
    let c = constant(&raw.c, "C", defaults.c);
    let safety = constant(&raw.safety, "safety", 1.0);
    let tolerance = match constant(&raw.tolerance, "tolerance", DEFAULT_TOLERANCE) {
        // Below 1 as typed and as read: 0.99999999999999999 rounds to 1.
        Some(t) if t.exact().is_some_and(|r| *r < 1) && t.to_f64() < 1.0 => Some(t.to_f64()),
        Some(t) => {
            let span = raw.tolerance.as_ref().map(Spanned::span);
            errors.push(SceneError {
                kind: SceneErrorKind::BadTolerance(t.text().to_string()),
                span,
            });
            None
        }
        None => None,
    };

    let safety = match safety {
        Some(f) if f.exact().is_some_and(|r| *r > 0 && *r <= 1) => Some(f.to_f64()),
        Some(f) => {
            errors.push(SceneError {
                kind: SceneErrorKind::BadSafety(f.text().to_string()),
                span: raw.safety.as_ref().map(Spanned::span),
            });
            None
        }
        None => None,
    };

    let position_update = match &raw.position_update {
        None => Some(PositionUpdate::default()),
        Some(name) => {
            let found = PositionUpdate::from_name(name.get_ref().trim());
            if found.is_none() {
                errors.push(SceneError::at(
                    SceneErrorKind::UnknownPositionUpdate(name.get_ref().clone()),
                    name.span(),
                ));
            }
            found
        }
    };
    let length = |key| rule(key, Dimension::LENGTH, false);
    let spacing_span = raw.spacing.span();
    let spacing = match raw.spacing.into_inner() {
        RawSpacing::Single(q) => {
            quantity(&q, spacing_span, length("spacing"), source, &mut errors).map(|h| (h, None, 1))
        }
        RawSpacing::Range(r) => {
            let from = quantity(
                r.from.get_ref(),
                r.from.span(),
                length("from"),
                source,
                &mut errors,
            );
            let to = quantity(
                r.to.get_ref(),
                r.to.span(),
                length("to"),
                source,
                &mut errors,
            );
            let count = *r.count.get_ref();
            let count = if (1..=MAX_COUNT).contains(&count) {
                Some(count as u32)
            } else {
                errors.push(SceneError::at(
                    SceneErrorKind::BadCount(count),
                    r.count.span(),
                ));
                None
            };
            match (from, to, count) {
                (Some(from), Some(to), Some(1)) if from.to_f64() != to.to_f64() => {
                    errors.push(SceneError::at(
                        SceneErrorKind::SinglePointRange,
                        spacing_span,
                    ));
                    None
                }
                (Some(from), Some(to), Some(count)) => Some((from, Some(to), count)),
                _ => None,
            }
        }
    };

    let fluid = match (&sigma, &rho, &eta) {
        (Some(sigma), Some(rho), Some(eta)) => Some(SceneFluid {
            table_name: table.map(|f| f.name),
            label: table.map_or("fluid given in the scene".to_string(), |f| {
                f.label.to_string()
            }),
            source: table.map_or("values given in the scene".to_string(), |f| {
                f.source.to_string()
            }),
            sigma: sigma.to_f64(),
            rho: rho.to_f64(),
            eta: eta.to_f64(),
            overrides,
        }),
        _ => None,
    };

    // In the order of the file, whatever order the checks ran in.
    errors.sort_by_key(|e| e.span.as_ref().map_or(usize::MAX, |s| s.start));
    if !errors.is_empty() {
        return Err(errors);
    }
    match (
        dimensions,
        fluid,
        sigma,
        rho,
        eta,
        a,
        b,
        c,
        spacing,
        tolerance,
        position_update,
        safety,
    ) {
        (
            Some(dimensions),
            Some(fluid),
            Some(sigma),
            Some(rho),
            Some(eta),
            Some(a),
            Some(b),
            Some(c),
            Some((from, to, count)),
            Some(tolerance),
            Some(position_update),
            Some(safety),
        ) => Ok(Scene {
            name: raw.name.into_inner(),
            fluid,
            scheme: Scheme {
                a: a.to_f64(),
                b: b.to_f64(),
                c: c.to_f64(),
                dimensions,
            },
            spacing: match &to {
                None => Spacing::Single { h: from.to_f64() },
                Some(to) => Spacing::Range {
                    from: from.to_f64(),
                    to: to.to_f64(),
                    count,
                },
            },
            tolerance,
            position_update,
            safety,
            typed: TypedScene {
                a,
                b,
                c,
                sigma,
                rho,
                eta,
                from,
                to,
            },
        }),
        _ => Err(errors),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WATER: &str = r#"
name = "Water"
dimensions = 3
fluid = "water"
spacing = "20 um"
"#;

    #[test]
    fn defaults_are_the_documented_ones() {
        let scene = parse_scene(WATER).unwrap();
        assert_eq!(scene.scheme, Scheme::default());
        assert_eq!(scene.tolerance, DEFAULT_TOLERANCE);
        assert_eq!(scene.spacing, Spacing::Single { h: 20e-6 });
        assert_eq!(scene.fluid.rho, 998.2);
        assert!(scene.fluid.overrides.is_empty());
    }

    #[test]
    fn explicit_values_override_the_table() {
        let scene = parse_scene(&format!("{WATER}sigma = \"72 mN/m\"\n")).unwrap();
        assert_eq!(scene.fluid.sigma, 0.072);
        assert_eq!(
            scene.fluid.overrides,
            vec![Override {
                key: "sigma",
                table: 0.07286,
                given: 0.072
            }]
        );
    }

    #[test]
    fn ranges_are_log_spaced_with_exact_ends() {
        let s = Spacing::Range {
            from: 1e-6,
            to: 1e-3,
            count: 4,
        };
        let v = s.values();
        assert_eq!(v.len(), 4);
        assert_eq!((v[0], v[3]), (1e-6, 1e-3));
        assert!((v[1] / 1e-5 - 1.0).abs() < 1e-12 && (v[2] / 1e-4 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn range_tables_keep_inner_spans() {
        let src = "name = \"x\"\ndimensions = 3\nfluid = \"water\"\nspacing = { from = \"1 um\", to = \"1 s\", count = 3 }\n";
        let errors = parse_scene(src).unwrap_err();
        assert_eq!(errors.len(), 1);
        let span = errors[0].span.clone().unwrap();
        assert_eq!(&src[span], "\"1 s\"");
    }

    #[test]
    fn several_errors_are_collected() {
        let src =
            "name = \"x\"\ndimensions = 4\nfluid = \"water\"\nspacing = \"-1 m\"\nA = \"2 m\"\n";
        assert_eq!(parse_scene(src).unwrap_err().len(), 3);
    }
}
