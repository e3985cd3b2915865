//! One URScript line to tokens. Bounded: a line longer than [`MAX_LINE`] is refused before it
//! is read, and no error quotes more than a few characters of the input.

use super::{MAX_LINE, ScriptError, snippet};

/// A token of a line.
#[derive(Clone, Debug, PartialEq)]
pub enum Token {
    /// A name or keyword.
    Ident(String),
    /// A finite number.
    Number(f64),
    /// A string literal (without its quotes).
    Str(String),
    /// Punctuation or an operator: `( ) [ ] , = : + - * / == != < > <= >=`.
    Punct(&'static str),
}

/// The longest string literal, bytes.
const MAX_STRING: usize = 256;

const PUNCT: [&str; 17] = [
    "==", "!=", "<=", ">=", "(", ")", "[", "]", ",", "=", ":", "+", "-", "*", "/", "<", ">",
];

/// The tokens of one line (1-based `line` for errors), each with its 0-based byte column.
pub fn tokens(line: usize, text: &str) -> Result<Vec<(usize, Token)>, ScriptError> {
    if text.len() > MAX_LINE {
        return Err(ScriptError::new(
            line,
            1,
            format!("line of {} bytes exceeds {MAX_LINE}", text.len()),
        ));
    }
    let bytes = text.as_bytes();
    let error = |column: usize, message: String| ScriptError::new(line, column + 1, message);
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        if matches!(c, b' ' | b'\t' | b'\r') {
            i += 1;
        } else if c == b'#' {
            break;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push((start, Token::Ident(text[start..i].to_string())));
        } else if c.is_ascii_digit()
            || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_digit()
                    || matches!(bytes[i], b'.' | b'e' | b'E')
                    || (matches!(bytes[i], b'+' | b'-') && matches!(bytes[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            let number = &text[start..i];
            let value: f64 = number
                .parse()
                .map_err(|_| error(start, format!("bad number {}", snippet(number))))?;
            if !value.is_finite() {
                return Err(error(
                    start,
                    format!("number {} is not finite", snippet(number)),
                ));
            }
            out.push((start, Token::Number(value)));
        } else if c == b'"' {
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                i += 1;
            }
            if i == bytes.len() {
                return Err(error(start, "unterminated string".into()));
            }
            let body = &text[start + 1..i];
            if body.len() > MAX_STRING {
                return Err(error(
                    start,
                    format!("string longer than {MAX_STRING} bytes"),
                ));
            }
            i += 1;
            out.push((start, Token::Str(body.to_string())));
        } else if let Some(p) = PUNCT.iter().find(|p| text[i..].starts_with(**p)) {
            i += p.len();
            out.push((start, Token::Punct(p)));
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            return Err(error(start, format!("unexpected character {ch:?}")));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_splits_into_tokens() {
        let t = tokens(1, "  x = read_input_integer_register(24) >= -1.5e2 # note").unwrap();
        let kinds: Vec<Token> = t.into_iter().map(|(_, t)| t).collect();
        assert_eq!(
            kinds,
            [
                Token::Ident("x".into()),
                Token::Punct("="),
                Token::Ident("read_input_integer_register".into()),
                Token::Punct("("),
                Token::Number(24.0),
                Token::Punct(")"),
                Token::Punct(">="),
                Token::Punct("-"),
                Token::Number(150.0),
            ]
        );
    }

    #[test]
    fn errors_quote_little_of_the_input() {
        let long = format!("x = 1{}", "e".repeat(100_000));
        let e = tokens(3, &long[..4000]).unwrap_err();
        assert!(e.message.len() < 80, "{}", e.message);
        assert!(tokens(1, &"x".repeat(MAX_LINE + 1)).is_err());
        assert!(tokens(1, "1e999").is_err());
        assert!(tokens(1, "\"open").is_err());
    }
}
