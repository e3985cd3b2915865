//! pest's pairs to the syntax tree, with the span of its text on every node.
//!
//! The builder reads pest's tokens (the start and end of every pair) once, in order: each
//! function below reads one rule of `grammar.pest` from its start to its end, so the shape
//! it expects is the shape of the grammar. A node's span runs from its start to the end of
//! its last token (pest's own end may include the layout after it). Two mistakes are only
//! seen here: a number out of range and (from the error side) how far a condition that
//! nests too deeply reaches.

use pest::Parser as _;
use pest::Token;
use pest::iterators::{Pairs, Tokens};

use super::ast::{
    ActionCall, Arg, Comment, EventKind, EventSpec, Grammar, Grip, Guard, GuardExpr, Holds, Ident,
    IgnoreDecl, InitialDecl, Item, KindDecl, Literal, Pattern, PropertyDecl, PropertyKind,
    StateDecl, TransitionDecl,
};
use super::diagnostic::{Diagnostic, SYNTAX_ERROR};
use super::parser::{GrammarParser, MAX_GUARD_DEPTH, Rule};
use super::span::{SourceFile, Span};

type Built<T> = Result<T, Diagnostic>;

/// The tree of `file` from the pairs of its `file` rule.
pub(super) fn grammar(file: &SourceFile, pairs: Pairs<'_, Rule>) -> Built<Grammar> {
    let mut r = Reader {
        file,
        tokens: pairs.tokens(),
        start: 0,
        end: 0,
    };
    if r.child() != Some(Rule::file) {
        return Err(r.malformed());
    }
    let mut name = None;
    let mut items = Vec::new();
    while let Some(rule) = r.child() {
        match rule {
            Rule::grammar_name => name = Some(r.ident()?),
            Rule::item => items.push(r.item()?),
            _ => r.skip()?,
        }
    }
    Ok(Grammar {
        name: name.ok_or_else(|| r.malformed())?,
        items,
        comments: comments(file),
        span: file.span(0, file.text().len()),
    })
}

/// Reads pest's tokens: the children of the node being read, one at a time.
struct Reader<'f, 'i> {
    file: &'f SourceFile,
    tokens: Tokens<'i, Rule>,
    /// Where the child last returned by [`Reader::child`] starts.
    start: usize,
    /// The end of the last token read.
    end: usize,
}

impl Reader<'_, '_> {
    /// The rule of the next child of the node being read, or `None` at the node's end
    /// (which is read).
    fn child(&mut self) -> Option<Rule> {
        match self.tokens.next()? {
            Token::Start { rule, pos } => {
                self.start = pos.pos();
                Some(rule)
            }
            Token::End { .. } => None,
        }
    }

    /// Reads the rest of a token (a child without children): its end.
    fn token_end(&mut self) -> Built<usize> {
        match self.tokens.next() {
            Some(Token::End { pos, .. }) => {
                // The nesting checks of conditions match no text: they end nothing.
                if pos.pos() > self.start {
                    self.end = pos.pos();
                }
                Ok(pos.pos())
            }
            _ => Err(self.malformed()),
        }
    }

    /// Reads the rest of the current child, whatever it holds.
    fn skip(&mut self) -> Built<()> {
        let start = self.start;
        let mut token = true;
        loop {
            match self.tokens.next() {
                Some(Token::Start { pos, .. }) => {
                    token = false;
                    self.start = pos.pos();
                    self.skip()?;
                }
                Some(Token::End { pos, .. }) => {
                    if token && pos.pos() > start {
                        self.end = pos.pos();
                    }
                    return Ok(());
                }
                None => return Err(self.malformed()),
            }
        }
    }

    /// The current child, a token, as a span.
    fn token(&mut self) -> Built<Span> {
        let start = self.start;
        let end = self.token_end()?;
        Ok(self.file.span(start, end))
    }

    /// The current child, a name, as an identifier.
    fn ident(&mut self) -> Built<Ident> {
        let span = self.token()?;
        Ok(Ident {
            name: span.text().to_owned(),
            span,
        })
    }

    /// The span from `start` to the end of the last token read.
    fn since(&self, start: usize) -> Span {
        self.file.span(start, self.end)
    }

    /// An error for a shape `grammar.pest` cannot produce (a bug, never bad input).
    fn malformed(&self) -> Diagnostic {
        Diagnostic::error(
            SYNTAX_ERROR,
            self.file.span(self.start, self.start),
            "internal error: the parser produced an unexpected syntax tree",
        )
    }

    /// The end of the node being read, which must come next.
    fn close(&mut self) -> Built<()> {
        match self.child() {
            None => Ok(()),
            Some(_) => Err(self.malformed()),
        }
    }

    fn item(&mut self) -> Built<Item> {
        let decl = self.child().ok_or_else(|| self.malformed())?;
        let start = self.start;
        let item = match decl {
            Rule::transition => Item::Transition(self.transition(start)?),
            Rule::state => Item::State(self.state(start)?),
            Rule::ignore => Item::Ignore(self.ignore(start)?),
            Rule::kind => Item::Kind(self.kind(start)?),
            Rule::initial => Item::Initial(self.initial(start)?),
            Rule::property => Item::Property(self.property(start)?),
            _ => return Err(self.malformed()),
        };
        self.close()?;
        Ok(item)
    }

    fn state(&mut self, start: usize) -> Built<StateDecl> {
        let (mut name, mut grip, mut holds) = (None, None, None);
        while let Some(rule) = self.child() {
            match rule {
                Rule::state_name => name = Some(self.ident()?),
                Rule::grip => {
                    let open = match self.child() {
                        Some(Rule::kw_open) => Grip::Open,
                        Some(Rule::kw_closed) => Grip::Closed,
                        _ => return Err(self.malformed()),
                    };
                    grip = Some((open, self.token()?));
                    self.close()?;
                }
                Rule::holds => holds = Some(self.holds()?),
                _ => self.skip()?,
            }
        }
        let (grip, grip_span) = grip.ok_or_else(|| self.malformed())?;
        Ok(StateDecl {
            name: name.ok_or_else(|| self.malformed())?,
            grip,
            grip_span,
            holds: holds.ok_or_else(|| self.malformed())?,
            span: self.since(start),
        })
    }

    fn holds(&mut self) -> Built<Holds> {
        let holds = match self.child() {
            Some(Rule::kw_nothing) => Holds::Nothing(self.token()?),
            Some(Rule::pattern) => Holds::Object(self.pattern()?),
            _ => return Err(self.malformed()),
        };
        self.close()?;
        Ok(holds)
    }

    fn initial(&mut self, start: usize) -> Built<InitialDecl> {
        let mut state = None;
        while let Some(rule) = self.child() {
            match rule {
                Rule::state_name => state = Some(self.ident()?),
                _ => self.skip()?,
            }
        }
        Ok(InitialDecl {
            state: state.ok_or_else(|| self.malformed())?,
            span: self.since(start),
        })
    }

    fn kind(&mut self, start: usize) -> Built<KindDecl> {
        let (mut name, mut pattern) = (None, None);
        while let Some(rule) = self.child() {
            match rule {
                Rule::kind_name => name = Some(self.ident()?),
                Rule::pattern => pattern = Some(self.pattern()?),
                _ => self.skip()?,
            }
        }
        Ok(KindDecl {
            name: name.ok_or_else(|| self.malformed())?,
            pattern: pattern.ok_or_else(|| self.malformed())?,
            span: self.since(start),
        })
    }

    /// `NAME ("," NAME)*`: the states after `from`.
    fn sources(&mut self) -> Built<Vec<Ident>> {
        let mut states = Vec::new();
        while let Some(rule) = self.child() {
            match rule {
                Rule::state_name => states.push(self.ident()?),
                _ => self.skip()?,
            }
        }
        Ok(states)
    }

    fn transition(&mut self, start: usize) -> Built<TransitionDecl> {
        let (mut event, mut guard, mut from, mut to) = (None, None, Vec::new(), None);
        let mut actions = Vec::new();
        while let Some(rule) = self.child() {
            match rule {
                Rule::event => event = Some(self.event()?),
                Rule::guard => guard = Some(self.guard()?),
                Rule::sources => from = self.sources()?,
                Rule::state_name => to = Some(self.ident()?),
                Rule::actions => {
                    while let Some(rule) = self.child() {
                        match rule {
                            Rule::call => actions.push(self.call()?),
                            _ => self.skip()?,
                        }
                    }
                }
                _ => self.skip()?,
            }
        }
        Ok(TransitionDecl {
            event: event.ok_or_else(|| self.malformed())?,
            guard,
            from,
            to: to.ok_or_else(|| self.malformed())?,
            actions,
            span: self.since(start),
        })
    }

    fn ignore(&mut self, start: usize) -> Built<IgnoreDecl> {
        let (mut event, mut guard, mut from) = (None, None, Vec::new());
        while let Some(rule) = self.child() {
            match rule {
                Rule::event => event = Some(self.event()?),
                Rule::guard => guard = Some(self.guard()?),
                Rule::sources => from = self.sources()?,
                _ => self.skip()?,
            }
        }
        Ok(IgnoreDecl {
            event: event.ok_or_else(|| self.malformed())?,
            guard,
            from,
            span: self.since(start),
        })
    }

    fn pattern(&mut self) -> Built<Pattern> {
        let start = self.start;
        let mut literals = Vec::new();
        let mut negated = false;
        while let Some(rule) = self.child() {
            match rule {
                Rule::bang => negated = true,
                Rule::bit_name => {
                    literals.push(Literal {
                        negated,
                        name: self.ident()?,
                    });
                    negated = false;
                    continue;
                }
                _ => {}
            }
            self.skip()?;
        }
        Ok(Pattern {
            literals,
            span: self.since(start),
        })
    }

    fn event(&mut self) -> Built<EventSpec> {
        let start = self.start;
        let kind = match self.child() {
            Some(Rule::intent) => {
                let mut at = Vec::new();
                while let Some(rule) = self.child() {
                    match rule {
                        Rule::pattern => at.push(self.pattern()?),
                        _ => self.skip()?,
                    }
                }
                EventKind::Intent { at }
            }
            Some(rule) => {
                self.skip()?;
                match rule {
                    Rule::kw_grasp_lost => EventKind::GraspLost,
                    Rule::kw_action_failed => EventKind::ActionFailed,
                    Rule::kw_entry => EventKind::Entry,
                    _ => return Err(self.malformed()),
                }
            }
            None => return Err(self.malformed()),
        };
        self.close()?;
        Ok(EventSpec {
            kind,
            span: self.since(start),
        })
    }

    /// `when CONDITION`.
    fn guard(&mut self) -> Built<Guard> {
        let start = self.start;
        let mut expr = None;
        while let Some(rule) = self.child() {
            match rule {
                Rule::gor => expr = Some(self.condition(Rule::gor)?),
                _ => self.skip()?,
            }
        }
        Ok(Guard {
            expr: expr.ok_or_else(|| self.malformed())?,
            span: self.since(start),
        })
    }

    /// A `gor`, `gand` or `gnot` node as an expression; one-part `or`s and `and`s are their
    /// part.
    fn condition(&mut self, rule: Rule) -> Built<GuardExpr> {
        let mut parts = Vec::new();
        let mut negated = false;
        while let Some(child) = self.child() {
            match child {
                Rule::gor | Rule::gand | Rule::gnot => parts.push(self.condition(child)?),
                Rule::class_name => parts.push(GuardExpr::Class(self.ident()?)),
                Rule::kw_not => {
                    negated = true;
                    self.skip()?;
                }
                _ => self.skip()?,
            }
        }
        let one = |mut parts: Vec<GuardExpr>| parts.pop().filter(|_| parts.is_empty());
        match rule {
            Rule::gnot if negated => one(parts).map(|e| GuardExpr::Not(Box::new(e))),
            _ if parts.len() == 1 => one(parts),
            Rule::gor => Some(GuardExpr::Any(parts)),
            Rule::gand => Some(GuardExpr::All(parts)),
            _ => None,
        }
        .ok_or_else(|| self.malformed())
    }

    fn call(&mut self) -> Built<ActionCall> {
        let start = self.start;
        let mut name = None;
        let mut args = Vec::new();
        while let Some(rule) = self.child() {
            match rule {
                Rule::action_name => name = Some(self.ident()?),
                Rule::arg => args.push(self.arg()?),
                _ => self.skip()?,
            }
        }
        Ok(ActionCall {
            name: name.ok_or_else(|| self.malformed())?,
            args,
            span: self.since(start),
        })
    }

    /// `NAME = NUMBER` (a parameter) or `NAME` (a value).
    fn arg(&mut self) -> Built<Arg> {
        let (mut name, mut number) = (None, None);
        while let Some(rule) = self.child() {
            match rule {
                Rule::arg_name => name = Some(self.ident()?),
                Rule::number => number = Some(self.token()?),
                _ => self.skip()?,
            }
        }
        let name = name.ok_or_else(|| self.malformed())?;
        Ok(match number {
            None => Arg::Value(name),
            Some(value_span) => Arg::Param {
                name,
                value: number_value(&value_span)?,
                value_span,
            },
        })
    }

    fn property(&mut self, start: usize) -> Built<PropertyDecl> {
        let mut kind = None;
        while let Some(rule) = self.child() {
            match rule {
                Rule::property_form => {
                    kind = match self.child() {
                        Some(Rule::never) => Some(self.never()?),
                        Some(Rule::always) => Some(self.always()?),
                        _ => return Err(self.malformed()),
                    };
                    self.close()?;
                }
                _ => self.skip()?,
            }
        }
        Ok(PropertyDecl {
            kind: kind.ok_or_else(|| self.malformed())?,
            span: self.since(start),
        })
    }

    /// `never ACTION [at PATTERN] [unless holds PATTERN]`.
    fn never(&mut self) -> Built<PropertyKind> {
        let (mut action, mut at, mut unless_holds) = (None, None, None);
        while let Some(rule) = self.child() {
            match rule {
                Rule::action_name => action = Some(self.ident()?),
                Rule::never_at => at = Some(self.clause()?),
                Rule::unless_holds => unless_holds = Some(self.clause()?),
                _ => self.skip()?,
            }
        }
        Ok(PropertyKind::Never {
            action: action.ok_or_else(|| self.malformed())?,
            at,
            unless_holds,
        })
    }

    /// The pattern of an `at` or `unless holds` clause.
    fn clause(&mut self) -> Built<Pattern> {
        let mut pattern = None;
        while let Some(rule) = self.child() {
            match rule {
                Rule::pattern => pattern = Some(self.pattern()?),
                _ => self.skip()?,
            }
        }
        pattern.ok_or_else(|| self.malformed())
    }

    /// `always reaches STATE`.
    fn always(&mut self) -> Built<PropertyKind> {
        let mut state = None;
        while let Some(rule) = self.child() {
            match rule {
                Rule::state_name => state = Some(self.ident()?),
                _ => self.skip()?,
            }
        }
        Ok(PropertyKind::AlwaysReaches {
            state: state.ok_or_else(|| self.malformed())?,
        })
    }
}

/// The value of the number token at `span`; one that does not fit an `f64` is an error.
fn number_value(span: &Span) -> Built<f64> {
    let text = span.text();
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        _ => Err(Diagnostic::error(
            SYNTAX_ERROR,
            span.clone(),
            format!("number `{text}` is out of range"),
        )
        .with_primary_label("not a finite number")
        .with_help("parameters are plain numbers in the parameter's unit, e.g. `3.5`")),
    }
}

/// The error for the first number out of range before byte `end` of `file` (where pest
/// stopped, so the text before it was read as the grammar: every number there follows `=`).
pub(super) fn first_number_out_of_range(file: &SourceFile, end: usize) -> Option<Diagnostic> {
    let text = &file.text()[..end];
    let bytes = text.as_bytes();
    let mut after_eq = false;
    let mut at = 0;
    while at < bytes.len() {
        match bytes[at] {
            b'#' => {
                at = text[at..].find(['\n', '\r']).map_or(text.len(), |n| at + n);
                continue;
            }
            b' ' | b'\t' | b'\r' | b'\n' => {}
            b'=' => after_eq = true,
            b'-' | b'0'..=b'9' if after_eq => {
                // pest read a number here: `-`, digits, `.`, `e`, `+` and nothing after it
                // that could continue one.
                after_eq = false;
                let len = bytes[at..]
                    .iter()
                    .position(|b| !matches!(b, b'0'..=b'9' | b'.' | b'e' | b'E' | b'+' | b'-'))
                    .unwrap_or(bytes.len() - at);
                if let Err(diagnostic) = number_value(&file.span(at, at + len)) {
                    return Some(diagnostic);
                }
                at += len;
                continue;
            }
            _ => after_eq = false,
        }
        at += 1;
    }
    None
}

/// The error for a condition that nests too deeply, where pest stopped at byte `at`: the
/// 65th level starts there, a group after `(` (`whole`) or a part after `not`. The span
/// covers that group or part, found by reading the tokens of the condition flat.
pub(super) fn too_deep(file: &SourceFile, at: usize, whole: bool) -> Diagnostic {
    let tokens = GrammarParser::parse(Rule::condition_tokens, &file.text()[at..])
        .ok()
        .and_then(|mut pairs| pairs.next())
        .map(|pair| pair.into_inner());
    let mut end = at;
    let mut open = 0usize;
    for token in tokens.into_iter().flatten() {
        let rule = token.as_rule();
        match rule {
            Rule::lparen => open += 1,
            Rule::rparen if open > 0 => open -= 1,
            Rule::rparen => break,
            _ => {}
        }
        end = at + token.as_span().end();
        let part_done = matches!(rule, Rule::class_name | Rule::rparen);
        if !whole && open == 0 && part_done {
            break;
        }
    }
    Diagnostic::error(
        SYNTAX_ERROR,
        file.span(at, end),
        format!("condition nested more than {MAX_GUARD_DEPTH} levels deep"),
    )
    .with_help("split the condition or remove redundant `not` and parentheses")
}

/// Every `#` comment of a file that parsed. The language has no string literals, so outside
/// a comment `#` can only start one, and it ends at a line break (LF or CR); the text is kept
/// without trailing whitespace.
fn comments(file: &SourceFile) -> Vec<Comment> {
    let text = file.text();
    let mut comments = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive(['\n', '\r']) {
        if let Some(hash) = line.find('#') {
            let body = line[hash + 1..].trim_end();
            let start = line_start + hash;
            comments.push(Comment {
                text: body.to_owned(),
                span: file.span(start, start + 1 + body.len()),
            });
        }
        line_start += line.len();
    }
    comments
}
