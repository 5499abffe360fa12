//! Drawing a [`Figure`] with plotters, to SVG text or to PNG bytes.
//!
//! The layout is done here in pixel space rather than with plotters' chart
//! builder: margins are measured from the actual tick and label texts, log
//! axes get decade labels 10ⁿ, lines are clipped to the plot area and
//! dashed here, so SVG and PNG come out the same and nothing depends on a
//! heuristic that was tuned for other data. Sizes are given for a logical
//! canvas of 800 × 500 and multiplied by the output's scale: PNG at 2×
//! (1600 × 1000 pixels, 192 dpi recorded in the file); SVG at 10× inside a
//! `viewBox` shown at 800 × 500, so that its coordinates have a tenth of a
//! pixel of resolution (plotters writes whole units) and lines do not
//! stair-step.
//!
//! Every text drawn is recorded with its box, so [`text_layout`] can tell
//! a test where each label of a figure landed (no two may overlap, and
//! labels on the data stay inside the plot).
//!
//! The title is drawn for a standalone figure; a figure placed in a page
//! under a numbered caption leaves it out ([`Options::title`]). The legend
//! goes in the corner of the plot that covers the least data, the figure's
//! own corner first.

use super::figure::{Align, Annotation, Corner, Figure, Line, Marker, Rgb, Shape, Style};
use super::font::{available, measure, rasterise, HAnchor, TextJob, VAnchor, FAMILY};
use super::ticks::AxisMap;
use super::FigureError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::cell::{Cell, RefCell};

/// Width of the logical canvas.
const WIDTH: u32 = 800;
/// Height of the logical canvas.
const HEIGHT: u32 = 500;
/// Scale of PNG output: pixels per logical unit.
const PNG_SCALE: u32 = 2;
/// Scale of SVG coordinates: units per logical pixel.
const SVG_SCALE: u32 = 10;

/// How a figure is rendered.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Draw the title above the plot (for a figure that stands alone; a
    /// page shows it in the caption instead).
    pub title: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { title: true }
    }
}

/// Renders `figure` as a standalone SVG document (800 × 500), titled.
pub fn render_svg(figure: &Figure) -> Result<String, FigureError> {
    render_svg_with(figure, Options::default())
}

/// Renders `figure` as an SVG document (800 × 500).
pub fn render_svg_with(figure: &Figure, options: Options) -> Result<String, FigureError> {
    if !available() {
        return Err(FigureError::Font);
    }
    let mut out = String::new();
    let (w, h) = (WIDTH * SVG_SCALE, HEIGHT * SVG_SCALE);
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        let canvas = Canvas::new(&root, None);
        draw(&canvas, figure, f64::from(SVG_SCALE), options)?;
        root.present().map_err(drawing)?;
    }
    // Shown at 800 × 500; the coordinates stay in tenths of a pixel.
    let scaled = format!("<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\"");
    let shown = format!("<svg width=\"{WIDTH}\" height=\"{HEIGHT}\" viewBox=\"0 0 {w} {h}\"");
    if !out.starts_with(&scaled) {
        return Err(FigureError::Drawing(format!(
            "unexpected SVG header: {}",
            out.chars().take(80).collect::<String>()
        )));
    }
    Ok(out.replacen(&scaled, &shown, 1))
}

/// Renders `figure` as a PNG image of 1600 × 1000 pixels, encoded in
/// memory, titled.
pub fn render_png(figure: &Figure) -> Result<Vec<u8>, FigureError> {
    render_png_with(figure, Options::default())
}

/// Renders `figure` as a PNG image of 1600 × 1000 pixels, encoded in memory.
pub fn render_png_with(figure: &Figure, options: Options) -> Result<Vec<u8>, FigureError> {
    if !available() {
        return Err(FigureError::Font);
    }
    let (w, h) = (WIDTH * PNG_SCALE, HEIGHT * PNG_SCALE);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    let texts = RefCell::new(Vec::new());
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        let canvas = Canvas::new(&root, Some(&texts));
        draw(&canvas, figure, f64::from(PNG_SCALE), options)?;
        root.present().map_err(drawing)?;
    }
    // Text goes on last, over everything plotters drew, as in the SVG.
    for job in texts.into_inner() {
        rasterise(&mut rgb, w, h, &job);
    }
    encode_png(&rgb, w, h).map_err(|e| FigureError::Png(e.to_string()))
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // 2× a 96 dpi screen, so that the image has its intended size when
    // placed in documents that honour the resolution.
    encoder.set_pixel_dims(Some(png::PixelDimensions {
        xppu: 7559,
        yppu: 7559,
        unit: png::Unit::Meter,
    }));
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(bytes)
}

fn drawing(e: impl std::fmt::Display) -> FigureError {
    FigureError::Drawing(e.to_string())
}

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Pixel rectangle of the plot area, in f64 for clipping.
#[derive(Clone, Copy)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Rect {
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }
}

struct Frame {
    x: AxisMap,
    y: AxisMap,
    area: Rect,
}

impl Frame {
    fn px(&self, u: f64) -> f64 {
        self.area.x0 + (u - self.x.lo) / (self.x.hi - self.x.lo) * (self.area.x1 - self.area.x0)
    }
    fn py(&self, v: f64) -> f64 {
        self.area.y1 - (v - self.y.lo) / (self.y.hi - self.y.lo) * (self.area.y1 - self.area.y0)
    }
    /// Pixel position of a data point, if both scales can show it.
    fn pixel(&self, (x, y): (f64, f64)) -> Option<(f64, f64)> {
        Some((self.px(self.x.to_plot(x)?), self.py(self.y.to_plot(y)?)))
    }
}

fn ipt((x, y): (f64, f64)) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

struct Fonts {
    title: f64,
    label: f64,
    tick: f64,
    small: f64,
}

/// Where drawing goes, and where PNG text waits to be rasterised.
struct Canvas<'a, DB: DrawingBackend> {
    root: &'a DrawingArea<DB, Shift>,
    /// `Some` for PNG: texts are collected and rasterised with the embedded
    /// font after plotters is done; `None` for SVG, which keeps `<text>`.
    deferred: Option<&'a RefCell<Vec<TextJob>>>,
    /// Every text drawn, with its box: what [`text_layout`] reports.
    placed: RefCell<Vec<PlacedText>>,
    /// The role of the texts being drawn now.
    role: Cell<TextRole>,
}

impl<'a, DB: DrawingBackend> Canvas<'a, DB> {
    fn new(root: &'a DrawingArea<DB, Shift>, deferred: Option<&'a RefCell<Vec<TextJob>>>) -> Self {
        Canvas {
            root,
            deferred,
            placed: RefCell::new(Vec::new()),
            role: Cell::new(TextRole::Tick),
        }
    }
}

/// What a text of a figure is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextRole {
    /// The title (standalone figures only).
    Title,
    /// An axis's label.
    AxisLabel,
    /// A tick's number.
    Tick,
    /// A legend entry.
    Legend,
    /// A label on the data: a point's name, a note, a slope.
    Annotation,
}

/// A text of a figure and the box it occupies, in logical pixels of the
/// 800 × 500 canvas (y downwards), one em high.
#[derive(Clone, Debug)]
pub struct PlacedText {
    /// The text.
    pub text: String,
    /// What it is.
    pub role: TextRole,
    /// Left, top, right, bottom.
    pub bounds: [f64; 4],
}

/// Where every text of a figure lands, and the plot area (left, top,
/// right, bottom): for checking that labels neither collide nor leave the
/// plot.
#[derive(Clone, Debug)]
pub struct TextLayout {
    /// The plot area inside the axes.
    pub plot: [f64; 4],
    /// Width and height of the canvas.
    pub canvas: [f64; 2],
    /// Every text drawn, in drawing order.
    pub texts: Vec<PlacedText>,
}

/// Lays `figure` out as [`render_svg_with`] draws it and reports the box
/// of every text.
pub fn text_layout(figure: &Figure, options: Options) -> Result<TextLayout, FigureError> {
    if !available() {
        return Err(FigureError::Font);
    }
    let mut out = String::new();
    let root = SVGBackend::with_string(&mut out, (WIDTH, HEIGHT)).into_drawing_area();
    let canvas = Canvas::new(&root, None);
    let drawn = draw(&canvas, figure, 1.0, options)?;
    let a = drawn.plot;
    Ok(TextLayout {
        plot: [a.x0, a.y0, a.x1, a.y1],
        canvas: [f64::from(WIDTH), f64::from(HEIGHT)],
        texts: canvas.placed.into_inner(),
    })
}

/// Width and height of `text` at em size `size`.
fn text_size(text: &str, size: f64) -> (f64, f64) {
    measure(text, size)
}

fn draw_text<DB: DrawingBackend>(
    c: &Canvas<DB>,
    text: &str,
    at: (f64, f64),
    size: f64,
    color: RGBColor,
    pos: Pos,
) -> Result<(), FigureError> {
    place_text(c, text, at, size, color, pos, false)
}

fn place_text<DB: DrawingBackend>(
    c: &Canvas<DB>,
    text: &str,
    at: (f64, f64),
    size: f64,
    color: RGBColor,
    pos: Pos,
    upward: bool,
) -> Result<(), FigureError> {
    let (w, h) = text_size(text, size);
    let (along, across) = if upward { (h, w) } else { (w, h) };
    let x0 = match (upward, pos.h_pos) {
        // Turned upwards, the text's top faces left: `Top` is its left edge.
        (true, _) => at.0,
        (false, HPos::Left) => at.0,
        (false, HPos::Center) => at.0 - along / 2.0,
        (false, HPos::Right) => at.0 - along,
    };
    let y0 = match (upward, pos.v_pos) {
        (true, _) => at.1 - across / 2.0,
        (false, VPos::Top) => at.1,
        (false, _) => at.1 - across / 2.0,
    };
    c.placed.borrow_mut().push(PlacedText {
        text: text.to_string(),
        role: c.role.get(),
        bounds: [x0, y0, x0 + along, y0 + across],
    });
    if let Some(deferred) = c.deferred {
        deferred.borrow_mut().push(TextJob {
            text: text.to_string(),
            at,
            em: size,
            color: (color.0, color.1, color.2),
            h: match pos.h_pos {
                HPos::Left => HAnchor::Left,
                HPos::Center => HAnchor::Center,
                HPos::Right => HAnchor::Right,
            },
            v: match pos.v_pos {
                VPos::Top => VAnchor::Top,
                _ => VAnchor::Center,
            },
            upward,
        });
        return Ok(());
    }
    // plotters writes an SVG font size of its size / 1.24.
    let mut style = TextStyle::from((FAMILY, size * 1.24).into_font())
        .color(&color)
        .pos(pos);
    if upward {
        style = style.transform(FontTransform::Rotate270);
    }
    c.root
        .draw(&Text::new(text.to_string(), ipt(at), style))
        .map_err(drawing)
}

fn draw<DB: DrawingBackend>(
    c: &Canvas<DB>,
    fig: &Figure,
    k: f64,
    options: Options,
) -> Result<Drawn, FigureError> {
    c.root.fill(&WHITE).map_err(drawing)?;
    let fonts = Fonts {
        title: 17.0 * k,
        label: 15.0 * k,
        tick: 13.0 * k,
        small: 12.0 * k,
    };
    let x = AxisMap::new(
        &fig.x,
        fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
        "x",
    )?;
    let y = AxisMap::new(
        &fig.y,
        fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        "y",
    )?;

    // Margins from the texts that must fit in them.
    let mut ytick_w: f64 = 0.0;
    for (_, t) in &y.major {
        ytick_w = ytick_w.max(text_size(t, fonts.tick).0);
    }
    let (_, tick_h) = text_size("10⁰", fonts.tick);
    let (_, label_h) = text_size("Hg", fonts.label);
    let (_, title_h) = text_size("Hg", fonts.title);
    let (w, h) = c.root.dim_in_pixel();
    let (w, h) = (f64::from(w), f64::from(h));
    let top = if options.title {
        12.0 * k + title_h + 16.0 * k
    } else {
        // Room for the top tick label's upper half.
        14.0 * k
    };
    let mut area = Rect {
        x0: 12.0 * k + label_h + 12.0 * k + ytick_w + 8.0 * k,
        y0: top,
        x1: w - 28.0 * k,
        y1: h - (10.0 * k + tick_h + 10.0 * k + label_h + 12.0 * k),
    };
    // The legend goes in a corner of the plot where it covers no data; if
    // every corner would, beside the plot (which narrows to make room), or
    // below it in two columns when it is too wide for that.
    let legend = legend_size(fig, &fonts, k, 1).map(|size| {
        let frame = Frame {
            x: x.clone(),
            y: y.clone(),
            area,
        };
        let data = data_samples(fig, &frame);
        let inside = legend_box(fig.legend, &area, size, 10.0 * k, &data, 3.0 * k);
        if covered(&inside, &data, 3.0 * k) == 0 {
            return (inside, 1);
        }
        if size.0 <= 0.3 * w {
            let x0 = area.x1 - size.0;
            area.x1 = x0 - 14.0 * k;
            let beside = Rect {
                x0,
                y0: area.y0,
                x1: x0 + size.0,
                y1: area.y0 + size.1,
            };
            return (beside, 1);
        }
        let (bw, bh) = legend_size(fig, &fonts, k, 2).unwrap_or(size);
        area.y1 -= bh + 10.0 * k;
        let x0 = (w - bw) / 2.0;
        let y0 = h - 8.0 * k - bh;
        let below = Rect {
            x0,
            y0,
            x1: x0 + bw,
            y1: y0 + bh,
        };
        (below, 2)
    });
    let frame = Frame { x, y, area };

    draw_axes(c, &frame, fig, &fonts, k, ytick_w, options)?;
    let mut obstacles = Vec::new();
    // Dashed and dotted lines (asymptotes, references) go beneath the
    // solid curves and the markers they are compared with; the legend keeps
    // the figure's order.
    let mut order: Vec<&super::figure::Series> = fig.series.iter().collect();
    order.sort_by_key(|s| !matches!(s.style.line, Line::Dashed | Line::Dotted));
    for s in order {
        let mut pts: Vec<Option<(f64, f64)>> = s.points.iter().map(|p| frame.pixel(*p)).collect();
        if s.style.line != Line::None {
            draw_polyline(c, &pts, &s.style, &area, k)?;
        }
        if let Some(m) = s.style.marker {
            pts.retain(|p| {
                p.is_some_and(|(px, py)| {
                    px >= area.x0 - 0.5
                        && px <= area.x1 + 0.5
                        && py >= area.y0 - 0.5
                        && py <= area.y1 + 0.5
                })
            });
            for p in pts.into_iter().flatten() {
                let r = 6.0 * k;
                obstacles.push(Rect {
                    x0: p.0 - r,
                    y0: p.1 - r,
                    x1: p.0 + r,
                    y1: p.1 + r,
                });
                draw_marker(c, p, m, rgb(s.style.color), k)?;
            }
        }
    }
    let data = data_samples(fig, &frame);
    c.role.set(TextRole::Legend);
    let legend = match legend {
        Some((b, columns)) => Some(draw_legend(c, fig, &fonts, k, b, columns)?),
        None => None,
    };
    let legend_covers = legend.map_or(0, |b| covered(&b, &data, 3.0 * k));
    obstacles.extend(legend);
    c.role.set(TextRole::Annotation);
    draw_annotations(c, fig, &frame, &fonts, k, obstacles)?;
    Ok(Drawn {
        legend_covers,
        plot: area,
    })
}

/// The data samples within `margin` of `b`.
fn covered(b: &Rect, data: &[(f64, f64)], margin: f64) -> usize {
    data.iter()
        .filter(|&&(x, y)| {
            x >= b.x0 - margin && x <= b.x1 + margin && y >= b.y0 - margin && y <= b.y1 + margin
        })
        .count()
}

fn draw_axes<DB: DrawingBackend>(
    c: &Canvas<DB>,
    f: &Frame,
    fig: &Figure,
    fonts: &Fonts,
    k: f64,
    ytick_w: f64,
    options: Options,
) -> Result<(), FigureError> {
    let a = f.area;
    c.role.set(TextRole::Tick);
    let grid = RGBColor(225, 225, 225).stroke_width(k.round() as u32);
    let axis = BLACK.stroke_width((1.2 * k).round() as u32);
    let line = |p: (f64, f64), q: (f64, f64), style: ShapeStyle| {
        c.root
            .draw(&PathElement::new(vec![ipt(p), ipt(q)], style))
            .map_err(drawing)
    };
    for (u, _) in &f.x.major {
        line((f.px(*u), a.y0), (f.px(*u), a.y1), grid)?;
    }
    for (v, _) in &f.y.major {
        line((a.x0, f.py(*v)), (a.x1, f.py(*v)), grid)?;
    }
    for (u, t) in &f.x.major {
        let px = f.px(*u);
        line((px, a.y1), (px, a.y1 - 7.0 * k), axis)?;
        // Far enough below the axis that the first label clears the
        // lowest y tick label, centred on the corner.
        draw_text(
            c,
            t,
            (px, a.y1 + 8.0 * k),
            fonts.tick,
            BLACK,
            Pos::new(HPos::Center, VPos::Top),
        )?;
    }
    for u in &f.x.minor {
        let px = f.px(*u);
        line((px, a.y1), (px, a.y1 - 4.0 * k), axis)?;
    }
    for (v, t) in &f.y.major {
        let py = f.py(*v);
        line((a.x0, py), (a.x0 + 7.0 * k, py), axis)?;
        draw_text(
            c,
            t,
            (a.x0 - 6.0 * k, py),
            fonts.tick,
            BLACK,
            Pos::new(HPos::Right, VPos::Center),
        )?;
    }
    for v in &f.y.minor {
        let py = f.py(*v);
        line((a.x0, py), (a.x0 + 4.0 * k, py), axis)?;
    }
    outline(c, &a, axis)?;

    let (w, _) = c.root.dim_in_pixel();
    let (_, tick_h) = text_size("10⁰", fonts.tick);
    c.role.set(TextRole::AxisLabel);
    draw_text(
        c,
        &fig.x.label,
        ((a.x0 + a.x1) / 2.0, a.y1 + 8.0 * k + tick_h + 8.0 * k),
        fonts.label,
        BLACK,
        Pos::new(HPos::Center, VPos::Top),
    )?;
    let y_label_x = a.x0 - 6.0 * k - ytick_w - 12.0 * k - text_size("Hg", fonts.label).1;
    place_text(
        c,
        &fig.y.label,
        (y_label_x.max(2.0 * k), (a.y0 + a.y1) / 2.0),
        fonts.label,
        BLACK,
        Pos::new(HPos::Center, VPos::Top),
        true,
    )?;
    if !options.title {
        return Ok(());
    }
    c.role.set(TextRole::Title);
    draw_text(
        c,
        &fig.title,
        (f64::from(w) / 2.0, 12.0 * k),
        fonts.title,
        BLACK,
        Pos::new(HPos::Center, VPos::Top),
    )
}

/// Points along every series as drawn (its markers, and its lines sampled
/// every few pixels), inside the plot area: what a legend must not cover.
fn data_samples(fig: &Figure, f: &Frame) -> Vec<(f64, f64)> {
    let step = (f.area.x1 - f.area.x0) / 200.0;
    let mut out = Vec::new();
    for s in &fig.series {
        let pts: Vec<Option<(f64, f64)>> = s.points.iter().map(|p| f.pixel(*p)).collect();
        if s.style.marker.is_some() {
            out.extend(pts.iter().flatten().copied());
        }
        if s.style.line == Line::None {
            continue;
        }
        for pair in pts.windows(2) {
            let (Some(p), Some(q)) = (pair[0], pair[1]) else {
                continue;
            };
            let Some((a, b)) = clip(p, q, &f.area) else {
                continue;
            };
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            let n = (len / step).ceil().max(1.0) as usize;
            for i in 0..=n {
                let t = i as f64 / n as f64;
                out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
    }
    out.retain(|&(x, y)| x >= f.area.x0 && x <= f.area.x1 && y >= f.area.y0 && y <= f.area.y1);
    out
}

/// The outline of `r` as a closed path: plotters' SVG rectangles ignore
/// the stroke width.
fn outline<DB: DrawingBackend>(
    c: &Canvas<DB>,
    r: &Rect,
    style: ShapeStyle,
) -> Result<(), FigureError> {
    let corners = [
        (r.x0, r.y0),
        (r.x1, r.y0),
        (r.x1, r.y1),
        (r.x0, r.y1),
        (r.x0, r.y0),
    ];
    c.root
        .draw(&PathElement::new(corners.map(ipt).to_vec(), style))
        .map_err(drawing)
}

/// Liang–Barsky: the part of segment p–q inside `r`.
fn clip(p: (f64, f64), q: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pp, qq) in [
        (-dx, p.0 - r.x0),
        (dx, r.x1 - p.0),
        (-dy, p.1 - r.y0),
        (dy, r.y1 - p.1),
    ] {
        if pp == 0.0 {
            if qq < 0.0 {
                return None;
            }
        } else {
            let t = qq / pp;
            if pp < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
    ))
}

/// Dash and gap lengths of a line style, in logical units.
fn dash_pattern(line: Line) -> Option<(f64, f64)> {
    match line {
        Line::Dashed => Some((9.0, 5.0)),
        Line::Dotted => Some((2.0, 4.0)),
        Line::Solid | Line::None => None,
    }
}

fn draw_polyline<DB: DrawingBackend>(
    c: &Canvas<DB>,
    pts: &[Option<(f64, f64)>],
    style: &Style,
    area: &Rect,
    k: f64,
) -> Result<(), FigureError> {
    let width = if style.line == Line::Dotted { 2.2 } else { 2.0 };
    let stroke = rgb(style.color).stroke_width((width * k).round() as u32);
    // Visible pieces: runs of clipped segments that join up.
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for pair in pts.windows(2) {
        match (pair[0], pair[1]) {
            (Some(p), Some(q)) => match clip(p, q, area) {
                Some((a, b)) => {
                    if current
                        .last()
                        .is_none_or(|l| (l.0 - a.0).abs() > 1e-6 || (l.1 - a.1).abs() > 1e-6)
                    {
                        if current.len() > 1 {
                            runs.push(std::mem::take(&mut current));
                        }
                        current.clear();
                        current.push(a);
                    }
                    current.push(b);
                }
                None => {
                    if current.len() > 1 {
                        runs.push(std::mem::take(&mut current));
                    }
                    current.clear();
                }
            },
            _ => {
                if current.len() > 1 {
                    runs.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        runs.push(current);
    }
    for run in runs {
        match dash_pattern(style.line) {
            None => c
                .root
                .draw(&PathElement::new(
                    run.iter().map(|p| ipt(*p)).collect::<Vec<_>>(),
                    stroke,
                ))
                .map_err(drawing)?,
            Some((on, off)) => {
                for dash in dashes(&run, on * k, off * k) {
                    c.root
                        .draw(&PathElement::new(
                            dash.iter().map(|p| ipt(*p)).collect::<Vec<_>>(),
                            stroke,
                        ))
                        .map_err(drawing)?;
                }
            }
        }
    }
    Ok(())
}

/// Cuts a polyline into dashes of length `on` separated by gaps `off`,
/// continuing the pattern across vertices.
fn dashes(run: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut dash: Vec<(f64, f64)> = Vec::new();
    let (mut drawing, mut left) = (true, on);
    for seg in run.windows(2) {
        let (p, q) = (seg[0], seg[1]);
        let len = ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt();
        let mut t = 0.0;
        if drawing && dash.is_empty() {
            dash.push(p);
        }
        while len - t > left {
            t += left;
            let at = (p.0 + (q.0 - p.0) * t / len, p.1 + (q.1 - p.1) * t / len);
            if drawing {
                dash.push(at);
                out.push(std::mem::take(&mut dash));
                left = off;
            } else {
                dash.push(at);
                left = on;
            }
            drawing = !drawing;
        }
        left -= len - t;
        if drawing {
            dash.push(q);
        }
    }
    if dash.len() > 1 {
        out.push(dash);
    }
    out
}

fn draw_marker<DB: DrawingBackend>(
    c: &Canvas<DB>,
    (x, y): (f64, f64),
    m: Marker,
    color: RGBColor,
    k: f64,
) -> Result<(), FigureError> {
    let r = 4.5 * k;
    let stroke = color.stroke_width((1.6 * k).round() as u32);
    let fill = if m.filled {
        color.filled()
    } else {
        WHITE.filled()
    };
    let polygon = |pts: Vec<(f64, f64)>| -> Result<(), FigureError> {
        let pts: Vec<(i32, i32)> = pts.into_iter().map(ipt).collect();
        c.root
            .draw(&Polygon::new(pts.clone(), fill))
            .map_err(drawing)?;
        let mut closed = pts;
        closed.push(closed[0]);
        c.root
            .draw(&PathElement::new(closed, stroke))
            .map_err(drawing)
    };
    match m.shape {
        Shape::Circle => {
            c.root
                .draw(&Circle::new(ipt((x, y)), r.round() as i32, fill))
                .map_err(drawing)?;
            c.root
                .draw(&Circle::new(ipt((x, y)), r.round() as i32, stroke))
                .map_err(drawing)
        }
        Shape::Square => {
            let s = r * 0.9;
            polygon(vec![
                (x - s, y - s),
                (x + s, y - s),
                (x + s, y + s),
                (x - s, y + s),
            ])
        }
        Shape::Triangle => polygon(vec![
            (x, y - r * 1.15),
            (x + r, y + r * 0.7),
            (x - r, y + r * 0.7),
        ]),
        Shape::Diamond => polygon(vec![
            (x, y - r * 1.2),
            (x + r, y),
            (x, y + r * 1.2),
            (x - r, y),
        ]),
        Shape::Cross => {
            let s = r * 0.9;
            let thick = color.stroke_width((2.2 * k).round() as u32);
            c.root
                .draw(&PathElement::new(
                    vec![ipt((x - s, y - s)), ipt((x + s, y + s))],
                    thick,
                ))
                .map_err(drawing)?;
            c.root
                .draw(&PathElement::new(
                    vec![ipt((x - s, y + s)), ipt((x + s, y - s))],
                    thick,
                ))
                .map_err(drawing)
        }
    }
}

/// Draws the legend and returns its box (for label placement).
/// The legend's rows: the labelled series.
fn legend_entries(fig: &Figure) -> Vec<&super::figure::Series> {
    fig.series.iter().filter(|s| !s.label.is_empty()).collect()
}

/// Width and height of the legend box in `columns` columns (filled one
/// after the other), if there is a legend.
fn legend_size(fig: &Figure, fonts: &Fonts, k: f64, columns: usize) -> Option<(f64, f64)> {
    let entries = legend_entries(fig);
    if entries.is_empty() {
        return None;
    }
    let (column_w, row_h, pad) = legend_metrics(&entries, fonts, k);
    let rows = entries.len().div_ceil(columns);
    Some((
        pad + column_w * columns as f64 + pad,
        pad + row_h * rows as f64 + pad - 6.0 * k,
    ))
}

/// A legend column's width, a row's height and the box padding.
fn legend_metrics(entries: &[&super::figure::Series], fonts: &Fonts, k: f64) -> (f64, f64, f64) {
    let (sample, pad) = (34.0 * k, 8.0 * k);
    let (_, row_h) = text_size("Hg", fonts.small);
    let mut text_w: f64 = 0.0;
    for s in entries {
        text_w = text_w.max(text_size(&s.label, fonts.small).0);
    }
    (sample + 8.0 * k + text_w + 12.0 * k, row_h + 6.0 * k, pad)
}

/// Draws the legend in box `b` and returns the box (for label placement).
fn draw_legend<DB: DrawingBackend>(
    c: &Canvas<DB>,
    fig: &Figure,
    fonts: &Fonts,
    k: f64,
    b: Rect,
    columns: usize,
) -> Result<Rect, FigureError> {
    let entries = legend_entries(fig);
    let (column_w, row_h, pad) = legend_metrics(&entries, fonts, k);
    let sample = 34.0 * k;
    let rows = entries.len().div_ceil(columns.max(1));
    c.root
        .draw(&Rectangle::new(
            [ipt((b.x0, b.y0)), ipt((b.x1, b.y1))],
            WHITE.mix(0.92).filled(),
        ))
        .map_err(drawing)?;
    outline(
        c,
        &b,
        RGBColor(170, 170, 170).stroke_width(k.round() as u32),
    )?;
    for (i, s) in entries.iter().enumerate() {
        let (column, row) = (i / rows, i % rows);
        let cy = b.y0 + pad + row_h * row as f64 + (row_h - 6.0 * k) / 2.0;
        let sx0 = b.x0 + pad + column_w * column as f64;
        let sx1 = sx0 + sample;
        if s.style.line != Line::None {
            let pts = [Some((sx0, cy)), Some((sx1, cy))];
            draw_polyline(c, &pts, &s.style, &b, k)?;
        }
        if let Some(m) = s.style.marker {
            draw_marker(c, ((sx0 + sx1) / 2.0, cy), m, rgb(s.style.color), k)?;
        }
        draw_text(
            c,
            &s.label,
            (sx1 + 8.0 * k, cy),
            fonts.small,
            BLACK,
            Pos::new(HPos::Left, VPos::Center),
        )?;
    }
    Ok(b)
}

/// The legend's box: in the figure's corner if that covers no data,
/// otherwise in the corner (then the edge middle) that covers the fewest
/// data samples, within `margin` of the box.
fn legend_box(
    preferred: Corner,
    a: &Rect,
    (bw, bh): (f64, f64),
    inset: f64,
    data: &[(f64, f64)],
    margin: f64,
) -> Rect {
    let at = |corner: Corner| {
        let (x0, y0) = match corner {
            Corner::UpperLeft => (a.x0 + inset, a.y0 + inset),
            Corner::UpperCenter => ((a.x0 + a.x1 - bw) / 2.0, a.y0 + inset),
            Corner::UpperRight => (a.x1 - inset - bw, a.y0 + inset),
            Corner::LowerLeft => (a.x0 + inset, a.y1 - inset - bh),
            Corner::LowerCenter => ((a.x0 + a.x1 - bw) / 2.0, a.y1 - inset - bh),
            Corner::LowerRight => (a.x1 - inset - bw, a.y1 - inset - bh),
        };
        Rect {
            x0,
            y0,
            x1: x0 + bw,
            y1: y0 + bh,
        }
    };
    let covered = |b: &Rect| covered(b, data, margin);
    let order = [
        preferred,
        Corner::UpperLeft,
        Corner::UpperRight,
        Corner::LowerRight,
        Corner::LowerLeft,
        Corner::UpperCenter,
        Corner::LowerCenter,
    ];
    let mut best = at(preferred);
    let mut best_covered = covered(&best);
    for corner in order {
        if best_covered == 0 {
            break;
        }
        let b = at(corner);
        let n = covered(&b);
        if n < best_covered {
            best = b;
            best_covered = n;
        }
    }
    best
}

/// What drawing a figure decided, for tests: how many data samples lie
/// under the legend (0 when it is off the data).
#[derive(Clone, Copy)]
struct Drawn {
    /// Data samples within a few pixels of the legend box.
    #[cfg_attr(not(test), allow(dead_code))]
    legend_covers: usize,
    /// The plot area.
    plot: Rect,
}

/// Lays `figure` out (drawing it into an SVG that is thrown away).
#[cfg(test)]
fn layout(figure: &Figure, options: Options) -> Result<Drawn, FigureError> {
    let mut out = String::new();
    let root = SVGBackend::with_string(&mut out, (WIDTH, HEIGHT)).into_drawing_area();
    let canvas = Canvas::new(&root, None);
    draw(&canvas, figure, 1.0, options)
}

fn draw_annotations<DB: DrawingBackend>(
    c: &Canvas<DB>,
    fig: &Figure,
    f: &Frame,
    fonts: &Fonts,
    k: f64,
    // Markers and the legend box, which point labels must not cover.
    mut taken: Vec<Rect>,
) -> Result<(), FigureError> {
    let ink = RGBColor(60, 60, 60);
    for a in &fig.annotations {
        match a {
            Annotation::Text { at, text, align } => {
                let Some(p) = f.pixel(*at) else { continue };
                let h = match align {
                    Align::Left => HPos::Left,
                    Align::Center => HPos::Center,
                    Align::Right => HPos::Right,
                };
                draw_text(c, text, p, fonts.small, ink, Pos::new(h, VPos::Center))?;
            }
            Annotation::PointLabel { at, text } => {
                let Some((px, py)) = f.pixel(*at) else {
                    continue;
                };
                let (tw, th) = text_size(text, fonts.small);
                let gap = 7.0 * k;
                // Right, left, above, below, then the diagonals, then a
                // row further out.
                let candidates = [
                    (px + gap, py - th / 2.0),
                    (px - gap - tw, py - th / 2.0),
                    (px - tw / 2.0, py - gap - th),
                    (px - tw / 2.0, py + gap),
                    (px + gap, py - gap - th),
                    (px + gap, py + gap),
                    (px - gap - tw, py - gap - th),
                    (px - gap - tw, py + gap),
                    // Where points crowd, a row further up or down.
                    (px - tw / 2.0, py - gap - 2.0 * th),
                    (px - tw / 2.0, py + gap + th),
                    (px + gap, py - gap - 2.0 * th),
                    (px - gap - tw, py - gap - 2.0 * th),
                ];
                let boxes: Vec<Rect> = candidates
                    .iter()
                    .map(|&(x0, y0)| Rect {
                        x0,
                        y0,
                        x1: x0 + tw,
                        y1: y0 + th,
                    })
                    .collect();
                let chosen = boxes
                    .iter()
                    .find(|b| b.inside(&f.area) && !taken.iter().any(|t| t.overlaps(b)))
                    .or_else(|| boxes.iter().find(|b| b.inside(&f.area)))
                    .unwrap_or(&boxes[0]);
                // A light backing keeps the label legible where a curve or
                // a reference line runs through it (markers are avoided).
                let pad = 1.5 * k;
                c.root
                    .draw(&Rectangle::new(
                        [
                            ipt((chosen.x0 - pad, chosen.y0)),
                            ipt((chosen.x1 + pad, chosen.y1)),
                        ],
                        WHITE.mix(0.85).filled(),
                    ))
                    .map_err(drawing)?;
                draw_text(
                    c,
                    text,
                    (chosen.x0, (chosen.y0 + chosen.y1) / 2.0),
                    fonts.small,
                    ink,
                    Pos::new(HPos::Left, VPos::Center),
                )?;
                taken.push(*chosen);
            }
            Annotation::Slope {
                from,
                to_x,
                slope,
                label,
            } => {
                let (Some(u0), Some(v0), Some(u1)) =
                    (f.x.to_plot(from.0), f.y.to_plot(from.1), f.x.to_plot(*to_x))
                else {
                    continue;
                };
                let v1 = v0 + slope * (u1 - u0);
                let p0 = (f.px(u0), f.py(v0));
                let p1 = (f.px(u1), f.py(v0));
                let p2 = (f.px(u1), f.py(v1));
                let style = ink.stroke_width((1.4 * k).round() as u32);
                c.root
                    .draw(&PathElement::new(
                        vec![ipt(p0), ipt(p1), ipt(p2), ipt(p0)],
                        style,
                    ))
                    .map_err(drawing)?;
                let right = u1 >= u0;
                let (x, h) = if right {
                    (p1.0 + 5.0 * k, HPos::Left)
                } else {
                    (p1.0 - 5.0 * k, HPos::Right)
                };
                draw_text(
                    c,
                    label,
                    (x, (p1.1 + p2.1) / 2.0),
                    fonts.small,
                    ink,
                    Pos::new(h, VPos::Center),
                )?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside_part() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        let (a, b) = clip((-5.0, 5.0), (5.0, 5.0), &r).unwrap();
        assert_eq!((a, b), ((0.0, 5.0), (5.0, 5.0)));
        assert!(clip((-5.0, -5.0), (-1.0, 20.0), &r).is_none());
    }

    #[test]
    fn legends_are_placed_off_the_data() {
        use crate::figures as f;
        use crate::physics::{fluid, Scheme};
        let known = |n: &str| fluid(n).expect("a built-in fluid");
        let scheme = Scheme::default();
        let four = [
            known("water"),
            known("glycerol"),
            known("mercury"),
            known("liquid-steel"),
        ];
        let base = scheme.params(known("glycerol"), 1e-2).expect("valid");
        let figures = [
            (
                "universal",
                f::universal_curve(&four, &scheme, (1e-9, 1e-1)),
            ),
            (
                "spacing",
                f::dt_against_spacing(&four, &scheme, (1e-9, 1e-1)),
            ),
            (
                "viscosity",
                f::dt_against_viscosity(known("water"), &scheme, 1e-4, (1e-6, 1e3)),
            ),
            (
                "extremes",
                f::binary64_extremes(&f::binary64_sweep(&base, 1e-300, 1e300, 121)),
            ),
            (
                "published",
                f::published_comparison(
                    &[known("water"), known("glycerol")],
                    &scheme,
                    (1e-6, 1e-2),
                ),
            ),
        ];
        for (name, c) in figures {
            for title in [true, false] {
                let drawn = layout(&c.figure, Options { title }).expect("renders");
                assert_eq!(
                    drawn.legend_covers, 0,
                    "{name} (title {title}): the legend covers data"
                );
            }
        }
    }

    #[test]
    fn dashes_cover_the_pattern() {
        let d = dashes(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], 3.0, 2.0);
        // 20 units: dashes at 0–3, 5–8, 10–13, 15–18 (the third turns the corner).
        assert_eq!(d.len(), 4);
        assert_eq!(d[2], vec![(10.0, 0.0), (10.0, 3.0)]);
    }
}
