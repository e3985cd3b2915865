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

/// A fresh folder under the target directory for one test's files.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/fmt-write")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("target is writable");
    dir
}

fn fmt_in(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(dir)
        .arg("fmt")
        .args(args)
        .output()
        .expect("gazegrammar runs")
}

#[test]
fn write_rewrites_only_the_files_that_change_and_leaves_broken_ones_alone() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = scratch("three");
    let messy = std::fs::read(root.join("tests/format/messy.grammar")).expect("corpus");
    let canonical = std::fs::read(root.join("grammars/assist.grammar")).expect("corpus");
    let broken = std::fs::read(root.join("tests/syntax/missing-to.grammar")).expect("corpus");
    std::fs::write(dir.join("messy.grammar"), &messy).expect("write");
    std::fs::write(dir.join("assist.grammar"), &canonical).expect("write");
    std::fs::write(dir.join("broken.grammar"), &broken).expect("write");
    // An old modification time shows whether a file was written at all.
    let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    for name in ["assist.grammar", "broken.grammar"] {
        std::fs::File::options()
            .write(true)
            .open(dir.join(name))
            .and_then(|f| f.set_modified(old))
            .expect("set mtime");
    }

    let out = fmt_in(
        &dir,
        &["-w", "messy.grammar", "assist.grammar", "broken.grammar"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    assert!(stderr.contains("messy.grammar: reformatted\n"), "{stderr}");
    assert!(!stderr.contains("assist.grammar"), "{stderr}");
    assert!(stderr.contains("error[E001]"), "{stderr}");
    assert!(stderr.contains(" --> broken.grammar:6:28\n"), "{stderr}");

    let expected = std::fs::read(root.join("tests/format/messy.formatted")).expect("corpus");
    assert_eq!(
        std::fs::read(dir.join("messy.grammar")).expect("read"),
        expected
    );
    for (name, bytes) in [("assist.grammar", &canonical), ("broken.grammar", &broken)] {
        let path = dir.join(name);
        assert_eq!(&std::fs::read(&path).expect("read"), bytes, "{name}");
        let modified = std::fs::metadata(&path).and_then(|m| m.modified());
        assert_eq!(modified.expect("mtime"), old, "{name} was rewritten");
    }
    // Nothing left beside them (the temporary file was renamed over the grammar).
    assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 3);

    // A second run changes nothing.
    let again = fmt_in(&dir, &["-w", "messy.grammar", "assist.grammar"]);
    assert_eq!(again.status.code(), Some(0));
    assert!(again.stderr.is_empty(), "{}", text(&again.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn write_keeps_the_permissions_and_rewrites_through_a_link() {
    use std::os::unix::fs::PermissionsExt;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = scratch("link");
    let real = dir.join("real.grammar");
    std::fs::copy(root.join("tests/format/messy.grammar"), &real).expect("copy");
    std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).expect("chmod");
    std::os::unix::fs::symlink("real.grammar", dir.join("link.grammar")).expect("symlink");

    let out = fmt_in(&dir, &["-w", "link.grammar"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let link = std::fs::symlink_metadata(dir.join("link.grammar")).expect("link");
    assert!(
        link.file_type().is_symlink(),
        "the link was replaced by a file"
    );
    let expected = std::fs::read(root.join("tests/format/messy.formatted")).expect("corpus");
    assert_eq!(std::fs::read(&real).expect("read"), expected);
    let mode = std::fs::metadata(&real).expect("meta").permissions().mode();
    assert_eq!(mode & 0o777, 0o640);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn write_and_check_do_not_go_together() {
    let out = fmt(&["-w", "--check", "grammars/assist.grammar"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn places_round_trip_and_place_stays_a_name() {
    let dir = scratch("places");
    let messy = "grammar p\nstate idle=grip open,holds nothing\ninitial idle\n\
        on intent at any from idle to idle do reach( place   mouth ,approach_m=0 ), place, reach(place), place(place place)\n";
    std::fs::write(dir.join("p.grammar"), messy).expect("write");
    let out = fmt_in(&dir, &["p.grammar"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let formatted = text(&out.stdout);
    assert!(
        formatted.contains(
            "do reach(place mouth, approach_m = 0), place, reach(place), place(place place)\n"
        ),
        "{formatted}"
    );
    std::fs::write(dir.join("q.grammar"), &formatted).expect("write");
    let again = fmt_in(&dir, &["q.grammar"]);
    assert_eq!(text(&again.stdout), formatted);
    let _ = std::fs::remove_dir_all(&dir);
}
