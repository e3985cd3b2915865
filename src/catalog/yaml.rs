//! Reading a catalogue file with serde_yaml and turning its errors into diagnostics: a YAML
//! syntax error, or serde's unknown, missing, duplicate or mistyped fields, each with its
//! own code and a span into the file.

use serde::de::{DeserializeOwned, IgnoredAny};

use super::codes;
use super::locate::{YamlPath, find, parse_serde_path, token_span};
use super::names::suggest;
use crate::grammar::{Diagnostic, SourceFile, Span};

/// Deserialises `file` as `T`, or returns the diagnostic of the first mistake (serde stops
/// at the first one).
pub(crate) fn parse<T: DeserializeOwned>(file: &SourceFile) -> Result<T, Vec<Diagnostic>> {
    // Pure YAML syntax first, so that syntax errors get their own code.
    if let Err(err) = serde_yaml::from_str::<IgnoredAny>(file.text()) {
        return Err(vec![syntax_error(file, &err)]);
    }
    serde_yaml::from_str::<T>(file.text()).map_err(|err| vec![schema_error(file, &err)])
}

fn location_span(file: &SourceFile, err: &serde_yaml::Error) -> Span {
    match err.location() {
        Some(loc) => token_span(file, file.offset(loc.line(), loc.column())),
        None => file.span(0, 0),
    }
}

/// The error text without serde_yaml's ` at line L column C` suffix, in the words of the
/// file format rather than of Rust (the schema's structs are renamed to what they look like).
fn bare_text(err: &serde_yaml::Error) -> String {
    let text = err
        .to_string()
        .replace("expected struct ", "expected ")
        .replace("expected f64", "expected a number");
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
    let text = bare_text(err);
    let line = err.location().map_or("", |loc| file.line_text(loc.line()));
    let help = if text.contains("tag") {
        TAG_HELP
    } else if line.trim_start_matches(' ').starts_with('\t') {
        "YAML indents with spaces, not tabs: replace the tab at the start of this line"
    } else {
        "fix the YAML syntax (indentation, `key: value`, closing brackets and quotes)"
    };
    // libyaml says what it was reading and where that began: show it as a second label.
    let (problem, context) = split_context(&text);
    let diagnostic = Diagnostic::error(
        codes::YAML_SYNTAX,
        location_span(file, err),
        format!("YAML syntax error: {problem}"),
    )
    .with_help(help);
    match context {
        Some((what, line, column)) => {
            let start = token_span(file, file.offset(line, column));
            diagnostic.with_label(start, format!("{what} that starts here"))
        }
        None => diagnostic,
    }
}

/// Splits libyaml's `PROBLEM, while parsing WHAT at line L column C` into the problem and
/// (`while parsing WHAT`, L, C).
fn split_context(text: &str) -> (&str, Option<(&str, usize, usize)>) {
    let Some(i) = text.find(", while ") else {
        return (text, None);
    };
    let (problem, rest) = (&text[..i], &text[i + 2..]);
    let Some(j) = rest.rfind(" at line ") else {
        return (text, None);
    };
    let mut numbers = rest[j + " at line ".len()..].split(" column ");
    let line = numbers.next().and_then(|n| n.trim().parse().ok());
    let column = numbers.next().and_then(|n| n.trim().parse().ok());
    match (line, column) {
        (Some(line), Some(column)) => (problem, Some((&rest[..j], line, column))),
        _ => (text, None),
    }
}

/// `!` starts a YAML tag, which catalogue files never use; the usual cause is `!P`.
const TAG_HELP: &str = "`!` starts a YAML tag, which catalogue files do not use: list cleared \
    bits under `lacks` (`holds: { has: [G], lacks: [P] }`), or quote the text";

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
            let mut help = suggest(name, expected.iter().copied()).unwrap_or_default();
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
            // Point at the key that owns the incomplete mapping, when there is one.
            let owner = path.map(parse_serde_path).filter(|p| p.ends_with_key());
            let span = owner.and_then(|p| find(file, &p.the_key())).unwrap_or(span);
            Diagnostic::error(code, span, format!("missing field `{name}`{place}")).with_help(
                format!("add `{name}:` here (see the catalogue reference in README.md)"),
            )
        }
        codes::DUPLICATE_FIELD => {
            // Point at the second occurrence of the field.
            let mapping = path.map_or_else(YamlPath::root, parse_serde_path);
            let second = mapping.key_nth(name, 1).the_key();
            let span = find(file, &second).unwrap_or(span);
            Diagnostic::error(code, span, format!("field `{name}` is given twice{place}"))
                .with_help("keep one of them")
        }
        _ if message.starts_with("invalid type: enum") => {
            Diagnostic::error(code, span, format!("{message}{place}")).with_help(TAG_HELP)
        }
        _ => Diagnostic::error(code, span, format!("{message}{place}"))
            .with_help("see the catalogue reference in README.md for what belongs here"),
    }
}
