//! The renderers on hand-made diagnostics: labels, help, traces, multi-line spans, JSON fields.

use gazegrammar::grammar::render::{human, json};
use gazegrammar::grammar::{Diagnostic, SourceFile, Span, TraceStep};
use serde_json::json;

const GRAMMAR: &str = "\
grammar t
state idle = grip open, holds nothing
state idle = grip closed, holds G
on intent at cup from idle to vessel do reach(gaze), grasp
";

fn file() -> SourceFile {
    SourceFile::new("g/t.grammar", GRAMMAR)
}

/// The span of the `nth` occurrence (0-based) of `text`.
fn find(file: &SourceFile, text: &str, nth: usize) -> Span {
    let start = file
        .text()
        .match_indices(text)
        .nth(nth)
        .expect("text occurs")
        .0;
    file.span(start, start + text.len())
}

#[test]
fn primary_and_secondary_labels_with_help() {
    let f = file();
    let d = Diagnostic::error("E031", find(&f, "idle", 1), "duplicate state `idle`")
        .with_primary_label("declared again here")
        .with_label(find(&f, "idle", 0), "first declared here")
        .with_help("rename one of them");
    assert_eq!(
        human(&d),
        "\
error[E031]: duplicate state `idle`
 --> g/t.grammar:3:7
  |
3 | state idle = grip closed, holds G
  |       ^^^^ declared again here
  |
2 | state idle = grip open, holds nothing
  |       ---- first declared here
  |
  = help: rename one of them
"
    );
    assert_eq!(
        json(&d),
        json!({
            "severity": "error", "code": "E031", "message": "duplicate state `idle`",
            "file": "g/t.grammar", "line": 3, "column": 7, "end_line": 3, "end_column": 11,
            "help": "rename one of them",
            "labels": [{
                "message": "first declared here", "file": "g/t.grammar",
                "line": 2, "column": 7, "end_line": 2, "end_column": 11
            }]
        })
    );
}

#[test]
fn counterexample_trace_as_numbered_steps() {
    let f = file();
    let transition = find(
        &f,
        "on intent at cup from idle to vessel do reach(gaze), grasp",
        0,
    );
    let d = Diagnostic::error(
        "E050",
        transition.clone(),
        "property `never grasp` is violated",
    )
    .with_trace(vec![
        TraceStep {
            from: "idle".into(),
            observation: "intent at cup (class cup)".into(),
            actions: "reach(gaze), grasp".into(),
            to: "vessel".into(),
            span: Some(transition),
        },
        TraceStep {
            from: "vessel".into(),
            observation: "grasp_lost".into(),
            actions: String::new(),
            to: "empty".into(),
            span: None,
        },
    ]);
    assert_eq!(
        human(&d),
        "\
error[E050]: property `never grasp` is violated
 --> g/t.grammar:4:1
  |
4 | on intent at cup from idle to vessel do reach(gaze), grasp
  | ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^
  |
  = counterexample, from the initial state:
      1. in `idle`, on intent at cup (class cup): reach(gaze), grasp -> `vessel` (line 4)
      2. in `vessel`, on grasp_lost: no action -> `empty`
"
    );
    assert_eq!(
        json(&d)["trace"],
        json!([
            {"from": "idle", "observation": "intent at cup (class cup)",
             "actions": "reach(gaze), grasp", "to": "vessel", "line": 4},
            {"from": "vessel", "observation": "grasp_lost", "actions": "", "to": "empty"}
        ])
    );
}

#[test]
fn optional_json_fields_are_absent_when_empty() {
    let f = file();
    let d = Diagnostic::warning("W001", find(&f, "cup", 0), "intent at `cup` is unhandled");
    let value = json(&d);
    let mut keys: Vec<&str> = value
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "code",
            "column",
            "end_column",
            "end_line",
            "file",
            "line",
            "message",
            "severity"
        ]
    );
    assert_eq!(value["severity"], "warning");
    assert!(human(&d).starts_with("warning[W001]: intent at `cup` is unhandled\n"));
}

#[test]
fn multi_line_spans_underline_each_line_and_elide_long_ones() {
    let f = file();
    let two = f.span(f.offset(2, 7), f.offset(3, 11));
    let d = Diagnostic::error("E099", two, "two lines").with_primary_label("here");
    assert_eq!(
        human(&d),
        "\
error[E099]: two lines
 --> g/t.grammar:2:7
  |
2 | state idle = grip open, holds nothing
  |       ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^
3 | state idle = grip closed, holds G
  | ^^^^^^^^^^ here
"
    );
    let long_text = "grammar t\n".to_owned() + &"kind k = G\n".repeat(12);
    let long = SourceFile::new("l", long_text.as_str());
    let span = long.span(10, long_text.len());
    let d = Diagnostic::error("E099", span, "many lines");
    let text = human(&d);
    assert!(text.contains(" 2 | kind k = G\n"), "{text}");
    assert!(text.contains("...\n13 | kind k = G\n"), "{text}");
    assert!(!text.contains(" 7 |"), "{text}");
}

#[test]
fn labels_in_other_files_name_them() {
    let f = file();
    let objects = SourceFile::new("objects.yaml", "classes:\n  cup: {bits: [G, P]}\n");
    let d = Diagnostic::error("E040", find(&f, "cup", 0), "`cup` is a class, not a kind")
        .with_label(objects.span(11, 14), "the class is declared here");
    assert_eq!(
        human(&d),
        "\
error[E040]: `cup` is a class, not a kind
 --> g/t.grammar:4:14
  |
4 | on intent at cup from idle to vessel do reach(gaze), grasp
  |              ^^^
 ::: objects.yaml:2:3
  |
2 |   cup: {bits: [G, P]}
  |   --- the class is declared here
"
    );
}

#[test]
fn tabs_and_control_characters_keep_underlines_aligned() {
    let f = SourceFile::new("t", "grammar t\n\tstate\u{7} x\n");
    let d = Diagnostic::error("E001", f.span(18, 19), "tabbed");
    let text = human(&d);
    assert!(text.contains("2 |     state\u{fffd} x\n"), "{text}");
    let underline = format!("  | {}^\n", " ".repeat(11));
    assert!(text.contains(&underline), "{text}");
}
