//! Rendering diagnostics: rustc-like text for people, JSON objects for programs.
//!
//! Detection never formats; these functions are the only place a [`Diagnostic`] becomes text.

use std::collections::HashMap;
use std::fmt::Write as _;

use serde_json::{Map, Value, json};

use super::diagnostic::{Diagnostic, TraceStep};
use super::span::Span;

/// Source lines of a span longer than this are elided in the middle.
const MAX_SNIPPET_LINES: usize = 4;

/// A tab is shown as this many spaces, so that underlines line up.
const TAB_WIDTH: usize = 4;

/// A source line is shown at most this many columns wide: a window around the span, the cut
/// ends marked `…`.
pub const MAX_SNIPPET_WIDTH: usize = 120;

/// Columns of a long line shown before the span starts.
const CONTEXT_BEFORE: usize = 40;

/// This many diagnostics of one report at one source line are shown with their snippets;
/// later ones at that line give their locations only.
pub const MAX_LINE_REPEATS: usize = 10;

/// Secondary labels shown per diagnostic; the rest are counted (JSON lists them all).
pub const MAX_LABELS: usize = 10;

/// Renders the diagnostics of one report for people: [`human`] for each, but once
/// [`MAX_LINE_REPEATS`] diagnostics at one source line were shown, later ones at that line
/// give only the locations of their snippets, so a thousand mistakes on one line print a
/// thousand short entries, not the line each time.
#[derive(Default)]
pub struct Renderer {
    /// Diagnostics shown per (file, line) of their primary span.
    shown: HashMap<(std::path::PathBuf, usize), usize>,
}

impl Renderer {
    /// A renderer that has shown nothing yet.
    pub fn new() -> Self {
        Renderer::default()
    }

    /// The diagnostic as [`human`] writes it, minus the snippets of lines shown too often.
    pub fn render(&mut self, diagnostic: &Diagnostic) -> String {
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
        let (line, _) = diagnostic.span.start_line_col();
        let key = (diagnostic.span.file.path().to_path_buf(), line);
        let times = self.shown.entry(key).or_insert(0);
        let full = *times < MAX_LINE_REPEATS;
        *times += 1;
        let show = |out: &mut String, span: &Span, mark: char, label: Option<&str>| {
            if full {
                snippet(out, width, span, mark, label);
            } else {
                let note = label.map_or(String::new(), |l| format!(": {l}"));
                let _ = writeln!(
                    out,
                    "{pad} = at {} (line shown above){note}",
                    location(span)
                );
            }
        };
        show(
            &mut out,
            &diagnostic.span,
            '^',
            diagnostic.primary_label.as_deref(),
        );
        for label in diagnostic.labels.iter().take(MAX_LABELS) {
            if label.span.file != diagnostic.span.file {
                let _ = writeln!(out, "{pad}::: {}", location(&label.span));
            }
            show(&mut out, &label.span, '-', Some(&label.message));
        }
        let hidden = diagnostic.labels.len().saturating_sub(MAX_LABELS);
        if hidden > 0 {
            let _ = writeln!(
                out,
                "{pad} = and {hidden} more {} (`--format json` lists them all)",
                if hidden == 1 { "place" } else { "places" }
            );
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
}

/// Every diagnostic of one report, rendered one after the other by one [`Renderer`].
pub fn human_all(diagnostics: &[Diagnostic]) -> String {
    let mut renderer = Renderer::new();
    diagnostics.iter().map(|d| renderer.render(d)).collect()
}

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
/// Secondary labels follow with their own snippet (underlined with `-`; the first
/// [`MAX_LABELS`]), then the help line and, for a counterexample, its numbered steps. A line
/// wider than [`MAX_SNIPPET_WIDTH`] is shown as a window around the span. The text ends with
/// a newline.
pub fn human(diagnostic: &Diagnostic) -> String {
    Renderer::new().render(diagnostic)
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
        let window = Window::around(shown_width(text, usize::MAX), indent);
        let _ = writeln!(out, "{line:>width$} | {}", window.show(text));
        let underline = mark.to_string().repeat(window.clip(indent, marks));
        let note = match label {
            Some(label) if line == last => format!(" {label}"),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            "{pad} | {}{underline}{note}",
            " ".repeat(window.offset(indent))
        );
    }
}

/// The columns of a source line that a snippet shows: all of a short line, a window of
/// [`MAX_SNIPPET_WIDTH`] around the span's start in a long one.
struct Window {
    /// First shown column.
    start: usize,
    /// One past the last shown column.
    end: usize,
    /// The line's whole width.
    width: usize,
}

impl Window {
    fn around(width: usize, column: usize) -> Self {
        if width <= MAX_SNIPPET_WIDTH {
            return Window {
                start: 0,
                end: width,
                width,
            };
        }
        let start = column
            .saturating_sub(CONTEXT_BEFORE)
            .min(width - MAX_SNIPPET_WIDTH);
        Window {
            start,
            end: start + MAX_SNIPPET_WIDTH,
            width,
        }
    }

    /// Width of the `…` before the window.
    fn lead(&self) -> usize {
        usize::from(self.start > 0)
    }

    /// The shown columns of `text`, with `…` where it is cut.
    fn show(&self, text: &str) -> String {
        let shown = shown_line(text);
        let mut out = String::new();
        if self.start > 0 {
            out.push('…');
        }
        out.extend(shown.chars().skip(self.start).take(self.end - self.start));
        if self.end < self.width {
            out.push('…');
        }
        out
    }

    /// Where column `column` of the line is in the shown text.
    fn offset(&self, column: usize) -> usize {
        self.lead() + column.clamp(self.start, self.end) - self.start
    }

    /// How many of `marks` columns from `column` on are inside the window (at least one).
    fn clip(&self, column: usize, marks: usize) -> usize {
        let from = column.clamp(self.start, self.end);
        let to = (column + marks).clamp(self.start, self.end);
        (to - from).max(1)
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
