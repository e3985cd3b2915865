//! The canonical form of a grammar (`gazegrammar fmt`).
//!
//! - One declaration per line, tokens separated by single spaces, `,` followed by a space,
//!   `name = number` in arguments, `!G` without a space, no line wrapping.
//! - Comments are kept: a comment on a line of its own stays on its own line before the
//!   declaration that follows it (unindented); a comment after code stays at the end of that
//!   code's line; a comment inside a declaration that spans lines moves to its own line before
//!   that declaration. Trailing whitespace of comments is dropped.
//! - Blank lines between declarations and comments are kept, at most one in a row; none at the
//!   start or end of the file.
//! - In a run of consecutive `state` lines, or of consecutive `kind` lines (not interrupted by
//!   a blank line or a comment line), names are padded so the `=` line up, and in states the
//!   `holds` line up too. Trailing comments of consecutive declarations that all have one
//!   line up two spaces after the longest of them (the header's comment is not aligned).
//! - Numbers are written in their shortest exact decimal form (`3`, `-0.5`), in scientific
//!   form (`1e-7`) only when that is much shorter.
//! - Conditions are written with `not`, `and`, `or` and the fewest parentheses that keep
//!   their structure.
//!
//! Layout (blank lines, comment placement) is read from the spans into the grammar's file; a
//! tree built by hand with empty spans formats as one block without comments.

use super::ast::{Grammar, Holds, Item};
use super::print;

/// The canonical text of `grammar`, ending with one newline. Idempotent:
/// formatting the parse of the output gives the output again.
pub fn format(grammar: &Grammar) -> String {
    let lines = layout(grammar);
    let mut codes: Vec<Option<String>> = vec![None; lines.len()];
    for run in runs(&lines, |l| aligned(grammar, l)) {
        let widths = Widths::of(grammar, &lines[run.clone()]);
        for i in run {
            codes[i] = code(grammar, &lines[i], &widths);
        }
    }
    let mut columns = vec![0; lines.len()];
    let commented = |l: &Line| matches!(l.content, Content::Item(_) if l.trailing.is_some());
    for run in runs(&lines, |l| commented(l).then_some(())) {
        let widest = run
            .clone()
            .filter_map(|i| codes[i].as_ref())
            .map(|c| c.chars().count());
        let column = widest.max().unwrap_or(0) + 2;
        for i in run {
            columns[i] = column;
        }
    }
    let mut out = String::new();
    for (i, line) in lines.iter().enumerate() {
        if line.blank_before && i > 0 {
            out.push('\n');
        }
        let comment = line.trailing.as_deref();
        match (&codes[i], comment) {
            (Some(code), Some(comment)) => {
                push_padded(&mut out, code, columns[i]);
                out.push('#');
                out.push_str(comment);
            }
            (Some(code), None) => out.push_str(code),
            (None, comment) => {
                out.push('#');
                out.push_str(comment.unwrap_or_default());
            }
        }
        out.push('\n');
    }
    out
}

/// Appends `text` followed by spaces up to `width` characters. (Not `format!`'s `{:<w$}`,
/// whose width stops at 65 535: a longer name or line must not make formatting fail.)
fn push_padded(out: &mut String, text: &str, width: usize) {
    out.push_str(text);
    let shown = text.chars().count();
    out.extend(std::iter::repeat_n(' ', width.saturating_sub(shown)));
}

/// `text` padded with spaces to `width` characters.
fn padded(text: &str, width: usize) -> String {
    let mut out = String::with_capacity(text.len().max(width));
    push_padded(&mut out, text, width);
    out
}

/// Splits the lines into maximal runs of consecutive lines with the same `Some` key and no
/// blank line between them; every other line is a run of its own.
fn runs<K: PartialEq>(
    lines: &[Line],
    key: impl Fn(&Line) -> Option<K>,
) -> Vec<std::ops::Range<usize>> {
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    let mut previous: Option<K> = None;
    for (i, line) in lines.iter().enumerate() {
        let current = key(line);
        let joins = current.is_some() && current == previous && !line.blank_before;
        match runs.last_mut() {
            Some(run) if joins => run.end = i + 1,
            _ => runs.push(i..i + 1),
        }
        previous = current;
    }
    runs
}

/// Column widths shared by a run of aligned lines.
#[derive(Default)]
struct Widths {
    /// The longest state or kind name.
    name: usize,
    /// The longest `grip open,` / `grip closed,`.
    grip: usize,
}

impl Widths {
    fn of(grammar: &Grammar, lines: &[Line]) -> Self {
        let mut widths = Widths::default();
        for line in lines {
            let Content::Item(i) = line.content else {
                continue;
            };
            match grammar.items.get(i) {
                Some(Item::State(s)) => {
                    widths.name = widths.name.max(s.name.name.len());
                    widths.grip = widths.grip.max(print::grip(s).len());
                }
                Some(Item::Kind(k)) => widths.name = widths.name.max(k.name.name.len()),
                _ => {}
            }
        }
        widths
    }
}

/// What an output line shows.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Content {
    /// The `grammar NAME` line.
    Header,
    /// The declaration `items[i]`.
    Item(usize),
    /// A comment on its own line (its text is in `trailing`).
    Comment,
}

/// One line of the output and where its content is in the source.
struct Line {
    content: Content,
    /// The comment text: after the code, or the whole line for [`Content::Comment`].
    trailing: Option<String>,
    /// Source range the line stands for, to find blank lines between lines.
    start: usize,
    end: usize,
    blank_before: bool,
}

/// A header or declaration: where it is in the source.
struct Anchor {
    content: Content,
    start: usize,
    end: usize,
}

/// The output lines in source order, with comments placed and blank lines found.
fn layout(grammar: &Grammar) -> Vec<Line> {
    let text = grammar.span.file.text();
    let clamp = |offset: usize| offset.min(text.len());
    let mut anchors = vec![Anchor {
        content: Content::Header,
        start: header_start(grammar),
        end: clamp(grammar.name.span.end),
    }];
    anchors.extend(grammar.items.iter().enumerate().map(|(i, item)| Anchor {
        content: Content::Item(i),
        start: clamp(item.span().start),
        end: clamp(item.span().end),
    }));

    // Comments placed before an anchor (own-line or interior), and trailing ones.
    let mut before: Vec<Vec<(usize, usize, String)>> = vec![Vec::new(); anchors.len() + 1];
    let mut trailing: Vec<Option<(usize, String)>> = vec![None; anchors.len()];
    for comment in &grammar.comments {
        let (start, end) = (clamp(comment.span.start), clamp(comment.span.end));
        // The last non-empty header or declaration starting at or before the comment.
        let starts_before = anchors.partition_point(|a| a.start <= start);
        let owner = anchors[..starts_before]
            .iter()
            .rposition(|a| a.start < a.end);
        let slot = match owner {
            Some(a) if start < anchors[a].end => Placement::Before(a, anchors[a].start),
            Some(a) if !has_newline(text, anchors[a].end, start) && trailing[a].is_none() => {
                Placement::Trailing(a)
            }
            Some(a) => Placement::Before(a + 1, start),
            None => Placement::Before(0, start),
        };
        match slot {
            Placement::Trailing(a) => trailing[a] = Some((end, comment.text.clone())),
            Placement::Before(a, at) => before[a].push((at, end, comment.text.clone())),
        }
    }

    let mut lines = Vec::new();
    for (a, anchor) in anchors.iter().enumerate() {
        for (at, end, text) in before[a].drain(..) {
            lines.push(comment_line(at, end.max(at), text));
        }
        let (end, comment) = match trailing[a].take() {
            Some((end, text)) => (end, Some(text)),
            None => (anchor.end, None),
        };
        lines.push(Line {
            content: anchor.content,
            trailing: comment,
            start: anchor.start,
            end,
            blank_before: false,
        });
    }
    for (at, end, text) in before[anchors.len()].drain(..) {
        lines.push(comment_line(at, end, text));
    }
    for i in 1..lines.len() {
        let (from, to) = (lines[i - 1].end, lines[i].start);
        lines[i].blank_before = newlines(text, from, to) >= 2;
    }
    lines
}

/// Where a comment goes.
enum Placement {
    /// On its own line before anchor `.0`, standing for source offset `.1`.
    Before(usize, usize),
    /// At the end of anchor `.0`'s line.
    Trailing(usize),
}

fn comment_line(start: usize, end: usize, text: String) -> Line {
    Line {
        content: Content::Comment,
        trailing: Some(text),
        start,
        end,
        blank_before: false,
    }
}

/// The offset of the `grammar` keyword: the first code outside whitespace and comments.
fn header_start(grammar: &Grammar) -> usize {
    let text = grammar.span.file.text();
    let limit = grammar.name.span.start.min(text.len());
    let mut comments: Vec<(usize, usize)> = grammar
        .comments
        .iter()
        .map(|c| (c.span.start, c.span.end))
        .collect();
    comments.sort_unstable();
    let mut next = comments.iter().peekable();
    let mut at = 0;
    while at < limit {
        while next.next_if(|&&(start, _)| start < at).is_some() {}
        if let Some(&(_, end)) = next.next_if(|&&(start, _)| start == at) {
            at = end.max(at + 1);
        } else if text.as_bytes()[at].is_ascii_whitespace() {
            at += 1;
        } else {
            break;
        }
    }
    at.min(limit)
}

fn newlines(text: &str, from: usize, to: usize) -> usize {
    let (from, to) = (from.min(text.len()), to.min(text.len()));
    text.as_bytes()
        .get(from.min(to)..to)
        .map_or(0, |gap| gap.iter().filter(|&&b| b == b'\n').count())
}

/// True when `text[from..to]` has a line break; stops at the first one (a comment after the
/// last declaration must not make each later comment scan back to it).
fn has_newline(text: &str, from: usize, to: usize) -> bool {
    let (from, to) = (from.min(text.len()), to.min(text.len()));
    text.as_bytes()
        .get(from.min(to)..to)
        .is_some_and(|gap| gap.contains(&b'\n'))
}

/// The item kinds whose consecutive lines are aligned.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Aligned {
    State,
    Kind,
}

fn aligned(grammar: &Grammar, line: &Line) -> Option<Aligned> {
    match line.content {
        Content::Item(i) => match grammar.items.get(i) {
            Some(Item::State(_)) => Some(Aligned::State),
            Some(Item::Kind(_)) => Some(Aligned::Kind),
            _ => None,
        },
        _ => None,
    }
}

/// The code of a line (`None` for a comment line), padded to its run's `widths`.
fn code(grammar: &Grammar, line: &Line, widths: &Widths) -> Option<String> {
    let i = match line.content {
        Content::Header => return Some(format!("grammar {}", grammar.name.name)),
        Content::Comment => return None,
        Content::Item(i) => i,
    };
    let (name_width, grip_width) = (widths.name, widths.grip);
    Some(match grammar.items.get(i)? {
        Item::State(state) => {
            let name = &state.name.name;
            let grip = print::grip(state);
            let holds = match &state.holds {
                Holds::Nothing(_) => "nothing".to_owned(),
                Holds::Object(pattern) => print::pattern(pattern),
            };
            format!(
                "state {} = {} holds {holds}",
                padded(name, name_width),
                padded(&grip, grip_width)
            )
        }
        Item::Kind(decl) => {
            let name = &decl.name.name;
            format!(
                "kind {} = {}",
                padded(name, name_width),
                print::pattern(&decl.pattern)
            )
        }
        Item::Initial(decl) => format!("initial {}", decl.state.name),
        Item::Transition(decl) => print::transition(decl),
        Item::Ignore(decl) => print::ignore(decl),
        Item::Property(decl) => print::property(decl),
    })
}
