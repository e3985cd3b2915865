//! Source files and byte spans into them, with 1-based line/column lookup.

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One loaded text file: a grammar, `objects.yaml` or an action file.
///
/// Cheap to clone (the text is shared), so every span can carry its file.
#[derive(Clone, PartialEq, Eq)]
pub struct SourceFile {
    inner: Arc<SourceInner>,
}

#[derive(PartialEq, Eq)]
struct SourceInner {
    path: PathBuf,
    text: String,
    /// Byte offset of the start of every line.
    line_starts: Vec<usize>,
}

impl std::fmt::Debug for SourceFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SourceFile({})", self.inner.path.display())
    }
}

impl SourceFile {
    /// Wraps `text` read from `path` (the path is only used for messages).
    pub fn new(path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        let text = text.into();
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        SourceFile {
            inner: Arc::new(SourceInner {
                path: path.into(),
                text,
                line_starts,
            }),
        }
    }

    /// Reads a file from disk.
    pub fn read(path: impl AsRef<Path>) -> std::io::Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)?;
        Ok(SourceFile::new(path, text))
    }

    /// Reads a file from disk; failure is an `E002` diagnostic naming the file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, super::Diagnostic> {
        let path = path.as_ref();
        SourceFile::read(path).map_err(|e| super::Diagnostic::unreadable(path, &e))
    }

    /// The path the file was read from, as given.
    pub fn path(&self) -> &Path {
        &self.inner.path
    }

    /// The whole text.
    pub fn text(&self) -> &str {
        &self.inner.text
    }

    /// 1-based (line, column) of a byte offset; the column counts characters, not bytes.
    /// Offsets past the end map to the end of the text.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.inner.text.len());
        let line = match self.inner.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.inner.line_starts[line];
        let column = self.inner.text[start..]
            .char_indices()
            .take_while(|(i, _)| start + i < offset)
            .count();
        (line + 1, column + 1)
    }

    /// Byte offset of a 1-based (line, column); clamps to the text.
    pub fn offset(&self, line: usize, column: usize) -> usize {
        let Some(&start) = self.inner.line_starts.get(line.saturating_sub(1)) else {
            return self.inner.text.len();
        };
        self.inner.text[start..]
            .char_indices()
            .nth(column.saturating_sub(1))
            .map_or(self.inner.text.len(), |(i, _)| start + i)
    }

    /// The text of a 1-based line, without its newline.
    pub fn line_text(&self, line: usize) -> &str {
        let Some(&start) = self.inner.line_starts.get(line.saturating_sub(1)) else {
            return "";
        };
        let end = self
            .inner
            .line_starts
            .get(line)
            .map_or(self.inner.text.len(), |&next| next);
        self.inner.text[start..end].trim_end_matches(['\n', '\r'])
    }

    /// A span covering `start..end` bytes of this file.
    pub fn span(&self, start: usize, end: usize) -> Span {
        let len = self.inner.text.len();
        let start = start.min(len);
        Span {
            file: self.clone(),
            start,
            end: end.clamp(start, len),
        }
    }
}

/// A byte range `start..end` in a [`SourceFile`].
#[derive(Clone, PartialEq, Eq)]
pub struct Span {
    /// The file the range is in.
    pub file: SourceFile,
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl std::fmt::Debug for Span {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

impl std::fmt::Display for Span {
    /// `file:line:column` of the first byte.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (line, column) = self.start_line_col();
        write!(f, "{}:{line}:{column}", self.file.path().display())
    }
}

impl Span {
    /// 1-based (line, column) of the first byte.
    pub fn start_line_col(&self) -> (usize, usize) {
        self.file.line_col(self.start)
    }

    /// 1-based (line, column) just past the last byte.
    pub fn end_line_col(&self) -> (usize, usize) {
        self.file.line_col(self.end)
    }

    /// The spanned text.
    pub fn text(&self) -> &str {
        &self.file.text()[self.start..self.end]
    }

    /// The smallest span covering both (which must be in the same file).
    pub fn to(&self, other: &Span) -> Span {
        self.file
            .span(self.start.min(other.start), self.end.max(other.end))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_round_trips() {
        let f = SourceFile::new("t", "ab\ncdé\n\nx");
        for offset in [0, 1, 2, 3, 5, 7, 8, 9] {
            let (l, c) = f.line_col(offset);
            assert_eq!(f.offset(l, c), offset, "offset {offset} -> {l}:{c}");
        }
        assert_eq!(f.line_col(3), (2, 1));
        assert_eq!(f.line_text(2), "cdé");
        assert_eq!(f.line_col(100), (4, 2));
    }
}
