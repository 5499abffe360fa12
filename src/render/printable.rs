//! Text from files made safe to print on a terminal: control characters
//! (the start of every terminal escape sequence among them) would act on
//! the terminal instead of being shown, so they are replaced.

use std::borrow::Cow;

/// A control character other than tab, line feed and carriage return, or
/// a byte-order mark (invisible: a diagnostic pointing at one would
/// underline nothing).
fn is_unprintable(c: char) -> bool {
    (c.is_control() && !matches!(c, '\t' | '\n' | '\r')) || c == '\u{feff}'
}

/// `text` with every control character but tab and line breaks (and every
/// byte-order mark) replaced by
/// `?`, one per byte, so that byte offsets into the text (the spans of
/// diagnostics) still point at the same places.
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.chars().any(is_unprintable) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if is_unprintable(c) {
            out.extend(std::iter::repeat_n('?', c.len_utf8()));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::printable;

    #[test]
    fn escapes_are_replaced_byte_for_byte_and_the_rest_is_kept() {
        assert_eq!(printable("a\u{1b}[31mb\tc\n"), "a?[31mb\tc\n");
        // U+009B (the one-character CSI) is two bytes in UTF-8.
        assert_eq!(printable("x\u{9b}y").len(), "x\u{9b}y".len());
        assert!(matches!(
            printable("σ = 0.07"),
            std::borrow::Cow::Borrowed(_)
        ));
    }
}
