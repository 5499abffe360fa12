//! Tests of the whole syntax pipeline on small inputs and on the note.

use super::ast::*;
use super::parse;
use super::span::Span;
use rug::Rational;

const NOTE: &str = include_str!("../../derivation/surface-tension.deriv");

const PRELUDE: &str = "symbol a \"a\" sign real dim 1\n\
                       symbol b \"b\" sign real dim 1\n\
                       symbol c \"c\" sign real dim 1\n\
                       symbol x \"x\" sign real dim 1\n";

/// The left-hand side of `step 1 SRC = 0 by identity` after the prelude.
fn lhs(src: &str) -> (Expr, String) {
    let text = format!("{PRELUDE}step 1 {src} = 0 by identity\n");
    let derivation = parse(&text).unwrap_or_else(|e| panic!("{src}: {e:#?}"));
    (derivation.steps[0].relation.lhs.clone(), text)
}

/// A compact prefix rendering of an expression, to compare structure.
fn show(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number(n) => n.to_string(),
        ExprKind::Symbol(s) => s.clone(),
        ExprKind::Neg(a) => format!("(neg {})", show(a)),
        ExprKind::Add(a, b) => format!("(+ {} {})", show(a), show(b)),
        ExprKind::Sub(a, b) => format!("(- {} {})", show(a), show(b)),
        ExprKind::Mul(a, b) => format!("(* {} {})", show(a), show(b)),
        ExprKind::Div(a, b) => format!("(/ {} {})", show(a), show(b)),
        ExprKind::Pow(a, n) => format!("(^ {} {})", show(a), n.value),
        ExprKind::Call(f, a) => format!("({:?} {})", f.value, show(a)),
    }
}

fn errors(src: &str) -> Vec<&'static str> {
    match parse(src) {
        Ok(_) => Vec::new(),
        Err(e) => e.iter().map(|d| d.code).collect(),
    }
}

#[test]
fn the_note_parses() {
    let d = parse(NOTE).unwrap_or_else(|e| panic!("{e:#?}"));
    assert_eq!(d.symbols.len(), 14);
    assert_eq!(d.steps.len(), 19);
    assert_eq!(d.limits.len(), 4);
    assert!(d.assumptions.is_empty());
    assert_eq!(
        d.title.as_ref().map(|t| t.value.as_str()),
        Some("Time step criterion for surface tension applications")
    );
    let ids: Vec<&str> = d.steps.iter().map(|s| s.id.value.as_str()).collect();
    assert_eq!(ids[4], "1.5.1");
    assert_eq!(ids[18], "1.9.root");
    let nu = d.symbols.iter().find(|s| s.name.value == "nu").expect("nu");
    assert_eq!(
        nu.domain.value,
        Domain {
            sign: SignClass::Positive,
            integer: true
        }
    );
    assert_eq!(
        nu.stated.as_ref().map(|s| s.value),
        Some(Domain {
            sign: SignClass::Nonnegative,
            integer: true
        })
    );
    let sigma = d
        .symbols
        .iter()
        .find(|s| s.name.value == "sigma")
        .expect("sigma");
    let dims: Vec<(&str, i32)> = sigma
        .dimension
        .iter()
        .map(|u| (u.unit.as_str(), u.exponent))
        .collect();
    assert_eq!(dims, vec![("kg", 1), ("s", -2)]);
    let limit = &d.limits[1];
    assert_eq!(limit.step.value, "1.9");
    assert_eq!(limit.point.value, LimitPoint::Infinity);
    assert_eq!(limit.side.value, Side::Rhs);
    match &d.steps[3].justification {
        Justification::Derived { premises, rule } => {
            let p: Vec<&str> = premises.iter().map(|p| p.value.as_str()).collect();
            assert_eq!(p, vec!["1.3", "1.1"]);
            assert!(matches!(&rule.kind, RuleKind::Substitute(n) if n[0].value == "kappa"));
            assert_eq!(&NOTE[rule.span.start..rule.span.end], "substitute kappa");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(show(&lhs("-x^2").0), "(neg (^ x 2))");
    assert_eq!(show(&lhs("a/b*c").0), "(* (/ a b) c)");
    assert_eq!(show(&lhs("a-b-c").0), "(- (- a b) c)");
    assert_eq!(show(&lhs("a+b*c^-2").0), "(+ a (* b (^ c -2)))");
    assert_eq!(show(&lhs("a*-b").0), "(* a (neg b))");
    assert_eq!(show(&lhs("x^(-1)").0), "(^ x -1)");
    assert_eq!(
        show(&lhs("sqrt(a+b)*abs(x)").0),
        "(* (Sqrt (+ a b)) (Abs x))"
    );
    assert_eq!(show(&lhs("--x").0), "(neg (neg x))");
}

#[test]
fn decimals_are_exact() {
    assert_eq!(show(&lhs("0.5*x").0), "(* 1/2 x)");
    let (e, _) = lhs("2.5E+4 - 1e-3");
    match e.kind {
        ExprKind::Sub(a, b) => {
            assert!(matches!(a.kind, ExprKind::Number(ref n) if *n == 25000));
            assert!(matches!(b.kind, ExprKind::Number(ref n) if *n == Rational::from((1, 1000))));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn spans_point_at_the_text() {
    let (e, text) = lhs("(a + b)*c");
    let at = |s: Span| &text[s.start..s.end];
    assert_eq!(at(e.span), "(a + b)*c");
    match &e.kind {
        ExprKind::Mul(l, r) => {
            assert_eq!(at(l.span), "(a + b)");
            assert_eq!(at(r.span), "c");
        }
        other => panic!("{other:?}"),
    }
    let (e, text) = lhs("x^(-2)");
    match &e.kind {
        ExprKind::Pow(_, n) => assert_eq!(&text[n.span.start..n.span.end], "(-2)"),
        other => panic!("{other:?}"),
    }
    assert_eq!(&text[e.span.start..e.span.end], "x^(-2)");
    let d = parse(NOTE).expect("note");
    let step = &d.steps[0];
    assert_eq!(&NOTE[step.id.span.start..step.id.span.end], "1.1");
    assert_eq!(
        &NOTE[step.relation.span.start..step.relation.span.end],
        "kappa = D*nu/H^2"
    );
    let sym = &d.symbols[4];
    assert_eq!(
        &NOTE[sym.domain.span.start..sym.domain.span.end],
        "sign positive"
    );
}

#[test]
fn errors_are_all_collected() {
    let src = format!(
        "{PRELUDE}step 1 a = b * by identity\n\
         step 2 a = (b by identity\n\
         step 3 a = b^c by identity\n\
         step 4 a = b^2^2 by identity\n\
         step 5 a = b < c by identity\n\
         step 6 a = b from 1 by rearrange\n"
    );
    assert_eq!(
        errors(&src),
        vec![
            "unexpected-token",
            "unclosed-paren",
            "unexpected-token",
            "chained-power",
            "chained-relation"
        ]
    );
}

#[test]
fn structural_errors() {
    let e = |s: &str| errors(&format!("{PRELUDE}{s}"));
    assert_eq!(
        e("step 1 a = b from 2 by rearrange\n"),
        vec!["missing-premise"]
    );
    assert_eq!(e("step 1 a = b by rearrange\n"), vec!["rule-arity"]);
    assert_eq!(
        e("step 1 a = b given\nstep 2 a = b from 1 by identity\n"),
        vec!["rule-arity"]
    );
    assert_eq!(
        e("step 1 a = b given\nstep 2 a = b from 1 by substitute a\n"),
        vec!["rule-arity"]
    );
    assert_eq!(
        e("step 1 a = b from 1 by rearrange\n"),
        vec!["premise-cycle"]
    );
    assert_eq!(
        e("step 1 a = b by solve for y\n"),
        vec!["rule-arity", "unknown-symbol"]
    );
    assert_eq!(
        e("symbol sqrt \"s\" sign real dim 1\n"),
        vec!["reserved-name"]
    );
    assert_eq!(
        e("symbol a \"again\" sign real dim 1\n"),
        vec!["duplicate-symbol"]
    );
    assert_eq!(
        e("limit \"l\" rhs of 9 as x -> 0: x\n"),
        vec!["missing-step"]
    );
    assert_eq!(
        e("symbol y \"y\" sign real sign positive dim 1\n"),
        vec!["duplicate-attribute"]
    );
    assert_eq!(e("symbol y \"y\" sign real\n"), vec!["missing-dim"]);
    assert_eq!(
        e("symbol y \"y\" dim N\n"),
        vec!["missing-sign", "unknown-unit"]
    );
}

#[test]
fn a_broken_declaration_is_not_reported_again() {
    // Step 1 fails to parse; step 2 rests on it and uses its symbol `y`,
    // whose declaration failed too: only the two parse errors are reported.
    let src = format!(
        "{PRELUDE}symbol y \"y\" sign sideways dim 1\n\
         step 1 a = given\n\
         step 2 a = y from 1 by rearrange\n"
    );
    assert_eq!(errors(&src), vec!["unknown-sign", "unexpected-token"]);
}

#[test]
fn long_chains_and_deep_nesting_are_refused_not_fatal() {
    let chain = vec!["a"; 300].join("+");
    assert_eq!(
        errors(&format!("{PRELUDE}step 1 {chain} = 0 by identity\n")),
        vec!["too-deep"]
    );
    let deep = format!("{}a{}", "(".repeat(65), ")".repeat(65));
    assert_eq!(
        errors(&format!("{PRELUDE}step 1 {deep} = 0 by identity\n")),
        vec!["too-deep"]
    );
    let ok = format!("{}a{}", "(".repeat(64), ")".repeat(64));
    assert_eq!(
        errors(&format!("{PRELUDE}step 1 {ok} = 0 by identity\n")),
        Vec::<&str>::new()
    );
    let minus = format!("{}a", "-".repeat(100));
    assert_eq!(
        errors(&format!("{PRELUDE}step 1 {minus} = 0 by identity\n")),
        vec!["too-deep"]
    );
}

#[test]
fn edit_distance_counts_swaps_once() {
    use super::parser::edit_distance;
    assert_eq!(edit_distance("sigam", "sigma"), 1);
    assert_eq!(edit_distance("kitten", "sitting"), 3);
    assert_eq!(edit_distance("", "abc"), 3);
    assert_eq!(edit_distance("eta", "eta"), 0);
}

#[test]
fn the_readme_example_step_parses() {
    let step = "step 1.8.4a \"the quadratic with the Δt terms on the right\"\n\
                \x20   dt^2 < dt*A*B*C/(sigma*nu)*eta*H + A*B/(sigma*nu)*rho*H^3\n\
                \x20   from 1.8.4 by add dt*A*B*C/(sigma*nu)*eta*H + A*B/(sigma*nu)*rho*H^3\n";
    let d = parse(&format!("{NOTE}\n{step}")).unwrap_or_else(|e| panic!("{e:#?}"));
    assert_eq!(d.steps.len(), 20);
    assert!(matches!(
        &d.steps[19].justification,
        Justification::Derived {
            rule: Rule {
                kind: RuleKind::Add(_),
                ..
            },
            ..
        }
    ));
}

#[test]
fn too_many_errors_stop_the_run() {
    let src = "step 1 * given\n".repeat(500);
    let e = parse(&src).expect_err("errors");
    assert_eq!(e.len(), super::lexer::MAX_ERRORS + 1);
    assert_eq!(e.last().map(|d| d.code), Some("too-many-errors"));
}

#[test]
fn hints_for_words_in_expressions() {
    let hints = |s: &str| match parse(&format!("{PRELUDE}step 1 {s} = 0 given\n")) {
        Err(e) => e[0].hints.clone(),
        Ok(_) => panic!("{s} parsed"),
    };
    assert_eq!(
        hints("2x"),
        vec!["there is no implicit multiplication: write `2*x`"]
    );
    assert_eq!(
        hints("0.5a"),
        vec!["there is no implicit multiplication: write `0.5*a`"]
    );
    assert!(hints("1.5.3")[0].starts_with("step ids"));
}

#[test]
fn premises_may_refer_forward_and_long_chains_are_fine() {
    let forward = format!("{PRELUDE}step 1 a = b from 2 by rearrange\nstep 2 b = a given\n");
    assert_eq!(errors(&forward), Vec::<&str>::new());
    // 5000 steps (most of the largest file), each resting on the next; the
    // last rests on the first.
    let n = 5_000;
    let mut src = String::from(PRELUDE);
    for i in 0..n {
        src.push_str(&format!(
            "step s{i} a = b from s{} by rearrange\n",
            (i + 1) % n
        ));
    }
    let e = parse(&src).expect_err("cycle");
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].code, "premise-cycle");
    assert_eq!(e[0].related.len(), 8);
    assert!(
        e[0].message.ends_with("(5000 steps in all)"),
        "{}",
        e[0].message
    );
}
