//! Vector PDF of a figure, for LaTeX and print.
//!
//! The PDF is made from the figure's SVG (so the two cannot disagree) by
//! usvg and svg2pdf: lines stay vector paths and text stays text, set in
//! the same embedded DejaVu Sans as the SVG and PNG, subset into the file.
//! Nothing is looked up on the machine: the font database holds only that
//! font, so a PDF made anywhere is the same.

use super::figure::Figure;
use super::font::DEJAVU_SANS;
use super::render::{render_svg_with, Options};
use super::FigureError;
use std::sync::{Arc, OnceLock};
use svg2pdf::usvg;

/// The only font a figure's PDF may use, loaded once per process.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(DEJAVU_SANS.to_vec());
        // `sans-serif`, the SVG's fallback family, resolves to it too.
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    })
    .clone()
}

/// Renders `figure` as a one-page vector PDF of 600 × 375 pt (the size
/// the SVG has in a browser, 800 × 500 CSS pixels: 212 × 132 mm), titled.
pub fn render_pdf(figure: &Figure) -> Result<Vec<u8>, FigureError> {
    render_pdf_with(figure, Options::default())
}

/// Renders `figure` as a one-page vector PDF with its font embedded.
pub fn render_pdf_with(figure: &Figure, options: Options) -> Result<Vec<u8>, FigureError> {
    let svg = render_svg_with(figure, options)?;
    svg_to_pdf(&svg)
}

fn svg_to_pdf(svg: &str) -> Result<Vec<u8>, FigureError> {
    let options = usvg::Options {
        fontdb: fonts(),
        font_family: "DejaVu Sans".into(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)
        .map_err(|e| FigureError::Pdf(format!("the SVG does not parse: {e}")))?;
    svg2pdf::to_pdf(
        &tree,
        svg2pdf::ConversionOptions::default(),
        // CSS pixels are 1/96 in.
        svg2pdf::PageOptions { dpi: 96.0 },
    )
    .map_err(|e| FigureError::Pdf(e.to_string()))
}
