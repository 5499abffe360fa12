//! Drawing a [`Figure`] with plotters, to SVG text or to PNG bytes.
//!
//! The layout is done here in pixel space rather than with plotters' chart
//! builder: margins are measured from the actual tick and label texts, log
//! axes get decade labels 10ⁿ, lines are clipped to the plot area and
//! dashed here, so SVG and PNG come out the same and nothing depends on a
//! heuristic that was tuned for other data. Sizes are given for a logical
//! canvas of 800 × 500 and multiplied by the output's scale: SVG at 1×,
//! PNG at 2× (1600 × 1000 pixels, 192 dpi recorded in the file).

use super::figure::{Align, Annotation, Corner, Figure, Line, Marker, Rgb, Shape, Style};
use super::font::{available, measure, rasterise, HAnchor, TextJob, VAnchor, FAMILY};
use super::ticks::AxisMap;
use super::FigureError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::cell::RefCell;

/// Width of the logical canvas.
const WIDTH: u32 = 800;
/// Height of the logical canvas.
const HEIGHT: u32 = 500;
/// Scale of PNG output: pixels per logical unit.
const PNG_SCALE: u32 = 2;

/// Renders `figure` as a standalone SVG document (800 × 500).
pub fn render_svg(figure: &Figure) -> Result<String, FigureError> {
    if !available() {
        return Err(FigureError::Font);
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH, HEIGHT)).into_drawing_area();
        let canvas = Canvas {
            root: &root,
            deferred: None,
        };
        draw(&canvas, figure, 1.0)?;
        root.present().map_err(drawing)?;
    }
    Ok(out)
}

/// Renders `figure` as a PNG image of 1600 × 1000 pixels, encoded in memory.
pub fn render_png(figure: &Figure) -> Result<Vec<u8>, FigureError> {
    if !available() {
        return Err(FigureError::Font);
    }
    let (w, h) = (WIDTH * PNG_SCALE, HEIGHT * PNG_SCALE);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    let texts = RefCell::new(Vec::new());
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        let canvas = Canvas {
            root: &root,
            deferred: Some(&texts),
        };
        draw(&canvas, figure, f64::from(PNG_SCALE))?;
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

fn draw<DB: DrawingBackend>(c: &Canvas<DB>, fig: &Figure, k: f64) -> Result<(), FigureError> {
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
    let area = Rect {
        x0: 12.0 * k + label_h + 12.0 * k + ytick_w + 8.0 * k,
        y0: 12.0 * k + title_h + 16.0 * k,
        x1: w - 28.0 * k,
        y1: h - (10.0 * k + tick_h + 10.0 * k + label_h + 12.0 * k),
    };
    let frame = Frame { x, y, area };

    draw_axes(c, &frame, fig, &fonts, k, ytick_w)?;
    let mut obstacles = Vec::new();
    for s in &fig.series {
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
    let legend = draw_legend(c, fig, &frame, &fonts, k)?;
    obstacles.extend(legend);
    draw_annotations(c, fig, &frame, &fonts, k, obstacles)?;
    Ok(())
}

fn draw_axes<DB: DrawingBackend>(
    c: &Canvas<DB>,
    f: &Frame,
    fig: &Figure,
    fonts: &Fonts,
    k: f64,
    ytick_w: f64,
) -> Result<(), FigureError> {
    let a = f.area;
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
        draw_text(
            c,
            t,
            (px, a.y1 + 6.0 * k),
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
    c.root
        .draw(&Rectangle::new(
            [ipt((a.x0, a.y0)), ipt((a.x1, a.y1))],
            axis,
        ))
        .map_err(drawing)?;

    let (w, _) = c.root.dim_in_pixel();
    let (_, tick_h) = text_size("10⁰", fonts.tick);
    draw_text(
        c,
        &fig.x.label,
        ((a.x0 + a.x1) / 2.0, a.y1 + 6.0 * k + tick_h + 10.0 * k),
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
    draw_text(
        c,
        &fig.title,
        (f64::from(w) / 2.0, 12.0 * k),
        fonts.title,
        BLACK,
        Pos::new(HPos::Center, VPos::Top),
    )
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
fn draw_legend<DB: DrawingBackend>(
    c: &Canvas<DB>,
    fig: &Figure,
    f: &Frame,
    fonts: &Fonts,
    k: f64,
) -> Result<Option<Rect>, FigureError> {
    let entries: Vec<_> = fig.series.iter().filter(|s| !s.label.is_empty()).collect();
    if entries.is_empty() {
        return Ok(None);
    }
    let sample = 34.0 * k;
    let pad = 8.0 * k;
    let (_, row_h) = text_size("Hg", fonts.small);
    let row_h = row_h + 6.0 * k;
    let mut text_w: f64 = 0.0;
    for s in &entries {
        text_w = text_w.max(text_size(&s.label, fonts.small).0);
    }
    let bw = pad + sample + 8.0 * k + text_w + pad;
    let bh = pad + row_h * entries.len() as f64 + pad - 6.0 * k;
    let inset = 10.0 * k;
    let a = f.area;
    let (x0, y0) = match fig.legend {
        Corner::UpperLeft => (a.x0 + inset, a.y0 + inset),
        Corner::UpperCenter => ((a.x0 + a.x1 - bw) / 2.0, a.y0 + inset),
        Corner::UpperRight => (a.x1 - inset - bw, a.y0 + inset),
        Corner::LowerLeft => (a.x0 + inset, a.y1 - inset - bh),
        Corner::LowerCenter => ((a.x0 + a.x1 - bw) / 2.0, a.y1 - inset - bh),
        Corner::LowerRight => (a.x1 - inset - bw, a.y1 - inset - bh),
    };
    let b = Rect {
        x0,
        y0,
        x1: x0 + bw,
        y1: y0 + bh,
    };
    c.root
        .draw(&Rectangle::new(
            [ipt((b.x0, b.y0)), ipt((b.x1, b.y1))],
            WHITE.mix(0.92).filled(),
        ))
        .map_err(drawing)?;
    c.root
        .draw(&Rectangle::new(
            [ipt((b.x0, b.y0)), ipt((b.x1, b.y1))],
            RGBColor(170, 170, 170).stroke_width(k.round() as u32),
        ))
        .map_err(drawing)?;
    for (i, s) in entries.iter().enumerate() {
        let cy = b.y0 + pad + row_h * i as f64 + (row_h - 6.0 * k) / 2.0;
        let (sx0, sx1) = (b.x0 + pad, b.x0 + pad + sample);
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
    Ok(Some(b))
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
                // Right, left, above, below, then the diagonals.
                let candidates = [
                    (px + gap, py - th / 2.0),
                    (px - gap - tw, py - th / 2.0),
                    (px - tw / 2.0, py - gap - th),
                    (px - tw / 2.0, py + gap),
                    (px + gap, py - gap - th),
                    (px + gap, py + gap),
                    (px - gap - tw, py - gap - th),
                    (px - gap - tw, py + gap),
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
    fn dashes_cover_the_pattern() {
        let d = dashes(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)], 3.0, 2.0);
        // 20 units: dashes at 0–3, 5–8, 10–13, 15–18 (the third turns the corner).
        assert_eq!(d.len(), 4);
        assert_eq!(d[2], vec![(10.0, 0.0), (10.0, 3.0)]);
    }
}
