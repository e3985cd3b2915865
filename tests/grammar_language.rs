//! The language has one syntax, `src/grammar/grammar.pest`, and one reference, the README's
//! "The grammar language": every keyword is in both, in the same order, and is a keyword of
//! the parser (pest; the hand-written lexer and parser it replaced are gone).

mod common;

use gazegrammar::grammar::is_keyword;

const README: &str = include_str!("../README.md");
const GRAMMAR_PEST: &str = include_str!("../src/grammar/grammar.pest");

/// The keywords the README lists under **Names**.
fn readme_keywords() -> Vec<&'static str> {
    let names = README
        .split_once("**Names**")
        .and_then(|(_, rest)| rest.split_once("keywords: `"))
        .and_then(|(_, rest)| rest.split_once('`'))
        .map(|(list, _)| list)
        .expect("the README's language reference lists the keywords under **Names**");
    names.split_whitespace().collect()
}

/// The words of `grammar.pest`'s `keyword` rule (the one that keeps keywords out of names).
fn pest_keyword_rule() -> Vec<&'static str> {
    let body = GRAMMAR_PEST
        .split_once("\nkeyword = _{")
        .and_then(|(_, rest)| rest.split_once("\n}"))
        .map(|(body, _)| body)
        .expect("grammar.pest has a `keyword` rule");
    body.split('"').skip(1).step_by(2).collect()
}

/// The `kw_WORD = @{ "WORD" ... }` token rules of `grammar.pest`, as (rule suffix, word).
fn pest_keyword_tokens() -> Vec<(&'static str, &'static str)> {
    GRAMMAR_PEST
        .lines()
        .filter_map(|line| {
            let (rule, body) = line.strip_prefix("kw_")?.split_once('=')?;
            let word = body.split('"').nth(1)?;
            Some((rule.trim(), word))
        })
        .collect()
}

#[test]
fn readme_and_grammar_pest_list_the_same_keywords() {
    let readme = readme_keywords();
    assert_eq!(readme.len(), 36, "{readme:?}");
    assert_eq!(
        pest_keyword_rule(),
        readme,
        "the `keyword` rule of grammar.pest"
    );
    let tokens = pest_keyword_tokens();
    let words: Vec<&str> = tokens.iter().map(|&(_, word)| word).collect();
    assert_eq!(words, readme, "the kw_* token rules of grammar.pest");
    for (rule, word) in tokens {
        assert_eq!(
            rule, word,
            "rule kw_{rule} matches the keyword it is named after"
        );
        assert!(is_keyword(word), "the parser's keyword list lacks `{word}`");
    }
}

#[test]
fn pest_is_the_only_parser_of_the_language() {
    let grammar = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/grammar");
    for gone in ["lexer.rs", "handwritten.rs"] {
        assert!(
            !grammar.join(gone).exists(),
            "src/grammar/{gone}: the hand-written parser is back"
        );
    }
    let manifest = include_str!("../Cargo.toml");
    for dependency in ["\npest = ", "\npest_derive = "] {
        assert!(
            manifest.contains(dependency),
            "Cargo.toml lacks {dependency:?}"
        );
    }
}

/// The property tests' token soups and mutations draw from every keyword of the language.
#[test]
fn the_property_tests_tokens_hold_every_keyword() {
    for word in readme_keywords() {
        assert!(
            common::tokens::TOKENS.contains(&word),
            "tests/common/tokens.rs lacks the keyword `{word}`"
        );
    }
}
