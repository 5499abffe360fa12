//! Quantities with units, as scenes, CSV headers and derivations write
//! them (`0.0728 N/m`, `1 mPa s`, `998.2 kg/m^3`, `1e-3 Pa*s`), converted
//! to SI and checked against the dimension their symbol must have.
//!
//! ```text
//! quantity ::= number unit?
//! unit     ::= term (sep term)*          sep: `*`, `·`, `/` or spaces
//! term     ::= factor (`^` integer | superscript digits)?
//! factor   ::= prefix? symbol | `(` unit `)`
//! ```
//!
//! `/` divides by the single term after it (`kg/m s` is kg·s/m; write
//! `kg/(m s)` for kg/(m·s)). Symbols: m, g, s, N, Pa, J, L (litre), P
//! (poise), dyn. Prefixes: the SI prefixes from q to Q, with `u`, `µ` and
//! `μ` all meaning micro. A whole symbol wins over prefix + symbol, so `Pa`
//! is the pascal and `P` the poise, while `PPa` is a petapascal. A bare
//! number is taken to be in SI units already.
//!
//! Every unit known here is a power of ten times an SI unit, so a quantity
//! is converted by shifting the decimal exponent of the number as written
//! and parsing once: `20 um` is exactly the binary64 nearest to 2e-5, not
//! 20 × 1e-6 with a second rounding.

use std::fmt;

/// Exponents of kg, m and s: SI mechanics needs nothing else.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Dimension {
    /// Exponent of the kilogram.
    pub kg: i32,
    /// Exponent of the metre.
    pub m: i32,
    /// Exponent of the second.
    pub s: i32,
}

impl Dimension {
    /// No dimension (a pure number).
    pub const NONE: Dimension = Dimension::new(0, 0, 0);
    /// Length, m.
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0);
    /// Surface tension, N/m = kg s⁻².
    pub const SURFACE_TENSION: Dimension = Dimension::new(1, 0, -2);
    /// Density, kg m⁻³.
    pub const DENSITY: Dimension = Dimension::new(1, -3, 0);
    /// Dynamic viscosity, Pa·s = kg m⁻¹ s⁻¹.
    pub const VISCOSITY: Dimension = Dimension::new(1, -1, -1);

    /// kg^kg · m^m · s^s.
    pub const fn new(kg: i32, m: i32, s: i32) -> Dimension {
        Dimension { kg, m, s }
    }

    fn times(self, other: Dimension, sign: i32) -> Dimension {
        Dimension::new(
            self.kg + sign * other.kg,
            self.m + sign * other.m,
            self.s + sign * other.s,
        )
    }

    fn pow(self, n: i32) -> Dimension {
        Dimension::new(self.kg * n, self.m * n, self.s * n)
    }

    /// What a quantity of this dimension usually is, for messages.
    pub fn description(self) -> Option<&'static str> {
        Some(match self {
            Dimension::NONE => "a pure number",
            Dimension::LENGTH => "a length",
            Dimension::SURFACE_TENSION => "a surface tension",
            Dimension::DENSITY => "a density",
            Dimension::VISCOSITY => "a dynamic viscosity",
            d if d == Dimension::new(1, -1, -2) => "a pressure",
            d if d == Dimension::new(1, 1, -2) => "a force",
            d if d == Dimension::new(1, 2, -2) => "an energy",
            d if d == Dimension::new(0, 2, -1) => "a kinematic viscosity",
            d if d == Dimension::new(0, 3, 0) => "a volume",
            d if d == Dimension::new(0, 0, 1) => "a time",
            d if d == Dimension::new(1, 0, 0) => "a mass",
            _ => return None,
        })
    }
}

impl fmt::Display for Dimension {
    /// `kg m^-1 s^-1`; `1` for no dimension.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        for (name, e) in [("kg", self.kg), ("m", self.m), ("s", self.s)] {
            match e {
                0 => {}
                1 => parts.push(name.to_string()),
                e => parts.push(format!("{name}^{e}")),
            }
        }
        if parts.is_empty() {
            f.write_str("1")
        } else {
            f.write_str(&parts.join(" "))
        }
    }
}

/// A value in SI units with its dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// The value in kg, m, s, rounded once to binary64.
    pub value: f64,
    /// The same value as a decimal, exactly: the number as written with
    /// its decimal exponent shifted (`20e-6` for `20 um`).
    pub si: String,
    /// Its dimension.
    pub dimension: Dimension,
}

/// Why a quantity could not be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum UnitError {
    /// The text does not start with a number.
    #[error("`{0}` does not start with a number")]
    NoNumber(String),
    /// A symbol that is neither a unit nor a prefixed unit.
    #[error("unknown unit `{0}`")]
    UnknownUnit(String),
    /// Anything else that does not follow the grammar.
    #[error("cannot read the unit `{text}`: {problem}")]
    Malformed {
        /// The unit text.
        text: String,
        /// What is wrong.
        problem: &'static str,
    },
}

const PREFIXES: &[(&str, i32)] = &[
    ("Q", 30),
    ("R", 27),
    ("Y", 24),
    ("Z", 21),
    ("E", 18),
    ("P", 15),
    ("T", 12),
    ("G", 9),
    ("M", 6),
    ("k", 3),
    ("h", 2),
    ("da", 1),
    ("d", -1),
    ("c", -2),
    ("m", -3),
    ("u", -6),
    ("µ", -6),
    ("μ", -6),
    ("n", -9),
    ("p", -12),
    ("f", -15),
    ("a", -18),
    ("z", -21),
    ("y", -24),
    ("r", -27),
    ("q", -30),
];

/// Unit symbols: (symbol, power of ten to SI, dimension).
const SYMBOLS: &[(&str, i32, Dimension)] = &[
    ("m", 0, Dimension::LENGTH),
    ("g", -3, Dimension::new(1, 0, 0)),
    ("s", 0, Dimension::new(0, 0, 1)),
    ("N", 0, Dimension::new(1, 1, -2)),
    ("Pa", 0, Dimension::new(1, -1, -2)),
    ("J", 0, Dimension::new(1, 2, -2)),
    ("L", -3, Dimension::new(0, 3, 0)),
    ("l", -3, Dimension::new(0, 3, 0)),
    ("P", -1, Dimension::VISCOSITY),
    ("dyn", -5, Dimension::new(1, 1, -2)),
];

fn symbol(name: &str) -> Option<(i32, Dimension)> {
    SYMBOLS
        .iter()
        .find(|(s, _, _)| *s == name)
        .map(|&(_, f, d)| (f, d))
}

fn prefixed(name: &str) -> Option<(i32, Dimension)> {
    if let Some(found) = symbol(name) {
        return Some(found);
    }
    PREFIXES.iter().find_map(|(p, e)| {
        let rest = name.strip_prefix(p)?;
        let (f, d) = symbol(rest)?;
        Some((f + e, d))
    })
}

/// Splits `text` into its leading number (as text, checked to parse) and the rest.
fn split_number(text: &str) -> Option<(String, &str)> {
    let bytes = text.as_bytes();
    let mut i = 0;
    if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
        i += 1;
    }
    let digits_start = i;
    while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.' || bytes[i] == b'_') {
        i += 1;
    }
    if i == digits_start {
        // `nan` and `inf` are numbers too, so that they are refused as
        // not finite rather than as a missing number.
        for word in ["nan", "NaN", "inf", "infinity", "Infinity"] {
            if text[i..].starts_with(word) {
                let end = i + word.len();
                let number = text[..end].to_ascii_lowercase();
                number.parse::<f64>().ok()?;
                return Some((number, &text[end..]));
            }
        }
        return None;
    }
    // An exponent only if digits follow it: `1e-3` is a number, `1 eV` is not.
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let number: String = text[..i].chars().filter(|&c| c != '_').collect();
    number.parse::<f64>().ok()?;
    Some((number, &text[i..]))
}

/// `number` · 10^`shift` as a decimal text, exactly (what converting a
/// quantity to SI does to the number as written).
pub fn shifted(number: &str, shift: i32) -> String {
    if shift == 0 {
        return number.to_string();
    }
    let (mantissa, exponent) = match number.find(['e', 'E']) {
        Some(i) => (&number[..i], &number[i + 1..]),
        None => (number, "0"),
    };
    if mantissa.contains(['n', 'i']) {
        // nan, inf: no decimal exponent to shift.
        return number.to_string();
    }
    match exponent.parse::<i64>() {
        Ok(e) => format!("{mantissa}e{}", e.saturating_add(i64::from(shift))),
        // An exponent beyond i64 stays beyond any range after a shift of
        // at most ±30·12.
        Err(_) => number.to_string(),
    }
}

/// The quantity whose SI decimal is `si`.
fn quantity(si: String, dimension: Dimension) -> Quantity {
    Quantity {
        value: si.parse().unwrap_or(f64::NAN),
        si,
        dimension,
    }
}

/// Reads `text` as a number with an optional unit, in SI.
pub fn parse_quantity(text: &str) -> Result<Quantity, UnitError> {
    let text = text.trim();
    let (number, rest) = split_number(text).ok_or_else(|| UnitError::NoNumber(text.to_string()))?;
    let rest = rest.trim();
    if rest.is_empty() {
        return Ok(quantity(number, Dimension::NONE));
    }
    let (shift, dimension) = parse_unit(rest)?;
    Ok(quantity(shifted(&number, shift), dimension))
}

/// Reads a unit expression: the power of ten that converts it to SI, and
/// its dimension.
pub fn parse_unit(text: &str) -> Result<(i32, Dimension), UnitError> {
    let mut parser = UnitParser {
        text,
        chars: text.char_indices().collect(),
        pos: 0,
    };
    let result = parser.unit()?;
    parser.skip_spaces();
    if parser.pos < parser.chars.len() {
        return Err(parser.malformed(if parser.peek() == Some(')') {
            "a `)` without its `(`"
        } else {
            "unexpected character"
        }));
    }
    Ok(result)
}

struct UnitParser<'a> {
    text: &'a str,
    chars: Vec<(usize, char)>,
    pos: usize,
}

fn superscript_digit(c: char) -> Option<i32> {
    "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().position(|d| d == c).map(|d| d as i32)
}

impl UnitParser<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).map(|&(_, c)| c)
    }

    fn skip_spaces(&mut self) -> bool {
        let start = self.pos;
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
        self.pos > start
    }

    fn malformed(&self, problem: &'static str) -> UnitError {
        UnitError::Malformed {
            text: self.text.to_string(),
            problem,
        }
    }

    fn unit(&mut self) -> Result<(i32, Dimension), UnitError> {
        self.skip_spaces();
        let (mut factor, mut dim) = self.term()?;
        loop {
            let spaced = self.skip_spaces();
            let sign = match self.peek() {
                Some('*' | '·' | '.') => {
                    self.pos += 1;
                    1
                }
                Some('/') => {
                    self.pos += 1;
                    -1
                }
                Some(c) if spaced && c != ')' => 1,
                _ => break,
            };
            self.skip_spaces();
            let (f, d) = self.term()?;
            factor += sign * f;
            dim = dim.times(d, sign);
        }
        Ok((factor, dim))
    }

    fn term(&mut self) -> Result<(i32, Dimension), UnitError> {
        let (factor, dim) = self.factor()?;
        let exponent = if self.peek() == Some('^') {
            self.pos += 1;
            let start = self.pos;
            if matches!(self.peek(), Some('-' | '+')) {
                self.pos += 1;
            }
            while self.peek().is_some_and(|c| c.is_ascii_digit()) {
                self.pos += 1;
            }
            let digits: String = self.chars[start..self.pos]
                .iter()
                .map(|&(_, c)| c)
                .collect();
            digits
                .parse::<i32>()
                .ok()
                .filter(|e| e.abs() <= 12)
                .ok_or_else(|| self.malformed("`^` must be followed by a small integer"))?
        } else {
            let negative = self.peek() == Some('⁻');
            if negative {
                self.pos += 1;
            }
            let mut e = None;
            while let Some(d) = self.peek().and_then(superscript_digit) {
                self.pos += 1;
                e = Some(e.unwrap_or(0) * 10 + d);
            }
            match (negative, e) {
                (_, Some(e)) if e > 12 => return Err(self.malformed("exponent too large")),
                (true, Some(e)) => -e,
                (false, Some(e)) => e,
                (true, None) => return Err(self.malformed("`⁻` without digits")),
                (false, None) => 1,
            }
        };
        Ok((factor * exponent, dim.pow(exponent)))
    }

    fn factor(&mut self) -> Result<(i32, Dimension), UnitError> {
        if self.peek() == Some('(') {
            self.pos += 1;
            let inner = self.unit()?;
            self.skip_spaces();
            if self.peek() != Some(')') {
                return Err(self.malformed("a `(` without its `)`"));
            }
            self.pos += 1;
            return Ok(inner);
        }
        let start = self.pos;
        while self
            .peek()
            .is_some_and(|c| c.is_alphabetic() && superscript_digit(c).is_none() && c != '·')
        {
            self.pos += 1;
        }
        if self.pos == start {
            return Err(self.malformed("expected a unit symbol"));
        }
        let from = self.chars[start].0;
        let to = self
            .chars
            .get(self.pos)
            .map_or(self.text.len(), |&(i, _)| i);
        let name = &self.text[from..to];
        prefixed(name).ok_or_else(|| UnitError::UnknownUnit(name.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn si(text: &str) -> (f64, Dimension) {
        let q = parse_quantity(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        (q.value, q.dimension)
    }

    fn close(text: &str, value: f64, dim: Dimension) {
        let (v, d) = si(text);
        assert_eq!(v, value, "{text}");
        assert_eq!(d, dim, "{text}");
    }

    #[test]
    fn the_forms_of_the_issue() {
        close("0.0728 N/m", 0.0728, Dimension::SURFACE_TENSION);
        close("1 mPa s", 1e-3, Dimension::VISCOSITY);
        close("20 um", 20e-6, Dimension::LENGTH);
        close("998.2 kg/m^3", 998.2, Dimension::DENSITY);
        close("1e-3 Pa*s", 1e-3, Dimension::VISCOSITY);
    }

    #[test]
    fn other_spellings() {
        close("20 µm", 20e-6, Dimension::LENGTH);
        close("20 μm", 20e-6, Dimension::LENGTH);
        close("72.8 mN/m", 0.0728, Dimension::SURFACE_TENSION);
        close("72.8 dyn/cm", 0.0728, Dimension::SURFACE_TENSION);
        close("0.0728 J/m^2", 0.0728, Dimension::SURFACE_TENSION);
        close("0.0728 J/m²", 0.0728, Dimension::SURFACE_TENSION);
        close("0.0728 kg s^-2", 0.0728, Dimension::SURFACE_TENSION);
        close("0.0728 kg s⁻²", 0.0728, Dimension::SURFACE_TENSION);
        close("1 g/cm^3", 1000.0, Dimension::DENSITY);
        close("1 kg/L", 1000.0, Dimension::DENSITY);
        close("1 cP", 1e-3, Dimension::VISCOSITY);
        close("1 kg/(m s)", 1.0, Dimension::VISCOSITY);
        close("1 kg m^-1 s^-1", 1.0, Dimension::VISCOSITY);
        close("1 Pa·s", 1.0, Dimension::VISCOSITY);
        close("1 mm", 1e-3, Dimension::LENGTH);
        close("1.5e+2 nm", 1.5e-7, Dimension::LENGTH);
        close("1_000 m", 1000.0, Dimension::LENGTH);
        close("2", 2.0, Dimension::NONE);
        close("-3 m", -3.0, Dimension::LENGTH);
        close("1 PPa", 1e15, Dimension::new(1, -1, -2));
    }

    #[test]
    fn the_si_decimal_is_exact() {
        assert_eq!(parse_quantity("20 um").unwrap().si, "20e-6");
        assert_eq!(parse_quantity("1e-400 N/m").unwrap().si, "1e-400");
        assert_eq!(parse_quantity("1.5e+2 nm").unwrap().si, "1.5e-7");
        assert_eq!(parse_quantity("72.8 mN/m").unwrap().si, "72.8e-3");
        assert_eq!(parse_quantity("1e-400 mPa s").unwrap().value, 0.0);
    }

    #[test]
    fn dimensions_print_in_base_units() {
        assert_eq!(Dimension::VISCOSITY.to_string(), "kg m^-1 s^-1");
        assert_eq!(Dimension::NONE.to_string(), "1");
        assert_eq!(Dimension::new(1, -1, -2).description(), Some("a pressure"));
    }

    #[test]
    fn non_finite_numbers_are_numbers() {
        assert!(parse_quantity("nan m").unwrap().value.is_nan());
        assert!(parse_quantity("inf").unwrap().value.is_infinite());
    }

    #[test]
    fn errors_say_what_is_wrong() {
        assert_eq!(
            parse_quantity("20 furlong"),
            Err(UnitError::UnknownUnit("furlong".to_string()))
        );
        assert!(matches!(parse_quantity("m"), Err(UnitError::NoNumber(_))));
        assert!(matches!(
            parse_quantity("1 kg/(m s"),
            Err(UnitError::Malformed { .. })
        ));
        assert!(matches!(
            parse_quantity("1 m^x"),
            Err(UnitError::Malformed { .. })
        ));
        assert!(matches!(
            parse_quantity("1 m)"),
            Err(UnitError::Malformed { .. })
        ));
        assert!(matches!(
            parse_quantity("1 m^99"),
            Err(UnitError::Malformed { .. })
        ));
    }
}
