//! Reads the URScript that `ursim` accepts back into [`Program`]s: `def name():`, one
//! supported call per line, `end`; or a single bare call line. Anything else is a typed error
//! with its line and column, and nothing runs.

use thiserror::Error;

use crate::drivers::ur::urscript::{
    Command, JointPositions, OutputIntRegister, Program, ProgramName, ScriptPose, ScriptValueError,
};

/// The longest script accepted, bytes.
pub const MAX_SCRIPT: usize = 1 << 20;

/// Why a script was refused.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("line {line}, column {column}: {message}")]
pub struct ScriptError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    Number(f64),
    Open,
    Close,
    OpenBracket,
    CloseBracket,
    Comma,
    Equals,
}

#[derive(Clone, Debug, PartialEq)]
enum Expr {
    Number(f64),
    List { pose: bool, items: Vec<f64> },
    Call { name: String, args: Vec<Arg> },
}

#[derive(Clone, Debug, PartialEq)]
struct Arg {
    name: Option<String>,
    value: Expr,
}

struct Line<'a> {
    number: usize,
    text: &'a str,
}

impl Line<'_> {
    fn error(&self, column: usize, message: impl Into<String>) -> ScriptError {
        ScriptError {
            line: self.number,
            column: column + 1,
            message: message.into(),
        }
    }

    fn tokens(&self) -> Result<Vec<(usize, Token)>, ScriptError> {
        let bytes = self.text.as_bytes();
        let mut out = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            let start = i;
            let single = match c {
                b' ' | b'\t' | b'\r' => {
                    i += 1;
                    continue;
                }
                b'#' => break,
                b'(' => Some(Token::Open),
                b')' => Some(Token::Close),
                b'[' => Some(Token::OpenBracket),
                b']' => Some(Token::CloseBracket),
                b',' => Some(Token::Comma),
                b'=' => Some(Token::Equals),
                _ => None,
            };
            if let Some(token) = single {
                out.push((start, token));
                i += 1;
            } else if c.is_ascii_alphabetic() || c == b'_' {
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
                out.push((start, Token::Ident(self.text[start..i].to_string())));
            } else if c.is_ascii_digit() || c == b'-' || c == b'.' {
                i += 1;
                while i < bytes.len()
                    && (bytes[i].is_ascii_digit()
                        || matches!(bytes[i], b'.' | b'e' | b'E')
                        || (matches!(bytes[i], b'+' | b'-') && matches!(bytes[i - 1], b'e' | b'E')))
                {
                    i += 1;
                }
                let text = &self.text[start..i];
                let value: f64 = text
                    .parse()
                    .map_err(|_| self.error(start, format!("bad number {text:?}")))?;
                if !value.is_finite() {
                    return Err(self.error(start, format!("number {text:?} is not finite")));
                }
                out.push((start, Token::Number(value)));
            } else {
                return Err(self.error(start, format!("unexpected character {:?}", c as char)));
            }
        }
        Ok(out)
    }
}

/// A cursor over one line's tokens.
struct Parser<'a, 'l> {
    line: &'a Line<'l>,
    tokens: Vec<(usize, Token)>,
    at: usize,
}

impl Parser<'_, '_> {
    fn column(&self) -> usize {
        self.tokens
            .get(self.at)
            .map(|(c, _)| *c)
            .unwrap_or(self.line.text.len())
    }

    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at).map(|(_, t)| t)
    }

    fn next(&mut self) -> Option<Token> {
        let t = self.tokens.get(self.at).map(|(_, t)| t.clone());
        self.at += 1;
        t
    }

    fn expect(&mut self, want: Token, what: &str) -> Result<(), ScriptError> {
        let column = self.column();
        match self.next() {
            Some(t) if t == want => Ok(()),
            _ => Err(self.line.error(column, format!("expected {what}"))),
        }
    }

    fn list(&mut self, pose: bool) -> Result<Expr, ScriptError> {
        self.expect(Token::OpenBracket, "`[`")?;
        let mut items = Vec::new();
        loop {
            let column = self.column();
            match self.next() {
                Some(Token::Number(v)) => items.push(v),
                _ => return Err(self.line.error(column, "expected a number")),
            }
            let column = self.column();
            match self.next() {
                Some(Token::Comma) => continue,
                Some(Token::CloseBracket) => break,
                _ => return Err(self.line.error(column, "expected `,` or `]`")),
            }
        }
        Ok(Expr::List { pose, items })
    }

    fn expr(&mut self) -> Result<Expr, ScriptError> {
        let column = self.column();
        match self.peek().cloned() {
            Some(Token::Number(v)) => {
                self.at += 1;
                Ok(Expr::Number(v))
            }
            Some(Token::OpenBracket) => self.list(false),
            Some(Token::Ident(name)) if name == "p" => {
                self.at += 1;
                self.list(true)
            }
            Some(Token::Ident(name)) => {
                self.at += 1;
                let args = self.args()?;
                Ok(Expr::Call { name, args })
            }
            _ => Err(self.line.error(column, "expected a value")),
        }
    }

    fn args(&mut self) -> Result<Vec<Arg>, ScriptError> {
        self.expect(Token::Open, "`(`")?;
        let mut args = Vec::new();
        if self.peek() == Some(&Token::Close) {
            self.at += 1;
            return Ok(args);
        }
        loop {
            let named = matches!(
                (self.tokens.get(self.at), self.tokens.get(self.at + 1)),
                (Some((_, Token::Ident(_))), Some((_, Token::Equals)))
            );
            let name = if named {
                let Some(Token::Ident(n)) = self.next() else {
                    return Err(self.line.error(self.column(), "expected a name"));
                };
                self.at += 1;
                Some(n)
            } else {
                None
            };
            args.push(Arg {
                name,
                value: self.expr()?,
            });
            let column = self.column();
            match self.next() {
                Some(Token::Comma) => continue,
                Some(Token::Close) => break,
                _ => return Err(self.line.error(column, "expected `,` or `)`")),
            }
        }
        Ok(args)
    }
}

/// Positional then keyword arguments of a call, by parameter name.
struct Args<'a> {
    line: &'a Line<'a>,
    function: String,
    values: Vec<(String, Expr)>,
}

impl<'a> Args<'a> {
    fn bind(
        line: &'a Line<'a>,
        function: &str,
        params: &[&str],
        args: Vec<Arg>,
    ) -> Result<Self, ScriptError> {
        let mut values: Vec<(String, Expr)> = Vec::new();
        for (i, arg) in args.into_iter().enumerate() {
            let name = match arg.name {
                Some(n) if params.contains(&n.as_str()) => n,
                Some(n) => return Err(line.error(0, format!("{function}: unknown parameter {n}"))),
                None => match params.get(i) {
                    Some(p) => p.to_string(),
                    None => return Err(line.error(0, format!("{function}: too many arguments"))),
                },
            };
            if values.iter().any(|(n, _)| *n == name) {
                return Err(line.error(0, format!("{function}: {name} given twice")));
            }
            values.push((name, arg.value));
        }
        Ok(Args {
            line,
            function: function.to_string(),
            values,
        })
    }

    fn get(&self, name: &str) -> Option<&Expr> {
        self.values.iter().find(|(n, _)| n == name).map(|(_, e)| e)
    }

    fn err(&self, message: impl std::fmt::Display) -> ScriptError {
        self.line.error(0, format!("{}: {message}", self.function))
    }

    fn number(&self, name: &str, default: Option<f64>) -> Result<f64, ScriptError> {
        match (self.get(name), default) {
            (Some(Expr::Number(v)), _) => Ok(*v),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(self.err(format!("missing {name}"))),
            _ => Err(self.err(format!("{name} must be a number"))),
        }
    }

    fn six(&self, name: &str, pose: bool) -> Result<[f64; 6], ScriptError> {
        match self.get(name) {
            Some(Expr::List { pose: p, items }) if *p == pose && items.len() == 6 => {
                Ok(std::array::from_fn(|i| items[i]))
            }
            _ => Err(self.err(format!(
                "{name} must be {}[6 numbers]",
                if pose { "p" } else { "" }
            ))),
        }
    }

    fn value<T>(&self, r: Result<T, ScriptValueError>) -> Result<T, ScriptError> {
        r.map_err(|e| self.err(e))
    }
}

fn command(line: &Line<'_>, expr: Expr) -> Result<Command, ScriptError> {
    let Expr::Call { name, args } = expr else {
        return Err(line.error(0, "a statement must be a call"));
    };
    let params: &[&str] = match name.as_str() {
        "movej" | "movel" => &["target", "a", "v"],
        "stopl" | "stopj" => &["a"],
        "set_tcp" => &["pose"],
        "write_output_integer_register" => &["n", "value"],
        other => return Err(line.error(0, format!("unsupported function {other}"))),
    };
    let args = Args::bind(line, &name, params, args)?;
    match name.as_str() {
        "movej" => {
            let q = args.value(JointPositions::new(args.six("target", false)?))?;
            let (a, v) = (args.number("a", Some(1.4))?, args.number("v", Some(1.05))?);
            args.value(Command::move_j(q, a, v))
        }
        "movel" => {
            let (a, v) = (args.number("a", Some(1.2))?, args.number("v", Some(0.25))?);
            match args.get("target") {
                Some(Expr::Call { name, args: inner }) if name == "pose_trans" => {
                    let inner = Args::bind(line, "pose_trans", &["from", "offset"], inner.clone())?;
                    let from_actual = matches!(
                        inner.get("from"),
                        Some(Expr::Call { name, args }) if name == "get_actual_tcp_pose" && args.is_empty()
                    );
                    if !from_actual {
                        return Err(inner
                            .err("only pose_trans(get_actual_tcp_pose(), p[...]) is supported"));
                    }
                    let offset = inner.value(ScriptPose::new(inner.six("offset", true)?))?;
                    args.value(Command::move_l_tool(offset, a, v))
                }
                _ => {
                    let pose = args.value(ScriptPose::new(args.six("target", true)?))?;
                    args.value(Command::move_l(pose, a, v))
                }
            }
        }
        "stopl" => args.value(Command::stop_l(args.number("a", None)?)),
        "stopj" => args.value(Command::stop_j(args.number("a", None)?)),
        "set_tcp" => Ok(Command::SetTcp {
            offset: args.value(ScriptPose::new(args.six("pose", true)?))?,
        }),
        _ => {
            let integer = |name: &str| -> Result<f64, ScriptError> {
                let v = args.number(name, None)?;
                if v.fract() == 0.0 && v.abs() <= f64::from(i32::MAX) {
                    Ok(v)
                } else {
                    Err(args.err(format!("{name} must be an integer")))
                }
            };
            let n = integer("n")?;
            let register = args.value(OutputIntRegister::new(if (0.0..=255.0).contains(&n) {
                n as u8
            } else {
                255
            }))?;
            Ok(Command::WriteOutputIntRegister {
                register,
                value: integer("value")? as i32,
            })
        }
    }
}

fn statement(line: &Line<'_>) -> Result<Command, ScriptError> {
    let mut parser = Parser {
        line,
        tokens: line.tokens()?,
        at: 0,
    };
    let expr = parser.expr()?;
    if parser.at < parser.tokens.len() {
        return Err(line.error(parser.column(), "unexpected text after the statement"));
    }
    command(line, expr)
}

fn blank(text: &str) -> bool {
    let t = text.trim();
    t.is_empty() || t.starts_with('#')
}

/// Parses a whole script: one `def` program, or one bare statement (run as program
/// `unnamed`).
pub fn parse_script(text: &str) -> Result<Program, ScriptError> {
    if text.len() > MAX_SCRIPT {
        return Err(ScriptError {
            line: 1,
            column: 1,
            message: format!("script of {} bytes exceeds {MAX_SCRIPT}", text.len()),
        });
    }
    let lines: Vec<Line<'_>> = text
        .lines()
        .enumerate()
        .map(|(i, text)| Line {
            number: i + 1,
            text,
        })
        .filter(|l| !blank(l.text))
        .collect();
    let Some(first) = lines.first() else {
        return Err(ScriptError {
            line: 1,
            column: 1,
            message: "empty script".into(),
        });
    };
    let Some(header) = first.text.strip_prefix("def ") else {
        if lines.len() != 1 {
            return Err(lines[1].error(0, "statements outside a `def` program"));
        }
        return Ok(Program {
            name: ProgramName::new("unnamed").map_err(|e| first.error(0, e.to_string()))?,
            commands: vec![statement(first)?],
        });
    };
    let name = header
        .trim_end()
        .strip_suffix("():")
        .ok_or_else(|| first.error(4, "expected `name():`"))?;
    let name = ProgramName::new(name.trim()).map_err(|e| first.error(4, e.to_string()))?;
    let last = &lines[lines.len() - 1];
    if lines.len() < 2 || last.text.trim_end() != "end" {
        return Err(last.error(0, "a program ends with `end` in column 1"));
    }
    let commands = lines[1..lines.len() - 1]
        .iter()
        .map(|line| {
            if line.text.starts_with([' ', '\t']) {
                statement(line)
            } else {
                Err(line.error(0, "program statements are indented"))
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(Program { name, commands })
}
