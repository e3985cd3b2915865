//! Running SPIN on an exported model: `spin -o3 -a`, `cc`, `./pan -A`, each timed.
//! Shared by the SPIN tests and `benches/spin_compare.rs`.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// One model checked by SPIN.
pub struct SpinRun {
    /// `spin -o3 -a model.pml`.
    pub generate: Duration,
    /// `cc ... pan.c`.
    pub compile: Duration,
    /// `./pan -A ...`.
    pub search: Duration,
    /// pan's standard output.
    pub output: String,
}

/// The C compiler flags for a model: an exhaustive breadth-first safety search.
pub const CC_FLAGS: &[&str] = &["-DSAFETY", "-DBFS", "-DNOFAIR", "-w"];

/// Writes `model` to `dir/model.pml` and runs SPIN on it there, compiling pan with
/// `optimization` (e.g. `-O0` for small models) and giving it a hash table of 2^`hash_bits`.
pub fn check(
    dir: &Path,
    model: &str,
    optimization: &str,
    hash_bits: u32,
) -> Result<SpinRun, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    std::fs::write(dir.join("model.pml"), model).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    run(dir, Command::new("spin").args(["-o3", "-a", "model.pml"]))?;
    let t1 = Instant::now();
    run(
        dir,
        Command::new("cc")
            .arg(optimization)
            .args(CC_FLAGS)
            .args(["-o", "pan", "pan.c"]),
    )?;
    let t2 = Instant::now();
    let output = run(
        dir,
        Command::new(dir.join("pan")).args(["-A", &format!("-w{hash_bits}")]),
    )?;
    let t3 = Instant::now();
    Ok(SpinRun {
        generate: t1 - t0,
        compile: t2 - t1,
        search: t3 - t2,
        output,
    })
}

fn run(dir: &Path, command: &mut Command) -> Result<String, String> {
    let out = command
        .current_dir(dir)
        .output()
        .map_err(|e| format!("{command:?}: {e}"))?;
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    if !out.status.success() {
        return Err(format!(
            "{command:?} in {} failed: {}\n{stdout}\n{}",
            dir.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(stdout)
}
