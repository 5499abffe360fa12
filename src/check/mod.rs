//! Certifying a derivation step by step.
pub mod report;
pub mod setup;
pub mod counterexample;
pub mod step;
