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

    /// Reads a file from disk: it must be UTF-8 text (the error says where it is not).
    pub fn read(path: impl AsRef<Path>) -> Result<Self, ReadError> {
        let path = path.as_ref();
        SourceFile::from_bytes(path, std::fs::read(path)?)
    }

    /// Wraps `bytes` read from `path`, which must be UTF-8: else the error places the first
    /// bad byte and says what is wrong with it.
    pub fn from_bytes(path: impl Into<PathBuf>, bytes: Vec<u8>) -> Result<Self, ReadError> {
        match String::from_utf8(bytes) {
            Ok(text) => Ok(SourceFile::new(path, text)),
            Err(e) => {
                let error = e.utf8_error();
                let bytes = e.as_bytes();
                let offset = error.valid_up_to();
                let problem = utf8_problem(&bytes[offset..], error.error_len());
                // The valid prefix is kept as it is, so offsets before the bad byte hold.
                let file = SourceFile::new(path, String::from_utf8_lossy(bytes).into_owned());
                let (line, column) = file.line_col(offset);
                Err(ReadError::NotUtf8 {
                    file,
                    offset,
                    line,
                    column,
                    problem,
                })
            }
        }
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

/// Why a file could not be read as text.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Missing, a folder, no permission...
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// Not UTF-8: where the first bad byte is and what is wrong with it.
    #[error("it is not valid UTF-8 text: at line {line}, column {column}, {problem}")]
    NotUtf8 {
        /// The text with each bad sequence replaced by U+FFFD, to show the place.
        file: SourceFile,
        /// Byte offset of the first bad byte (the same in `file`).
        offset: usize,
        /// 1-based line of the first bad byte.
        line: usize,
        /// 1-based column (characters) of the first bad byte.
        column: usize,
        /// What is wrong there.
        problem: String,
    },
}

impl ReadError {
    /// For a file that is not UTF-8, the span of its first bad byte (shown as U+FFFD).
    pub fn span(&self) -> Option<Span> {
        match self {
            ReadError::NotUtf8 { file, offset, .. } => {
                Some(file.span(*offset, *offset + '\u{fffd}'.len_utf8()))
            }
            ReadError::Io(_) => None,
        }
    }
}

/// What is wrong with the bytes at the start of `bad`, the first that are not UTF-8
/// (`error_len` as [`std::str::Utf8Error::error_len`] gives it).
fn utf8_problem(bad: &[u8], error_len: Option<usize>) -> String {
    let hex = |bytes: &[u8]| {
        bytes
            .iter()
            .map(|b| format!("0x{b:02x}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let Some(&lead) = bad.first() else {
        return "the text ends there".to_string();
    };
    let Some(len) = error_len else {
        return format!(
            "the file ends inside a character: {} starts a sequence of {} bytes",
            hex(bad),
            sequence_len(lead)
        );
    };
    let second = bad.get(1).copied().unwrap_or(0);
    let head = &bad[..(len + 1).min(bad.len())];
    match lead {
        0x80..=0xbf => format!(
            "byte {} continues a character that never started",
            hex(&[lead])
        ),
        0xc0 | 0xc1 | 0xf5..=0xff => format!("byte {} never appears in UTF-8", hex(&[lead])),
        0xe0 if second < 0xa0 => format!("{} is an overlong encoding", hex(head)),
        0xf0 if second < 0x90 => format!("{} is an overlong encoding", hex(head)),
        0xed if second >= 0xa0 => format!(
            "{} encodes a UTF-16 surrogate (U+D800 to U+DFFF), which UTF-8 cannot hold",
            hex(head)
        ),
        0xf4 if second >= 0x90 => {
            format!("{} is past U+10FFFF, the last code point", hex(head))
        }
        _ => format!(
            "{} starts a character of {} bytes but only {len} {} before {}",
            hex(&[lead]),
            sequence_len(lead),
            if len == 1 { "is there" } else { "are there" },
            bad.get(len).map_or("the end".to_string(), |b| hex(&[*b])),
        ),
    }
}

/// The length of the UTF-8 sequence that `lead` starts.
fn sequence_len(lead: u8) -> usize {
    match lead {
        0xc0..=0xdf => 2,
        0xe0..=0xef => 3,
        _ => 4,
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
