//! URScript as `ursim` runs it: a bounded lexer and parser for the subset real external-control
//! programs use (`def`, threads, `while`, `if`/`elif`/`else`, variables, `run`/`kill`, `sync`,
//! motions, registers, `textmsg`), and an interpreter that runs the program's threads on the
//! controller's 2 ms steps, as a controller does.

pub mod ast;
pub mod lexer;
mod lower;
pub mod parser;
pub mod runtime;

pub use parser::parse_script;

use thiserror::Error;

/// The longest script accepted, bytes.
pub const MAX_SCRIPT: usize = 1 << 20;
/// The longest line accepted, bytes.
pub const MAX_LINE: usize = 4096;
/// The deepest nesting of expressions, and of blocks.
pub const MAX_DEPTH: usize = 32;

/// Why a script was refused or stopped.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("line {line}, column {column}: {message}")]
pub struct ScriptError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong (it quotes at most a few characters of the script).
    pub message: String,
}

impl ScriptError {
    /// An error at a place.
    pub fn new(line: usize, column: usize, message: impl Into<String>) -> Self {
        ScriptError {
            line,
            column,
            message: message.into(),
        }
    }
}

/// At most 24 characters of `text`, quoted, for an error message.
pub fn snippet(text: &str) -> String {
    let mut chars = text.chars();
    let head: String = chars.by_ref().take(24).collect();
    if chars.next().is_some() {
        format!("{head:?}…")
    } else {
        format!("{head:?}")
    }
}
