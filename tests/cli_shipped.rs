//! `demo` and `eval` work from any folder: the shipped grammar and catalogue are built into
//! the program (`src/cli/shipped.rs`), so `gazegrammar demo` in an empty folder runs the
//! paper's tasks and writes its recording there, and the recording replays from there;
//! `check` and `graph` take the shipped catalogue for a grammar with none beside it.
#![cfg(feature = "cli")]

use std::path::Path;
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn said(o: &Output) -> String {
    format!(
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// An empty folder of its own outside the repository (so that no `objects.yaml` is found in
/// it or above it).
fn empty_folder(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gazegrammar-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_demo_runs_in_an_empty_folder_and_records_there() {
    let dir = empty_folder("shipped-demo");
    let demo = run_in(&dir, &["demo"]);
    assert!(demo.status.success(), "{}", said(&demo));
    let recording = dir.join("target/demo.mcap");
    assert!(recording.is_file(), "{}", said(&demo));
    let replay = run_in(&dir, &["replay", "target/demo.mcap"]);
    assert!(replay.status.success(), "{}", said(&replay));
    // The recording stores the built-in files under their repository names.
    let info = run_in(&dir, &["info", "target/demo.mcap"]);
    let text = said(&info);
    for name in [
        "grammar/grammars/assist.grammar",
        "objects/objects.yaml",
        "actions/actions/pour.yaml",
    ] {
        assert!(text.contains(name), "{name} not in:\n{text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_grammar_given_wins_over_the_shipped_one() {
    let dir = empty_folder("shipped-given");
    let grammar = dir.join("mine.grammar");
    let shipped = std::fs::read_to_string(root().join("grammars/assist.grammar")).unwrap();
    // A grammar of its own that the shipped catalogue refuses: an action it lacks.
    assert!(shipped.contains("reach(gaze), grasp\n"));
    std::fs::write(
        &grammar,
        shipped.replacen("reach(gaze), grasp\n", "reach(gaze), grab\n", 1),
    )
    .unwrap();
    let demo = run_in(&dir, &["demo", "--grammar", "mine.grammar"]);
    assert_eq!(demo.status.code(), Some(1), "{}", said(&demo));
    assert!(said(&demo).contains("mine.grammar"), "{}", said(&demo));
    assert!(!dir.join("target/demo.mcap").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every `actions/*.yaml` of the repository is built in (`src/cli/shipped.rs` lists them).
#[test]
fn every_shipped_action_is_built_in() {
    let source = std::fs::read_to_string(root().join("src/cli/shipped.rs")).unwrap();
    let mut found = 0;
    for entry in std::fs::read_dir(root().join("actions")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if name.ends_with(".yaml") {
            found += 1;
            let line = format!("include_str!(\"../../actions/{name}\")");
            assert!(source.contains(&line), "actions/{name} is not built in");
        }
    }
    assert!(found > 0);
    assert_eq!(
        source.matches("include_str!(\"../../actions/").count(),
        found
    );
}

#[test]
fn check_and_graph_take_the_shipped_catalogue_for_a_grammar_alone() {
    let dir = empty_folder("shipped-check");
    let shipped = std::fs::read_to_string(root().join("grammars/assist.grammar")).unwrap();
    std::fs::write(dir.join("mine.grammar"), shipped).unwrap();
    let check = run_in(&dir, &["check", "mine.grammar"]);
    assert!(check.status.success(), "{}", said(&check));
    let graph = run_in(&dir, &["graph", "mine.grammar"]);
    assert!(graph.status.success(), "{}", said(&graph));
    let dot = String::from_utf8_lossy(&graph.stdout);
    assert!(dot.contains("digraph \"assist\" {"), "{}", said(&graph));
    // A catalogue named on the command line wins, and is read as named.
    let named = run_in(
        &dir,
        &["check", "mine.grammar", "--objects", "objects.yaml"],
    );
    assert_eq!(named.status.code(), Some(2), "{}", said(&named));
    assert!(said(&named).contains("objects.yaml"), "{}", said(&named));
    std::fs::remove_dir_all(&dir).unwrap();
}
