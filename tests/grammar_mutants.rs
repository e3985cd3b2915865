//! The corpora that showed the pest parser gives the trees, spans and diagnostics of the
//! hand-written parser it replaced (a differential test, zero differences, removed with that
//! parser): every grammar of the repository (the syntax corpus among them) and mutated copies
//! of the shipped and of generated grammars. Each text either parses into a tree that
//! survives formatting, or is refused with one `E001` at a place inside the text.
//!
//! `GAZEGRAMMAR_MUTANT_CASES` sets the number of mutated copies (default 10 000).

mod common;

use std::path::{Path, PathBuf};

use gazegrammar::grammar::{SYNTAX_ERROR, SourceFile, format, parse, render};

use common::faults::mutants;

/// What is wrong with how `text` parses, if anything; `Ok(true)` when it parsed.
fn check(origin: &str, text: &str) -> Result<bool, String> {
    let file = SourceFile::new("m.grammar", text);
    let fail = |what: String| Err(format!("{origin}: {what}\n--- text\n{text}"));
    match parse(&file) {
        Ok(tree) => {
            let formatted = SourceFile::new("f.grammar", format(&tree));
            match parse(&formatted) {
                Ok(again) if again.same_as(&tree) => Ok(true),
                Ok(_) => fail("formatting changed the tree".to_owned()),
                Err(d) => fail(format!(
                    "its formatted text is refused:\n{}",
                    render::human(&d)
                )),
            }
        }
        Err(d) => {
            let human = render::human(&d);
            if d.code != SYNTAX_ERROR || d.span.end > text.len() || d.span.start > d.span.end {
                return fail(format!(
                    "a diagnostic that is not an E001 inside the text:\n{human}"
                ));
            }
            if !human.contains("m.grammar:") || d.message.is_empty() {
                return fail(format!(
                    "a diagnostic without a place or a message:\n{human}"
                ));
            }
            Ok(false)
        }
    }
}

/// Every `.grammar` file of the repository, outside `target`.
fn repository_grammars() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("a readable folder") {
            let path = entry.expect("a folder entry").path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if path.is_dir() && name != "target" && !name.starts_with('.') {
                dirs.push(path);
            } else if name.ends_with(".grammar") {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}

#[test]
fn every_grammar_of_the_repository_parses_or_is_refused_cleanly() {
    let grammars = repository_grammars();
    assert!(grammars.len() >= 60, "{} grammars found", grammars.len());
    let syntax_errors = grammars
        .iter()
        .filter(|p| p.to_string_lossy().contains("tests/syntax/"))
        .count();
    assert!(syntax_errors >= 20, "the syntax corpus is missing");
    let problems: Vec<String> = grammars
        .iter()
        .filter_map(|path| {
            let text = std::fs::read_to_string(path).expect("a readable grammar");
            check(&path.display().to_string(), &text).err()
        })
        .collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn mutated_grammars_parse_or_are_refused_cleanly() {
    let count = std::env::var("GAZEGRAMMAR_MUTANT_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(10_000);
    let mut problems = Vec::new();
    let mut parsed = 0;
    for mutant in mutants(15, count) {
        match check(&mutant.origin, &mutant.text) {
            Ok(ok) => parsed += usize::from(ok),
            Err(problem) => problems.push(problem),
        }
        if problems.len() >= 5 {
            break;
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // Most copies are broken, some still parse: both paths are checked.
    assert!(
        parsed > 0 && parsed < count / 2,
        "{parsed} of {count} parse"
    );
}
