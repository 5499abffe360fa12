//! What can be wrong with a scene file: an error is a kind (whose message
//! says what was found and what was expected) with the byte range it
//! points at; [`SceneError::hint`] suggests the fix. Rendering with
//! file:line:column lives in [`super::diagnostic`].

use crate::criterion::DecimalProblem;
use crate::units::{Dimension, UnitError};
use std::ops::Range;

/// One error in a scene file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{kind}")]
pub struct SceneError {
    /// What is wrong.
    pub kind: SceneErrorKind,
    /// The byte range of the scene source at fault, when known.
    pub span: Option<Range<usize>>,
}

/// The kinds of [`SceneError`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneErrorKind {
    /// The file is not valid TOML, or a value has the wrong TOML type.
    #[error("{0}")]
    Toml(String),
    /// A key the format does not know.
    #[error("unknown key `{key}`")]
    UnknownKey {
        /// The key as written.
        key: String,
        /// The nearest known key, if one is close.
        nearest: Option<String>,
        /// The keys allowed where it was written.
        expected: Vec<String>,
    },
    /// A required key is absent.
    #[error("missing key `{0}`")]
    MissingKey(String),
    /// A quantity whose unit cannot be read.
    #[error("`{key}`: {error}")]
    Unit {
        /// The key.
        key: &'static str,
        /// Why the unit cannot be read.
        error: UnitError,
    },
    /// A quantity with the wrong dimension.
    #[error("`{key}` has dimension {found}{}, expected {expected} ({})",
        found.description().map(|d| format!(" ({d})")).unwrap_or_default(),
        expected.description().unwrap_or("?"))]
    WrongDimension {
        /// The key.
        key: &'static str,
        /// The dimension written.
        found: Dimension,
        /// The dimension the symbol has.
        expected: Dimension,
    },
    /// A number too long, or too far from 1, to be read exactly.
    #[error("`{key}` {problem}")]
    Unreadable {
        /// The key.
        key: &'static str,
        /// What is wrong.
        problem: DecimalProblem,
    },
    /// NaN or an infinity.
    #[error("`{key}` = {value} is not a finite number")]
    NotFinite {
        /// The key.
        key: &'static str,
        /// The value, in SI.
        value: String,
    },
    /// Negative where zero is allowed (σ, η).
    #[error("`{key}` = {value} must not be negative")]
    Negative {
        /// The key.
        key: &'static str,
        /// The value, in SI.
        value: String,
    },
    /// Zero or negative where the value must be positive.
    #[error("`{key}` = {value} must be greater than zero")]
    NotPositive {
        /// The key.
        key: &'static str,
        /// The value, in SI.
        value: String,
    },
    /// A positive value that binary64 would read as 0.
    #[error(
        "`{key}` = {value} is below the smallest positive binary64 value (about 4.9e-324) \
         and would be read as 0"
    )]
    BelowBinary64 {
        /// The key.
        key: &'static str,
        /// The value as written, in SI.
        value: String,
    },
    /// A finite value that binary64 would read as infinity.
    #[error(
        "`{key}` = {value} is above the largest binary64 value (about 1.8e308) and would be \
         read as infinity"
    )]
    AboveBinary64 {
        /// The key.
        key: &'static str,
        /// The value as written, in SI.
        value: String,
    },
    /// No fluid named, and one of σ, ρ, η not given.
    #[error("missing value: `{0}` (no `fluid` is named, so sigma, rho and eta must all be given)")]
    MissingValue(&'static str),
    /// A fluid name not in the table.
    #[error("unknown fluid `{name}`")]
    UnknownFluid {
        /// The name as written.
        name: String,
        /// The nearest table entry, if one is close.
        nearest: Option<&'static str>,
    },
    /// `dimensions` is not 1, 2 or 3.
    #[error("`dimensions` = {0} must be 1, 2 or 3")]
    BadDimensions(i64),
    /// A spacing range with a count out of range.
    #[error("`count` = {0} must be between 1 and {max}", max = super::schema::MAX_COUNT)]
    BadCount(i64),
    /// A range whose count is 1 but whose ends differ.
    #[error("a range with `count` = 1 must have `from` = `to`")]
    SinglePointRange,
    /// A tolerance outside (0, 1) (as written, in SI).
    #[error("`tolerance` = {0} must lie strictly between 0 and 1")]
    BadTolerance(String),
    /// A `position_update` that is none of the three.
    #[error("unknown `position_update` = \"{0}\"")]
    UnknownPositionUpdate(String),
    /// A safety factor outside (0, 1].
    #[error("`safety` = {0} must lie in (0, 1]")]
    BadSafety(String),
}

/// Levenshtein distance, for "did you mean" hints.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (prev + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            prev = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// The candidate nearest to `word`, if it is within a third of its length.
pub(crate) fn nearest<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let word = word.to_lowercase();
    // A third of the word, but two letters for words of three or more
    // (`cnt` → `count`), one for shorter ones.
    let length = word.chars().count();
    let allowed = if length >= 3 {
        length.div_ceil(3).max(2)
    } else {
        1
    };
    candidates
        .into_iter()
        .map(|c| (edit_distance(&word, &c.to_lowercase()), c))
        .filter(|&(d, _)| d <= allowed)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

fn example(key: &str) -> &'static str {
    match key {
        "sigma" => "sigma = \"0.0728 N/m\"",
        "rho" => "rho = \"998.2 kg/m^3\"",
        "eta" => "eta = \"1 mPa s\"",
        "spacing" => {
            "spacing = \"20 um\" or spacing = { from = \"1 um\", to = \"1 mm\", count = 13 }"
        }
        "from" | "to" => "from = \"1 um\"",
        _ => "see derivation/scenes/README.md",
    }
}

impl SceneError {
    /// An error at `span`.
    pub fn at(kind: SceneErrorKind, span: Range<usize>) -> SceneError {
        SceneError {
            kind,
            span: Some(span),
        }
    }

    /// How to fix it, when there is something useful to say.
    pub fn hint(&self) -> Option<String> {
        use SceneErrorKind as K;
        let keys = super::schema::KEYS.join(", ");
        Some(match &self.kind {
            K::Toml(_) => "a scene is TOML: one `key = value` per line, text in double quotes; \
                            see derivation/scenes/README.md"
                .to_string(),
            K::UnknownKey {
                nearest, expected, ..
            } => {
                let keys = if expected.is_empty() {
                    keys
                } else {
                    expected.join(", ")
                };
                match nearest {
                    Some(n) => format!("did you mean `{n}`? The keys here are {keys}"),
                    None => format!("the keys here are {keys}"),
                }
            }
            K::MissingKey(key) => match key.as_str() {
                "name" => "give the scene a name, e.g. name = \"Water droplet\"".to_string(),
                "dimensions" => "write dimensions = 3 (1, 2 or 3; ν = dimensions − 1)".to_string(),
                "spacing" => format!("write {}", example("spacing")),
                _ => format!("the keys are {keys}"),
            },
            K::Unit {
                error: UnitError::UnknownUnit(_),
                ..
            } => "units: m, g, s, N, Pa, J, L, P (poise), dyn with SI prefixes (u for micro), \
                  combined with spaces, `*`, `/` and `^`, e.g. \"1 mPa s\", \"998.2 kg/m^3\""
                .to_string(),
            K::Unit { key, .. } => format!("write a number and a unit, e.g. {}", example(key)),
            K::WrongDimension { key, expected, .. } => {
                let unit = match *expected {
                    Dimension::SURFACE_TENSION => "N/m",
                    Dimension::DENSITY => "kg/m^3",
                    Dimension::VISCOSITY => "Pa s",
                    Dimension::LENGTH => "m",
                    _ => "no unit",
                };
                let e = example(key);
                if e.starts_with("see") {
                    format!("`{key}` is a pure number: write it without a unit")
                } else {
                    format!("give `{key}` in {unit} (or a prefixed form), e.g. {e}")
                }
            }
            K::Unreadable { .. } => "write the value with fewer digits".to_string(),
            K::NotFinite { .. } => "write a finite number".to_string(),
            K::BelowBinary64 {
                key: "tolerance", ..
            } => "the tolerance must be a positive binary64 number; the smallest, about \
                  4.9e-324, asks for mpfr:1078"
                .to_string(),
            K::BelowBinary64 { .. } | K::AboveBinary64 { .. } => {
                "a scene is evaluated in binary64 too (and compared with the published \
                 criteria there), so its values must lie within the binary64 range; for \
                 values beyond it use dtcheck eval --arith mpfr:BITS"
                    .to_string()
            }
            K::Negative { key, .. } => {
                format!("`{key}` is a physical magnitude: it is zero or positive")
            }
            K::NotPositive { key, .. } => format!("`{key}` must be a positive number"),
            K::MissingValue(key) => format!(
                "name a fluid from the table ({}) or write {}",
                fluid_names(),
                example(key)
            ),
            K::UnknownFluid {
                nearest: Some(n), ..
            } => format!("did you mean `{n}`? Known fluids: {}", fluid_names()),
            K::UnknownFluid { nearest: None, .. } => format!(
                "known fluids: {}; or leave out `fluid` and give sigma, rho and eta",
                fluid_names()
            ),
            K::BadDimensions(_) => "ν = dimensions − 1; write 1, 2 or 3".to_string(),
            K::BadCount(_) => {
                "count is the number of log-spaced values from `from` to `to`".to_string()
            }
            K::SinglePointRange => "write a single value instead: spacing = \"20 um\"".to_string(),
            K::BadTolerance(_) => {
                "the tolerance is the relative accuracy required of Δt, e.g. 1e-6".to_string()
            }
            K::UnknownPositionUpdate(_) => "write \"symplectic\" (D+ = D + dt*V+, the note's \
                reading), \"explicit\" (D+ = D + dt*V) or \"trapezoidal\" (D+ = D + dt*(V + V+)/2)"
                .to_string(),
            K::BadSafety(_) => "the recommended step is safety × the smaller of the note's Δt \
                and the stable Δt; e.g. safety = 0.8"
                .to_string(),
        })
    }
}

fn fluid_names() -> String {
    crate::physics::FLUIDS
        .iter()
        .map(|f| f.name)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_words() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(nearest("watr", ["water", "mercury"]), Some("water"));
        assert_eq!(nearest("honey", ["water", "mercury"]), None);
        assert_eq!(nearest("Sigma", ["sigma", "rho"]), Some("sigma"));
    }
}
