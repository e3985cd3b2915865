//! Rendering diagnostics: rustc-like text for people, JSON objects for programs.
//!
//! Detection never formats; these functions are the only place a [`Diagnostic`] becomes text.

use std::fmt::Write as _;

use serde_json::{Map, Value, json};

use super::diagnostic::{Diagnostic, TraceStep};
use super::span::Span;

/// Source lines of a span longer than this are elided in the middle.
const MAX_SNIPPET_LINES: usize = 4;

/// A tab is shown as this many spaces, so that underlines line up.
const TAB_WIDTH: usize = 4;

/// The diagnostic as a terminal would show it, without colour codes:
///
/// ```text
/// error[E001]: expected `,` or `to`, found `solid`
///  --> grammars/x.grammar:2:30
///   |
/// 2 | on intent at fruit from idle solid
///   |                              ^^^^^ expected `,` or `to`
///   |
///   = help: a transition reads `on EVENT ... to STATE ...`
/// ```
///
/// Secondary labels follow with their own snippet (underlined with `-`), then the help line
/// and, for a counterexample, its numbered steps. The text ends with a newline.
pub fn human(diagnostic: &Diagnostic) -> String {
    let width = gutter_width(diagnostic);
    let pad = " ".repeat(width);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}[{}]: {}",
        diagnostic.severity.as_str(),
        diagnostic.code,
        diagnostic.message
    );
    let _ = writeln!(out, "{pad}--> {}", location(&diagnostic.span));
    snippet(
        &mut out,
        width,
        &diagnostic.span,
        '^',
        diagnostic.primary_label.as_deref(),
    );
    for label in &diagnostic.labels {
        if label.span.file != diagnostic.span.file {
            let _ = writeln!(out, "{pad}::: {}", location(&label.span));
        }
        snippet(&mut out, width, &label.span, '-', Some(&label.message));
    }
    if diagnostic.help.is_some() || !diagnostic.trace.is_empty() {
        let _ = writeln!(out, "{pad} |");
    }
    if let Some(help) = &diagnostic.help {
        let _ = writeln!(out, "{pad} = help: {help}");
    }
    if !diagnostic.trace.is_empty() {
        let _ = writeln!(out, "{pad} = counterexample, from the initial state:");
        for (i, step) in diagnostic.trace.iter().enumerate() {
            let _ = writeln!(out, "{pad}     {}. {}", i + 1, describe_step(step));
        }
    }
    out
}

/// The diagnostic as a JSON object: `severity`, `code`, `message`, `file`, `line`, `column`,
/// `end_line`, `end_column` (1-based; the end is just past the span), then `trace` (only when
/// there is one; each step `{from, observation, actions, to, line?}`), `help` and `labels`
/// (each `{message, file, line, column, end_line, end_column}`) only when present.
pub fn json(diagnostic: &Diagnostic) -> Value {
    let mut object = Map::new();
    object.insert("severity".into(), json!(diagnostic.severity.as_str()));
    object.insert("code".into(), json!(diagnostic.code));
    object.insert("message".into(), json!(diagnostic.message));
    insert_location(&mut object, &diagnostic.span);
    if !diagnostic.trace.is_empty() {
        let steps = diagnostic.trace.iter().map(step_json).collect();
        object.insert("trace".into(), Value::Array(steps));
    }
    if let Some(help) = &diagnostic.help {
        object.insert("help".into(), json!(help));
    }
    if !diagnostic.labels.is_empty() {
        let labels = diagnostic
            .labels
            .iter()
            .map(|label| {
                let mut object = Map::new();
                object.insert("message".into(), json!(label.message));
                insert_location(&mut object, &label.span);
                Value::Object(object)
            })
            .collect();
        object.insert("labels".into(), Value::Array(labels));
    }
    Value::Object(object)
}

/// `file`, `line`, `column`, `end_line`, `end_column` of a span.
fn insert_location(object: &mut Map<String, Value>, span: &Span) {
    let (line, column) = span.start_line_col();
    let (end_line, end_column) = span.end_line_col();
    object.insert("file".into(), json!(span.file.path().display().to_string()));
    object.insert("line".into(), json!(line));
    object.insert("column".into(), json!(column));
    object.insert("end_line".into(), json!(end_line));
    object.insert("end_column".into(), json!(end_column));
}

fn step_json(step: &TraceStep) -> Value {
    let mut object = Map::new();
    object.insert("from".into(), json!(step.from));
    object.insert("observation".into(), json!(step.observation));
    object.insert("actions".into(), json!(step.actions));
    object.insert("to".into(), json!(step.to));
    if let Some(span) = &step.span {
        object.insert("line".into(), json!(span.start_line_col().0));
    }
    Value::Object(object)
}

/// `in `idle`, on intent at cup (class cup): reach(gaze), grasp -> `vessel` (line 20)`.
fn describe_step(step: &TraceStep) -> String {
    let actions = if step.actions.is_empty() {
        "no action"
    } else {
        &step.actions
    };
    let mut text = format!(
        "in `{}`, on {}: {actions} -> `{}`",
        step.from, step.observation, step.to
    );
    if let Some(span) = &step.span {
        let _ = write!(text, " (line {})", span.start_line_col().0);
    }
    text
}

/// `path:line:column`.
fn location(span: &Span) -> String {
    let (line, column) = span.start_line_col();
    format!("{}:{line}:{column}", span.file.path().display())
}

/// Digits of the largest line number any snippet shows.
fn gutter_width(diagnostic: &Diagnostic) -> usize {
    std::iter::once(&diagnostic.span)
        .chain(diagnostic.labels.iter().map(|l| &l.span))
        .map(|span| last_line(span).to_string().len())
        .max()
        .unwrap_or(1)
}

/// The last line a span covers; a span ending at the start of a line ends on the line before.
fn last_line(span: &Span) -> usize {
    let (first, _) = span.start_line_col();
    let (line, column) = span.end_line_col();
    if line > first && column == 1 {
        line - 1
    } else {
        line
    }
}

/// The source lines of `span`, each underlined with `mark` where the span covers it; the
/// label goes after the underline of the last line shown.
/// Nothing is shown for a file without text (one that could not be read, or is empty).
fn snippet(out: &mut String, width: usize, span: &Span, mark: char, label: Option<&str>) {
    if span.file.text().is_empty() {
        return;
    }
    let pad = " ".repeat(width);
    let _ = writeln!(out, "{pad} |");
    let file = &span.file;
    let (first, start_column) = span.start_line_col();
    let last = last_line(span);
    let lines: Vec<usize> = if last - first < MAX_SNIPPET_LINES {
        (first..=last).collect()
    } else {
        vec![first, last]
    };
    for (i, &line) in lines.iter().enumerate() {
        if i > 0 && line != lines[i - 1] + 1 {
            let _ = writeln!(out, "{pad}...");
        }
        let text = file.line_text(line);
        let shown = shown_line(text);
        let from = if line == first { start_column - 1 } else { 0 };
        let to = if line == last {
            let (end_line, end_column) = span.end_line_col();
            if end_line == line {
                end_column - 1
            } else {
                text.chars().count()
            }
        } else {
            text.chars().count()
        };
        let indent = shown_width(text, from);
        let marks = shown_width(text, to).saturating_sub(indent).max(1);
        let _ = writeln!(out, "{line:>width$} | {shown}");
        let underline = mark.to_string().repeat(marks);
        let note = match label {
            Some(label) if line == last => format!(" {label}"),
            _ => String::new(),
        };
        let _ = writeln!(out, "{pad} | {}{underline}{note}", " ".repeat(indent));
    }
}

/// A source line as shown: tabs expanded, control characters replaced.
fn shown_line(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '\t' => " ".repeat(TAB_WIDTH),
            c if c.is_control() => '\u{fffd}'.to_string(),
            c => c.to_string(),
        })
        .collect()
}

/// The shown width of the first `chars` characters of a source line.
fn shown_width(text: &str, chars: usize) -> usize {
    text.chars()
        .take(chars)
        .map(|c| if c == '\t' { TAB_WIDTH } else { 1 })
        .sum()
}
