//! What the page shows of each part of the report, typeset: every formula a
//! reader sees (steps, rules, certificates, conditions, findings, limit
//! statements and expansions, mutated relations) as MathML made from a
//! syntax tree, numbers as `1.0 × 10⁻⁶`, units as `kg·m⁻¹·s⁻¹`, step
//! references as links. The JSON report keeps the plain text; these views
//! exist only for the page.
//!
//! Where the checker's report carries an expression as text, it is parsed
//! back with the derivation's own parser ([`crate::render::prose`]), so a
//! formula is shown from a tree whatever message it sits in; text that does
//! not parse is shown as text. All strings here are HTML, escaped.

use crate::check::{LimitReport, Report, StepReport, Verdict};
use crate::render::layout::Node;
use crate::render::mathml::{escape, symbol_markup, MathMl};
use crate::render::prose::Prose;
use crate::render::quantity::{number_html, units_html};
use crate::syntax::ast::Derivation;
use serde::Serialize;
use std::collections::HashMap;

/// One step as the page shows it.
#[derive(Serialize)]
pub struct StepView {
    /// The relation, a display formula.
    pub mathml: String,
    /// `certified`, `refuted`, `unproved` or `given`.
    pub verdict_class: &'static str,
    /// The rule, its expressions typeset.
    pub rule: String,
    /// Links to the premises.
    pub premises: String,
    /// The certificate's identity.
    pub certificate: String,
    /// The multiplier and its sign, one formula.
    pub multiplier: String,
    /// Why the multiplier has its sign.
    pub because: String,
    /// Each condition used, one formula each.
    pub conditions: Vec<String>,
    /// Why the step is not certified.
    pub reason: String,
    /// The counterexample's point and values.
    pub counterexample: String,
    /// The checker's notes.
    pub notes: Vec<String>,
    /// The dimension of both sides.
    pub dimension: String,
    /// The uncertified steps this one rests on, in words (escaped HTML).
    pub rests_on: String,
    /// The line of the derivation file the step is declared on.
    pub source_line: Option<usize>,
}

/// A finding as the page shows it.
#[derive(Serialize)]
pub struct FindingView {
    /// Its kind in words: `unstated`, `one-way`, …
    pub kind: &'static str,
    /// What it is about.
    pub subject: String,
    /// What it says.
    pub message: String,
}

/// A symbol's row of the symbol table.
#[derive(Serialize)]
pub struct SymbolView {
    /// The typeset name, a formula.
    pub display: String,
    /// What the checker assumes.
    pub assumed: String,
    /// What the note states.
    pub stated: String,
    /// SI dimension.
    pub dimension: String,
}

/// A limit as the page shows it.
#[derive(Serialize)]
pub struct LimitView {
    /// `η → 0`, typeset.
    pub approach: String,
    /// The expected behaviour, inline.
    pub expected: String,
    /// What was certified, a display formula (or text).
    pub statement: String,
    /// The side's expansion, a display formula.
    pub expansion: String,
    /// Why not certified.
    pub reason: String,
    /// The convergence table: value, error.
    pub rows: Vec<(String, String)>,
}

/// A surviving mutant's row.
#[derive(Serialize)]
pub struct SurvivorView {
    /// What was changed.
    pub change: String,
    /// The mutated relation, a formula.
    pub mutated: String,
    /// Why it survives.
    pub why: String,
}

/// Everything typeset for the page.
#[derive(Serialize)]
pub struct Typeset {
    /// Per step, in the report's order.
    pub steps: Vec<StepView>,
    /// Per finding.
    pub findings: Vec<FindingView>,
    /// The consistency witness, or the explanation.
    pub inputs: String,
    /// Per symbol.
    pub symbols: Vec<SymbolView>,
    /// Per limit.
    pub limits: Vec<LimitView>,
    /// Per surviving mutant.
    pub survivors: Vec<SurvivorView>,
    /// Per figure, its caption.
    pub captions: Vec<String>,
    /// Per row of the speed/accuracy table, its note.
    pub trade_notes: Vec<String>,
    /// The settings' description of the limits' numbers.
    pub limits_settings: String,
}

/// A finding's kind as a reader says it.
fn finding_kind(kind: crate::check::FindingKind) -> &'static str {
    use crate::check::FindingKind as K;
    match kind {
        K::Unstated => "unstated",
        K::Dimension => "dimensions",
        K::OneWay => "one-way",
        K::Unused => "unused",
        K::Internal => "checker error",
        K::Inputs => "inputs",
        K::Stability => "stability",
    }
}

/// A finding's `(without it: 1.8.4: R; 1.8.5: R; 1.9: S)` with each
/// reason said once and the steps it holds for listed after it:
/// `(without it: R — at 1.8.4, 1.8.5; S — at 1.9)`. The JSON report keeps
/// the per-step list.
fn said_once(message: &str) -> String {
    const OPEN: &str = "(without it: ";
    let Some(start) = message.find(OPEN) else {
        return message.to_string();
    };
    let body_start = start + OPEN.len();
    // The list ends at the parenthesis that closes the one opened above.
    let mut depth = 1;
    let mut end = None;
    for (i, c) in message[body_start..].char_indices() {
        match c {
            '(' => depth += 1,
            ')' => {
                depth -= 1;
                if depth == 0 {
                    end = Some(body_start + i);
                    break;
                }
            }
            _ => {}
        }
    }
    let Some(end) = end else {
        return message.to_string();
    };
    // Entries are `ID: reason`, separated by `; `.
    let body = &message[body_start..end];
    let mut entries: Vec<(&str, &str)> = Vec::new();
    for entry in body.split("; ") {
        match entry.split_once(": ") {
            Some((id, reason)) if !id.is_empty() && !id.contains(' ') => entries.push((id, reason)),
            // Not the list this is made for: leave the message as it is.
            _ => return message.to_string(),
        }
    }
    let mut grouped: Vec<(&str, Vec<&str>)> = Vec::new();
    for &(id, reason) in &entries {
        match grouped.iter_mut().find(|(r, _)| *r == reason) {
            Some((_, ids)) => ids.push(id),
            None => grouped.push((reason, vec![id])),
        }
    }
    if grouped.len() == entries.len() {
        // Nothing repeats.
        return message.to_string();
    }
    let said: Vec<String> = grouped
        .iter()
        .map(|(reason, ids)| format!("{reason} — at {}", ids.join(", ")))
        .collect();
    format!(
        "{}{OPEN}{}{}",
        &message[..start],
        said.join("; "),
        &message[end..]
    )
}

/// A speed/accuracy note with the evaluator's internal names replaced by
/// what they are (the terminal's `bench` keeps the names, for developers).
fn in_words(note: &str) -> String {
    const WORDS: [(&str, &str); 6] = [
        (
            "batch kernel dt_batch_naive_f64",
            "the formula as written, timed over columns of inputs",
        ),
        ("the per-point Naive<f64> path", "one point at a time"),
        (
            "batch kernel dt_batch_f64",
            "the stable binary64 evaluation, timed over columns of inputs",
        ),
        (
            "the generic Scaled<f64> path",
            "the general binary64 evaluation with power-of-two scaling (which also gives b, c and Z)",
        ),
        (
            "batch kernel CorrectWorkspace::dt_batch",
            "the correctly rounded evaluation, timed over columns of inputs",
        ),
        ("general evaluator, batch over columns", "general evaluator, timed over columns of inputs"),
    ];
    WORDS.iter().fold(note.to_string(), |text, (name, words)| {
        text.replace(name, words)
    })
}

/// `html` with every `doi 10.…` made a link to the DOI resolver. A DOI
/// runs to the next space; a final `.`, `,`, `;` or `)` is punctuation.
pub fn doi_links(html: &str) -> String {
    const MARK: &str = "doi 10.";
    let mut out = String::new();
    let mut rest = html;
    while let Some(at) = rest.find(MARK) {
        let (before, from) = rest.split_at(at);
        out.push_str(before);
        let doi_start = "doi ".len();
        let tail = &from[doi_start..];
        let mut len = tail
            .find(|c: char| c.is_whitespace() || c == '<')
            .unwrap_or(tail.len());
        while len > 0 && tail[..len].ends_with(['.', ',', ';', ')']) {
            len -= 1;
        }
        let doi = &tail[..len];
        // `escape` has already made `&` and quotes safe in `html`.
        out.push_str(&format!("doi <a href=\"https://doi.org/{doi}\">{doi}</a>"));
        rest = &tail[len..];
    }
    out.push_str(rest);
    out
}

/// A link to a step: `(1.8.4)`.
pub fn step_link(id: &str) -> String {
    let id = escape(id);
    format!("<a class=\"ref\" href=\"#step-{id}\">({id})</a>")
}

/// `text` with every step id it names linked (`1.8.4`, `(1.8.4)`; an id
/// that is a bare integer only in parentheses, where it cannot be a
/// number), the rest typeset by `prose`.
fn linked(prose: &Prose<'_>, text: &str, ids: &[&str]) -> String {
    // Longest ids first, so `1.8.4` is not read as `1.8` followed by `.4`.
    let mut sorted: Vec<&str> = ids.to_vec();
    sorted.sort_by_key(|id| std::cmp::Reverse(id.len()));
    let ends_here = |after: &str| {
        let mut chars = after.chars();
        match chars.next() {
            None => true,
            Some('.') => !chars.next().is_some_and(|c| c.is_alphanumeric()),
            Some(c) => !(c.is_alphanumeric() || c == '_'),
        }
    };
    let mut out = String::new();
    let mut plain = String::new();
    let mut rest = text;
    'scan: while let Some(c) = rest.chars().next() {
        let free_before = plain
            .chars()
            .next_back()
            .is_none_or(|c| !(c.is_alphanumeric() || c == '.' || c == '_'));
        if free_before {
            for id in &sorted {
                let wrapped = format!("({id})");
                let bare_allowed = !id.chars().all(|c| c.is_ascii_digit());
                let len = if rest.starts_with(&wrapped) {
                    wrapped.len()
                } else if bare_allowed && rest.starts_with(id) {
                    id.len()
                } else {
                    continue;
                };
                if ends_here(&rest[len..]) {
                    out.push_str(&prose.html(&plain));
                    plain.clear();
                    out.push_str(&step_link(id));
                    rest = &rest[len..];
                    continue 'scan;
                }
            }
        }
        plain.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out.push_str(&prose.html(&plain));
    out
}

fn verdict_class(v: Verdict) -> &'static str {
    match v {
        Verdict::Certified => "certified",
        Verdict::Refuted => "refuted",
        Verdict::Unproved => "unproved",
        Verdict::Given => "given",
    }
}

/// `rhs of 1.9 = …`: the side in words with a link, then the formula.
fn side_statement(prose: &Prose<'_>, math: &MathMl<'_>, of: &str, text: &str) -> String {
    let Some(rest) = text.strip_prefix(of) else {
        return prose.html(text);
    };
    let words = match of.split_once(" of ") {
        Some(("lhs", id)) => format!("the left side of {}", step_link(id)),
        Some(("rhs", id)) => format!("the right side of {}", step_link(id)),
        _ => escape(of),
    };
    let formula = rest
        .strip_prefix(" = ")
        .and_then(|f| display_formula(prose, math, f));
    match formula {
        Some(f) => format!("{words} equals{f}"),
        None => format!("{words}{}", prose.html(rest)),
    }
}

/// `text`, a whole expression (or factors joined by ` · `), as a display
/// formula, or `None` when it does not parse.
fn display_formula(prose: &Prose<'_>, math: &MathMl<'_>, text: &str) -> Option<String> {
    let factors: Option<Vec<Node>> = split_top_level(text, " · ")
        .iter()
        .map(|f| prose.node(f))
        .collect();
    Some(math.display_factors(&factors?, text))
}

/// `text` split at `separator` outside parentheses.
fn split_top_level<'t>(text: &'t str, separator: &str) -> Vec<&'t str> {
    let mut parts = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        if depth == 0 && rest.starts_with(separator) {
            parts.push(&text[start..i]);
            i += separator.len();
            start = i;
            continue;
        }
        let c = rest.chars().next().expect("not at the end");
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            _ => {}
        }
        i += c.len_utf8();
    }
    parts.push(&text[start..]);
    parts
}

impl StepView {
    fn new(
        report: &StepReport,
        relation: &crate::syntax::ast::Relation,
        math: &MathMl<'_>,
        prose: &Prose<'_>,
        ids: &[&str],
    ) -> Self {
        let certificate = report.certificate.as_ref();
        let multiplier = certificate.map_or(String::new(), |c| {
            prose.formula(&format!(
                "{} {}",
                c.multiplier.expression, c.multiplier.sign
            ))
        });
        let because = certificate.map_or(String::new(), |c| facts(prose, &c.multiplier.because));
        let conditions = report
            .conditions
            .iter()
            .map(|c| {
                let formula = linked(prose, &format!("{} {}", c.expression, c.requirement), ids);
                if c.holds {
                    formula
                } else {
                    format!("{formula} <strong>(not certified)</strong>")
                }
            })
            .collect();
        let counterexample = report.counterexample.as_ref().map_or(String::new(), |c| {
            let point: Vec<String> = c
                .values
                .iter()
                .map(|(name, value)| prose.formula(&format!("{name} = {value}")))
                .collect();
            format!(
                "{}: {} = {}, {} = {}. {}",
                point.join(", "),
                "lhs",
                prose.formula(&c.lhs),
                "rhs",
                prose.formula(&c.rhs),
                prose.html(&c.explanation)
            )
        });
        let dimension = match (&report.dimension.dimension, &report.dimension.mismatch) {
            (_, Some(m)) if !report.dimension.consistent => {
                format!("<strong>{}</strong>", prose.html(m))
            }
            (Some(d), _) => format!("[{}] on both sides ✓", units_html(d)),
            _ => String::new(),
        };
        StepView {
            mathml: math.relation(relation),
            verdict_class: verdict_class(report.verdict),
            rule: rule(prose, &report.rule, ids),
            premises: report
                .premises
                .iter()
                .map(|p| step_link(p))
                .collect::<Vec<_>>()
                .join(", "),
            certificate: certificate.map_or(String::new(), |c| linked(prose, &c.identity, ids)),
            multiplier,
            because,
            conditions,
            reason: report
                .reason
                .as_deref()
                .map_or(String::new(), |r| linked(prose, r, ids)),
            counterexample,
            notes: report.notes.iter().map(|n| linked(prose, n, ids)).collect(),
            dimension,
            rests_on: crate::render::uncertified_premises_text(report)
                .map_or(String::new(), |t| linked(prose, &t, ids)),
            source_line: None,
        }
    }
}

/// A rule: `solve for V`, `substitute κ, V` name symbols, typeset even
/// when they are single letters; other rules are prose.
fn rule(prose: &Prose<'_>, rule: &str, ids: &[&str]) -> String {
    for verb in ["solve for ", "substitute "] {
        if let Some(names) = rule.strip_prefix(verb) {
            let names: Vec<&str> = names.split(", ").collect();
            if names.iter().all(|n| prose.node(n).is_some()) {
                let typeset: Vec<String> = names.iter().map(|n| prose.formula(n)).collect();
                return format!("{verb}{}", typeset.join(", "));
            }
        }
    }
    linked(prose, rule, ids)
}

/// Facts (`σ > 0`), each a formula, joined by commas.
fn facts(prose: &Prose<'_>, facts: &[String]) -> String {
    facts
        .iter()
        .map(|f| prose.formula(f))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `> 0, integer` for symbol `shown`: the relation as a formula about the
/// symbol, the rest as words.
fn domain(prose: &Prose<'_>, shown: &str, words: &str) -> String {
    let (first, rest) = words.split_once(", ").unwrap_or((words, ""));
    let relation = first.starts_with(['>', '<', '≥', '≤', '≠', '=']);
    let head = if relation {
        prose.formula(&format!("{shown} {first}"))
    } else {
        escape(first)
    };
    if rest.is_empty() {
        head
    } else {
        format!("{head}, {}", escape(rest))
    }
}

fn limit_view(l: &LimitReport, expected: &str, math: &MathMl<'_>, prose: &Prose<'_>) -> LimitView {
    let expansion = if l.expansion.is_empty() {
        String::new()
    } else {
        let terms: Vec<&str> = l.expansion.iter().map(|t| t.term.as_str()).collect();
        let series = format!("{} + …", terms.join(" + "));
        display_formula(prose, math, &series).unwrap_or_else(|| prose.html(&series))
    };
    LimitView {
        approach: prose.html(&l.approach),
        expected: expected.to_string(),
        statement: side_statement(prose, math, &l.of, &l.statement),
        expansion,
        reason: l.reason.as_deref().map_or(String::new(), |r| prose.html(r)),
        rows: l
            .convergence
            .iter()
            .map(|r| (number_html(&r.at), number_html(&r.error)))
            .collect(),
    }
}

/// Typesets the page's parts of `page`, whose derivation is `derivation`.
pub fn typeset(page: &super::Page, derivation: &Derivation) -> Typeset {
    let names: HashMap<String, String> = derivation
        .symbols
        .iter()
        .map(|s| (s.name.value.clone(), crate::check::setup::display_name(s)))
        .collect();
    let math = MathMl::new(&names);
    let prose = Prose::new(&math, &names);
    let report: &Report = &page.verify;
    let ids: Vec<&str> = report.steps.iter().map(|s| s.id.as_str()).collect();
    let steps = derivation
        .steps
        .iter()
        .zip(&report.steps)
        .map(|(s, r)| StepView {
            source_line: page.provenance.line_of_step(&r.id),
            ..StepView::new(r, &s.relation, &math, &prose, &ids)
        })
        .collect();
    let findings = report
        .findings
        .iter()
        .map(|f| FindingView {
            kind: finding_kind(f.kind),
            subject: linked(&prose, &f.subject, &ids),
            message: linked(&prose, &said_once(&f.message), &ids),
        })
        .collect();
    let inputs = if report.inputs.witness.is_empty() {
        linked(&prose, &report.inputs.explanation, &ids)
    } else {
        report
            .inputs
            .witness
            .iter()
            .map(|(name, value)| prose.formula(&format!("{name} = {value}")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let symbols = report
        .symbols
        .iter()
        .map(|y| SymbolView {
            display: format!(
                "<math alttext=\"{}\">{}</math>",
                escape(&y.name),
                symbol_markup(&y.display)
            ),
            assumed: domain(&prose, &y.display, &y.assumed),
            stated: domain(&prose, &y.display, &y.stated),
            dimension: units_html(&y.dimension),
        })
        .collect();
    let limits = report
        .limits
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let expected = derivation.limits.get(i).map_or_else(
                || prose.formula(&l.expected),
                |d| math.inline_display(&d.expected),
            );
            limit_view(l, &expected, &math, &prose)
        })
        .collect();
    let survivors = page.mutation.as_ref().map_or(Vec::new(), |m| {
        m.survivors
            .iter()
            .map(|s| SurvivorView {
                change: prose.html(&s.change),
                mutated: prose.display_relation(&s.mutated),
                why: linked(&prose, &s.why, &ids),
            })
            .collect()
    });
    Typeset {
        steps,
        findings,
        inputs,
        symbols,
        limits,
        survivors,
        captions: page
            .figures
            .iter()
            .map(|f| doi_links(&linked(&prose, &f.caption, &ids)))
            .collect(),
        trade_notes: page
            .trade
            .iter()
            .map(|r| prose.html(&in_words(&r.note)))
            .collect(),
        limits_settings: prose.html(&page.settings.limits),
    }
}

/// The "Stability of the scheme" section, its formulas typeset with the
/// derivation's symbol names.
pub fn stability(
    report: &crate::model::StabilityReport,
    figures: &[super::FigureRef],
    derivation: &Derivation,
) -> super::stability::StabilityView {
    let names: HashMap<String, String> = derivation
        .symbols
        .iter()
        .map(|s| (s.name.value.clone(), crate::check::setup::display_name(s)))
        .collect();
    let math = MathMl::new(&names);
    let prose = Prose::new(&math, &names);
    super::stability::view(report, figures, &prose)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reason_repeated_for_several_steps_is_said_once() {
        let m = "needs σ > 0 (without it: 1.8.4: cannot show X; 1.9: cannot show X; \
                 1.7: the rule fails: here). At σ = 0 …";
        assert_eq!(
            said_once(m),
            "needs σ > 0 (without it: cannot show X — at 1.8.4, 1.9; the rule fails: here — \
             at 1.7). At σ = 0 …"
        );
        // Nothing repeated, or not such a list: unchanged.
        for m in [
            "a (without it: 1.1: A; 1.2: B) b",
            "no list here",
            "(without it: broken",
        ] {
            assert_eq!(said_once(m), m);
        }
    }

    #[test]
    fn dois_become_links_without_their_punctuation() {
        assert_eq!(
            doi_links("J. (2022), doi 10.1016/j.jcp.2022.111128; next"),
            "J. (2022), doi <a href=\"https://doi.org/10.1016/j.jcp.2022.111128\">\
             10.1016/j.jcp.2022.111128</a>; next"
        );
        assert_eq!(doi_links("no identifier"), "no identifier");
    }
}
