//! `gazegrammar check` for grammar authors: several files at once (human and JSON, the worst
//! exit status), `--explain` for every code the README documents, `--watch`.
#![cfg(feature = "cli")]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use gazegrammar::machine::codes;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn check(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(root())
        .arg("check")
        .args(args)
        .output()
        .expect("gazegrammar runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8 output")
}

const CLEAN: &str = "grammars/assist.grammar";
const VIOLATED: &str = "tests/diagnostics/E048-never-violated.grammar";
const BROKEN: &str = "tests/syntax/missing-to.grammar";

#[test]
fn several_grammars_are_reported_one_after_another_with_the_worst_status() {
    let out = check(&[CLEAN, VIOLATED]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let stderr = text(&out.stderr);
    let expected_violated =
        std::fs::read_to_string(root().join(VIOLATED).with_extension("human")).expect("snapshot");
    let violated_part = expected_violated
        .strip_suffix("exit status: 1\n")
        .expect("the snapshot ends with its status");
    assert_eq!(
        stderr,
        format!("assist: 4 states, 8 transitions, 3 properties verified\n{violated_part}")
    );

    let out = check(&[VIOLATED, BROKEN, CLEAN]);
    assert_eq!(out.status.code(), Some(2), "a syntax error is worst");
    let stderr = text(&out.stderr);
    let summaries: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains(": ") && !l.starts_with(' ') && !l.contains('['))
        .collect();
    assert_eq!(summaries.len(), 3, "one summary per grammar: {stderr}");
    assert!(summaries[2].starts_with("assist: "), "{stderr}");
    assert_eq!(check(&[CLEAN, CLEAN]).status.code(), Some(0));
}

#[test]
fn json_is_one_object_per_grammar_and_line() {
    let out = check(&[CLEAN, VIOLATED, BROKEN, "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let reports: Vec<serde_json::Value> = stdout
        .lines()
        .map(|line| serde_json::from_str(line).expect("each line is one JSON object"))
        .collect();
    assert_eq!(reports.len(), 3);
    let grammars: Vec<&str> = reports
        .iter()
        .map(|r| r["grammar"].as_str().expect("grammar"))
        .collect();
    assert_eq!(grammars, [CLEAN, VIOLATED, BROKEN]);
    assert_eq!(
        reports.iter().map(|r| r["ok"] == true).collect::<Vec<_>>(),
        [true, false, false]
    );
    // Each object is what checking that grammar alone prints.
    let alone = check(&[VIOLATED, "--format", "json"]);
    assert_eq!(
        serde_json::from_slice::<serde_json::Value>(&alone.stdout).expect("one object"),
        reports[1]
    );
}

/// Every `E0nn`/`Wnnn` code the README mentions.
fn readme_codes() -> Vec<String> {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let bytes = readme.as_bytes();
    let mut found = Vec::new();
    for i in 0..bytes.len().saturating_sub(3) {
        let word_start = i == 0 || !bytes[i - 1].is_ascii_alphanumeric();
        let digits = bytes[i + 1..i + 4].iter().all(u8::is_ascii_digit);
        let word_end = bytes.get(i + 4).is_none_or(|b| !b.is_ascii_alphanumeric());
        if (bytes[i] == b'E' || bytes[i] == b'W') && word_start && digits && word_end {
            found.push(readme[i..i + 4].to_string());
        }
    }
    found.sort();
    found.dedup();
    found
}

#[test]
fn every_code_the_readme_names_has_an_explanation_and_a_table_row() {
    let mentioned = readme_codes();
    for code in ["E001", "E002", "E010", "E029", "E030", "W001"] {
        assert!(mentioned.iter().any(|c| c == code), "README lacks {code}");
    }
    // Ranges written as `E030`–`E099` name a range's ends, not codes.
    let ends = ["E099", "W099"];
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    for code in mentioned.iter().filter(|c| !ends.contains(&c.as_str())) {
        let out = check(&["--explain", code]);
        assert_eq!(out.status.code(), Some(0), "--explain {code}");
        let info = codes::explain(code).expect("explained");
        let stdout = text(&out.stdout);
        assert!(
            stdout.starts_with(&format!(
                "{code} ({}): {}\n",
                info.severity.as_str(),
                info.title
            )) && stdout.contains(info.explanation),
            "{stdout}"
        );
        let row = format!(
            "| `{code}` | {} | {} | {} |",
            info.severity.as_str(),
            info.title,
            info.explanation
        );
        assert!(readme.contains(&row), "README.md lacks the row {row}");
    }
    // And every code of every layer is in the README.
    for info in codes::every_code() {
        assert!(mentioned.iter().any(|c| c == info.code), "{}", info.code);
    }
    assert_eq!(check(&["--explain", "e010"]).status.code(), Some(0));
    assert_eq!(check(&["--explain", "E009"]).status.code(), Some(2));
}

/// Lines of a child's stderr, read on a thread so the test can wait with a deadline.
fn lines_of(child: &mut std::process::Child) -> mpsc::Receiver<String> {
    let stderr = child.stderr.take().expect("piped stderr");
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if send.send(line).is_err() {
                break;
            }
        }
    });
    receive
}

/// Reads lines until one satisfies `done` (returning every line read), or fails at the deadline.
fn until(
    lines: &mpsc::Receiver<String>,
    deadline: Instant,
    done: impl Fn(&str) -> bool,
) -> Vec<String> {
    let mut read = Vec::new();
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) => {
                let finished = done(&line);
                read.push(line);
                if finished {
                    return read;
                }
            }
            Err(_) => panic!("no expected line before the deadline; read: {read:#?}"),
        }
    }
}

/// What `--watch` writes before each run after the first.
const CLEAR: &str = "\x1b[2J\x1b[3J\x1b[H";

/// Writes `text` to a new file beside `path` and renames it over `path`.
fn save(path: &Path, text: &str) {
    let new = path.with_extension("saving");
    std::fs::write(&new, text).expect("write");
    std::fs::rename(&new, path).expect("rename");
}

#[test]
fn watch_checks_again_after_each_save_and_clears_the_screen() {
    let dir: PathBuf = root().join("target/check-watch");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("grammars")).expect("target is writable");
    let grammar = dir.join("grammars/watched.grammar");
    let clean = std::fs::read_to_string(root().join(CLEAN)).expect("assist");
    std::fs::write(&grammar, &clean).expect("write");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(root())
        .arg("check")
        .arg("--watch")
        .arg(&grammar)
        .args(["--objects", "objects.yaml", "--actions", "actions"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("gazegrammar runs");
    let lines = lines_of(&mut child);
    // A generous bound so a loaded machine does not fail the test; nothing is timed.
    let deadline = Instant::now() + Duration::from_secs(120);

    let first = until(&lines, deadline, |l| l.starts_with("assist: "));
    assert!(
        first
            .last()
            .is_some_and(|l| l.ends_with("3 properties verified")),
        "{first:#?}"
    );

    // Saved with a syntax error (as an editor saves: a new file renamed over the old one):
    // checked again, the screen cleared first.
    save(&grammar, &clean.replace(" to vessel ", " vessel "));
    let second = until(&lines, deadline, |l| l.contains("not checked"));
    assert!(second[0].starts_with(CLEAR), "{second:#?}");
    assert!(
        second[0].contains("error[E001]: expected `,` or `to`, found `vessel`"),
        "{second:#?}"
    );

    // Fixed again, written in place: clean again.
    std::fs::write(&grammar, &clean).expect("write");
    let third = until(&lines, deadline, |l| {
        l.trim_start_matches(CLEAR).starts_with("assist: ")
    });
    assert!(third[0].starts_with(CLEAR), "{third:#?}");
    assert!(
        third
            .last()
            .is_some_and(|l| l.ends_with("3 properties verified")),
        "{third:#?}"
    );

    child.kill().expect("the watcher stops");
    child.wait().expect("reaped");
    let _ = std::fs::remove_dir_all(&dir);
}
