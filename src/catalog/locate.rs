//! Where a value sits in a YAML file. serde_yaml reports a position only with an error, so
//! to place a mistake found after deserialisation (an unknown bit, a default out of range),
//! [`span_of`] walks the document again along the value's path and fails on purpose at the
//! target node; the position serde_yaml attaches to that failure is the node's position. No
//! text is searched.

use std::cell::Cell;
use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, IgnoredAny, Visitor};

use super::raw::PRIMITIVES;
use crate::grammar::{SourceFile, Span};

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

    /// True when the last segment is a key (not an index, not the root).
    pub fn ends_with_key(&self) -> bool {
        matches!(self.segs.last(), Some(Seg::Key(..)))
    }

    /// The same path with its last key's first occurrence.
    pub fn first_occurrence(mut self) -> Self {
        if let Some(Seg::Key(_, nth)) = self.segs.last_mut() {
            *nth = 0;
        }
        self
    }

    /// The key of the last segment instead of its value.
    pub fn the_key(mut self) -> Self {
        self.at_key = true;
        self
    }
}

/// The span of the node at `path` in `file` (the file's start if it cannot be found).
pub(crate) fn span_of(file: &SourceFile, path: &YamlPath) -> Span {
    find(file, path).unwrap_or_else(|| file.span(0, 0))
}

/// The span of the node at `path` in `file`, if there is one.
pub(crate) fn find(file: &SourceFile, path: &YamlPath) -> Option<Span> {
    let found = Cell::new(false);
    let seek = Seek {
        segs: &path.segs,
        at_key: path.at_key,
        found: &found,
    };
    let err = seek
        .deserialize(serde_yaml::Deserializer::from_str(file.text()))
        .err()?;
    let loc = err.location().filter(|_| found.get())?;
    Some(token_span(file, file.offset(loc.line(), loc.column())))
}

/// Reads serde_yaml's display of a path (`classes.cup`, `steps[0].arm.move_linear`) back
/// into a [`YamlPath`]. Keys containing dots are only the primitives' names, rejoined here.
pub(crate) fn parse_serde_path(text: &str) -> YamlPath {
    let mut path = YamlPath::root();
    if text == "." {
        return path;
    }
    let mut pieces = text.split('.').peekable();
    while let Some(piece) = pieces.next() {
        let (mut key, mut indices) = match piece.find('[') {
            Some(i) => (piece[..i].to_owned(), &piece[i..]),
            None => (piece.to_owned(), ""),
        };
        if let Some(next) = pieces.peek() {
            let joined = format!("{key}.{}", next.split('[').next().unwrap_or(""));
            if indices.is_empty() && PRIMITIVES.contains(&joined.as_str()) {
                let next = pieces.next().unwrap_or("");
                key = joined;
                indices = next.find('[').map_or("", |i| &next[i..]);
            }
        }
        if !key.is_empty() {
            path = path.key(&key);
        }
        for index in indices.split(['[', ']']).filter(|s| !s.is_empty()) {
            if let Ok(i) = index.parse() {
                path = path.index(i);
            }
        }
    }
    path
}

/// The span of the YAML token starting at `start`: a quoted scalar up to its closing quote,
/// a plain scalar or key up to the end of its text on the line.
pub(crate) fn token_span(file: &SourceFile, start: usize) -> Span {
    let rest = &file.text()[start..];
    let line = rest.split(['\n', '\r']).next().unwrap_or("");
    let len = match line.chars().next() {
        Some(q @ ('"' | '\'')) => line[1..].find(q).map_or(line.len(), |i| i + 2),
        Some('[' | '{') => matching_bracket(line).unwrap_or(1),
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

/// The length of the flow collection opening `line`, if it closes on the same line.
fn matching_bracket(line: &str) -> Option<usize> {
    let mut depth = 0usize;
    for (i, c) in line.char_indices() {
        match c {
            '[' | '{' => depth += 1,
            ']' | '}' => {
                depth = depth.checked_sub(1)?;
                if depth == 0 {
                    return Some(i + 1);
                }
            }
            _ => {}
        }
    }
    None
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
    fn reads_serde_paths() {
        let root = YamlPath::root();
        assert_eq!(parse_serde_path("."), root);
        assert_eq!(
            parse_serde_path("classes.cup"),
            root.key("classes").key("cup")
        );
        assert_eq!(
            parse_serde_path("steps[0].arm.move_relative.offset_m[2]"),
            root.key("steps")
                .index(0)
                .key("arm.move_relative")
                .key("offset_m")
                .index(2)
        );
        assert_eq!(parse_serde_path("wait"), root.key("wait"));
    }

    #[test]
    fn columns_count_characters() {
        let text = "é: {ü: [1, 2]}\n";
        let path = YamlPath::root().key("é").key("ü").index(1);
        assert_eq!(at(text, path), (1, 12, "2".into()));
    }
}
