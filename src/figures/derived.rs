//! Figures of any derivation's certified result, computed from its
//! compiled [`Formula`]: the result against each of its inputs with the
//! asymptotes of its declared limits, the approach to each limit at several
//! precisions, the binary64 sweep of `f64-naive` against `f64`, and the
//! speed/accuracy trade (the last through [`super::speed_accuracy`]).
//! Nothing here knows the note: every label comes from the derivation (its
//! symbols' typeset names and dimensions, its limits' expressions).

use super::convergence::{approach_at_precisions, CorrectionPoint};
use super::extremes::{extremes_figure, SweepPoint};
use super::figure::{log_space, Axis, Captioned, Corner, Figure, Style, PALETTE};
use crate::criterion::{round_to_f64, ulp_error_f64, Arithmetic, Decimal, Mpfr, Precision};
use crate::formula::{Approach, Formula, Path};
use crate::syntax::ast::{Derivation, SignClass};

/// The typeset name of `symbol` (its `display`, else its name).
fn display(derivation: &Derivation, symbol: &str) -> String {
    derivation
        .symbols
        .iter()
        .find(|s| s.name.value == symbol)
        .and_then(|s| s.display.as_ref().map(|d| d.value.clone()))
        .unwrap_or_else(|| symbol.to_string())
}

/// The unit of `symbol` as written in its `dim`, for an axis label.
fn unit(derivation: &Derivation, symbol: &str) -> String {
    derivation
        .symbols
        .iter()
        .find(|s| s.name.value == symbol)
        .map(|s| {
            s.dimension
                .iter()
                .map(|f| {
                    if f.exponent == 1 {
                        f.unit.clone()
                    } else {
                        format!("{}^{}", f.unit, f.exponent)
                    }
                })
                .collect::<Vec<_>>()
                .join(" ")
        })
        .filter(|u| !u.is_empty())
        .unwrap_or_else(|| "1".into())
}

/// What the result bounds, for labels (`Δt`), or `result`.
pub fn result_label(derivation: &Derivation) -> String {
    let Some(r) = derivation.result.as_ref() else {
        return "result".into();
    };
    let step = derivation.steps.iter().find(|s| s.id.value == r.step.value);
    let other = step.map(|s| match r.side.value {
        crate::syntax::ast::Side::Lhs => &s.relation.rhs,
        crate::syntax::ast::Side::Rhs => &s.relation.lhs,
    });
    match other.map(|e| &e.kind) {
        Some(crate::syntax::ast::ExprKind::Symbol(s)) => display(derivation, s),
        _ => "result".into(),
    }
}

fn at(formula: &Formula, values: &[Decimal], reference: Precision) -> Option<f64> {
    formula
        .evaluate(Arithmetic::Mpfr(reference), values)
        .ok()
        .map(|v| v.f64)
        .filter(|x| x.is_normal())
}

/// The result against input `k` over `base[k]`·10⁻⁶ … 10⁶, the others at
/// `base`, with each declared limit in that input drawn as a dashed
/// asymptote; `None` for an input that is not positive in its domain.
pub fn result_against_input(
    derivation: &Derivation,
    formula: &Formula,
    base: &[Decimal],
    k: usize,
) -> Option<Captioned> {
    let input = &formula.inputs()[k];
    if !matches!(input.sign, SignClass::Positive | SignClass::Nonnegative) || input.integer {
        return None;
    }
    let reference = Precision::new(128).expect("in range");
    let x0 = base[k].to_f64();
    if x0.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let name = display(derivation, &input.name);
    let what = result_label(derivation);
    let mut fig = Figure::new(
        format!("{what} against {name}"),
        Axis::log(format!("{name} ({})", unit(derivation, &input.name))),
        Axis::log(format!("{what} ({})", result_unit(derivation))),
    );
    let xs = log_space(x0 * 1e-6, x0 * 1e6, 121);
    let mut values = base.to_vec();
    let mut curve = Vec::new();
    for &x in &xs {
        values[k] = Decimal::shortest(x);
        if let Some(y) = at(formula, &values, reference) {
            curve.push((x, y));
        }
    }
    if curve.is_empty() {
        return None;
    }
    let (lo, hi) = curve.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
        (l.min(p.1), h.max(p.1))
    });
    fig.push(
        format!("{what} from {}", formula.source()),
        curve,
        Style::solid(PALETTE[6]),
    );
    let mut asymptotes = Vec::new();
    for (n, limit) in derivation
        .limits
        .iter()
        .filter(|l| l.variable.value == input.name)
        .enumerate()
    {
        let Ok(expected) = Formula::compile(derivation, &limit.expected) else {
            continue;
        };
        let mut line = Vec::new();
        for &x in &xs {
            values[k] = Decimal::shortest(x);
            let v: Option<Vec<Decimal>> = expected
                .inputs()
                .iter()
                .map(|i| {
                    let j = formula.inputs().iter().position(|f| f.name == i.name)?;
                    Some(values[j].clone())
                })
                .collect();
            if let Some(y) = v.and_then(|v| at(&expected, &v, reference)) {
                if y >= lo / 30.0 && y <= hi * 30.0 {
                    line.push((x, y));
                }
            }
        }
        asymptotes.push(limit.name.value.clone());
        fig.push(
            format!("{}: {}", limit.name.value, limit.expected),
            line,
            Style::dashed(PALETTE[n % 6]),
        );
    }
    fig.legend = Corner::UpperLeft;
    let others: Vec<String> = formula
        .inputs()
        .iter()
        .zip(base)
        .filter(|(i, _)| i.name != input.name)
        .map(|(i, v)| format!("{} = {}", display(derivation, &i.name), v.text()))
        .collect();
    let caption = format!(
        "The certified result {} ({}) against {name} from {} to {}, with {} (MPFR at 128 bits){}.",
        formula.source(),
        formula.expression(),
        short(x0 * 1e-6),
        short(x0 * 1e6),
        if others.is_empty() {
            "no other input".to_string()
        } else {
            others.join(", ")
        },
        if asymptotes.is_empty() {
            String::new()
        } else {
            format!(
                "; dashed: the declared limits in {name} ({}), drawn where they come within a \
                 factor 30 of the curve",
                asymptotes.join(", ")
            )
        }
    );
    Some(Captioned {
        figure: fig,
        caption,
    })
}

fn result_unit(derivation: &Derivation) -> String {
    let Some(r) = derivation.result.as_ref() else {
        return "1".into();
    };
    let step = derivation.steps.iter().find(|s| s.id.value == r.step.value);
    let other = step.map(|s| match r.side.value {
        crate::syntax::ast::Side::Lhs => &s.relation.rhs,
        crate::syntax::ast::Side::Rhs => &s.relation.lhs,
    });
    match other.map(|e| &e.kind) {
        Some(crate::syntax::ast::ExprKind::Symbol(s)) => unit(derivation, s),
        _ => "1".into(),
    }
}

fn short(x: f64) -> String {
    format!("{x:.0e}")
}

/// The approach to one declared limit as the note's approach figure draws
/// it, relabelled for the derivation.
pub fn approach_figure(derivation: &Derivation, approach: &Approach) -> Captioned {
    let points: Vec<CorrectionPoint> = approach
        .points
        .iter()
        .map(|p| CorrectionPoint {
            eta: p.x,
            errors: p
                .correction_error
                .iter()
                .map(|(a, e)| (a.clone(), e.unwrap_or(f64::INFINITY)))
                .collect(),
            exact: p.correction.abs(),
            computed: p
                .implied
                .iter()
                .map(|(a, v)| (a.clone(), v.unwrap_or(f64::NAN)))
                .collect(),
        })
        .collect();
    let var = display(derivation, &approach.variable);
    let to = match approach.point {
        "0" => "0",
        _ => "∞",
    };
    let what = result_label(derivation);
    let correction = format!("{what} − ({})", approach.expected);
    let mut c = approach_at_precisions(&points, &format!("{var} → {to}"), &correction);
    c.figure.title = format!("Approach to the {} as {var} → {to}", approach.name);
    c.figure.x.label = format!("{var} ({})", unit(derivation, &approach.variable));
    c.figure.y.label = format!("|{correction}|");
    c.caption = format!(
        "The distance of the result from its declared {} ({}) as {var} → {to}, the other inputs \
         at the base point. The dashed line is the exact distance (MPFR at 1024 bits); the \
         markers are the distance implied by each arithmetic's result, which follows the exact \
         one until its precision runs out.",
        approach.name, approach.expected
    );
    c
}

/// The binary64 sweep of any result: every input scaled by the same factor
/// t (those that may be negative left as they are), the errors of
/// `f64-naive` and `f64` (the general program alone) in ulps of the exact
/// value (MPFR at 2048 bits), at `points` values of t from 10⁻³⁰⁰ to 10³⁰⁰.
/// Points whose exact value is not a normal binary64 are left out.
pub fn formula_binary64_sweep(formula: &Formula, base: &[f64], points: usize) -> Vec<SweepPoint> {
    let reference = Precision::new(2048).expect("in range");
    let mut ws = formula.workspace();
    let mut out = Vec::new();
    for t in log_space(1e-300, 1e300, points) {
        let xs: Vec<f64> = formula
            .inputs()
            .iter()
            .zip(base)
            .map(|(i, &b)| match i.sign {
                SignClass::Positive | SignClass::Nonnegative if !i.integer => b * t,
                _ => b,
            })
            .collect();
        if xs.iter().any(|x| !x.is_finite()) {
            continue;
        }
        let decimals: Vec<Decimal> = xs.iter().map(|&x| Decimal::binary64(x)).collect();
        let Ok(exact) = formula.evaluate(Arithmetic::Mpfr(reference), &decimals) else {
            continue;
        };
        if !exact.f64.is_normal() {
            continue;
        }
        let exact = Mpfr::from_float(exact.mpfr_value(2048));
        let err = |v: Result<f64, _>| v.map_or(f64::INFINITY, |v| ulp_error_f64(v, &exact));
        out.push(SweepPoint {
            x: round_to_f64(&exact),
            naive_ulp: err(formula.evaluate_binary64(
                Arithmetic::F64Naive,
                &xs,
                &mut ws,
                Path::General,
            )),
            stable_ulp: err(formula.evaluate_binary64(
                Arithmetic::F64,
                &xs,
                &mut ws,
                Path::General,
            )),
        });
    }
    out
}

/// [`binary64_extremes`](super::binary64_extremes) for any result,
/// relabelled, without the note's b² and c marks.
pub fn formula_binary64_extremes(derivation: &Derivation, sweep: &[SweepPoint]) -> Captioned {
    let what = result_label(derivation);
    let mut c = extremes_figure(sweep, false);
    for series in &mut c.figure.series {
        series.label = series.label.replace("the note's formula", "the formula");
    }
    c.figure.title = format!("Binary64 error of {what} across the exponent range");
    c.figure.x.label = format!("exact {what} ({})", result_unit(derivation));
    c.caption = format!(
        "Error in binary64 ulps of the exact result (MPFR at 2048 bits) of the formula evaluated \
         as written (f64-naive) and of the stable binary64 evaluation (f64: double-double with a \
         running error bound, rounded once), at {} points: every input that is positive in its \
         domain multiplied by one factor from 10⁻³⁰⁰ to 10³⁰⁰, the others at the base point. \
         Points where f64-naive overflows, underflows or gives NaN are drawn at the ceiling.",
        sweep.len()
    );
    c
}
