//! Tests as data: the corpus of broken catalogues in `tests/catalog/`. One folder per case,
//! with the files it breaks (`objects.yaml` and/or `actions/`; whatever it lacks comes from
//! the repository) and `expected.human`, the diagnostics the loader must give as the human
//! renderer prints them (code, message, `file:line:column`, snippet, help).
//!
//! A new case is a new folder. `GAZEGRAMMAR_BLESS=1 cargo test --test catalog_corpus` writes
//! the expected files from the current output (review the diff before committing).

use std::path::{Path, PathBuf};

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::render;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The case folders, sorted, relative to the package root (the tests' working directory), so
/// that renderings name files as a user in the repository would see them.
fn cases() -> Vec<PathBuf> {
    assert_eq!(
        std::env::current_dir().expect("working directory"),
        root(),
        "cargo runs tests from the package root"
    );
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root().join("tests/catalog"))
        .expect("tests/catalog")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_dir())
        .map(|p| Path::new("tests/catalog").join(p.file_name().expect("a name")))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "the catalogue corpus is missing");
    cases
}

fn run(case: &Path) -> String {
    let pick = |name: &str| {
        let own = case.join(name);
        if own.exists() {
            own
        } else {
            PathBuf::from(name)
        }
    };
    match Catalog::load(&pick("objects.yaml"), &pick("actions")) {
        Ok(_) => "loads without errors\n".to_owned(),
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty(), "an error without diagnostics");
            diagnostics
                .iter()
                .map(render::human)
                .collect::<Vec<_>>()
                .join("\n")
        }
    }
}

#[test]
fn every_case_gives_its_expected_diagnostics() {
    let bless = std::env::var_os("GAZEGRAMMAR_BLESS").is_some_and(|v| v == "1");
    let mut failures = Vec::new();
    for case in cases() {
        let actual = run(&case);
        let expected_path = case.join("expected.human");
        if bless {
            std::fs::write(&expected_path, &actual).expect("write expected.human");
            continue;
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if actual != expected {
            failures.push(format!(
                "== {}\n-- expected:\n{expected}-- actual:\n{actual}",
                case.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_catalogue_code_has_a_case() {
    let all: String = cases()
        .iter()
        .map(|c| std::fs::read_to_string(c.join("expected.human")).unwrap_or_default())
        .collect();
    let missing: Vec<String> = (10..=29)
        .map(|n| format!("E0{n}"))
        .filter(|code| !all.contains(&format!("error[{code}]")))
        .collect();
    assert!(missing.is_empty(), "codes without a case: {missing:?}");
}
