//! `dtcheck eval --derivation FILE`: the result a derivation declares with
//! `result`, evaluated for one point (`NAME=VALUE` words naming its
//! symbols) or for every row of a CSV file (columns named by its symbols).
//!
//! The result is evaluated only once the derivation is certified: a bound
//! that does not follow from its inputs is not worth a number.

use super::batch::{Cells, Rows};
use super::inputs::Wanted;
use crate::cli::{stdout_is_terminal, write_stdout, CliError, Format};
use dtcheck::check::{check, Options};
use dtcheck::criterion::{Arithmetic, Decimal};
use dtcheck::formula::{EvaluationError, Formula, Path as EvalPath};
use dtcheck::syntax::ast::{Derivation, Expr, ExprKind, Side};
use std::path::Path;

/// A certified derivation's result, ready to evaluate.
pub(crate) struct Certified {
    /// The file's display name.
    name: String,
    formula: Formula,
    /// What the result bounds, when the other side is a lone symbol (`dt`).
    bounded: Option<String>,
    /// The step's relation, for the terminal.
    relation: String,
    /// The derivation itself (its limits, its symbols).
    derivation: Derivation,
}

impl Certified {
    /// The file's display name.
    pub(crate) fn name(&self) -> &str {
        &self.name
    }

    /// The compiled result.
    pub(crate) fn formula(&self) -> &Formula {
        &self.formula
    }

    /// The derivation.
    pub(crate) fn derivation(&self) -> &Derivation {
        &self.derivation
    }
}

/// Load `file`, certify it and compile its result.
pub(crate) fn load(file: &Path) -> Result<Certified, CliError> {
    let (name, derivation) = crate::cli::verify::load(&Some(file.to_path_buf()))?;
    let refused = |message: String, hint: &str| CliError::Located {
        location: name.clone(),
        message,
        hint: Some(hint.to_string()),
    };
    if derivation.result.is_none() {
        return Err(refused(
            "declares no `result`, so there is nothing to evaluate".into(),
            "add a line `result rhs of STEP` naming the side of a certified step (see \
             derivation/README.md)",
        ));
    }
    // Only the verdicts matter here: no numeric cross-check, no search.
    let options = Options {
        numeric: false,
        findings: false,
        limits: false,
        counterexamples: false,
        ..Options::default()
    };
    let report = check(&derivation, &options);
    let result = report.result.as_ref();
    if !report.all_certified() || result.is_none_or(|r| !r.certified) {
        let why = result
            .and_then(|r| r.reason.clone())
            .unwrap_or_else(|| "not every step of it is certified".into());
        return Err(CliError::NotCertified {
            message: format!("{name}: the result is not evaluated: {why}"),
            hint: format!("run `dtcheck verify {name}` to see why"),
        });
    }
    let formula = Formula::from_result(&derivation)
        .map_err(|e| refused(e.to_string(), "see derivation/README.md"))?;
    Ok(Certified {
        name,
        bounded: bounded_symbol(&derivation),
        relation: result.map(|r| r.relation.clone()).unwrap_or_default(),
        formula,
        derivation,
    })
}

/// The lone symbol on the other side of the result's step, if it is one.
fn bounded_symbol(derivation: &Derivation) -> Option<String> {
    let decl = derivation.result.as_ref()?;
    let step = derivation
        .steps
        .iter()
        .find(|s| s.id.value == decl.step.value)?;
    let other: &Expr = match decl.side.value {
        Side::Lhs => &step.relation.rhs,
        Side::Rhs => &step.relation.lhs,
    };
    match &other.kind {
        ExprKind::Symbol(s) => Some(s.clone()),
        _ => None,
    }
}

fn evaluation_error(e: EvaluationError) -> CliError {
    CliError::usage(e.to_string(), None)
}

/// The values of `words` (`NAME=VALUE`) in the formula's input order.
pub(crate) fn parse_words(formula: &Formula, words: &[String]) -> Result<Vec<Decimal>, CliError> {
    parse_words_or(formula, words, None)
}

/// Like [`parse_words`], with `default` for every symbol not named.
pub(crate) fn parse_words_or(
    formula: &Formula,
    words: &[String],
    default: Option<&Decimal>,
) -> Result<Vec<Decimal>, CliError> {
    let inputs = formula.inputs();
    let names: Vec<&str> = inputs.iter().map(|i| i.name.as_str()).collect();
    let mut values: Vec<Option<Decimal>> = vec![None; inputs.len()];
    for word in words {
        let Some((name, value)) = word.split_once('=') else {
            return Err(CliError::usage(
                format!("`{word}` is not of the form NAME=VALUE"),
                Some(format!("the result's symbols are {}", names.join(", "))),
            ));
        };
        let name = name.trim();
        let Some(k) = names.iter().position(|n| *n == name) else {
            return Err(CliError::usage(
                format!("`{name}` is not a symbol of the result"),
                Some(format!("the result's symbols are {}", names.join(", "))),
            ));
        };
        if values[k].is_some() {
            return Err(CliError::usage(format!("`{name}` is given twice"), None));
        }
        let value = Decimal::parse(value).map_err(|problem| {
            CliError::usage(format!("{name} = `{}` {problem}", value.trim()), None)
        })?;
        values[k] = Some(value);
    }
    if let Some(default) = default {
        for v in values.iter_mut().filter(|v| v.is_none()) {
            *v = Some(default.clone());
        }
    }
    let missing: Vec<&str> = names
        .iter()
        .zip(&values)
        .filter(|(_, v)| v.is_none())
        .map(|(n, _)| *n)
        .collect();
    if !missing.is_empty() {
        return Err(CliError::usage(
            format!("missing value(s) for {}", missing.join(", ")),
            Some(format!(
                "give every symbol of the result as NAME=VALUE: {}",
                names.join(", ")
            )),
        ));
    }
    Ok(values.into_iter().flatten().collect())
}

/// One point, printed as text or JSON.
pub(super) fn run_single(
    certified: &Certified,
    words: &[String],
    arith: Arithmetic,
    format: Format,
) -> Result<(), CliError> {
    let values = parse_words(&certified.formula, words)?;
    let value = certified
        .formula
        .evaluate(arith, &values)
        .map_err(evaluation_error)?;
    let text = match format {
        Format::Json => {
            let json = serde_json::json!({
                "derivation": certified.name,
                "result": certified.formula.source(),
                "bounds": certified.bounded,
                "arith": arith.to_string(),
                "value": value.to_string(),
                "value_f64": if value.f64.is_finite() && value.f64 != 0.0 {
                    serde_json::json!(value.f64)
                } else {
                    serde_json::Value::Null
                },
            });
            format!("{json:#}\n")
        }
        Format::Text if stdout_is_terminal() => format!(
            "{} = {}   [{arith}]\n  ({}: {})\n",
            certified.bounded.as_deref().map_or_else(
                || certified.formula.source().to_string(),
                |b| format!("bound on {b}")
            ),
            value,
            certified.formula.source(),
            certified.relation
        ),
        Format::Text => format!("{value}\n"),
    };
    write_stdout(text.as_bytes())
}

/// The rows of a CSV batch for a derivation's result.
pub(super) struct FormulaRows<'c> {
    certified: &'c Certified,
    arith: Arithmetic,
    values: Vec<Decimal>,
    binary64: Vec<f64>,
    workspace: dtcheck::formula::Workspace,
}

impl<'c> FormulaRows<'c> {
    pub(super) fn new(certified: &'c Certified, arith: Arithmetic) -> Self {
        FormulaRows {
            certified,
            arith,
            values: Vec::with_capacity(certified.formula.inputs().len()),
            binary64: Vec::with_capacity(certified.formula.inputs().len()),
            workspace: certified.formula.workspace(),
        }
    }
}

impl FormulaRows<'_> {
    /// A row in a binary64 arithmetic: each cell read as the nearest
    /// binary64 (checked like a typed value), no exact decimal needed.
    fn evaluate_binary64(&mut self, cells: Cells<'_>) -> Result<String, (String, String)> {
        let formula = &self.certified.formula;
        self.binary64.clear();
        for (i, input) in formula.inputs().iter().enumerate() {
            let text = cells.get(i)?;
            let text = text.as_ref();
            let reading = dtcheck::criterion::read_binary64(text)
                .map_err(|problem| (input.name.clone(), format!("`{}` {problem}", text.trim())))?;
            let x = formula
                .binary64_input(i, text, &reading)
                .map_err(|e| (self.output(), e.to_string()))?;
            self.binary64.push(x);
        }
        formula
            .evaluate_binary64(
                self.arith,
                &self.binary64,
                &mut self.workspace,
                EvalPath::Fastest,
            )
            .map(dtcheck::criterion::shortest_f64)
            .map_err(|e| (self.output(), e.to_string()))
    }
}

impl Rows for FormulaRows<'_> {
    fn wanted(&self) -> Vec<Wanted> {
        self.certified
            .formula
            .inputs()
            .iter()
            .map(|input| Wanted {
                name: input.name.clone(),
                dimension: declared_dimension(&self.certified.derivation, &input.name),
                default: None,
                dimensions_alias: false,
            })
            .collect()
    }

    fn outputs(&self) -> Vec<String> {
        vec![self.output()]
    }

    fn evaluate(
        &mut self,
        cells: Cells<'_>,
        out: &mut Vec<String>,
    ) -> Result<(), (String, String)> {
        out.push(self.evaluate_cell(cells)?);
        Ok(())
    }
}

impl FormulaRows<'_> {
    fn output(&self) -> String {
        // The column is named after what the result bounds (`dt`), or
        // `result` when that is not a lone symbol.
        self.certified
            .bounded
            .clone()
            .unwrap_or_else(|| "result".to_string())
    }

    fn evaluate_cell(&mut self, cells: Cells<'_>) -> Result<String, (String, String)> {
        if matches!(
            self.arith,
            Arithmetic::F64Naive | Arithmetic::F64 | Arithmetic::Correct
        ) {
            return self.evaluate_binary64(cells);
        }
        self.values.clear();
        for (i, input) in self.certified.formula.inputs().iter().enumerate() {
            let text = cells.get(i)?;
            let value = Decimal::parse(&text)
                .map_err(|problem| (input.name.clone(), format!("`{}` {problem}", text.trim())))?;
            self.values.push(value);
        }
        self.certified
            .formula
            .evaluate_with(self.arith, &self.values, &mut self.workspace)
            .map(|v| v.to_string())
            .map_err(|e| (self.output(), e.to_string()))
    }
}

/// The SI dimension `symbol` declares, in the unit parser's terms (kg, m
/// and s only; `None` for a symbol with another base unit, whose values
/// then take no unit).
fn declared_dimension(derivation: &Derivation, symbol: &str) -> Option<dtcheck::scene::Dimension> {
    let decl = derivation.symbols.iter().find(|s| s.name.value == symbol)?;
    let mut dimension = dtcheck::scene::Dimension::NONE;
    for factor in &decl.dimension {
        let exponent = factor.exponent;
        match factor.unit.as_str() {
            "kg" => dimension.kg += exponent,
            "m" => dimension.m += exponent,
            "s" => dimension.s += exponent,
            _ => return None,
        }
    }
    Some(dimension)
}
