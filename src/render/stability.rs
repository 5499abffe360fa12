//! The stability section of `dtcheck verify` as text: for each scheme its
//! amplification matrix, characteristic polynomial, Jury conditions, the
//! certified chain (rendered like the note's steps), the conclusion, the
//! comparison with the derivation's result and the MPFR evidence.

use super::terminal::render_step;
use crate::model::{Conclusion, StabilityReport};
use std::fmt::Write;

fn bold(color: bool, s: &str) -> String {
    if color {
        format!("\x1b[1m{s}\x1b[0m")
    } else {
        s.to_string()
    }
}

/// The section as text.
pub fn render_stability(report: &StabilityReport, color: bool) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "\n{}", bold(color, "Stability of the schemes"));
    for s in &report.schemes {
        let _ = writeln!(
            out,
            "\n{} (state {}; bound on {})",
            bold(color, &format!("scheme \"{}\"", s.name)),
            s.state.join(", "),
            s.variable
        );
        for (i, row) in s.matrix.iter().enumerate() {
            let _ = writeln!(out, "    G row {}: [{}]", i + 1, row.join(",  "));
        }
        if !s.characteristic_polynomial.is_empty() {
            let _ = writeln!(
                out,
                "    det(lambda*I - G) = {}   (Cayley–Hamilton p(G) = 0: {})",
                s.characteristic_polynomial,
                if s.cayley_hamilton {
                    "verified exactly"
                } else {
                    "NOT verified"
                }
            );
        }
        for c in &s.conditions {
            let what = match (c.outcome.as_str(), &c.bound) {
                ("bound", Some(b)) => format!("{} <= {b}", s.variable),
                ("always", _) => "holds for every admissible value".to_string(),
                ("never", _) => "holds for no admissible value".to_string(),
                _ => "unproved".to_string(),
            };
            let mark = if c.certified { "certified" } else { "UNPROVED" };
            let _ = writeln!(
                out,
                "    Jury {}: {what}  [{mark}; steps {}]",
                c.name,
                c.steps.join(", ")
            );
        }
        let _ = writeln!(out, "  chain:");
        for step in &s.steps {
            for line in render_step(step, color).lines() {
                let _ = writeln!(out, "  {line}");
            }
        }
        let conclusion = match (s.conclusion, s.certified) {
            (Conclusion::Bounded, true) => format!(
                "certified: stable (every root of det(lambda*I - G) in the closed unit disc) exactly when {}",
                s.bound.clone().unwrap_or_default()
            ),
            (Conclusion::StableForAll, true) => format!("certified: stable for every {} > 0", s.variable),
            (Conclusion::UnstableForAll, true) => format!("certified: unstable for every {} > 0", s.variable),
            _ => format!("unproved: {}", s.reason.clone().unwrap_or_default()),
        };
        let _ = writeln!(out, "  => {}", bold(color, &conclusion));
        for n in &s.notes {
            let _ = writeln!(out, "     note: {n}");
        }
        if let Some(c) = &s.comparison {
            let _ = writeln!(out, "  against the result ({}):", c.result);
            for l in &c.limits {
                let _ = writeln!(
                    out,
                    "    as {}: scheme ~ {}, result ~ {} ({}); ratio scheme/result → {}{}{}",
                    l.approach,
                    l.scheme_leading,
                    l.result_leading,
                    if l.certified {
                        "both certified"
                    } else {
                        "NOT certified"
                    },
                    l.ratio,
                    l.coincide_when
                        .as_ref()
                        .map_or(String::new(), |w| format!(", equal for {w}")),
                    match (&l.result_is, l.ratio_at_point) {
                        (Some(w), Some(r)) if r.is_finite() && r > 0.0 =>
                            format!("; at the point: {r:.4} (the result is {w})"),
                        (Some(w), _) => format!(" (the result is {w})"),
                        _ => String::new(),
                    }
                );
            }
            if !c.table.is_empty() {
                let _ = writeln!(
                    out,
                    "    {:>11} {:>11} {:>13} {:>13} {:>9}",
                    "at", "Z", "scheme", "result", "ratio"
                );
                for r in &c.table {
                    let _ = writeln!(
                        out,
                        "    {:>11} {:>11} {:>13.5e} {:>13.5e} {:>9.4}",
                        r.at,
                        r.z.map_or("–".to_string(), |z| format!("{z:.3e}")),
                        r.scheme,
                        r.result,
                        r.ratio
                    );
                }
            }
        }
        if let Some(e) = &s.evidence {
            let _ =
                writeln!(
                out,
                "  evidence ({} bits): bound = {}; spectral radius there = {} (|ρ − 1| = {}: {})",
                e.precision,
                e.bound,
                e.spectral_radius_at_bound,
                e.deviation,
                if e.radius_is_one { "1 to the working precision" } else { "NOT 1" }
            );
            for it in &e.iterations {
                let _ = writeln!(
                    out,
                    "    at ({}) × bound = {}: ρ = {}, |x_N|/|x_0| = {} after N = 2^{} steps: {}",
                    it.factor, it.value, it.spectral_radius, it.growth, it.log2_steps, it.behaviour
                );
            }
        }
    }
    if let Some(sentence) = &report.accuracy {
        let _ = writeln!(out, "\n{sentence}");
    }
    if !report.findings.is_empty() {
        let _ = writeln!(out, "\n{}", bold(color, "Stability findings"));
        for f in &report.findings {
            let _ = writeln!(
                out,
                "- [stability] {}: {}",
                bold(color, &f.subject),
                f.message
            );
        }
    }
    out
}
