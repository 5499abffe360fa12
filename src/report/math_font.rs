//! The maths font embedded in the page, so that roots, fractions and
//! brackets are drawn with a font that has an OpenType MATH table (and so
//! stretch) on any machine, with no network: Latin Modern Math, under the
//! GUST Font License (see `assets/fonts/`), as a WOFF2 data URI.

/// The font file (a lossless WOFF2 compression of `latinmodern-math.otf`).
const LATIN_MODERN_MATH: &[u8] = include_bytes!("../../assets/fonts/latinmodern-math.woff2");

/// The family name the page's style sheet uses for formulas.
pub const FAMILY: &str = "Latin Modern Math";

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= chunk.len() {
                out.push(ALPHABET[((n >> shift) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// The `@font-face` rule that embeds the font.
pub fn font_face() -> String {
    format!(
        "@font-face {{ font-family: \"{FAMILY}\"; font-style: normal; font-weight: 400; \
         font-display: block; src: url(data:font/woff2;base64,{}) format(\"woff2\"); }}",
        base64(LATIN_MODERN_MATH)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_standard() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }

    #[test]
    fn the_font_is_a_woff2_file() {
        assert_eq!(&LATIN_MODERN_MATH[..4], b"wOF2");
        assert!(font_face().contains("data:font/woff2;base64,d09GM"));
    }
}
