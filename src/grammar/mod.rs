//! Layer 1: grammar text to syntax tree, diagnostics with spans, the formatter.
//!
//! Knows nothing of the catalogue or the machine.

pub mod ast;
pub mod diagnostic;
mod parser;
mod same;
pub mod span;
mod syntax_error;

pub use diagnostic::{Diagnostic, Label, Severity, TraceStep};
pub use parser::parse;
pub use span::{SourceFile, Span};
pub use syntax_error::{SYNTAX_ERROR, is_keyword};
