//! Syntax errors as `E001` diagnostics in a grammar author's words: what the parser expected
//! at the offending token, what it found, and a hint for the common mistakes.

use super::diagnostic::{Diagnostic, SYNTAX_ERROR, did_you_mean};
use super::parser::Rule;
use super::span::{SourceFile, Span};

/// The keywords, in the order of the README's language reference and of `grammar.pest`
/// (`tests/grammar_language.rs` keeps the three lists the same).
const KEYWORDS: [&str; 30] = [
    "grammar",
    "state",
    "initial",
    "kind",
    "on",
    "ignore",
    "from",
    "to",
    "do",
    "when",
    "property",
    "never",
    "always",
    "reaches",
    "unless",
    "holds",
    "at",
    "intent",
    "grasp_lost",
    "action_failed",
    "entry",
    "grip",
    "open",
    "closed",
    "nothing",
    "any",
    "not",
    "and",
    "or",
    "class",
];

/// A keyword of the language (a word that cannot be a name), by its place in [`KEYWORDS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Keyword(usize);

impl Keyword {
    const GRAMMAR: Keyword = Keyword(0);

    /// The keyword spelt `word`, if it is one.
    fn of(word: &str) -> Option<Keyword> {
        KEYWORDS.iter().position(|&k| k == word).map(Keyword)
    }

    /// How the keyword is spelt.
    fn word(self) -> &'static str {
        KEYWORDS[self.0]
    }
}

/// Something the parser can expect at a token. The order of the variants is the order in
/// which a message lists things of the same rank (see [`rank`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Expected {
    /// A declaration: `state`, `initial`, `kind`, `on`, `ignore` or `property`.
    Item,
    /// `open` or `closed`.
    Grip,
    /// `nothing` or a pattern.
    Holds,
    /// A pattern.
    Pattern,
    /// Another literal of a pattern.
    Literal,
    /// An event.
    Event,
    /// A condition: `class NAME`, `not ...` or `( ... )`.
    Condition,
    /// An action's argument.
    Arg,
    /// `never` or `always`.
    PropertyForm,
    /// The grammar's name.
    GrammarName,
    /// A state name.
    StateName,
    /// A kind name.
    KindName,
    /// An affordance bit (or kind) name.
    BitName,
    /// An object class name.
    ClassName,
    /// An action name.
    ActionName,
    /// A number.
    Number,
    /// `,`.
    Comma,
    /// `=`.
    Eq,
    /// `(`.
    LParen,
    /// `)`.
    RParen,
    /// A keyword.
    Keyword(Keyword),
    /// The end of the file.
    End,
}

/// The fixed variants of [`Expected`] before the keywords, in order.
const BEFORE_KEYWORDS: [Expected; 20] = [
    Expected::Item,
    Expected::Grip,
    Expected::Holds,
    Expected::Pattern,
    Expected::Literal,
    Expected::Event,
    Expected::Condition,
    Expected::Arg,
    Expected::PropertyForm,
    Expected::GrammarName,
    Expected::StateName,
    Expected::KindName,
    Expected::BitName,
    Expected::ClassName,
    Expected::ActionName,
    Expected::Number,
    Expected::Comma,
    Expected::Eq,
    Expected::LParen,
    Expected::RParen,
];

impl Expected {
    /// The position of the variant in the order of [`Expected`].
    fn index(self) -> u32 {
        let keywords = BEFORE_KEYWORDS.len() as u32;
        match self {
            Expected::Keyword(k) => keywords + k.0 as u32,
            Expected::End => keywords + KEYWORDS.len() as u32,
            other => BEFORE_KEYWORDS
                .iter()
                .position(|&e| e == other)
                .unwrap_or(0) as u32,
        }
    }

    /// The variant at `index` (the inverse of [`Expected::index`]).
    fn at(index: u32) -> Option<Expected> {
        let index = index as usize;
        let keywords = BEFORE_KEYWORDS.len();
        if let Some(&e) = BEFORE_KEYWORDS.get(index) {
            Some(e)
        } else if index - keywords < KEYWORDS.len() {
            Some(Expected::Keyword(Keyword(index - keywords)))
        } else {
            (index == keywords + KEYWORDS.len()).then_some(Expected::End)
        }
    }
}

/// A set of [`Expected`], iterated in the order of the variants.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct ExpectedSet(u64);

impl ExpectedSet {
    /// Adds `e`.
    pub(super) fn insert(&mut self, e: Expected) {
        self.0 |= 1 << e.index();
    }

    /// The members, in order.
    fn iter(self) -> impl Iterator<Item = Expected> {
        (0..u64::BITS)
            .filter(move |i| self.0 & (1 << i) != 0)
            .filter_map(Expected::at)
    }
}

/// What pest's rule `rule` stands for in a message, if anything: the rules that a syntax
/// error can name.
pub(super) fn expected_of(rule: Rule) -> Option<Expected> {
    Some(match rule {
        Rule::item => Expected::Item,
        Rule::grip => Expected::Grip,
        Rule::holds => Expected::Holds,
        Rule::pattern => Expected::Pattern,
        Rule::event => Expected::Event,
        Rule::gnot => Expected::Condition,
        Rule::arg | Rule::arg_name => Expected::Arg,
        Rule::property_form => Expected::PropertyForm,
        Rule::grammar_name => Expected::GrammarName,
        Rule::state_name => Expected::StateName,
        Rule::kind_name => Expected::KindName,
        Rule::bit_name => Expected::BitName,
        Rule::class_name => Expected::ClassName,
        Rule::action_name => Expected::ActionName,
        Rule::number => Expected::Number,
        Rule::comma => Expected::Comma,
        Rule::eq => Expected::Eq,
        Rule::lparen => Expected::LParen,
        Rule::rparen => Expected::RParen,
        Rule::EOI => Expected::End,
        _ if rule >= Rule::kw_grammar => {
            Expected::Keyword(Keyword::of(format!("{rule:?}").strip_prefix("kw_")?)?)
        }
        _ => return None,
    })
}

/// True if `word` is a keyword of the language (and so cannot be a name).
pub fn is_keyword(word: &str) -> bool {
    Keyword::of(word).is_some()
}

/// What an expected thing is, in the words of the error message.
fn phrase(e: Expected) -> String {
    let text = match e {
        Expected::Keyword(k) => return format!("`{}`", k.word()),
        Expected::GrammarName => "the grammar's name",
        Expected::Item => {
            "a declaration (`state`, `initial`, `kind`, `on`, `ignore` or `property`)"
        }
        Expected::StateName => "a state name",
        Expected::KindName => "a kind name",
        Expected::BitName | Expected::Literal => "an affordance bit or kind name",
        Expected::ClassName => "an object class name",
        Expected::ActionName => "an action",
        Expected::Arg => "an argument (a value such as `gaze`, or `name = number`)",
        Expected::Number => "a number",
        Expected::Comma => "`,`",
        Expected::Eq => "`=`",
        Expected::LParen => "`(`",
        Expected::RParen => "`)`",
        Expected::Grip => "`open` or `closed`",
        Expected::Holds => "`nothing` or a pattern",
        Expected::Pattern => "a pattern (a kind name, affordance bits such as `G !P`, or `any`)",
        Expected::Event => "an event (`intent at ...`, `grasp_lost`, `action_failed` or `entry`)",
        Expected::Condition => "a condition (`class NAME`, `not ...` or `( ... )`)",
        Expected::PropertyForm => "`never` or `always`",
        Expected::End => "the end of the file",
    };
    text.to_owned()
}

/// True for things that stand for a name chosen by the author.
fn is_name(e: Expected) -> bool {
    matches!(
        e,
        Expected::GrammarName
            | Expected::StateName
            | Expected::KindName
            | Expected::BitName
            | Expected::Literal
            | Expected::ClassName
            | Expected::ActionName
            | Expected::Arg
            | Expected::Pattern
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

/// An `E001` diagnostic for a syntax error at byte `at` of `file`: what was `expected` there
/// and what was found instead.
pub(super) fn diagnostic(file: &SourceFile, at: usize, expected: ExpectedSet) -> Diagnostic {
    let text = file.text();
    // At the end of the file, point just past the last code rather than at an empty line.
    let span = if at >= text.len() {
        let end = text.trim_end().len();
        file.span(end, end)
    } else {
        file.span(at, token_at(text, at))
    };
    let positives: Vec<Expected> = expected.iter().collect();
    self::expected(span, &positives)
}

/// Where a phrase goes in the list of what was expected: names first, the end of file last.
fn rank(e: Expected) -> u8 {
    match e {
        _ if is_name(e) || e == Expected::Number => 0,
        Expected::Comma | Expected::Eq | Expected::LParen | Expected::RParen => 1,
        Expected::Item => 3,
        Expected::End => 4,
        _ => 2,
    }
}

/// "expected X, found Y", with help for the common mistakes.
fn expected(span: Span, positives: &[Expected]) -> Diagnostic {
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
    } else if let Some(name) = invisible_char(&token) {
        name
    } else {
        format!("`{token}`")
    };
    let before = words_before(&span);
    let help = help(&span, &token, positives, &before);
    let opening = opening_label(&span, positives, &before);
    let mut diagnostic = Diagnostic::error(
        SYNTAX_ERROR,
        span,
        format!("expected {wanted}, found {found}"),
    )
    .with_primary_label(format!("expected {wanted}"));
    if let Some((at, label)) = opening {
        diagnostic = diagnostic.with_label(at, label);
    }
    match help {
        Some(help) => diagnostic.with_help(help),
        None => diagnostic,
    }
}

/// A second label where the unfinished construct opened: the `(` no `)` closes, or a `do`
/// with no action after it.
fn opening_label(
    span: &Span,
    positives: &[Expected],
    before: &[Word<'_>],
) -> Option<(Span, &'static str)> {
    let file = &span.file;
    if positives.contains(&Expected::RParen) {
        let at = unclosed_paren(&file.text()[..span.start])?;
        return Some((file.span(at, at + 1), "this `(` is not closed"));
    }
    let last = before.last()?;
    (positives.contains(&Expected::ActionName) && last.text == "do").then(|| {
        let at = file.span(last.start, last.start + 2);
        (at, "`do` needs at least one action")
    })
}

/// Where the innermost `(` of `text` that no `)` closes is, comments skipped.
fn unclosed_paren(text: &str) -> Option<usize> {
    let mut open = Vec::new();
    let mut in_comment = false;
    for (i, b) in text.bytes().enumerate() {
        match b {
            b'\n' | b'\r' => in_comment = false,
            _ if in_comment => {}
            b'#' => in_comment = true,
            b'(' => open.push(i),
            b')' => {
                open.pop();
            }
            _ => {}
        }
    }
    open.pop()
}

/// The most useful hint for a syntax error at `span` (holding `token`), if any.
fn help(span: &Span, token: &str, positives: &[Expected], before: &[Word<'_>]) -> Option<String> {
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
    if positives.contains(&Expected::Keyword(Keyword::GRAMMAR)) {
        return Some("a grammar file starts with `grammar NAME`".to_owned());
    }
    if let Some(help) = capitalised_keyword(token) {
        return Some(help);
    }
    if invisible_char(token).is_some() {
        return Some(
            "an invisible character is in the code (pasted text?): delete it or type a plain space"
                .to_owned(),
        );
    }
    if token.chars().next().is_some_and(|c| !c.is_ascii()) {
        return Some("names use ASCII letters, digits and `_`; comments start with `#`".to_owned());
    }
    if let Some(help) = close_keyword(token, positives) {
        return Some(help);
    }
    // A misspelt or capitalised keyword earlier on the line was read as a name (`form` for
    // `from`, `Initial` for `initial`).
    let line = span.start_line_col().0;
    for word in before
        .iter()
        .rev()
        .filter(|w| w.line == line && !is_keyword(w.text))
    {
        let suggestion =
            capitalised_keyword(word.text).or_else(|| close_keyword(word.text, positives));
        if let Some(suggestion) = suggestion {
            return Some(format!(
                "`{}` is read as a name here; {suggestion}",
                word.text
            ));
        }
    }
    if let Some(help) = number_hint(text, span, token, positives) {
        return Some(help);
    }
    if positives.contains(&Expected::Number) {
        return Some("a number looks like `3`, `-0.5` or `1.5e-3`".to_owned());
    }
    if positives.contains(&Expected::RParen) {
        return Some(if positives.contains(&Expected::Comma) {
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

/// A word of the source, its 1-based line and its byte offset.
struct Word<'t> {
    text: &'t str,
    line: usize,
    start: usize,
}

/// The words (names and keywords) of the file before `span`, comments skipped (a comment
/// ends at LF or a bare CR).
fn words_before(span: &Span) -> Vec<Word<'_>> {
    let text = &span.file.text()[..span.start];
    let mut words = Vec::new();
    let (mut line, mut in_comment, mut word_start) = (1, false, None);
    let end = std::iter::once((text.len(), '\n'));
    for (i, c) in text.char_indices().chain(end) {
        let wordy = c.is_ascii_alphanumeric() || c == '_';
        if let Some(start) = word_start.filter(|_| !wordy) {
            let word = &text[start..i];
            if word.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
                words.push(Word {
                    text: word,
                    line,
                    start,
                });
            }
            word_start = None;
        }
        match c {
            '\n' => {
                line += 1;
                in_comment = false;
            }
            '\r' => in_comment = false,
            _ if in_comment => {}
            '#' => in_comment = true,
            _ if wordy && word_start.is_none() => word_start = Some(i),
            _ => {}
        }
    }
    words
}

/// `did you mean `to`?` when the token is a misspelling of an expected keyword.
fn close_keyword(token: &str, positives: &[Expected]) -> Option<String> {
    if token.is_empty() || is_keyword(token) {
        return None;
    }
    let mut candidates: Vec<&str> = positives
        .iter()
        .filter_map(|e| match e {
            Expected::Keyword(k) => Some(k.word()),
            _ => None,
        })
        .collect();
    if positives.contains(&Expected::Grip) {
        candidates.extend(["open", "closed"]);
    }
    if positives.contains(&Expected::Holds) {
        candidates.push("nothing");
    }
    if positives.contains(&Expected::Item) {
        candidates.extend(["state", "initial", "kind", "on", "ignore", "property"]);
    }
    if positives.contains(&Expected::Event) {
        candidates.extend(["intent", "grasp_lost", "action_failed", "entry"]);
    }
    if positives.contains(&Expected::PropertyForm) {
        candidates.extend(["never", "always"]);
    }
    did_you_mean(token, candidates)
}

/// `keywords are lower case` when `word` is a keyword with capitals (`Initial`).
fn capitalised_keyword(word: &str) -> Option<String> {
    let lower = word.to_ascii_lowercase();
    (lower != word && is_keyword(&lower))
        .then(|| format!("keywords are lower case: write `{lower}`, not `{word}`"))
}

/// Hints for numbers written the way people write them elsewhere: a decimal comma (`0,8`)
/// and a unit glued to the number (`5s`).
fn number_hint(text: &str, span: &Span, token: &str, positives: &[Expected]) -> Option<String> {
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    // `hold_s = 0,8`: pest read `0` as the number and `,` as the next argument's comma.
    let before = text[..span.start].trim_end();
    if positives.contains(&Expected::Arg)
        && digits(token)
        && let Some(whole) = before.strip_suffix(',')
    {
        let whole = whole.trim_end();
        let start = whole.trim_end_matches(|c: char| c.is_ascii_digit() || c == '-');
        let number = &whole[start.len()..];
        if digits(number.trim_start_matches('-')) && start.trim_end().ends_with('=') {
            return Some(format!(
                "a decimal point is written `.`: `{number}.{token}`, not `{number},{token}`"
            ));
        }
    }
    // `hold_s = 5s`: a number followed by letters.
    if positives.contains(&Expected::Number) {
        let unit = token.trim_start_matches(|c: char| c.is_ascii_digit() || matches!(c, '-' | '.'));
        let number = &token[..token.len() - unit.len()];
        if number.bytes().any(|b| b.is_ascii_digit())
            && unit.starts_with(|c: char| c.is_ascii_alphabetic())
        {
            let number = number.trim_end_matches('.');
            return Some(format!(
                "numbers carry no unit: write `{number}` (parameters are in the parameter's unit, e.g. `hold_s` in seconds)"
            ));
        }
    }
    None
}

/// `U+00A0 NO-BREAK SPACE` when `token` is one character that would print as nothing or as
/// a plain space: a control, format or non-ASCII space character.
fn invisible_char(token: &str) -> Option<String> {
    let mut chars = token.chars();
    let c = chars.next()?;
    if chars.next().is_some() {
        return None;
    }
    let named = CHAR_NAMES
        .iter()
        .find(|&&(n, _)| n == c)
        .map(|&(_, name)| name);
    let code = format!("U+{:04X}", u32::from(c));
    match named {
        Some(name) => Some(format!("{code} {name}")),
        None if c.is_control() => Some(format!("{code} (a control character)")),
        None if c.is_whitespace() => Some(format!("{code} (a space character)")),
        None => None,
    }
}

/// The Unicode names (for controls, their name aliases) of the invisible characters people
/// paste into text: controls, format characters and spaces.
const CHAR_NAMES: &[(char, &str)] = &[
    ('\u{0}', "NULL"),
    ('\u{1}', "START OF HEADING"),
    ('\u{2}', "START OF TEXT"),
    ('\u{3}', "END OF TEXT"),
    ('\u{4}', "END OF TRANSMISSION"),
    ('\u{5}', "ENQUIRY"),
    ('\u{6}', "ACKNOWLEDGE"),
    ('\u{7}', "BELL"),
    ('\u{8}', "BACKSPACE"),
    ('\u{b}', "LINE TABULATION"),
    ('\u{c}', "FORM FEED"),
    ('\u{e}', "SHIFT OUT"),
    ('\u{f}', "SHIFT IN"),
    ('\u{10}', "DATA LINK ESCAPE"),
    ('\u{11}', "DEVICE CONTROL ONE"),
    ('\u{12}', "DEVICE CONTROL TWO"),
    ('\u{13}', "DEVICE CONTROL THREE"),
    ('\u{14}', "DEVICE CONTROL FOUR"),
    ('\u{15}', "NEGATIVE ACKNOWLEDGE"),
    ('\u{16}', "SYNCHRONOUS IDLE"),
    ('\u{17}', "END OF TRANSMISSION BLOCK"),
    ('\u{18}', "CANCEL"),
    ('\u{19}', "END OF MEDIUM"),
    ('\u{1a}', "SUBSTITUTE"),
    ('\u{1b}', "ESCAPE"),
    ('\u{1c}', "INFORMATION SEPARATOR FOUR"),
    ('\u{1d}', "INFORMATION SEPARATOR THREE"),
    ('\u{1e}', "INFORMATION SEPARATOR TWO"),
    ('\u{1f}', "INFORMATION SEPARATOR ONE"),
    ('\u{7f}', "DELETE"),
    ('\u{85}', "NEXT LINE"),
    ('\u{a0}', "NO-BREAK SPACE"),
    ('\u{ad}', "SOFT HYPHEN"),
    ('\u{1680}', "OGHAM SPACE MARK"),
    ('\u{180e}', "MONGOLIAN VOWEL SEPARATOR"),
    ('\u{2000}', "EN QUAD"),
    ('\u{2001}', "EM QUAD"),
    ('\u{2002}', "EN SPACE"),
    ('\u{2003}', "EM SPACE"),
    ('\u{2004}', "THREE-PER-EM SPACE"),
    ('\u{2005}', "FOUR-PER-EM SPACE"),
    ('\u{2006}', "SIX-PER-EM SPACE"),
    ('\u{2007}', "FIGURE SPACE"),
    ('\u{2008}', "PUNCTUATION SPACE"),
    ('\u{2009}', "THIN SPACE"),
    ('\u{200a}', "HAIR SPACE"),
    ('\u{200b}', "ZERO WIDTH SPACE"),
    ('\u{200c}', "ZERO WIDTH NON-JOINER"),
    ('\u{200d}', "ZERO WIDTH JOINER"),
    ('\u{200e}', "LEFT-TO-RIGHT MARK"),
    ('\u{200f}', "RIGHT-TO-LEFT MARK"),
    ('\u{2028}', "LINE SEPARATOR"),
    ('\u{2029}', "PARAGRAPH SEPARATOR"),
    ('\u{202a}', "LEFT-TO-RIGHT EMBEDDING"),
    ('\u{202b}', "RIGHT-TO-LEFT EMBEDDING"),
    ('\u{202c}', "POP DIRECTIONAL FORMATTING"),
    ('\u{202d}', "LEFT-TO-RIGHT OVERRIDE"),
    ('\u{202e}', "RIGHT-TO-LEFT OVERRIDE"),
    ('\u{202f}', "NARROW NO-BREAK SPACE"),
    ('\u{205f}', "MEDIUM MATHEMATICAL SPACE"),
    ('\u{2060}', "WORD JOINER"),
    ('\u{2066}', "LEFT-TO-RIGHT ISOLATE"),
    ('\u{2067}', "RIGHT-TO-LEFT ISOLATE"),
    ('\u{2068}', "FIRST STRONG ISOLATE"),
    ('\u{2069}', "POP DIRECTIONAL ISOLATE"),
    ('\u{3000}', "IDEOGRAPHIC SPACE"),
    ('\u{feff}', "ZERO WIDTH NO-BREAK SPACE"),
];
