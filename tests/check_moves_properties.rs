//! Properties of the new moves over random instances: whatever the signs,
//! constants and exponents, the numeric cross-check never contradicts a
//! certified step (no internal-error finding), and a certified step holds
//! at every sampled point where its premises hold (checked here again with
//! plain `f64` arithmetic, independently of both layers).

use dtcheck::check::{check, FindingKind, Options, Verdict};
use proptest::prelude::*;

const SIGNS: [&str; 6] = [
    "positive",
    "nonnegative",
    "negative",
    "nonpositive",
    "nonzero",
    "real",
];

/// A premise and a step for one of the moves, from the random choices.
fn instance(rule: usize, k: (i64, i64, i64), n: i64, ops: (usize, usize)) -> String {
    let (k1, k2, k3) = k;
    let op = |i: usize| ["<", "<=", ">", ">="][i % 4];
    let (p, s) = (op(ops.0), op(ops.1));
    match rule % 5 {
        0 => format!(
            "step p1 {k1}*x {p} y + {k2} given\nstep s ({k1}*x)^{n} {s} (y + {k2})^{n} from p1 by raise to power {n}"
        ),
        1 => format!(
            "step p1 x {p} {k1}*y given\nstep s x {s} {k2}*y + {k3} from p1 by weaken"
        ),
        2 => format!(
            "step p1 abs(x - {k1}) {p} {k2}*y given\nstep s x - {k1} {s} {k2}*y from p1 by split abs"
        ),
        3 => format!(
            "step p1 x {p} {k1}*y given\nstep p2 {k1}*y {s} {k2} given\n\
             step s x {s} {k2} from p1, p2 by transitivity"
        ),
        _ => format!(
            "step p1 x^2 {p} {k3}*y^2 given\nstep s abs(x) {s} {k3}*y from p1 by take square roots"
        ),
    }
}

/// The value of a relation's two sides at a point, in `f64` (`None` where
/// undefined), for the few shapes above.
fn holds(relation: &str, x: f64, y: f64) -> Option<bool> {
    let (lhs, op, rhs) = ["<=", ">=", "<", ">"].iter().find_map(|op| {
        relation
            .split_once(op)
            .map(|(l, r)| (l.trim().to_string(), *op, r.trim().to_string()))
    })?;
    let l = eval(&lhs, x, y)?;
    let r = eval(&rhs, x, y)?;
    let slack = 1e-9 * (l.abs() + r.abs() + 1.0);
    Some(match op {
        "<" => l < r + slack,
        "<=" => l <= r + slack,
        ">" => l > r - slack,
        _ => l >= r - slack,
    })
}

/// A tiny evaluator for the instance expressions (parsed with dtcheck's own
/// parser, evaluated here in f64).
fn eval(text: &str, x: f64, y: f64) -> Option<f64> {
    use dtcheck::syntax::ast::{ExprKind, Func};
    let source = format!(
        "symbol x \"x\" sign real dim 1\nsymbol y \"y\" sign real dim 1\nstep e {text} = 0 given\n"
    );
    let d = dtcheck::syntax::parse(&source).ok()?;
    fn go(e: &dtcheck::syntax::ast::Expr, x: f64, y: f64) -> Option<f64> {
        Some(match &e.kind {
            ExprKind::Number(q) => q.to_f64(),
            ExprKind::Symbol(s) => {
                if s == "x" {
                    x
                } else {
                    y
                }
            }
            ExprKind::Neg(a) => -go(a, x, y)?,
            ExprKind::Add(a, b) => go(a, x, y)? + go(b, x, y)?,
            ExprKind::Sub(a, b) => go(a, x, y)? - go(b, x, y)?,
            ExprKind::Mul(a, b) => go(a, x, y)? * go(b, x, y)?,
            ExprKind::Div(a, b) => {
                let d = go(b, x, y)?;
                if d == 0.0 {
                    return None;
                }
                go(a, x, y)? / d
            }
            ExprKind::Pow(a, n) => {
                let b = go(a, x, y)?;
                if b == 0.0 && n.value < 0 {
                    return None;
                }
                b.powi(n.value as i32)
            }
            ExprKind::Call(f, a) => {
                let v = go(a, x, y)?;
                match f.value {
                    Func::Abs => v.abs(),
                    Func::Sqrt if v >= 0.0 => v.sqrt(),
                    Func::Sqrt => return None,
                    Func::Root(n) if v >= 0.0 => v.powf(1.0 / f64::from(n)),
                    Func::Root(_) => return None,
                    Func::Sin => v.sin(),
                    Func::Cos => v.cos(),
                    Func::Exp => v.exp(),
                    Func::Log if v > 0.0 => v.ln(),
                    Func::Log => return None,
                }
            }
        })
    }
    go(&d.steps[0].relation.lhs, x, y)
}

fn sample(sign: &str, i: usize) -> f64 {
    let m = [0.3, 1.7, 4.0, 0.05, 11.0, 2.5][i % 6];
    match sign {
        "positive" => m,
        "negative" => -m,
        "nonnegative" => {
            if i.is_multiple_of(5) {
                0.0
            } else {
                m
            }
        }
        "nonpositive" => {
            if i.is_multiple_of(5) {
                0.0
            } else {
                -m
            }
        }
        "nonzero" => {
            if i.is_multiple_of(2) {
                m
            } else {
                -m
            }
        }
        _ => {
            if i.is_multiple_of(3) {
                -m
            } else {
                m
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn a_certified_move_is_never_contradicted_by_the_numbers(
        rule in 0usize..5,
        k in (1i64..4, -3i64..4, 0i64..3),
        n in prop::sample::select(vec![-3i64, -2, -1, 2, 3]),
        ops in (0usize..4, 0usize..4),
        signs in (0usize..6, 0usize..6),
    ) {
        let (sx, sy) = (SIGNS[signs.0], SIGNS[signs.1]);
        let body = instance(rule, k, n, ops);
        let source = format!(
            "symbol x \"x\" sign {sx} dim 1\nsymbol y \"y\" sign {sy} dim 1\n{body}\n"
        );
        let d = dtcheck::syntax::parse(&source).expect("the instance parses");
        let report = check(&d, &Options { findings: false, limits: false, ..Options::default() });
        prop_assert!(
            report.findings.iter().all(|f| f.kind != FindingKind::Internal),
            "{source}\n{:?}", report.findings
        );
        let s = report.steps.iter().find(|s| s.id == "s").expect("the step");
        if s.verdict == Verdict::Certified {
            let premises: Vec<&str> = d
                .steps
                .iter()
                .filter(|p| p.id.value != "s")
                .map(|p| report.steps.iter().find(|r| r.id == p.id.value).expect("premise").relation.as_str())
                .collect();
            for i in 0..36 {
                let (x, y) = (sample(sx, i), sample(sy, i / 6 + 1));
                let premises_hold = premises.iter().all(|p| holds(p, x, y) == Some(true));
                if premises_hold {
                    if let Some(ok) = holds(&s.relation, x, y) {
                        prop_assert!(ok, "{source}\nfails at x = {x}, y = {y}");
                    }
                }
            }
        }
    }
}
