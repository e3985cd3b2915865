//! Reading a catalogue file with serde_yaml and turning its errors into diagnostics; finding
//! where a value sits in the file, for mistakes found after deserialisation.
//!
//! serde_yaml reports a position only with an error. To place a semantic mistake (an unknown
//! bit, a default out of range), [`locate`] walks the document again along the value's path
//! and fails on purpose at the target node; the position serde_yaml attaches to that failure
//! is the node's position. No text is searched.

use std::cell::Cell;
use std::fmt;

use serde::de::{self, DeserializeOwned, DeserializeSeed, Deserializer, IgnoredAny, Visitor};

use super::codes;
use crate::grammar::diagnostic::did_you_mean;
use crate::grammar::{Diagnostic, SourceFile, Span};

/// One step of a path into a YAML document.
#[derive(Clone, Debug, PartialEq)]
enum Seg {
    /// The `nth` (0-based) entry with this key in a mapping.
    Key(String, usize),
    /// An element of a sequence.
    Index(usize),
}

/// Where a value sits in a document: keys and indices from the root.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct YamlPath {
    segs: Vec<Seg>,
    /// Point at the last segment's key rather than its value.
    at_key: bool,
}

impl YamlPath {
    /// The whole document.
    pub fn root() -> Self {
        YamlPath::default()
    }

    /// The value under the first `name` key.
    pub fn key(&self, name: &str) -> Self {
        self.key_nth(name, 0)
    }

    /// The value under the `nth` (0-based) `name` key, for repeated keys.
    pub fn key_nth(&self, name: &str, nth: usize) -> Self {
        let mut path = self.clone();
        path.segs.push(Seg::Key(name.to_owned(), nth));
        path.at_key = false;
        path
    }

    /// The `index`-th element of a sequence.
    pub fn index(&self, index: usize) -> Self {
        let mut path = self.clone();
        path.segs.push(Seg::Index(index));
        path.at_key = false;
        path
    }

    /// The key of the last segment instead of its value.
    pub fn the_key(mut self) -> Self {
        self.at_key = true;
        self
    }
}

/// Deserialises `file` as `T`, or returns the diagnostic of the first mistake (serde stops
/// at the first one).
pub(crate) fn parse<T: DeserializeOwned>(file: &SourceFile) -> Result<T, Vec<Diagnostic>> {
    // Pure YAML syntax first, so that syntax errors get their own code.
    if let Err(err) = serde_yaml::from_str::<IgnoredAny>(file.text()) {
        return Err(vec![syntax_error(file, &err)]);
    }
    serde_yaml::from_str::<T>(file.text()).map_err(|err| vec![schema_error(file, &err)])
}

/// The span of the node at `path` in `file` (the file's start if it cannot be found).
pub(crate) fn span_of(file: &SourceFile, path: &YamlPath) -> Span {
    let found = Cell::new(false);
    let seek = Seek {
        segs: &path.segs,
        at_key: path.at_key,
        found: &found,
    };
    let result = seek.deserialize(serde_yaml::Deserializer::from_str(file.text()));
    match result {
        Err(err) if found.get() => match err.location() {
            Some(loc) => token_span(file, file.offset(loc.line(), loc.column())),
            None => file.span(0, 0),
        },
        _ => file.span(0, 0),
    }
}

/// The span of the YAML token starting at `start`: a quoted scalar up to its closing quote,
/// a plain scalar or key up to the end of its text on the line.
fn token_span(file: &SourceFile, start: usize) -> Span {
    let rest = &file.text()[start..];
    let line = rest.split(['\n', '\r']).next().unwrap_or("");
    let len = match line.chars().next() {
        Some(q @ ('"' | '\'')) => line[1..].find(q).map_or(line.len(), |i| i + 2),
        Some('[' | '{') => 1,
        _ => line
            .find([',', ']', '}', '#'])
            .unwrap_or(line.len())
            .min(line.find(": ").unwrap_or(line.len()))
            .min(if line.ends_with(':') {
                line.len() - 1
            } else {
                line.len()
            }),
    };
    let token = line[..len].trim_end();
    file.span(start, start + token.len())
}

fn location_span(file: &SourceFile, err: &serde_yaml::Error) -> Span {
    match err.location() {
        Some(loc) => token_span(file, file.offset(loc.line(), loc.column())),
        None => file.span(0, 0),
    }
}

/// The error text without serde_yaml's ` at line L column C` suffix.
fn bare_text(err: &serde_yaml::Error) -> String {
    let text = err.to_string();
    if let Some(loc) = err.location() {
        let suffix = format!(" at line {} column {}", loc.line(), loc.column());
        if let Some(i) = text.find(&suffix) {
            let mut bare = text[..i].to_owned();
            bare.push_str(&text[i + suffix.len()..]);
            return bare;
        }
    }
    text
}

fn syntax_error(file: &SourceFile, err: &serde_yaml::Error) -> Diagnostic {
    Diagnostic::error(
        codes::YAML_SYNTAX,
        location_span(file, err),
        format!("YAML syntax error: {}", bare_text(err)),
    )
    .with_help("fix the YAML syntax (indentation, `key: value`, closing brackets and quotes)")
}

/// The standard serde messages, the code each gets, and where the offending name is.
const SERDE_MESSAGES: &[(&str, &str)] = &[
    ("unknown field `", codes::UNKNOWN_FIELD),
    ("missing field `", codes::MISSING_FIELD),
    ("duplicate field `", codes::DUPLICATE_FIELD),
    ("unknown variant `", codes::UNKNOWN_VARIANT),
    ("invalid type: ", codes::WRONG_TYPE),
    ("invalid value: ", codes::WRONG_TYPE),
    ("invalid length ", codes::WRONG_TYPE),
];

/// Splits serde_yaml's `path: message` into the path (if any) and the serde message.
fn split_path(text: &str) -> (Option<&str>, &str) {
    for (prefix, _) in SERDE_MESSAGES {
        if text.starts_with(prefix) {
            return (None, text);
        }
        if let Some(i) = text.find(&format!(": {prefix}")) {
            return (Some(&text[..i]), &text[i + 2..]);
        }
    }
    (None, text)
}

/// The first `` `name` `` in `text`, and the list of backticked names after `expected`.
fn quoted_names(text: &str) -> (Option<&str>, Vec<&str>) {
    let mut parts = text.split('`').skip(1).step_by(2);
    let first = parts.next();
    let expected = match text.find("expected") {
        Some(i) => text[i..].split('`').skip(1).step_by(2).collect(),
        None => Vec::new(),
    };
    (first, expected)
}

fn schema_error(file: &SourceFile, err: &serde_yaml::Error) -> Diagnostic {
    let span = location_span(file, err);
    let text = bare_text(err);
    let Some(&(_, code)) = SERDE_MESSAGES
        .iter()
        .find(|(prefix, _)| text.starts_with(prefix) || text.contains(&format!(": {prefix}")))
    else {
        // Not one of serde's messages: the document itself is unreadable.
        return syntax_error(file, err);
    };
    let (path, message) = split_path(&text);
    let place = path.map_or(String::new(), |p| format!(" in `{p}`"));
    let (name, expected) = quoted_names(message);
    let expected_list = expected
        .iter()
        .map(|e| format!("`{e}`"))
        .collect::<Vec<_>>()
        .join(", ");
    let name = name.unwrap_or("");
    match code {
        codes::UNKNOWN_FIELD | codes::UNKNOWN_VARIANT => {
            let what = if code == codes::UNKNOWN_FIELD {
                "field"
            } else {
                "name"
            };
            let mut help = did_you_mean(name, expected.iter().copied()).unwrap_or_default();
            if !help.is_empty() {
                help.push(' ');
            }
            if expected.is_empty() {
                help.push_str("nothing may be written here");
            } else {
                help.push_str(&format!("expected one of {expected_list}"));
            }
            Diagnostic::error(code, span, format!("unknown {what} `{name}`{place}")).with_help(help)
        }
        codes::MISSING_FIELD => {
            Diagnostic::error(code, span, format!("missing field `{name}`{place}")).with_help(
                format!("add `{name}:` here (see the catalogue reference in README.md)"),
            )
        }
        codes::DUPLICATE_FIELD => {
            Diagnostic::error(code, span, format!("field `{name}` is given twice{place}"))
                .with_help("keep one of them")
        }
        _ => Diagnostic::error(code, span, format!("{message}{place}"))
            .with_help("see the catalogue reference in README.md for what belongs here"),
    }
}

/// Collects the semantic mistakes found in one file, each placed by its path.
pub(crate) struct Report<'f> {
    file: &'f SourceFile,
    /// What was found so far.
    pub diagnostics: Vec<Diagnostic>,
}

impl<'f> Report<'f> {
    /// An empty report on `file`.
    pub fn new(file: &'f SourceFile) -> Self {
        Report {
            file,
            diagnostics: Vec::new(),
        }
    }

    /// The span of the node at `path`.
    pub fn span(&self, path: &YamlPath) -> Span {
        span_of(self.file, path)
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

    /// True when nothing was found.
    pub fn is_clean(&self) -> bool {
        self.diagnostics.is_empty()
    }
}

// ---------------------------------------------------------------------------------------
// Locating a node by failing on purpose when the walk reaches it.

struct Seek<'p> {
    segs: &'p [Seg],
    at_key: bool,
    found: &'p Cell<bool>,
}

impl<'de> DeserializeSeed<'de> for Seek<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        if self.segs.is_empty() {
            self.found.set(true);
            return deserializer.deserialize_any(Stop);
        }
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Seek<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any value")
    }

    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0;
        loop {
            let hit = matches!(self.segs.first(), Some(Seg::Index(n)) if *n == i);
            let more = if hit {
                let seek = Seek {
                    segs: &self.segs[1..],
                    at_key: self.at_key,
                    found: self.found,
                };
                seq.next_element_seed(seek)?.is_some()
            } else {
                seq.next_element::<IgnoredAny>()?.is_some()
            };
            if !more {
                return Ok(());
            }
            i += 1;
        }
    }

    fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let (name, nth) = match self.segs.first() {
            Some(Seg::Key(name, nth)) => (Some(name.as_str()), *nth),
            _ => (None, 0),
        };
        let last = self.segs.len() == 1;
        let mut seen = 0;
        loop {
            let key = KeySeed {
                name,
                nth,
                seen: &mut seen,
                stop_here: last && self.at_key,
                found: self.found,
            };
            match map.next_key_seed(key)? {
                None => return Ok(()),
                Some(true) => map.next_value_seed(Seek {
                    segs: &self.segs[1..],
                    at_key: self.at_key,
                    found: self.found,
                })?,
                Some(false) => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
    }
}

/// Reads a key; says whether it is the wanted one, failing there if the key is the target.
struct KeySeed<'a> {
    name: Option<&'a str>,
    nth: usize,
    seen: &'a mut usize,
    stop_here: bool,
    found: &'a Cell<bool>,
}

impl<'de> DeserializeSeed<'de> for KeySeed<'_> {
    type Value = bool;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<bool, D::Error> {
        deserializer.deserialize_str(self)
    }
}

impl Visitor<'_> for KeySeed<'_> {
    type Value = bool;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a key")
    }

    // Fails inside the visitor, so that serde_yaml attaches the key's own position.
    fn visit_str<E: de::Error>(self, key: &str) -> Result<bool, E> {
        if Some(key) != self.name {
            return Ok(false);
        }
        let hit = *self.seen == self.nth;
        *self.seen += 1;
        if hit && self.stop_here {
            self.found.set(true);
            return Err(E::custom("found"));
        }
        Ok(hit)
    }
}

/// Fails on whatever value it is given, so that serde_yaml reports the value's position.
struct Stop;

impl Visitor<'_> for Stop {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("nothing (locating a value)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, path: YamlPath) -> (usize, usize, String) {
        let file = SourceFile::new("t.yaml", text);
        let span = span_of(&file, &path);
        let (l, c) = span.start_line_col();
        (l, c, span.text().to_owned())
    }

    #[test]
    fn locates_values_keys_and_repeated_keys() {
        let text = "a:\n  b: [x, \"y z\", w]\n  c: 1\nd: {e: 2}\na: again\n";
        let root = YamlPath::root();
        assert_eq!(
            at(text, root.key("a").key("b").index(1)),
            (2, 10, "\"y z\"".into())
        );
        assert_eq!(at(text, root.key("a").key("c")), (3, 6, "1".into()));
        assert_eq!(
            at(text, root.key("a").key("c").the_key()),
            (3, 3, "c".into())
        );
        assert_eq!(at(text, root.key("d").key("e")), (4, 8, "2".into()));
        assert_eq!(at(text, root.key_nth("a", 1).the_key()), (5, 1, "a".into()));
        assert_eq!(at(text, root.key_nth("a", 1)), (5, 4, "again".into()));
        // A path that does not exist falls back to the start of the file.
        assert_eq!(at(text, root.key("zz")), (1, 1, "".into()));
    }

    #[test]
    fn columns_count_characters() {
        let text = "é: {ü: [1, 2]}\n";
        let path = YamlPath::root().key("é").key("ü").index(1);
        assert_eq!(at(text, path), (1, 12, "2".into()));
    }
}
