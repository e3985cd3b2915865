//! Tests as data for `gazegrammar check`. Every `tests/diagnostics/CODE-what.grammar` is a
//! failing grammar: run through the real binary (with the extra flags of `CODE-what.args`,
//! if present) against the repository's catalogue, it must report `CODE`, and its human
//! output (stderr, then the exit status) and JSON output (stdout, pretty-printed) must equal
//! the `.human` and `.json` files beside it. Every machine-layer code has at least one case.
//!
//! `tests/diagnostics/negative/CODE-what.grammar` is the other side: a grammar close to one
//! that reports `CODE`, which must not report it (snapshots beside it as well).
//!
//! A new case is a new file. `GAZEGRAMMAR_BLESS=1 cargo test --test check_diagnostics`
//! writes the expected files from the current output (review the diff before committing).

use std::path::{Path, PathBuf};
use std::process::Command;

use gazegrammar::machine::codes::CODES;

const FOLDER: &str = "tests/diagnostics";
const NEGATIVE: &str = "tests/diagnostics/negative";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn bless() -> bool {
    std::env::var_os("GAZEGRAMMAR_BLESS").is_some_and(|v| v == "1")
}

/// The cases, sorted, as paths relative to the package root.
fn cases() -> Vec<PathBuf> {
    cases_in(FOLDER)
}

/// The `.grammar` files of `folder`, sorted, as paths relative to the package root.
fn cases_in(folder: &str) -> Vec<PathBuf> {
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root().join(folder))
        .expect("the diagnostics corpus exists")
        .map(|entry| entry.expect("corpus entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "grammar"))
        .map(|path| Path::new(folder).join(path.file_name().expect("a file name")))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "the diagnostics corpus is empty");
    cases
}

/// The code a case is named for (`E042-nondeterminism.grammar` -> `E042`).
fn code_of(case: &Path) -> String {
    let stem = case.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    stem.split('-').next().unwrap_or("").to_string()
}

/// Runs `gazegrammar check CASE ARGS... EXTRA...` from the package root.
fn check(case: &Path, extra: &[&str]) -> (String, String, i32) {
    let args_file = root().join(case.with_extension("args"));
    let args = std::fs::read_to_string(args_file).unwrap_or_default();
    let output = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(root())
        .arg("check")
        .arg(case)
        .args(args.split_whitespace())
        .args(extra)
        .output()
        .expect("gazegrammar runs");
    (
        String::from_utf8(output.stdout).expect("stdout is UTF-8"),
        String::from_utf8(output.stderr).expect("stderr is UTF-8"),
        output.status.code().expect("exited normally"),
    )
}

/// Compares `actual` with the expected file (or writes it when blessing).
fn expect_file(expected: &Path, actual: &str, failures: &mut Vec<String>) {
    let path = root().join(expected);
    if bless() {
        std::fs::write(&path, actual).expect("expected file is writable");
        return;
    }
    match std::fs::read_to_string(&path) {
        Ok(text) if text == actual => {}
        Ok(text) => failures.push(format!(
            "{} differs:\n--- expected\n{text}--- actual\n{actual}",
            expected.display()
        )),
        Err(_) => failures.push(format!(
            "{} is missing; actual:\n{actual}",
            expected.display()
        )),
    }
}

#[test]
fn every_case_reports_its_code_and_matches_its_snapshots() {
    check_corpus(&cases(), true);
}

#[test]
fn every_negative_case_does_not_report_its_code_and_matches_its_snapshots() {
    let cases = cases_in(NEGATIVE);
    for code in ["W020", "W021", "E070", "E071"] {
        assert!(
            cases.iter().any(|c| code_of(c) == code),
            "no negative case for {code}"
        );
    }
    check_corpus(&cases, false);
}

/// Runs every case in both formats against its snapshots; each reports its code when
/// `reports` (else it must not).
fn check_corpus(cases: &[PathBuf], reports: bool) {
    let mut failures = Vec::new();
    for case in cases {
        let case = case.clone();
        let code = code_of(&case);
        let (stdout, stderr, status) = check(&case, &[]);
        assert!(
            stdout.is_empty(),
            "{}: human mode wrote to stdout",
            case.display()
        );
        expect_file(
            &case.with_extension("human"),
            &format!("{stderr}exit status: {status}\n"),
            &mut failures,
        );

        let (stdout, stderr, json_status) = check(&case, &["--format", "json"]);
        assert!(
            stderr.is_empty(),
            "{}: JSON mode wrote to stderr: {stderr}",
            case.display()
        );
        assert_eq!(
            status,
            json_status,
            "{}: exit status differs by format",
            case.display()
        );
        let report: serde_json::Value = serde_json::from_str(&stdout)
            .unwrap_or_else(|e| panic!("{}: stdout is not one JSON object: {e}", case.display()));
        let pretty = serde_json::to_string_pretty(&report).expect("JSON serialises");
        expect_file(
            &case.with_extension("json"),
            &format!("{pretty}\n"),
            &mut failures,
        );

        let diagnostics = report["diagnostics"]
            .as_array()
            .expect("a diagnostics array");
        let codes: Vec<&str> = diagnostics
            .iter()
            .filter_map(|d| d["code"].as_str())
            .collect();
        assert_eq!(
            codes.contains(&code.as_str()),
            reports,
            "{}: expected {}{code}, got {codes:?}",
            case.display(),
            if reports { "" } else { "no " }
        );
        let errors = diagnostics.iter().any(|d| d["severity"] == "error");
        let denied = stdout.contains("\"warning\"") && check_denies_warnings(&case);
        let expected_status = if errors || denied { 1 } else { 0 };
        assert_eq!(status, expected_status, "{}: exit status", case.display());
        assert_eq!(
            report["ok"],
            status == 0,
            "{}: `ok` must mirror the exit status",
            case.display()
        );
        for d in diagnostics {
            for field in [
                "severity",
                "code",
                "message",
                "file",
                "line",
                "column",
                "end_line",
                "end_column",
            ] {
                assert!(
                    !d[field].is_null(),
                    "{}: diagnostic without `{field}`",
                    case.display()
                );
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn check_denies_warnings(case: &Path) -> bool {
    std::fs::read_to_string(root().join(case.with_extension("args")))
        .is_ok_and(|a| a.contains("--deny-warnings"))
}

#[test]
fn every_machine_code_has_a_failing_grammar() {
    let named: Vec<String> = cases().iter().map(|c| code_of(c)).collect();
    let missing: Vec<&str> = CODES
        .iter()
        .map(|c| c.code)
        .filter(|code| !named.iter().any(|n| n == code))
        .collect();
    assert!(
        missing.is_empty(),
        "codes without a case in {FOLDER}: {missing:?}"
    );
}

#[test]
fn the_papers_grammar_and_the_kitchen_check_clean_in_both_domains() {
    for grammar in ["grammars/assist.grammar", "grammars/kitchen.grammar"] {
        for flags in [&[][..], &["--all-affordances", "--deny-warnings"][..]] {
            let (stdout, stderr, status) =
                check(Path::new(grammar), &[&["--format", "json"], flags].concat());
            assert_eq!(status, 0, "{grammar} {flags:?}: {stdout}{stderr}");
            let report: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
            assert_eq!(
                report["diagnostics"],
                serde_json::json!([]),
                "{grammar} {flags:?}"
            );
            assert_eq!(report["ok"], true);
        }
    }
    let (_, stderr, status) = check(Path::new("grammars/assist.grammar"), &[]);
    assert_eq!(status, 0);
    assert_eq!(
        stderr,
        "assist: 4 states, 8 transitions, 3 properties verified\n"
    );
}

#[test]
fn explain_prints_every_code_and_rejects_unknown_ones() {
    for info in CODES {
        let output = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
            .args(["check", "--explain", info.code])
            .output()
            .expect("gazegrammar runs");
        assert!(output.status.success(), "--explain {}", info.code);
        let text = String::from_utf8_lossy(&output.stdout);
        assert!(
            text.starts_with(info.code) && text.contains(info.explanation),
            "{text}"
        );
    }
    let output = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .args(["check", "--explain", "E999"])
        .output()
        .expect("gazegrammar runs");
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn input_errors_exit_2_with_one_json_object() {
    let syntax = root().join("target/check-syntax-error.grammar");
    std::fs::write(
        &syntax,
        "grammar broken\nstate idle = grip ajar, holds nothing\n",
    )
    .expect("target is writable");
    let cases: [(&Path, &[&str]); 3] = [
        (Path::new("does/not/exist.grammar"), &[]),
        (&syntax, &[]),
        (
            Path::new("grammars/assist.grammar"),
            &["--objects", "does/not/objects.yaml"],
        ),
    ];
    for (grammar, flags) in cases {
        let (stdout, _, status) = check(grammar, &[&["--format", "json"], flags].concat());
        assert_eq!(status, 2, "{} {flags:?}", grammar.display());
        let report: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
        assert_eq!(report["ok"], false);
        assert!(report["states"].is_null());
        let code = report["diagnostics"][0]["code"]
            .as_str()
            .expect("a code")
            .to_string();
        assert!(code.as_str() < "E030", "{code} is an input error code");
    }
}

#[test]
fn the_catalogue_is_found_from_the_grammar_or_the_working_directory() {
    // From inside grammars/: the grammar's directory's parent holds objects.yaml.
    let output = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(root().join("grammars"))
        .args(["check", "assist.grammar"])
        .output()
        .expect("gazegrammar runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // A grammar elsewhere: found by walking up from the working directory.
    let elsewhere = std::env::temp_dir().join(format!("gazegrammar-check-{}", std::process::id()));
    let sub = elsewhere.join("a/b");
    std::fs::create_dir_all(&sub).expect("temp dir");
    std::fs::copy(
        root().join("grammars/assist.grammar"),
        sub.join("assist.grammar"),
    )
    .expect("copy");
    let output = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(root().join("tests"))
        .arg("check")
        .arg(sub.join("assist.grammar"))
        .output()
        .expect("gazegrammar runs");
    std::fs::remove_dir_all(&elsewhere).ok();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn the_readme_lists_every_code_with_its_explanation() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    for info in CODES {
        let row = format!(
            "| `{}` | {} | {} | {} |",
            info.code,
            info.severity.as_str(),
            info.title,
            info.explanation
        );
        assert!(readme.contains(&row), "README.md lacks the row {row}");
    }
}
