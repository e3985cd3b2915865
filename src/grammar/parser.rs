//! Grammar text to syntax tree: pest reads the text with `grammar.pest`, `build` turns its
//! pairs into the tree, and a parse error becomes an `E001` diagnostic (`syntax_error`).

use pest::Parser as _;
use pest::error::{Error, ErrorVariant, InputLocation};
use pest_derive::Parser;

use super::ast::Grammar;
use super::build;
use super::diagnostic::{Diagnostic, SYNTAX_ERROR};
use super::span::SourceFile;
use super::syntax_error::{self, ExpectedSet};

/// The pest parser generated from `grammar.pest`.
#[derive(Parser)]
#[grammar = "grammar/grammar.pest"]
pub(super) struct GrammarParser;

/// Conditions with more nested `not`s and parentheses than this are refused (the formatter
/// recurses on them). `grammar.pest` counts the levels (`shallow`).
pub(super) const MAX_GUARD_DEPTH: usize = 64;

/// Parses a `.grammar` file into its syntax tree.
///
/// Every node carries the span of its text in `file`. A syntax error is a [`Diagnostic`]
/// with code `E001` at the offending token, saying what was expected there.
pub fn parse(file: &SourceFile) -> Result<Grammar, Diagnostic> {
    match GrammarParser::parse(Rule::file, file.text()) {
        Ok(pairs) => build::grammar(file, pairs),
        Err(error) => Err(syntax_error(file, &error)),
    }
}

/// The diagnostic for pest's `error`: the first mistake in the file.
fn syntax_error(file: &SourceFile, error: &Error<Rule>) -> Diagnostic {
    let at = match error.location {
        InputLocation::Pos(at) => at,
        InputLocation::Span((start, _)) => start,
    };
    // A number out of range is only found when building the tree: one before the place
    // where pest stopped is the first mistake.
    if let Some(number) = build::first_number_out_of_range(file, at) {
        return number;
    }
    let ErrorVariant::ParsingError { positives, .. } = &error.variant else {
        // pest's guard against running out of stack (the grammar limits nesting, so this
        // needs a thread with very little stack).
        return Diagnostic::error(
            SYNTAX_ERROR,
            file.span(at, at),
            "the file nests too deeply to be read",
        )
        .with_help("remove redundant parentheses and `not`s");
    };
    if positives.contains(&Rule::shallow) || positives.contains(&Rule::shallow_group) {
        return build::too_deep(file, at, positives.contains(&Rule::shallow_group));
    }
    let mut expected = ExpectedSet::default();
    for &rule in positives {
        if let Some(e) = syntax_error::expected_of(rule) {
            expected.insert(e);
        }
    }
    syntax_error::diagnostic(file, at, expected)
}
