//! The embedded font and the text layout of both outputs.
//!
//! DejaVu Sans is compiled into the binary, so PNG text looks the same on
//! every machine and needs no system font lookup. Text is measured here
//! with the font's own advances and kerning, for SVG and PNG alike, so
//! margins and legend boxes fit in both. SVG keeps text as `<text>` in
//! DejaVu Sans, falling back to `sans-serif` (selectable, searchable,
//! scalable); PNG text
//! is rasterised here with ab_glyph, glyph by glyph at its exact outline
//! bounds. (plotters' own `ab_glyph` text drawing ignores each glyph's
//! left side bearing, which spaces letters unevenly.)

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

/// The font file (licence in `assets/fonts/DejaVuSans-LICENSE.txt`).
pub(crate) static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The family SVG text names: the font PNG text is drawn with, then the
/// generic family where it is not installed.
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).ok())
        .as_ref()
}

/// Whether the embedded font loads (it does unless the binary is damaged).
pub(crate) fn available() -> bool {
    font().is_some()
}

/// ab_glyph scales by ascent − descent; CSS font sizes are em sizes.
fn scale(font: &FontRef<'static>, em: f64) -> PxScale {
    let per_em = font.units_per_em().unwrap_or(2048.0);
    PxScale::from((em as f32) * font.height_unscaled() / per_em)
}

/// Width and height (one em) of `text` at an em size of `em` pixels.
pub(crate) fn measure(text: &str, em: f64) -> (f64, f64) {
    let Some(font) = font() else {
        return (0.6 * em * text.chars().count() as f64, em);
    };
    let f = font.as_scaled(scale(font, em));
    let mut width = 0.0f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = f.glyph_id(ch);
        if let Some(p) = prev {
            width += f.kern(p, id);
        }
        width += f.h_advance(id);
        prev = Some(id);
    }
    (f64::from(width), em)
}

/// Horizontal placement of a text relative to its anchor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum HAnchor {
    Left,
    Center,
    Right,
}

/// Vertical placement of a text relative to its anchor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum VAnchor {
    /// The top of the em box is at the anchor.
    Top,
    /// Capital letters are centred on the anchor.
    Center,
}

/// One text to rasterise.
#[derive(Clone, Debug)]
pub(crate) struct TextJob {
    pub text: String,
    pub at: (f64, f64),
    pub em: f64,
    pub color: (u8, u8, u8),
    pub h: HAnchor,
    pub v: VAnchor,
    /// Reads bottom to top (rotated 90° counter-clockwise about `at`).
    pub upward: bool,
}

/// Draws `job` into an RGB8 image of `width` × `height`, blending by
/// coverage.
pub(crate) fn rasterise(rgb: &mut [u8], width: u32, height: u32, job: &TextJob) {
    let Some(font) = font() else { return };
    let px = scale(font, job.em);
    let f = font.as_scaled(px);
    let (w, _) = measure(&job.text, job.em);
    let x0 = match job.h {
        HAnchor::Left => 0.0,
        HAnchor::Center => -w / 2.0,
        HAnchor::Right => -w,
    };
    // Baseline below the anchor: the ascent for Top; for Center, half the
    // cap height (0.73 em in DejaVu Sans).
    let baseline = match job.v {
        VAnchor::Top => f64::from(f.ascent()) - (f64::from(f.height()) - job.em) / 2.0,
        VAnchor::Center => 0.365 * job.em,
    };
    let mut caret = x0 as f32;
    let mut prev = None;
    for ch in job.text.chars() {
        let id = f.glyph_id(ch);
        if let Some(p) = prev {
            caret += f.kern(p, id);
        }
        prev = Some(id);
        let glyph = id.with_scale_and_position(px, point(caret, baseline as f32));
        caret += f.h_advance(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            // Local coordinates: x along the text, y downwards.
            let lx = f64::from(b.min.x) + f64::from(gx);
            let ly = f64::from(b.min.y) + f64::from(gy);
            let (x, y) = if job.upward {
                (job.at.0 + ly, job.at.1 - lx)
            } else {
                (job.at.0 + lx, job.at.1 + ly)
            };
            let (x, y) = (x.floor(), y.floor());
            if x < 0.0 || y < 0.0 || x >= f64::from(width) || y >= f64::from(height) {
                return;
            }
            let i = 3 * (y as usize * width as usize + x as usize);
            let a = coverage.clamp(0.0, 1.0);
            for (c, v) in rgb[i..i + 3]
                .iter_mut()
                .zip([job.color.0, job.color.1, job.color.2])
            {
                *c = (f32::from(*c) * (1.0 - a) + f32::from(v) * a).round() as u8;
            }
        });
    }
}
