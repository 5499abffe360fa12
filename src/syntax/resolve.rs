//! Name resolution and structural checks on a parsed derivation.
//!
//! This pass is responsible for everything that needs the whole file: every
//! name used in an expression, a rule or a limit must be a declared symbol;
//! symbols and steps are declared once; premises name existing steps and do
//! not form a cycle; each rule has the number of premises it needs. It
//! collects all errors and knows no algebra: whether a step actually follows
//! from its premises is the checker's business.

use super::ast::*;
use super::diagnostic::Diagnostic;
use super::parser::{edit_distance, nearest, Parsed, RULE_WORDS, STATEMENT_KEYWORDS};
use super::span::Span;
use std::collections::{HashMap, HashSet};

/// Words of the grammar that cannot name a symbol: a symbol so named would be
/// read as the keyword in some position, or as a function.
const RESERVED: [&str; 36] = [
    "sqrt",
    "abs",
    "sin",
    "cos",
    "exp",
    "log",
    "display",
    "sign",
    "stated",
    "dim",
    "constant",
    "given",
    "from",
    "by",
    "the",
    "square",
    "for",
    "roots",
    "lhs",
    "rhs",
    "of",
    "as",
    "inf",
    "order",
    "title",
    "symbol",
    "assume",
    "step",
    "limit",
    "result",
    "multiply",
    "divide",
    "substitute",
    "with",
    "within",
    "or",
];

/// How many unknown names, missing steps get a "did you mean" suggestion.
const MAX_SUGGESTIONS: usize = 20;
/// Above this many declared names, no suggestions are searched for.
const MAX_SUGGESTION_CANDIDATES: usize = 2000;

/// How many steps of a premise cycle to list.
const MAX_CYCLE_SHOWN: usize = 8;

/// How many further uses of an unknown symbol to point at.
const MAX_RELATED_USES: usize = 4;

/// Check `parsed`, returning every error found (none when it is sound).
pub(crate) fn resolve(parsed: &Parsed) -> Vec<Diagnostic> {
    let mut errors = Vec::new();
    let derivation = &parsed.derivation;
    let symbols = check_symbols(derivation, &mut errors);
    check_uses(derivation, &symbols, &parsed.broken_symbols, &mut errors);
    check_steps(derivation, &parsed.broken_steps, &mut errors);
    super::quantifier::check(derivation, &mut errors);
    errors
}

fn is_reserved(name: &str) -> bool {
    RESERVED.contains(&name) || STATEMENT_KEYWORDS.contains(&name) || RULE_WORDS.contains(&name)
}

/// Declared symbols by name (first declaration); duplicates and reserved
/// names reported.
fn check_symbols<'d>(
    derivation: &'d Derivation,
    errors: &mut Vec<Diagnostic>,
) -> HashMap<&'d str, &'d SymbolDecl> {
    let mut symbols: HashMap<&str, &SymbolDecl> = HashMap::new();
    for decl in &derivation.symbols {
        let name = decl.name.value.as_str();
        if is_reserved(name) {
            errors.push(
                Diagnostic::error(
                    "reserved-name",
                    decl.name.span,
                    format!("`{name}` is a keyword or function and cannot name a symbol"),
                )
                .with_label("reserved word")
                .with_hint(format!(
                    "choose another name and keep the typeset form with `display \"{name}\"`"
                )),
            );
        }
        match symbols.get(name) {
            Some(first) => errors.push(
                Diagnostic::error(
                    "duplicate-symbol",
                    decl.name.span,
                    format!("symbol `{name}` is declared twice"),
                )
                .with_label("declared again here")
                .with_related(first.name.span, "first declared here")
                .with_hint("remove one declaration, or rename one of the symbols"),
            ),
            None => {
                symbols.insert(name, decl);
            }
        }
    }
    symbols
}

/// Every use of a name, in file order.
fn collect_uses(derivation: &Derivation) -> Vec<(&str, Span)> {
    let mut uses = Vec::new();
    for assumption in &derivation.assumptions {
        relation_uses(&assumption.relation, &mut uses);
    }
    for step in &derivation.steps {
        if let Some(q) = &step.quantifier {
            uses.push((q.variable.value.as_str(), q.variable.span));
            expr_uses(&q.lo, &mut uses);
            expr_uses(&q.hi, &mut uses);
        }
        relation_uses(&step.relation, &mut uses);
        for case in &step.cases {
            relation_uses(case, &mut uses);
        }
        if let Justification::Derived { rule, .. } = &step.justification {
            match &rule.kind {
                RuleKind::Substitute(names) => {
                    uses.extend(names.iter().map(|n| (n.value.as_str(), n.span)));
                }
                RuleKind::Multiply(e)
                | RuleKind::Divide(e)
                | RuleKind::Add(e)
                | RuleKind::Subtract(e) => expr_uses(e, &mut uses),
                RuleKind::Solve(x) => uses.push((x.value.as_str(), x.span)),
                RuleKind::CompareCoefficients(x) => uses.push((x.value.as_str(), x.span)),
                RuleKind::WorstCase { variable, value } => {
                    uses.push((variable.value.as_str(), variable.span));
                    expr_uses(value, &mut uses);
                }
                RuleKind::SubstituteExpr(e) => expr_uses(e, &mut uses),
                RuleKind::Instance(renamings) => {
                    for r in renamings {
                        uses.push((r.symbol.value.as_str(), r.symbol.span));
                        expr_uses(&r.value, &mut uses);
                    }
                }
                RuleKind::Rearrange
                | RuleKind::CompleteSquare
                | RuleKind::TakeSquareRoots
                | RuleKind::Identity
                | RuleKind::SplitAbs
                | RuleKind::SquareBothSides
                | RuleKind::RaiseToPower(_)
                | RuleKind::RaiseToFraction(_)
                | RuleKind::Transitivity
                | RuleKind::CombineRoots
                | RuleKind::Evaluate(_)
                | RuleKind::Weaken => {}
            }
        }
    }
    for limit in &derivation.limits {
        uses.push((limit.variable.value.as_str(), limit.variable.span));
        expr_uses(&limit.expected, &mut uses);
    }
    uses.sort_by_key(|(_, span)| *span);
    uses
}

fn relation_uses<'e>(relation: &'e Relation, uses: &mut Vec<(&'e str, Span)>) {
    expr_uses(&relation.lhs, uses);
    expr_uses(&relation.rhs, uses);
}

/// The parser bounds the height of expression trees, so recursion is safe.
fn expr_uses<'e>(expr: &'e Expr, uses: &mut Vec<(&'e str, Span)>) {
    match &expr.kind {
        ExprKind::Number(_) => {}
        ExprKind::Symbol(name) => uses.push((name, expr.span)),
        ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Call(_, a) => expr_uses(a, uses),
        ExprKind::Add(a, b) | ExprKind::Sub(a, b) | ExprKind::Mul(a, b) | ExprKind::Div(a, b) => {
            expr_uses(a, uses);
            expr_uses(b, uses);
        }
    }
}

/// One `unknown-symbol` error per undeclared name, at its first use.
fn check_uses(
    derivation: &Derivation,
    symbols: &HashMap<&str, &SymbolDecl>,
    broken: &HashSet<String>,
    errors: &mut Vec<Diagnostic>,
) {
    let mut unknown: Vec<(&str, Vec<Span>)> = Vec::new();
    let mut position: HashMap<&str, usize> = HashMap::new();
    for (name, span) in collect_uses(derivation) {
        if symbols.contains_key(name) || broken.contains(name) {
            continue;
        }
        match position.get(name) {
            Some(&i) => unknown[i].1.push(span),
            None => {
                position.insert(name, unknown.len());
                unknown.push((name, vec![span]));
            }
        }
    }
    let mut declared: Vec<&str> = symbols
        .keys()
        .copied()
        .chain(broken.iter().map(String::as_str))
        .collect();
    declared.sort_unstable();
    // Suggestions cost an edit distance per declared name; bound the work
    // on pathological files (real ones declare a few dozen symbols).
    if declared.len() > MAX_SUGGESTION_CANDIDATES {
        declared.clear();
    }
    for (k, (name, spans)) in unknown.into_iter().enumerate() {
        if k == MAX_SUGGESTIONS {
            declared.clear();
        }
        let mut d = Diagnostic::error(
            "unknown-symbol",
            spans[0],
            format!("unknown symbol `{name}`"),
        )
        .with_label("not declared");
        for span in spans.iter().skip(1).take(MAX_RELATED_USES) {
            d = d.with_related(*span, "also used here");
        }
        if let Some(near) = nearest(name, declared.iter().copied()) {
            d = d.with_hint(format!("did you mean `{near}`?"));
        }
        d = d.with_hint(format!(
            "declare it with `symbol {name} \"meaning\" sign … dim …`"
        ));
        errors.push(d);
    }
}

/// Duplicate ids, missing premises, rule arity, premise cycles, limits.
fn check_steps(derivation: &Derivation, broken: &HashSet<String>, errors: &mut Vec<Diagnostic>) {
    let index = step_index(derivation, errors);
    let exists = |id: &str| index.contains_key(id) || broken.contains(id);
    let mut ids: Vec<&str> = index.keys().copied().collect();
    ids.sort_unstable();
    if ids.len() > MAX_SUGGESTION_CANDIDATES {
        ids.clear();
    }
    let suggested = std::cell::Cell::new(0usize);
    let missing = |id: &str, span: Span, code: &'static str, message: String| {
        let mut d = Diagnostic::error(code, span, message).with_label("no step has this id");
        suggested.set(suggested.get() + 1);
        let candidates = if suggested.get() > MAX_SUGGESTIONS {
            &[][..]
        } else {
            &ids[..]
        };
        let near = candidates
            .iter()
            .copied()
            .filter(|c| id.len() >= 3 && edit_distance(id, c) <= 1)
            .min_by_key(|c| edit_distance(id, c));
        if let Some(near) = near {
            d = d.with_hint(format!("did you mean `{near}`?"));
        }
        d.with_hint("steps are named by the id written after `step`, e.g. `step 1.5.3 …`")
    };

    for step in &derivation.steps {
        let Justification::Derived { premises, rule } = &step.justification else {
            continue;
        };
        for premise in premises {
            if !exists(&premise.value) {
                errors.push(missing(
                    &premise.value,
                    premise.span,
                    "missing-premise",
                    format!(
                        "step `{}` rests on step `{}`, which does not exist",
                        step.id.value, premise.value
                    ),
                ));
            }
        }
        if let Some(d) = check_arity(step, premises, rule) {
            errors.push(d);
        }
    }

    report_cycles(derivation, &index, errors);
    check_one_relation(derivation, errors);
    if let Some(result) = &derivation.result {
        if !exists(&result.step.value) {
            errors.push(missing(
                &result.step.value,
                result.step.span,
                "missing-step",
                format!(
                    "the result is taken of step `{}`, which does not exist",
                    result.step.value
                ),
            ));
        }
    }
    for limit in &derivation.limits {
        if !exists(&limit.step.value) {
            errors.push(missing(
                &limit.step.value,
                limit.step.span,
                "missing-step",
                format!(
                    "limit \"{}\" is taken of step `{}`, which does not exist",
                    limit.name.value, limit.step.value
                ),
            ));
        }
    }
}

/// Each step id with the index of the step that declares it first; a
/// duplicate id is an error.
fn step_index<'d>(
    derivation: &'d Derivation,
    errors: &mut Vec<Diagnostic>,
) -> HashMap<&'d str, usize> {
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, step) in derivation.steps.iter().enumerate() {
        let id = step.id.value.as_str();
        match index.get(id) {
            Some(&first) => errors.push(
                Diagnostic::error(
                    "duplicate-step",
                    step.id.span,
                    format!("step id `{id}` is used twice"),
                )
                .with_label("used again here")
                .with_related(derivation.steps[first].id.span, "first used here")
                .with_hint("give every step its own id, e.g. by appending `.1`, `.2`"),
            ),
            None => {
                index.insert(id, i);
            }
        }
    }
    index
}

/// Premise cycles among the (first-declared) steps: each one an error
/// naming its path.
fn report_cycles(
    derivation: &Derivation,
    index: &HashMap<&str, usize>,
    errors: &mut Vec<Diagnostic>,
) {
    // Edges from each step to the steps it rests on.
    let edges: Vec<Vec<(usize, Span)>> = derivation
        .steps
        .iter()
        .map(|step| match &step.justification {
            Justification::Derived { premises, .. } => premises
                .iter()
                .filter_map(|p| index.get(p.value.as_str()).map(|&j| (j, p.span)))
                .collect(),
            Justification::Given { .. } => Vec::new(),
        })
        .collect();
    let roots: Vec<usize> = {
        let mut roots: Vec<usize> = index.values().copied().collect();
        roots.sort_unstable();
        roots
    };
    for cycle in find_cycles(&edges, &roots) {
        let (closing, ids): (Span, Vec<usize>) = cycle;
        let names: Vec<&str> = ids
            .iter()
            .map(|&i| derivation.steps[i].id.value.as_str())
            .collect();
        // A long cycle is shown by its first steps only.
        let shown = names.len().min(MAX_CYCLE_SHOWN);
        let mut path = names[..shown].join(" → ");
        if shown < names.len() {
            path.push_str(&format!(" → … ({} steps in all)", names.len()));
        } else {
            path.push_str(" → ");
            path.push_str(names[0]);
        }
        let mut d = Diagnostic::error(
            "premise-cycle",
            closing,
            format!("steps rest on each other in a cycle: {path}"),
        )
        .with_label("this premise closes the cycle");
        for (k, &i) in ids.iter().enumerate().take(shown) {
            let next = names[(k + 1) % names.len()];
            d = d.with_related(
                derivation.steps[i].id.span,
                format!("step `{}` rests on `{next}`", names[k]),
            );
        }
        d = d.with_hint("a step cannot rest, directly or through other steps, on itself; remove one of these premises");
        errors.push(d);
    }
}

/// A side of a step with several results, or of an approximation, is no
/// one expression to evaluate or expand: the result and limits must name
/// a step of one exact relation.
fn check_one_relation(derivation: &Derivation, errors: &mut Vec<Diagnostic>) {
    let several = |id: &str, span: Span, what: &str, errors: &mut Vec<Diagnostic>| {
        let Some(step) = derivation.steps.iter().find(|s| s.id.value == id) else {
            return;
        };
        let why = if !step.cases.is_empty() {
            "has several results (`… or …`)"
        } else if step.relation.op.value == RelOp::Approx {
            "is an approximation (`≈`)"
        } else {
            return;
        };
        errors.push(
            Diagnostic::error(
                "not-one-relation",
                span,
                format!("{what} is taken of step `{id}`, which {why}"),
            )
            .with_label("not one exact relation")
            .with_hint("name a step that states one exact relation"),
        );
    };
    if let Some(result) = &derivation.result {
        several(&result.step.value, result.step.span, "the result", errors);
    }
    for limit in &derivation.limits {
        several(&limit.step.value, limit.step.span, "a limit", errors);
    }
}

/// `substitute` needs at least 2 premises, `transitivity` 2, `identity` none,
/// the others one.
fn check_arity(
    step: &Step,
    premises: &[super::span::Spanned<String>],
    rule: &Rule,
) -> Option<Diagnostic> {
    let n = premises.len();
    let (name, ok, needed) = match &rule.kind {
        RuleKind::Substitute(_) => ("substitute", n >= 2, "at least two premises: the relation to substitute into, then the equations for the substituted symbols"),
        RuleKind::Identity => ("identity", n == 0, "no premise: an identity holds for all values"),
        RuleKind::Multiply(_) => ("multiply by", n == 1, "exactly one premise"),
        RuleKind::Divide(_) => ("divide by", n == 1, "exactly one premise"),
        RuleKind::Add(_) => ("add", n == 1, "exactly one premise"),
        RuleKind::Subtract(_) => ("subtract", n == 1, "exactly one premise"),
        RuleKind::Rearrange => ("rearrange", n == 1, "exactly one premise"),
        RuleKind::CompleteSquare => ("complete the square", n == 1, "exactly one premise"),
        RuleKind::Solve(_) => ("solve for", n == 1, "exactly one premise"),
        RuleKind::TakeSquareRoots => ("take square roots", n == 1, "exactly one premise"),
        RuleKind::SplitAbs => ("split abs", n == 1, "exactly one premise, `abs(x) < y`"),
        RuleKind::SquareBothSides => ("square both sides", n == 1, "exactly one premise"),
        RuleKind::RaiseToPower(_) | RuleKind::RaiseToFraction(_) => {
            ("raise to power", n == 1, "exactly one premise")
        }
        RuleKind::Transitivity => ("transitivity", n == 2, "exactly two premises, `a ⋈ b` and `b ⋈ c`"),
        RuleKind::Weaken => ("weaken", n == 1, "exactly one premise, the bound to weaken"),
        RuleKind::WorstCase { .. } => ("worst case", n == 1, "exactly one premise, quantified with `for all`"),
        RuleKind::CompareCoefficients(_) => ("compare coefficients", n == 1, "exactly one premise, an equation quantified with `for all`"),
        RuleKind::Instance(_) => ("instance", n == 1, "exactly one premise, the law"),
        RuleKind::CombineRoots => ("combine roots", n <= 1, "no premise (an identity) or one"),
        RuleKind::Evaluate(_) => ("evaluate", true, "any number of premises"),
        RuleKind::SubstituteExpr(_) => ("substitute", n == 2, "exactly two premises: the relation to substitute into, then the equation `EXPR = r`"),
    };
    if ok {
        return None;
    }
    let (found, label) = match n {
        0 => ("none".to_string(), "no premise".to_string()),
        1 => ("one".to_string(), "one premise".to_string()),
        n => (n.to_string(), format!("{n} premises")),
    };
    let hint = match (&rule.kind, n) {
        (RuleKind::Identity, _) => "drop the `from …` part: write `by identity`".to_string(),
        (_, 0) => format!("name the premise: `from ID by {name} …`"),
        (RuleKind::Substitute(_), _) => "write `from TARGET, EQUATION by substitute X`".to_string(),
        (RuleKind::Transitivity, _) => {
            "write `from A, B by transitivity` with A: `a < b` and B: `b < c`".to_string()
        }
        _ => "split the step in two, one premise each".to_string(),
    };
    Some(
        Diagnostic::error(
            "rule-arity",
            rule.span,
            format!(
                "`{name}` takes {needed}; step `{}` gives {found}",
                step.id.value
            ),
        )
        .with_label(format!("{label} for `{name}`"))
        .with_hint(hint),
    )
}

/// Cycles through the premise graph, found by an iterative depth-first
/// search (no recursion, so long chains of steps cannot overflow the stack).
/// Each cycle is given as the premise span that closes it and the steps on
/// it, in the order the premises lead.
fn find_cycles(edges: &[Vec<(usize, Span)>], roots: &[usize]) -> Vec<(Span, Vec<usize>)> {
    #[derive(Clone, Copy, PartialEq)]
    enum Color {
        White,
        Gray,
        Black,
    }
    let mut color = vec![Color::White; edges.len()];
    let mut cycles = Vec::new();
    for &root in roots {
        if color[root] != Color::White {
            continue;
        }
        // (node, index of the next edge to follow)
        let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
        color[root] = Color::Gray;
        while let Some(top) = stack.last_mut() {
            let (node, next) = *top;
            if next == edges[node].len() {
                color[node] = Color::Black;
                stack.pop();
                continue;
            }
            top.1 += 1;
            let (target, span) = edges[node][next];
            match color[target] {
                Color::White => {
                    color[target] = Color::Gray;
                    stack.push((target, 0));
                }
                Color::Gray => {
                    let from = stack.iter().position(|&(n, _)| n == target).unwrap_or(0);
                    let ids = stack[from..].iter().map(|&(n, _)| n).collect();
                    cycles.push((span, ids));
                }
                Color::Black => {}
            }
        }
    }
    cycles
}
