//! `gazegrammar check` on a broken catalogue: exit code 2, every mistake of every file in the
//! JSON output with file, line and column, nothing else on stdout.

use std::process::Command;

#[test]
fn a_broken_catalogue_fails_check_with_located_json_diagnostics() {
    let case = "tests/catalog/many_mistakes_in_many_files";
    let output = Command::new(env!("CARGO_BIN_EXE_gazegrammar"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["check", "grammars/assist.grammar", "--format", "json"])
        .args(["--objects", &format!("{case}/objects.yaml")])
        .args(["--actions", &format!("{case}/actions")])
        .output()
        .expect("run gazegrammar");
    assert_eq!(output.status.code(), Some(2));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("one JSON object");
    assert_eq!(json["ok"], false);
    let found: Vec<(String, String, u64, u64)> = json["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .map(|d| {
            (
                d["code"].as_str().unwrap_or("").to_owned(),
                d["file"].as_str().unwrap_or("").to_owned(),
                d["line"].as_u64().unwrap_or(0),
                d["column"].as_u64().unwrap_or(0),
            )
        })
        .collect();
    let expect = |code: &str, file: &str, line: u64, column: u64| {
        (code.to_owned(), format!("{case}/{file}"), line, column)
    };
    assert_eq!(
        found,
        [
            expect("E016", "objects.yaml", 7, 15),
            expect("E020", "objects.yaml", 13, 14),
            expect("E010", "actions/grasp.yaml", 2, 1),
            expect("E023", "actions/pour.yaml", 19, 14),
            expect("E021", "actions/pour.yaml", 27, 25),
            expect("E022", "actions/reach.yaml", 33, 32),
        ]
    );
}
