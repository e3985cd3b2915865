//! Grammar text to tokens: words (names and keywords), numbers and punctuation.
//!
//! Whitespace (space, tab, CR, LF) and `#` comments to the end of the line separate tokens
//! and are skipped. Anything else that is not a token is an [`TokenKind::Other`] token of
//! one character, which no rule of the parser accepts.

/// A keyword of the language: a word that cannot be a name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Keyword {
    Grammar,
    State,
    Initial,
    Kind,
    On,
    Ignore,
    From,
    To,
    Do,
    When,
    Property,
    Never,
    Always,
    Reaches,
    Unless,
    Holds,
    At,
    Intent,
    GraspLost,
    ActionFailed,
    Entry,
    Grip,
    Open,
    Closed,
    Nothing,
    Any,
    Not,
    And,
    Or,
    Class,
}

impl Keyword {
    /// Every keyword, in the order of the language reference.
    pub(super) const ALL: [Keyword; 30] = [
        Keyword::Grammar,
        Keyword::State,
        Keyword::Initial,
        Keyword::Kind,
        Keyword::On,
        Keyword::Ignore,
        Keyword::From,
        Keyword::To,
        Keyword::Do,
        Keyword::When,
        Keyword::Property,
        Keyword::Never,
        Keyword::Always,
        Keyword::Reaches,
        Keyword::Unless,
        Keyword::Holds,
        Keyword::At,
        Keyword::Intent,
        Keyword::GraspLost,
        Keyword::ActionFailed,
        Keyword::Entry,
        Keyword::Grip,
        Keyword::Open,
        Keyword::Closed,
        Keyword::Nothing,
        Keyword::Any,
        Keyword::Not,
        Keyword::And,
        Keyword::Or,
        Keyword::Class,
    ];

    /// The keyword spelt `word`, if it is one.
    pub(super) fn of(word: &str) -> Option<Keyword> {
        Some(match word {
            "grammar" => Keyword::Grammar,
            "state" => Keyword::State,
            "initial" => Keyword::Initial,
            "kind" => Keyword::Kind,
            "on" => Keyword::On,
            "ignore" => Keyword::Ignore,
            "from" => Keyword::From,
            "to" => Keyword::To,
            "do" => Keyword::Do,
            "when" => Keyword::When,
            "property" => Keyword::Property,
            "never" => Keyword::Never,
            "always" => Keyword::Always,
            "reaches" => Keyword::Reaches,
            "unless" => Keyword::Unless,
            "holds" => Keyword::Holds,
            "at" => Keyword::At,
            "intent" => Keyword::Intent,
            "grasp_lost" => Keyword::GraspLost,
            "action_failed" => Keyword::ActionFailed,
            "entry" => Keyword::Entry,
            "grip" => Keyword::Grip,
            "open" => Keyword::Open,
            "closed" => Keyword::Closed,
            "nothing" => Keyword::Nothing,
            "any" => Keyword::Any,
            "not" => Keyword::Not,
            "and" => Keyword::And,
            "or" => Keyword::Or,
            "class" => Keyword::Class,
            _ => return None,
        })
    }

    /// How the keyword is spelt.
    pub(super) fn word(self) -> &'static str {
        match self {
            Keyword::Grammar => "grammar",
            Keyword::State => "state",
            Keyword::Initial => "initial",
            Keyword::Kind => "kind",
            Keyword::On => "on",
            Keyword::Ignore => "ignore",
            Keyword::From => "from",
            Keyword::To => "to",
            Keyword::Do => "do",
            Keyword::When => "when",
            Keyword::Property => "property",
            Keyword::Never => "never",
            Keyword::Always => "always",
            Keyword::Reaches => "reaches",
            Keyword::Unless => "unless",
            Keyword::Holds => "holds",
            Keyword::At => "at",
            Keyword::Intent => "intent",
            Keyword::GraspLost => "grasp_lost",
            Keyword::ActionFailed => "action_failed",
            Keyword::Entry => "entry",
            Keyword::Grip => "grip",
            Keyword::Open => "open",
            Keyword::Closed => "closed",
            Keyword::Nothing => "nothing",
            Keyword::Any => "any",
            Keyword::Not => "not",
            Keyword::And => "and",
            Keyword::Or => "or",
            Keyword::Class => "class",
        }
    }
}

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum TokenKind {
    /// `[A-Za-z_][A-Za-z0-9_]*` that is not a keyword.
    Name,
    /// A keyword.
    Keyword(Keyword),
    /// `-? digits (. digits)? ([eE] [+-]? digits)?`, not directly followed by a letter,
    /// digit, `_` or `.` (so `5s` and `1.` are not numbers).
    Number,
    /// One of `,` `=` `!` `(` `)`.
    Punct(u8),
    /// A character that starts no token (or a malformed number).
    Other,
    /// The end of the text.
    End,
}

/// A token and its byte range in the text.
#[derive(Clone, Copy, Debug)]
pub(super) struct Token {
    pub kind: TokenKind,
    pub start: usize,
    pub end: usize,
}

/// Reads tokens from a text one at a time.
#[derive(Clone)]
pub(super) struct Lexer<'t> {
    text: &'t str,
    at: usize,
}

fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

impl<'t> Lexer<'t> {
    /// A lexer at the start of `text`.
    pub(super) fn new(text: &'t str) -> Self {
        Lexer { text, at: 0 }
    }

    /// The next token (at the end of the text, [`TokenKind::End`] again and again).
    pub(super) fn next_token(&mut self) -> Token {
        let bytes = self.text.as_bytes();
        self.skip_layout(bytes);
        let start = self.at;
        let Some(&first) = bytes.get(start) else {
            return Token {
                kind: TokenKind::End,
                start,
                end: start,
            };
        };
        let kind = if first.is_ascii_alphabetic() || first == b'_' {
            self.at = run_end(bytes, start + 1, is_ident_char);
            Keyword::of(&self.text[start..self.at]).map_or(TokenKind::Name, TokenKind::Keyword)
        } else if let Some(end) = number_end(bytes, start) {
            self.at = end;
            TokenKind::Number
        } else if matches!(first, b',' | b'=' | b'!' | b'(' | b')') {
            self.at = start + 1;
            TokenKind::Punct(first)
        } else {
            let width = self.text[start..].chars().next().map_or(1, char::len_utf8);
            self.at = start + width;
            TokenKind::Other
        };
        Token {
            kind,
            start,
            end: self.at,
        }
    }

    /// Skips whitespace and comments.
    fn skip_layout(&mut self, bytes: &[u8]) {
        while let Some(&b) = bytes.get(self.at) {
            match b {
                b' ' | b'\t' | b'\r' | b'\n' => self.at += 1,
                b'#' => self.at = run_end(bytes, self.at, |b| b != b'\n'),
                _ => return,
            }
        }
    }
}

/// The end of the run of bytes from `from` that satisfy `keep`.
fn run_end(bytes: &[u8], from: usize, keep: impl Fn(u8) -> bool) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| !keep(b))
        .map_or(bytes.len(), |i| from + i)
}

/// The end of the number starting at `start`, if one does.
fn number_end(bytes: &[u8], start: usize) -> Option<usize> {
    let digits =
        |from: usize| Some(run_end(bytes, from, |b| b.is_ascii_digit())).filter(|&end| end > from);
    let mut at = start + usize::from(bytes[start] == b'-');
    at = digits(at)?;
    if bytes.get(at) == Some(&b'.') {
        at = digits(at + 1)?;
    }
    if matches!(bytes.get(at), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(bytes.get(at + 1), Some(b'+' | b'-')));
        // `1e` or `1ex` is not an exponent; the check below then refuses the letter.
        if let Some(end) = digits(at + 1 + sign) {
            at = end;
        }
    }
    match bytes.get(at) {
        Some(&b) if is_ident_char(b) || b == b'.' => None,
        _ => Some(at),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(TokenKind, &str)> {
        let mut lexer = Lexer::new(text);
        std::iter::from_fn(|| {
            let t = lexer.next_token();
            (t.kind != TokenKind::End).then(|| (t.kind, &text[t.start..t.end]))
        })
        .collect()
    }

    #[test]
    fn words_numbers_and_punctuation() {
        assert_eq!(
            kinds("on x_1 # c\n(-1.5e-3, 2)=!fromx é"),
            vec![
                (TokenKind::Keyword(Keyword::On), "on"),
                (TokenKind::Name, "x_1"),
                (TokenKind::Punct(b'('), "("),
                (TokenKind::Number, "-1.5e-3"),
                (TokenKind::Punct(b','), ","),
                (TokenKind::Number, "2"),
                (TokenKind::Punct(b')'), ")"),
                (TokenKind::Punct(b'='), "="),
                (TokenKind::Punct(b'!'), "!"),
                (TokenKind::Name, "fromx"),
                (TokenKind::Other, "é"),
            ]
        );
    }

    #[test]
    fn malformed_numbers_are_not_numbers() {
        for text in ["5s", "1.", "1.x", "-", "-x", "1e5e", "1ex"] {
            assert_eq!(kinds(text)[0].0, TokenKind::Other, "{text}");
        }
        for text in ["1e5", "0.25", "-3", "7E+2"] {
            assert_eq!(kinds(text), vec![(TokenKind::Number, text)]);
        }
    }

    #[test]
    fn every_keyword_is_spelt_back() {
        for (i, keyword) in Keyword::ALL.into_iter().enumerate() {
            assert_eq!(Keyword::of(keyword.word()), Some(keyword));
            assert_eq!(keyword as usize, i, "ALL is in declaration order");
        }
    }
}
