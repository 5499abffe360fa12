//! The mutation report as plain text: a summary line (the score, with what
//! was sampled), a table per operator and per step, then every survivor,
//! misses first.

use super::report::{MutationReport, SurvivorClass, Tally, PASS_SCORE};
use std::fmt::Write;

/// Render `report` for a terminal (no colour).
pub fn render(report: &MutationReport) -> String {
    let mut out = String::new();
    if let Some(t) = &report.title {
        let _ = writeln!(out, "{t}: mutation self-test");
    }
    let _ = writeln!(
        out,
        "score {:.1}% (pass at {:.0}%) on {}: {} caught, {} equivalent, {} unconstrained, {} \
         implied, {} missed",
        report.score * 100.0,
        PASS_SCORE * 100.0,
        report.sampled(),
        report.caught,
        report.equivalent,
        report.unconstrained,
        report.implied,
        report.missed,
    );
    if let Some(s) = &report.schemes {
        let _ = writeln!(
            out,
            "schemes: score {:.1}% (pass at {:.0}%) on all {} mutants of the update relations: \
             {} caught ({} of them refused or unproved), {} equivalent, {} same limit, {} \
             missed, {} wrong certificates",
            s.score * 100.0,
            PASS_SCORE * 100.0,
            s.mutants,
            s.caught,
            s.refused,
            s.equivalent,
            s.same_limit,
            s.missed,
            s.wrong_certificates
        );
        for v in &s.survivors {
            let _ = writeln!(
                out,
                "  {} in scheme \"{}\", update {}: {} ({}): {} → {}",
                v.class, v.scheme, v.update, v.change, v.operator, v.mutated, v.result
            );
        }
    }
    if !report.baseline_certified {
        let _ = writeln!(
            out,
            "warning: the derivation itself is not certified; mutants are judged against it \
             as it is"
        );
    }
    out.push('\n');
    let operators: Vec<(&Tally, Option<usize>)> =
        report.by_operator.iter().map(|t| (t, None)).collect();
    table(&mut out, "operator", &operators);
    out.push('\n');
    let steps: Vec<(&Tally, Option<usize>)> = report
        .by_step
        .iter()
        .map(|t| (&t.counts, Some(t.caught_here)))
        .collect();
    table(&mut out, "step", &steps);

    for class in [
        SurvivorClass::Missed,
        SurvivorClass::Unconstrained,
        SurvivorClass::Implied,
        SurvivorClass::Equivalent,
    ] {
        let list: Vec<_> = report
            .survivors
            .iter()
            .filter(|s| s.class == class)
            .collect();
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(out, "\nSurvivors: {} ({})", class.name(), list.len());
        for s in list {
            let _ = writeln!(
                out,
                "- step {} [{}] {}",
                s.step,
                s.operator.name(),
                s.change
            );
            let _ = writeln!(out, "    mutated: {}", s.mutated);
            let _ = writeln!(out, "    why: {}", s.why);
        }
    }
    let alarms: Vec<_> = report
        .caught_details
        .iter()
        .filter(|c| c.equivalent.is_some() && c.caught_at.iter().any(|a| a.dimension.is_none()))
        .collect();
    if !alarms.is_empty() {
        let _ = writeln!(
            out,
            "\nRejected although equivalent (the checker refuses a correct step): {}",
            alarms.len()
        );
        for c in alarms {
            let at: Vec<&str> = c.caught_at.iter().map(|a| a.step.as_str()).collect();
            let _ = writeln!(
                out,
                "- step {} [{}] {}",
                c.step,
                c.operator.name(),
                c.change
            );
            let _ = writeln!(out, "    mutated: {}", c.mutated);
            let _ = writeln!(
                out,
                "    flagged at {}; equivalent: {}",
                at.join(", "),
                c.equivalent.as_deref().unwrap_or_default()
            );
        }
    }
    if report.missed == 0 {
        out.push_str("\nno mutant was missed\n");
    }
    out
}

/// One row per tally; the last column (catches made at the row's step) only
/// when the rows have it.
fn table(out: &mut String, heading: &str, rows: &[(&Tally, Option<usize>)]) {
    let width = rows
        .iter()
        .map(|(r, _)| r.name.chars().count())
        .chain([heading.len()])
        .max()
        .unwrap_or(0);
    let here = rows.iter().any(|(_, h)| h.is_some());
    let _ = writeln!(
        out,
        "{heading:<width$}  mutants  caught  equivalent  unconstrained  implied  missed{}",
        if here { "  caught here" } else { "" }
    );
    for (r, h) in rows {
        let _ = write!(
            out,
            "{:<width$}  {:>7}  {:>6}  {:>10}  {:>13}  {:>7}  {:>6}",
            r.name, r.mutants, r.caught, r.equivalent, r.unconstrained, r.implied, r.missed
        );
        match h {
            Some(h) => {
                let _ = writeln!(out, "  {h:>11}");
            }
            None => out.push('\n'),
        }
    }
}
