//! The corpus of broken catalogues in `tests/catalog/`: one folder per case, with the files it
//! breaks (`objects.yaml` and/or `actions/`; whatever it lacks comes from the repository) and
//! `expected.txt`, the diagnostics the loader must give, one `file:line:column: code message`
//! line each with its help below. `BLESS=1 cargo test --test catalog_corpus` rewrites them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use gazegrammar::catalog::Catalog;
use gazegrammar::grammar::Diagnostic;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn cases() -> Vec<PathBuf> {
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root().join("tests/catalog"))
        .expect("tests/catalog")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_dir())
        .collect();
    cases.sort();
    cases
}

/// The diagnostics as plain lines: location, code, message, help.
fn describe(diagnostics: &[Diagnostic]) -> String {
    let mut out = String::new();
    for d in diagnostics {
        let (line, column) = d.span.start_line_col();
        let path = d.span.file.path();
        let path = path.strip_prefix(root()).unwrap_or(path);
        writeln!(
            out,
            "{}:{line}:{column}: {}[{}]: {}",
            path.display(),
            d.severity.as_str(),
            d.code,
            d.message
        )
        .unwrap();
        if !d.span.text().is_empty() {
            writeln!(out, "  at: {}", d.span.text()).unwrap();
        }
        if let Some(help) = &d.help {
            writeln!(out, "  help: {help}").unwrap();
        }
    }
    out
}

fn run(case: &Path) -> String {
    let pick = |name: &str| {
        let own = case.join(name);
        if own.exists() { own } else { root().join(name) }
    };
    match Catalog::load(&pick("objects.yaml"), &pick("actions")) {
        Ok(_) => "loads without errors\n".to_owned(),
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty(), "an error without diagnostics");
            describe(&diagnostics)
        }
    }
}

#[test]
fn every_case_gives_its_expected_diagnostics() {
    let bless = std::env::var_os("BLESS").is_some();
    let mut failures = Vec::new();
    for case in cases() {
        let actual = run(&case);
        let expected_path = case.join("expected.txt");
        if bless {
            std::fs::write(&expected_path, &actual).expect("write expected.txt");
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
        .map(|c| std::fs::read_to_string(c.join("expected.txt")).unwrap_or_default())
        .collect();
    let missing: Vec<String> = (10..=29)
        .map(|n| format!("E0{n}"))
        .filter(|code| !all.contains(&format!("[{code}]")))
        .collect();
    assert!(missing.is_empty(), "codes without a case: {missing:?}");
}
