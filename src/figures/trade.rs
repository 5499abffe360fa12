//! The speed/accuracy trade of the arithmetics: time per evaluation
//! against error, both on log axes, from the numbers `dtcheck bench`
//! measures.

use super::eval::short;
use super::figure::{
    Annotation, Axis, Captioned, Corner, Figure, Line, Shape, Style, GREY, PALETTE,
};
use super::ticks::power_of_ten;

/// Errors below 10^TRADE_FLOOR_EXP ulp are drawn at that floor.
const TRADE_FLOOR_EXP: i64 = -30;

/// The lowest floor of the trade figure, in ulp: 10⁻³⁰.
pub const TRADE_FLOOR: f64 = 1e-30;

/// One arithmetic's measurement, as `dtcheck bench` reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct TradePoint {
    /// The arithmetic's name, e.g. `f64`, `mpfr:128`.
    pub arith: String,
    /// Median time per evaluation, in ns.
    pub ns_per_eval: f64,
    /// Largest error over the sample, in binary64 ulps of the exact bound.
    pub max_ulp: f64,
    /// Mean error over the sample, in binary64 ulps.
    pub mean_ulp: f64,
}

/// ns per evaluation (x) against the maximum and mean error in ulp (y).
///
/// An error of 0 ulp cannot be shown on a log axis, and errors far below
/// binary64's resolution (MPFR at hundreds of bits and more, down to an
/// error too small for binary64 to hold, which reads 0) would stretch the
/// axis over hundreds of decades and crowd everything that matters. So
/// every error below [`TRADE_FLOOR`] ulp, 0 included, is drawn at that
/// floor with its own marker, and the legend and caption say so; a floor
/// two decades under the smallest error is used when that is higher.
/// Non-finite errors or times are left out and named in the caption.
/// `sample_size` is the number of points the measurement used, for the
/// caption.
pub fn speed_accuracy(points: &[TradePoint], sample_size: Option<usize>) -> Captioned {
    let positive = points
        .iter()
        .flat_map(|p| [p.max_ulp, p.mean_ulp])
        .filter(|e| e.is_finite() && *e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let floor_exp = if positive.is_finite() {
        (positive.log10().floor() as i64 - 2).max(TRADE_FLOOR_EXP)
    } else {
        -3
    };
    // Parsed rather than powi'd: the nearest binary64 to 10ⁿ exactly.
    let floor: f64 = format!("1e{floor_exp}").parse().expect("a valid literal");
    let mut fig = Figure::new(
        "Speed against accuracy of the arithmetics",
        Axis::log("time per evaluation (ns)"),
        Axis::log("error (binary64 ulp of the exact Δt)"),
    );
    let finite = |p: &&TradePoint| p.ns_per_eval.is_finite() && p.ns_per_eval > 0.0;
    let at_floor = |e: f64| e.max(floor);
    let max: Vec<(f64, f64)> = points
        .iter()
        .filter(finite)
        .filter(|p| p.max_ulp.is_finite() && p.max_ulp >= floor)
        .map(|p| (p.ns_per_eval, p.max_ulp))
        .collect();
    let mean: Vec<(f64, f64)> = points
        .iter()
        .filter(finite)
        .filter(|p| p.mean_ulp.is_finite() && p.mean_ulp >= floor)
        .map(|p| (p.ns_per_eval, p.mean_ulp))
        .collect();
    let zero: Vec<(f64, f64)> = points
        .iter()
        .filter(finite)
        .filter(|p| p.max_ulp < floor)
        .map(|p| (p.ns_per_eval, floor))
        .collect();
    let any_zero = !zero.is_empty();
    // A thin stem from mean to max makes each arithmetic's spread visible.
    for p in points.iter().filter(finite) {
        let (lo, hi) = (p.mean_ulp, p.max_ulp);
        if lo.is_finite() && hi.is_finite() {
            fig.push(
                "",
                vec![(p.ns_per_eval, at_floor(lo)), (p.ns_per_eval, at_floor(hi))],
                Style {
                    color: GREY,
                    line: Line::Dotted,
                    marker: None,
                },
            );
        }
    }
    let (ns_lo, ns_hi) = points
        .iter()
        .filter(finite)
        .fold((f64::INFINITY, 0.0f64), |(l, h), p| {
            (l.min(p.ns_per_eval), h.max(p.ns_per_eval))
        });
    if ns_lo.is_finite() {
        fig.push(
            "0.5 ulp: correctly rounded",
            vec![(ns_lo / 3.0, 0.5), (ns_hi * 3.0, 0.5)],
            Style::dashed(GREY),
        );
    }
    fig.push(
        "max error",
        max,
        Style::markers(PALETTE[0], Shape::Circle, true),
    );
    fig.push(
        "mean error",
        mean,
        Style::markers(PALETTE[1], Shape::Square, false),
    );
    if any_zero {
        fig.push(
            format!("below {0} ulp or 0, drawn at {0}", power_of_ten(floor_exp)),
            zero,
            Style::markers(PALETTE[2], Shape::Triangle, true),
        );
    }
    for p in points.iter().filter(finite) {
        if p.max_ulp.is_finite() {
            fig.annotations.push(Annotation::PointLabel {
                at: (p.ns_per_eval, at_floor(p.max_ulp)),
                text: p.arith.clone(),
            });
        }
    }
    fig.legend = Corner::LowerLeft;
    let left_out: Vec<&str> = points
        .iter()
        .filter(|p| !finite(p) || !p.max_ulp.is_finite())
        .map(|p| p.arith.as_str())
        .collect();
    let best = points
        .iter()
        .filter(|p| p.max_ulp <= 0.5 && finite(p))
        .min_by(|a, b| a.ns_per_eval.total_cmp(&b.ns_per_eval));
    let caption = format!(
        "Median time per evaluation of (1.9) against the error in binary64 ulps of the exact \
         bound (MPFR reference), for every arithmetic{}. Filled circles: largest error over \
         the sample; open squares: mean error; the dotted stem joins them. Errors below {} ulp, \
         including 0 ulp (an exact result, or an error too small for binary64 to hold, as \
         for MPFR at thousands of bits), are drawn at that floor{}. The dashed line is 0.5 ulp, the bound of a \
         correctly rounded result{}.{}",
        sample_size.map_or(String::new(), |n| format!(" on {n} sample points")),
        short(floor),
        if !any_zero {
            " (none here)"
        } else {
            " with triangles"
        },
        best.map_or(String::new(), |b| format!(
            "; the fastest arithmetic within it is {} at {} ns",
            b.arith,
            short(b.ns_per_eval)
        )),
        if left_out.is_empty() {
            String::new()
        } else {
            format!(
                " Not drawn (no finite error or time): {}.",
                left_out.join(", ")
            )
        },
    );
    Captioned {
        figure: fig,
        caption,
    }
}
