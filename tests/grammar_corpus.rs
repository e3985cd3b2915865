//! Tests as data. Every `tests/syntax/*.grammar` is a realistic mistake: it must fail to parse
//! with a grammar-layer code, and its human and JSON renderings must equal the `.human` and
//! `.json` files beside it. Every `tests/format/*.grammar` must format to the `.formatted`
//! file beside it, and that file must be canonical itself.
//!
//! A new case is a new file. `GAZEGRAMMAR_BLESS=1 cargo test --test grammar_corpus` writes
//! the expected files from the current output (review the diff before committing).

use std::path::{Path, PathBuf};

use gazegrammar::grammar::{self, SourceFile, render};

fn bless() -> bool {
    std::env::var_os("GAZEGRAMMAR_BLESS").is_some_and(|v| v == "1")
}

/// The `.grammar` files of a corpus folder, sorted, as paths relative to the package root.
fn cases(folder: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root.join(folder))
        .expect("corpus folder exists")
        .map(|entry| entry.expect("corpus entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "grammar"))
        .map(|path| Path::new(folder).join(path.file_name().expect("a file name")))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "the {folder} corpus is missing");
    cases
}

/// Loads a case with its relative path, so renderings do not depend on the checkout.
fn load(case: &Path) -> SourceFile {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(case))
        .expect("case is readable");
    SourceFile::new(case, text)
}

/// Compares `actual` with the expected file (or writes it when blessing); returns a failure.
fn expect_file(expected: &Path, actual: &str) -> Option<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(expected);
    if bless() {
        std::fs::write(&path, actual).expect("expected file is writable");
        return None;
    }
    match std::fs::read_to_string(&path) {
        Ok(text) if text == actual => None,
        Ok(text) => Some(format!(
            "{} differs:\n--- expected\n{text}--- actual\n{actual}",
            expected.display()
        )),
        Err(_) => Some(format!(
            "{} is missing; actual:\n{actual}",
            expected.display()
        )),
    }
}

fn report(failures: Vec<String>) {
    assert!(
        failures.is_empty(),
        "{} corpus failure(s) (GAZEGRAMMAR_BLESS=1 to accept):\n\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn syntax_errors_render_as_expected() {
    let mut failures = Vec::new();
    for case in cases("tests/syntax") {
        let Err(diagnostic) = grammar::parse(&load(&case)) else {
            failures.push(format!(
                "{} parses, but it is a syntax error case",
                case.display()
            ));
            continue;
        };
        if !diagnostic.code.starts_with("E00") || !diagnostic.is_error() {
            failures.push(format!(
                "{}: code {} is not a grammar-layer error",
                case.display(),
                diagnostic.code
            ));
        }
        let human = render::human(&diagnostic);
        let json = serde_json::to_string_pretty(&render::json(&diagnostic)).expect("JSON") + "\n";
        failures.extend(expect_file(&case.with_extension("human"), &human));
        failures.extend(expect_file(&case.with_extension("json"), &json));
    }
    report(failures);
}

#[test]
fn grammars_format_as_expected() {
    let mut failures = Vec::new();
    for case in cases("tests/format") {
        let file = load(&case);
        let tree = grammar::parse(&file).unwrap_or_else(|d| panic!("{}", render::human(&d)));
        let formatted = grammar::format(&tree);
        failures.extend(expect_file(&case.with_extension("formatted"), &formatted));
        let again = grammar::parse(&SourceFile::new("formatted", formatted.as_str()))
            .unwrap_or_else(|d| panic!("{}", render::human(&d)));
        if grammar::format(&again) != formatted {
            failures.push(format!("{}: formatting is not idempotent", case.display()));
        }
        if !again.same_as(&tree) {
            failures.push(format!(
                "{}: the formatted grammar means something else",
                case.display()
            ));
        }
    }
    report(failures);
}

#[test]
fn the_repository_grammars_are_canonical() {
    for case in cases("grammars") {
        let file = load(&case);
        let tree = grammar::parse(&file).unwrap_or_else(|d| panic!("{}", render::human(&d)));
        assert_eq!(
            grammar::format(&tree),
            file.text(),
            "{} is not canonical",
            case.display()
        );
    }
}

#[test]
fn large_grammars_format_line_by_line() {
    let mut text = String::from("grammar big\n");
    for i in 0..5_000 {
        text.push_str(&format!("state s{i} = grip open, holds G  # state {i}\n"));
        text.push_str(&format!(
            "on intent at any from s{i} to s{i} do reach(gaze)  # move {i}\n"
        ));
    }
    let tree = grammar::parse(&SourceFile::new("big", text.as_str())).expect("parses");
    let formatted = grammar::format(&tree);
    assert_eq!(formatted.lines().count(), 10_001);
    let again = grammar::parse(&SourceFile::new("big", formatted.as_str())).expect("parses");
    assert!(
        grammar::format(&again) == formatted,
        "formatting is idempotent"
    );
}
