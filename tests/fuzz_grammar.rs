//! Fuzz target: grammar text through the public API (`SourceFile::from_bytes`,
//! `grammar::parse`, `format`, `machine::compile`/`verify`, both renderings). Inputs: the
//! shipped and test grammars mutated byte by byte, token soups, oversized names and comment
//! runs, deep guards, invalid UTF-8 and random bytes. Whatever comes in: no panic; a parse
//! error or diagnostic points into the file; a parsed grammar formats to a text that parses to
//! the same grammar and formats to itself; the human rendering stays bounded.
//! `GAZEGRAMMAR_FUZZ_CASES` sets the case count (`scripts/fuzz` runs 10⁶).

mod common;

#[path = "fuzz/grammar.rs"]
mod checks;
#[path = "fuzz/mod.rs"]
mod shared;

use common::{fuzz, hostile, tokens};
use proptest::prelude::*;

fn shipped_grammars() -> Vec<Vec<u8>> {
    let mut files = fuzz::files("grammars", "grammar");
    for dir in ["tests/syntax", "tests/diagnostics", "tests/format"] {
        files.extend(fuzz::files(dir, "grammar"));
    }
    files
}

fn input() -> impl Strategy<Value = Vec<u8>> {
    let assist = hostile::assist();
    prop_oneof![
        4 => fuzz::mutated(shipped_grammars()),
        2 => tokens::soup(60).prop_map(String::into_bytes),
        1 => (1usize..70_000).prop_map(|n| hostile::long_kind_name(n).into_bytes()),
        1 => (0usize..3_000, any::<bool>())
            .prop_map(|(n, before)| hostile::many_comments(n, before).into_bytes()),
        1 => (0usize..200).prop_map(|n| hostile::duplicate_transitions(n).into_bytes()),
        1 => (0usize..300).prop_map(|n| hostile::duplicate_parameters(n).into_bytes()),
        1 => (0usize..200).prop_map(|d| hostile::deep_guard(d).into_bytes()),
        1 => fuzz::invalid_utf8(assist),
        1 => fuzz::bytes(400),
    ]
}

proptest! {
    #![proptest_config(fuzz::config(1000))]

    #[test]
    fn any_grammar_text(bytes in input()) {
        checks::check(bytes);
    }
}
