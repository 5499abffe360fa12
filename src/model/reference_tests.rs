//! The stability analysis against an independent computation: SymPy's
//! amplification matrix, characteristic polynomial, Jury conditions and
//! bound for each of the three position updates of the note's scheme
//! (`scripts/reference/stability_sympy.py`, output stored in
//! `tests/data/stability-reference.json`). Matrices, polynomial
//! coefficients and conditions must agree exactly (as rational functions,
//! cross-multiplied); the bounds, which SymPy writes with its own square
//! roots, must agree at three fluids to 35 significant digits.

use crate::algebra::context::RatFun;
use crate::algebra::lower::Lowerer;
use crate::model::linear::{amplification, LinearModel};
use crate::model::numeric::Point;
use crate::model::{analyse, chain, jury};
use crate::syntax::ast::Derivation;
use rug::{Float, Rational};
use serde_json::Value;

const NOTE: &str = include_str!("../../derivation/surface-tension.deriv");
const REFERENCE: &str = include_str!("../../tests/data/stability-reference.json");

fn note() -> Derivation {
    crate::syntax::parse(NOTE).expect("the note parses")
}

/// SymPy's expression, lowered in the model's context.
fn lower(d: &Derivation, model: &mut LinearModel, text: &str) -> RatFun {
    let source = format!(
        "{}\nstep ref.1 {text} = 0 given\n",
        chain::preamble(d, "reference")
    );
    let parsed = crate::syntax::parse(&source)
        .unwrap_or_else(|e| panic!("SymPy's `{text}` reads as an expression: {e:?}"));
    let lhs = &parsed.steps[0].relation.lhs;
    let mut l = Lowerer::new(&mut model.cx, &model.vars);
    l.lower(lhs).expect("lowers")
}

fn scheme_index(name: &str) -> usize {
    match name {
        "symplectic" => 0,
        "explicit" => 1,
        "trapezoidal" => 2,
        other => panic!("unknown scheme {other}"),
    }
}

#[test]
fn matrices_characteristic_polynomials_and_jury_conditions_agree_with_sympy() {
    let d = note();
    let reference: Value = serde_json::from_str(REFERENCE).expect("JSON");
    let schemes = reference["schemes"].as_object().expect("schemes");
    assert_eq!(schemes.len(), 3);
    for (name, r) in schemes {
        let mut model = amplification(&d, &d.schemes[scheme_index(name)]).expect("a linear model");
        for i in 0..2 {
            for j in 0..2 {
                let theirs = lower(&d, &mut model, r["matrix"][i][j].as_str().unwrap());
                let ours = model.g.at(i, j).clone();
                assert!(
                    model.cx.equal(&ours, &theirs).unwrap(),
                    "{name}: G[{i}][{j}]"
                );
            }
        }
        let c = model.g.characteristic_polynomial(&model.cx).unwrap();
        assert_eq!(c.len(), 3, "{name}: degree 2");
        for (k, key) in [(0, "a0"), (1, "a1")] {
            let theirs = lower(&d, &mut model, r[key].as_str().unwrap());
            assert!(model.cx.equal(&c[k], &theirs).unwrap(), "{name}: {key}");
        }
        let conditions = jury::conditions(&model.cx, &c).unwrap().expect("degree 2");
        for (cond, key) in conditions.iter().zip(["p(1)", "p(-1)", "1 - a0"]) {
            let theirs = lower(&d, &mut model, r["jury"][key].as_str().unwrap());
            assert!(
                model.cx.equal(&cond.expression, &theirs).unwrap(),
                "{name}: Jury {key}"
            );
        }
    }
}

#[test]
fn the_bounds_agree_with_sympy_at_three_fluids() {
    let reference: Value = serde_json::from_str(REFERENCE).expect("JSON");
    let scenes = &reference["scenes"];
    for fluid in ["water", "glycerol", "mercury"] {
        let at = format!(
            "sigma = {}, rho = {}, eta = {}",
            scenes[fluid]["sigma"].as_str().unwrap(),
            scenes[fluid]["rho"].as_str().unwrap(),
            scenes[fluid]["eta"].as_str().unwrap()
        );
        let text = NOTE.replace("sigma = 0.07286, rho = 998.2, eta = 1.002e-3", &at);
        let d = crate::syntax::parse(&text).expect("parses");
        let report = analyse(&d, &crate::check::Options::default()).expect("schemes");
        for (name, r) in reference["schemes"].as_object().unwrap() {
            let s = &report.schemes[scheme_index(name)];
            assert!(s.certified, "{fluid} {name}");
            let theirs = Float::with_val(
                256,
                Float::parse(r["bound_at"][fluid].as_str().unwrap()).unwrap(),
            );
            // Our bound, evaluated from the certified expression.
            let mut model = amplification(&d, &d.schemes[scheme_index(name)]).unwrap();
            let bound_text = s.bound.as_deref().unwrap().trim_start_matches("dt <= ");
            let ours_r = lower(&d, &mut model, bound_text);
            let exact: Vec<(u32, Rational)> = d.schemes[0]
                .at
                .iter()
                .map(|(n, q)| (model.vars[&n.value], q.value.clone()))
                .collect();
            let ours = Point::new(256, &exact).ratfun(&model.cx, &ours_r).unwrap();
            let rel = (Float::with_val(256, &ours - &theirs) / &theirs).abs();
            assert!(rel < 1e-35, "{fluid} {name}: ours {ours}, SymPy {theirs}");
            // And the evidence's value is that number too.
            let e = s.evidence.as_ref().unwrap();
            let shown: f64 = e.bound.parse().unwrap();
            assert!(
                (shown / theirs.to_f64() - 1.0).abs() < 1e-15,
                "{fluid} {name}"
            );
        }
    }
}
