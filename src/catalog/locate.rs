//! Where a value sits in a YAML file. serde_yaml reports a position only with an error, so
//! to place a mistake found after deserialisation (an unknown bit, a default out of range),
//! a [`YamlIndex`] parses the file once more with an event parser that keeps positions
//! (`saphyr-parser`) and keeps the position of every key and value by its path; each lookup
//! then walks the path down that tree, one map look-up per key. No text is searched, and the
//! file is parsed once however many mistakes it has.

use std::collections::HashMap;

use saphyr_parser::{Event, Parser};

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

/// The position of every key and value of one YAML file, by path.
pub(crate) struct YamlIndex {
    file: SourceFile,
    /// The document's root node; `None` when the file has none (or does not parse).
    root: Option<Node>,
}

/// A node: where it starts (a byte offset) and what it contains.
struct Node {
    at: usize,
    children: Children,
}

enum Children {
    Leaf,
    Sequence(Vec<Node>),
    /// Entries in order (the key's offset and the value), and for each key name the indices
    /// of its entries (a key may be written more than once).
    Mapping(Vec<(usize, Node)>, HashMap<String, Vec<usize>>),
}

/// A collection being read.
enum Open {
    Sequence(usize, Vec<Node>),
    Mapping {
        at: usize,
        entries: Vec<(usize, Node)>,
        keys: HashMap<String, Vec<usize>>,
        /// The key just read (name and offset), waiting for its value.
        key: Option<(String, usize)>,
    },
}

impl YamlIndex {
    /// Parses `file` once and keeps every node's position (what parses before a syntax error;
    /// serde_yaml has accepted the files this is used on).
    pub fn new(file: &SourceFile) -> Self {
        let text = file.text();
        let mut offsets = CharOffsets::new(text);
        let mut stack: Vec<Open> = Vec::new();
        let mut root = None;
        for event in Parser::new_from_str(text) {
            let Ok((event, span)) = event else {
                break;
            };
            let at = offsets.byte_offset(span.start.index());
            let done = match event {
                Event::Scalar(value, ..) => {
                    if let Some(Open::Mapping {
                        key: key @ None, ..
                    }) = stack.last_mut()
                    {
                        *key = Some((value.into_owned(), at));
                        continue;
                    }
                    Node {
                        at,
                        children: Children::Leaf,
                    }
                }
                Event::Alias(_) => Node {
                    at,
                    children: Children::Leaf,
                },
                Event::SequenceStart(..) => {
                    stack.push(Open::Sequence(at, Vec::new()));
                    continue;
                }
                Event::MappingStart(..) => {
                    stack.push(Open::Mapping {
                        at,
                        entries: Vec::new(),
                        keys: HashMap::new(),
                        key: None,
                    });
                    continue;
                }
                Event::SequenceEnd | Event::MappingEnd => match stack.pop() {
                    Some(Open::Sequence(at, items)) => Node {
                        at,
                        children: Children::Sequence(items),
                    },
                    Some(Open::Mapping {
                        at, entries, keys, ..
                    }) => Node {
                        at,
                        children: Children::Mapping(entries, keys),
                    },
                    None => break,
                },
                Event::DocumentEnd | Event::StreamEnd => break,
                _ => continue,
            };
            match stack.last_mut() {
                None => {
                    root = Some(done);
                }
                Some(Open::Sequence(_, items)) => items.push(done),
                Some(Open::Mapping {
                    entries, keys, key, ..
                }) => match key.take() {
                    Some((name, key_at)) => {
                        keys.entry(name).or_default().push(entries.len());
                        entries.push((key_at, done));
                    }
                    // A collection used as a key: no path names it.
                    None => *key = Some((String::new(), done.at)),
                },
            }
        }
        YamlIndex {
            file: file.clone(),
            root,
        }
    }

    /// The span of the node at `path` (the file's start if there is none).
    pub fn span(&self, path: &YamlPath) -> Span {
        self.find(path).unwrap_or_else(|| self.file.span(0, 0))
    }

    /// The span of the node at `path`, if there is one.
    pub fn find(&self, path: &YamlPath) -> Option<Span> {
        let mut node = self.root.as_ref()?;
        let mut at = node.at;
        for seg in &path.segs {
            (at, node) = match (seg, &node.children) {
                (Seg::Index(i), Children::Sequence(items)) => {
                    let item = items.get(*i)?;
                    (item.at, item)
                }
                (Seg::Key(name, nth), Children::Mapping(entries, keys)) => {
                    let &entry = keys.get(name)?.get(*nth)?;
                    let (key_at, value) = entries.get(entry)?;
                    (if path.at_key { *key_at } else { value.at }, value)
                }
                _ => return None,
            };
        }
        if path.segs.is_empty() {
            at = node.at;
        }
        Some(token_span(&self.file, at))
    }
}

/// Byte offsets of character indices, found by walking from the last one asked (the parser
/// asks in nearly increasing order, so all the walks together are linear in the text).
struct CharOffsets<'t> {
    text: &'t str,
    chars: usize,
    bytes: usize,
}

impl<'t> CharOffsets<'t> {
    fn new(text: &'t str) -> Self {
        CharOffsets {
            text,
            chars: 0,
            bytes: 0,
        }
    }

    fn byte_offset(&mut self, chars: usize) -> usize {
        while self.chars < chars {
            let Some(c) = self.text[self.bytes..].chars().next() else {
                break;
            };
            self.bytes += c.len_utf8();
            self.chars += 1;
        }
        while self.chars > chars {
            let Some(c) = self.text[..self.bytes].chars().next_back() else {
                break;
            };
            self.bytes -= c.len_utf8();
            self.chars -= 1;
        }
        self.bytes
    }
}

/// The span of the node at `path` in `file`, if there is one (parses the file: for a single
/// look-up; keep a [`YamlIndex`] for several).
pub(crate) fn find(file: &SourceFile, path: &YamlPath) -> Option<Span> {
    YamlIndex::new(file).find(path)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, path: YamlPath) -> (usize, usize, String) {
        let file = SourceFile::new("t.yaml", text);
        let span = YamlIndex::new(&file).span(&path);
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
