//! The plain-text rendering of [`SceneReport`]s for the terminal: a header
//! per scene, a table of Δt per spacing with the regime and the terms that
//! matter, and a table of the published criteria as ratios to the note.
//! Timings appear only when they were measured, so unmeasured output is
//! reproducible.

use super::report::{SceneReport, FULL_FORMULA};
use std::fmt::Write;

fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if x.is_finite() {
        format!("{x:.3e}")
    } else {
        "inf".to_string()
    }
}

/// A short number: shortest round-trip form for table data.
fn short(x: f64) -> String {
    crate::criterion::shortest_f64(x)
}

/// Renders the reports one after the other.
pub fn render_text(reports: &[SceneReport]) -> String {
    let mut out = String::new();
    for (i, report) in reports.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        render_one(&mut out, report);
    }
    // Column padding leaves trailing blanks; nobody wants them in a diff.
    let mut trimmed: String = out
        .lines()
        .map(|l| l.trim_end().to_string() + "\n")
        .collect();
    if trimmed.is_empty() {
        trimmed.push('\n');
    }
    // Scene names come from files (TOML strings may hold escapes of control
    // characters): nothing reaches a terminal that could act on it.
    crate::render::printable(&trimmed).into_owned()
}

fn render_one(out: &mut String, r: &SceneReport) {
    let s = &r.scene;
    let f = &s.fluid;
    let _ = writeln!(out, "Scene: {}", s.name);
    let _ = writeln!(
        out,
        "  fluid       {}: σ = {} N/m, ρ = {} kg/m³, η = {} Pa·s",
        f.label,
        short(f.sigma),
        short(f.rho),
        short(f.eta)
    );
    let _ = writeln!(out, "  source      {}", f.source);
    for o in &f.overrides {
        let _ = writeln!(
            out,
            "  override    {} = {} given in the scene replaces the table's {}",
            o.key,
            short(o.given),
            short(o.table)
        );
    }
    let sc = &s.scheme;
    let _ = write!(
        out,
        "  scheme      A = {}, B = {}, C = {}, {}-D (ν = {})",
        short(sc.a),
        short(sc.b),
        short(sc.c),
        sc.dimensions,
        r.nu
    );
    match r.equivalent_gv {
        Some(k) => {
            let _ = writeln!(
                out,
                "; as Galusinski–Vigneaux c₁ = AB/ν = {}, c₂ = ABC/ν = {}",
                short(k.c1),
                short(k.c2)
            );
        }
        None => out.push('\n'),
    }
    let _ = writeln!(out, "  tolerance   {:e} (relative, on Δt)", s.tolerance);
    if let Some(reason) = &r.no_limit {
        let _ = writeln!(out, "  result      {reason}");
    } else {
        let a = &r.arithmetic;
        let _ = writeln!(out, "  arithmetic  {}: {}", a.chosen, a.reason);
        let timed = a.candidates.iter().any(|c| c.ns_per_eval.is_some());
        for c in &a.candidates {
            let mark = if c.chosen { "*" } else { " " };
            let cost = match c.ns_per_eval {
                Some(ns) => format!("  {ns:>8.1} ns/eval"),
                None if timed => "         —".to_string(),
                None => String::new(),
            };
            let _ = writeln!(
                out,
                "    {mark} {:<10} bound {:.1e}{}{cost}   {}",
                c.candidate.arithmetic.to_string(),
                c.candidate.error_bound,
                if c.candidate.sufficient {
                    "  meets"
                } else {
                    "  short"
                },
                c.candidate.justification
            );
        }
        let _ = writeln!(out, "  regimes     {}", r.regime_thresholds);
    }
    out.push('\n');

    if r.no_limit.is_none() {
        // Δt carries as many digits as the tolerance justifies: size its column to them.
        let w = r
            .points
            .iter()
            .filter_map(|p| p.note.as_ref())
            .map(|n| n.dt_text.chars().count())
            .fold(12, usize::max);
        let _ = writeln!(
            out,
            "  {:<10}  {:<w$}  {:<10}  {:<9}  {:<10}  {:<10}  sufficient",
            "H (m)", "Δt (s)", "Z", "regime", "1 − √c/Δt", "1 − b/Δt"
        );
        for p in &r.points {
            let Some(n) = &p.note else { continue };
            let _ = writeln!(
                out,
                "  {:<10}  {:<w$}  {:<10}  {:<9}  {:<10}  {:<10}  {}",
                sci(p.h),
                n.dt_text,
                sci(n.z),
                n.regime,
                sci(n.capillary_only.relative_difference),
                sci(n.viscous_only.relative_difference),
                n.sufficient_formula
            );
        }
        let cap = r
            .points
            .iter()
            .filter_map(|p| p.note.as_ref())
            .filter(|n| n.capillary_only.suffices)
            .count();
        let visc = r
            .points
            .iter()
            .filter_map(|p| p.note.as_ref())
            .filter(|n| n.viscous_only.suffices && !n.capillary_only.suffices)
            .count();
        let total = r.points.len();
        let full = total - cap - visc;
        let _ = writeln!(
            out,
            "  terms: 1 − √c/Δt = 1 − 1/(Z + √(Z²+1)) ≤ Z; 1 − b/Δt = 1/(Z + √(Z²+1))² ≤ 1/(4Z²)"
        );
        if cap > 0 {
            let worst = max_of(
                r,
                |n| n.capillary_only.suffices,
                |n| n.capillary_only.relative_difference,
            );
            let _ = writeln!(
                out,
                "  at {cap} of {total} spacing(s) the viscous term is negligible: the capillary bound √c suffices \
                 (relative difference at most {} ≤ Z, below the tolerance)",
                sci(worst)
            );
        }
        if visc > 0 {
            let worst = max_of(
                r,
                |n| n.viscous_only.suffices && !n.capillary_only.suffices,
                |n| n.viscous_only.relative_difference,
            );
            let _ = writeln!(
                out,
                "  at {visc} of {total} spacing(s) the capillary term is negligible: the viscous bound b suffices \
                 (relative difference at most {} ≤ 1/(4Z²), below the tolerance)",
                sci(worst)
            );
        }
        if full > 0 {
            let _ = writeln!(
                out,
                "  at {full} of {total} spacing(s) both terms matter at this tolerance: Δt = {FULL_FORMULA}"
            );
        }
    } else {
        let hs: Vec<String> = r.points.iter().map(|p| sci(p.h)).collect();
        let _ = writeln!(out, "  H (m): {}; Δt: no limit", hs.join(", "));
    }
    out.push('\n');

    stability_table(out, r);

    let Some(first) = r.points.first() else {
        return;
    };
    let _ = write!(out, "  published   {:<10}", "H (m)");
    for (i, _) in first.published.iter().enumerate() {
        let _ = write!(out, "  [{}] {:<18}", i + 1, "Δt (s) ×note");
    }
    out.push('\n');
    for p in &r.points {
        let _ = write!(out, "              {:<10}", sci(p.h));
        for v in &p.published {
            let dt = match (v.dt, v.status) {
                (Some(dt), _) => sci(dt),
                (None, "no_limit") => "no limit".to_string(),
                // overflow, underflow: never a number that looks right.
                (None, status) => status.to_string(),
            };
            let ratio = v
                .ratio_to_note
                .map_or("—".to_string(), |x| format!("{x:.3}"));
            let _ = write!(out, "  {:<22}", format!("{dt} {ratio}"));
        }
        out.push('\n');
    }
    for (i, v) in first.published.iter().enumerate() {
        let _ = writeln!(
            out,
            "  [{}] {}: {}; {}",
            i + 1,
            v.label,
            v.formula,
            v.source
        );
    }
    let _ = writeln!(
        out,
        "  (free surface: the outer phase has zero density and viscosity; ×note = criterion / note's Δt)"
    );
}

/// The scheme's stability limit beside the note's Δt, and the
/// recommended step, per spacing.
fn stability_table(out: &mut String, r: &SceneReport) {
    let Some(scheme) = r.points.iter().find_map(|p| p.stability.as_ref()) else {
        return;
    };
    let s = &r.scene;
    let _ = writeln!(
        out,
        "  stability   position update `{}`: {} (exact limit certified by `dtcheck verify`); \
         recommended = {} × the smaller step",
        s.position_update.as_str(),
        scheme.scheme,
        short(s.safety)
    );
    let _ = writeln!(
        out,
        "              {:<10}  {:<13} {:<13} {:<12} {:<13} limited by",
        "H (m)", "Δt (s)", "stable (s)", "Δt/stable", "recommended"
    );
    for p in &r.points {
        if let (Some(n), Some(st)) = (&p.note, &p.stability) {
            let _ = writeln!(
                out,
                "              {:<10}  {:<13} {:<13} {:<12} {:<13} {}",
                sci(p.h),
                sci(n.dt),
                st.dt_stable.map_or("none".to_string(), sci),
                st.note_over_stable
                    .map_or("—".to_string(), |x| format!("{x:.4}")),
                st.recommended.map_or("none".to_string(), sci),
                if st.dt_stable.is_none() {
                    "unstable for every Δt > 0: choose another position update"
                } else {
                    st.limited_by
                }
            );
        }
    }
    out.push('\n');
}

fn max_of(
    r: &SceneReport,
    which: impl Fn(&super::report::NoteBound) -> bool,
    value: impl Fn(&super::report::NoteBound) -> f64,
) -> f64 {
    r.points
        .iter()
        .filter_map(|p| p.note.as_ref())
        .filter(|n| which(n))
        .map(value)
        .fold(0.0, f64::max)
}
