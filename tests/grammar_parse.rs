//! The parser on the paper's grammar: the tree, and the span of every kind of node.

use gazegrammar::grammar::ast::{Arg, EventKind, GuardExpr, Holds, Item, PropertyKind};
use gazegrammar::grammar::{SourceFile, Span, parse};

fn assist() -> SourceFile {
    SourceFile::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/grammars/assist.grammar"
    ))
    .expect("grammars/assist.grammar is readable")
}

fn at(span: &Span) -> (usize, usize, &str) {
    let (line, column) = span.start_line_col();
    (line, column, span.text())
}

#[test]
fn assist_grammar_parses_with_spans() {
    let file = assist();
    let g = parse(&file).expect("assist.grammar parses");
    assert_eq!(at(&g.name.span), (4, 9, "assist"));
    assert_eq!(g.items.len(), 22);
    assert_eq!(g.comments.len(), 17);
    assert_eq!(at(&g.comments[4].span), (7, 44, "# 101: grasp failure"));
    assert_eq!(g.comments[4].text, " 101: grasp failure");

    let Item::State(solid) = &g.items[2] else {
        panic!("third item is a state")
    };
    assert_eq!(
        at(&solid.span),
        (8, 1, "state solid  = grip closed, holds G !P")
    );
    assert_eq!(at(&solid.grip_span), (8, 21, "closed"));
    let Holds::Object(held) = &solid.holds else {
        panic!("solid holds an object")
    };
    assert_eq!(at(&held.span), (8, 35, "G !P"));
    assert!(held.literals[1].negated);
    assert_eq!(at(&held.literals[1].name.span), (8, 38, "P"));

    let Item::Transition(grasp) = &g.items[9] else {
        panic!("tenth item is a transition")
    };
    assert_eq!(
        at(&grasp.span),
        (
            20,
            1,
            "on intent at fruit from idle to solid do reach(gaze), grasp"
        )
    );
    assert_eq!(at(&grasp.event.span), (20, 4, "intent at fruit"));
    assert_eq!(at(&grasp.from[0].span), (20, 25, "idle"));
    assert_eq!(at(&grasp.to.span), (20, 33, "solid"));
    assert_eq!(at(&grasp.actions[0].span), (20, 42, "reach(gaze)"));
    assert_eq!(at(&grasp.actions[1].span), (20, 55, "grasp"));
    let Arg::Value(gaze) = &grasp.actions[0].args[0] else {
        panic!("reach takes a value")
    };
    assert_eq!(at(&gaze.span), (20, 48, "gaze"));

    let Item::Ignore(ignore) = &g.items[11] else {
        panic!("twelfth item is an ignore")
    };
    let EventKind::Intent { at: alternatives } = &ignore.event.kind else {
        panic!("ignore of an intent")
    };
    assert_eq!(alternatives.len(), 2);
    assert_eq!(at(&alternatives[1].span), (22, 29, "surface"));

    let Item::Property(never) = &g.items[19] else {
        panic!("a property")
    };
    assert_eq!(
        at(&never.span),
        (39, 1, "property never pour unless holds P")
    );
    let PropertyKind::Never { unless_holds, .. } = &never.kind else {
        panic!("a never property")
    };
    let Some(Holds::Object(held)) = unless_holds else {
        panic!("`unless holds P`: an object")
    };
    assert_eq!(at(&held.span), (39, 34, "P"));
}

#[test]
fn spans_exclude_trailing_whitespace_and_comments() {
    let file = SourceFile::new("t", "grammar t\nstate a = grip open, holds any   # c\n\n");
    let g = parse(&file).expect("parses");
    assert_eq!(g.items[0].span().text(), "state a = grip open, holds any");
}

#[test]
fn guards_and_params() {
    let text = "grammar t\non intent at any when not class cup and (class bowl or class jug) \
                from a to b do pour(hold_s = -1.5e2, gaze)";
    let file = SourceFile::new("t", text);
    let g = parse(&file).expect("parses");
    let Item::Transition(t) = &g.items[0] else {
        panic!("a transition")
    };
    let guard = t.guard.as_ref().expect("a guard");
    assert_eq!(
        guard.span.text(),
        "when not class cup and (class bowl or class jug)"
    );
    let GuardExpr::All(parts) = &guard.expr else {
        panic!("an and")
    };
    assert!(matches!(&parts[0], GuardExpr::Not(inner) if matches!(**inner, GuardExpr::Class(_))));
    assert!(matches!(&parts[1], GuardExpr::Any(alts) if alts.len() == 2));
    let Arg::Param {
        name,
        value,
        value_span,
    } = &t.actions[0].args[0]
    else {
        panic!("a parameter")
    };
    assert_eq!((name.name.as_str(), *value), ("hold_s", -150.0));
    assert_eq!(value_span.text(), "-1.5e2");
}

#[test]
fn same_as_ignores_layout_only() {
    let a = parse(&SourceFile::new("a", "grammar t kind k = G !P # c")).expect("parses");
    let b = parse(&SourceFile::new("b", "grammar t\n\nkind   k=G\n! P# c")).expect("parses");
    let c = parse(&SourceFile::new("c", "grammar t kind k = G P # c")).expect("parses");
    assert!(a.same_as(&b));
    assert!(!a.same_as(&c));
}

#[test]
fn keywords_are_not_names_but_words_containing_them_are() {
    const KEYWORDS: &str = "grammar state initial kind on ignore from to do when property never \
        always reaches unless holds at intent grasp_lost action_failed entry grip open closed \
        nothing any not and or class";
    for keyword in KEYWORDS.split_whitespace() {
        assert!(gazegrammar::grammar::is_keyword(keyword), "{keyword}");
        let as_name = format!("grammar t\ninitial {keyword}\n");
        let error = parse(&SourceFile::new("t", as_name)).expect_err(keyword);
        assert_eq!(error.code, "E001");
        assert_eq!(error.span.text(), keyword);
        for name in [
            format!("{keyword}x"),
            format!("x{keyword}"),
            format!("{keyword}_1"),
        ] {
            let text = format!("grammar t\ninitial {name}\n");
            let g = parse(&SourceFile::new("t", text)).unwrap_or_else(|d| panic!("{name}: {d:?}"));
            let Item::Initial(initial) = &g.items[0] else {
                panic!("an initial declaration")
            };
            assert_eq!(initial.state.name, name);
        }
    }
}

#[test]
fn line_and_column_of_spans_count_characters() {
    let file = SourceFile::new("t", "# é\ngrammar t\nkind kö = G # ü\n");
    let error = parse(&file).expect_err("ö is not a name character");
    assert_eq!(error.span.start_line_col(), (3, 7));
    assert_eq!(error.span.text(), "ö");
    let file = SourceFile::new("t", "# é\ngrammar t\nkind k = Gé\n");
    let error = parse(&file).expect_err("é is not a name character");
    assert_eq!(
        (error.span.start_line_col(), error.span.end_line_col()),
        ((3, 11), (3, 12))
    );
}
