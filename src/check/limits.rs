//! Limits of a side of a step, certified by exact series expansion.
//!
//! A `limit` declaration names a side of a step, a variable, a point (0 or
//! ∞) and the expected behaviour. Both the side and the expected expression
//! are expanded in `t` (`t = x` at 0, `t = 1/x` at ∞) with exact coefficients
//! (`algebra::series`). A finite expected value must be approached
//! (side − expected → 0, faster than the expected expression's own leading
//! term); a divergent one, and any limit at ∞, must be matched in ratio
//! (side/expected → 1); `error N` asks the error to be O(t^N) in that
//! measure. The printed statement says which was certified. The
//! first terms of the side's expansion are reported, and MPFR numbers at
//! decreasing (or increasing) values of the variable show the error shrinking
//! at the certified rate.

use super::numeric::PointEvaluator;
use super::report::{ConvergenceRow, LimitReport, SeriesTerm};
use super::setup::Setup;
use super::Options;
use crate::algebra::context::RatFun;
use crate::algebra::poly::Var;
use crate::algebra::series::{Expander, Point, Series, SeriesError};
use crate::algebra::text::ratfun_text;
use crate::syntax::ast::{Constant, Expr, LimitDecl, LimitPoint, Side};
use rug::float::Constant as MpfrConstant;
use rug::ops::Pow;
use rug::Float;

fn power_text(x: &str, point: Point, k: i32) -> String {
    let e = match point {
        Point::Zero => k,
        Point::Infinity => -k,
    };
    match e {
        0 => String::new(),
        1 => x.to_string(),
        e if e < 0 => format!(
            "1/{x}{}",
            if e == -1 {
                String::new()
            } else {
                format!("^{}", -e)
            }
        ),
        e => format!("{x}^{e}"),
    }
}

fn term_text(setup: &Setup<'_>, c: &RatFun, x: &str, point: Point, k: i32) -> String {
    let coefficient = ratfun_text(&setup.cx, c);
    let e = if point == Point::Zero { k } else { -k };
    if e < 0 {
        let power = power_text(x, Point::Zero, -e);
        return if coefficient == "1" {
            format!("1/{power}")
        } else if coefficient.contains('/') || coefficient.contains(' ') {
            format!("({coefficient})/{power}")
        } else {
            format!("{coefficient}/{power}")
        };
    }
    let power = power_text(x, point, k);
    match (coefficient.as_str(), power.is_empty()) {
        (_, true) => coefficient,
        ("1", false) => power,
        _ if coefficient.contains(' ') => format!("({coefficient})*{power}"),
        _ => format!("{coefficient}*{power}"),
    }
}

/// The error order `error N` asks for, if any.
fn required_error(l: &LimitDecl) -> Option<i32> {
    l.error.as_ref().map(|e| e.value as i32)
}

fn failure(l: &LimitDecl, approach: String, reason: String) -> LimitReport {
    LimitReport {
        name: l.name.value.clone(),
        of: format!("{} of {}", side_word(l.side.value), l.step.value),
        approach,
        expected: l.expected.to_string(),
        certified: false,
        statement: String::new(),
        expansion: Vec::new(),
        error_order: None,
        error_required: required_error(l),
        error_measure: String::new(),
        convergence: Vec::new(),
        reason: Some(reason),
    }
}

fn side_word(s: Side) -> &'static str {
    match s {
        Side::Lhs => "lhs",
        Side::Rhs => "rhs",
    }
}

/// Check one declared limit, within the allowance `setup.work` gives it
/// (and take what it used off that budget): a limit whose expansion reaches
/// the work limit is not certified, "too large to expand exactly".
pub fn check_limit(setup: &mut Setup<'_>, l: &LimitDecl, options: &Options) -> LimitReport {
    let allowance = setup.work.allowance();
    setup.cx.set_work_limit(allowance);
    let mut report = check_limit_within(setup, l, options);
    if setup.cx.work_exhausted() && !report.certified {
        report.reason = Some(format!(
            "too large to expand exactly: the series need more than {}",
            if allowance == 0 {
                "the work left for the limits (see \"Limits on input\" in derivation/README.md)"
                    .to_string()
            } else {
                format!(
                    "the work limit of {allowance} units for one limit (see \"Limits on \
                     input\" in derivation/README.md)"
                )
            }
        ));
    }
    setup.work.spend(setup.cx.work_used());
    report
}

fn check_limit_within(setup: &mut Setup<'_>, l: &LimitDecl, options: &Options) -> LimitReport {
    let point = match l.point.value {
        LimitPoint::Zero => Point::Zero,
        LimitPoint::Infinity => Point::Infinity,
    };
    let x = l.variable.value.clone();
    let approach = format!("{x} → {}", if point == Point::Zero { "0" } else { "∞" });
    let Some(step) = setup.steps.get(l.step.value.as_str()).copied() else {
        return failure(l, approach, format!("no step {}", l.step.value));
    };
    let side = match l.side.value {
        Side::Lhs => &step.relation.lhs,
        Side::Rhs => &step.relation.rhs,
    };
    let Some(&var) = setup.vars.get(&x) else {
        return failure(l, approach, format!("unknown symbol {x}"));
    };
    let order = l.order.as_ref().map_or(3, |o| o.value.clamp(1, 12)) as i32;
    let required = required_error(l);
    // Enough relative terms to see the required error order, whatever the
    // valuation of the expected expression.
    let terms = (order + 3).max(required.map_or(0, |r| r + 3));
    let (sf, se, diff) = match expansions(setup, side, &l.expected, (var, point), terms) {
        Ok(v) => v,
        Err(why) => return failure(l, approach, why),
    };
    let Some(v_expected) = se.valuation() else {
        return failure(l, approach, "the expected expression vanishes".into());
    };
    let v_diff = diff.valuation().unwrap_or(diff.end);
    // What a limit means: an expected expression that tends to a finite
    // value (valuation ≥ 0 at 0) must be approached, side − expected → 0 as
    // fast as expected's own leading term; a divergent one (and any limit at
    // ∞) must be matched in ratio, side/expected → 1. The error order is
    // counted in the same measure.
    let relative = point == Point::Infinity || v_expected < 0;
    let error_order = if relative {
        v_diff - v_expected
    } else {
        v_diff
    };
    let leading = v_diff > v_expected;
    let certified = leading && required.is_none_or(|r| error_order >= r);
    let of = format!("{} of {}", side_word(l.side.value), l.step.value);
    let statement = if relative {
        format!(
            "{of} = ({}) · (1 + O({}))",
            l.expected,
            power_text(&x, point, error_order)
        )
    } else {
        let big_o = power_text(&x, point, v_diff);
        format!(
            "{of} = {} + O({})",
            l.expected,
            if big_o.is_empty() { "1" } else { &big_o }
        )
    };
    let expansion: Vec<SeriesTerm> = sf
        .terms
        .iter()
        .take(order as usize)
        .map(|(k, c)| SeriesTerm {
            order: match point {
                Point::Zero => *k,
                Point::Infinity => -k,
            },
            term: term_text(setup, c, &x, point, *k),
        })
        .collect();
    let convergence = convergence(setup, l, side, &x, point, relative, options);
    let reason = (!certified).then(|| {
        let orders = (v_diff, error_order, required);
        uncertified_reason(&x, point, &approach, relative, leading, orders)
    });
    LimitReport {
        name: l.name.value.clone(),
        of: format!("{} of {}", side_word(l.side.value), l.step.value),
        approach,
        expected: l.expected.to_string(),
        certified,
        statement: if leading {
            statement
        } else if relative {
            format!("{of} / ({}) does not tend to 1", l.expected)
        } else {
            format!("{of} − ({}) does not tend to 0 fast enough", l.expected)
        },
        expansion,
        error_order: Some(error_order),
        error_required: required,
        error_measure: if relative {
            "|side/expected − 1|".into()
        } else {
            "|side − expected|".into()
        },
        convergence,
        reason,
    }
}

/// The series of the side `f`, of the expected expression `e` and of their
/// difference in the variable `var` at `point`; why not, in words.
fn expansions(
    setup: &mut Setup<'_>,
    f: &Expr,
    e: &Expr,
    (var, point): (Var, Point),
    terms: i32,
) -> Result<(Series, Series, Series), String> {
    let lowered = (|| {
        let mut lw = setup.lowerer();
        Ok::<_, crate::algebra::lower::LowerError>((lw.lower(f)?, lw.lower(e)?))
    })();
    let Ok((f, e)) = lowered else {
        return Err("the expressions could not be lowered".into());
    };
    let expanded = (|| {
        let mut ex = Expander::new(&mut setup.cx, var, point, terms);
        let sf = ex.ratfun(&f)?;
        let se = ex.ratfun(&e)?;
        let diff = ex.sub(&sf, &se)?;
        Ok::<(Series, Series, Series), SeriesError>((sf, se, diff))
    })();
    expanded.map_err(|err| match err {
        SeriesError::TooLarge => "the expansion grows too large".to_string(),
        SeriesError::HalfPower => "a half-integer power appears (not supported)".into(),
        SeriesError::Uncertified(s) => s,
    })
}

/// Why a limit is not certified: the leading behaviour differs (in the
/// measure `relative` says), or the error is of a lower order than
/// `error N` asks. `orders`: the valuation of side − expected, the error
/// order found and the one required.
fn uncertified_reason(
    x: &str,
    point: Point,
    approach: &str,
    relative: bool,
    leading: bool,
    (v_diff, error_order, required): (i32, i32, Option<i32>),
) -> String {
    if !leading && relative {
        format!(
            "the side and the expected expression differ at leading order: their ratio does \
             not tend to 1 as {approach}"
        )
    } else if !leading {
        format!(
            "the side minus the expected expression does not tend to 0 faster than the \
             expected expression's leading term as {approach}: their difference is of order {}",
            if v_diff == 0 {
                "1".to_string()
            } else {
                power_text(x, point, v_diff)
            }
        )
    } else {
        format!(
            "the leading behaviour agrees, but the error is only O({}) where `error {}` asks \
             for O({}): a correction term of the expected expression is wrong",
            power_text(x, point, error_order),
            required.unwrap_or_default(),
            power_text(x, point, required.unwrap_or_default()),
        )
    }
}

/// MPFR numbers of the approach: every other symbol at 1 (constants at
/// their value), the variable at 10^∓k.
fn convergence(
    setup: &Setup<'_>,
    l: &LimitDecl,
    side: &Expr,
    x: &str,
    point: Point,
    relative: bool,
    options: &Options,
) -> Vec<ConvergenceRow> {
    let prec = options.precision;
    let names: Vec<&str> = setup
        .derivation
        .symbols
        .iter()
        .map(|d| d.name.value.as_str())
        .collect();
    let mut values: Vec<Float> = setup
        .derivation
        .symbols
        .iter()
        .map(|d| match d.constant.as_ref().map(|c| c.value) {
            Some(Constant::Pi) => Float::with_val(prec, MpfrConstant::Pi),
            None => Float::with_val(prec, 1),
        })
        .collect();
    let (Some(at_x), Some(mut evaluator)) = (
        names.iter().position(|n| *n == x),
        PointEvaluator::new(&[side, &l.expected], &names, prec),
    ) else {
        return Vec::new();
    };
    let mut rows = Vec::new();
    let mut previous: Option<(Float, Float)> = None;
    for k in 1..=6 {
        let at = match point {
            Point::Zero => Float::with_val(prec, 1) / Float::with_val(prec, 10u32).pow(k as u32),
            Point::Infinity => Float::with_val(prec, 10u32).pow(k as u32),
        };
        values[at_x] = at.clone();
        let (Some(s), Some(e)) = (evaluator.value(0, &values), evaluator.value(1, &values)) else {
            continue;
        };
        let error = if relative {
            (Float::with_val(prec, &s / &e) - 1u32).abs()
        } else {
            Float::with_val(prec, &s - &e).abs()
        };
        // Where the expected expression vanishes the ratio is not defined.
        if !error.is_finite() {
            continue;
        }
        let observed = previous.as_ref().and_then(|(pa, pe)| {
            if error.is_zero() || pe.is_zero() {
                return None;
            }
            let num = Float::with_val(prec, pe / &error).ln();
            let den = Float::with_val(prec, pa / &at).ln().abs();
            Some((num / den).to_f64().abs())
        });
        rows.push(ConvergenceRow {
            at: format!("{:.0e}", at.to_f64()),
            error: format!("{:.3e}", error.to_f64()),
            observed_order: observed,
        });
        previous = Some((at, error));
    }
    rows
}
