//! Finding the independent peer programs the tests compare against.
//!
//! A missing peer is a test failure, never a skip: `scripts/test-all` installs them all.

use std::path::PathBuf;
use std::process::Command;

/// The Python interpreter of the peers' virtualenv (`GAZEGRAMMAR_PYTHON`, else
/// `target/peers-venv/bin/python`), checked to import `modules`.
pub fn python(modules: &[&str]) -> PathBuf {
    let python = std::env::var_os("GAZEGRAMMAR_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/peers-venv/bin/python")
        });
    let imports = if modules.is_empty() {
        "pass".to_string()
    } else {
        format!("import {}", modules.join(", "))
    };
    let ok = Command::new(&python)
        .args(["-c", &imports])
        .status()
        .is_ok_and(|s| s.success());
    assert!(
        ok,
        "peer missing: {} cannot `{imports}`; run scripts/test-all to install the peers",
        python.display()
    );
    python
}

/// The `spin` model checker from Debian, checked to run.
pub fn spin() -> PathBuf {
    let spin = PathBuf::from("spin");
    let ok = Command::new(&spin)
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        ok,
        "peer missing: `spin -V` failed; run scripts/test-all (installs Debian's spin)"
    );
    spin
}

/// Graphviz's `dot` from Debian, checked to run.
pub fn dot() -> PathBuf {
    let dot = PathBuf::from("dot");
    let ok = Command::new(&dot)
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        ok,
        "peer missing: `dot -V` failed; run scripts/test-all (installs Debian's graphviz)"
    );
    dot
}

/// The script that parses a Mermaid diagram on stdin with Mermaid's own parser (run it with
/// `node`), from the Node.js peers `scripts/test-all` installs in `target/peers-node`.
pub fn mermaid_parser() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/peers-node");
    let script = dir.join("parse-mermaid.mjs");
    let ok = script.is_file()
        && dir.join("node_modules/mermaid").is_dir()
        && Command::new("node")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
    assert!(
        ok,
        "peer missing: node or {} with Mermaid; run scripts/test-all",
        script.display()
    );
    script
}

/// Runs the Python peer `script` (under `tests/peers/`) with `modules` importable: `request` as
/// JSON on its standard input, its JSON answer from standard output.
pub fn run_json(modules: &[&str], script: &str, request: &serde_json::Value) -> serde_json::Value {
    use std::io::Write;
    let python = python(modules);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/peers")
        .join(script);
    let mut child = Command::new(python)
        .arg(&path)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("start the peer {script}: {e}"));
    child
        .stdin
        .take()
        .expect("a piped stdin")
        .write_all(request.to_string().as_bytes())
        .expect("the request is written");
    let out = child.wait_with_output().expect("the peer ends");
    assert!(out.status.success(), "the peer {script} failed");
    serde_json::from_slice(&out.stdout).expect("the peer answers JSON")
}

/// `tests/peers/gaze3d_scipy.py` (scipy.stats and numpy) on `request`: its answer.
pub fn scipy_stats(request: &serde_json::Value) -> serde_json::Value {
    run_json(&["scipy", "numpy"], "gaze3d_scipy.py", request)
}
