//! Layer 1: grammar text to syntax tree, diagnostics with spans, the formatter.
//!
//! Knows nothing of the catalogue or the machine.

pub mod ast;
pub mod diagnostic;
pub mod span;

pub use diagnostic::{Diagnostic, Label, Severity, TraceStep};
pub use span::{SourceFile, Span};
