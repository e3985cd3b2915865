//! What a diagnostic code means: [`CodeInfo`], the entry of `gazegrammar check --explain CODE`
//! and of the README's code tables, and the grammar layer's own codes (`E001`, `E002`). The
//! catalogue (`E010`–`E029`) and the machine (`E030`–`E099`, `W001`–`W099`) keep their tables
//! beside their codes.

use super::diagnostic::{READ_ERROR, SYNTAX_ERROR, Severity};

/// One entry of a code table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CodeInfo {
    /// The code, e.g. `E042`.
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// A short title.
    pub title: &'static str,
    /// One line on what it means and what to do.
    pub explanation: &'static str,
}

impl CodeInfo {
    /// An error's entry.
    pub const fn error(
        code: &'static str,
        title: &'static str,
        explanation: &'static str,
    ) -> CodeInfo {
        CodeInfo {
            code,
            severity: Severity::Error,
            title,
            explanation,
        }
    }

    /// A warning's entry.
    pub const fn warning(
        code: &'static str,
        title: &'static str,
        explanation: &'static str,
    ) -> CodeInfo {
        CodeInfo {
            code,
            severity: Severity::Warning,
            title,
            explanation,
        }
    }
}

/// The grammar layer's codes.
pub const CODES: &[CodeInfo] = &[
    CodeInfo::error(
        SYNTAX_ERROR,
        "syntax error",
        "the grammar does not parse: the file, line and column of the offending token, what was expected there and a hint (a misspelt keyword, a keyword used as a name, `0,8` or `5s`)",
    ),
    CodeInfo::error(
        READ_ERROR,
        "cannot read a file",
        "a file cannot be read, or is not UTF-8 (placed at its first bad byte, saying what is wrong with it)",
    ),
];
