//! The error of the naive and the stable binary64 evaluations across the
//! whole exponent range, against a 2048-bit MPFR reference: where the
//! note's formula as written breaks down, and that the stable one does not.

use super::figure::{
    log_space, Align, Annotation, Axis, Captioned, Corner, Figure, Line, Marker, Shape, Style,
    GREY, PALETTE,
};
use super::ticks::power_of_ten;
use crate::criterion::{
    round_to_f64, ulp_error_f64, Arithmetic, Evaluator, Mpfr, Naive, Params, Precision, Workspace,
};

/// One point of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// The exact bound Δt at this point, rounded to binary64, in s.
    pub x: f64,
    /// Error of `f64-naive` in ulp; infinite where it returned ∞ or NaN.
    pub naive_ulp: f64,
    /// Error of the stable `f64` in ulp.
    pub stable_ulp: f64,
}

/// Precision of the reference, in bits.
const REFERENCE_BITS: u64 = 2048;

/// Sweeps a common scale s over the parameters of `base` so that the exact
/// bound runs through `points` values from `low` to `high` seconds, and
/// measures both binary64 evaluations against MPFR at 2048 bits.
///
/// The scale multiplies H by s^(1/2), ρ and η by s^(1/4) and divides σ by
/// s^(1/4): then b → s·b and c → s²·c, so Δt → s·Δt while Z stays fixed
/// and no input strays further than √s from its base value. The naive
/// formula meets every hazard of binary64 on the way (b² and H³ overflow,
/// c underflows) while the inputs themselves stay representable. The
/// reference is computed from the inputs as rounded, so the errors are the
/// arithmetic's alone. Points whose exact bound is not a normal binary64
/// number, or whose scaled inputs are not valid, are left out.
pub fn binary64_sweep(base: &Params, low: f64, high: f64, points: usize) -> Vec<SweepPoint> {
    let precision = Precision::new(REFERENCE_BITS).expect("2048 bits is in range");
    let mut exact_ws = Workspace::<Mpfr>::new(precision);
    let mut naive_ws = Workspace::<Naive<f64>>::new(());
    // `f64` as `dtcheck eval` computes it (the batch kernel's arithmetic).
    let mut stable = Evaluator::new(Arithmetic::F64);
    let mut stable_dt = |p: &Params| stable.dt(p).map(|x| x.to_f64());
    let Some(base_dt) = stable_dt(base) else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity(points);
    for target in log_space(low, high, points) {
        let s = target / base_dt;
        let (s2, s4) = (s.sqrt(), s.sqrt().sqrt());
        let mut raw = base.raw();
        raw.h *= s2;
        raw.rho *= s4;
        raw.eta *= s4;
        raw.sigma /= s4;
        let Ok(p) = Params::new(raw) else { continue };
        let Some(exact) = exact_ws.dt(&p) else {
            continue;
        };
        let x = round_to_f64(&exact);
        if !(x >= f64::MIN_POSITIVE && x.is_finite()) {
            continue;
        }
        let err = |v: Option<f64>| v.map_or(f64::INFINITY, |v| ulp_error_f64(v, &exact));
        out.push(SweepPoint {
            x,
            naive_ulp: err(naive_ws.dt(&p).map(|v| v.0)),
            stable_ulp: err(stable_dt(&p)),
        });
    }
    out
}

/// The error in ulp of `f64-naive` and `f64` against the exact Δt across
/// the binary64 range, from a sweep such as [`binary64_sweep`]. Failures
/// (∞ or NaN) are drawn at a ceiling two decades above the largest finite
/// error, with crosses; an error of 0 ulp at a floor of 10⁻³ ulp.
pub fn binary64_extremes(sweep: &[SweepPoint]) -> Captioned {
    extremes_figure(sweep, true)
}

/// The figure of [`binary64_extremes`]; `note_hazards` marks where the
/// note's b² and c leave the normal range (only the note has them).
pub(super) fn extremes_figure(sweep: &[SweepPoint], note_hazards: bool) -> Captioned {
    let largest = sweep
        .iter()
        .flat_map(|p| [p.naive_ulp, p.stable_ulp])
        .filter(|e| e.is_finite())
        .fold(1.0f64, f64::max);
    let ceiling_exp = largest.log10().ceil() as i64 + 2;
    let ceiling = 10f64.powi(ceiling_exp as i32);
    let floor_exp = -3;
    let floor = 10f64.powi(floor_exp);
    let shown = |e: f64| if e == 0.0 { floor } else { e };
    let mut fig = Figure::new(
        "Binary64 error of the bound across the exponent range",
        Axis::log("exact Δt (s)"),
        Axis::log("error (binary64 ulp)").with_range(floor / 2.0, ceiling * 10.0),
    );
    let naive: Vec<(f64, f64)> = sweep
        .iter()
        .map(|p| {
            (
                p.x,
                if p.naive_ulp.is_finite() {
                    shown(p.naive_ulp)
                } else {
                    f64::NAN
                },
            )
        })
        .collect();
    let failed: Vec<(f64, f64)> = sweep
        .iter()
        .filter(|p| !p.naive_ulp.is_finite())
        .map(|p| (p.x, ceiling))
        .collect();
    let stable: Vec<(f64, f64)> = sweep.iter().map(|p| (p.x, shown(p.stable_ulp))).collect();
    let stable_failed = sweep.iter().filter(|p| !p.stable_ulp.is_finite()).count();
    let naive_failed = failed.len();
    let stable_max = sweep
        .iter()
        .map(|p| p.stable_ulp)
        .filter(|e| e.is_finite())
        .fold(0.0f64, f64::max);
    // The stable line first, so the naive markers stay visible on top of it
    // where both are within an ulp or two.
    fig.push(
        "f64: exponents tracked (the default)",
        stable,
        Style::solid(PALETTE[0]),
    );
    fig.push(
        "f64-naive: the note's formula as written",
        naive,
        Style {
            color: PALETTE[1],
            line: Line::Solid,
            marker: Some(Marker {
                shape: Shape::Circle,
                filled: true,
            }),
        },
    );
    if !failed.is_empty() {
        fig.push(
            format!(
                "f64-naive returned ∞ or NaN (drawn at {} ulp)",
                power_of_ten(ceiling_exp)
            ),
            failed,
            Style::markers(PALETTE[1], Shape::Cross, true),
        );
    }
    let (x_lo, x_hi) = sweep.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
        (l.min(p.x), h.max(p.x))
    });
    if x_lo.is_finite() {
        fig.push(
            "0.5 ulp",
            vec![(x_lo, 0.5), (x_hi, 0.5)],
            Style::dashed(GREY),
        );
        // Where the note's hazards sit: b² and c leave the normal range
        // at Δt near √(largest) and √(smallest normal) binary64.
        let hazards = [
            (f64::MAX.sqrt(), "b², c overflow ", Align::Right),
            (f64::MIN_POSITIVE.sqrt(), " c, b² underflow", Align::Left),
        ];
        for (x, text, align) in hazards.into_iter().filter(|_| note_hazards) {
            if x > x_lo && x < x_hi {
                fig.push(
                    "",
                    vec![(x, floor / 2.0), (x, ceiling * 10.0)],
                    Style::dotted(GREY),
                );
                fig.annotations.push(Annotation::Text {
                    at: (x, 1e6),
                    text: text.into(),
                    align,
                });
            }
        }
    }
    fig.legend = Corner::UpperCenter;
    let caption = format!(
        "Error in binary64 ulps of the exact bound (MPFR at {REFERENCE_BITS} bits) of the note's \
         formula evaluated as written (f64-naive) and of the stable binary64 evaluation (f64), \
         at {} points whose exact Δt spans {} … {} s. The parameters are one base set scaled \
         together (H·s¹ᐟ², ρ·s¹ᐟ⁴, η·s¹ᐟ⁴, σ/s¹ᐟ⁴), which multiplies Δt by s and keeps Z \
         fixed. f64-naive fails at {} points: ∞ or NaN (crosses, drawn at the ceiling {} ulp) \
         once b² or c overflow, and wrong by up to a factor when c and b² underflow. f64 stays \
         within {} ulp everywhere{}. Dotted lines: Δt = √(largest binary64) and √(smallest \
         normal binary64), near which b² and c leave the normal range. Errors of exactly 0 ulp \
         would be drawn at {} ulp.",
        sweep.len(),
        short_exp(x_lo),
        short_exp(x_hi),
        naive_failed,
        short_exp(ceiling),
        super::eval::short(stable_max),
        if stable_failed > 0 {
            format!(" except {stable_failed} failures")
        } else {
            String::new()
        },
        short_exp(floor),
    );
    Captioned {
        figure: fig,
        caption,
    }
}

fn short_exp(x: f64) -> String {
    format!("{x:.0e}")
}
