//! Diagnostics as plain values: detected first, rendered later (see `render`).

use std::path::Path;

use super::span::{ReadError, SourceFile, Span};

/// What to do about a file that is not UTF-8.
pub const NOT_UTF8_HELP: &str = "save the file as UTF-8 text; it may be in another encoding \
    (Latin-1, UTF-16) or not be text at all";

/// The code of every syntax error in a grammar file.
pub const SYNTAX_ERROR: &str = "E001";

/// The code of "cannot read a file" (a grammar or any other input).
pub const READ_ERROR: &str = "E002";

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// The grammar is wrong; it must not run.
    Error,
    /// Probably a mistake; `--deny-warnings` turns it into a failure.
    Warning,
}

impl Severity {
    /// `"error"` or `"warning"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// A secondary location with a short note ("first declared here").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What about it.
    pub message: String,
}

/// One step of a counterexample: from a state, on an observation, by a transition, to a state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TraceStep {
    /// The state the step starts in.
    pub from: String,
    /// The observation that drove the step, e.g. `intent at cup (class cup)`.
    pub observation: String,
    /// The actions the step ran, e.g. `reach(gaze), grasp`; empty for none.
    pub actions: String,
    /// The state the step ends in.
    pub to: String,
    /// The transition that fired, if the step was a transition.
    pub span: Option<Span>,
}

/// A problem found in a grammar or a catalogue file.
///
/// `code` is stable (`E0xx` errors, `W0xx` warnings) so tests, scripts and docs can rely on it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Stable code, e.g. `E001`.
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// One sentence, lower-case start, no trailing period.
    pub message: String,
    /// The primary location.
    pub span: Span,
    /// Text shown under the primary location.
    pub primary_label: Option<String>,
    /// Secondary locations.
    pub labels: Vec<Label>,
    /// What to do about it ("did you mean `vessel`?").
    pub help: Option<String>,
    /// The shortest counterexample from the initial state, for property violations.
    pub trace: Vec<TraceStep>,
}

impl Diagnostic {
    /// An error with a code, a location and a message.
    pub fn error(code: &'static str, span: Span, message: impl Into<String>) -> Self {
        Diagnostic::new(code, Severity::Error, span, message)
    }

    /// A warning with a code, a location and a message.
    pub fn warning(code: &'static str, span: Span, message: impl Into<String>) -> Self {
        Diagnostic::new(code, Severity::Warning, span, message)
    }

    fn new(code: &'static str, severity: Severity, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            code,
            severity,
            message: message.into(),
            span,
            primary_label: None,
            labels: Vec::new(),
            help: None,
            trace: Vec::new(),
        }
    }

    /// Sets the text under the primary location.
    pub fn with_primary_label(mut self, text: impl Into<String>) -> Self {
        self.primary_label = Some(text.into());
        self
    }

    /// Adds a secondary location.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Sets the help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Sets the counterexample trace.
    pub fn with_trace(mut self, trace: Vec<TraceStep>) -> Self {
        self.trace = trace;
        self
    }

    /// `E002`: the file at `path` cannot be read (missing, no permission), or is not UTF-8
    /// (then at its first bad byte).
    pub fn unreadable(path: &Path, error: &ReadError) -> Self {
        let span = error
            .span()
            .unwrap_or_else(|| SourceFile::new(path, "").span(0, 0));
        let diagnostic = Diagnostic::error(
            READ_ERROR,
            span,
            format!("cannot read `{}`: {error}", path.display()),
        );
        match error {
            ReadError::NotUtf8 { .. } => diagnostic
                .with_primary_label("not UTF-8")
                .with_help(NOT_UTF8_HELP),
            ReadError::Io(_) => diagnostic,
        }
    }

    /// True for errors.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// At most this many diagnostics of one code are reported; the rest are counted.
pub const MAX_PER_CODE: usize = 100;

/// Keeps the first `max` diagnostics of each code, in the order given, and stands for the rest
/// of each code with one more diagnostic of that code that counts them, placed at the first
/// left out. A file with thousands of the same mistake gives a readable report.
pub fn limit_per_code(diagnostics: Vec<Diagnostic>, max: usize) -> Vec<Diagnostic> {
    let mut kept: Vec<Diagnostic> = Vec::new();
    // Per code: how many were seen, and the first one left out.
    let mut counts: Vec<(&'static str, usize, Option<Diagnostic>)> = Vec::new();
    for diagnostic in diagnostics {
        let i = match counts
            .iter()
            .position(|(code, ..)| *code == diagnostic.code)
        {
            Some(i) => i,
            None => {
                counts.push((diagnostic.code, 0, None));
                counts.len() - 1
            }
        };
        let (_, seen, first_omitted) = &mut counts[i];
        *seen += 1;
        if *seen <= max {
            kept.push(diagnostic);
        } else if first_omitted.is_none() {
            *first_omitted = Some(diagnostic);
        }
    }
    for (code, seen, first_omitted) in counts {
        let Some(first) = first_omitted else {
            continue;
        };
        let omitted = seen - max;
        let what = if omitted == 1 {
            "diagnostic"
        } else {
            "diagnostics"
        };
        kept.push(
            Diagnostic::new(
                code,
                first.severity,
                first.span,
                format!("{omitted} more {code} {what} not shown (the first is here)"),
            )
            .with_help(format!(
                "only the first {max} diagnostics of each code are reported: fix those and \
                 check again"
            )),
        );
    }
    kept
}

/// `did you mean `x`?` for the closest of `candidates` to `name`, if one is close enough. A
/// candidate that differs only in case (`G` for `g`) is the closest, however short.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let candidates: Vec<&str> = candidates.into_iter().collect();
    let same_but_case = candidates.iter().find(|c| c.eq_ignore_ascii_case(name));
    same_but_case
        .copied()
        .or_else(|| {
            candidates
                .iter()
                .map(|&c| (strsim::jaro_winkler(name, c), c))
                .filter(|(score, _)| *score > 0.8)
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, c)| c)
        })
        .map(|c| format!("did you mean `{c}`?"))
}
