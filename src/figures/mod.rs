//! Documentation figures: a small declarative [`Figure`] type, one renderer
//! to SVG and PNG (and PDF made from the SVG), and a builder for each
//! figure of the report.
//!
//! Builders are pure functions from numbers to a [`Captioned`] figure, so
//! the report decides what data to feed them (a bench run, a sweep) and
//! tests can check the numbers that are drawn. Rendering embeds its font
//! (DejaVu Sans) and does no I/O: [`render_svg`] returns the document and
//! [`render_png`] the encoded bytes, [`render_pdf`] a vector PDF.

mod convergence;
mod derived;
mod eval;
mod extremes;
mod figure;
mod font;
mod pdf;
mod published;
mod render;
mod scenes;
mod spacing;
mod stability;
mod ticks;
mod trade;
mod universal;
mod viscosity;

pub use convergence::{approach_at_precisions, correction_precision, CorrectionPoint};
pub use derived::{
    approach_figure, formula_binary64_extremes, formula_binary64_sweep, result_against_input,
    result_label,
};
pub use extremes::{binary64_extremes, binary64_sweep, SweepPoint};
pub use figure::{
    log_space, Align, Annotation, Axis, Captioned, Corner, Figure, Line, Marker, Rgb, Scale,
    Series, Shape, Style, GREY, PALETTE, SHAPES,
};
pub use pdf::{render_pdf, render_pdf_with};
pub use published::published_comparison;
pub use render::{
    render_png, render_png_with, render_svg, render_svg_with, text_layout, Options, PlacedText,
    TextLayout, TextRole,
};
pub use scenes::{scenes_against_spacing, ScenePoints};
pub use spacing::dt_against_spacing;
pub use stability::{
    bound_ratio_against_z, spectral_radius_against_step, RadiusCurve, RatioCurve, RADIUS_CEILING,
};
pub use trade::{speed_accuracy, TradePoint, TRADE_RANGE};
pub use universal::{universal_curve, universal_ratio};
pub use viscosity::dt_against_viscosity;

/// Why a figure could not be rendered.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FigureError {
    /// Nothing on an axis can be drawn.
    #[error("the {axis} axis has nothing to draw: {why}; give it data or a fixed range")]
    EmptyAxis {
        /// `x` or `y`.
        axis: &'static str,
        /// What was wrong.
        why: String,
    },
    /// The drawing backend failed.
    #[error("drawing the figure failed: {0}")]
    Drawing(String),
    /// The SVG could not be converted to PDF.
    #[error("making the PDF failed: {0}")]
    Pdf(String),
    /// The PNG encoder failed.
    #[error("encoding the PNG failed: {0}")]
    Png(String),
    /// The embedded font did not load (the binary is damaged).
    #[error("the embedded font DejaVu Sans could not be loaded")]
    Font,
}
