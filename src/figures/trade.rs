//! The speed/accuracy trade of the arithmetics: time per evaluation
//! against error, both on log axes, from the numbers `dtcheck bench`
//! measures.
//!
//! The errors that decide a choice lie between a tenth of an ulp and a few
//! ulps (0.45 for double-double, 0.5 for a correctly rounded result, 2.7
//! for MPFR at 53 bits, 7 for an interval's midpoint); the rest are either
//! far below binary64's resolution (MPFR at hundreds of bits) or wrong by
//! many orders of magnitude (f32). So the error axis shows only
//! [`TRADE_RANGE`], where those differences are visible, and the others are
//! drawn on its edges with their own markers, named in the legend and in
//! the caption with their values.

use super::eval::short;
use super::figure::{Annotation, Axis, Captioned, Corner, Figure, Shape, Style, GREY, PALETTE};

/// The errors, in ulp, drawn at their own height: those outside are drawn
/// on the nearer edge.
pub const TRADE_RANGE: (f64, f64) = (0.05, 20.0);

/// One arithmetic's measurement, as `dtcheck bench` reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct TradePoint {
    /// The arithmetic's name, e.g. `f64`, `mpfr:128`.
    pub arith: String,
    /// Median time per evaluation, in ns.
    pub ns_per_eval: f64,
    /// The fastest and slowest of the repeated timings, in ns, if it was
    /// timed more than once.
    pub ns_spread: Option<(f64, f64)>,
    /// Largest error over the sample, in binary64 ulps of the exact bound.
    pub max_ulp: f64,
    /// Mean error over the sample, in binary64 ulps.
    pub mean_ulp: f64,
}

/// Where an error is drawn on the axis, and whether it is off the scale.
#[derive(Clone, Copy, PartialEq)]
enum Placed {
    Below,
    On(f64),
    Above,
}

fn place(e: f64) -> Placed {
    let (lo, hi) = TRADE_RANGE;
    if e < lo {
        Placed::Below
    } else if e > hi {
        Placed::Above
    } else {
        Placed::On(e)
    }
}

fn height(p: Placed) -> f64 {
    match p {
        Placed::Below => TRADE_RANGE.0,
        Placed::On(e) => e,
        Placed::Above => TRADE_RANGE.1,
    }
}

/// ns per evaluation (x) against the maximum and mean error in ulp (y),
/// with the spread of each arithmetic's repeated timings drawn as a
/// horizontal bar through its largest error.
///
/// Errors outside [`TRADE_RANGE`], 0 included, are drawn on the nearer
/// edge with their own markers. Non-finite errors or times are left out
/// and named in the caption. `sample_size` is the number of points the
/// measurement used, for the caption.
pub fn speed_accuracy(points: &[TradePoint], sample_size: Option<usize>) -> Captioned {
    let (lo, hi) = TRADE_RANGE;
    let mut fig = Figure::new(
        "Speed against accuracy of the arithmetics",
        Axis::log("time per evaluation (ns)"),
        // A little room beyond the range, so edge markers stay inside.
        Axis::log("error (binary64 ulp of the exact Δt)").with_range(lo / 1.6, hi * 1.6),
    );
    let finite = |p: &&TradePoint| {
        p.ns_per_eval.is_finite()
            && p.ns_per_eval > 0.0
            && p.max_ulp.is_finite()
            && p.mean_ulp.is_finite()
    };
    let drawn: Vec<&TradePoint> = points.iter().filter(finite).collect();
    // Each arithmetic's timing spread, and a dotted stem from its mean to
    // its largest error.
    for p in &drawn {
        let y = height(place(p.max_ulp));
        if let Some((fast, slow)) = p.ns_spread.filter(|(a, b)| a.is_finite() && b >= a) {
            fig.push("", vec![(fast, y), (slow, y)], Style::solid(GREY));
        }
        fig.push(
            "",
            vec![
                (p.ns_per_eval, height(place(p.mean_ulp))),
                (p.ns_per_eval, y),
            ],
            Style::dotted(GREY),
        );
    }
    let (ns_lo, ns_hi) = drawn.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
        let (fast, slow) = p.ns_spread.unwrap_or((p.ns_per_eval, p.ns_per_eval));
        (
            l.min(fast.min(p.ns_per_eval)),
            h.max(slow.max(p.ns_per_eval)),
        )
    });
    if ns_lo.is_finite() {
        fig.push(
            "0.5 ulp: correctly rounded",
            vec![(ns_lo / 2.0, 0.5), (ns_hi * 2.0, 0.5)],
            Style::dashed(GREY),
        );
    }
    let on_scale = |e: fn(&TradePoint) -> f64| -> Vec<(f64, f64)> {
        drawn
            .iter()
            .filter_map(|p| match place(e(p)) {
                Placed::On(v) => Some((p.ns_per_eval, v)),
                _ => None,
            })
            .collect()
    };
    fig.push(
        "largest error",
        on_scale(|p| p.max_ulp),
        Style::markers(PALETTE[0], Shape::Circle, true),
    );
    fig.push(
        "mean error",
        on_scale(|p| p.mean_ulp),
        Style::markers(PALETTE[1], Shape::Square, false),
    );
    let off = |side: Placed| -> Vec<(f64, f64)> {
        drawn
            .iter()
            .flat_map(|p| [p.max_ulp, p.mean_ulp].map(|e| (p.ns_per_eval, e)))
            .filter(|&(_, e)| place(e) == side)
            .map(|(ns, _)| (ns, height(side)))
            .collect()
    };
    let (above, below) = (off(Placed::Above), off(Placed::Below));
    if !above.is_empty() {
        fig.push(
            format!("above {hi} ulp, drawn at the top"),
            above,
            Style::markers(PALETTE[2], Shape::Triangle, true),
        );
    }
    if !below.is_empty() {
        fig.push(
            format!("below {lo} ulp or 0, drawn at the bottom"),
            below,
            Style::markers(PALETTE[3], Shape::Diamond, true),
        );
    }
    for p in &drawn {
        fig.annotations.push(Annotation::PointLabel {
            at: (p.ns_per_eval, height(place(p.max_ulp))),
            text: p.arith.clone(),
        });
    }
    fig.legend = Corner::UpperRight;
    let caption = caption(points, &drawn, sample_size);
    Captioned {
        figure: fig,
        caption,
    }
}

fn caption(points: &[TradePoint], drawn: &[&TradePoint], sample_size: Option<usize>) -> String {
    let (lo, hi) = TRADE_RANGE;
    let value = |e: f64| {
        if e == 0.0 {
            "0".to_string()
        } else {
            short(e)
        }
    };
    let listed = |side: Placed| -> Vec<String> {
        drawn
            .iter()
            .filter(|p| place(p.max_ulp) == side || place(p.mean_ulp) == side)
            .map(|p| {
                format!(
                    "{} (largest {}, mean {})",
                    p.arith,
                    value(p.max_ulp),
                    value(p.mean_ulp)
                )
            })
            .collect()
    };
    let (above, below) = (listed(Placed::Above), listed(Placed::Below));
    let left_out: Vec<&str> = points
        .iter()
        .filter(|p| !drawn.iter().any(|d| std::ptr::eq(*d, *p)))
        .map(|p| p.arith.as_str())
        .collect();
    let best = drawn
        .iter()
        .filter(|p| p.max_ulp <= 0.5)
        .min_by(|a, b| a.ns_per_eval.total_cmp(&b.ns_per_eval));
    let timed = drawn.iter().any(|p| p.ns_spread.is_some());
    let mut text = format!(
        "Median time per evaluation of (1.9) against the error in binary64 ulps of the exact \
         bound (MPFR reference), for every arithmetic{}. Filled circles: largest error over the \
         sample; open squares: mean error; the dotted stem joins them.{} The error axis shows \
         {lo} to {hi} ulp, where the arithmetics that compete differ; errors outside are drawn \
         on its edges. The dashed line is 0.5 ulp, the bound of a correctly rounded result{}.",
        sample_size.map_or(String::new(), |n| format!(" on {n} sample points")),
        if timed {
            " The grey bar through each circle spans the fastest to the slowest of its repeated \
             timings (chunks of 512 evaluations), so the median's spread on this machine is visible."
        } else {
            ""
        },
        best.map_or(String::new(), |b| format!(
            "; the fastest arithmetic within it is {} at {} ns",
            b.arith,
            short(b.ns_per_eval)
        )),
    );
    if !above.is_empty() {
        text.push_str(&format!(" Above the axis: {}.", above.join(", ")));
    }
    if !below.is_empty() {
        text.push_str(&format!(
            " Below the axis (0 is an exact result, or an error too small for binary64 to \
             hold): {}.",
            below.join(", ")
        ));
    }
    if !left_out.is_empty() {
        text.push_str(&format!(
            " Not drawn (no finite error or time): {}.",
            left_out.join(", ")
        ));
    }
    text
}
