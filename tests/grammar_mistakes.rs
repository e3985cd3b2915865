//! The mistakes people make in grammar files, and what the parser says about each: text from
//! other editors (a byte-order mark, bare CR line endings, invisible characters), capitalised
//! keywords, numbers written as elsewhere (`0,8`, `5s`), an unclosed `(`, an empty `do`.

use gazegrammar::grammar::diagnostic::did_you_mean;
use gazegrammar::grammar::{Diagnostic, SourceFile, parse};

const STATE: &str = "state idle = grip open, holds nothing\n";

fn error(text: &str) -> Diagnostic {
    parse(&SourceFile::new("m.grammar", text)).expect_err("a syntax error")
}

fn help(d: &Diagnostic) -> &str {
    d.help.as_deref().unwrap_or_default()
}

/// The text of each secondary label, with the text it points at.
fn labels(d: &Diagnostic) -> Vec<(&str, &str)> {
    d.labels
        .iter()
        .map(|l| (l.message.as_str(), l.span.text()))
        .collect()
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let text = format!("\u{feff}# made on Windows\ngrammar t\n{STATE}initial idle\n");
    let g = parse(&SourceFile::new("m.grammar", text)).expect("parses");
    assert_eq!(g.name.name, "t");
    assert_eq!(g.items.len(), 2);
    assert_eq!(g.comments.len(), 1);
    assert_eq!(g.comments[0].span.text(), "# made on Windows");
    // Only at the start: elsewhere it is an odd character.
    let d = error(&format!("grammar t\n\u{feff}{STATE}"));
    assert_eq!(d.code, "E001");
    assert!(
        d.message.contains("U+FEFF ZERO WIDTH NO-BREAK SPACE"),
        "{}",
        d.message
    );
}

#[test]
fn a_bare_cr_ends_a_comment() {
    let text = "grammar t # old Mac\rstate idle = grip open, holds nothing # s\rinitial idle\r";
    let g = parse(&SourceFile::new("m.grammar", text)).expect("parses");
    assert_eq!(
        g.items.len(),
        2,
        "the declarations after each comment are read"
    );
    let comments: Vec<&str> = g.comments.iter().map(|c| c.span.text()).collect();
    assert_eq!(comments, ["# old Mac", "# s"]);
}

#[test]
fn a_capitalised_keyword_gets_a_hint_naming_the_keyword() {
    let d = error(&format!("grammar t\n{STATE}Initial idle\n"));
    assert_eq!(d.span.text(), "Initial");
    assert!(help(&d).contains("`initial`"), "{}", help(&d));
    // Read as a name further on the line: the hint says so.
    let d = error(&format!(
        "grammar t\n{STATE}on intent at cup From idle to idle\n"
    ));
    assert!(
        help(&d).contains("`From` is read as a name"),
        "{}",
        help(&d)
    );
    assert!(help(&d).contains("`from`"), "{}", help(&d));
}

#[test]
fn an_invisible_character_is_named_not_printed() {
    for (c, name) in [
        ('\u{a0}', "U+00A0 NO-BREAK SPACE"),
        ('\u{200b}', "U+200B ZERO WIDTH SPACE"),
        ('\u{7}', "U+0007 BELL"),
        ('\u{0}', "U+0000 NULL"),
        ('\u{2028}', "U+2028 LINE SEPARATOR"),
    ] {
        let d = error(&format!(
            "grammar t\nstate{c}idle = grip open, holds nothing\n"
        ));
        assert!(d.message.contains(name), "{c:?}: {}", d.message);
        assert!(!d.message.contains(c), "{c:?} printed raw: {:?}", d.message);
        assert!(!help(&d).is_empty(), "{c:?} has a hint");
    }
}

#[test]
fn an_unclosed_paren_is_labelled_where_it_opens() {
    let text = format!(
        "grammar t\n{STATE}on intent at any when (class cup or class bowl from idle to idle\n"
    );
    let d = error(&text);
    assert_eq!(d.span.text(), "from");
    assert_eq!(labels(&d), [("this `(` is not closed", "(")]);
    let at = d.labels[0].span.start;
    assert_eq!(&text[at - 5..at], "when ");

    let text = format!("grammar t\n{STATE}on entry from idle to idle do reach(gaze, pour\n");
    let d = error(&text);
    assert_eq!(labels(&d), [("this `(` is not closed", "(")]);
    assert_eq!(
        &text[d.labels[0].span.start - 5..d.labels[0].span.start],
        "reach"
    );
}

#[test]
fn an_empty_do_is_labelled_at_the_do() {
    for after in ["", "initial idle\n"] {
        let d = error(&format!(
            "grammar t\n{STATE}on entry from idle to idle do\n{after}"
        ));
        assert_eq!(
            labels(&d),
            [("`do` needs at least one action", "do")],
            "{after:?}"
        );
    }
}

#[test]
fn a_decimal_comma_and_a_glued_unit_get_hints() {
    let call = |args: &str| {
        error(&format!(
            "grammar t\n{STATE}on entry from idle to idle do pour({args})\n"
        ))
    };
    let d = call("hold_s = 0,8");
    assert!(help(&d).contains("`0.8`"), "{}", help(&d));
    let d = call("hold_s = -1,25");
    assert!(help(&d).contains("`-1.25`"), "{}", help(&d));
    let d = call("hold_s = 5s");
    assert_eq!(d.span.text(), "5s");
    assert!(
        help(&d).contains("no unit") && help(&d).contains("`5`"),
        "{}",
        help(&d)
    );
    let d = call("hold_s = 0.5s");
    assert!(help(&d).contains("`0.5`"), "{}", help(&d));
}

#[test]
fn a_bit_in_the_wrong_case_gets_did_you_mean() {
    // What the compiler says for an unknown bit `g` (`g !p`) when `G` and `P` are declared.
    assert_eq!(
        did_you_mean("g", ["G", "P", "cup"]).as_deref(),
        Some("did you mean `G`?")
    );
    assert_eq!(
        did_you_mean("p", ["G", "P", "cup"]).as_deref(),
        Some("did you mean `P`?")
    );
}
