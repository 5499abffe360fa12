//! The checker's report as text for a terminal.
//!
//! One block per step (a header line with id, ⇔/⇒, verdict and rule, then the
//! relation and what certifies it), followed by the findings and the limits.
//! Colour is optional and only ever added around words, so the plain output
//! is the same text.

use crate::check::{FindingKind, InputsReport, InputsStatus, Report, StepReport, Verdict};
use std::fmt::Write;

struct Style {
    color: bool,
}

impl Style {
    fn paint(&self, code: &str, text: &str) -> String {
        if self.color {
            format!("\x1b[{code}m{text}\x1b[0m")
        } else {
            text.to_string()
        }
    }
    fn verdict(&self, v: Verdict) -> String {
        let (code, word) = match v {
            Verdict::Certified => ("32", "certified"),
            Verdict::Refuted => ("31;1", "REFUTED"),
            Verdict::Unproved => ("33;1", "UNPROVED"),
            Verdict::Given => ("2", "given"),
        };
        self.paint(code, &format!("{word:<9}"))
    }
}

/// Counts of verdicts: certified, refuted, unproved, given.
pub fn verdict_counts(report: &Report) -> (usize, usize, usize, usize) {
    let count = |v| report.steps.iter().filter(|s| s.verdict == v).count();
    (
        count(Verdict::Certified),
        count(Verdict::Refuted),
        count(Verdict::Unproved),
        count(Verdict::Given),
    )
}

/// The line saying which uncertified steps `s` rests on, if any: a wrong
/// step's consequences are read in its light.
pub fn uncertified_premises_text(s: &StepReport) -> Option<String> {
    if s.uncertified_premises.is_empty() {
        return None;
    }
    let list: Vec<String> = s
        .uncertified_premises
        .iter()
        .map(|p| {
            let verdict = match p.verdict {
                Verdict::Refuted => "refuted",
                _ => "unproved",
            };
            format!("{} ({verdict})", p.id)
        })
        .collect();
    let ids: Vec<&str> = s
        .uncertified_premises
        .iter()
        .map(|p| p.id.as_str())
        .collect();
    let (it, them) = if ids.len() == 1 {
        ("it", ids[0].to_string())
    } else {
        ("them", ids.join(", "))
    };
    Some(match s.verdict {
        Verdict::Certified => format!(
            "premise not certified: {}; this step follows from {it}, but holds only if {them} \
             does",
            list.join(", ")
        ),
        _ => format!(
            "premise not certified: {}; this step was judged against {them} as written: \
             fix {them} first",
            list.join(", ")
        ),
    })
}

/// One step's block, as in the report (for other sections that show steps).
pub fn render_step(s: &StepReport, color: bool) -> String {
    let mut out = String::new();
    step_block(&mut out, &Style { color }, s);
    out
}

fn step_block(out: &mut String, st: &Style, s: &StepReport) {
    let arrow = s.implication.map_or(" ", |i| i.arrow());
    let from = if s.premises.is_empty() {
        String::new()
    } else {
        format!("  (from {})", s.premises.join(", "))
    };
    let _ = writeln!(
        out,
        "{:<10} {}  {}  {}{}",
        st.paint("1", &s.id),
        arrow,
        st.verdict(s.verdict),
        s.rule,
        st.paint("2", &from)
    );
    let _ = writeln!(out, "{:13}{}", "", s.relation);
    if let Some(c) = &s.certificate {
        if c.multiplier.expression != "1" {
            let because = if c.multiplier.because.is_empty() {
                String::new()
            } else {
                format!(" because {}", c.multiplier.because.join(", "))
            };
            let _ = writeln!(
                out,
                "{:13}multiplier {} {}{}",
                "", c.multiplier.expression, c.multiplier.sign, because
            );
        }
    }
    let conditions: Vec<String> = s
        .conditions
        .iter()
        .map(|c| {
            format!(
                "{} {}{}",
                c.expression,
                c.requirement,
                if c.holds { "" } else { " (not certified)" }
            )
        })
        .collect();
    if !conditions.is_empty() {
        let _ = writeln!(out, "{:13}conditions: {}", "", conditions.join("; "));
    }
    if let Some(r) = &s.reason {
        let _ = writeln!(out, "{:13}{}", "", st.paint("33", &format!("why: {r}")));
    }
    if let Some(cx) = &s.counterexample {
        let values: Vec<String> = cx
            .values
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        let _ = writeln!(
            out,
            "{:13}{}",
            "",
            st.paint("31", &format!("counterexample: {}", values.join(", ")))
        );
        let _ = writeln!(
            out,
            "{:13}  lhs = {}, rhs = {}; {}",
            "", cx.lhs, cx.rhs, cx.explanation
        );
    }
    for n in &s.notes {
        let _ = writeln!(out, "{:13}note: {}", "", n);
    }
    if let Some(text) = uncertified_premises_text(s) {
        let _ = writeln!(out, "{:13}{}", "", st.paint("33", &text));
    }
    let dim = match (&s.dimension.dimension, &s.dimension.mismatch) {
        (Some(d), _) => format!("dimension [{d}] ✓"),
        (None, Some(m)) => st.paint("31", &format!("dimension mismatch: {m}")),
        _ => String::new(),
    };
    let numeric = s.numeric.as_ref().map_or(String::new(), |n| {
        if n.points == 0 {
            "; numeric check not evaluated (no point drawn where the step is defined and the assumptions hold)".to_string()
        } else {
            format!(
                "; numeric {} ({} points, {} bits)",
                if n.agrees { "agrees" } else { "DISAGREES" },
                n.points,
                n.precision
            )
        }
    });
    let _ = writeln!(
        out,
        "{:13}{}",
        "",
        st.paint("2", &format!("{dim}{numeric}"))
    );
}

/// One line on whether the inputs hold together, with the witness point.
fn inputs_block(out: &mut String, st: &Style, inputs: &InputsReport) {
    let head = match inputs.status {
        InputsStatus::Consistent => st.paint("32", "inputs consistent"),
        InputsStatus::Inconsistent => st.paint("31;1", "INPUTS INCONSISTENT"),
        InputsStatus::NotShown => st.paint("33;1", "inputs not shown consistent"),
    };
    if inputs.witness.is_empty() {
        let _ = writeln!(out, "\n{head}: {}", inputs.explanation);
        return;
    }
    let point: Vec<String> = inputs
        .witness
        .iter()
        .map(|(name, value)| format!("{name} = {value}"))
        .collect();
    let _ = writeln!(
        out,
        "\n{head}: every given step and assumption holds at {}",
        point.join(", ")
    );
}

/// The whole report as text.
pub fn render_report(report: &Report, color: bool) -> String {
    let st = Style { color };
    let mut out = String::new();
    let (certified, refuted, unproved, given) = verdict_counts(report);
    if let Some(t) = &report.title {
        let _ = writeln!(out, "{}", st.paint("1", t));
    }
    let _ = writeln!(
        out,
        "{} steps: {certified} certified, {refuted} refuted, {unproved} unproved, {given} given\n",
        report.steps.len()
    );
    for s in &report.steps {
        step_block(&mut out, &st, s);
    }
    inputs_block(&mut out, &st, &report.inputs);
    if let Some(r) = &report.result {
        let _ = match &r.reason {
            None => writeln!(
                out,
                "{}: {} ({}), of {}",
                st.paint("32", "result"),
                r.of,
                r.relation,
                r.inputs.join(", ")
            ),
            Some(why) => writeln!(
                out,
                "{}: {}: {why}",
                st.paint("31;1", "RESULT NOT CERTIFIED"),
                r.of
            ),
        };
    }
    if !report.findings.is_empty() {
        let _ = writeln!(out, "\n{}", st.paint("1", "Findings"));
        for f in &report.findings {
            let tag = match f.kind {
                FindingKind::Unstated => "unstated condition",
                FindingKind::Dimension => "dimension",
                FindingKind::OneWay => "one-way step",
                FindingKind::Unused => "unused",
                FindingKind::Internal => "INTERNAL ERROR",
                FindingKind::Inputs => "inputs",
                FindingKind::Stability => "stability",
            };
            let _ = writeln!(
                out,
                "- [{}] {}: {}",
                tag,
                st.paint("1", &f.subject),
                f.message
            );
        }
    }
    if !report.limits.is_empty() {
        let _ = writeln!(out, "\n{}", st.paint("1", "Limits"));
        for l in &report.limits {
            let mark = if l.certified {
                st.paint("32", "certified")
            } else {
                st.paint("33;1", "not certified")
            };
            let _ = writeln!(
                out,
                "- {} ({}, {}): {}",
                st.paint("1", &l.name),
                l.of,
                l.approach,
                mark
            );
            if !l.statement.is_empty() {
                let _ = writeln!(out, "    {}", l.statement);
            }
            if !l.expansion.is_empty() {
                let terms: Vec<String> = l.expansion.iter().map(|t| t.term.clone()).collect();
                let _ = writeln!(
                    out,
                    "    expansion: {} + …",
                    terms.join(" + ").replace("+ -", "- ")
                );
            }
            if let Some(r) = &l.reason {
                let _ = writeln!(out, "    why: {r}");
            }
            for row in &l.convergence {
                let _ = writeln!(
                    out,
                    "    at {:<10} {} = {:<12} observed order {}",
                    row.at,
                    l.error_measure,
                    row.error,
                    row.observed_order.map_or("–".into(), |o| format!("{o:.2}"))
                );
            }
        }
    }
    let closing = if report.inputs.status == InputsStatus::Inconsistent {
        st.paint(
            "31;1",
            "the inputs are inconsistent: whatever is derived from them is vacuous",
        )
    } else if report.all_certified() {
        st.paint("32;1", "every derived step is certified")
    } else if report.limits.iter().any(|l| !l.certified)
        && report
            .steps
            .iter()
            .all(|s| matches!(s.verdict, Verdict::Certified | Verdict::Given))
    {
        st.paint(
            "31;1",
            "every derived step is certified, but a declared limit is not",
        )
    } else {
        st.paint("31;1", "some steps are not certified")
    };
    let _ = writeln!(out, "\n{closing}");
    out
}
