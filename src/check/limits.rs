//! Limits of a step's side (placeholder until the series engine lands).
use super::report::LimitReport;
use super::setup::Setup;
use super::Options;
use crate::syntax::ast::LimitDecl;

/// Check one declared limit.
pub fn check_limit(setup: &mut Setup<'_>, l: &LimitDecl, options: &Options) -> LimitReport {
    let _ = (setup, options);
    LimitReport {
        name: l.name.value.clone(),
        of: l.step.value.clone(),
        approach: l.variable.value.clone(),
        expected: l.expected.to_string(),
        certified: false,
        statement: String::new(),
        expansion: Vec::new(),
        error_order: None,
        convergence: Vec::new(),
        reason: Some("not yet computed".into()),
    }
}
