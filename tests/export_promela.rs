//! `gazegrammar export --format promela`: the paper's model as a snapshot, the CLI's output
//! equal to the library's, and deterministic output.

mod common;

use std::process::Command;

use gazegrammar::machine::export::{Marker, PromelaOptions, to_promela};

#[test]
fn promela_of_the_paper_grammar() {
    let (m, catalog) = common::assist::assist();
    let model = to_promela(&m, &catalog, &PromelaOptions::default());
    insta::assert_snapshot!("assist_promela", model.text);
    // One "reached" marker per state, one "reached from" per state for `always reaches
    // idle`, one violation marker per (never property, transition running its action, source).
    let reached = model
        .markers
        .iter()
        .filter(|m| matches!(m, Marker::Reached(..)))
        .count();
    assert_eq!(reached, m.states.len());
    assert_eq!(model, to_promela(&m, &catalog, &PromelaOptions::default()));
    let all = to_promela(
        &m,
        &catalog,
        &PromelaOptions {
            all_affordances: true,
        },
    );
    assert!(all.text.contains("intent at an uncatalogued object (G !P)"));
}

#[test]
fn cli_prints_the_model() {
    let (m, catalog) = common::assist::assist();
    let out = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["export", "grammars/assist.grammar", "--format", "promela"])
        .output()
        .expect("gazegrammar runs");
    assert!(out.status.success());
    let expected = to_promela(&m, &catalog, &PromelaOptions::default()).text;
    assert_eq!(String::from_utf8_lossy(&out.stdout), expected);
}
