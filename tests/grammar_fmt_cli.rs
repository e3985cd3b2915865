//! `gazegrammar fmt` as a user runs it: output streams and exit codes.
#![cfg(feature = "cli")]

use std::process::{Command, Output};

fn fmt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("fmt")
        .args(args)
        .output()
        .expect("gazegrammar runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8 output")
}

#[test]
fn prints_the_canonical_form() {
    let out = fmt(&["tests/format/messy.grammar"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let expected = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/format/messy.formatted"),
    )
    .expect("expected output exists");
    assert_eq!(text(&out.stdout), expected);
    assert!(out.stderr.is_empty());
}

#[test]
fn check_names_the_files_that_would_change() {
    let out = fmt(&[
        "--check",
        "grammars/assist.grammar",
        "tests/format/messy.grammar",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert_eq!(
        text(&out.stderr),
        "tests/format/messy.grammar: would be reformatted\n"
    );
}

#[test]
fn check_is_silent_on_canonical_files() {
    let out = fmt(&["--check", "grammars/assist.grammar"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty() && out.stderr.is_empty());
}

#[test]
fn syntax_errors_are_rendered_with_exit_2() {
    let out = fmt(&["--check", "tests/syntax/missing-to.grammar"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with("error[E001]: expected `,` or `to`, found `vessel`\n"),
        "{stderr}"
    );
    assert!(
        stderr.contains(" --> tests/syntax/missing-to.grammar:6:28\n"),
        "{stderr}"
    );
}

#[test]
fn unreadable_files_are_reported_with_exit_2() {
    let out = fmt(&["tests/syntax/no-such-file.grammar"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr)
            .starts_with("error[E002]: cannot read `tests/syntax/no-such-file.grammar`"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn several_files_need_check() {
    let out = fmt(&["grammars/assist.grammar", "tests/format/messy.grammar"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
}

#[test]
fn help_shows_an_example() {
    let out = fmt(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).contains("gazegrammar fmt --check grammars/*.grammar"));
}
