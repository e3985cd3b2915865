//! Collecting the semantic mistakes of one catalogue file, each placed by its YAML path.

use super::locate::{YamlIndex, YamlPath};
use crate::grammar::{Diagnostic, Label, SourceFile, Span};

/// Collects the semantic mistakes found in one file, each placed by its path.
pub(crate) struct Report<'f> {
    file: &'f SourceFile,
    /// Where every node of the file is (parsed once, on the first look-up).
    index: Option<YamlIndex>,
    /// What was found so far.
    pub diagnostics: Vec<Diagnostic>,
}

impl<'f> Report<'f> {
    /// An empty report on `file`.
    pub fn new(file: &'f SourceFile) -> Self {
        Report {
            file,
            index: None,
            diagnostics: Vec::new(),
        }
    }

    /// The span of the node at `path`.
    pub fn span(&mut self, path: &YamlPath) -> Span {
        let file = self.file;
        self.index
            .get_or_insert_with(|| YamlIndex::new(file))
            .span(path)
    }

    /// Records an error at `path` with a help line.
    pub fn error(
        &mut self,
        code: &'static str,
        path: &YamlPath,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        let diagnostic = Diagnostic::error(code, self.span(path), message).with_help(help);
        self.diagnostics.push(diagnostic);
    }

    /// Sets the text under the primary location of the last error.
    pub fn primary(&mut self, text: impl Into<String>) {
        if let Some(last) = self.diagnostics.last_mut() {
            last.primary_label = Some(text.into());
        }
    }

    /// Adds a secondary location to the last error.
    pub fn also(&mut self, path: &YamlPath, text: impl Into<String>) {
        let span = self.span(path);
        if let Some(last) = self.diagnostics.last_mut() {
            last.labels.push(Label {
                span,
                message: text.into(),
            });
        }
    }

    /// True when nothing was found.
    pub fn is_clean(&self) -> bool {
        self.diagnostics.is_empty()
    }
}
