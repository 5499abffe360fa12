//! Numbers and units as a reader expects them in print: `1.0 × 10⁻⁶`
//! rather than `1e-6`, `kg·m⁻¹·s⁻¹` rather than `kg m^-1 s^-1`, with a
//! true minus sign. The output is HTML (superscripts, no MathML), so it can
//! stand in a table cell.

use super::mathml::escape;

/// An exponent with a true minus sign.
fn exponent_html(e: &str) -> String {
    let e = e.strip_prefix('+').unwrap_or(e);
    let e = e.trim_start_matches('0');
    match e.strip_prefix('-') {
        Some(d) => format!("<sup>−{}</sup>", d.trim_start_matches('0')),
        None if e.is_empty() => "<sup>0</sup>".into(),
        None => format!("<sup>{e}</sup>"),
    }
}

/// A unit list as the derivation writes it (`kg m^-1 s^-1`, `1`) as HTML
/// (`kg·m<sup>−1</sup>·s<sup>−1</sup>`).
pub fn units_html(text: &str) -> String {
    let factors: Vec<String> = text
        .split_whitespace()
        .map(|f| match f.split_once('^') {
            Some((unit, e)) => format!("{}{}", escape(unit), exponent_html(e)),
            None => escape(f),
        })
        .collect();
    if factors.is_empty() {
        return escape(text);
    }
    factors.join("·")
}

/// A number as Rust's `{:e}` writes it (`1.000e-3`, `5e-7`, `-2.5e10`), or
/// a plain number, as HTML: `1.000 × 10<sup>−3</sup>`. An exponent of 0 is
/// left out; text that is not a number is returned escaped.
pub fn number_html(text: &str) -> String {
    let Some((mantissa, exponent)) = text.split_once(['e', 'E']) else {
        return escape(&text.replacen('-', "−", 1));
    };
    let numeric = |s: &str| {
        let s = s.strip_prefix(['-', '+']).unwrap_or(s);
        !s.is_empty() && s.chars().all(|c| c.is_ascii_digit() || c == '.')
    };
    if !numeric(mantissa) || !numeric(exponent) || exponent.contains('.') {
        return escape(text);
    }
    let mantissa = mantissa.replacen('-', "−", 1);
    let value: i64 = exponent.parse().unwrap_or(0);
    if value == 0 {
        return escape(&mantissa);
    }
    format!(
        "{} × 10{}",
        escape(&mantissa),
        exponent_html(&value.to_string())
    )
}

/// `text` as HTML with every number in scientific notation (`1.2e-15`,
/// standing alone) written as a power of ten.
pub fn numbers_in_text_html(text: &str) -> String {
    let mut out = String::new();
    for (i, word) in text.split(' ').enumerate() {
        if i > 0 {
            out.push(' ');
        }
        // Punctuation after a number stays after it.
        let end = word.trim_end_matches([',', ';', ':', '.', ')']).len();
        let (core, tail) = word.split_at(end);
        let (lead, core) = core
            .strip_prefix('(')
            .map_or(("", core), |rest| ("(", rest));
        let scientific = core.contains(['e', 'E'])
            && core.starts_with(|c: char| c.is_ascii_digit() || c == '-')
            && number_html(core) != escape(core);
        if scientific {
            out.push_str(lead);
            out.push_str(&number_html(core));
            out.push_str(&escape(tail));
        } else {
            out.push_str(&escape(word));
        }
    }
    out
}

/// `x` in scientific notation with `digits` decimals, as HTML.
pub fn scientific_html(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return escape(&x.to_string());
    }
    number_html(&format!("{x:.digits$e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_get_dots_and_superscripts() {
        assert_eq!(
            units_html("kg m^-1 s^-1"),
            "kg·m<sup>−1</sup>·s<sup>−1</sup>"
        );
        assert_eq!(units_html("m s^2"), "m·s<sup>2</sup>");
        assert_eq!(units_html("1"), "1");
    }

    #[test]
    fn numbers_in_a_sentence_get_powers_of_ten() {
        assert_eq!(
            numbers_in_text_html("bound 1.2e-15 meets the tolerance 1e-6."),
            "bound 1.2 × 10<sup>−15</sup> meets the tolerance 1 × 10<sup>−6</sup>."
        );
        assert_eq!(
            numbers_in_text_html("see e-mail <x>"),
            "see e-mail &lt;x&gt;"
        );
    }

    #[test]
    fn numbers_get_powers_of_ten() {
        assert_eq!(number_html("1.000e-3"), "1.000 × 10<sup>−3</sup>");
        assert_eq!(number_html("1e-6"), "1 × 10<sup>−6</sup>");
        assert_eq!(number_html("-2.5e10"), "−2.5 × 10<sup>10</sup>");
        assert_eq!(number_html("3.2e0"), "3.2");
        assert_eq!(number_html("0.75"), "0.75");
        assert_eq!(number_html("–"), "–");
        assert_eq!(number_html("a<e>"), "a&lt;e&gt;");
        assert_eq!(scientific_html(1e-6, 1), "1.0 × 10<sup>−6</sup>");
    }
}
