//! Where each value of a row comes from in `dtcheck eval --input`: a CSV
//! column, whose header may carry a unit (`H [mm]`, `sigma [mN/m]`); a
//! constant for every row, `--set NAME=VALUE` (a unit allowed:
//! `--set "sigma=72.8 mN/m"`); or the parameter's default (A = B = 0.5,
//! C = 4, as in scenes). For the note, ν may be given as `dimensions`
//! (1, 2 or 3) instead, in a column or with `--set`.
//!
//! A unit is converted by shifting the decimal exponent of the value as
//! written (every unit known is a power of ten times SI, see
//! [`dtcheck::scene::parse_unit`]), so `1.5` in a column `H [mm]` is the
//! typed decimal 1.5e-3, exactly: each arithmetic then reads it as it reads
//! any typed value (binary64 ones to the nearest binary64, once).

use crate::cli::CliError;
use dtcheck::scene::{parse_quantity, parse_unit, shifted, Dimension};
use std::borrow::Cow;

/// One value a row needs.
#[derive(Clone, Debug)]
pub(super) struct Wanted {
    /// Its name, as a header or `--set` writes it.
    pub(super) name: String,
    /// Its SI dimension, when a unit can be checked against it (`None`:
    /// only bare numbers are accepted).
    pub(super) dimension: Option<Dimension>,
    /// The value used when neither a column nor `--set` gives it.
    pub(super) default: Option<String>,
    /// Whether `dimensions` (d) may be given instead, as ν = d − 1.
    pub(super) dimensions_alias: bool,
}

/// The name under which ν may be given as a number of space dimensions.
pub(super) const DIMENSIONS: &str = "dimensions";

/// Where one wanted value comes from.
#[derive(Clone, Debug, PartialEq)]
enum Source {
    /// A field of each row: its position in the header, the decimal shift
    /// of its unit, and whether it holds `dimensions` rather than ν.
    Column {
        index: usize,
        shift: i32,
        dimensions: bool,
    },
    /// The same SI decimal for every row (`--set` or the default).
    Constant(String),
}

/// Where every wanted value comes from, in the order they were wanted.
#[derive(Clone, Debug)]
pub(super) struct Sources {
    sources: Vec<Source>,
    /// The defaults used, as `NAME = VALUE`, to say so once.
    defaults_used: Vec<String>,
}

/// A `--set NAME=VALUE` as given.
#[derive(Clone, Debug)]
pub(crate) struct Setting {
    name: String,
    value: String,
}

impl std::str::FromStr for Setting {
    type Err = String;

    fn from_str(text: &str) -> Result<Setting, String> {
        let Some((name, value)) = text.split_once('=') else {
            return Err(format!(
                "`{text}` is not of the form NAME=VALUE (e.g. --set A=0.5 or --set \"H=1 mm\")"
            ));
        };
        let (name, value) = (name.trim(), value.trim());
        if name.is_empty() || value.is_empty() {
            return Err(format!("`{text}` needs both a name and a value"));
        }
        Ok(Setting {
            name: name.to_string(),
            value: value.to_string(),
        })
    }
}

/// A header field split into its name and its bracketed unit, if any:
/// `H [mm]` is (`H`, `mm`).
fn split_header(field: &str) -> (&str, Option<&str>) {
    let field = field.trim();
    match field.strip_suffix(']').and_then(|f| f.rsplit_once('[')) {
        Some((name, unit)) => (name.trim(), Some(unit.trim())),
        None => (field, None),
    }
}

/// What a dimension is called in messages.
fn describe(dimension: Dimension) -> String {
    dimension
        .description()
        .map_or_else(|| format!("of dimension {dimension}"), str::to_string)
}

/// The decimal shift of `unit` for the value `name`, checked against its
/// dimension.
fn unit_shift(wanted: &Wanted, unit: &str, context: &str) -> Result<i32, String> {
    let (shift, dimension) = parse_unit(unit).map_err(|e| format!("{context}: {e}"))?;
    match wanted.dimension {
        Some(expected) if expected == dimension => Ok(shift),
        Some(expected) => Err(format!(
            "{context}: `{unit}` is {}, but {} is {}",
            describe(dimension),
            wanted.name,
            describe(expected)
        )),
        None => Err(format!(
            "{context}: {} takes no unit (its dimension is not known to the unit parser)",
            wanted.name
        )),
    }
}

/// ν as a decimal text from a number of dimensions as written.
pub(super) fn nu_from_dimensions(text: &str) -> Result<&'static str, String> {
    match text.trim() {
        "1" => Ok("0"),
        "2" => Ok("1"),
        "3" => Ok("2"),
        other => Err(format!(
            "dimensions = `{other}` must be 1, 2 or 3 (ν = dimensions − 1)"
        )),
    }
}

/// The SI decimal of a `--set` value, or of a `NAME=VALUE` word: a number,
/// with a unit when the value has a dimension.
pub(super) fn constant_text(wanted: &Wanted, value: &str) -> Result<String, String> {
    let quantity =
        parse_quantity(value).map_err(|e| format!("{} = `{value}`: {e}", wanted.name))?;
    if quantity.dimension == Dimension::NONE {
        return Ok(quantity.si);
    }
    match wanted.dimension {
        Some(expected) if expected == quantity.dimension => Ok(quantity.si),
        Some(expected) => Err(format!(
            "{} = `{value}` is {}, but {} is {}",
            wanted.name,
            describe(quantity.dimension),
            wanted.name,
            describe(expected)
        )),
        None => Err(format!(
            "{} = `{value}`: {} takes no unit",
            wanted.name, wanted.name
        )),
    }
}

/// Which wanted value `name` gives, and whether as `dimensions`.
fn position(wanted: &[Wanted], name: &str) -> Option<(usize, bool)> {
    wanted
        .iter()
        .position(|w| w.name == name)
        .map(|k| (k, false))
        .or_else(|| {
            (name == DIMENSIONS)
                .then(|| wanted.iter().position(|w| w.dimensions_alias))
                .flatten()
                .map(|k| (k, true))
        })
}

/// The wanted value header field `index` holds, if any, and how to read
/// it; an error for a field the output would add, a value given twice, or
/// a unit of the wrong dimension.
fn column_source(
    wanted: &[Wanted],
    output: &[String],
    index: usize,
    field: &str,
    sources: &[Option<Source>],
) -> Result<Option<(usize, Source)>, String> {
    let (name, unit) = split_header(field);
    if let Some(out) = output.iter().find(|o| o.as_str() == name) {
        return Err(format!(
            "the input already has a `{out}` column, which the output would add"
        ));
    }
    let Some((k, dimensions)) = position(wanted, name) else {
        return Ok(None);
    };
    if sources[k].is_some() {
        return Err(if dimensions || wanted[k].dimensions_alias {
            format!(
                "the header gives {} twice (columns `{}` and `{DIMENSIONS}` are the same value; keep one)",
                wanted[k].name, wanted[k].name
            )
        } else {
            format!("column `{name}` appears twice in the header")
        });
    }
    let shift = match unit {
        Some(_) if dimensions => {
            return Err(format!(
                "column `{}`: dimensions take no unit",
                field.trim()
            ))
        }
        Some(unit) => unit_shift(&wanted[k], unit, &format!("column `{}`", field.trim()))?,
        None => 0,
    };
    Ok(Some((
        k,
        Source::Column {
            index,
            shift,
            dimensions,
        },
    )))
}

/// The wanted value a `--set` gives, as a constant; an error for a name
/// the rows do not need or a value already given.
fn set_source(
    wanted: &[Wanted],
    setting: &Setting,
    sources: &[Option<Source>],
) -> Result<(usize, Source), CliError> {
    let Some((k, dimensions)) = position(wanted, &setting.name) else {
        let names: Vec<&str> = wanted.iter().map(|w| w.name.as_str()).collect();
        return Err(CliError::usage(
            format!(
                "--set {}: `{}` is not a value the rows need",
                setting.value, setting.name
            ),
            Some(format!("the values are {}", names.join(", "))),
        ));
    };
    if let Some(given) = &sources[k] {
        return Err(CliError::usage(
            format!(
                "--set {}={} gives {}, which {} already gives",
                setting.name,
                setting.value,
                wanted[k].name,
                match given {
                    Source::Column { .. } => "a column of the input",
                    Source::Constant(_) => "another --set",
                }
            ),
            Some("drop the --set or the column".to_string()),
        ));
    }
    let text = if dimensions {
        nu_from_dimensions(&setting.value)
            .map_err(|m| CliError::usage(format!("--set: {m}"), None))?
            .to_string()
    } else {
        constant_text(&wanted[k], &setting.value)
            .map_err(|m| CliError::usage(format!("--set {m}"), None))?
    };
    Ok((k, Source::Constant(text)))
}

impl Sources {
    /// Matches the header and the `--set` constants to what is wanted.
    /// `output` lists the columns the run adds (the input must not have
    /// them); `path` names the input in errors.
    pub(super) fn resolve(
        headers: &csv::StringRecord,
        wanted: &[Wanted],
        settings: &[Setting],
        output: &[String],
        path: &str,
    ) -> Result<Sources, CliError> {
        let bad = |message: String| CliError::BadInput {
            path: path.to_string(),
            message,
        };
        let mut sources: Vec<Option<Source>> = vec![None; wanted.len()];
        for (index, field) in headers.iter().enumerate() {
            if let Some((k, source)) =
                column_source(wanted, output, index, field, &sources).map_err(bad)?
            {
                sources[k] = Some(source);
            }
        }
        for setting in settings {
            let (k, source) = set_source(wanted, setting, &sources)?;
            sources[k] = Some(source);
        }
        let mut defaults_used = Vec::new();
        for (source, w) in sources.iter_mut().zip(wanted) {
            if source.is_none() {
                if let Some(default) = &w.default {
                    *source = Some(Source::Constant(default.clone()));
                    defaults_used.push(format!("{} = {default}", w.name));
                }
            }
        }
        let missing: Vec<String> = wanted
            .iter()
            .zip(&sources)
            .filter(|(_, s)| s.is_none())
            .map(|(w, _)| {
                if w.dimensions_alias {
                    format!("{} (or {DIMENSIONS})", w.name)
                } else {
                    w.name.clone()
                }
            })
            .collect();
        if !missing.is_empty() {
            let names: Vec<&str> = wanted.iter().map(|w| w.name.as_str()).collect();
            return Err(bad(format!(
                "the header lacks column(s) {} (expected {} in any order, a unit in brackets \
                 allowed, e.g. `H [mm]`; or give a constant with --set NAME=VALUE)",
                missing.join(", "),
                names.join(",")
            )));
        }
        Ok(Sources {
            sources: sources.into_iter().flatten().collect(),
            defaults_used,
        })
    }

    /// The defaults used, as `NAME = VALUE`.
    pub(super) fn defaults_used(&self) -> &[String] {
        &self.defaults_used
    }

    /// The fast path's view: for each wanted value, its column with its
    /// unit's shift and whether it holds dimensions, or its constant.
    pub(super) fn layout(&self) -> Vec<Layout<'_>> {
        self.sources
            .iter()
            .map(|s| match s {
                Source::Column {
                    index,
                    shift,
                    dimensions,
                } => Layout::Column {
                    index: *index,
                    shift: *shift,
                    dimensions: *dimensions,
                },
                Source::Constant(text) => Layout::Constant(text),
            })
            .collect()
    }

    /// The `i`-th wanted value of `record`, in SI (empty when a short row
    /// lacks the field), or the value at fault and why.
    pub(super) fn get<'r>(
        &'r self,
        record: &'r csv::StringRecord,
        i: usize,
    ) -> Result<Cow<'r, str>, (String, String)> {
        match &self.sources[i] {
            Source::Constant(text) => Ok(Cow::Borrowed(text)),
            Source::Column {
                index,
                shift,
                dimensions,
            } => {
                let cell = record.get(*index).unwrap_or("");
                if *dimensions {
                    return nu_from_dimensions(cell)
                        .map(Cow::Borrowed)
                        .map_err(|m| (DIMENSIONS.to_string(), m));
                }
                if *shift == 0 {
                    Ok(Cow::Borrowed(cell))
                } else {
                    Ok(Cow::Owned(shifted(cell.trim(), *shift)))
                }
            }
        }
    }
}

/// How the fast path finds one value of a row.
#[derive(Clone, Copy, Debug)]
pub(super) enum Layout<'s> {
    /// A field: its header position, its unit's decimal shift, whether it
    /// holds dimensions.
    Column {
        index: usize,
        shift: i32,
        dimensions: bool,
    },
    /// The same SI decimal in every row.
    Constant(&'s str),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn note_like() -> Vec<Wanted> {
        vec![
            Wanted {
                name: "A".into(),
                dimension: Some(Dimension::NONE),
                default: Some("0.5".into()),
                dimensions_alias: false,
            },
            Wanted {
                name: "H".into(),
                dimension: Some(Dimension::LENGTH),
                default: None,
                dimensions_alias: false,
            },
            Wanted {
                name: "nu".into(),
                dimension: Some(Dimension::NONE),
                default: None,
                dimensions_alias: true,
            },
        ]
    }

    fn record(fields: &[&str]) -> csv::StringRecord {
        csv::StringRecord::from(fields.to_vec())
    }

    #[test]
    fn a_unit_in_the_header_shifts_the_decimal_exactly() {
        let sources = Sources::resolve(
            &record(&["H [mm]", "dimensions", "x"]),
            &note_like(),
            &[],
            &["dt".into()],
            "in.csv",
        )
        .unwrap();
        let row = record(&["1.5", "3", "keep"]);
        assert_eq!(sources.get(&row, 0).unwrap(), "0.5");
        assert_eq!(sources.get(&row, 1).unwrap(), "1.5e-3");
        assert_eq!(sources.get(&row, 2).unwrap(), "2");
        assert_eq!(sources.defaults_used(), ["A = 0.5"]);
        let bad = record(&["1.5", "4", "keep"]);
        assert_eq!(sources.get(&bad, 2).unwrap_err().0, "dimensions");
    }

    #[test]
    fn a_unit_of_the_wrong_dimension_is_refused_with_both_named() {
        let e = Sources::resolve(
            &record(&["H [mN/m]", "nu"]),
            &note_like(),
            &[],
            &["dt".into()],
            "in.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("surface tension") && e.contains("length"), "{e}");
    }

    #[test]
    fn a_value_given_twice_is_refused() {
        let set: Setting = "H=1 mm".parse().unwrap();
        let e = Sources::resolve(
            &record(&["H", "nu"]),
            &note_like(),
            &[set],
            &["dt".into()],
            "in.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("already gives"), "{e}");
        let e = Sources::resolve(
            &record(&["H", "nu", "dimensions"]),
            &note_like(),
            &[],
            &["dt".into()],
            "in.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("twice"), "{e}");
    }

    #[test]
    fn set_values_carry_units_and_plain_columns_stay_plain() {
        let sets = ["H=20 um".parse().unwrap(), "dimensions=2".parse().unwrap()];
        let sources = Sources::resolve(
            &record(&["A"]),
            &note_like(),
            &sets,
            &["dt".into()],
            "in.csv",
        )
        .unwrap();
        let row = record(&["0.25"]);
        assert_eq!(sources.get(&row, 0).unwrap(), "0.25");
        assert_eq!(sources.get(&row, 1).unwrap(), "20e-6");
        assert_eq!(sources.get(&row, 2).unwrap(), "1");
        assert!(sources.defaults_used().is_empty());
        let plain =
            Sources::resolve(&record(&["nu", "H", "A"]), &note_like(), &[], &[], "in.csv").unwrap();
        let indices: Vec<usize> = plain
            .layout()
            .into_iter()
            .map(|l| match l {
                Layout::Column {
                    index,
                    shift: 0,
                    dimensions: false,
                } => index,
                other => panic!("not a plain column: {other:?}"),
            })
            .collect();
        assert_eq!(indices, [2, 1, 0]);
    }
}
