//! Reading derivation files: lexer, parser, name resolution, diagnostics.
//!
//! (The grammar is written here when the parser lands.)

pub mod ast;
pub mod diagnostic;
pub mod span;
pub mod display;
