//! pest's parse errors as `E001` diagnostics in a grammar author's words.

use pest::error::{Error, ErrorVariant, InputLocation};

use super::diagnostic::{Diagnostic, SYNTAX_ERROR, did_you_mean};
use super::parser::Rule;
use super::span::{SourceFile, Span};

/// The language's keywords and the rules that match them.
const KEYWORDS: &[(Rule, &str)] = &[
    (Rule::kw_grammar, "grammar"),
    (Rule::kw_state, "state"),
    (Rule::kw_initial, "initial"),
    (Rule::kw_kind, "kind"),
    (Rule::kw_on, "on"),
    (Rule::kw_ignore, "ignore"),
    (Rule::kw_from, "from"),
    (Rule::kw_to, "to"),
    (Rule::kw_do, "do"),
    (Rule::kw_when, "when"),
    (Rule::kw_property, "property"),
    (Rule::kw_never, "never"),
    (Rule::kw_always, "always"),
    (Rule::kw_reaches, "reaches"),
    (Rule::kw_unless, "unless"),
    (Rule::kw_holds, "holds"),
    (Rule::kw_at, "at"),
    (Rule::kw_intent, "intent"),
    (Rule::kw_grasp_lost, "grasp_lost"),
    (Rule::kw_action_failed, "action_failed"),
    (Rule::kw_entry, "entry"),
    (Rule::kw_grip, "grip"),
    (Rule::kw_open, "open"),
    (Rule::kw_closed, "closed"),
    (Rule::kw_nothing, "nothing"),
    (Rule::kw_any, "any"),
    (Rule::kw_not, "not"),
    (Rule::kw_and, "and"),
    (Rule::kw_or, "or"),
    (Rule::kw_class, "class"),
];

/// The keyword a rule matches, if it is a keyword rule.
pub fn keyword_of(rule: Rule) -> Option<&'static str> {
    KEYWORDS
        .iter()
        .find(|(r, _)| *r == rule)
        .map(|(_, word)| *word)
}

/// True if `word` is a keyword of the language (and so cannot be a name).
pub fn is_keyword(word: &str) -> bool {
    KEYWORDS.iter().any(|(_, w)| *w == word)
}

/// What a rule stands for, in the words of the error message.
fn phrase(rule: Rule) -> String {
    if let Some(word) = keyword_of(rule) {
        return format!("`{word}`");
    }
    let text = match rule {
        Rule::grammar_name => "the grammar's name",
        Rule::item => "a declaration (`state`, `initial`, `kind`, `on`, `ignore` or `property`)",
        Rule::state_name | Rule::sources => "a state name",
        Rule::kind_name => "a kind name",
        Rule::bit_name | Rule::literal => "an affordance bit or kind name",
        Rule::class_name => "an object class name",
        Rule::action_name | Rule::call => "an action",
        Rule::arg | Rule::param_name | Rule::value_name => {
            "an argument (a value such as `gaze`, or `name = number`)"
        }
        Rule::number => "a number",
        Rule::comma => "`,`",
        Rule::eq => "`=`",
        Rule::bang => "`!`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::grip => "`open` or `closed`",
        Rule::holds => "`nothing` or a pattern",
        Rule::pattern => "a pattern (a kind name, affordance bits such as `G !P`, or `any`)",
        Rule::event | Rule::intent => {
            "an event (`intent at ...`, `grasp_lost`, `action_failed` or `entry`)"
        }
        Rule::guard => "`when`",
        Rule::gor | Rule::gand | Rule::gnot => "a condition (`class NAME`, `not ...` or `( ... )`)",
        Rule::actions => "`do`",
        Rule::property | Rule::never | Rule::always => "`never` or `always`",
        Rule::never_at => "`at`",
        Rule::unless_holds => "`unless`",
        Rule::EOI => "the end of the file",
        Rule::state => "`state`",
        Rule::initial => "`initial`",
        Rule::kind => "`kind`",
        Rule::transition => "`on`",
        Rule::ignore => "`ignore`",
        Rule::file => "`grammar`",
        _ => "another token",
    };
    text.to_owned()
}

/// True for rules that stand for a name chosen by the author.
fn is_name(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::grammar_name
            | Rule::state_name
            | Rule::sources
            | Rule::kind_name
            | Rule::bit_name
            | Rule::literal
            | Rule::class_name
            | Rule::action_name
            | Rule::call
            | Rule::arg
            | Rule::param_name
            | Rule::value_name
            | Rule::pattern
    )
}

/// `a`, `a or b`, `a, b or c`.
fn one_of(phrases: &[String]) -> String {
    match phrases {
        [] => "something else".to_owned(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// The extent of the token starting at byte `at`: a word or number, or one character.
fn token_at(text: &str, at: usize) -> usize {
    let rest = &text[at..];
    let wordy = |c: char| c.is_alphanumeric() || c == '_' || c == '.';
    let mut chars = rest.char_indices();
    let len = match chars.next() {
        None => 0,
        Some((_, c))
            if wordy(c) || (c == '-' && rest[1..].starts_with(|d: char| d.is_ascii_digit())) =>
        {
            chars
                .find(|(_, c)| !wordy(*c))
                .map_or(rest.len(), |(i, _)| i)
        }
        Some((_, c)) => c.len_utf8(),
    };
    at + len
}

/// Converts a pest error on `file` into an `E001` diagnostic at the offending token.
pub fn diagnostic(file: &SourceFile, error: &Error<Rule>) -> Diagnostic {
    let at = match error.location {
        InputLocation::Pos(at) => at,
        InputLocation::Span((start, _)) => start,
    };
    let text = file.text();
    // At the end of the file, point just past the last code rather than at an empty line.
    let span = if at >= text.len() {
        let end = text.trim_end().len();
        file.span(end, end)
    } else {
        file.span(at, token_at(text, at))
    };
    match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => expected(span, positives),
        // pest's only custom error: its guard against running out of stack.
        ErrorVariant::CustomError { .. } => {
            Diagnostic::error(SYNTAX_ERROR, span, "the file nests too deeply to be read")
                .with_help("remove redundant parentheses and `not`s")
        }
    }
}

/// Where a phrase goes in the list of what was expected: names first, the end of file last.
fn rank(rule: Rule) -> u8 {
    match rule {
        _ if is_name(rule) || rule == Rule::number => 0,
        Rule::comma | Rule::eq | Rule::bang | Rule::lparen | Rule::rparen => 1,
        Rule::item => 3,
        Rule::EOI => 4,
        _ => 2,
    }
}

/// "expected X, found Y", with help for the common mistakes.
fn expected(span: Span, positives: &[Rule]) -> Diagnostic {
    let mut rules = positives.to_vec();
    rules.sort_by_key(|r| rank(*r));
    let mut phrases: Vec<String> = Vec::new();
    for rule in &rules {
        let p = phrase(*rule);
        if !phrases.contains(&p) {
            phrases.push(p);
        }
    }
    let wanted = one_of(&phrases);
    let token = span.text().to_owned();
    let found = if token.is_empty() {
        "the end of the file".to_owned()
    } else if is_keyword(&token) {
        format!("keyword `{token}`")
    } else {
        format!("`{token}`")
    };
    let help = help(&span, &token, positives);
    let diagnostic = Diagnostic::error(
        SYNTAX_ERROR,
        span,
        format!("expected {wanted}, found {found}"),
    )
    .with_primary_label(format!("expected {wanted}"));
    match help {
        Some(help) => diagnostic.with_help(help),
        None => diagnostic,
    }
}

/// The most useful hint for a syntax error at `span` (holding `token`), if any.
fn help(span: &Span, token: &str, positives: &[Rule]) -> Option<String> {
    let before = words_before(span);
    let text = span.file.text();
    if token == "any" && text[..span.start].trim_end().ends_with('!') {
        return Some("`any` matches every object and cannot be negated".to_owned());
    }
    if is_keyword(token) && positives.iter().all(|r| is_name(*r)) {
        // `state to = ...`: the keyword is meant as a name; otherwise a name is missing.
        return Some(if text[span.end..].trim_start().starts_with('=') {
            format!(
                "`{token}` is a keyword, so it cannot be used as a name; choose another name (e.g. `{token}_`)"
            )
        } else {
            format!("a name is missing before `{token}` (a keyword, which cannot be a name)")
        });
    }
    if token == ";" {
        return Some("declarations need no `;`: each one starts with its keyword".to_owned());
    }
    if positives.contains(&Rule::kw_grammar) {
        return Some("a grammar file starts with `grammar NAME`".to_owned());
    }
    if token.chars().next().is_some_and(|c| !c.is_ascii()) {
        return Some("names use ASCII letters, digits and `_`; comments start with `#`".to_owned());
    }
    if let Some(help) = close_keyword(token, positives) {
        return Some(help);
    }
    // A misspelt keyword earlier on the line was read as a name (`form` for `from`).
    let line = span.start_line_col().0;
    for word in before
        .iter()
        .rev()
        .filter(|w| w.line == line && !is_keyword(w.text))
    {
        if let Some(suggestion) = close_keyword(word.text, positives) {
            return Some(format!(
                "`{}` is read as a name here; {suggestion}",
                word.text
            ));
        }
    }
    if positives.contains(&Rule::number) {
        return Some("a number looks like `3`, `-0.5` or `1.5e-3`".to_owned());
    }
    if positives.contains(&Rule::rparen) {
        return Some(if positives.contains(&Rule::comma) {
            "an argument list ends with `)`".to_owned()
        } else {
            "every `(` needs a matching `)`".to_owned()
        });
    }
    let declaration = before.iter().rev().find_map(|w| declaration_form(w.text))?;
    Some(declaration.to_owned())
}

/// How each declaration reads, by its first keyword.
fn declaration_form(keyword: &str) -> Option<&'static str> {
    Some(match keyword {
        "state" => "a state reads `state NAME = grip open|closed, holds nothing|PATTERN`",
        "initial" => "the initial state is declared as `initial STATE`",
        "kind" => "a kind reads `kind NAME = PATTERN`, e.g. `kind cup = G P`",
        "on" => {
            "a transition reads `on EVENT [when CONDITION] from STATE, ... to STATE [do ACTION, ...]`"
        }
        "ignore" => "an ignore reads `ignore EVENT [when CONDITION] from STATE, ...`",
        "property" => {
            "a property reads `property never ACTION [at PATTERN] [unless holds PATTERN]` or `property always reaches STATE`"
        }
        _ => return None,
    })
}

/// A word of the source and its 1-based line.
struct Word<'t> {
    text: &'t str,
    line: usize,
}

/// The words (names and keywords) of the file before `span`, comments skipped.
fn words_before(span: &Span) -> Vec<Word<'_>> {
    let text = &span.file.text()[..span.start];
    text.split('\n')
        .enumerate()
        .flat_map(|(i, line)| {
            let code = line.split('#').next().unwrap_or_default();
            code.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_'))
                .map(move |w| Word {
                    text: w,
                    line: i + 1,
                })
        })
        .collect()
}

/// `did you mean `to`?` when the token is a misspelling of an expected keyword.
fn close_keyword(token: &str, positives: &[Rule]) -> Option<String> {
    if token.is_empty() || is_keyword(token) {
        return None;
    }
    let mut candidates: Vec<&str> = positives.iter().filter_map(|r| keyword_of(*r)).collect();
    if positives.contains(&Rule::grip) {
        candidates.extend(["open", "closed"]);
    }
    if positives.contains(&Rule::holds) {
        candidates.push("nothing");
    }
    if positives.contains(&Rule::item) {
        candidates.extend(["state", "initial", "kind", "on", "ignore", "property"]);
    }
    if positives
        .iter()
        .any(|r| matches!(r, Rule::event | Rule::intent))
    {
        candidates.extend(["intent", "grasp_lost", "action_failed", "entry"]);
    }
    if positives
        .iter()
        .any(|r| matches!(r, Rule::property | Rule::never | Rule::always))
    {
        candidates.extend(["never", "always"]);
    }
    did_you_mean(token, candidates)
}
