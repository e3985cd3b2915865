//! Property tests of the parser, the formatter and the renderers: no panic on any text or on
//! mutated valid grammars; on every grammar that parses, `format` is idempotent and
//! `parse(format(g))` is `g`; on generated syntax trees, the same from the tree side.

mod common;

use gazegrammar::grammar::ast::{
    ActionCall, Arg, EventKind, EventSpec, Grammar, Grip, Guard, GuardExpr, Holds, Ident,
    IgnoreDecl, InitialDecl, Item, KindDecl, Literal, Pattern, PropertyDecl, PropertyKind,
    StateDecl, TransitionDecl,
};
use gazegrammar::grammar::render::{human, json};
use gazegrammar::grammar::{SourceFile, Span, format, is_keyword, parse};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use common::faults::pieces;
use common::tokens::{soup, token};

const ASSIST: &str = include_str!("../grammars/assist.grammar");

/// Parses `text`; a failure must render, a success must format stably and mean the same.
fn check_text(text: &str) -> Result<(), TestCaseError> {
    let file = SourceFile::new("p.grammar", text);
    match parse(&file) {
        Err(diagnostic) => {
            prop_assert!(diagnostic.code.starts_with("E00"), "{}", diagnostic.code);
            let _ = diagnostic.span.text();
            prop_assert!(!human(&diagnostic).is_empty());
            prop_assert!(json(&diagnostic)["line"].as_u64().is_some_and(|l| l >= 1));
        }
        Ok(tree) => {
            let formatted = format(&tree);
            let again = parse(&SourceFile::new("f.grammar", formatted.as_str()))
                .map_err(|d| TestCaseError::fail(format!("{formatted}\n{}", human(&d))))?;
            prop_assert!(
                again.same_as(&tree),
                "meaning changed:\n{text}\n---\n{formatted}"
            );
            prop_assert_eq!(format(&again), formatted);
        }
    }
    Ok(())
}

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize),
    Insert(usize, &'static str),
    Swap(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        (any::<usize>(), token()).prop_map(|(i, t)| Mutation::Insert(i, t)),
        (any::<usize>(), any::<usize>()).prop_map(|(i, j)| Mutation::Swap(i, j)),
    ]
}

fn mutate(mut pieces: Vec<String>, mutations: &[Mutation]) -> String {
    for m in mutations {
        let n = pieces.len().max(1);
        match *m {
            Mutation::Delete(i) if !pieces.is_empty() => {
                pieces.remove(i % n);
            }
            Mutation::Insert(i, t) => pieces.insert(i % (n + 1).min(pieces.len() + 1), t.into()),
            Mutation::Swap(i, j) if !pieces.is_empty() => pieces.swap(i % n, j % n),
            _ => {}
        }
    }
    pieces.concat()
}

// --- Generated syntax trees -------------------------------------------------------------

fn nowhere() -> Span {
    SourceFile::new("<generated>", "").span(0, 0)
}

fn ident() -> impl Strategy<Value = Ident> {
    "[A-Za-z_][A-Za-z0-9_]{0,6}"
        .prop_filter("not a keyword", |name| !is_keyword(name))
        .prop_map(|name| Ident {
            name,
            span: nowhere(),
        })
}

fn pattern() -> impl Strategy<Value = Pattern> {
    prop::collection::vec((any::<bool>(), ident()), 0..4).prop_map(|literals| Pattern {
        literals: literals
            .into_iter()
            .map(|(negated, name)| Literal { negated, name })
            .collect(),
        span: nowhere(),
    })
}

fn event() -> impl Strategy<Value = EventSpec> {
    prop_oneof![
        prop::collection::vec(pattern(), 1..3).prop_map(|at| EventKind::Intent { at }),
        Just(EventKind::GraspLost),
        Just(EventKind::ActionFailed),
        Just(EventKind::Entry),
    ]
    .prop_map(|kind| EventSpec {
        kind,
        span: nowhere(),
    })
}

fn guard() -> impl Strategy<Value = Guard> {
    let leaf = ident().prop_map(GuardExpr::Class);
    leaf.prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(|e| GuardExpr::Not(Box::new(e))),
            prop::collection::vec(inner.clone(), 2..4).prop_map(GuardExpr::All),
            prop::collection::vec(inner, 2..4).prop_map(GuardExpr::Any),
        ]
    })
    .prop_map(|expr| Guard {
        expr,
        span: nowhere(),
    })
}

fn call() -> impl Strategy<Value = ActionCall> {
    let number = any::<f64>().prop_filter("finite", |v| v.is_finite());
    let arg = prop_oneof![
        ident().prop_map(Arg::Value),
        (ident(), number).prop_map(|(name, value)| Arg::Param {
            name,
            value,
            value_span: nowhere(),
        }),
    ];
    (ident(), prop::collection::vec(arg, 0..3)).prop_map(|(name, args)| ActionCall {
        name,
        args,
        span: nowhere(),
    })
}

fn states() -> impl Strategy<Value = Vec<Ident>> {
    prop::collection::vec(ident(), 1..3)
}

fn item() -> impl Strategy<Value = Item> {
    let state =
        (ident(), any::<bool>(), prop::option::of(pattern())).prop_map(|(name, open, held)| {
            Item::State(StateDecl {
                name,
                grip: if open { Grip::Open } else { Grip::Closed },
                grip_span: nowhere(),
                holds: held.map_or_else(|| Holds::Nothing(nowhere()), Holds::Object),
                span: nowhere(),
            })
        });
    let transition = (
        event(),
        prop::option::of(guard()),
        states(),
        ident(),
        prop::collection::vec(call(), 0..3),
    )
        .prop_map(|(event, guard, from, to, actions)| {
            Item::Transition(TransitionDecl {
                event,
                guard,
                from,
                to,
                actions,
                span: nowhere(),
            })
        });
    let ignore = (event(), prop::option::of(guard()), states()).prop_map(|(event, guard, from)| {
        Item::Ignore(IgnoreDecl {
            event,
            guard,
            from,
            span: nowhere(),
        })
    });
    let property = prop_oneof![
        (
            ident(),
            prop::option::of(pattern()),
            prop::option::of(pattern())
        )
            .prop_map(|(action, at, unless_holds)| PropertyKind::Never {
                action,
                at,
                unless_holds
            }),
        ident().prop_map(|state| PropertyKind::AlwaysReaches { state }),
    ]
    .prop_map(|kind| {
        Item::Property(PropertyDecl {
            kind,
            span: nowhere(),
        })
    });
    prop_oneof![
        state,
        ident().prop_map(|state| Item::Initial(InitialDecl {
            state,
            span: nowhere()
        })),
        (ident(), pattern()).prop_map(|(name, pattern)| Item::Kind(KindDecl {
            name,
            pattern,
            span: nowhere()
        })),
        transition,
        ignore,
        property,
    ]
}

fn grammar() -> impl Strategy<Value = Grammar> {
    (ident(), prop::collection::vec(item(), 0..12)).prop_map(|(name, items)| Grammar {
        name,
        items,
        comments: Vec::new(),
        span: nowhere(),
    })
}

/// Where to put a comment in a formatted grammar: after line `.0` on its own line, or at the
/// end of it; `.2` is its text.
fn comments() -> impl Strategy<Value = Vec<(usize, bool, String)>> {
    prop::collection::vec((any::<usize>(), any::<bool>(), "[ -~]{0,12}"), 0..6)
}

/// The text with the comments put in, and how many were put in.
fn with_comments(text: &str, comments: &[(usize, bool, String)]) -> (String, usize) {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut count = 0;
    for (at, own_line, comment) in comments {
        let i = at % lines.len();
        if *own_line {
            lines.insert(i, format!("#{comment}"));
        } else if lines[i].contains('#') {
            lines.insert(i, String::new());
            continue;
        } else {
            lines[i].push_str(&format!(" #{comment}"));
        }
        count += 1;
    }
    (lines.join("\n"), count)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn any_text(text in any::<String>()) {
        check_text(&text)?;
    }

    #[test]
    fn token_soup(text in soup(40)) {
        check_text(&text)?;
    }

    #[test]
    fn mutated_assist(mutations in prop::collection::vec(mutation(), 1..5)) {
        check_text(&mutate(pieces(ASSIST), &mutations))?;
    }

    #[test]
    fn relaid_assist(layout in prop::collection::vec(proptest::sample::select(LAYOUT), 200)) {
        // Every whitespace run becomes another one; after a comment it keeps its newline.
        let mut spaces = layout.iter().cycle();
        let mut text = String::new();
        for piece in pieces(ASSIST) {
            match spaces.next() {
                Some(space) if piece.trim().is_empty() => {
                    let after_comment = text.lines().last().is_some_and(|l| l.contains('#'));
                    if after_comment && !text.ends_with('\n') {
                        text.push('\n');
                    }
                    text.push_str(space);
                }
                _ => text.push_str(&piece),
            }
        }
        let tree = parse(&SourceFile::new("r.grammar", text.as_str()))
            .map_err(|d| TestCaseError::fail(format!("{text}\n{}", human(&d))))?;
        prop_assert_eq!(tree.items.len(), 22);
        check_text(&text)?;
    }

    #[test]
    fn generated_trees_round_trip(tree in grammar()) {
        let formatted = format(&tree);
        let parsed = parse(&SourceFile::new("g.grammar", formatted.as_str()))
            .map_err(|d| TestCaseError::fail(format!("{formatted}\n{}", human(&d))))?;
        prop_assert!(parsed.same_as(&tree), "{formatted}");
        prop_assert_eq!(format(&parsed), formatted);
    }

    #[test]
    fn comments_survive_formatting(tree in grammar(), comments in comments()) {
        let (text, count) = with_comments(&format(&tree), &comments);
        let parsed = parse(&SourceFile::new("c.grammar", text.as_str()))
            .map_err(|d| TestCaseError::fail(format!("{text}\n{}", human(&d))))?;
        prop_assert_eq!(parsed.comments.len(), count);
        // Same meaning and comments after formatting, and formatting is stable.
        check_text(&text)?;
    }
}

/// Whitespace that may replace any whitespace of a grammar without changing its meaning.
const LAYOUT: &[&str] = &[
    " ",
    "\n",
    "\n\n",
    "\n\n\n",
    " \t ",
    " # moved\n",
    "\r\n",
    "#\n\n",
];

#[test]
fn assist_pieces_rebuild_the_file() {
    assert_eq!(pieces(ASSIST).concat(), ASSIST);
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    for open in ["(", "not ", "not ("] {
        for depth in [65, 100_000] {
            let text = format!(
                "grammar t on intent at any when {} class c from a to b",
                open.repeat(depth)
            );
            let result = parse(&SourceFile::new("deep", text));
            assert!(result.is_err(), "{open:?} x {depth} parsed");
        }
    }
}
