//! Layer 1: grammar text to syntax tree, diagnostics with spans, the formatter.
//!
//! Knows nothing of the catalogue or the machine.

// A `Diagnostic` is the error value the API promises; errors are rare, so its size is no cost.
#![allow(clippy::result_large_err)]

pub mod ast;
mod build;
pub mod diagnostic;
mod format;
mod parser;
mod print;
pub mod render;
mod same;
pub mod span;
mod syntax_error;

pub use diagnostic::{
    Diagnostic, Label, MAX_PER_CODE, NOT_UTF8_HELP, READ_ERROR, SYNTAX_ERROR, Severity, TraceStep,
    limit_per_code,
};
pub use format::format;
pub use parser::parse;
pub use span::{ReadError, SourceFile, Span};
pub use syntax_error::is_keyword;
