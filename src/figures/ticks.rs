//! From an [`Axis`] and the data on it to plot coordinates and ticks.
//!
//! Log axes are drawn in log₁₀ space: major ticks at whole decades,
//! labelled 10ⁿ with Unicode superscripts (no markup needed in SVG or with
//! the embedded font), thinned to about eight labels on very wide ranges
//! such as the 600 decades of binary64.

use super::figure::{Axis, Scale};
use super::FigureError;

/// An axis ready to draw: the plotted interval in transformed units and
/// the ticks.
#[derive(Clone, Debug)]
pub(crate) struct AxisMap {
    log: bool,
    /// Lower end, in plot coordinates (log₁₀ of the value on a log axis).
    pub lo: f64,
    /// Upper end, in plot coordinates.
    pub hi: f64,
    /// Labelled ticks: position in plot coordinates and text.
    pub major: Vec<(f64, String)>,
    /// Unlabelled ticks, in plot coordinates.
    pub minor: Vec<f64>,
}

const SUPERSCRIPTS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10ⁿ` with the exponent in superscripts.
pub(crate) fn power_of_ten(n: i64) -> String {
    let mut s = String::from("10");
    if n < 0 {
        s.push('⁻');
    }
    for d in n.unsigned_abs().to_string().bytes() {
        s.push(SUPERSCRIPTS[usize::from(d - b'0')]);
    }
    s
}

impl AxisMap {
    /// Fits `axis` to `values` (ignoring those the scale cannot show).
    pub fn new(
        axis: &Axis,
        values: impl Iterator<Item = f64>,
        name: &'static str,
    ) -> Result<AxisMap, FigureError> {
        let log = axis.scale == Scale::Log;
        let empty = |why: &str| FigureError::EmptyAxis {
            axis: name,
            why: why.to_string(),
        };
        let (lo, hi, fixed) = match axis.range {
            Some((a, b)) => {
                if !(a.is_finite() && b.is_finite() && a < b && (!log || a > 0.0)) {
                    return Err(empty(
                        "the fixed range is empty, not finite or not positive",
                    ));
                }
                (a, b, true)
            }
            None => {
                let (lo, hi) = values
                    .filter(|v| v.is_finite() && (!log || *v > 0.0))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                        (l.min(v), h.max(v))
                    });
                if lo > hi {
                    return Err(empty("no finite values (positive, on a log axis)"));
                }
                (lo, hi, false)
            }
        };
        Ok(if log {
            Self::log_axis(lo.log10(), hi.log10(), fixed)
        } else {
            Self::linear_axis(lo, hi, fixed)
        })
    }

    /// Plot coordinate of `v`, or `None` where the scale cannot show it.
    pub fn to_plot(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.log && v <= 0.0) {
            None
        } else if self.log {
            Some(v.log10())
        } else {
            Some(v)
        }
    }

    fn log_axis(mut lo: f64, mut hi: f64, fixed: bool) -> AxisMap {
        if !fixed {
            // A fifth of a decade of headroom keeps points off the frame.
            lo = (lo - 0.2).floor();
            hi = (hi + 0.2).ceil();
            if hi - lo < 1.0 {
                hi = lo + 1.0;
            }
        }
        let decades = hi - lo;
        let step = [1.0f64, 2.0, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, 200.0]
            .into_iter()
            .find(|s| decades / s <= 8.0)
            .unwrap_or(500.0);
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        let mut major: Vec<(f64, String)> = (first..=last)
            .map(|k| {
                let n = k * step as i64;
                (n as f64, power_of_ten(n))
            })
            .collect();
        let mut minor = Vec::new();
        if step == 1.0 && decades <= 12.0 {
            for n in (lo.floor() as i64)..=(hi.ceil() as i64) {
                for m in 2..=9 {
                    let u = n as f64 + f64::from(m).log10();
                    if u > lo && u < hi {
                        minor.push(u);
                    }
                }
            }
        } else if step > 1.0 {
            // Unlabelled decades between the labelled ones, when not too dense.
            let sub = if decades <= 80.0 { 1.0 } else { step / 5.0 };
            let mut u = (lo / sub).ceil() * sub;
            while u <= hi {
                if (u / step).fract().abs() > 1e-9 {
                    minor.push(u);
                }
                u += sub;
            }
        }
        if major.len() < 2 {
            // Less than a decade: label 2 and 5 times the decades as well.
            let mut extra = Vec::new();
            for n in (lo.floor() as i64)..=(hi.ceil() as i64) {
                for m in [2.0f64, 5.0] {
                    let u = n as f64 + m.log10();
                    if u >= lo && u <= hi {
                        extra.push((u, format!("{}×{}", m, power_of_ten(n))));
                    }
                }
            }
            major.extend(extra);
            major.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        AxisMap {
            log: true,
            lo,
            hi,
            major,
            minor,
        }
    }

    fn linear_axis(mut lo: f64, mut hi: f64, fixed: bool) -> AxisMap {
        if hi - lo <= 0.0 {
            let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
            lo -= pad;
            hi += pad;
        }
        let raw = (hi - lo) / 6.0;
        let magnitude = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * magnitude)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * magnitude);
        if !fixed {
            lo = (lo / step).floor() * step;
            hi = (hi / step).ceil() * step;
        }
        let decimals = (-step.log10().floor()).max(0.0) as usize;
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        let major = (first..=last)
            .map(|k| {
                let v = k as f64 * step;
                (v, format!("{v:.decimals$}"))
            })
            .collect();
        AxisMap {
            log: false,
            lo,
            hi,
            major,
            minor: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn superscript_exponents() {
        assert_eq!(power_of_ten(-300), "10⁻³⁰⁰");
        assert_eq!(power_of_ten(0), "10⁰");
        assert_eq!(power_of_ten(12), "10¹²");
    }

    #[test]
    fn log_axes_snap_to_decades_and_thin_their_labels() {
        let a = AxisMap::new(&Axis::log("x"), [2e-3, 5e2].into_iter(), "x").unwrap();
        assert_eq!((a.lo, a.hi), (-3.0, 3.0));
        assert_eq!(a.major.len(), 7);
        let wide = AxisMap::new(&Axis::log("x"), [1e-300, 1e300].into_iter(), "x").unwrap();
        assert!(wide.major.len() <= 9, "{:?}", wide.major);
        assert_eq!(wide.major[0].1, "10⁻³⁰⁰");
    }

    #[test]
    fn no_positive_data_on_a_log_axis_is_an_error() {
        assert!(AxisMap::new(&Axis::log("x"), [0.0, -1.0].into_iter(), "x").is_err());
    }
}
