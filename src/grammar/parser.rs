//! Grammar text to syntax tree: the pest grammar (`grammar.pest`) and the tree builder.

use pest::Parser as _;
use pest::iterators::Pair;
use pest_derive::Parser;

use super::ast::{
    ActionCall, Arg, Comment, EventKind, EventSpec, Grammar, Grip, Guard, GuardExpr, Holds, Ident,
    IgnoreDecl, InitialDecl, Item, KindDecl, Literal, Pattern, PropertyDecl, PropertyKind,
    StateDecl, TransitionDecl,
};
use super::diagnostic::Diagnostic;
use super::span::{SourceFile, Span};
use super::syntax_error;

/// The pest parser generated from `grammar.pest`.
#[derive(Parser)]
#[grammar = "grammar/grammar.pest"]
pub(super) struct GrammarParser;

/// Conditions with more nested `not`s and parentheses than this are refused (the builder and
/// the formatter recurse on them).
const MAX_GUARD_DEPTH: usize = 64;

/// Parses a `.grammar` file into its syntax tree.
///
/// Every node carries the span of its text in `file`. A syntax error is a [`Diagnostic`]
/// with code `E001` at the offending token, saying what was expected there.
pub fn parse(file: &SourceFile) -> Result<Grammar, Diagnostic> {
    let mut pairs = GrammarParser::parse(Rule::file, file.text())
        .map_err(|error| syntax_error::diagnostic(file, &error))?;
    let builder = Builder { file };
    let root = pairs.next().ok_or_else(|| builder.malformed(0))?;
    builder.grammar(root)
}

/// True for keyword and punctuation tokens, which carry no information beyond their place.
pub(super) fn is_token(rule: Rule) -> bool {
    syntax_error::keyword_of(rule).is_some()
        || matches!(
            rule,
            Rule::comma | Rule::eq | Rule::bang | Rule::lparen | Rule::rparen | Rule::EOI
        )
}

/// Builds the syntax tree from pest's pairs, attaching spans in `file`.
struct Builder<'f> {
    file: &'f SourceFile,
}

/// The meaningful children of a pair (tokens skipped), taken in order by rule.
struct Children<'i> {
    pairs: std::iter::Peekable<std::vec::IntoIter<Pair<'i, Rule>>>,
    at: usize,
}

impl<'i> Children<'i> {
    fn of(pair: &Pair<'i, Rule>) -> Self {
        let meaningful: Vec<_> = pair
            .clone()
            .into_inner()
            .filter(|p| !is_token(p.as_rule()))
            .collect();
        Children {
            pairs: meaningful.into_iter().peekable(),
            at: pair.as_span().start(),
        }
    }

    /// The next child if it is a `rule`.
    fn optional(&mut self, rule: Rule) -> Option<Pair<'i, Rule>> {
        self.pairs.next_if(|p| p.as_rule() == rule)
    }

    /// The next child, which must be a `rule`.
    fn required(
        &mut self,
        builder: &Builder<'_>,
        rule: Rule,
    ) -> Result<Pair<'i, Rule>, Diagnostic> {
        self.optional(rule)
            .ok_or_else(|| builder.malformed(self.at))
    }

    /// All remaining children that are `rule`s.
    fn all(&mut self, rule: Rule) -> Vec<Pair<'i, Rule>> {
        std::iter::from_fn(|| self.optional(rule)).collect()
    }
}

impl Builder<'_> {
    /// The span of a pair without the whitespace and comments pest may include at its end.
    fn span(&self, pair: &Pair<'_, Rule>) -> Span {
        let outer = pair.as_span();
        self.file
            .span(outer.start(), outer.start() + code_len(outer.as_str()))
    }

    /// An error for a tree shape the pest grammar cannot produce (a bug, never bad input).
    fn malformed(&self, at: usize) -> Diagnostic {
        Diagnostic::error(
            "E001",
            self.file.span(at, at),
            "internal error: the parser produced an unexpected syntax tree",
        )
    }

    fn ident(&self, pair: &Pair<'_, Rule>) -> Ident {
        Ident {
            name: pair.as_str().to_owned(),
            span: self.span(pair),
        }
    }

    fn grammar(&self, root: Pair<'_, Rule>) -> Result<Grammar, Diagnostic> {
        let mut children = Children::of(&root);
        let name = self.ident(&children.required(self, Rule::grammar_name)?);
        let items = children
            .all(Rule::item)
            .iter()
            .map(|item| self.item(item))
            .collect::<Result<_, _>>()?;
        Ok(Grammar {
            name,
            items,
            comments: comments(self.file),
            span: self.file.span(0, self.file.text().len()),
        })
    }

    fn item(&self, item: &Pair<'_, Rule>) -> Result<Item, Diagnostic> {
        let decl = item
            .clone()
            .into_inner()
            .next()
            .ok_or_else(|| self.malformed(item.as_span().start()))?;
        let span = self.span(&decl);
        let mut children = Children::of(&decl);
        Ok(match decl.as_rule() {
            Rule::state => Item::State(self.state(&mut children, span)?),
            Rule::initial => Item::Initial(InitialDecl {
                state: self.ident(&children.required(self, Rule::state_name)?),
                span,
            }),
            Rule::kind => Item::Kind(KindDecl {
                name: self.ident(&children.required(self, Rule::kind_name)?),
                pattern: self.pattern(&children.required(self, Rule::pattern)?),
                span,
            }),
            Rule::transition => Item::Transition(self.transition(&mut children, span)?),
            Rule::ignore => Item::Ignore(IgnoreDecl {
                event: self.event(&children.required(self, Rule::event)?)?,
                guard: self.optional_guard(&mut children)?,
                from: self.sources(&children.required(self, Rule::sources)?),
                span,
            }),
            Rule::property => Item::Property(self.property(&mut children, span)?),
            _ => return Err(self.malformed(span.start)),
        })
    }

    fn state(&self, children: &mut Children<'_>, span: Span) -> Result<StateDecl, Diagnostic> {
        let name = self.ident(&children.required(self, Rule::state_name)?);
        let grip = children.required(self, Rule::grip)?;
        let grip_span = self.span(&grip);
        let grip = match grip.into_inner().next().map(|p| p.as_rule()) {
            Some(Rule::kw_open) => Grip::Open,
            Some(Rule::kw_closed) => Grip::Closed,
            _ => return Err(self.malformed(grip_span.start)),
        };
        let holds = children.required(self, Rule::holds)?;
        let holds = match Children::of(&holds).optional(Rule::pattern) {
            Some(pattern) => Holds::Object(self.pattern(&pattern)),
            None => Holds::Nothing(self.span(&holds)),
        };
        Ok(StateDecl {
            name,
            grip,
            grip_span,
            holds,
            span,
        })
    }

    fn transition(
        &self,
        children: &mut Children<'_>,
        span: Span,
    ) -> Result<TransitionDecl, Diagnostic> {
        let event = self.event(&children.required(self, Rule::event)?)?;
        let guard = self.optional_guard(children)?;
        let from = self.sources(&children.required(self, Rule::sources)?);
        let to = self.ident(&children.required(self, Rule::state_name)?);
        let actions = match children.optional(Rule::actions) {
            Some(actions) => Children::of(&actions)
                .all(Rule::call)
                .iter()
                .map(|call| self.call(call))
                .collect::<Result<_, _>>()?,
            None => Vec::new(),
        };
        Ok(TransitionDecl {
            event,
            guard,
            from,
            to,
            actions,
            span,
        })
    }

    fn sources(&self, sources: &Pair<'_, Rule>) -> Vec<Ident> {
        Children::of(sources)
            .all(Rule::state_name)
            .iter()
            .map(|p| self.ident(p))
            .collect()
    }

    fn pattern(&self, pattern: &Pair<'_, Rule>) -> Pattern {
        let literals = Children::of(pattern)
            .all(Rule::literal)
            .iter()
            .filter_map(|literal| {
                let negated = literal
                    .clone()
                    .into_inner()
                    .any(|p| p.as_rule() == Rule::bang);
                let name = Children::of(literal).optional(Rule::bit_name)?;
                Some(Literal {
                    negated,
                    name: self.ident(&name),
                })
            })
            .collect();
        Pattern {
            literals,
            span: self.span(pattern),
        }
    }

    fn event(&self, event: &Pair<'_, Rule>) -> Result<EventSpec, Diagnostic> {
        let span = self.span(event);
        let inner = event
            .clone()
            .into_inner()
            .next()
            .ok_or_else(|| self.malformed(span.start))?;
        let kind = match inner.as_rule() {
            Rule::intent => EventKind::Intent {
                at: Children::of(&inner)
                    .all(Rule::pattern)
                    .iter()
                    .map(|p| self.pattern(p))
                    .collect(),
            },
            Rule::kw_grasp_lost => EventKind::GraspLost,
            Rule::kw_action_failed => EventKind::ActionFailed,
            Rule::kw_entry => EventKind::Entry,
            _ => return Err(self.malformed(span.start)),
        };
        Ok(EventSpec { kind, span })
    }

    fn optional_guard(&self, children: &mut Children<'_>) -> Result<Option<Guard>, Diagnostic> {
        let Some(guard) = children.optional(Rule::guard) else {
            return Ok(None);
        };
        let span = self.span(&guard);
        let gor = Children::of(&guard).required(self, Rule::gor)?;
        Ok(Some(Guard {
            expr: self.guard_expr(&gor, 0)?,
            span,
        }))
    }

    /// A `gor`, `gand` or `gnot` pair as an expression; one-element `or`/`and` collapse.
    /// `depth` counts the `not`s and parentheses around it.
    fn guard_expr(&self, pair: &Pair<'_, Rule>, depth: usize) -> Result<GuardExpr, Diagnostic> {
        if depth > MAX_GUARD_DEPTH {
            return Err(Diagnostic::error(
                "E001",
                self.span(pair),
                format!("condition nested more than {MAX_GUARD_DEPTH} levels deep"),
            )
            .with_help("split the condition or remove redundant `not` and parentheses"));
        }
        let mut children = Children::of(pair);
        match pair.as_rule() {
            Rule::gor | Rule::gand => {
                let part = if pair.as_rule() == Rule::gor {
                    Rule::gand
                } else {
                    Rule::gnot
                };
                let mut parts = children
                    .all(part)
                    .iter()
                    .map(|p| self.guard_expr(p, depth))
                    .collect::<Result<Vec<_>, _>>()?;
                match (parts.len(), pair.as_rule()) {
                    (1, _) => parts
                        .pop()
                        .ok_or_else(|| self.malformed(pair.as_span().start())),
                    (_, Rule::gor) => Ok(GuardExpr::Any(parts)),
                    _ => Ok(GuardExpr::All(parts)),
                }
            }
            Rule::gnot => {
                if let Some(class) = children.optional(Rule::class_name) {
                    Ok(GuardExpr::Class(self.ident(&class)))
                } else if let Some(inner) = children.optional(Rule::gnot) {
                    Ok(GuardExpr::Not(Box::new(
                        self.guard_expr(&inner, depth + 1)?,
                    )))
                } else {
                    self.guard_expr(&children.required(self, Rule::gor)?, depth + 1)
                }
            }
            _ => Err(self.malformed(pair.as_span().start())),
        }
    }

    fn call(&self, call: &Pair<'_, Rule>) -> Result<ActionCall, Diagnostic> {
        let mut children = Children::of(call);
        let name = self.ident(&children.required(self, Rule::action_name)?);
        let args = children
            .all(Rule::arg)
            .iter()
            .map(|arg| self.arg(arg))
            .collect::<Result<_, _>>()?;
        Ok(ActionCall {
            name,
            args,
            span: self.span(call),
        })
    }

    fn arg(&self, arg: &Pair<'_, Rule>) -> Result<Arg, Diagnostic> {
        let mut children = Children::of(arg);
        if let Some(value) = children.optional(Rule::value_name) {
            return Ok(Arg::Value(self.ident(&value)));
        }
        let name = self.ident(&children.required(self, Rule::param_name)?);
        let number = children.required(self, Rule::number)?;
        let value_span = self.span(&number);
        let value = number
            .as_str()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                Diagnostic::error(
                    "E001",
                    value_span.clone(),
                    format!("number `{}` is too large", number.as_str()),
                )
                .with_primary_label("not a finite number")
                .with_help("parameters are plain numbers in the parameter's unit, e.g. `3.5`")
            })?;
        Ok(Arg::Param {
            name,
            value,
            value_span,
        })
    }

    fn property(
        &self,
        children: &mut Children<'_>,
        span: Span,
    ) -> Result<PropertyDecl, Diagnostic> {
        let kind = if let Some(never) = children.optional(Rule::never) {
            let mut parts = Children::of(&never);
            let action = self.ident(&parts.required(self, Rule::action_name)?);
            let at = parts.optional(Rule::never_at);
            let unless = parts.optional(Rule::unless_holds);
            let inner_pattern = |clause: Option<Pair<'_, Rule>>| {
                clause
                    .map(|c| {
                        Children::of(&c)
                            .required(self, Rule::pattern)
                            .map(|p| self.pattern(&p))
                    })
                    .transpose()
            };
            PropertyKind::Never {
                action,
                at: inner_pattern(at)?,
                unless_holds: inner_pattern(unless)?,
            }
        } else {
            let always = children.required(self, Rule::always)?;
            PropertyKind::AlwaysReaches {
                state: self.ident(&Children::of(&always).required(self, Rule::state_name)?),
            }
        };
        Ok(PropertyDecl { kind, span })
    }
}

/// The length of `text` without trailing whitespace and comments. The language has no string
/// literals, so a `#` always starts a comment that runs to the end of its line.
fn code_len(text: &str) -> usize {
    let mut code = text.trim_end();
    loop {
        let line_start = code.rfind('\n').map_or(0, |i| i + 1);
        match code[line_start..].find('#') {
            Some(hash) => code = code[..line_start + hash].trim_end(),
            None => return code.len(),
        }
    }
}

/// Every `#` comment of a file that parsed. The language has no string literals, so outside
/// a comment `#` can only start one; the text is kept without trailing whitespace.
fn comments(file: &SourceFile) -> Vec<Comment> {
    let text = file.text();
    let mut comments = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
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
