//! The declarative description of one figure: what is drawn, not how.
//!
//! A [`Figure`] is plain data (title, two axes with units, series, text
//! annotations, legend corner) so that builders stay pure functions from
//! numbers to a description, tests can inspect the numbers, and the one
//! renderer decides every pixel.

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// The Okabe–Ito palette (distinguishable with the common colour-vision
/// deficiencies), without its yellow, and with its orange, sky blue and
/// reddish purple darkened (to ochre, olive and a deeper purple) so that
/// every colour has a contrast of at least 3:1 against the figures' white
/// paper, which they keep in the page's dark mode too (WCAG 2.1's rule for
/// graphics).
pub const PALETTE: [Rgb; 7] = [
    Rgb(0, 114, 178),   // blue
    Rgb(213, 94, 0),    // vermillion
    Rgb(0, 158, 115),   // bluish green
    Rgb(190, 100, 150), // reddish purple
    Rgb(170, 110, 0),   // ochre
    Rgb(136, 136, 0),   // olive
    Rgb(0, 0, 0),       // black
];

/// Dark grey for references and asymptotes.
pub const GREY: Rgb = Rgb(110, 110, 110);

/// How values map onto an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Equal distances for equal differences.
    Linear,
    /// Equal distances for equal ratios (base 10); values ≤ 0 are not drawn.
    Log,
}

/// One axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The label, with its unit, e.g. `H (m)`.
    pub label: String,
    /// Linear or logarithmic.
    pub scale: Scale,
    /// Fixed range; `None` fits the data (whole decades on a log axis).
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A logarithmic axis fitted to the data.
    pub fn log(label: impl Into<String>) -> Axis {
        Axis {
            label: label.into(),
            scale: Scale::Log,
            range: None,
        }
    }

    /// A linear axis fitted to the data.
    pub fn linear(label: impl Into<String>) -> Axis {
        Axis {
            label: label.into(),
            scale: Scale::Linear,
            range: None,
        }
    }

    /// The same axis with a fixed range.
    pub fn with_range(mut self, low: f64, high: f64) -> Axis {
        self.range = Some((low, high));
        self
    }
}

/// The stroke joining a series' points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    /// Continuous.
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dots.
    Dotted,
    /// Points only.
    None,
}

/// The shape drawn at each point of a series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A circle.
    Circle,
    /// A square.
    Square,
    /// A triangle pointing up.
    Triangle,
    /// A diamond.
    Diamond,
    /// An upright cross ×.
    Cross,
}

/// Marker shapes in the order series take them, so that series stay
/// distinguishable without colour.
pub const SHAPES: [Shape; 5] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
    Shape::Cross,
];

/// A marker: a shape, filled or hollow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Marker {
    /// The shape.
    pub shape: Shape,
    /// Filled with the series colour, or outlined on white.
    pub filled: bool,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Colour of line and markers.
    pub color: Rgb,
    /// The line between points.
    pub line: Line,
    /// The marker at each point, if any.
    pub marker: Option<Marker>,
}

impl Style {
    /// A solid line.
    pub fn solid(color: Rgb) -> Style {
        Style {
            color,
            line: Line::Solid,
            marker: None,
        }
    }

    /// A dashed line.
    pub fn dashed(color: Rgb) -> Style {
        Style {
            color,
            line: Line::Dashed,
            marker: None,
        }
    }

    /// A dotted line.
    pub fn dotted(color: Rgb) -> Style {
        Style {
            color,
            line: Line::Dotted,
            marker: None,
        }
    }

    /// Markers only.
    pub fn markers(color: Rgb, shape: Shape, filled: bool) -> Style {
        Style {
            color,
            line: Line::None,
            marker: Some(Marker { shape, filled }),
        }
    }
}

/// A named set of points. Non-finite coordinates, and values ≤ 0 on a log
/// axis, break the line instead of being drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry; an empty label keeps the series out of the legend.
    pub label: String,
    /// The points, in data units.
    pub points: Vec<(f64, f64)>,
    /// How to draw them.
    pub style: Style,
}

/// Horizontal alignment of a text annotation relative to its point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// The text starts at the point.
    Left,
    /// The text is centred on the point.
    Center,
    /// The text ends at the point.
    Right,
}

/// Something drawn on top of the data.
#[derive(Clone, Debug, PartialEq)]
pub enum Annotation {
    /// Text at a data position, vertically centred there.
    Text {
        /// Position in data units.
        at: (f64, f64),
        /// The text.
        text: String,
        /// Horizontal alignment.
        align: Align,
    },
    /// Text naming a data point, placed next to it where it overlaps no
    /// other such label and not the legend.
    PointLabel {
        /// The point, in data units.
        at: (f64, f64),
        /// The text.
        text: String,
    },
    /// A slope triangle: the hypotenuse runs from `from` to `to_x` with
    /// the given slope in plot coordinates (on log-log axes, the exponent
    /// of a power law), with `label` beside the vertical leg.
    Slope {
        /// The start of the hypotenuse and of the horizontal leg.
        from: (f64, f64),
        /// Where the horizontal leg ends.
        to_x: f64,
        /// Rise over run in plot coordinates.
        slope: f64,
        /// E.g. `slope 3/2`.
        label: String,
    },
}

/// Where the legend box sits inside the plot area.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Top left.
    UpperLeft,
    /// Top, centred.
    UpperCenter,
    /// Top right.
    UpperRight,
    /// Bottom left.
    LowerLeft,
    /// Bottom, centred.
    LowerCenter,
    /// Bottom right.
    LowerRight,
}

/// A complete figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The data, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Text and slope markers, drawn over the data.
    pub annotations: Vec<Annotation>,
    /// Corner of the legend.
    pub legend: Corner,
}

impl Figure {
    /// An empty figure with the given title and axes.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Figure {
        Figure {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            annotations: Vec::new(),
            legend: Corner::UpperLeft,
        }
    }

    /// Adds a series.
    pub fn push(&mut self, label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) {
        self.series.push(Series {
            label: label.into(),
            points,
            style,
        });
    }

    /// The series with this legend label, if any.
    pub fn series_named(&self, label: &str) -> Option<&Series> {
        self.series.iter().find(|s| s.label == label)
    }
}

/// A figure together with the caption that explains it.
#[derive(Clone, Debug, PartialEq)]
pub struct Captioned {
    /// The figure.
    pub figure: Figure,
    /// A caption in plain text: what is shown, and every convention a
    /// reader needs (floors, ceilings, constants).
    pub caption: String,
}

/// `n` points from `low` to `high` (both included), equally spaced in
/// log₁₀, `n ≥ 2`.
pub fn log_space(low: f64, high: f64, n: usize) -> Vec<f64> {
    let (a, b) = (low.log10(), high.log10());
    let last = (n.max(2) - 1) as f64;
    (0..n.max(2))
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / last))
        .collect()
}
