//! The loader never panics: not on arbitrary text, not on the real catalogue files mutated
//! (bytes or lines deleted, duplicated, swapped). Whatever it rejects, it rejects with
//! catalogue codes and spans inside the file.

use std::path::Path;

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::SourceFile;
use proptest::prelude::*;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn real_objects() -> String {
    std::fs::read_to_string(root().join("objects.yaml")).expect("objects.yaml")
}

fn real_actions() -> Vec<SourceFile> {
    let mut files: Vec<SourceFile> = std::fs::read_dir(root().join("actions"))
        .expect("actions/")
        .map(|e| SourceFile::read(e.expect("entry").path()).expect("action file"))
        .collect();
    files.sort_by(|a, b| a.path().cmp(b.path()));
    files
}

/// Loads and checks the shape of any rejection.
fn load(objects: &str, actions: Vec<SourceFile>) {
    let objects = SourceFile::new("objects.yaml", objects);
    if let Err(diagnostics) = Catalog::from_sources(objects, actions) {
        assert!(!diagnostics.is_empty());
        for d in diagnostics {
            let number: u32 = d.code[1..].parse().expect("numeric code");
            assert!(
                d.code.starts_with('E') && (10..=29).contains(&number),
                "{}",
                d.code
            );
            assert!(d.span.start <= d.span.end && d.span.end <= d.span.file.text().len());
            assert!(!d.message.is_empty());
        }
    }
}

/// One edit of a text: by bytes (kept on char boundaries) or by lines.
#[derive(Clone, Debug)]
enum Mutation {
    DeleteBytes(usize, usize),
    InsertByte(usize, u8),
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(a, n)| Mutation::DeleteBytes(a, n)),
        (
            any::<usize>(),
            prop::sample::select(b" :-[]{},#'\"!&*\n\tG0".to_vec())
        )
            .prop_map(|(a, b)| Mutation::InsertByte(a, b)),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
    ]
}

fn boundary(text: &str, at: usize) -> usize {
    let mut at = at % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<&str> = text.split_inclusive('\n').collect();
    let n = lines.len().max(1);
    match *m {
        Mutation::DeleteBytes(a, len) => {
            let start = boundary(text, a);
            let end = boundary(text, (start + len).min(text.len()));
            format!("{}{}", &text[..start], &text[end.max(start)..])
        }
        Mutation::InsertByte(a, b) => {
            let at = boundary(text, a);
            format!("{}{}{}", &text[..at], b as char, &text[at..])
        }
        Mutation::DeleteLine(i) => {
            if !lines.is_empty() {
                lines.remove(i % n);
            }
            lines.concat()
        }
        Mutation::DuplicateLine(i) => {
            if !lines.is_empty() {
                let line = lines[i % n];
                lines.insert(i % n, line);
            }
            lines.concat()
        }
        Mutation::SwapLines(a, b) => {
            if !lines.is_empty() {
                lines.swap(a % n, b % n);
            }
            lines.concat()
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_text_as_objects(text in any::<String>()) {
        load(&text, real_actions());
    }

    #[test]
    fn yaml_like_text_as_objects(text in "[a-zA-Z0-9_ :,\\[\\]{}\"'#!&*|>.\n-]{0,200}") {
        load(&text, real_actions());
    }

    #[test]
    fn arbitrary_text_as_an_action(text in "[a-z_ :,\\[\\]{}.\n0-9-]{0,200}|\\PC{0,100}") {
        let action = SourceFile::new("actions/reach.yaml", text);
        load(&real_objects(), vec![action]);
    }

    #[test]
    fn mutated_objects(mutations in prop::collection::vec(mutation(), 1..4)) {
        let text = mutations.iter().fold(real_objects(), |t, m| apply(&t, m));
        load(&text, real_actions());
    }

    #[test]
    fn mutated_actions(which in any::<usize>(), mutations in prop::collection::vec(mutation(), 1..4)) {
        let mut actions = real_actions();
        let i = which % actions.len();
        let text = mutations.iter().fold(actions[i].text().to_owned(), |t, m| apply(&t, m));
        actions[i] = SourceFile::new(actions[i].path(), text);
        load(&real_objects(), actions);
    }
}

#[test]
fn unmutated_files_load() {
    let objects = SourceFile::new("objects.yaml", real_objects());
    assert!(Catalog::from_sources(objects, real_actions()).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A bit name typed wrongly in any class is reported exactly there: its line, its column,
    /// its text.
    #[test]
    fn an_unknown_bit_is_located_exactly(class in any::<usize>(), name in "Z[a-z]{0,6}") {
        let text = real_objects();
        let lines: Vec<&str> = text.lines().collect();
        let bit_lines: Vec<usize> = (0..lines.len())
            .filter(|&i| lines[i].trim_start().starts_with("bits: ["))
            .collect();
        let line = bit_lines[class % bit_lines.len()];
        let column = lines[line].find('[').unwrap() + 2;
        let edited: String = lines
            .iter()
            .enumerate()
            .map(|(i, l)| {
                if i == line {
                    let sep = if l.ends_with("[]") { "" } else { ", " };
                    format!("{}{name}{sep}{}\n", &l[..column - 1], &l[column - 1..])
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let objects = SourceFile::new("objects.yaml", edited);
        let diagnostics = Catalog::from_sources(objects, real_actions()).unwrap_err();
        prop_assert_eq!(diagnostics.len(), 1);
        let d = &diagnostics[0];
        prop_assert_eq!(d.code, "E016");
        prop_assert_eq!(d.span.start_line_col(), (line + 1, column));
        prop_assert_eq!(d.span.text(), name.as_str());
    }
}
