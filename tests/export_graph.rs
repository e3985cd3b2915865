//! `gazegrammar graph` and the DOT and Mermaid exporters: snapshots of the paper's grammar,
//! and every diagram (the paper's and generated ones) accepted by Graphviz and by Mermaid's
//! own parser.

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use gazegrammar::grammar;
use gazegrammar::machine::export::{to_dot, to_mermaid};
use gazegrammar::machine::generate::{Options, generate};
use gazegrammar::machine::{self, Machine};

fn generated(seed: u64) -> Machine {
    let g = generate(&Options::new(seed, 25).with_violations(0.2));
    let ast = grammar::parse(&g.grammar).expect("generated grammars parse");
    machine::compile(&ast, &g.catalog).expect("generated grammars compile")
}

/// Runs `program args` with `input` on stdin; returns (success, stdout, stderr).
fn pipe(program: &str, args: &[&str], input: &str) -> (bool, String, String) {
    let mut child = Command::new(program)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{program}: {e}"));
    child
        .stdin
        .take()
        .expect("stdin is piped")
        .write_all(input.as_bytes())
        .expect("the peer reads its input");
    let out = child.wait_with_output().expect("the peer runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn assert_graphviz_accepts(dot: &str) {
    let program = common::peers::dot();
    let (ok, svg, err) = pipe(program.to_str().unwrap_or("dot"), &["-Tsvg"], dot);
    assert!(
        ok && svg.contains("<svg") && err.is_empty(),
        "dot: {err}\n{dot}"
    );
}

/// Mermaid's parser accepts every diagram (one Node.js run for all: it starts slowly).
fn assert_mermaid_accepts(diagrams: &[String]) {
    let script = common::peers::mermaid_parser();
    let input = diagrams.join("\n%% next diagram\n");
    let (ok, out, err) = pipe("node", &[script.to_str().unwrap_or("")], &input);
    let expected = vec!["stateDiagram"; diagrams.len()].join("\n");
    assert!(ok && out.trim() == expected, "mermaid: {out}{err}\n{input}");
}

#[test]
fn dot_of_the_paper_grammar() {
    let (m, _) = common::assist::assist();
    let dot = to_dot(&m);
    insta::assert_snapshot!("assist_dot", dot);
    assert!(dot.contains("\"idle\" [label=\"idle\\n001\", peripheries=2];"));
    assert!(dot.contains("label=\"intent [cup] / reach(gaze), grasp\""));
    assert_graphviz_accepts(&dot);
}

#[test]
fn mermaid_of_the_paper_grammar() {
    let (m, _) = common::assist::assist();
    let diagram = to_mermaid(&m);
    insta::assert_snapshot!("assist_mermaid", diagram);
    assert!(diagram.contains("s_idle --> s_vessel : intent [cup] / reach(gaze), grasp"));
    assert_mermaid_accepts(&[diagram]);
}

#[test]
fn generated_diagrams_are_accepted() {
    let machines: Vec<Machine> = (0..6).map(generated).collect();
    for m in &machines {
        assert_graphviz_accepts(&to_dot(m));
    }
    assert_mermaid_accepts(&machines.iter().map(to_mermaid).collect::<Vec<_>>());
}

#[test]
fn rejected_text_is_rejected_by_the_peers() {
    // The peers are not accepting anything: a broken diagram fails in each.
    let program = common::peers::dot();
    let (ok, _, _) = pipe(
        program.to_str().unwrap_or("dot"),
        &["-Tsvg"],
        "digraph { a -> }",
    );
    assert!(!ok);
    let script = common::peers::mermaid_parser();
    let (ok, _, _) = pipe(
        "node",
        &[script.to_str().unwrap_or("")],
        "stateDiagram-v2\n  a --> : x\n",
    );
    assert!(!ok);
}

#[test]
fn cli_prints_both_formats_and_fails_cleanly() {
    let exe = env!("CARGO_BIN_EXE_gazegrammar");
    let root = env!("CARGO_MANIFEST_DIR");
    let (m, _) = common::assist::assist();
    for (format, expected) in [("dot", to_dot(&m)), ("mermaid", to_mermaid(&m))] {
        let out = Command::new(exe)
            .current_dir(root)
            .args(["graph", "grammars/assist.grammar", "--format", format])
            .output()
            .expect("gazegrammar runs");
        assert!(out.status.success());
        assert_eq!(String::from_utf8_lossy(&out.stdout), expected);
    }
    let missing = Command::new(exe)
        .current_dir(root)
        .args(["graph", "grammars/no-such.grammar"])
        .output()
        .expect("gazegrammar runs");
    assert_eq!(missing.status.code(), Some(2));
    assert!(missing.stdout.is_empty());
}
