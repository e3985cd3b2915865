//! URScript text to a [`Program`]: `def name():`, threads, `while`, `if`/`elif`/`else`,
//! assignments, `run`/`kill`, calls, `end`; or a single bare statement line. Bounded: nesting
//! deeper than [`MAX_DEPTH`], a line longer than [`MAX_LINE`] or a script longer than
//! [`MAX_SCRIPT`] is refused with a message, never a crash.

use super::ast::{Arg, BinaryOp, Call, Expr, Program, Stmt, StmtKind, ThreadDef, UnaryOp};
use super::lexer::{Token, tokens};
use super::{MAX_DEPTH, MAX_SCRIPT, ScriptError, snippet};

const KEYWORDS: [&str; 16] = [
    "def", "thread", "end", "while", "if", "elif", "else", "global", "local", "run", "kill",
    "halt", "not", "and", "or", "return",
];

/// A cursor over one line's tokens.
struct LineParser {
    line: usize,
    width: usize,
    tokens: Vec<(usize, Token)>,
    at: usize,
}

impl LineParser {
    fn new(line: usize, text: &str) -> Result<Self, ScriptError> {
        Ok(LineParser {
            line,
            width: text.len(),
            tokens: tokens(line, text)?,
            at: 0,
        })
    }

    fn column(&self) -> usize {
        self.tokens.get(self.at).map_or(self.width, |(c, _)| *c) + 1
    }

    fn error(&self, message: impl Into<String>) -> ScriptError {
        ScriptError::new(self.line, self.column(), message)
    }

    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at).map(|(_, t)| t)
    }

    fn peek_at(&self, offset: usize) -> Option<&Token> {
        self.tokens.get(self.at + offset).map(|(_, t)| t)
    }

    fn is_punct(&self, p: &str) -> bool {
        matches!(self.peek(), Some(Token::Punct(q)) if *q == p)
    }

    fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Some(Token::Ident(x)) if x == w)
    }

    fn eat_punct(&mut self, p: &str) -> bool {
        let yes = self.is_punct(p);
        self.at += usize::from(yes);
        yes
    }

    fn eat_word(&mut self, w: &str) -> bool {
        let yes = self.is_word(w);
        self.at += usize::from(yes);
        yes
    }

    fn expect_punct(&mut self, p: &str) -> Result<(), ScriptError> {
        if self.eat_punct(p) {
            Ok(())
        } else {
            Err(self.error(format!("expected `{p}`")))
        }
    }

    /// A variable or thread name (not a keyword).
    fn name(&mut self) -> Result<String, ScriptError> {
        match self.peek() {
            Some(Token::Ident(n)) if !KEYWORDS.contains(&n.as_str()) => {
                let n = n.clone();
                self.at += 1;
                Ok(n)
            }
            _ => Err(self.error("expected a name")),
        }
    }

    fn finish(&self) -> Result<(), ScriptError> {
        if self.at < self.tokens.len() {
            Err(self.error("unexpected text after the statement"))
        } else {
            Ok(())
        }
    }

    /// `name():` of a `def` or `thread` header (after the keyword).
    fn header(&mut self) -> Result<String, ScriptError> {
        let name = self.name()?;
        self.expect_punct("(")?;
        self.expect_punct(")")?;
        self.expect_punct(":")?;
        self.finish()?;
        Ok(name)
    }

    fn expr(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        if depth > MAX_DEPTH {
            return Err(self.error(format!("expression nested deeper than {MAX_DEPTH}")));
        }
        self.or(depth)
    }

    fn or(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        let mut left = self.and(depth)?;
        while self.eat_word("or") {
            let right = self.and(depth)?;
            left = Expr::Binary(BinaryOp::Or, Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn and(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        let mut left = self.not(depth)?;
        while self.eat_word("and") {
            let right = self.not(depth)?;
            left = Expr::Binary(BinaryOp::And, Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn not(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        if self.eat_word("not") {
            let inner = self.expr_at_depth(depth + 1, Self::not)?;
            return Ok(Expr::Unary(UnaryOp::Not, Box::new(inner)));
        }
        self.comparison(depth)
    }

    fn expr_at_depth(
        &mut self,
        depth: usize,
        f: fn(&mut Self, usize) -> Result<Expr, ScriptError>,
    ) -> Result<Expr, ScriptError> {
        if depth > MAX_DEPTH {
            return Err(self.error(format!("expression nested deeper than {MAX_DEPTH}")));
        }
        f(self, depth)
    }

    fn comparison(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        let left = self.additive(depth)?;
        let op = match self.peek() {
            Some(Token::Punct("==")) => BinaryOp::Eq,
            Some(Token::Punct("!=")) => BinaryOp::Ne,
            Some(Token::Punct("<")) => BinaryOp::Lt,
            Some(Token::Punct("<=")) => BinaryOp::Le,
            Some(Token::Punct(">")) => BinaryOp::Gt,
            Some(Token::Punct(">=")) => BinaryOp::Ge,
            _ => return Ok(left),
        };
        self.at += 1;
        let right = self.additive(depth)?;
        Ok(Expr::Binary(op, Box::new(left), Box::new(right)))
    }

    fn additive(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        let mut left = self.multiplicative(depth)?;
        loop {
            let op = match self.peek() {
                Some(Token::Punct("+")) => BinaryOp::Add,
                Some(Token::Punct("-")) => BinaryOp::Sub,
                _ => return Ok(left),
            };
            self.at += 1;
            let right = self.multiplicative(depth)?;
            left = Expr::Binary(op, Box::new(left), Box::new(right));
        }
    }

    fn multiplicative(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        let mut left = self.unary(depth)?;
        loop {
            let op = match self.peek() {
                Some(Token::Punct("*")) => BinaryOp::Mul,
                Some(Token::Punct("/")) => BinaryOp::Div,
                _ => return Ok(left),
            };
            self.at += 1;
            let right = self.unary(depth)?;
            left = Expr::Binary(op, Box::new(left), Box::new(right));
        }
    }

    fn unary(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        if self.eat_punct("-") {
            let inner = self.expr_at_depth(depth + 1, Self::unary)?;
            // A negative literal stays a literal, so numbers read back exactly.
            return Ok(match inner {
                Expr::Number(v) => Expr::Number(-v),
                other => Expr::Unary(UnaryOp::Neg, Box::new(other)),
            });
        }
        self.primary(depth)
    }

    fn primary(&mut self, depth: usize) -> Result<Expr, ScriptError> {
        match self.peek().cloned() {
            Some(Token::Number(v)) => {
                self.at += 1;
                Ok(Expr::Number(v))
            }
            Some(Token::Str(s)) => {
                self.at += 1;
                Ok(Expr::Str(s))
            }
            Some(Token::Punct("(")) => {
                self.at += 1;
                let inner = self.expr(depth + 1)?;
                self.expect_punct(")")?;
                Ok(inner)
            }
            Some(Token::Punct("[")) => self.list(false, depth),
            Some(Token::Ident(n))
                if n == "p" && matches!(self.peek_at(1), Some(Token::Punct("["))) =>
            {
                self.at += 1;
                self.list(true, depth)
            }
            Some(Token::Ident(n)) if n == "True" || n == "False" => {
                self.at += 1;
                Ok(Expr::Bool(n == "True"))
            }
            Some(Token::Ident(_)) => {
                let name = self.name()?;
                if self.is_punct("(") {
                    Ok(Expr::Call(self.call_args(name, depth)?))
                } else {
                    Ok(Expr::Name(name))
                }
            }
            _ => Err(self.error("expected a value")),
        }
    }

    fn list(&mut self, pose: bool, depth: usize) -> Result<Expr, ScriptError> {
        self.expect_punct("[")?;
        let mut items = Vec::new();
        if !self.eat_punct("]") {
            loop {
                items.push(self.expr(depth + 1)?);
                if self.eat_punct("]") {
                    break;
                }
                if !self.eat_punct(",") {
                    return Err(self.error("expected `,` or `]`"));
                }
            }
        }
        Ok(Expr::List { pose, items })
    }

    fn call_args(&mut self, name: String, depth: usize) -> Result<Call, ScriptError> {
        self.expect_punct("(")?;
        let mut args = Vec::new();
        if self.eat_punct(")") {
            return Ok(Call { name, args });
        }
        loop {
            let named = matches!(
                (self.peek(), self.peek_at(1)),
                (Some(Token::Ident(_)), Some(Token::Punct("=")))
            );
            let arg_name = if named {
                let n = self.name()?;
                self.at += 1;
                Some(n)
            } else {
                None
            };
            args.push(Arg {
                name: arg_name,
                value: self.expr(depth + 1)?,
            });
            if self.eat_punct(")") {
                return Ok(Call { name, args });
            }
            if !self.eat_punct(",") {
                return Err(self.error("expected `,` or `)`"));
            }
        }
    }
}

/// How a block ended.
enum Close {
    End,
    Else,
    Elif(Expr),
}

/// The script's non-blank lines and a cursor.
struct Lines<'a> {
    lines: Vec<(usize, &'a str)>,
    at: usize,
    threads: Vec<ThreadDef>,
}

impl Lines<'_> {
    /// Statements up to the `end`, `else` or `elif` that closes the block at `depth`.
    fn block(&mut self, depth: usize, top: bool) -> Result<(Vec<Stmt>, Close), ScriptError> {
        let mut body = Vec::new();
        while let Some(&(number, text)) = self.lines.get(self.at) {
            self.at += 1;
            let mut p = LineParser::new(number, text)?;
            if p.eat_word("end") {
                p.finish()?;
                return Ok((body, Close::End));
            }
            if p.eat_word("else") {
                p.expect_punct(":")?;
                p.finish()?;
                return Ok((body, Close::Else));
            }
            if p.eat_word("elif") {
                let cond = p.expr(0)?;
                p.expect_punct(":")?;
                p.finish()?;
                return Ok((body, Close::Elif(cond)));
            }
            if depth >= MAX_DEPTH && (p.is_word("while") || p.is_word("if") || p.is_word("thread"))
            {
                return Err(p.error(format!("blocks nested deeper than {MAX_DEPTH}")));
            }
            if p.eat_word("thread") {
                if !top {
                    return Err(p.error("a thread is declared at the program's top level"));
                }
                let name = p.header()?;
                if self.threads.iter().any(|t| t.name == name) {
                    return Err(p.error(format!("thread {} declared twice", snippet(&name))));
                }
                let inner = self.closed_block(depth + 1, &p)?;
                self.threads.push(ThreadDef { name, body: inner });
                continue;
            }
            let kind = if p.eat_word("while") {
                let cond = p.expr(0)?;
                p.expect_punct(":")?;
                p.finish()?;
                let inner = self.closed_block(depth + 1, &p)?;
                StmtKind::While { cond, body: inner }
            } else if p.eat_word("if") {
                let cond = p.expr(0)?;
                p.expect_punct(":")?;
                p.finish()?;
                self.if_chain(cond, depth + 1, number)?
            } else {
                simple(&mut p)?
            };
            body.push(Stmt { line: number, kind });
        }
        let last = self.lines.last().map_or(1, |(n, _)| *n);
        Err(ScriptError::new(last, 1, "missing `end`"))
    }

    /// A block that must end with `end`.
    fn closed_block(
        &mut self,
        depth: usize,
        opener: &LineParser,
    ) -> Result<Vec<Stmt>, ScriptError> {
        match self.block(depth, false)? {
            (body, Close::End) => Ok(body),
            _ => Err(ScriptError::new(
                opener.line,
                1,
                "`else` or `elif` outside an `if`",
            )),
        }
    }

    fn if_chain(&mut self, cond: Expr, depth: usize, line: usize) -> Result<StmtKind, ScriptError> {
        let (then, close) = self.block(depth, false)?;
        let otherwise = match close {
            Close::End => Vec::new(),
            Close::Else => match self.block(depth, false)? {
                (body, Close::End) => body,
                _ => return Err(ScriptError::new(line, 1, "an `if` has one `else`, last")),
            },
            Close::Elif(next) => vec![Stmt {
                line,
                kind: self.if_chain(next, depth, line)?,
            }],
        };
        Ok(StmtKind::If {
            cond,
            then,
            otherwise,
        })
    }
}

/// A statement that is not a block: assignment, `run`, `kill`, `halt` or a call.
fn simple(p: &mut LineParser) -> Result<StmtKind, ScriptError> {
    if p.is_word("def") {
        return Err(p.error("a function inside a program is not supported"));
    }
    if p.eat_word("halt") {
        p.finish()?;
        return Ok(StmtKind::Halt);
    }
    if p.eat_word("kill") {
        let handle = p.name()?;
        p.finish()?;
        return Ok(StmtKind::Kill(handle));
    }
    if p.eat_word("run") {
        let thread = run_target(p)?;
        return Ok(StmtKind::Run {
            handle: None,
            thread,
        });
    }
    let global = p.eat_word("global");
    let declared = global || p.eat_word("local");
    let assigns = matches!(
        (p.peek(), p.peek_at(1)),
        (Some(Token::Ident(_)), Some(Token::Punct("=")))
    );
    if assigns {
        let name = p.name()?;
        p.at += 1;
        if p.eat_word("run") {
            if declared {
                return Err(p.error("a thread handle is a plain variable"));
            }
            let thread = run_target(p)?;
            return Ok(StmtKind::Run {
                handle: Some(name),
                thread,
            });
        }
        let value = p.expr(0)?;
        p.finish()?;
        return Ok(StmtKind::Assign {
            global,
            name,
            value,
        });
    }
    if declared {
        return Err(p.error("expected `name = value`"));
    }
    match p.expr(0)? {
        Expr::Call(call) => {
            p.finish()?;
            Ok(StmtKind::Call(call))
        }
        _ => Err(ScriptError::new(p.line, 1, "a statement must be a call")),
    }
}

/// `name()` after `run`.
fn run_target(p: &mut LineParser) -> Result<String, ScriptError> {
    let thread = p.name()?;
    p.expect_punct("(")?;
    p.expect_punct(")")?;
    p.finish()?;
    Ok(thread)
}

fn blank(text: &str) -> bool {
    let t = text.trim();
    t.is_empty() || t.starts_with('#')
}

/// Parses a whole script: one `def` program, or one bare statement (program `unnamed`).
pub fn parse_script(text: &str) -> Result<Program, ScriptError> {
    if text.len() > MAX_SCRIPT {
        return Err(ScriptError::new(
            1,
            1,
            format!("script of {} bytes exceeds {MAX_SCRIPT}", text.len()),
        ));
    }
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, t)| (i + 1, t))
        .filter(|(_, t)| !blank(t))
        .collect();
    let Some(&(first_line, first)) = lines.first() else {
        return Err(ScriptError::new(1, 1, "empty script"));
    };
    let mut header = LineParser::new(first_line, first)?;
    if !(first.starts_with("def ") && header.eat_word("def")) {
        if let Some(&(second, _)) = lines.get(1) {
            return Err(ScriptError::new(
                second,
                1,
                "statements outside a `def` program",
            ));
        }
        let kind = simple(&mut header)?;
        return Ok(Program {
            name: "unnamed".into(),
            threads: Vec::new(),
            body: vec![Stmt {
                line: first_line,
                kind,
            }],
        });
    }
    let name = header.header()?;
    let mut rest = Lines {
        lines,
        at: 1,
        threads: Vec::new(),
    };
    let (body, close) = rest.block(0, true)?;
    if !matches!(close, Close::End) {
        return Err(ScriptError::new(
            first_line,
            1,
            "`else` or `elif` outside an `if`",
        ));
    }
    if let Some(&(extra, _)) = rest.lines.get(rest.at) {
        return Err(ScriptError::new(extra, 1, "text after the program's `end`"));
    }
    Ok(Program {
        name,
        threads: rest.threads,
        body,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_program_with_a_thread_loops_and_branches_parses() {
        let text = "def p():\n  global s = 0\n  thread w():\n    while s == 0:\n      sync()\n    end\n  end\n  h = run w()\n  if s > 1 and not False:\n    kill h\n  elif s == 1:\n    halt\n  else:\n    movel(p[0.1, -0.2, 0.3, 0, 3.14, 0], a=1.2, v=0.25)\n  end\nend\n";
        let program = parse_script(text).unwrap();
        assert_eq!(program.name, "p");
        assert_eq!(program.threads.len(), 1);
        assert_eq!(program.body.len(), 3);
        let calls: Vec<&str> = program.calls().iter().map(|c| c.name.as_str()).collect();
        assert_eq!(calls, ["sync", "movel"]);
    }

    #[test]
    fn deep_nesting_and_long_lines_are_refused_with_a_message() {
        let deep = format!("movel({}0{})", "f(".repeat(5000), ")".repeat(5000));
        let e = parse_script(&deep).unwrap_err();
        assert!(
            e.message.contains("line of") || e.message.contains("nested"),
            "{e}"
        );
        let deep = format!("x = {}1{}", "(".repeat(40), ")".repeat(40));
        assert!(parse_script(&deep).unwrap_err().message.contains("nested"));
        let minus = format!("x = {}1", "- ".repeat(100));
        assert!(parse_script(&minus).unwrap_err().message.contains("nested"));
        let mut blocks = String::from("def p():\n");
        for _ in 0..40 {
            blocks.push_str("while True:\n");
        }
        blocks.push_str("sync()\n");
        for _ in 0..40 {
            blocks.push_str("end\n");
        }
        blocks.push_str("end\n");
        assert!(
            parse_script(&blocks)
                .unwrap_err()
                .message
                .contains("nested")
        );
    }

    #[test]
    fn malformed_programs_are_located_errors() {
        let e = parse_script("def p():\n  movel(p[1, 2)\nend\n").unwrap_err();
        assert_eq!(e.line, 2);
        let e = parse_script("def p():\n  sync()\n").unwrap_err();
        assert!(e.message.contains("missing `end`"), "{e}");
        let e = parse_script("def p():\n  while True:\n    thread t():\n    end\n  end\nend\n")
            .unwrap_err();
        assert_eq!(e.line, 3);
        assert!(parse_script("sync()\nsync()\n").is_err());
        assert!(parse_script("def p():\n  x = 1\nend\nend\n").is_err());
    }
}
