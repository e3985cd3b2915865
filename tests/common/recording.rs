//! Recordings of the demo for the tests of recording and replay (`gazegrammar demo --record`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The `gazegrammar` binary.
pub fn gazegrammar() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_gazegrammar"));
    command.current_dir(env!("CARGO_MANIFEST_DIR"));
    command
}

/// Records the demo (both tasks) with `seed` to `<test tmp>/<name>.mcap`.
pub fn record_demo(name: &str, seed: u64) -> PathBuf {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.mcap"));
    let out = gazegrammar()
        .args(["demo", "--seed", &seed.to_string(), "--record"])
        .arg(&path)
        .output()
        .expect("gazegrammar runs");
    assert!(
        out.status.success(),
        "demo failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    path
}

/// The demo with seed 1, recorded once per test binary.
pub fn demo() -> &'static Path {
    static DEMO: OnceLock<PathBuf> = OnceLock::new();
    DEMO.get_or_init(|| record_demo(&format!("demo-{}", std::process::id()), 1))
}
