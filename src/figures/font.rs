//! The embedded font: DejaVu Sans, compiled into the binary so that PNG
//! text looks the same on every machine and needs no system font lookup.
//!
//! plotters' `ab_glyph` backend keeps a process-wide table of fonts by
//! family name; registering DejaVu Sans as `sans-serif` once makes it the
//! font of every text element. SVG output names the same generic family,
//! so a viewer without DejaVu Sans still shows a sans-serif face; the
//! layout is computed from DejaVu's metrics in both cases.

use super::FigureError;
use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The font file (licence in `assets/fonts/DejaVuSans-LICENSE.txt`).
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The family name every text element uses.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers the font once per process.
pub(crate) fn ensure_registered() -> Result<(), FigureError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(FigureError::Font)
    }
}
